//! Segment tests for a sample its site is already proven to own.
//!
//! The walk asks whether `[v, q]` stays in the region of `v` only after proving exactly
//! that `v` is a nearest site of `q`. Along the segment the gap
//! `g_vw(v + t (q - v))` is then nonnegative at both ends: at `t = 0` it is a squared
//! distance to `w`, at `t = 1` the ownership. A quadratic that is nonnegative at both
//! ends of `[0, 1]` can only dip below zero inside, at its vertex, so most competitors
//! are settled by one or two filter signs instead of the six that [`super::ls_segment`]
//! decides for an arbitrary segment.

use super::{ls_segment, same_plain, Along};
use crate::arith::{filter_sign, is_exact_only, Approx, Scalar, Sign};
use crate::metric::TensorAt;

/// Labelle/Shewchuk segments `[v, q]` from one site `v` to a sample `q` it owns, that
/// is `d_v(q) <= d_w(q)` for every competitor `w` (the caller has proven it exactly).
///
/// Along the segment `g_vw(v + t e) = a t^2 + b t + c` with `e = q - v`, `f = v - w`,
/// `a = e^T (Q_w - Q_v) e`, `b = 2 f^T Q_w e` and `c = f^T Q_w f`; `c >= 0` (a squared
/// distance) and `a + b + c >= 0` (the ownership). Such a quadratic is negative
/// somewhere on `[0, 1]` only if all of these hold: `a > 0` (otherwise it is concave
/// and its minimum on `[0, 1]` is at an end), `b < 0` (otherwise it does not decrease
/// from `t = 0` while `a >= 0`), `2a + b > 0` (otherwise the vertex `-b / (2a)` is at
/// or after `1` and the minimum is at `t = 1`) and `b^2 - 4ac > 0` (otherwise the
/// minimum value `(4ac - b^2) / (4a)` is nonnegative). [`LsOwned::along`] tries to
/// refute them one by one with the filter, on the entries of the site tensors as filter
/// inputs (exact, or within a few ulps of an interpolated tensor's exact entries, see
/// `Diagram`'s site entries). If it refutes one, the segment stays; otherwise, and
/// always under [`crate::internals::with_exact_only`], the answer is [`ls_segment`]'s, so
/// the result is the same in every case. When both tensors are the same plain input
/// tensor, `a = 0` identically and the segment stays without any sign. Ties stay
/// (regions are closed), as in [`ls_segment`].
pub(crate) struct LsOwned<'a> {
    v: [f64; 2],
    q: [f64; 2],
    tv: &'a TensorAt,
    /// `e = q - v`.
    e: [Approx; 2],
    /// `e^T Q_v e`.
    ev: Approx,
}

/// `x^T Q y` for a tensor `[a, b, c]`.
#[inline(always)]
fn bilinear(m: &[Approx; 3], x: &[Approx; 2], y: &[Approx; 2]) -> Approx {
    let qy = [
        m[0].mul(&y[0]).add(&m[1].mul(&y[1])),
        m[1].mul(&y[0]).add(&m[2].mul(&y[1])),
    ];
    x[0].mul(&qy[0]).add(&x[1].mul(&qy[1]))
}

#[inline(always)]
fn diff(x: [f64; 2], y: [f64; 2]) -> [Approx; 2] {
    [0, 1].map(|k| Approx::from_f64(x[k]).sub(&Approx::from_f64(y[k])))
}

