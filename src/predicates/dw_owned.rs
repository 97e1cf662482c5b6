//! The Du/Wang segment test inside one piecewise-linear triangle, for a sample its
//! site is already proven to own.
//!
//! When the site `v` and the sample `q` lie in one closed mesh triangle `T`, so does the
//! whole segment `[v, q]` (a triangle is convex), and the metric along it is `T`'s affine
//! interpolant: `Q(v + t e) = Q(v) + t D` with `e = q - v` and `D = Q(q) - Q(v)`, both
//! tensors `T`'s interpolation at the end points. With `f = v - w`, the Du/Wang gap is
//! `g_vw(p) = (p - w)^T Q(p) (p - w) - (p - v)^T Q(p) (p - v) = f^T Q(p) (2p - v - w)`,
//! and `2p - v - w = f + 2t e`, so along the segment
//!
//! ```text
//! g(t) = f^T (Q(v) + t D) (f + 2t e) = c + b t + a t^2,
//! c = f^T Q(v) f,   b = 2 f^T Q(v) e + f^T D f,   a = 2 f^T D e.
//! ```
//!
//! `g(0) = c > 0` (`Q(v)` is positive definite and `w != v`), and `g(1) >= 0` because `v`
//! owns `q` under `Q(q)`, the one tensor of a piecewise-linear field at `q` (the field is
//! continuous). As for Labelle/Shewchuk (see `owned.rs`), a quadratic nonnegative at both
//! ends of `[0, 1]` is negative somewhere on `[0, 1]` only if all of `a > 0`, `b < 0`,
//! `2a + b > 0` and `b^2 - 4ac > 0` hold: with `a <= 0` it is concave and its minimum is
//! at an end; with `b >= 0` and `a > 0` it increases on `[0, 1]`; with `2a + b <= 0` and
//! `a > 0` its vertex `-b / (2a)` is at or after 1, so it decreases to `g(1)`; and with
//! `b^2 - 4ac <= 0` and `a > 0` its minimum value `(4ac - b^2) / (4a)` is nonnegative.
//! [`DwOwned::stays`] tries to refute one of the four with the filter; refuting one
//! proves `g >= 0` on the closed segment.
//!
//! Together the four imply `a > c`: `b < 0 < 2a + b` gives `|b| < 2a`, so
//! `4a^2 > b^2 > 4ac` and `a > c`. With `lambda` a lower bound of the smallest
//! eigenvalue of `Q(v)`, `c >= lambda |f|^2`, and `a <= 2 |D|_F |f| |e|` (the Frobenius
//! norm bounds the spectral one), so a dip needs `lambda |f|^2 < 2 |D|_F |f| |e|`, that
//! is `lambda |f|^2 < u = 4 |D|_F^2 |e|^2 / lambda`. [`DwOwned::reach`] bounds `u` from
//! above, so every competitor `w` with `lambda |v - w|^2 >= u` stays without a test. For
//! a short segment `|D|_F` is of the order of the field's gradient times `|e|`, so only
//! sites within about `|e|^2` of `v` remain, usually none.
//!
//! The tensors are interpolated rationals `N / den` with one denominator for both ends,
//! `den = 2 area(T) > 0` ([`crate::metric::interpolate`] on `T`). Multiplying `Q(v)` and
//! `D` by `den` multiplies `a`, `b`, `c` and `2a + b` by `den` and `b^2 - 4ac` by `den^2`,
//! which changes no sign, so the test runs on the numerators `N(v)` and
//! `N(q) - N(v)` as the filter evaluates them (rigorous [`Approx`] values of the exact
//! polynomials), with no division.

use crate::arith::{filter_sign, is_exact_only, step_down, step_up, Approx, Scalar, Sign};

/// A Du/Wang segment `[v, q]` inside one closed piecewise-linear triangle, from a site
/// `v` to a sample `q` it owns (the caller has proven both exactly). See the module docs;
/// below, `Q(v)` and `D` stand for their multiples by the common denominator.
pub(crate) struct DwOwned {
    v: [f64; 2],
    /// `Q(v)`.
    qv: [Approx; 3],
    /// `D = Q(q) - Q(v)`.
    d: [Approx; 3],
    /// `Q(v) e`.
    qv_e: [Approx; 2],
    /// `D e`.
    d_e: [Approx; 2],
}

/// `M y` for a symmetric `M = [m0, m1, m2]`.
#[inline(always)]
fn apply(m: &[Approx; 3], y: &[Approx; 2]) -> [Approx; 2] {
    [
        m[0].mul(&y[0]).add(&m[1].mul(&y[1])),
        m[1].mul(&y[0]).add(&m[2].mul(&y[1])),
    ]
}

#[inline(always)]
fn dot(x: &[Approx; 2], y: &[Approx; 2]) -> Approx {
    x[0].mul(&y[0]).add(&x[1].mul(&y[1]))
}

#[inline(always)]
fn diff(x: [f64; 2], y: [f64; 2]) -> [Approx; 2] {
    [0, 1].map(|k| Approx::from_f64(x[k]).sub(&Approx::from_f64(y[k])))
}

