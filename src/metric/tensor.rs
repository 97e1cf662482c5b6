//! Symmetric positive definite 2x2 tensors.

use crate::arith::{decide, Approx, Exact, Scalar, Sign};
use crate::error::{check_finite, InputError};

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

    /// Rigorous bounds `(lo, hi)` with `0 <= lo <= lambda_min` and `lambda_max <= hi`.
    ///
    /// `lo = det / trace` (since `lambda_max <= trace`), rounded down; `hi = trace`,
    /// rounded up. `lo` may be 0 when the determinant underflows; callers treat that
    /// as "no pruning".
    pub fn eigenvalue_bounds(&self) -> (f64, f64) {
        let det = determinant(
            &Exact::from_f64(self.a),
            &Exact::from_f64(self.b),
            &Exact::from_f64(self.c),
        );
        let trace_hi = (self.a + self.c).next_up();
        // to_f64 rounds to nearest, so one step down is a lower bound
        let det_lo = det.to_f64().next_down().max(0.0);
        let lo = (det_lo / trace_hi).next_down().max(0.0);
        (lo, trace_hi)
    }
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

    #[test]
    fn eigenvalue_bounds_enclose_the_spectrum() {
        let t = Tensor::new(50.0, 3.0, 1.0).unwrap();
        let (lo, hi) = t.eigenvalue_bounds();
        let mean = 25.5f64;
        let rad = ((50.0f64 - 1.0) * (50.0 - 1.0) / 4.0 + 9.0).sqrt();
        assert!(lo <= mean - rad && mean - rad <= 1.0);
        assert!(hi >= mean + rad);
    }
}
