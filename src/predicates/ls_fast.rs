//! A semi-static filter for the Labelle/Shewchuk walk: the hot tests of a segment
//! `[v, q]` and of the nearest-site query, in plain `f64` with one error bound per
//! result that needs no per-operation bookkeeping.
//!
//! # The bound
//!
//! Each site `s` keeps `f64` entries `x = (a, b, c)` of its tensor `X` with
//! `|X_i - x_i| <= r` (`r = 0` for an input tensor; for an interpolated one, the bound
//! of `Diagram`'s site entries) and `M = max |x_i|`. A bilinear form `y^T X z`, where
//! `y` and `z` are differences of input coordinates, is computed as
//! `y_0 (a z_0 + b z_1) + y_1 (b z_0 + c z_1)` from the rounded differences. Each monomial
//! then carries six rounding factors `(1 + d)`, `|d| <= u = 2^-53` (two differences, two
//! products, two sums), so without underflow (Higham, *Accuracy and Stability of
//! Numerical Algorithms*, section 3.1)
//!
//! ```text
//! |computed - y*^T X z*| <= gamma_6 sum |y*_j| |x_jk| |z*_k| + r |y*|_1 |z*|_1
//!                         <= (gamma_6 M + r) |y*|_1 |z*|_1,
//! ```
//!
//! with `y*`, `z*` the exact differences. The computed 1-norms `n_y`, `n_z` and their
//! computed product `P` lose at most four more factors `(1 - u)`, and the product `K P`
//! one more, so `fl(K P)` bounds the error once `K >= (gamma_6 M + r) (1 - u)^-6`. Since
//! `gamma_6 (1 - u)^-6 < 8u` and `(1 - u)^-6 < 1 + 16u`, the site coefficient
//! `K = 8u M + r (1 + 16u)`, every operation rounded up ([`LsFastSite::new`]), is enough.
//! Sums and differences of such results add their bounds and one rounding `u |value|`
//! each; every derived bound is finally multiplied by `1 + 16u`, which covers its own
//! at most ten roundings (`(1 - u)^10 (1 + 16u) > 1`).
//!
//! # Range
//!
//! The filter is used only when every coordinate of the domain and every entry has
//! magnitude at most `2^100` ([`MAX_FAST`]; otherwise the site coefficient is infinite
//! and nothing is claimed), so no value overflows: differences stay below `2^101`,
//! bilinear forms below `2^305`, the discriminant below `2^611`. An underflowing product
//! errs by at most `2^-1075` and is then multiplied by at most a difference (`2^101`):
//! the at most six products of a bilinear form contribute less than `2^-970`, the
//! discriminant's own products less than `2^-1070`, which the absolute terms
//! [`ABS_FORM`] `= 2^-960` and [`ABS_DISC`] `= 2^-1000` cover. A NaN fails every
//! comparison, so it never proves anything.

use crate::arith::{Approx, UNIT_ROUNDOFF};

/// Coordinates and entries above this magnitude opt out of the filter: `2^100`.
pub(crate) const MAX_FAST: f64 = f64::from_bits((1023 + 100) << 52);

/// The absolute term of a bilinear form's bound (underflow): `2^-960`.
pub(crate) const ABS_FORM: f64 = f64::from_bits((1023 - 960) << 52);

/// The absolute term of the discriminant's bound (underflow): `2^-1000`.
pub(crate) const ABS_DISC: f64 = f64::from_bits((1023 - 1000) << 52);

const U: f64 = UNIT_ROUNDOFF;

/// The factor every derived bound is multiplied by, `1 + 16u`.
const GROW: f64 = 1.0 + 16.0 * U;

/// One Labelle/Shewchuk site, as the semi-static filter reads it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LsFastSite {
    /// The site.
    pub(crate) p: [f64; 2],
    /// The tensor's entries `a, b, c` in `f64`.
    pub(crate) m: [f64; 3],
    /// The site coefficient `K` of the module docs (infinite when the filter is off).
    pub(crate) k: f64,
}

impl LsFastSite {
    /// The site `p` with its tensor's entries as filter inputs (exact, or within a
    /// bound of the exact entries); `in_range` says whether the domain lies within
    /// [`MAX_FAST`].
    pub(crate) fn new(p: [f64; 2], entries: &[Approx; 3], in_range: bool) -> LsFastSite {
        let m = entries.each_ref().map(Approx::value);
        let r = entries
            .iter()
            .map(|e| e.error_bound().unwrap_or(f64::INFINITY))
            .fold(0.0f64, f64::max);
        let big = m.iter().fold(0.0f64, |acc, x| acc.max(x.abs()));
        let usable = in_range && big <= MAX_FAST && r.is_finite();
        let k = if usable {
            ((8.0 * U * big).next_up() + (r * GROW).next_up()).next_up()
        } else {
            f64::INFINITY
        };
        LsFastSite { p, m, k }
    }

