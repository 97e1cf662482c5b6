//! Symmetric positive definite 2x2 tensors.

use crate::arith::{decide, round_down, round_up, Approx, Exact, Scalar, Sign};
use crate::error::{check_finite, InputError};
use rug::Rational;

/// The symmetric matrix `[[a, b], [b, c]]`, validated positive definite exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tensor {
    a: f64,
    b: f64,
    c: f64,
}

/// `a c - b^2`, the determinant, written once for every number type.
fn determinant<T: Scalar>(a: &T, b: &T, c: &T) -> T {
    a.mul(c).sub(&b.square())
}

impl Tensor {
    /// Validates `[a, b, c]`: finite, `a > 0` and `a c - b^2 > 0` (the determinant's
    /// sign is decided exactly, since `a*c` and `b*b` can round to the wrong side).
    ///
    /// ```
    /// use orphanfree::Tensor;
    /// assert!(Tensor::new(2.0, 1.0, 1.0).is_ok());
    /// // 1e8 * 1e-8 and 1 round to the same f64 products, but the matrix is singular:
    /// assert!(Tensor::new(1.0, 1.0, 1.0).is_err());
    /// assert!(Tensor::new(1.0, 0.0, -1.0).is_err());
    /// ```
    pub fn new(a: f64, b: f64, c: f64) -> Result<Tensor, InputError> {
        Tensor::named(a, b, c, || "tensor".to_string())
    }

    /// As [`Tensor::new`], naming the item in the error.
    pub fn named(a: f64, b: f64, c: f64, item: impl Fn() -> String) -> Result<Tensor, InputError> {
        check_finite(&item, &[a, b, c])?;
        let det = decide(
            || determinant(&Approx::from_f64(a), &Approx::from_f64(b), &Approx::from_f64(c)),
            || determinant(&Exact::from_f64(a), &Exact::from_f64(b), &Exact::from_f64(c)),
        );
        if a > 0.0 && det == Sign::Positive {
            Ok(Tensor { a, b, c })
        } else {
            Err(InputError::NotPositiveDefinite {
                item: item(),
                entries: [a, b, c],
            })
        }
    }

    /// The identity tensor (Euclidean metric).
    pub fn identity() -> Tensor {
        Tensor { a: 1.0, b: 0.0, c: 1.0 }
    }

    /// `[a, b, c]`.
    pub fn entries(&self) -> [f64; 3] {
        [self.a, self.b, self.c]
    }

    /// The entries lifted to a number type.
    #[inline(always)]
    pub fn lift<T: Scalar>(&self) -> [T; 3] {
        [T::from_f64(self.a), T::from_f64(self.b), T::from_f64(self.c)]
    }

    /// Rigorous bounds `(lo, hi)` with `0 <= lo <= lambda_min` and `lambda_max <= hi`:
    /// `lo` is [`lambda_min_lower`], `hi` the trace rounded up (`lambda_max <= trace`).
    /// `lo` may be 0 when the determinant underflows; callers treat that as "no pruning".
    pub fn eigenvalue_bounds(&self) -> (f64, f64) {
        (lambda_min_lower(self), (self.a + self.c).next_up())
    }
}

/// A rigorous lower bound of the smallest eigenvalue of a tensor `[a, b, c]`, tight to
/// a few ulps.
///
/// `lambda_min = det / lambda_max`, and `lambda_max` is bounded from above twice:
/// `(tr + sqrt(disc)) / 2` with `disc = (a - c)^2 + 4 b^2` (tight), and `tr` (looser,
/// but fewer roundings, so smaller when `lambda_min` is below a few ulps of
/// `lambda_max`); the smaller bound is used. `det`, `tr` and `disc` are formed exactly
/// (rationals), `det` is rounded down, `tr` and `disc` up, and every later `f64` step
/// is rounded in the safe direction. Returns `0` only when the determinant underflows.
///
/// ```
/// use orphanfree::{net::lambda_min_lower, Tensor};
/// let lo = lambda_min_lower(&Tensor::new(10.0, 0.0, 1.0)?);
/// assert!(lo <= 1.0 && lo > 0.999_999_999);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn lambda_min_lower(t: &Tensor) -> f64 {
    let [a, b, c] = t.entries().map(|x| Exact::from_f64(x).0);
    let det = Rational::from(&a * &c) - Rational::from(&b * &b);
    let det_lo = round_down(&det).max(0.0);
    (det_lo / lambda_max_upper(t)).next_down().max(0.0)
}

/// A rigorous upper bound of the largest eigenvalue of a tensor `[a, b, c]`, tight to a
/// few ulps: the smaller of `(tr + sqrt(disc)) / 2` and `tr`, with `tr` and
/// `disc = (a - c)^2 + 4 b^2` formed exactly and rounded up, and every later `f64` step
/// rounded up (`f64::sqrt` and the halving are correctly rounded, so one step up each
/// is enough).
pub fn lambda_max_upper(t: &Tensor) -> f64 {
    let [a, b, c] = t.entries().map(|x| Exact::from_f64(x).0);
    let amc = Rational::from(&a - &c);
    let disc = Rational::from(&amc * &amc) + Rational::from(&b * &b) * 4u32;
    let trace_up = round_up(&Rational::from(&a + &c));
    let disc_up = round_up(&disc);
    let root_up = if disc_up > 0.0 { disc_up.sqrt().next_up() } else { 0.0 };
    ((trace_up + root_up).next_up() / 2.0).next_up().min(trace_up)
}

