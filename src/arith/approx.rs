//! `f64` evaluation with a rigorous, dynamically tracked error bound.
//!
//! # The bound
//!
//! An [`Approx`] holds the computed value `v`, the computed *permanent* `m` (the same
//! expression evaluated on absolute values with every `-` replaced by `+`) and an
//! *error count* `k`. Writing `u = 2^-53` (unit roundoff, round to nearest) and `P`
//! for the exact permanent, standard forward error analysis (Higham, *Accuracy and
//! Stability of Numerical Algorithms*, section 3.1) gives, when no product underflows,
//!
//! ```text
//! |v - exact| <= gamma_k * P,   gamma_k = k u / (1 - k u),
//! ```
//!
//! where `k` counts the rounding factors `(1 + delta)` that can accumulate on one
//! monomial of the expanded expression: inputs have `k = 0`, a sum has
//! `max(k_a, k_b) + 1` and a product `k_a + k_b + 1`. The computed permanent rounds
//! too: `m >= P (1 - u)^k`, so `|v - exact| <= k u / (1 - 2 k u) * m <= k u (1 + 4 k u) m`
//! for `2 k u <= 1/2`. [`Approx::certain_sign`] evaluates `(k u * m) * (1 + 8 k u)`; its
//! own three roundings lose at most a factor `(1 - u)^3 >= 1 - 3u`, and
//! `(1 + 8ku)(1 - 3u) >= 1 + 4ku` for `k >= 1`, so the bound is rigorous.
//!
//! # Underflow and overflow
//!
//! Sums never underflow inexactly (a subnormal sum is exact). A product can: its
//! error is then at most `2^-1075` in absolute value. Products whose computed permanent
//! is below `2^-969` (and not exactly zero) poison the bound (it becomes infinite, so
//! the sign is uncertain and the exact stage decides). Above that threshold
//! `2^-1075 <= u^2 m`, which is covered by counting every product as two roundings
//! (`k_a + k_b + 2`). A permanent of exactly zero means every input below it was zero,
//! so the value is exactly zero. Overflow makes `m` infinite (rounding is monotone, so
//! `|v| <= m` holds throughout) and a NaN value fails every comparison: both give
//! "uncertain", never a sign.

use super::{Scalar, Sign};

/// Unit roundoff of `f64` with round to nearest: `2^-53`.
pub const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Products whose permanent is smaller than this (and nonzero) make the bound infinite:
/// `2^-969 = 2^-1022 * 2^53`, so that an underflowed product's absolute error
/// `2^-1075` is at most `u^2` times its permanent.
pub const MIN_PRODUCT_PERMANENT: f64 = f64::from_bits((1023 - 969) << 52);

/// An `f64` value with a rigorous bound on its distance to the exact value of the
/// expression that produced it. See the module docs for the derivation.
///
/// The value and the permanent are kept as a pair `[value, permanent]` and every
/// operation acts on both lanes the same way, which the compiler turns into one SSE2
/// vector operation: the bound costs little next to the plain `f64` evaluation.
#[derive(Clone, Copy, Debug)]
pub struct Approx {
    /// `[value, permanent]`.
    vm: [f64; 2],
    count: u32,
}

/// Negates the value lane and keeps the permanent lane (both exact).
const NEG_VALUE: [f64; 2] = [-1.0, 1.0];

#[inline(always)]
fn lanes_add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

#[inline(always)]
fn lanes_mul(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0], a[1] * b[1]]
}

impl Approx {
    /// The computed (rounded) value.
    pub fn value(&self) -> f64 {
        self.vm[0]
    }

    #[inline(always)]
    fn permanent(&self) -> f64 {
        self.vm[1]
    }

    /// A rigorous upper bound on `|computed - exact|`, or `None` when the bound is not
    /// available (overflow, or a product too close to underflow).
    #[inline(always)]
    pub fn error_bound(&self) -> Option<f64> {
        let m = self.permanent();
        if m == 0.0 {
            return Some(0.0);
        }
        if !m.is_finite() || m < MIN_PRODUCT_PERMANENT {
            return None;
        }
        let ku = self.count as f64 * UNIT_ROUNDOFF;
        let bound = (ku * m) * (1.0 + 8.0 * ku);
        bound.is_finite().then_some(bound)
    }

