//! Where the witness search looks first: `f64` estimates of a dip's vertex and of a
//! piece's ends along a segment. They choose candidate parameters only; every
//! candidate is then decided exactly, so an estimate changes which `f64` parameter a
//! witness gets, never whether there is one.
//!
//! The estimates are computed on a power-of-two normalisation of their inputs (every
//! coordinate multiplied by `2^-e`, `e` the exponent of the largest one, and every
//! tensor entry likewise), in plain `f64`. A diagram multiplied exactly by a power of
//! two has the same normalised inputs, the same real numbers rounded the same way, so
//! it gets the same estimates and hence the same witnesses, whatever the magnitudes
//! (`docs/walk.md`, "Witnesses do not depend on the scale").

use crate::metric::{interpolate_lifted, ScaledTensor, TensorAt, TensorSource};
use crate::predicates::forms::{dw_along, ls_along};
use crate::predicates::{AlongSource, AlongTensor, ParamSource};
use crate::scaling::{exponent, mul_pow2};

/// A normalisation: coordinates times `2^coords`, tensor entries times `2^tensors`.
struct Frame {
    coords: i32,
    tensors: i32,
}

/// `-e` for the exponent `e` of the largest nonzero magnitude, or 0.
fn normalizing_exponent(values: impl Iterator<Item = f64>) -> i32 {
    let max = values.fold(0.0f64, |m, x| m.max(x.abs()));
    if max > 0.0 && max.is_finite() {
        -exponent(max)
    } else {
        0
    }
}

/// The points of a tensor source (the corners and the point of an interpolation).
fn source_points(s: &TensorSource) -> Vec<[f64; 2]> {
    match s {
        TensorSource::Plain(_) => Vec::new(),
        TensorSource::Interpolated { element, at } => element.corners.iter().copied().chain([*at]).collect(),
    }
}

/// The tensor entries of a tensor source.
fn source_entries(s: &TensorSource) -> Vec<f64> {
    match s {
        TensorSource::Plain(t) => t.entries().to_vec(),
        TensorSource::Interpolated { element, .. } => element.tensors.iter().flat_map(|t| t.entries()).collect(),
    }
}

impl Frame {
    fn new(points: &[[f64; 2]], entries: &[f64]) -> Frame {
        Frame {
            coords: normalizing_exponent(points.iter().flatten().copied()),
            tensors: normalizing_exponent(entries.iter().copied()),
        }
    }

    fn p(&self, p: [f64; 2]) -> [f64; 2] {
        p.map(|x| mul_pow2(x, self.coords))
    }

    fn entries(&self, t: [f64; 3]) -> [f64; 3] {
        t.map(|x| mul_pow2(x, self.tensors))
    }

    /// A tensor source's `n / den` in the frame.
    fn source(&self, s: &TensorSource) -> ScaledTensor<f64> {
        match s {
            TensorSource::Plain(t) => ScaledTensor {
                n: self.entries(t.entries()),
                den: None,
            },
            TensorSource::Interpolated { element, at } => interpolate_lifted(
                &element.corners.map(|c| self.p(c)),
                &element.tensors.map(|t| self.entries(t.entries())),
                &self.p(*at),
            ),
        }
    }

    /// The numerators `[n0, n1]` of a tensor along `[v, q]` in the frame (`n1 = 0` for
    /// a constant one).
    fn along(&self, s: &AlongSource) -> ([f64; 3], Option<[f64; 3]>) {
        match s {
            AlongSource::Constant(t) => (self.entries(t.entries()), None),
            AlongSource::Linear { element, v, q } => {
                let corners = element.corners.map(|c| self.p(c));
                let tensors = element.tensors.map(|t| self.entries(t.entries()));
                let n0 = interpolate_lifted(&corners, &tensors, &self.p(*v)).n;
                let nq = interpolate_lifted(&corners, &tensors, &self.p(*q)).n;
                (n0, Some([0, 1, 2].map(|k| nq[k] - n0[k])))
            }
        }
    }

    /// A parameter on `[v, q]` (given in the frame) as an `f64`.
    fn param(&self, v: [f64; 2], q: [f64; 2], s: &ParamSource) -> f64 {
        let s = match *s {
            ParamSource::Crossing { x, y, rising } => ParamSource::Crossing {
                x: self.p(x),
                y: self.p(y),
                rising,
            },
            other => other,
        };
        let p = s.eval::<f64>(&v, &q);
        p.num / p.den
    }
}

/// The vertex `-b / (2a)` of the Labelle/Shewchuk `h(t)` for competitor `w` along
/// `[v, q]` (NaN or infinite when the estimate degenerates).
pub(crate) fn ls_vertex(v: [f64; 2], q: [f64; 2], tv: &TensorAt, w: [f64; 2], tw: &TensorAt) -> f64 {
    let mut points = vec![v, q, w];
    points.extend(source_points(&tv.source));
    points.extend(source_points(&tw.source));
    let mut entries = source_entries(&tv.source);
    entries.extend(source_entries(&tw.source));
    let frame = Frame::new(&points, &entries);
    let same = matches!((&tv.source, &tw.source), (TensorSource::Plain(a), TensorSource::Plain(b)) if a == b);
    let h = ls_along(
        &frame.p(v),
        &frame.p(q),
        &frame.source(&tv.source),
        &frame.p(w),
        &frame.source(&tw.source),
        same,
    );
    -h.b / (2.0 * h.a)
}

/// Estimates for a Du/Wang piece `[lo, hi]` of `[v, q]` under `tensor`, competitor `w`:
/// the piece's ends and the vertex `-b / (2a)` of `h(t)` on it.
pub(crate) fn dw_piece(
    v: [f64; 2],
    q: [f64; 2],
    w: [f64; 2],
    tensor: &AlongTensor,
    lo: &ParamSource,
    hi: &ParamSource,
) -> (f64, f64, f64) {
    let mut points = vec![v, q, w];
    let mut entries = Vec::new();
    match tensor.source() {
        AlongSource::Constant(t) => entries.extend(t.entries()),
        AlongSource::Linear { element, .. } => {
            points.extend(element.corners);
            entries.extend(element.tensors.iter().flat_map(|t| t.entries()));
        }
    }
    for s in [lo, hi] {
        if let ParamSource::Crossing { x, y, .. } = s {
            points.extend([*x, *y]);
        }
    }
    let frame = Frame::new(&points, &entries);
    let (fv, fq) = (frame.p(v), frame.p(q));
    let (n0, n1) = frame.along(tensor.source());
    let h = dw_along(&fv, &fq, &frame.p(w), &n0, n1.as_ref());
    (frame.param(fv, fq, lo), frame.param(fv, fq, hi), -h.b / (2.0 * h.a))
}