    /// `M z` for this site's entries.
    #[inline(always)]
    fn apply(&self, z: [f64; 2]) -> [f64; 2] {
        [self.m[0] * z[0] + self.m[1] * z[1], self.m[1] * z[0] + self.m[2] * z[1]]
    }

    /// The computed `d_s(q) = (q - s)^T X (q - s)` and a rigorous bound on its error
    /// (infinite when the filter is off).
    #[inline(always)]
    pub(crate) fn distance_with_error(&self, q: [f64; 2]) -> (f64, f64) {
        let e = [q[0] - self.p[0], q[1] - self.p[1]];
        let n = norm1(e);
        (dot(e, self.apply(e)), (self.k * (n * n) + ABS_FORM) * GROW)
    }

    /// A rigorous upper bound of `d_s(q)` (infinite when the filter is off or the
    /// value is not finite).
    #[inline(always)]
    pub(crate) fn distance_upper(&self, q: [f64; 2]) -> f64 {
        let (d, err) = self.distance_with_error(q);
        upper_bound(d, err)
    }
}

/// A rigorous upper bound of a value the filter computed as `d` with error bound `err`
/// ([`LsFastSite::distance_with_error`]): `d + err` rounds once, which `GROW` covers.
/// Infinite when it is not finite; never negative (a squared distance).
#[inline(always)]
pub(crate) fn upper_bound(d: f64, err: f64) -> f64 {
    let up = (d + err) * GROW;
    if up.is_finite() {
        up.max(0.0)
    } else {
        f64::INFINITY
    }
}

#[inline(always)]
fn dot(y: [f64; 2], z: [f64; 2]) -> f64 {
    y[0] * z[0] + y[1] * z[1]
}

#[inline(always)]
fn norm1(y: [f64; 2]) -> f64 {
    y[0].abs() + y[1].abs()
}

/// A segment `[v, q]` from a site to a sample it owns, for the semi-static version of
/// `LsOwned`'s one-sided test: see [`LsFastSegment::stays`].
pub(crate) struct LsFastSegment {
    v: [f64; 2],
    k_v: f64,
    /// `e = q - v`, rounded.
    e: [f64; 2],
    /// `|e|_1^2`, rounded.
    ee: f64,
    /// `e^T X_v e`, computed.
    ev: f64,
}

impl LsFastSegment {
    /// The segment from site `v` to the sample `q`.
    #[inline(always)]
    pub(crate) fn new(v: &LsFastSite, q: [f64; 2]) -> LsFastSegment {
        let e = [q[0] - v.p[0], q[1] - v.p[1]];
        let n = norm1(e);
        LsFastSegment {
            v: v.p,
            k_v: v.k,
            e,
            ee: n * n,
            ev: dot(e, v.apply(e)),
        }
    }

