//! The nearest-site search: grid rings pruned with rigorous eigenvalue bounds, the
//! semi-static filter, site neighborhoods, and the buffers the walk reuses from one
//! query to the next.

use super::{Diagram, Distance, View};
use crate::arith::Sign;
use crate::metric::{TensorAt, TensorRef};
use crate::neighborhood::Neighborhood;
use crate::predicates::{upper_bound, LsFastSite};

/// Reusable buffers of a nearest-site search ([`Diagram::nearest_with`]), and what the
/// last Du/Wang query on a mesh field found about its point (for the walk, which asks
/// about the same point next).
#[derive(Debug, Default)]
pub(crate) struct NearScratch {
    /// Sites met in the grid rings, with their squared Euclidean distance to the query.
    seen: Vec<(usize, f64)>,
    /// The candidates that survive the pruning, best estimate first.
    candidates: Vec<usize>,
    /// [`Diagram::ls_candidates`]'s sites met in the grid rings.
    fast_seen: Vec<FastSeen>,
    /// Labelle/Shewchuk: whether to try site neighborhoods first (the walk switches it
    /// on once there are several samples per site, so that building them pays).
    pub(crate) use_hoods: bool,
    /// Where the next point location starts ([`crate::Mesh::locate_with_hint`]).
    pub(crate) hint: crate::metric::LocateHint,
    /// The last Du/Wang query on a mesh field: its point, the point's exact location and
    /// the views at it (see [`Located`]).
    located: Option<Located>,
    /// The views' buffer while no query is recorded (kept to reuse its allocation).
    views: Vec<View>,
}

/// What a Du/Wang nearest query on a mesh field established about its point `at`.
#[derive(Debug)]
pub(crate) struct Located {
    /// The point.
    pub(crate) at: [f64; 2],
    /// Where it lies on the mesh ([`crate::Mesh::locate`]'s answer, exact).
    pub(crate) location: crate::metric::Location,
    /// The views at it, as [`Diagram::views_at`] gives them.
    pub(crate) views: Vec<View>,
}

impl NearScratch {
    /// The recorded facts about `p` if the last Du/Wang query on a mesh field was at
    /// `p` (an exact comparison of coordinates; `-0.0` and `0.0` are one point, and
    /// location and tensors depend only on the point).
    pub(crate) fn located(&self, p: [f64; 2]) -> Option<&Located> {
        self.located.as_ref().filter(|l| l.at == p)
    }
}

/// A site met by [`Diagram::ls_candidates`], with the semi-static filter's estimate of
/// its distance to the query and the error bound.
#[derive(Clone, Copy, Debug)]
struct FastSeen {
    site: usize,
    d: f64,
    err: f64,
}

/// Whether the distance estimated as `d` (error bound `err`) is proven strictly larger
/// than the one estimated as `bd` (`berr`): `d - bd` rounds once, so its error is at
/// most `u |d - bd|`, and the sum of the three bounds, multiplied by `1 + 4u`, covers
/// its own two roundings. A NaN proves nothing.
#[inline(always)]
fn fast_farther(d: f64, err: f64, bd: f64, berr: f64) -> bool {
    let diff = d - bd;
    diff > (err + berr + crate::arith::UNIT_ROUNDOFF * diff.abs()) * (1.0 + 4.0 * crate::arith::UNIT_ROUNDOFF)
}

/// The candidates for the nearest sites of a point in a neighborhood's ball, into
/// `scratch.candidates`: the site of smallest estimate among `b` (whose estimate and
/// bound are `at_b`) and the list, then every other site the filter does not prove
/// strictly farther than it. `estimate(s)` is the filter's estimate of `d_s` at the
/// point with its error bound.
fn hood_candidates(
    b: usize,
    at_b: (f64, f64),
    hood: &Neighborhood,
    scratch: &mut NearScratch,
    estimate: impl Fn(usize) -> (f64, f64),
) {
    let seen = &mut scratch.fast_seen;
    seen.clear();
    let mut best = (at_b.0, at_b.1, b);
    for &s in hood.sites.iter() {
        let s = s as usize;
        let (d, err) = estimate(s);
        seen.push(FastSeen { site: s, d, err });
        if d < best.0 || (d == best.0 && s < best.2) {
            best = (d, err, s);
        }
    }
    seen.push(FastSeen {
        site: b,
        d: at_b.0,
        err: at_b.1,
    });
    keep_unproven(&mut scratch.candidates, seen, best);
}

