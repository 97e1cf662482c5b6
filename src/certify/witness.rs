//! Witnesses: exact, re-checkable proofs that a region is not star-shaped from its site.

use crate::arith::Sign;
use crate::diagram::{Diagram, Distance};
use crate::error::InputError;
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

/// Why [`verify_witness`] rejects a witness, in the order the checks run.
#[derive(Clone, Debug, PartialEq)]
pub enum WitnessRejected {
    /// The site or the competitor is not a site index of the diagram.
    NoSuchSite {
        /// The index named.
        index: usize,
        /// How many sites the diagram has.
        sites: usize,
    },
    /// The competitor is the site itself.
    CompetitorIsSite,
    /// The sample is not a valid query point of the diagram (not finite, outside the
    /// domain, or outside the exact range of mesh point location).
    BadPoint(InputError),
    /// The sample is not owned by the site: the site is not among its nearest sites.
    NotOwned,
    /// The parameter (`t_exact` when present, else `t`) is outside `[0, 1]` (or NaN).
    ParameterOutOfRange,
    /// At the violating point the competitor is not strictly closer than the site (under
    /// the first tensor that applies there). A tie is not a violation: regions are closed.
    CompetitorNotCloser,
    /// The violating point lies on a boundary between piecewise-constant elements, and
    /// under the tensor of this triangle no site is strictly closer than the site: the
    /// point is in the site's closed region.
    InRegionUnder {
        /// The triangle.
        triangle: usize,
    },
    /// The violating point lies in no mesh triangle. A valid diagram's mesh covers its
    /// domain, so this does not happen; it is reported rather than assumed.
    OutsideMesh,
}

impl std::fmt::Display for WitnessRejected {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WitnessRejected::NoSuchSite { index, sites } => {
                write!(
                    f,
                    "site {index}: no such site (the diagram has {sites}, indexed from 0)"
                )
            }
            WitnessRejected::CompetitorIsSite => write!(f, "the competitor is the site itself"),
            WitnessRejected::BadPoint(e) => write!(f, "the sample is not a valid query point: {e}"),
            WitnessRejected::NotOwned => {
                write!(
                    f,
                    "the sample is not owned by the site (the site is not among its nearest sites)"
                )
            }
            WitnessRejected::ParameterOutOfRange => write!(f, "the parameter t is outside [0, 1]"),
            WitnessRejected::CompetitorNotCloser => write!(
                f,
                "the competitor is not strictly closer than the site at the violating point"
            ),
            WitnessRejected::InRegionUnder { triangle } => write!(
                f,
                "under the tensor of triangle {triangle} no site is strictly closer than the site at \
                 the violating point, so the point lies in the site's closed region"
            ),
            WitnessRejected::OutsideMesh => write!(f, "the violating point lies in no mesh triangle"),
        }
    }
}

impl std::error::Error for WitnessRejected {}

/// Re-verifies a witness exactly, from the diagram's inputs only: the sample is a valid
/// point owned by `site`, the parameter lies in `[0, 1]`, and the point
/// `site + t (point - site)` is strictly closer to `competitor` than to `site` (under
/// the first tensor that applies there, and, on a boundary between piecewise-constant
/// elements, some site is strictly closer under each other tensor too, so the point is
/// outside the closed region). `Err` names the first check that fails.
pub fn verify_witness(diagram: &Diagram, w: &Witness) -> Result<(), WitnessRejected> {
    let n = diagram.sites().len();
    for index in [w.site, w.competitor] {
        if index >= n {
            return Err(WitnessRejected::NoSuchSite { index, sites: n });
        }
    }
    if w.site == w.competitor {
        return Err(WitnessRejected::CompetitorIsSite);
    }
    diagram
        .check_point(|| "the witness's sample".into(), w.point)
        .map_err(WitnessRejected::BadPoint)?;
    if !diagram.nearest_unchecked(w.point).contains(&w.site) {
        return Err(WitnessRejected::NotOwned);
    }
    let t = match &w.t_exact {
        Some(r) => ParamValue::Rational(r.clone()),
        None => ParamValue::Float(w.t),
    };
    if !t.is_in_unit_interval() {
        return Err(WitnessRejected::ParameterOutOfRange);
    }
    match diagram.distance() {
        Distance::LabelleShewchuk => {
            let (vp, wp) = (diagram.sites()[w.site], diagram.sites()[w.competitor]);
            let tv = diagram.site_tensor(w.site);
            let closer = ls_sign_at(vp, w.point, tv, wp, diagram.site_tensor(w.competitor), &t) == Sign::Negative;
            closer.then_some(()).ok_or(WitnessRejected::CompetitorNotCloser)
        }
        Distance::DuWang => verify_du_wang(diagram, w, &t),
    }
}

/// The Du/Wang part of [`verify_witness`]: under every tensor that applies at the
/// violating point some site must be strictly closer than the site; in the interior of
/// an element that is the competitor itself, and only on a piecewise-constant element
/// boundary may another site be the one.
fn verify_du_wang(diagram: &Diagram, w: &Witness, t: &ParamValue) -> Result<(), WitnessRejected> {
    let (vp, q) = (diagram.sites()[w.site], w.point);
    let beats = |tensor: &AlongTensor, s: usize| dw_sign_at(vp, q, diagram.sites()[s], tensor, t) == Sign::Negative;
    let tensors: Vec<(usize, AlongTensor)> = match diagram.metric() {
        MetricField::Uniform(u) => {
            let closer = beats(&AlongTensor::new(AlongSource::Constant(*u)), w.competitor);
            return closer.then_some(()).ok_or(WitnessRejected::CompetitorNotCloser);
        }
        MetricField::PiecewiseConstant(f) => containing_triangles(f.mesh(), vp, q, t)
            .into_iter()
            .map(|tri| (tri, AlongTensor::new(AlongSource::Constant(*f.tensor(tri)))))
            .collect(),
        MetricField::PiecewiseLinear(f) => containing_triangles(f.mesh(), vp, q, t)
            .into_iter()
            .map(|tri| {
                let source = AlongSource::Linear {
                    corners: f.mesh().triangle_corners(tri),
                    tensors: f.corner_tensors(tri),
                    v: vp,
                    q,
                };
                (tri, AlongTensor::new(source))
            })
            .collect(),
        MetricField::PerSite(_) => {
            unreachable!("per-site metrics are rejected for Du/Wang: this is a bug in orphanfree")
        }
    };
    let Some(((_, first), others)) = tensors.split_first() else {
        return Err(WitnessRejected::OutsideMesh);
    };
    if !beats(first, w.competitor) {
        return Err(WitnessRejected::CompetitorNotCloser);
    }
    let n = diagram.sites().len();
    for (triangle, tensor) in others {
        if !(beats(tensor, w.competitor) || (0..n).any(|s| s != w.site && beats(tensor, s))) {
            return Err(WitnessRejected::InRegionUnder { triangle: *triangle });
        }
    }
    Ok(())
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
