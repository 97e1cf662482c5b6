//! The metric area of a domain in units of metric balls: how many sites a net of a given
//! radius needs, for sizing candidate sets and refusing impossible requests up front.

use crate::metric::{flush_to_mesh_range, MetricField};
use crate::Domain;

/// An estimate of `A / e^2`, with `A` the metric area `integral sqrt(det Q)` over the
/// domain (16 x 16 midpoint rule in plain `f64`; it only sizes the automatic candidate
/// set and the up-front refusal). Computed without overflow where the quotient is
/// finite: the half-widths `hi/2 - lo/2` and `sqrt(det Q) = sqrt(a) sqrt(c - (b /
/// sqrt(a))^2)` stay in range for every valid input. `+inf` for `e = 0`.
pub(super) fn metric_balls(domain: &Domain, metric: &MetricField, e: f64) -> f64 {
    let (lo, hi) = (domain.min(), domain.max());
    let half = [hi[0] / 2.0 - lo[0] / 2.0, hi[1] / 2.0 - lo[1] / 2.0];
    let k = 16;
    let mut mean = 0.0;
    for j in 0..k {
        for i in 0..k {
            // a convex combination of the corners: no overflow even when the width would
            let at = |axis: usize, step: usize| {
                let f = (step as f64 + 0.5) / k as f64;
                (lo[axis] * (1.0 - f) + hi[axis] * f).clamp(lo[axis], hi[axis])
            };
            let p = flush_to_mesh_range([at(0, i), at(1, j)]);
            if let Some([a, b, c]) = metric.approx_at(p) {
                let root_a = a.sqrt();
                let det_root = root_a * (c - (b / root_a).powi(2)).max(0.0).sqrt();
                mean += det_root / (k * k) as f64;
            }
        }
    }
    mean * (half[0] / e) * (half[1] / e) * 4.0
}
