//! The segment walk without pruning, as an oracle for `orphanfree::walk`: the owners of
//! a sample come from `Diagram::nearest_sites_brute`, every other site competes on every
//! segment, and every mesh triangle is clipped against it. It decides with the public
//! predicates the walk uses, in the walk's order (owners, then competitors, by increasing
//! index), so a walk whose pruning drops only competitors that are farther on the whole
//! segment reports the same site and competitor for every sample.

use orphanfree::arith::{Interval, Sign};
use orphanfree::metric::{TensorAt, TensorSource};
use orphanfree::predicates::{
    clip_to_triangle, dw_piece, ls_segment, orientation, Along, AlongSource, AlongTensor, ParamSource, TensorBox,
};
use orphanfree::{Diagram, Distance, Mesh, MetricField, Tensor, WalkReport};

/// What the walk decides for one sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Every segment from an owner stays in the owner's closed region.
    Stays,
    /// The segment from `site`, the first owner whose segment leaves, leaves its region:
    /// `competitor`, the first in index order, is strictly closer somewhere on it.
    Leaves { site: usize, competitor: usize },
    /// A piecewise-constant Du/Wang segment runs along a mesh edge and no competitor is
    /// closer off the edge: the walk decides the edge with closure semantics (`v` nearest
    /// under either element's tensor), which this oracle leaves out.
    AlongEdge,
}

/// The part of a segment `[v, q]` in one closed mesh triangle (or the whole segment).
pub struct Piece {
    pub tensor: AlongTensor,
    pub lo: ParamSource,
    pub hi: ParamSource,
    /// `None` for a uniform metric.
    pub triangle: Option<usize>,
    /// The piece runs along an edge of its triangle.
    pub on_edge: bool,
}

/// The walk's outcome for every sample, from its report.
pub fn outcomes(report: &WalkReport) -> Vec<Outcome> {
    let mut out = vec![Outcome::Stays; report.samples];
    for v in &report.violations {
        out[v.sample] = Outcome::Leaves {
            site: v.witness.site,
            competitor: v.witness.competitor,
        };
    }
    out
}

/// The unpruned walk's outcome for every sample.
pub fn walk(d: &Diagram, samples: &[[f64; 2]]) -> Vec<Outcome> {
    samples.iter().map(|&q| sample(d, q)).collect()
}

/// The unpruned walk's outcome for one sample.
pub fn sample(d: &Diagram, q: [f64; 2]) -> Outcome {
    for v in d.nearest_sites_brute(q).unwrap() {
        match segment(d, v, q) {
            Outcome::Stays => {}
            other => return other,
        }
    }
    Outcome::Stays
}

/// Whether `[v, q]` stays in the closed region of `v` (`q` owned by `v`).
pub fn segment(d: &Diagram, v: usize, q: [f64; 2]) -> Outcome {
    let vp = d.sites()[v];
    if vp == q {
        return Outcome::Stays;
    }
    let pieces = pieces(d, vp, q);
    let tv = (d.distance() == Distance::LabelleShewchuk).then(|| site_tensor(d, v));
    let first = (0..d.sites().len()).find(|&w| w != v && dips(d, vp, tv.as_ref(), q, w, &pieces));
    match first {
        Some(competitor) => Outcome::Leaves { site: v, competitor },
        None if edge_union(d) && pieces.iter().any(|p| p.on_edge) => Outcome::AlongEdge,
        None => Outcome::Stays,
    }
}

/// Every site strictly closer than `v` somewhere on `[v, q]` (off mesh edges for a
/// piecewise-constant Du/Wang field), in increasing index order.
pub fn closer_somewhere(d: &Diagram, v: usize, q: [f64; 2]) -> Vec<usize> {
    let vp = d.sites()[v];
    if vp == q {
        return Vec::new();
    }
    let pieces = pieces(d, vp, q);
    let tv = (d.distance() == Distance::LabelleShewchuk).then(|| site_tensor(d, v));
    (0..d.sites().len())
        .filter(|&w| w != v && dips(d, vp, tv.as_ref(), q, w, &pieces))
        .collect()
}

/// Segments along an edge between piecewise-constant Du/Wang elements follow closure
/// semantics.
fn edge_union(d: &Diagram) -> bool {
    d.distance() == Distance::DuWang && matches!(d.metric(), MetricField::PiecewiseConstant(_))
}

