//! Witnesses: exact, re-checkable proofs that a region is not star-shaped from its site.

use crate::arith::Sign;
use crate::diagram::{Diagram, Distance};
use crate::error::InputError;
use crate::metric::MetricField;
use crate::predicates::{dw_sign_at, ls_sign_at, point_on_segment_in_triangle, AlongSource, AlongTensor, ParamValue};
use rug::Rational;

/// A proof that the segment from site `site` to `point` leaves the closed region of
/// `site`: `point` is owned by `site` (it is among its nearest sites), and at
/// `p = site + t (point - site)`, under every tensor that applies at `p`, some site is
/// strictly closer to `p` than `site`: `competitor`, except under the tensors of the
/// triangles listed in [`Witness::per_triangle`], where the site listed with the
/// triangle is.
///
/// Only a Du/Wang piecewise-constant field has points where several different tensors
/// apply (a mesh edge or vertex, closure semantics), and only there may
/// `per_triangle` be non-empty: when no single site is strictly closer under all of
/// them. Everywhere else `competitor` alone is the proof.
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
    /// A site strictly closer than `v` at the violating point (under every tensor that
    /// applies there but those of [`Witness::per_triangle`]).
    pub competitor: usize,
    /// Where `competitor` is not strictly closer under some tensor that applies at the
    /// violating point (a piecewise-constant edge or vertex): for each such triangle, a
    /// site that is. Empty in every other case, in increasing triangle order.
    pub per_triangle: Vec<TriangleCompetitor>,
}

/// A site strictly closer than the witness's site at the violating point under the
/// tensor of one triangle (see [`Witness::per_triangle`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleCompetitor {
    /// The triangle whose tensor applies at the violating point.
    pub triangle: usize,
    /// A site strictly closer than the witness's site under that tensor.
    pub competitor: usize,
}

impl Witness {
    /// A witness with one competitor, strictly closer under every tensor that applies
    /// at the violating point, and an `f64` parameter.
    pub fn new(site: usize, point: [f64; 2], t: f64, competitor: usize) -> Witness {
        Witness {
            site,
            point,
            t,
            t_exact: None,
            competitor,
            per_triangle: Vec::new(),
        }
    }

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
    /// At the violating point the site named for a tensor that applies there (the
    /// competitor, or the one listed with the triangle in
    /// [`Witness::per_triangle`]) is not strictly closer than the site. `triangle` is
    /// that tensor's triangle (`None` for a tensor that belongs to no triangle: the
    /// sites' own under Labelle/Shewchuk, or a uniform one). A tie is not a violation:
    /// regions are closed.
    CompetitorNotCloser {
        /// The triangle whose tensor it is, if any.
        triangle: Option<usize>,
    },
    /// [`Witness::per_triangle`] lists a triangle whose tensor does not apply at the
    /// violating point (its closure does not hold the point, or the field is not
    /// piecewise constant), or lists one twice.
    NotApplicable {
        /// The triangle listed.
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
            WitnessRejected::CompetitorNotCloser { triangle: None } => write!(
                f,
                "the competitor is not strictly closer than the site at the violating point"
            ),
            WitnessRejected::CompetitorNotCloser { triangle: Some(t) } => write!(
                f,
                "under the tensor of triangle {t}, the site named for it is not strictly closer than \
                 the site at the violating point"
            ),
            WitnessRejected::NotApplicable { triangle } => write!(
                f,
                "per_triangle lists triangle {triangle}, whose tensor does not apply at the violating \
                 point (or lists it twice)"
            ),
            WitnessRejected::OutsideMesh => write!(f, "the violating point lies in no mesh triangle"),
        }
    }
}

impl std::error::Error for WitnessRejected {}

