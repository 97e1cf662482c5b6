//! The pieces of a Du/Wang segment: the mesh triangles it meets, the hull of their
//! tensors, the pieces on which the metric is one polynomial, and the pruning radius
//! that eigenvalue bounds over them give.

use crate::arith::{Interval, Scalar};
use crate::diagram::Diagram;
use crate::metric::{LocateHint, MetricField};
use crate::predicates::{clip_to_triangle, AlongSource, AlongTensor, ParamSource};
use crate::site_grid::pruning_radius;

/// A piece of `[v, q]` inside one mesh element (or the whole segment).
#[derive(Debug)]
pub(super) struct Piece {
    pub(super) tensor: AlongTensor,
    pub(super) lo: ParamSource,
    pub(super) hi: ParamSource,
    /// Closed triangle containing the piece (`None` for a uniform metric).
    pub(super) triangle: Option<usize>,
    pub(super) on_edge: bool,
}

/// An entrywise interval enclosure of every tensor a mesh field takes on the segment:
/// the hull of the tensors of the triangles it meets (piecewise-linear: their corner
/// tensors, since each tensor on a triangle is a convex combination of its corners').
/// `None` for a uniform field. Under closure semantics (several tensors at an edge
/// point) pruning stays sound: if `w` is farther than `v` under every tensor at `p`, it
/// is under the one that minimises `d_w(p)`, and `d_v(p)` is at most `v`'s distance
/// under that tensor.
pub(super) fn tensor_hull(diagram: &Diagram, triangles: &[usize]) -> Option<[Interval; 3]> {
    let union = |a: [Interval; 3], b: [Interval; 3]| [0, 1, 2].map(|k| a[k].union(&b[k]));
    match diagram.metric() {
        MetricField::PiecewiseLinear(f) => triangles
            .iter()
            .flat_map(|&t| f.corner_tensors(t))
            .map(|t| t.lift::<Interval>())
            .reduce(union),
        MetricField::PiecewiseConstant(f) => triangles.iter().map(|&t| f.tensor(t).lift::<Interval>()).reduce(union),
        _ => None,
    }
}

/// The mesh triangles whose closure meets `[v, q]` (none for a uniform field) into
/// `out` (cleared first), and rigorous bounds `(lo, hi)` on the eigenvalues of every
/// tensor that applies somewhere on the segment: over those triangles, so the closure
/// semantics at edges and vertices are covered. The ends are located from `hint`
/// ([`crate::Mesh::locate_with_hint`], the same locations).
pub(super) fn triangles_met_into(
    diagram: &Diagram,
    v: [f64; 2],
    q: [f64; 2],
    hint: &mut LocateHint,
    out: &mut Vec<usize>,
) -> (f64, f64) {
    let Some(mesh) = diagram.metric().mesh() else {
        out.clear();
        return diagram.triangle_eigenvalue_bounds(None);
    };
    mesh.triangles_along_into(v, q, hint, out);
    out.iter()
        .map(|&t| diagram.triangle_eigenvalue_bounds(Some(t)))
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), (l, h)| (lo.min(l), hi.max(h)))
}

/// The pieces of `[v, q]` on which the Du/Wang metric is a single polynomial, given
/// the triangles that meet it ([`triangles_met_into`]), into `out` (cleared first).
pub(super) fn pieces_into(diagram: &Diagram, v: [f64; 2], q: [f64; 2], triangles: &[usize], out: &mut Vec<Piece>) {
    out.clear();
    let mesh = match diagram.metric() {
        MetricField::Uniform(t) => {
            out.push(Piece {
                tensor: AlongTensor::new(AlongSource::Constant(*t)),
                lo: ParamSource::Zero,
                hi: ParamSource::One,
                triangle: None,
                on_edge: false,
            });
            return;
        }
        MetricField::PiecewiseConstant(f) => f.mesh(),
        MetricField::PiecewiseLinear(f) => f.mesh(),
        MetricField::PerSite(_) => {
            unreachable!("per-site metrics are rejected for Du/Wang: this is a bug in orphanfree")
        }
    };
    out.extend(triangles.iter().filter_map(|&t| {
        let corners = mesh.triangle_corners(t);
        let c = clip_to_triangle(v, q, &corners)?;
        let source = match diagram.metric() {
            MetricField::PiecewiseConstant(f) => AlongSource::Constant(*f.tensor(t)),
            MetricField::PiecewiseLinear(f) => AlongSource::Linear {
                element: f.element(t),
                v,
                q,
            },
            _ => unreachable!("a mesh field: this is a bug in orphanfree"),
        };
        Some(Piece {
            tensor: AlongTensor::new(source),
            lo: c.lo,
            hi: c.hi,
            triangle: Some(t),
            on_edge: c.on_edge,
        })
    }));
}

/// The Du/Wang pruning radius of `[v, q]`, given rigorous bounds `(lo, hi)` on the
/// eigenvalues of every tensor that applies on the segment: `d_v(p) <= hi |e|^2` and
/// `d_w(p) >= lo |p - w|^2` at every point `p` of it, with `|e|^2` and its product with
/// `hi` enclosed from above.
pub(super) fn dw_radius(vp: [f64; 2], q: [f64; 2], (lo, hi): (f64, f64)) -> f64 {
    let d = |a: f64, b: f64| Interval::from_f64(a).sub(&Interval::from_f64(b));
    let (ex, ey) = (d(q[0], vp[0]), d(q[1], vp[1]));
    let u = ex.square().add(&ey.square()).mul(&Interval::from_f64(hi)).hi();
    pruning_radius(u, lo)
}