impl<'a> LsOwned<'a> {
    /// The segment from site `v` (tensor `tv`, entries `mv`) to the sample `q`.
    pub(crate) fn new(v: [f64; 2], q: [f64; 2], tv: &'a TensorAt, mv: &[Approx; 3]) -> LsOwned<'a> {
        let e = diff(q, v);
        let ev = bilinear(mv, &e, &e);
        LsOwned { v, q, tv, e, ev }
    }

    /// [`ls_segment`] for competitor `w` (tensor `tw`, entries `mw`), given that `v`
    /// owns `q`. If `v` does not own `q` the answer may be `Stays` where
    /// [`ls_segment`] would say `Dips(DipAt::Upper)`.
    pub(crate) fn along(&self, w: [f64; 2], tw: &TensorAt, mw: &[Approx; 3]) -> Along {
        if is_exact_only() {
            return ls_segment(self.v, self.q, self.tv, w, tw);
        }
        if same_plain(self.tv, tw) {
            return Along::Stays;
        }
        let at_most_zero = |x: Approx| matches!(filter_sign(|| x), Some(Sign::Negative | Sign::Zero));
        let f = diff(self.v, w);
        // b / 2 = f^T Q_w e
        let half_b = bilinear(mw, &f, &self.e);
        if at_most_zero(half_b.neg()) {
            return Along::Stays;
        }
        let a = bilinear(mw, &self.e, &self.e).sub(&self.ev);
        // (2a + b) / 2 = a + b / 2, and (b^2 - 4ac) / 4 = (b / 2)^2 - ac
        if at_most_zero(a) || at_most_zero(a.add(&half_b)) {
            return Along::Stays;
        }
        let c = bilinear(mw, &f, &f);
        if at_most_zero(half_b.square().sub(&a.mul(&c))) {
            return Along::Stays;
        }
        ls_segment(self.v, self.q, self.tv, w, tw)
    }
}

/// [`super::proven_farther_on_segment`] for many competitors of one segment, with what
/// depends only on the segment formed once.
///
/// With `Q = mid + D`, `|D_kl| <= rad_kl`, the two lower bounds of that function are
/// rewritten exactly: `f^T mid f - |f|^T rad |f| = A f_0^2 + 2 |f_0 f_1| B_s + C f_1^2`
/// with `A = mid_0 - rad_0`, `C = mid_2 - rad_2`, `B_s = s mid_1 - rad_1` and `s` the
/// sign of `f_0 f_1` (exact: a rounded difference has the sign of the exact one), and
/// `f^T mid (f + 2e) - |f|^T rad (|f| + 2|e|) = c + 2 (f . mid e - |f| . rad |e|)`. Both
/// are evaluated with the rigorous filter, so the claim is as rigorous as before; only
/// the rounding differs.
pub(crate) struct FartherOnSegment {
    v: [f64; 2],
    /// `A`, `B_+`, `B_-`, `C`.
    a: Approx,
    b_pos: Approx,
    b_neg: Approx,
    c: Approx,
    /// `mid e` and `rad |e|`.
    mid_e: [Approx; 2],
    rad_e: [Approx; 2],
}

/// A rounded difference and its absolute value (exact: a negation).
#[inline(always)]
fn signed_diff(x: f64, y: f64) -> (Approx, Approx) {
    let d = Approx::from_f64(x).sub(&Approx::from_f64(y));
    (d, if x >= y { d } else { d.neg() })
}

/// `M y` for a symmetric `M = [m0, m1, m2]`.
#[inline(always)]
fn apply(m: &[Approx; 3], y: &[Approx; 2]) -> [Approx; 2] {
    [
        m[0].mul(&y[0]).add(&m[1].mul(&y[1])),
        m[1].mul(&y[0]).add(&m[2].mul(&y[1])),
    ]
}

impl FartherOnSegment {
    /// The segment `[v, q]` under the tensors of `tensors`.
    pub(crate) fn new(tensors: &super::TensorBox, v: [f64; 2], q: [f64; 2]) -> FartherOnSegment {
        let [(ex, exa), (ey, eya)] = [signed_diff(q[0], v[0]), signed_diff(q[1], v[1])];
        let mid = tensors.mid.map(Approx::from_f64);
        let rad = tensors.rad.map(Approx::from_f64);
        FartherOnSegment {
            v,
            a: mid[0].sub(&rad[0]),
            b_pos: mid[1].sub(&rad[1]),
            b_neg: mid[1].neg().sub(&rad[1]),
            c: mid[2].sub(&rad[2]),
            mid_e: apply(&mid, &[ex, ey]),
            rad_e: apply(&rad, &[exa, eya]),
        }
    }

    /// Whether `w` is proven strictly farther than `v` on the whole segment (see
    /// [`super::proven_farther_on_segment`]).
    pub(crate) fn proven(&self, w: [f64; 2]) -> bool {
        let [(fx, fxa), (fy, fya)] = [signed_diff(self.v[0], w[0]), signed_diff(self.v[1], w[1])];
        let same_sign = (self.v[0] >= w[0]) == (self.v[1] >= w[1]);
        let b = if same_sign { &self.b_pos } else { &self.b_neg };
        let at_v = self
            .a
            .mul(&fx.square())
            .add(&fxa.mul(&fya).mul(b).double())
            .add(&self.c.mul(&fy.square()));
        if at_v.certain_sign() != Some(Sign::Positive) {
            return false;
        }
        let cross = fx
            .mul(&self.mid_e[0])
            .add(&fy.mul(&self.mid_e[1]))
            .sub(&fxa.mul(&self.rad_e[0]).add(&fya.mul(&self.rad_e[1])));
        at_v.add(&cross.double()).certain_sign() == Some(Sign::Positive)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::TensorSource;
    use crate::predicates::gap_sign;
    use crate::test_support::{random_tensor, Lcg};

    /// The entries as exact inputs, or (`rounded`) as inputs within an ulp, as an
    /// interpolated tensor's are (exact values are trivially within an ulp).
    fn entries(t: &TensorAt, rounded: bool) -> [Approx; 3] {
        t.exact().n.map(|x| Approx::within_ulps(x.to_f64(), u32::from(rounded)))
    }

    fn tensor(rng: &mut Lcg, ratio: f64) -> TensorAt {
        TensorAt::new(TensorSource::Plain(random_tensor(rng, ratio, 1.0)))
    }

    /// On random owned segments (some with 1-ulp-apart sites and shared tensors) the
    /// one-sided test agrees with the general predicate, and both outcomes occur.
    #[test]
    fn owned_segments_agree_with_the_general_predicate() {
        let mut rng = Lcg(11);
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
            let owned =
                LsOwned::new(v, q, &tv, &entries(&tv, case % 2 == 1)).along(w, &tw, &entries(&tw, case % 2 == 1));
            assert_eq!(owned, general, "case {case}");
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