/// Tensors whose entries are at most this large in magnitude admit the static filter of
/// the distance predicates (`predicates::static_filter` derives the bound; the tensor layer
/// only caches it, so that a prepared tensor carries it).
pub const MAX_STATIC_ENTRY: f64 = f64::from_bits((1023 + 240) << 52);

/// `max(a, c) + |b|`, rounded up, when the entries admit the static filter (see
/// [`MAX_STATIC_ENTRY`]).
pub fn static_magnitude(t: &Tensor) -> Option<f64> {
    let [a, b, c] = t.entries();
    (a.abs().max(b.abs()).max(c.abs()) <= MAX_STATIC_ENTRY).then(|| (a.max(c) + b.abs()).next_up())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn determinant_that_rounds_to_zero_is_decided_exactly() {
        // b*b rounds to exactly a*c in f64 but the exact determinant is positive
        let a = 1.0 + f64::EPSILON;
        let b = 1.0 + f64::EPSILON / 2.0 - f64::EPSILON / 2.0; // 1.0
        assert!(Tensor::new(a, b, 1.0).is_ok());
        let b2 = 1.0f64 + f64::EPSILON; // b^2 = 1 + 2e + e^2 > a*c = 1 + e
        assert!(Tensor::new(a, b2, 1.0).is_err());
    }

    /// Tensors for the eigenvalue bounds: anisotropic, isotropic, nearly singular, and
    /// at the ends of the exponent range.
    const SPECTRUM_CASES: [[f64; 3]; 7] = [
        [50.0, 3.0, 1.0],
        [1.0, 0.0, 1.0],
        [2.0, 1.0, 1.0],
        [1.0, 0.0, 1e-20],
        [1e300, 0.0, 1e-300],
        [1e-300, 1e-301, 1e-300],
        [1.0 + f64::EPSILON, 1.0, 1.0],
    ];

    /// `lo <= lambda_min` exactly: `Q - lo I` is positive semidefinite.
    fn below_spectrum(t: &Tensor, lo: f64) -> bool {
        let [a, b, c] = t.entries().map(|x| Exact::from_f64(x).0);
        let lo = Exact::from_f64(lo).0;
        let (a, c) = (Rational::from(&a - &lo), Rational::from(&c - &lo));
        a >= 0 && c >= 0 && Rational::from(&a * &c) >= Rational::from(&b * &b)
    }

    #[test]
    fn lambda_min_lower_is_rigorous_and_at_least_det_over_trace() {
        for [a, b, c] in SPECTRUM_CASES {
            let t = Tensor::new(a, b, c).unwrap();
            let lo = lambda_min_lower(&t);
            assert!(below_spectrum(&t, lo), "{a} {b} {c}: {lo}");
            let det = determinant(&Exact::from_f64(a), &Exact::from_f64(b), &Exact::from_f64(c));
            let det_over_trace = ((det.to_f64().next_down().max(0.0)) / (a + c).next_up())
                .next_down()
                .max(0.0);
            assert!(lo >= det_over_trace, "{a} {b} {c}: {lo} < {det_over_trace}");
        }
    }

    /// `hi >= lambda_max` exactly: `hi I - Q` is positive semidefinite.
    fn above_spectrum(t: &Tensor, hi: f64) -> bool {
        let [a, b, c] = t.entries().map(|x| Exact::from_f64(x).0);
        let hi = Exact::from_f64(hi).0;
        let (a, c) = (Rational::from(&hi - &a), Rational::from(&hi - &c));
        a >= 0 && c >= 0 && Rational::from(&a * &c) >= Rational::from(&b * &b)
    }

    #[test]
    fn lambda_max_upper_is_rigorous_tight_and_at_most_the_trace() {
        for [a, b, c] in SPECTRUM_CASES {
            let t = Tensor::new(a, b, c).unwrap();
            let hi = lambda_max_upper(&t);
            assert!(above_spectrum(&t, hi), "{a} {b} {c}: {hi}");
            assert!(hi <= (a + c).next_up(), "{a} {b} {c}: {hi}");
            // a few ulps above (unless `disc` underflows, as for the 1e-300 tensor, where
            // the trace is the bound): hi shrunk by 2^-50 relative is below the top
            if a > 1e-150 {
                assert!(
                    !above_spectrum(&t, hi * (1.0 - 2f64.powi(-50))),
                    "{a} {b} {c}: {hi} is loose"
                );
            }
        }
    }

    #[test]
    fn eigenvalue_bounds_enclose_the_spectrum() {
        let t = Tensor::new(50.0, 3.0, 1.0).unwrap();
        let (lo, hi) = t.eigenvalue_bounds();
        let mean = 25.5f64;
        let rad = ((50.0f64 - 1.0) * (50.0 - 1.0) / 4.0 + 9.0).sqrt();
        // lo is tight to a few ulps, so it is compared with lambda_min exactly, and
        // with its f64 estimate only to within a relative 1e-12
        assert!(below_spectrum(&t, lo) && (mean - rad) * (1.0 - 1e-12) <= lo && mean - rad <= 1.0);
        assert!(hi >= mean + rad);
    }
}