/// Into `out` (cleared first): `best` (its estimate, bound and index), then every site
/// of `seen` the filter does not prove strictly farther than it.
fn keep_unproven(out: &mut Vec<usize>, seen: &[FastSeen], (bd, berr, best): (f64, f64, usize)) {
    out.clear();
    out.push(best);
    out.extend(
        seen.iter()
            .filter(|c| c.site != best && !fast_farther(c.d, c.err, bd, berr))
            .map(|c| c.site),
    );
}

impl Diagram {
    pub(crate) fn nearest_unchecked(&self, p: [f64; 2]) -> Vec<usize> {
        let mut out = Vec::new();
        self.nearest_with(p, &mut NearScratch::default(), &mut out);
        out
    }

    /// [`Diagram::nearest_sites`] for a checked point, into `out` (cleared first), with
    /// reusable buffers: the walk's per-sample query, which then allocates nothing.
    pub(crate) fn nearest_with(&self, p: [f64; 2], scratch: &mut NearScratch, out: &mut Vec<usize>) {
        out.clear();
        if self.distance == Distance::LabelleShewchuk {
            if !(scratch.use_hoods && self.ls_nearest_in_hood(p, scratch, out)) {
                self.nearest_in_view_with(&View::PerSite, p, scratch, out);
            }
        } else if !(scratch.use_hoods && self.dw_nearest_in_hood(p, scratch, out)) {
            // the same views as `views_at(p)`: the hinted location is the same exact
            // location, and it is kept with the views for the walk's next question
            let mut views = match scratch.located.take() {
                Some(l) => l.views,
                None => std::mem::take(&mut scratch.views),
            };
            let location = self.metric.mesh().map(|m| m.locate_with_hint(p, &mut scratch.hint));
            self.shared_views_into(p, location.as_ref(), &mut views);
            for view in &views {
                self.nearest_in_view_with(view, p, scratch, out);
            }
            out.sort_unstable();
            out.dedup();
            match location {
                Some(location) => scratch.located = Some(Located { at: p, location, views }),
                None => scratch.views = views,
            }
        }
    }

    /// The candidates that can be nearest to `p` in `view`, into `scratch.candidates`:
    /// every site not proven strictly farther than some other site, with the one of
    /// smallest `f64` estimate first (so that the exact comparisons rarely change
    /// their reference).
    ///
    /// Rings of grid cells around `p` are searched outward, each site is kept while it
    /// lies within the pruning radius of the best site found so far, and the search
    /// stops once the rings cover the current radius. A site is dropped only when
    /// `lambda_lo |p - s|^2` exceeds an upper bound of some site's distance, so it is
    /// strictly farther than that site; a site outside the final rings is farther than
    /// the final radius.
    fn candidates(&self, view: &View, p: [f64; 2], scratch: &mut NearScratch) {
        let lambda_lo = self.view_lambda_lo(view);
        // the disc test drops a site only when its squared distance, rounded down,
        // exceeds R^2 rounded up: `dx`, `dy`, their squares and the sum each round
        // once, so the computed sum is at most (1 + u)^4 times the exact one, and
        // multiplying by `1 - 8u` (one more rounding) gives at most (1 + u)^5 (1 - 8u)
        // < 1 times it, a lower bound. Below 2^-969 an underflowed square could err by
        // more, so such tiny values are kept. An infinite `r2` keeps every site.
        let shrink = 1.0 - 8.0 * crate::arith::UNIT_ROUNDOFF;
        let inside = |e2: f64, r2: f64| e2 * shrink <= r2 || e2 < crate::arith::MIN_PRODUCT_PERMANENT;
        let seen = &mut scratch.seen;
        seen.clear();
        let mut best: Option<(f64, usize)> = None;
        let mut r2 = f64::INFINITY;
        let mut ring = 0;
        loop {
            let more = self.index.grid.for_each_in_ring(p, ring, |s| {
                let [dx, dy] = [p[0] - self.sites[s][0], p[1] - self.sites[s][1]];
                let e2 = dx * dx + dy * dy;
                if inside(e2, r2) {
                    seen.push((s, e2));
                    let d = self.distance_estimate(view, p, s);
                    if best.is_none_or(|(bd, bs)| d < bd || (d == bd && s < bs)) {
                        best = Some((d, s));
                    }
                }
            });
            // every site s with lambda_lo |p - s|^2 > U = upper(d_best(p)) is strictly
            // farther than `best`
            let radius = best.map_or(f64::INFINITY, |(_, b)| {
                self.distance_upper(view, p, b)
                    .map_or(f64::INFINITY, |u| crate::site_grid::pruning_radius(u, lambda_lo))
            });
            r2 = (radius * radius).next_up();
            if !more || self.index.grid.rings_cover(p, ring, radius) {
                break;
            }
            ring += 1;
        }
        let (_, best) = best.expect("a diagram has at least one site: this is a bug in orphanfree");
        let out = &mut scratch.candidates;
        out.clear();
        out.push(best);
        out.extend(
            seen.iter()
                .filter(|&&(s, e2)| s != best && inside(e2, r2))
                .map(|&(s, _)| s),
        );
    }

