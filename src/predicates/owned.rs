//! Segment tests for a sample its site is already proven to own.
//!
//! The walk asks whether `[v, q]` stays in the region of `v` only after proving exactly
//! that `v` is a nearest site of `q`. Along the segment the gap
//! `g_vw(v + t (q - v))` is then nonnegative at both ends: at `t = 0` it is a squared
//! distance to `w`, at `t = 1` the ownership. A quadratic that is nonnegative at both
//! ends of `[0, 1]` can only dip below zero inside, at its vertex, so most competitors
//! are settled by one or two filter signs instead of the six that [`super::ls_segment`]
//! decides for an arbitrary segment.

use super::forms::{ls_along, Quadratic};
use super::{ls_segment, same_plain, Along};
use crate::arith::{filter_sign, is_exact_only, Approx, Scalar, Sign};
use crate::metric::{lift2, TensorAt};

/// Labelle/Shewchuk: [`ls_segment`] for a sample `q` owned by `v`, that is
/// `d_v(q) <= d_w(q)` (the caller has proven it exactly).
///
/// With `h(t) = a t^2 + b t + c` a positive multiple of `g_vw(v + t (q - v))`
/// ([`super::forms::ls_along`]), `h(0) = c >= 0` and `h(1) >= 0`. Then `h < 0` somewhere
/// on `[0, 1]` only if all of these hold: `a > 0` (otherwise `h` is concave and its
/// minimum is at an end), `b < 0` (otherwise `h` does not decrease from `t = 0` while
/// `a >= 0`), `2a + b > 0` (otherwise the vertex `-b / (2a)` is at or after `1` and the
/// minimum on `[0, 1]` is `h(1)`) and `b^2 - 4ac > 0` (otherwise the minimum `h` takes
/// is `(4ac - b^2) / (4a) >= 0`). The filter tries to refute them one by one; if it
/// refutes one, the segment stays. Otherwise, and always under
/// [`crate::arith::with_exact_only`], the answer is [`ls_segment`]'s, so the result is
/// the same in every case. When both tensors are the same plain input tensor, `a = 0`
/// identically and the segment stays without any sign.
///
/// Ties stay (regions are closed), as in [`ls_segment`]. If `q` is not owned by `v`
/// the answer may be `Stays` where [`ls_segment`] would say `Dips(DipAt::Upper)`.
pub(crate) fn ls_segment_owned(v: [f64; 2], q: [f64; 2], tv: &TensorAt, w: [f64; 2], tw: &TensorAt) -> Along {
    if is_exact_only() {
        return ls_segment(v, q, tv, w, tw);
    }
    if same_plain(tv, tw) {
        return Along::Stays;
    }
    let h: Quadratic<Approx> = ls_along(&lift2(v), &lift2(q), &tv.fast, &lift2(w), &tw.fast, false);
    let at_most_zero = |x: Approx| matches!(filter_sign(|| x), Some(Sign::Negative | Sign::Zero));
    let refuted = at_most_zero(h.b.neg())
        || at_most_zero(h.a)
        || at_most_zero(h.a.double().add(&h.b))
        || at_most_zero(h.discriminant());
    if refuted {
        Along::Stays
    } else {
        ls_segment(v, q, tv, w, tw)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::{Tensor, TensorSource};
    use crate::predicates::gap_sign;
    use crate::samples::SplitMix64;

    fn tensor(rng: &mut SplitMix64, ratio: f64) -> TensorAt {
        let (l1, l2, th) = (
            1.0 + ratio * rng.next_unit(),
            1.0 + rng.next_unit(),
            3.2 * rng.next_unit(),
        );
        let (c, s) = (th.cos(), th.sin());
        let t = Tensor::new(l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c).unwrap();
        TensorAt::new(TensorSource::Plain(t))
    }

    /// On random owned segments (some with 1-ulp-apart sites and shared tensors) the
    /// one-sided test agrees with the general predicate, and both outcomes occur.
    #[test]
    fn owned_segments_agree_with_the_general_predicate() {
        let mut rng = SplitMix64(11);
        let (mut dips, mut stays) = (0, 0);
        for case in 0..20_000 {
            let ratio = [1.0, 10.0, 1000.0][case % 3];
            let (tv, tw) = (tensor(&mut rng, ratio), tensor(&mut rng, ratio));
            let tw = if case % 7 == 0 { tv.clone() } else { tw };
            let v = [rng.next_unit(), rng.next_unit()];
            let w = if case % 11 == 0 {
                [v[0].next_up(), v[1]]
            } else {
                [rng.next_unit(), rng.next_unit()]
            };
            let q = [rng.next_unit(), rng.next_unit()];
            // the precondition: v is at least as close to q as w is
            if gap_sign(q, v, &tv, w, &tw) == Sign::Negative {
                continue;
            }
            let general = ls_segment(v, q, &tv, w, &tw);
            assert_eq!(ls_segment_owned(v, q, &tv, w, &tw), general, "case {case}");
            match general {
                Along::Stays => stays += 1,
                Along::Dips(_) => dips += 1,
            }
        }
        assert!(
            dips > 500 && stays > 5000,
            "both outcomes must occur: {dips} dips, {stays} stays"
        );
    }
}