    /// The sign of the exact value if the bound certifies it, `None` otherwise.
    ///
    /// Never returns `Some(Sign::Zero)` unless the value is zero with no possible
    /// error (every input of the expression was zero).
    #[inline(always)]
    pub fn certain_sign(&self) -> Option<Sign> {
        if self.permanent() == 0.0 {
            return Some(Sign::Zero);
        }
        let bound = self.error_bound()?;
        if self.value() > bound {
            Some(Sign::Positive)
        } else if self.value() < -bound {
            Some(Sign::Negative)
        } else {
            None
        }
    }

    /// A rigorous upper bound of the exact value, if available.
    pub fn upper(&self) -> Option<f64> {
        let e = self.error_bound()?;
        let up = (self.value() + e).next_up();
        up.is_finite().then_some(up)
    }

    /// A rigorous lower bound of the exact value, if available.
    pub fn lower(&self) -> Option<f64> {
        let e = self.error_bound()?;
        let lo = (self.value() - e).next_down();
        lo.is_finite().then_some(lo)
    }

    /// The error count `k` (tests read it to check the bookkeeping).
    pub fn error_count(&self) -> u32 {
        self.count
    }
}

impl Approx {
    /// An input standing for an exact value `X` within `ulps` ulps of `x`:
    /// `|X - x| <= ulps * ulp(x)`, with `ulp(x)` the spacing of `f64`s at `|x|`. With
    /// `ulps = 0` it is `x` itself (error count 0). Otherwise `x` must be normal; then
    /// `|X - x| <= 2 k u |x| <= 2 k u (|X| + |X - x|)` for `k = ulps`, so
    /// `|X - x| <= (2k + 1) u |X|` while `2ku <= 1/(2k + 1)`, which `2k + 2` rounding
    /// factors cover (`(1 - u)^(2k+2) <= 1 - (2k + 1) u` there): error count `2k + 2`.
    /// When `x` is not exact and is infinite or below [`MIN_PRODUCT_PERMANENT`] in
    /// magnitude (where bounds are unavailable anyway), or `ulps` exceeds 2^20, the bound
    /// is unavailable (every sign built on it is uncertain).
    pub(crate) fn within_ulps(x: f64, ulps: u32) -> Approx {
        if ulps == 0 {
            Approx::from_f64(x)
        } else {
            let usable = x.is_normal() && x.abs() >= MIN_PRODUCT_PERMANENT && ulps <= 1 << 20;
            Approx {
                vm: [x, if usable { x.abs() } else { f64::INFINITY }],
                count: 2 * ulps + 2,
            }
        }
    }
}

/// The permanent of a product below [`MIN_PRODUCT_PERMANENT`]: exactly zero when a
/// factor is exactly zero, otherwise infinite (the bound is unavailable).
#[cold]
#[inline(never)]
fn near_underflow(a: f64, b: f64, product: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        product
    } else {
        f64::INFINITY
    }
}

impl Approx {
    /// A sum or difference. When both operands are exact (error count 0) the result is
    /// the exact `a ± b` times one rounding factor, so its own magnitude serves as the
    /// permanent (`|exact| <= |computed| / (1 - u)`, covered by the count of 1): bounds
    /// are then relative to coordinate *differences*, not to coordinates.
    #[inline(always)]
    fn sum(self, rhs: Approx, vm: [f64; 2]) -> Approx {
        if self.count == 0 && rhs.count == 0 {
            Approx {
                vm: [vm[0], vm[0].abs()],
                count: 1,
            }
        } else {
            Approx {
                vm,
                count: self.count.max(rhs.count) + 1,
            }
        }
    }
}