impl DwOwned {
    /// The segment from `v` to `q`, with `nv` and `nq` the filter's values of the
    /// numerators `N(v)` and `N(q)` of the metric at `v` and at `q`, the interpolation
    /// on one closed triangle holding both points over its denominator.
    pub(crate) fn new(v: [f64; 2], q: [f64; 2], nv: &[Approx; 3], nq: &[Approx; 3]) -> DwOwned {
        let e = diff(q, v);
        let d = [0, 1, 2].map(|k| nq[k].sub(&nv[k]));
        DwOwned {
            v,
            qv: *nv,
            d,
            qv_e: apply(nv, &e),
            d_e: apply(&d, &e),
        }
    }

    /// An upper bound `u` of `4 |D|_F^2 |e|^2 / lambda` (see the module docs; `D` here
    /// is the tensor difference itself, the numerators' difference over `den`), given
    /// the filter's value of the common denominator `den` and `lambda_lo > 0`, a lower
    /// bound of the smallest eigenvalue of `Q(v)`: every competitor `w` with
    /// `lambda_lo |v - w|^2 >= u` stays on the segment. Computed with outward rounding
    /// from the filter's rigorous enclosures; infinite when they are unavailable or
    /// `den` is not proven positive (then nothing is excluded).
    pub(crate) fn reach(&self, q: [f64; 2], den: &Approx, lambda_lo: f64) -> f64 {
        // Rounding: for nonnegative `x`, `y` bounding exact values from above, the exact
        // `x + y` and `x * y` are at most the rounded result plus half its spacing (also
        // for subnormal results), so at most the next `f64` up; likewise `x / y` for `y`
        // a positive lower bound, and `step_down` of a rounded product of positive lower
        // bounds is a lower bound. A NaN or infinite step makes `u` infinite.
        let up = step_up;
        let abs_upper = |x: &Approx| x.error_bound().map_or(f64::INFINITY, |err| up(x.value().abs() + err));
        // |N(q) - N(v)|_F^2 = d0^2 + 2 d1^2 + d2^2 (the factor 2 is exact)
        let [d0, d1, d2] = self.d.each_ref().map(abs_upper);
        let frobenius2 = up(up(up(d0 * d0) + 2.0 * up(d1 * d1)) + up(d2 * d2));
        // |e_k| is at most the next f64 above the rounded |q_k - v_k|
        let [ex, ey] = [0, 1].map(|k| up((q[k] - self.v[k]).abs()));
        let e2 = up(up(ex * ex) + up(ey * ey));
        let den_lo = den.error_bound().map_or(0.0, |err| step_down(den.value() - err));
        let denominator = step_down(step_down(den_lo * den_lo) * lambda_lo);
        let u = up(up(4.0 * up(frobenius2 * e2)) / denominator);
        if den_lo > 0.0 && lambda_lo > 0.0 && denominator > 0.0 && u.is_finite() {
            u
        } else {
            f64::INFINITY
        }
    }

