//! The Labelle/Shewchuk segment test: the semi-static filter, then `LsOwned`, on the
//! competitors of a site neighborhood or of the grid.

use super::estimate;
use super::segment::{Scratch, SegmentCtx, SegmentVerdict};
use super::witness::{candidates, Witness};
use crate::arith::Exact;
use crate::arith::Sign;
use crate::index::compact;
use crate::metric::{lift2, TensorAt};
use crate::predicates::forms::{ls_along, Quadratic};
use crate::predicates::{ls_segment, ls_sign_at, same_plain, Along, LsFastSegment, LsOwned, ParamValue};
use crate::site_grid::pruning_radius;

/// The Labelle/Shewchuk part of [`super::verdict::segment_verdict_with`].
///
/// Each competitor is first tried with the semi-static filter
/// ([`LsFastSegment::stays`], which only ever proves that the segment stays), then
/// with `LsOwned` (filter, then exact). The witness is for the lowest-index competitor
/// that dips, as the exact predicates decide, whatever order the grid proposes
/// competitors in: once one dips, only lower indices are still decided.
pub(super) fn ls_verdict(seg: &SegmentCtx, scratch: &mut Scratch) -> SegmentVerdict {
    let (diagram, v, vp, q) = (seg.diagram, seg.v, seg.vp, seg.q);
    let fast_sites = diagram.ls_fast_sites();
    // the neighborhood of v, when its ball holds q, holds the segment too (a convex
    // ball around v), so every other site is strictly farther on the whole segment
    let hood = seg.neighborhood(&scratch.near);
    let competitors: &[u32] = match hood {
        Some(h) => &h.sites,
        None => {
            let radius = if seg.unpruned { f64::INFINITY } else { ls_radius(seg) };
            seg.proposed_into(radius, &mut scratch.competitors);
            scratch.ls_competitors.clear();
            scratch
                .ls_competitors
                .extend(scratch.competitors.iter().map(|&w| compact(w)));
            &scratch.ls_competitors
        }
    };
    scratch.tested += competitors.len() as u64;
    let quick = LsFastSegment::new(&fast_sites[v], q);
    // v owns q (the walk's precondition), which both one-sided tests rely on
    let mut segment = None;
    let mut first_dip: Option<usize> = None;
    for &w in competitors {
        let w = w as usize;
        if first_dip.is_some_and(|d| w > d) {
            continue;
        }
        if seg.fast && quick.stays(&fast_sites[w]) {
            scratch.fast_signs += 1;
            continue;
        }
        let (tw, mw) = (diagram.site_tensor(w), diagram.site_entries(w));
        let wp = diagram.sites()[w];
        let along = if seg.unpruned {
            ls_segment(vp, q, diagram.site_tensor(v), wp, tw)
        } else {
            segment
                .get_or_insert_with(|| LsOwned::new(vp, q, diagram.site_tensor(v), diagram.site_entries(v)))
                .along(wp, tw, mw)
        };
        if let Along::Dips(_) = along {
            first_dip = Some(w);
        }
    }
    match first_dip {
        Some(w) => SegmentVerdict::Leaves(seg.checked(ls_witness(seg, w))),
        None => SegmentVerdict::Inside,
    }
}

/// The Labelle/Shewchuk pruning radius of `[v, q]`: `d_v(p(t)) = t^2 d_v(q) <= d_v(q)
/// <= U` on the segment, and `d_w(p) >= lambda_lo |p - w|^2` for every site `w`.
/// The bound `U` is the semi-static filter's, or the dynamic filter's where that one is
/// off (out of its range).
pub(super) fn ls_radius(seg: &SegmentCtx) -> f64 {
    let (diagram, v, q) = (seg.diagram, seg.v, seg.q);
    let fast = diagram.ls_fast_sites()[v].distance_upper(q);
    let upper = if fast.is_finite() {
        Some(fast)
    } else {
        diagram.distance_upper(&crate::diagram::View::PerSite, q, v)
    };
    upper.map_or(f64::INFINITY, |u| pruning_radius(u, diagram.site_lambda_lo()))
}

/// The witness for competitor `w`, which dips on `[v, q]`: an `f64` parameter near
/// the estimated vertex of the dip, else near the exact vertex, else the exact vertex.
pub(super) fn ls_witness(seg: &SegmentCtx, w: usize) -> Witness {
    let (diagram, v, vp, q) = (seg.diagram, seg.v, seg.vp, seg.q);
    let wp = diagram.sites()[w];
    let (tv, tw) = (diagram.site_tensor(v), diagram.site_tensor(w));
    let dips =
        |t: &f64| (0.0..=1.0).contains(t) && ls_sign_at(vp, q, tv, wp, tw, &ParamValue::Float(*t)) == Sign::Negative;
    let t0 = estimate::ls_vertex(vp, q, tv, wp, tw).clamp(0.0, 1.0);
    let t0 = if t0.is_finite() { t0 } else { 0.5 };
    if let Some(t) = candidates(t0, 0.5).into_iter().find(dips) {
        return Witness::new(v, q, t, w);
    }
    // the f64 estimate of the vertex missed (it can lose precision); the exact vertex
    // lies in the dip, and so may the f64s next to it
    let exact = ls_vertex_exact(vp, q, tv, wp, tw);
    match candidates(exact.to_f64(), 0.5).into_iter().find(dips) {
        Some(t) => Witness::new(v, q, t, w),
        // the dip is narrower than the f64 spacing
        None => Witness {
            t_exact: Some(exact.clone()),
            ..Witness::new(v, q, exact.to_f64(), w)
        },
    }
}

/// The exact Labelle/Shewchuk vertex parameter `-b / (2a)` of the gap along `[v, q]`
/// (requires `a != 0`): a construction for a witness whose dip holds no `f64`, not a
/// decision.
fn ls_vertex_exact(v: [f64; 2], q: [f64; 2], tv: &TensorAt, w: [f64; 2], tw: &TensorAt) -> rug::Rational {
    let h: Quadratic<Exact> = ls_along(
        &lift2(v),
        &lift2(q),
        &tv.exact(),
        &lift2(w),
        &tw.exact(),
        same_plain(tv, tw),
    );
    (-h.b.0) / (h.a.0 * 2u32)
}