impl Scalar for Approx {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Approx {
            vm: [x, x.abs()],
            count: 0,
        }
    }

    #[inline(always)]
    fn add(&self, rhs: &Self) -> Self {
        self.sum(*rhs, lanes_add(self.vm, rhs.vm))
    }

    #[inline(always)]
    fn sub(&self, rhs: &Self) -> Self {
        self.sum(*rhs, lanes_add(self.vm, lanes_mul(rhs.vm, NEG_VALUE)))
    }

    #[inline(always)]
    fn mul(&self, rhs: &Self) -> Self {
        let mut vm = lanes_mul(self.vm, rhs.vm);
        if vm[1] < MIN_PRODUCT_PERMANENT {
            vm[1] = near_underflow(self.vm[1], rhs.vm[1], vm[1]);
        }
        Approx {
            vm,
            count: self.count + rhs.count + 2,
        }
    }

    #[inline(always)]
    fn neg(&self) -> Self {
        Approx {
            vm: lanes_mul(self.vm, NEG_VALUE),
            count: self.count,
        }
    }

    #[inline(always)]
    fn double(&self) -> Self {
        Approx {
            vm: lanes_mul(self.vm, [2.0, 2.0]),
            count: self.count,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_product_permanent_is_two_to_minus_969() {
        assert_eq!(MIN_PRODUCT_PERMANENT, 2f64.powi(-969));
        // an underflowed product errs by at most half the smallest subnormal, which is
        // u^2 times the threshold
        assert_eq!(
            2f64.powi(-1074) / 2.0,
            UNIT_ROUNDOFF * UNIT_ROUNDOFF * MIN_PRODUCT_PERMANENT
        );
    }

    /// An input within `k` ulps encloses its exact value, alone and in products and sums,
    /// at the worst place: `X` exactly `k` ulps from `x`, at binade edges too.
    #[test]
    fn leaves_within_ulps_enclose_their_exact_values() {
        use crate::arith::Exact;
        use rug::Rational;
        // an unavailable bound (an underflowed product) claims nothing
        let encloses = |a: &Approx, exact: &Rational| {
            a.error_bound().is_none_or(|e| {
                let diff = (exact - Exact::from_f64(a.value()).0).abs();
                diff <= Exact::from_f64(e).0
            })
        };
        for x in [1.0, 1.5, 2.0f64.next_down(), 3.0e-290, -7.25e200, 1.0 / 3.0] {
            for k in [1u32, 2, 7, 1000] {
                let ulp = x.abs().next_up() - x.abs();
                for sign in [-1.0, 1.0] {
                    // X = x + sign k ulp, exactly
                    let exact = Exact::from_f64(x).0 + Exact::from_f64(sign * ulp).0 * k;
                    let input = Approx::within_ulps(x, k);
                    assert!(
                        input.error_bound().is_some() && encloses(&input, &exact),
                        "{x} {k} {sign}"
                    );
                    let y = Approx::from_f64(0.75);
                    let prod = input.mul(&input).add(&y);
                    let exact_prod = Rational::from(&exact * &exact) + Exact::from_f64(0.75).0;
                    assert!(encloses(&prod, &exact_prod), "{x} {k} {sign}");
                }
            }
        }
        assert!(Approx::within_ulps(1e-310, 1).error_bound().is_none());
        assert!(Approx::within_ulps(3e-300, 1).error_bound().is_none());
        assert!(Approx::within_ulps(0.0, 1).error_bound().is_none());
        assert_eq!(Approx::within_ulps(0.0, 0).certain_sign(), Some(Sign::Zero));
    }

    #[test]
    fn unit_roundoff_is_two_to_minus_53() {
        assert_eq!(UNIT_ROUNDOFF, 2f64.powi(-53));
        let one = std::hint::black_box(1.0f64);
        assert_eq!(one + UNIT_ROUNDOFF, 1.0);
        assert!(one + 2.0 * UNIT_ROUNDOFF > 1.0);
    }

    #[test]
    fn cancellation_is_uncertain_not_zero() {
        let a = Approx::from_f64(0.1);
        let b = Approx::from_f64(0.3);
        let three = Approx::from_f64(3.0);
        // 3 * 0.1 - 0.3 is a tiny nonzero number in exact arithmetic; the filter
        // must not claim its sign is zero
        let d = three.mul(&a).sub(&b);
        assert_ne!(d.certain_sign(), Some(Sign::Zero));
    }

    #[test]
    fn exact_zero_leaves_are_certain_zero() {
        let z = Approx::from_f64(0.0);
        let x = Approx::from_f64(1e300);
        assert_eq!(z.mul(&x).add(&z).certain_sign(), Some(Sign::Zero));
    }

    #[test]
    fn underflowing_product_is_uncertain() {
        let t = Approx::from_f64(1e-200);
        assert_eq!(t.mul(&t).certain_sign(), None);
    }

    fn edge_values() -> Vec<f64> {
        let tiny = f64::from_bits(1);
        let mut v = vec![
            0.0,
            tiny,
            5.0 * tiny,
            f64::MIN_POSITIVE,
            MIN_PRODUCT_PERMANENT,
            1e-160,
            0.1,
            1.0,
            3.0,
            1e160,
            2f64.powi(1023),
            f64::MAX,
        ];
        let negatives: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(negatives);
        v
    }

    fn exact_sign(r: &rug::Rational) -> Sign {
        match r.cmp0() {
            std::cmp::Ordering::Less => Sign::Negative,
            std::cmp::Ordering::Equal => Sign::Zero,
            std::cmp::Ordering::Greater => Sign::Positive,
        }
    }

    /// A claimed sign must be the exact one, and claimed bounds must enclose the exact
    /// value, for every operation at the overflow and underflow boundaries.
    #[test]
    fn signs_and_bounds_are_rigorous_at_overflow_and_underflow() {
        use rug::Rational;
        let v = edge_values();
        let r = |x: f64| Rational::from_f64(x).expect("finite");
        let check = |what: &str, a: Approx, exact: Rational| {
            if let Some(s) = a.certain_sign() {
                assert_eq!(s, exact_sign(&exact), "{what}: {a:?}");
            }
            if let Some(hi) = a.upper() {
                assert!(r(hi) >= exact, "{what}: upper {hi} below the exact value");
            }
            if let Some(lo) = a.lower() {
                assert!(r(lo) <= exact, "{what}: lower {lo} above the exact value");
            }
        };
        for &x in &v {
            for &y in &v {
                let (a, b) = (Approx::from_f64(x), Approx::from_f64(y));
                let (ra, rb) = (r(x), r(y));
                check("a + b", a.add(&b), Rational::from(&ra + &rb));
                check("a - b", a.sub(&b), Rational::from(&ra - &rb));
                check("a * b", a.mul(&b), Rational::from(&ra * &rb));
                check("2(a * b)", a.mul(&b).double(), Rational::from(&ra * &rb) * 2u32);
                check("-(a - b)", a.sub(&b).neg(), Rational::from(&rb - &ra));
                for &z in &[0.5, -3.0, 1e-300, 2f64.powi(1000)] {
                    let (c, rc) = (Approx::from_f64(z), r(z));
                    let exact = Rational::from(&ra * &rb) - Rational::from(&rc * &rc);
                    check("a b - c c", a.mul(&b).sub(&c.mul(&c)), exact);
                    let exact = Rational::from(&ra + &rb) * &rc;
                    check("(a + b) c", a.add(&b).mul(&c), exact);
                    let exact = Rational::from(&ra - &rc) * Rational::from(&rb - &rc) * 2u32;
                    check("2 (a - c)(b - c)", a.sub(&c).mul(&b.sub(&c)).double(), exact);
                }
            }
        }
    }

    #[test]
    fn overflow_is_uncertain() {
        let t = Approx::from_f64(1e200);
        assert_eq!(t.mul(&t).certain_sign(), None);
        assert_eq!(t.mul(&t).sub(&t.mul(&t)).certain_sign(), None);
    }
}