    /// `true` when it is proven that `g_vw >= 0` on the whole closed segment, that is
    /// `w` is nowhere on it strictly closer than `v`; `false` means "not proven" (and
    /// always under [`crate::internals::with_exact_only`]), to be decided by the general
    /// predicate. Relies on `v` owning `q` (see the module docs).
    pub(crate) fn stays(&self, w: [f64; 2]) -> bool {
        if is_exact_only() {
            return false;
        }
        let at_most_zero = |x: Approx| matches!(filter_sign(|| x), Some(Sign::Negative | Sign::Zero));
        let f = diff(self.v, w);
        // a / 2 = f^T D e
        let half_a = dot(&f, &self.d_e);
        if at_most_zero(half_a) {
            return true;
        }
        // b = 2 f^T Q(v) e + f^T D f
        let b = dot(&f, &self.qv_e).double().add(&dot(&f, &apply(&self.d, &f)));
        if at_most_zero(b.neg()) {
            return true;
        }
        // 2a + b = 4 (a / 2) + b
        if at_most_zero(half_a.double().double().add(&b)) {
            return true;
        }
        // b^2 - 4ac = b^2 - 8 (a / 2) c
        let c = dot(&f, &apply(&self.qv, &f));
        at_most_zero(b.square().sub(&half_a.mul(&c).double().double().double()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::Interval;
    use crate::metric::{interpolate, lift2, LinearElement, Tensor, TensorAt, TensorSource};
    use crate::predicates::{
        dw_piece, dw_quadratic_exact, gap_sign_shared, orientation, Along, AlongSource, AlongTensor, ParamSource,
    };
    use crate::test_support::{random_tensor, Lcg};

    fn tensor(rng: &mut Lcg, ratio: f64) -> Tensor {
        random_tensor(rng, ratio, 1.0)
    }

    /// A random point of the closed triangle (kept only if it is in it exactly).
    fn point_in(rng: &mut Lcg, corners: &[[f64; 2]; 3]) -> Option<[f64; 2]> {
        let (mut r, mut s) = (rng.next_unit(), rng.next_unit());
        if r + s > 1.0 {
            (r, s) = (1.0 - r, 1.0 - s);
        }
        let [a, b, c] = *corners;
        let p = [0, 1].map(|k| a[k] + r * (b[k] - a[k]) + s * (c[k] - a[k]));
        (0..3)
            .all(|k| orientation(corners[k], corners[(k + 1) % 3], p) != Sign::Negative)
            .then_some(p)
    }

    /// On random piecewise-linear triangles with anisotropic corner tensors (eigenvalue
    /// ratio up to 1000), random `v` and `q` in the triangle and random competitors `w`
    /// that do not take `q` from `v` (decided exactly): whenever the one-sided test
    /// proves the segment stays, or the competitor is beyond [`DwOwned::reach`], the
    /// exact piece predicate agrees, and every dip it finds has `a > c` exactly (the
    /// lemma behind the reach, which is loose: in these cases dips come no nearer than
    /// about 1/60 of `u`, so the lemma is what checks it closely). Dips, proven stays
    /// and competitors beyond reach must all occur.
    #[test]
    fn a_proven_stay_never_hides_a_dip() {
        let mut rng = Lcg(23);
        let (mut dips, mut proven, mut beyond_reach, mut undecided) = (0, 0, 0, 0);
        for case in 0..100_000 {
            let ratio = [1.0, 30.0, 1000.0][case % 3];
            let corners = {
                let mut c = [0; 3].map(|_| [rng.next_unit(), rng.next_unit()]);
                match orientation(c[0], c[1], c[2]) {
                    Sign::Zero => continue,
                    Sign::Negative => c.swap(1, 2),
                    Sign::Positive => {}
                }
                c
            };
            let tensors = [0; 3].map(|_| tensor(&mut rng, ratio));
            let (Some(v), Some(q)) = (point_in(&mut rng, &corners), point_in(&mut rng, &corners)) else {
                continue;
            };
            if v == q {
                continue;
            }
            let element = LinearElement { corners, tensors };
            let at = |p: [f64; 2]| TensorAt::new(TensorSource::Interpolated { element, at: p });
            let tq = at(q);
            // competitors near the segment, some very near
            let scale = [1.0, 0.1, 0.01][case % 3 / 2 + case % 2];
            let w = [0, 1].map(|k| v[k] + (q[k] - v[k]) * 2.0 * rng.next_unit() + scale * (rng.next_unit() - 0.5));
            if w == v || gap_sign_shared(q, v, w, &tq) == Sign::Negative {
                // v must own q against w
                continue;
            }
            let piece = AlongTensor::new(AlongSource::Linear { element, v, q });
            let general = dw_piece(v, q, w, &piece, &ParamSource::Zero, &ParamSource::One);
            let n = |p: [f64; 2]| interpolate::<Approx>(&corners, &tensors, &lift2(p));
            let (nv, nq) = (n(v), n(q));
            let owned = DwOwned::new(v, q, &nv.n, &nq.n);
            // the reach: lambda_lo |v - w|^2 >= u proves the stay (checked in Interval
            // arithmetic, rounded against the claim)
            let lambda_lo = tensors
                .iter()
                .map(crate::metric::lambda_min_lower)
                .fold(f64::INFINITY, f64::min);
            let u = owned.reach(q, nv.den.as_ref().unwrap(), lambda_lo);
            let f2 = [0, 1].map(|k| Interval::difference(v[k], w[k]).square_range());
            let beyond = f2[0].add(&f2[1]).scale(lambda_lo).lo() >= u;
            let fast = owned.stays(w);
            if fast || beyond {
                let what = if fast { "stays" } else { "reach" };
                assert_eq!(
                    general,
                    Along::Stays,
                    "case {case} ({what}): {corners:?} {tensors:?} {v:?} {q:?} {w:?}"
                );
                proven += usize::from(fast);
                beyond_reach += usize::from(beyond);
            } else if general == Along::Stays {
                undecided += 1;
            } else {
                // the lemma behind the reach: a dip needs a > c (exact coefficients of
                // h, scaled by the denominator)
                let h = dw_quadratic_exact(v, q, w, &piece);
                assert!(h.a.0 > h.c.0, "case {case}: a dip with a <= c");
                dips += 1;
            }
        }
        assert!(
            dips > 100 && proven > 10_000 && beyond_reach > 1000,
            "every outcome must occur: {dips} dips, {proven} proven stays, {beyond_reach} beyond reach, \
             {undecided} undecided stays"
        );
    }

    /// The test claims nothing under the exact-only switch.
    #[test]
    fn exact_only_proves_nothing() {
        let m = [1.0, 0.0, 1.0].map(Approx::from_f64);
        let owned = DwOwned::new([0.0, 0.0], [0.1, 0.0], &m, &m);
        assert!(owned.stays([1.0, 1.0]));
        assert!(!crate::arith::with_exact_only(|| owned.stays([1.0, 1.0])));
    }
}