    /// The nearest sites of `p` from the neighborhood of a site `b` of `p`'s grid cell
    /// or of the ring of cells around it (the first, in the grid's order, whose ball
    /// holds `p`): every site outside it
    /// is then strictly farther than `b` at `p` ([`crate::neighborhood`]), so the
    /// nearest sites are among `b` and its neighbors. Returns `false` (with `out`
    /// untouched) when no such site exists. Which site is tried depends only on `p`.
    fn ls_nearest_in_hood(&self, p: [f64; 2], scratch: &mut NearScratch, out: &mut Vec<usize>) -> bool {
        if crate::arith::is_exact_only() {
            return false;
        }
        let fast = self.ls_fast_sites();
        let holds = |b: usize| {
            let hood = self.neighborhood(b)?;
            let (bd, berr) = fast[b].distance_with_error(p);
            (upper_bound(bd, berr) <= hood.rho).then_some((b, hood, bd, berr))
        };
        let mut found = self.index.grid.cell_points(p).iter().find_map(|&b| holds(b as usize));
        if found.is_none() {
            self.index.grid.for_each_in_ring(p, 1, |b| {
                if found.is_none() {
                    found = holds(b);
                }
            });
        }
        let Some((b, hood, bd, berr)) = found else {
            return false;
        };
        hood_candidates(b, (bd, berr), hood, scratch, |s| fast[s].distance_with_error(p));
        self.argmin_into(&View::PerSite, p, &scratch.candidates, out);
        true
    }

    /// [`Diagram::ls_nearest_in_hood`] for Du/Wang: the neighborhood of a site `b` of
    /// `p`'s cell or of the ring around it whose ball holds `p`. Every site outside the
    /// list is strictly farther than `b` at `p` under every tensor that applies there
    /// ([`crate::neighborhood::build_dw`]), so in each view the nearest sites are among
    /// `b` and the list. The views are those of [`Diagram::views_at`]: from the exact
    /// (hinted) location of `p`, or, when the ball lies strictly inside one triangle,
    /// that triangle's tensor alone. The filter's estimates use each view's numerators
    /// as filter inputs, with `p` as the centre of the form (`d_s(p) = (s - p)^T Q_p (s - p)`).
    /// Records the location and the views for the walk, as the general query does.
    /// `false` (with `out` untouched) when no ball holds `p`.
    fn dw_nearest_in_hood(&self, p: [f64; 2], scratch: &mut NearScratch, out: &mut Vec<usize>) -> bool {
        // Du/Wang neighborhoods exist on mesh fields only
        if crate::arith::is_exact_only() || self.metric.mesh().is_none() {
            return false;
        }
        let holds = |b: usize| {
            let hood = self.neighborhood(b)?;
            (hood.holds(p)).then_some((b, hood))
        };
        let mut found = self.index.grid.cell_points(p).iter().find_map(|&b| holds(b as usize));
        if found.is_none() {
            self.index.grid.for_each_in_ring(p, 1, |b| {
                if found.is_none() {
                    found = holds(b);
                }
            });
        }
        let Some((b, hood)) = found else {
            return false;
        };
        let mut views = match scratch.located.take() {
            Some(l) => l.views,
            None => std::mem::take(&mut scratch.views),
        };
        let location = match hood.triangle {
            // the ball lies strictly inside one triangle: so does p, and that
            // triangle's tensor is the only one
            Some(t) => {
                let r = TensorRef::Triangle(t);
                views.clear();
                views.push(View::Shared {
                    tensor: TensorAt::new(self.metric.source_at(r, p)),
                    lambda_lo: self.ref_lambda.get(r),
                });
                crate::metric::Location::Triangle(t as usize)
            }
            None => {
                let mesh = self
                    .metric
                    .mesh()
                    .expect("Du/Wang neighborhoods exist for mesh fields only: this is a bug in orphanfree");
                let location = mesh.locate_with_hint(p, &mut scratch.hint);
                self.shared_views_into(p, Some(&location), &mut views);
                location
            }
        };
        let in_range = self.in_fast_range();
        for view in &views {
            let View::Shared { tensor, .. } = view else {
                unreachable!("Du/Wang views are shared: this is a bug in orphanfree")
            };
            // the numerators of `Q_p = N / den` as filter inputs: a common positive denominator
            // scales every estimate and its bound alike, so comparisons are unchanged
            let at_p = LsFastSite::new(p, &tensor.fast.n, in_range);
            let estimate = |s: usize| at_p.distance_with_error(self.sites[s]);
            hood_candidates(b, estimate(b), hood, scratch, estimate);
            self.argmin_into(view, p, &scratch.candidates, out);
        }
        out.sort_unstable();
        out.dedup();
        scratch.located = Some(Located { at: p, location, views });
        true
    }

