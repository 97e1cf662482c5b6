//! Exact oracles written independently of the predicates' sign logic.

use orphanfree::arith::{Approx, Exact, Sign};
use orphanfree::internals::forms::Quadratic;
use rug::Rational;

/// Asserts that an `Approx` value's bound encloses the exact value of the same
/// expression: `|exact - value| <= error_bound`, `lower <= exact <= upper`, and a
/// certain sign is the exact sign.
#[track_caller]
pub fn assert_encloses(what: &str, a: &Approx, e: &Exact) {
    if let Some(s) = a.certain_sign() {
        assert_eq!(
            s,
            e.sign(),
            "{what}: certain sign {s:?}, exact {:?} (value {:?})",
            e.sign(),
            a.value()
        );
    }
    if !a.value().is_finite() {
        assert!(
            a.error_bound().is_none(),
            "{what}: a bound on the non-finite value {:?}",
            a.value()
        );
        return;
    }
    if let Some(bound) = a.error_bound() {
        let err = (e.0.clone() - Rational::from_f64(a.value()).unwrap()).abs();
        assert!(
            err <= Rational::from_f64(bound).unwrap(),
            "{what}: value {:?}, exact {:?}, bound {bound:?} (count {})",
            a.value(),
            e.to_f64(),
            a.error_count()
        );
    }
    if let Some(up) = a.upper() {
        assert!(
            e.0 <= Rational::from_f64(up).unwrap(),
            "{what}: exact {:?} > upper {up:?}",
            e.to_f64()
        );
    }
    if let Some(lo) = a.lower() {
        assert!(
            e.0 >= Rational::from_f64(lo).unwrap(),
            "{what}: exact {:?} < lower {lo:?}",
            e.to_f64()
        );
    }
}

/// The sign of `h(t)` for a rational `t`.
pub fn sign_at(h: &Quadratic<Exact>, t: &Rational) -> Sign {
    h.at_value(&Exact(t.clone())).sign()
}

/// Where an exact quadratic is negative on the closed interval `[lo, hi]` (`lo <= hi`):
/// the first of `lo`, `hi`, the vertex `-b / (2a)` (when `a > 0` and it lies strictly
/// inside) at which `h < 0`, or `None` when `h >= 0` on the whole interval (the minimum
/// of a quadratic on an interval is at an end or at the vertex).
pub fn negative_at(h: &Quadratic<Exact>, lo: &Rational, hi: &Rational) -> Option<NegativeAt> {
    if sign_at(h, lo) == Sign::Negative {
        return Some(NegativeAt::Lower);
    }
    if sign_at(h, hi) == Sign::Negative {
        return Some(NegativeAt::Upper);
    }
    if h.a.sign() == Sign::Positive {
        let vertex = Rational::from(-&h.b.0) / Rational::from(&h.a.0 * 2u32);
        if *lo < vertex && vertex < *hi && sign_at(h, &vertex) == Sign::Negative {
            return Some(NegativeAt::Vertex(vertex));
        }
    }
    None
}

/// Where [`negative_at`] found `h < 0`.
#[derive(Clone, Debug, PartialEq)]
pub enum NegativeAt {
    /// At the lower end.
    Lower,
    /// At the upper end.
    Upper,
    /// At the vertex, strictly inside.
    Vertex(Rational),
}

/// `x` as an exact rational.
pub fn rat(x: f64) -> Rational {
    Rational::from_f64(x).expect("finite inputs only")
}

#[cfg(test)]
mod tests {
    use super::*;
    use orphanfree::arith::Scalar;

    fn h(a: f64, b: f64, c: f64) -> Quadratic<Exact> {
        Quadratic {
            a: Exact::from_f64(a),
            b: Exact::from_f64(b),
            c: Exact::from_f64(c),
        }
    }

    #[test]
    fn negative_at_finds_each_case() {
        let (zero, one) = (Rational::new(), Rational::from(1));
        // t^2 - t + 1/8: vertex 1/2, h(1/2) = -1/8
        assert_eq!(
            negative_at(&h(1.0, -1.0, 0.125), &zero, &one),
            Some(NegativeAt::Vertex(Rational::from((1, 2))))
        );
        // t^2 - t + 1/4 touches zero at 1/2 only: stays (closed regions)
        assert_eq!(negative_at(&h(1.0, -1.0, 0.25), &zero, &one), None);
        assert_eq!(negative_at(&h(0.0, 1.0, -0.5), &zero, &one), Some(NegativeAt::Lower));
        assert_eq!(negative_at(&h(0.0, -1.0, 0.5), &zero, &one), Some(NegativeAt::Upper));
        // t^2 - t + 3/16 is negative at its vertex 1/2, outside [0, 1/4], and 0 at 1/4
        assert_eq!(negative_at(&h(1.0, -1.0, 0.1875), &zero, &Rational::from((1, 4))), None);
        assert_eq!(
            negative_at(&h(1.0, -1.0, 0.1875), &zero, &one),
            Some(NegativeAt::Vertex(Rational::from((1, 2))))
        );
    }

    #[test]
    #[should_panic(expected = "bound")]
    fn a_bound_that_misses_the_exact_value_is_caught() {
        // a leaf has bound 0: claiming it equals another value must fail
        assert_encloses("test", &Approx::from_f64(0.1), &Exact::from_f64(0.2));
    }
}