/// Re-verifies a witness exactly, from the diagram's inputs only: the sample is a valid
/// point owned by `site`, the parameter lies in `[0, 1]`, and at the point
/// `p = site + t (point - site)`, under every tensor that applies at `p`, the site
/// named for it (the one listed with its triangle in [`Witness::per_triangle`], else
/// `competitor`) is strictly closer to `p` than `site`, so `p` is outside the closed
/// region. `Err` names the first check that fails.
pub fn verify_witness(diagram: &Diagram, w: &Witness) -> Result<(), WitnessRejected> {
    let n = diagram.sites().len();
    let named = std::iter::once(w.competitor).chain(w.per_triangle.iter().map(|c| c.competitor));
    for index in std::iter::once(w.site).chain(named.clone()) {
        if index >= n {
            return Err(WitnessRejected::NoSuchSite { index, sites: n });
        }
    }
    if named.clone().any(|c| c == w.site) {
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
    let tensors = applying_tensors(diagram, diagram.sites()[w.site], w.point, &t);
    if tensors.is_empty() {
        return Err(WitnessRejected::OutsideMesh);
    }
    for (k, listed) in w.per_triangle.iter().enumerate() {
        let applies = tensors.iter().any(|a| a.triangle == Some(listed.triangle));
        let repeated = w.per_triangle[..k].iter().any(|c| c.triangle == listed.triangle);
        if !applies || repeated {
            return Err(WitnessRejected::NotApplicable {
                triangle: listed.triangle,
            });
        }
    }
    for applying in &tensors {
        let s = applying.named_in(w);
        if applying.closer(diagram, w.site, w.point, s, &t) != Sign::Negative {
            return Err(WitnessRejected::CompetitorNotCloser {
                triangle: applying.triangle,
            });
        }
    }
    Ok(())
}

/// A tensor that applies at a point of a segment `[v, q]`, and how distances are
/// compared under it.
pub(crate) struct Applying {
    /// The triangle it belongs to (`None`: Labelle/Shewchuk, whose sites carry their
    /// own tensors, or a uniform field).
    pub triangle: Option<usize>,
    /// The Du/Wang tensor along the segment (`None` for Labelle/Shewchuk).
    along: Option<AlongTensor>,
}

impl Applying {
    /// The site a witness names for this tensor.
    pub fn named_in(&self, w: &Witness) -> usize {
        w.per_triangle
            .iter()
            .find(|c| Some(c.triangle) == self.triangle)
            .map_or(w.competitor, |c| c.competitor)
    }

    /// The sign of `d_s(p) - d_v(p)` under this tensor at `p = v + t (q - v)` for site
    /// `v`: `Negative` when site `s` is strictly closer than `v`, exactly.
    pub fn closer(&self, diagram: &Diagram, v: usize, q: [f64; 2], s: usize, t: &ParamValue) -> Sign {
        let (vp, sp) = (diagram.sites()[v], diagram.sites()[s]);
        match &self.along {
            Some(tensor) => dw_sign_at(vp, q, sp, tensor, t),
            None => ls_sign_at(vp, q, diagram.site_tensor(v), sp, diagram.site_tensor(s), t),
        }
    }
}

/// Every tensor that applies at `v + t (q - v)`, `v` a site: Labelle/Shewchuk one (each
/// site's own), Du/Wang the metric at the point (the uniform tensor, or the tensors of
/// the closed triangles holding the point, decided exactly; in increasing triangle
/// order). Empty only if the point lies in no triangle.
pub(crate) fn applying_tensors(diagram: &Diagram, v: [f64; 2], q: [f64; 2], t: &ParamValue) -> Vec<Applying> {
    let along = |triangle: Option<usize>, source: AlongSource| Applying {
        triangle,
        along: Some(AlongTensor::new(source)),
    };
    if diagram.distance() == Distance::LabelleShewchuk {
        return vec![Applying {
            triangle: None,
            along: None,
        }];
    }
    match diagram.metric() {
        MetricField::Uniform(u) => vec![along(None, AlongSource::Constant(*u))],
        MetricField::PiecewiseConstant(f) => containing_triangles(f.mesh(), v, q, t)
            .into_iter()
            .map(|tri| along(Some(tri), AlongSource::Constant(*f.tensor(tri))))
            .collect(),
        MetricField::PiecewiseLinear(f) => containing_triangles(f.mesh(), v, q, t)
            .into_iter()
            .map(|tri| {
                let source = AlongSource::Linear {
                    element: f.element(tri),
                    v,
                    q,
                };
                along(Some(tri), source)
            })
            .collect(),
        MetricField::PerSite(_) => {
            unreachable!("per-site metrics are rejected for Du/Wang: this is a bug in orphanfree")
        }
    }
}

/// A witness for the segment from site `v` to `q` at parameter `t`, if `t` is in
/// `[0, 1]` and under every tensor that applies at `v + t (q - v)` some site of
/// `competitors` is strictly closer than `v` (decided exactly). It names one competitor
/// for all tensors when one is closer under all of them (the lowest such index), and
/// otherwise the lowest-index closer site under the first tensor as `competitor` and,
/// for each other tensor under which that one is not closer, its own lowest-index
/// closer site in `per_triangle`. Ownership of `q` is the caller's to establish.
pub(crate) fn witness_at(
    diagram: &Diagram,
    v: usize,
    q: [f64; 2],
    t: ParamValue,
    competitors: &[usize],
) -> Option<Witness> {
    if !t.is_in_unit_interval() {
        return None;
    }
    let tensors = applying_tensors(diagram, diagram.sites()[v], q, &t);
    let mut closer: Vec<Vec<usize>> = Vec::with_capacity(tensors.len());
    for applying in &tensors {
        let mut here: Vec<usize> = competitors
            .iter()
            .copied()
            .filter(|&s| s != v && applying.closer(diagram, v, q, s, &t) == Sign::Negative)
            .collect();
        if here.is_empty() {
            return None;
        }
        here.sort_unstable();
        closer.push(here);
    }
    let common = closer[0].iter().copied().find(|s| closer.iter().all(|c| c.contains(s)));
    let competitor = common.unwrap_or(closer[0][0]);
    let per_triangle = tensors
        .iter()
        .zip(&closer)
        .filter(|(_, c)| !c.contains(&competitor))
        .map(|(a, c)| TriangleCompetitor {
            triangle: a
                .triangle
                .expect("only triangles' tensors differ at a point: this is a bug in orphanfree"),
            competitor: c[0],
        })
        .collect();
    let (t, t_exact) = match t {
        ParamValue::Float(t) => (t, None),
        ParamValue::Rational(r) => (r.to_f64(), Some(r)),
    };
    Some(Witness {
        site: v,
        point: q,
        t,
        t_exact,
        competitor,
        per_triangle,
    })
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