    /// [`Diagram::candidates`] for Labelle/Shewchuk with the semi-static filter
    /// ([`LsFastSite`]): the same ring search, with the filter's estimates and upper
    /// bounds, and the candidates that the filter proves strictly farther than the best
    /// one dropped as well (so the exact comparisons see only near-ties). Falls back to
    /// the general search when the filter is off for the best site (out of its range).
    fn ls_candidates(&self, p: [f64; 2], scratch: &mut NearScratch) {
        let fast = &self.ls_sites().by_position;
        let order = self.index.grid.order();
        let lambda_lo = self.field_lambda.0;
        let seen = &mut scratch.fast_seen;
        seen.clear();
        // (estimate, its error bound, site)
        let mut best: Option<(f64, f64, usize)> = None;
        let mut ring = 0;
        loop {
            let more = self.index.grid.for_each_range_in_ring(p, ring, |range| {
                for (k, site) in fast[range.clone()].iter().enumerate() {
                    let s = order[range.start + k] as usize;
                    let (d, err) = site.distance_with_error(p);
                    seen.push(FastSeen { site: s, d, err });
                    if best.is_none_or(|(bd, _, bs)| d < bd || (d == bd && s < bs)) {
                        best = Some((d, err, s));
                    }
                }
            });
            let radius = best.map_or(f64::INFINITY, |(bd, berr, _)| {
                crate::site_grid::pruning_radius(upper_bound(bd, berr), lambda_lo)
            });
            if !radius.is_finite() {
                // the filter is off (or the bound overflowed): the general search
                return self.candidates(&View::PerSite, p, scratch);
            }
            if !more || self.index.grid.rings_cover(p, ring, radius) {
                break;
            }
            ring += 1;
        }
        // every site outside the rings is farther than the radius, so strictly farther
        // than `best`; of those inside, the filter drops the ones it proves farther
        let best = best.expect("a diagram has at least one site: this is a bug in orphanfree");
        keep_unproven(&mut scratch.candidates, seen, best);
    }

    pub(crate) fn nearest_in_view(&self, view: &View, p: [f64; 2]) -> Vec<usize> {
        let mut out = Vec::new();
        self.nearest_in_view_with(view, p, &mut NearScratch::default(), &mut out);
        out.sort_unstable();
        out
    }

    /// Appends the nearest sites of `p` in `view` to `out`, in increasing index order
    /// when `out` was empty.
    fn nearest_in_view_with(&self, view: &View, p: [f64; 2], scratch: &mut NearScratch, out: &mut Vec<usize>) {
        if matches!(view, View::PerSite) && !crate::arith::is_exact_only() {
            self.ls_candidates(p, scratch);
        } else {
            self.candidates(view, p, scratch);
        }
        self.argmin_into(view, p, &scratch.candidates, out);
    }

    /// Appends the candidates nearest to `p` in `view` (every exactly tied one) to
    /// `out`, in increasing index order.
    fn argmin_into(&self, view: &View, p: [f64; 2], candidates: &[usize], out: &mut Vec<usize>) {
        let start = out.len();
        let mut cands = candidates.iter().copied();
        out.push(
            cands
                .next()
                .expect("at least one candidate: this is a bug in orphanfree"),
        );
        for c in cands {
            match self.gap_in_view(view, p, out[start], c) {
                Sign::Positive => {}
                Sign::Zero => out.push(c),
                Sign::Negative => {
                    out.truncate(start);
                    out.push(c);
                }
            }
        }
        out[start..].sort_unstable();
    }

    pub(super) fn argmin(&self, view: &View, p: [f64; 2], mut cands: impl Iterator<Item = usize>) -> Vec<usize> {
        let mut best = vec![cands
            .next()
            .expect("at least one candidate: this is a bug in orphanfree")];
        for c in cands {
            match self.gap_in_view(view, p, best[0], c) {
                Sign::Positive => {}
                Sign::Zero => best.push(c),
                Sign::Negative => {
                    best.clear();
                    best.push(c);
                }
            }
        }
        best.sort_unstable();
        best
    }
}