    /// `true` only when the filter proves that `g_vw` stays nonnegative on the whole
    /// segment, given that `v` owns `q` (the caller proved it exactly). `false` claims
    /// nothing.
    ///
    /// As in `LsOwned`: `g_vw(v + t e) = A t^2 + 2 B t + C` with `f = v - w`,
    /// `A = e^T (X_w - X_v) e`, `B = f^T X_w e`, `C = f^T X_w f`, `C >= 0` and
    /// `A + 2B + C >= 0` (the ownership); it dips below zero on `[0, 1]` only if `A > 0`,
    /// `B < 0`, `A + B > 0` and `B^2 - A C > 0`. Refuting any one of them proves the
    /// segment stays; the bounds are those of the module docs.
    #[inline(always)]
    pub(crate) fn stays(&self, w: &LsFastSite) -> bool {
        let f = [self.v[0] - w.p[0], self.v[1] - w.p[1]];
        let nf = norm1(f);
        let xe = w.apply(self.e);
        // B >= 0: g does not decrease from t = 0 (and is concave or increasing)
        let b = dot(f, xe);
        let eb = (w.k * (nf * norm1(self.e)) + ABS_FORM) * GROW;
        if b >= eb {
            return true;
        }
        // A <= 0: concave, so the minimum on [0, 1] is at an end
        let a = dot(self.e, xe) - self.ev;
        let ea = ((w.k + self.k_v) * self.ee + 2.0 * ABS_FORM + U * a.abs()) * GROW;
        if a <= -ea {
            return true;
        }
        // A + B <= 0: the vertex -B / A is at or after t = 1
        let ab = a + b;
        if ab <= -((ea + eb + U * ab.abs()) * GROW) {
            return true;
        }
        // B^2 - A C <= 0: the minimum value is nonnegative
        let c = dot(f, w.apply(f));
        let ec = (w.k * (nf * nf) + ABS_FORM) * GROW;
        let disc = b * b - a * c;
        let ed = (eb * (2.0 * b.abs() + eb)
            + ea * c.abs()
            + (a.abs() + ea) * ec
            + 3.0 * U * (b * b + (a * c).abs())
            + ABS_DISC)
            * GROW;
        disc <= -ed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::{Exact, Scalar};
    use crate::metric::{Tensor, TensorAt, TensorSource};
    use crate::predicates::{gap_sign, ls_segment, Along};
    use crate::test_support::{random_tensor, Lcg};
    use rug::Rational;

    fn exact_entries(t: &Tensor) -> [Approx; 3] {
        t.entries().map(Approx::from_f64)
    }

    /// Entries one ulp off the tensor's, declared as within one ulp: the filter must
    /// allow for the difference (the exact predicate sees the true tensor).
    fn shifted_entries(t: &Tensor) -> [Approx; 3] {
        t.entries().map(|x| Approx::within_ulps(x.next_up(), 1))
    }

    fn exact_distance(t: &Tensor, s: [f64; 2], q: [f64; 2]) -> Rational {
        let d = |a: f64, b: f64| Exact::from_f64(a).0 - Exact::from_f64(b).0;
        let (x, y) = (d(q[0], s[0]), d(q[1], s[1]));
        let [a, b, c] = t.entries().map(|e| Exact::from_f64(e).0);
        a * x.clone() * x.clone() + b * x.clone() * y.clone() * 2u32 + c * y.clone() * y
    }

    /// On random owned segments (anisotropy up to 1000, scales from 2^-90 to 2^90,
    /// near-coincident sites, entries one ulp off and declared so) the filter claims
    /// `stays` only when the exact predicate agrees, and claims it for most segments
    /// that stay; its distance bound is an upper bound.
    #[test]
    fn stays_only_when_the_exact_predicate_says_so() {
        let mut rng = Lcg(5);
        let (mut claimed, mut stays, mut dips) = (0, 0, 0);
        for case in 0..30_000 {
            let ratio = [1.0, 10.0, 1000.0][case % 3];
            let scale = [1.0, 2f64.powi(-90), 2f64.powi(90)][(case / 3) % 3];
            let coord = [1.0, 2f64.powi(-90), 2f64.powi(90)][(case / 9) % 3];
            let (tv, tw) = (
                random_tensor(&mut rng, ratio, scale),
                random_tensor(&mut rng, ratio, scale),
            );
            let tw = if case % 13 == 0 { tv } else { tw };
            let pt = |rng: &mut Lcg| [coord * rng.next_unit(), coord * rng.next_unit()];
            let v = pt(&mut rng);
            let w = if case % 11 == 0 {
                [v[0].next_up(), v[1]]
            } else {
                pt(&mut rng)
            };
            let q = pt(&mut rng);
            let (av, aw) = (
                TensorAt::new(TensorSource::Plain(tv)),
                TensorAt::new(TensorSource::Plain(tw)),
            );
            if v == w || gap_sign(q, v, &av, w, &aw) == crate::arith::Sign::Negative {
                continue;
            }
            let shifted = case % 2 == 1;
            let entries = |t: &Tensor| if shifted { shifted_entries(t) } else { exact_entries(t) };
            let fv = LsFastSite::new(v, &entries(&tv), true);
            let fw = LsFastSite::new(w, &entries(&tw), true);
            let exact = ls_segment(v, q, &av, w, &aw);
            let fast = LsFastSegment::new(&fv, q).stays(&fw);
            match exact {
                Along::Stays => stays += 1,
                Along::Dips(_) => dips += 1,
            }
            // with shifted entries the true tensors are still within the declared
            // bound of the entries, so every claim must hold for them too
            if fast {
                claimed += 1;
                assert_eq!(exact, Along::Stays, "case {case}");
            }
            let up = fv.distance_upper(q);
            assert!(Exact::from_f64(up).0 >= exact_distance(&tv, v, q), "case {case}");
        }
        assert!(dips > 1000 && stays > 10_000, "{dips} dips, {stays} stays");
        assert!(
            claimed * 10 > stays * 9,
            "the filter decides most: {claimed} of {stays}"
        );
    }

    /// Tangent cases, where the minimum of `g` on the segment is zero up to rounding:
    /// the competitor is moved along a line until the `f64` estimate of the minimum
    /// changes sign. The exact answer then goes either way, and the filter must never
    /// claim `stays` for a segment that dips (a filter without its error terms does).
    #[test]
    fn tangent_cases_are_left_to_the_exact_predicate() {
        let mut rng = Lcg(21);
        let (mut dips, mut near) = (0, 0);
        for case in 0..3000 {
            let (tv, tw) = (random_tensor(&mut rng, 30.0, 1.0), random_tensor(&mut rng, 30.0, 1.0));
            let v = [0.3 + 0.1 * rng.next_unit(), 0.4 + 0.1 * rng.next_unit()];
            let q = [0.7 + 0.1 * rng.next_unit(), 0.6 + 0.1 * rng.next_unit()];
            let dir = [rng.next_unit() - 0.5, rng.next_unit() - 0.5];
            let at = |s: f64| [0.5 + s * dir[0], 0.5 + s * dir[1]];
            let min_gap = |w: [f64; 2]| {
                let (e, f) = ([q[0] - v[0], q[1] - v[1]], [v[0] - w[0], v[1] - w[1]]);
                let quad = |t: &Tensor, x: [f64; 2], y: [f64; 2]| {
                    let [a, b, c] = t.entries();
                    x[0] * (a * y[0] + b * y[1]) + x[1] * (b * y[0] + c * y[1])
                };
                let (a, b, c) = (quad(&tw, e, e) - quad(&tv, e, e), quad(&tw, f, e), quad(&tw, f, f));
                (0..=64)
                    .map(|k| k as f64 / 64.0)
                    .chain([(-b / a).clamp(0.0, 1.0)])
                    .map(|t| a * t * t + 2.0 * b * t + c)
                    .fold(f64::INFINITY, f64::min)
            };
            let (mut lo, mut hi) = (0.0, 1.0);
            if (min_gap(at(lo)) < 0.0) == (min_gap(at(hi)) < 0.0) {
                continue;
            }
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if (min_gap(at(mid)) < 0.0) == (min_gap(at(lo)) < 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let w = at(lo);
            let (av, aw) = (
                TensorAt::new(TensorSource::Plain(tv)),
                TensorAt::new(TensorSource::Plain(tw)),
            );
            if w == v || gap_sign(q, v, &av, w, &aw) == crate::arith::Sign::Negative {
                continue;
            }
            near += 1;
            let exact = ls_segment(v, q, &av, w, &aw);
            if exact != Along::Stays {
                dips += 1;
            }
            let (fv, fw) = (
                LsFastSite::new(v, &exact_entries(&tv), true),
                LsFastSite::new(w, &exact_entries(&tw), true),
            );
            if LsFastSegment::new(&fv, q).stays(&fw) {
                assert_eq!(exact, Along::Stays, "case {case}");
            }
        }
        assert!(near > 500 && dips > 100, "{near} tangent cases, {dips} dip");
    }

    #[test]
    fn out_of_range_sites_claim_nothing() {
        let t = Tensor::new(2.0, 0.5, 1.0).unwrap();
        let (v, w, q) = ([0.0, 0.0], [10.0, 0.0], [0.1, 0.0]);
        let off = LsFastSite::new(v, &exact_entries(&t), false);
        let on = LsFastSite::new(v, &exact_entries(&t), true);
        let fw = LsFastSite::new(w, &exact_entries(&t), true);
        assert!(LsFastSegment::new(&on, q).stays(&fw));
        assert!(!LsFastSegment::new(&off, q).stays(&fw));
        assert_eq!(off.distance_upper(q), f64::INFINITY);
        let huge = Tensor::new(2f64.powi(101), 0.0, 1.0).unwrap();
        assert_eq!(LsFastSite::new(v, &exact_entries(&huge), true).k, f64::INFINITY);
    }

    #[test]
    fn constants_match_their_derivation() {
        assert_eq!(MAX_FAST, 2f64.powi(100));
        assert_eq!(ABS_FORM, 2f64.powi(-960));
        assert_eq!(ABS_DISC, 2f64.powi(-1000));
        let gamma6 = 6.0 * U / (1.0 - 6.0 * U);
        assert!(gamma6 / (1.0 - U).powi(6) < 8.0 * U);
        assert!((1.0 - U).powi(-6) < GROW);
        assert!((1.0 - U).powi(10) * GROW > 1.0);
        // six underflowed products of a form, each off by 2^-1075 and then multiplied
        // by at most 2^101, plus its own bound's
        assert!(8.0 * 2f64.powi(-1075) * 2f64.powi(102) < ABS_FORM);
    }
}
