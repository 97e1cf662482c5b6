//! The Du/Wang single-triangle shortcuts: a proof that `[v, q]` stays in `R_v` when `v`
//! and `q` lie in one mesh triangle.

use super::pieces::dw_radius;
use super::segment::{Scratch, SegmentCtx};
use crate::arith::Approx;
use crate::diagram::View;
use crate::index::compact;
use crate::metric::{lift2, Location, MetricField};
use crate::predicates::DwOwned;
use crate::site_grid::pruning_radius;
use std::cmp::Ordering;

/// The single-triangle shortcuts of [`super::dw::dw_verdict`]: `true` only when `[v, q]` is proven
/// to lie in `R_v` because `v` and `q` lie in one mesh triangle `T`; `false` claims
/// nothing (the general path then decides, so the verdict and any witness are those of
/// the general path in every case: a proof of `Inside` here excludes a dip there, since
/// both are exact). Uses the location and tensors of `q` that the walk's nearest query
/// recorded in `scratch`, and adds the competitors it decided to `scratch.tested`.
///
/// Piecewise-constant, `v` and `q` both strictly inside `T`: every point of the closed
/// segment is strictly inside `T` (the open triangle is convex), where `Q_T` is the only
/// tensor, so `g_vw(v + t e) = f^T Q_T f + 2t f^T Q_T e` (`f = v - w`, `e = q - v`) is
/// affine in `t`, positive at `t = 0` (`Q_T` is positive definite, `w != v`) and
/// nonnegative at `t = 1` (`v` owns `q` under `Q_T`, the only tensor at `q`), hence
/// nonnegative on `[0, 1]`, for every `w`: no competitor needs a test.
///
/// Piecewise-linear, `v` strictly inside `T` and `q` in the closed `T`: the segment lies
/// in the closed `T`, where the metric is `T`'s interpolant `N(p) / den`, and
/// [`DwOwned`] proves competitors stay (see its docs) from the numerators `N(v)` and
/// `N(q)` on `T`, which share `T`'s denominator. `v` owns `q` under the tensor the
/// nearest query used, the interpolation on the lowest-numbered closed triangle holding
/// `q`; its exact value is `N(q) / den` on `T` too (the field is continuous: on a shared
/// edge or vertex both interpolations are the same combination of the shared corners'
/// tensors). When that triangle is `T` (`q` strictly inside it) the query's own filter
/// values of `N(q)` are reused. Competitors are the sites within the reach of
/// [`DwOwned::reach`] from `v`, with `T`'s eigenvalue bounds (which cover `Q(v)`), and,
/// when that reach is large, also within the pruning radius [`dw_radius`] of the
/// segment; each of them must be proven to stay.
pub(super) fn one_triangle_inside(seg: &SegmentCtx, scratch: &mut Scratch) -> bool {
    let (diagram, v, vp, q) = (seg.diagram, seg.v, seg.vp, seg.q);
    let field = match diagram.metric() {
        MetricField::PiecewiseConstant(_) => None,
        MetricField::PiecewiseLinear(f) => Some(f),
        _ => return false,
    };
    let cell = diagram.site_cell(v, &mut scratch.near.hint);
    let (Some(t), Some(at_q)) = (cell.triangle, scratch.near.located(q)) else {
        return false;
    };
    let Some(field) = field else {
        // piecewise-constant
        return at_q.location == Location::Triangle(t);
    };
    let Some((tv, Some(den))) = cell.tensor.as_ref().map(|tv| (tv, &tv.den)) else {
        return false;
    };
    let nq: [Approx; 3] = match (&at_q.location, &at_q.views[..]) {
        // the query's tensor is T's interpolation at q
        (Location::Triangle(s), [View::Shared { tensor, .. }]) if *s == t => tensor.fast.n,
        (Location::Edge(ts) | Location::Vertex(ts), _) if ts.contains(&t) => field.at(t, &lift2(q)).n,
        _ => return false,
    };
    let owned = DwOwned::new(vp, q, &tv.n, &nq);
    // the neighborhood of v, when its ball holds q, holds the segment (the ball is
    // convex) and every site not in its list is strictly farther than v there
    if let Some(hood) = seg
        .neighborhood(&scratch.near)
        .filter(|h| h.triangle == Some(compact(t)))
    {
        scratch.tested += hood.sites.len() as u64;
        return hood.sites.iter().all(|&w| owned.stays(diagram.sites()[w as usize]));
    }
    // (lo, hi) bound the eigenvalues of every tensor on T's closure, Q(v)'s included
    let bounds = diagram.triangle_eigenvalue_bounds(Some(t));
    let Some((lo, hi)) = competitor_box(seg, owned.reach(q, den, bounds.0), bounds) else {
        return false;
    };
    // the grid proposes the sites of the cells meeting the box, and exact comparisons
    // of coordinates keep those inside it
    let (mut all_stay, mut count) = (true, 0);
    diagram.grid().for_each_in_box(lo, hi, |w| {
        let wp = diagram.sites()[w];
        let in_box = (0..2).all(|k| lo[k] <= wp[k] && wp[k] <= hi[k]);
        if all_stay && in_box && w != v {
            count += 1;
            all_stay = owned.stays(wp);
        }
    });
    scratch.tested += count;
    all_stay
}

/// The box `[lo, hi]` outside which every site stays on `[v, q]` in the
/// piecewise-linear shortcut, from the reach `u` of [`DwOwned::reach`] and the
/// eigenvalue bounds `(lo, hi)` of the triangle: a site outside `[v - R, v + R]`
/// (computed in `f64`, which needs no margin, see `pruning_radius`) has
/// `lambda_lo |v - w|^2 > u` and stays; `None` when the box is not finite.
fn competitor_box(seg: &SegmentCtx, u: f64, bounds: (f64, f64)) -> Option<([f64; 2], [f64; 2])> {
    let (vp, q) = (seg.vp, seg.q);
    let reach = pruning_radius(u, bounds.0);
    let (mut lo, mut hi) = ([vp[0] - reach, vp[1] - reach], [vp[0] + reach, vp[1] + reach]);
    let e2 = (q[0] - vp[0]).powi(2) + (q[1] - vp[1]).powi(2);
    let small = (reach * reach * bounds.0).partial_cmp(&(bounds.1 * e2));
    if !matches!(small, Some(Ordering::Less | Ordering::Equal)) {
        // the reach is about the pruning radius `dw_radius` or more (a steep field):
        // clip the box to that radius's box, outside which every site is strictly
        // farther than v on the whole segment (see `SegmentCtx::competitors_into`), so a
        // site outside the intersection is outside one of the two. Clipping or not is
        // only a choice between two sound boxes, so this estimate decides nothing.
        let r = dw_radius(vp, q, bounds);
        for k in 0..2 {
            lo[k] = lo[k].max(vp[k].min(q[k]) - r);
            hi[k] = hi[k].min(vp[k].max(q[k]) + r);
        }
    }
    lo.iter().chain(&hi).all(|x| x.is_finite()).then_some((lo, hi))
}
