//! Witnesses: exact, re-checkable proofs that a region is not star-shaped from its site.

use crate::arith::Sign;
use crate::diagram::{Diagram, Distance};
use crate::metric::MetricField;
use crate::predicates::{dw_sign_at, ls_sign_at, point_on_segment_in_triangle, AlongSource, AlongTensor, ParamValue};
use rug::Rational;

/// A proof that the segment from site `site` to `point` leaves the closed region of
/// `site`: `point` is owned by `site` (it is among its nearest sites), and
/// `p = site + t (point - site)` is strictly closer to `competitor` than to `site`
/// (under every tensor that applies at `p`).
///
/// `t` is an `f64` and the claim holds for that exact value, so anyone can re-check it
/// with exact rational arithmetic. In the rare case where the segment leaves the region
/// only on an interval too short to contain an `f64`, `t_exact` holds the exact rational
/// parameter that was verified and `t` its nearest `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct Witness {
    /// The site `v` whose region the segment leaves.
    pub site: usize,
    /// The sample `q`, owned by `v`.
    pub point: [f64; 2],
    /// The parameter of the violating point on `[v, q]`.
    pub t: f64,
    /// The exact parameter when no `f64` works (see above).
    pub t_exact: Option<Rational>,
    /// A site strictly closer than `v` at the violating point.
    pub competitor: usize,
}

impl Witness {
    /// The violating point `v + t (q - v)`, rounded to `f64` (for display only: the
    /// witness is about the exact point).
    pub fn violating_point(&self, site_position: [f64; 2]) -> [f64; 2] {
        let [vx, vy] = site_position;
        [vx + self.t * (self.point[0] - vx), vy + self.t * (self.point[1] - vy)]
    }
}

/// Re-verifies a witness exactly, from the diagram's inputs only: the sample is a valid
/// point owned by `site`, the parameter lies in `[0, 1]`, and the point
/// `site + t (point - site)` is strictly closer to `competitor` than to `site` (under
/// the first tensor that applies there, and, on a boundary between piecewise-constant
/// elements, some site is strictly closer under each other tensor too, so the point is
/// outside the closed region).
pub fn verify_witness(diagram: &Diagram, w: &Witness) -> bool {
    let n = diagram.sites().len();
    if w.site >= n || w.competitor >= n || w.site == w.competitor {
        return false;
    }
    if diagram.check_point(String::new, w.point).is_err() || !diagram.nearest_unchecked(w.point).contains(&w.site) {
        return false;
    }
    let t = match &w.t_exact {
        Some(r) => ParamValue::Rational(r.clone()),
        None => ParamValue::Float(w.t),
    };
    let in_unit = match &t {
        ParamValue::Float(x) => (0.0..=1.0).contains(x),
        ParamValue::Rational(r) => *r >= 0 && *r <= 1,
    };
    if !in_unit {
        return false;
    }
    let (vp, wp, q) = (diagram.sites()[w.site], diagram.sites()[w.competitor], w.point);
    match diagram.distance() {
        Distance::LabelleShewchuk => {
            ls_sign_at(
                vp,
                q,
                diagram.site_tensor(w.site),
                wp,
                diagram.site_tensor(w.competitor),
                &t,
            ) == Sign::Negative
        }
        Distance::DuWang => {
            let tensors: Vec<AlongTensor> = match diagram.metric() {
                MetricField::Uniform(t) => vec![AlongTensor::new(AlongSource::Constant(*t))],
                MetricField::PiecewiseConstant(f) => containing_triangles(f.mesh(), vp, q, &t)
                    .into_iter()
                    .map(|tri| AlongTensor::new(AlongSource::Constant(*f.tensor(tri))))
                    .collect(),
                MetricField::PiecewiseLinear(f) => containing_triangles(f.mesh(), vp, q, &t)
                    .into_iter()
                    .map(|tri| {
                        AlongTensor::new(AlongSource::Linear {
                            corners: f.mesh().triangle_corners(tri),
                            tensors: f.corner_tensors(tri),
                            v: vp,
                            q,
                        })
                    })
                    .collect(),
                MetricField::PerSite(_) => return false,
            };
            // under every applicable tensor some site must be strictly closer than v; on
            // the interior of an element that is the competitor itself, and only on a
            // piecewise-constant element boundary may another site be the one
            let beats =
                |tensor: &AlongTensor, s: usize| dw_sign_at(vp, q, diagram.sites()[s], tensor, &t) == Sign::Negative;
            !tensors.is_empty()
                && beats(&tensors[0], w.competitor)
                && tensors
                    .iter()
                    .all(|tensor| beats(tensor, w.competitor) || (0..n).any(|s| s != w.site && beats(tensor, s)))
        }
    }
}

/// The closed triangles containing `v + t (q - v)`, decided exactly.
fn containing_triangles(mesh: &crate::Mesh, v: [f64; 2], q: [f64; 2], t: &ParamValue) -> Vec<usize> {
    let cands = if v == q {
        mesh.locate(v).triangles()
    } else {
        mesh.triangles_along(v, q)
    };
    cands
        .into_iter()
        .filter(|&tri| point_on_segment_in_triangle(v, q, t, &mesh.triangle_corners(tri)))
        .collect()
}

/// `f64` parameters to try, starting at `t0` and moving towards `toward`.
pub(crate) fn candidates(t0: f64, toward: f64) -> Vec<f64> {
    let mut out = vec![t0];
    let (mut up, mut down) = (t0, t0);
    for _ in 0..4 {
        up = up.next_up();
        down = down.next_down();
        out.push(up);
        out.push(down);
    }
    for k in (1..=60).rev() {
        out.push(t0 + (toward - t0) * 0.5f64.powi(k));
    }
    out.retain(|t| t.is_finite());
    out
}