/// Whether `w` is strictly closer than `v` somewhere on `[v, q]`. `tv`: the
/// Labelle/Shewchuk tensor of `v` (`None` for Du/Wang).
fn dips(d: &Diagram, vp: [f64; 2], tv: Option<&TensorAt>, q: [f64; 2], w: usize, pieces: &[Piece]) -> bool {
    let wp = d.sites()[w];
    match tv {
        Some(tv) => matches!(ls_segment(vp, q, tv, wp, &site_tensor(d, w)), Along::Dips(_)),
        None => pieces
            .iter()
            .filter(|p| !(edge_union(d) && p.on_edge))
            .any(|p| matches!(dw_piece(vp, q, wp, &p.tensor, &p.lo, &p.hi), Along::Dips(_))),
    }
}

/// Whether the closed counter-clockwise triangle contains `p`, decided exactly.
fn contains(corners: &[[f64; 2]; 3], p: [f64; 2]) -> bool {
    (0..3).all(|k| orientation(corners[k], corners[(k + 1) % 3], p) != Sign::Negative)
}

/// The first triangle (by index) whose closure contains `p`.
fn triangle_at(mesh: &Mesh, p: [f64; 2]) -> usize {
    (0..mesh.num_triangles())
        .find(|&t| contains(&mesh.triangle_corners(t), p))
        .expect("the mesh covers the domain")
}

/// The Labelle/Shewchuk tensor of site `v`: the field at the site, from a closed triangle
/// containing it (the diagram rejects a site where piecewise-constant tensors disagree,
/// and a piecewise-linear field is continuous, so any such triangle gives it exactly).
pub fn site_tensor(d: &Diagram, v: usize) -> TensorAt {
    let s = d.sites()[v];
    TensorAt::new(match d.metric() {
        MetricField::Uniform(t) => TensorSource::Plain(*t),
        MetricField::PerSite(ts) => TensorSource::Plain(ts[v]),
        MetricField::PiecewiseConstant(f) => TensorSource::Plain(*f.tensor(triangle_at(f.mesh(), s))),
        MetricField::PiecewiseLinear(f) => {
            let t = triangle_at(f.mesh(), s);
            TensorSource::Interpolated {
                element: f.element(t),
                at: s,
            }
        }
    })
}

/// The pieces of the Du/Wang segment `[v, q]` on which the metric is one polynomial:
/// the segment clipped against every triangle of the mesh.
pub fn pieces(d: &Diagram, v: [f64; 2], q: [f64; 2]) -> Vec<Piece> {
    let clipped = |mesh: &Mesh, tensor: &dyn Fn(usize) -> AlongSource| -> Vec<Piece> {
        (0..mesh.num_triangles())
            .filter_map(|t| {
                clip_to_triangle(v, q, &mesh.triangle_corners(t)).map(|c| Piece {
                    tensor: AlongTensor::new(tensor(t)),
                    lo: c.lo,
                    hi: c.hi,
                    triangle: Some(t),
                    on_edge: c.on_edge,
                })
            })
            .collect()
    };
    match d.metric() {
        MetricField::Uniform(t) => vec![Piece {
            tensor: AlongTensor::new(AlongSource::Constant(*t)),
            lo: ParamSource::Zero,
            hi: ParamSource::One,
            triangle: None,
            on_edge: false,
        }],
        MetricField::PerSite(_) => Vec::new(),
        MetricField::PiecewiseConstant(f) => clipped(f.mesh(), &|t| AlongSource::Constant(*f.tensor(t))),
        MetricField::PiecewiseLinear(f) => clipped(f.mesh(), &|t| AlongSource::Linear {
            element: f.element(t),
            v,
            q,
        }),
    }
}

/// An entrywise enclosure of every tensor a piecewise-linear field takes on the pieces:
/// the hull of their triangles' corner tensors (each tensor on a triangle is a convex
/// combination of its corners'). `None` for other fields.
pub fn tensor_hull(d: &Diagram, pieces: &[Piece]) -> Option<TensorBox> {
    let MetricField::PiecewiseLinear(f) = d.metric() else {
        return None;
    };
    let lift = |t: &Tensor| t.lift::<Interval>();
    let hull = pieces
        .iter()
        .filter_map(|p| p.triangle)
        .flat_map(|t| f.corner_tensors(t))
        .map(|t| lift(&t))
        .reduce(|a, b| [0, 1, 2].map(|k| a[k].union(&b[k])))?;
    TensorBox::new(&hull)
}
