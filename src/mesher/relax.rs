//! Moving, adding and removing the mesher's sites towards unit edges in the metric
//! (plain `f64` constructions: the proof comes after, on the exact diagram).
//!
//! - **Smoothing**: each interior site moves part of the way to the mean of the points
//!   that would make each of its triangles equilateral in the metric (ideal-point
//!   smoothing); each side site to the middle of its two neighbours along the side;
//!   corners stay. Under a locally constant metric this is the isotropic method seen
//!   through the affine map of the metric.
//! - **Splitting and collapsing**, as MMG does: an edge longer than [`LONG`] in the
//!   metric (the mean of its ends' tensors) gets its midpoint as a new site, and an edge
//!   shorter than [`SHORT`] loses one of its ends (an interior one before a side one,
//!   never a corner).

use super::connect::triangulate;
use super::field::{length, mean, Field};
use crate::Domain;
use std::collections::HashSet;

/// An edge longer than this is split (MMG2D's long-edge bound).
pub(crate) const LONG: f64 = 1.4;

/// An edge shorter than this is collapsed (MMG2D's short-edge bound).
pub(crate) const SHORT: f64 = 0.7;

/// How much of the way to its target a site moves in one smoothing step.
const DAMPING: f64 = 0.6;

/// Where a site lies on the domain box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Place {
    /// A corner of the box: it never moves.
    Corner,
    /// On side `0` (bottom, `y = ymin`), `1` (right), `2` (top) or `3` (left).
    Side(u8),
    /// Inside.
    Interior,
}

/// The place of `p` on `domain`.
pub(crate) fn place(domain: &Domain, p: [f64; 2]) -> Place {
    let (lo, hi) = (domain.min(), domain.max());
    let on = [p[1] == lo[1], p[0] == hi[0], p[1] == hi[1], p[0] == lo[0]];
    match on.iter().filter(|&&b| b).count() {
        0 => Place::Interior,
        1 => Place::Side(on.iter().position(|&b| b).expect("one side") as u8),
        _ => Place::Corner,
    }
}

/// The sites being improved, with their places and tensors.
pub(crate) struct Sites<'a> {
    pub points: Vec<[f64; 2]>,
    pub places: Vec<Place>,
    pub tensors: Vec<[f64; 3]>,
    domain: Domain,
    field: &'a Field<'a>,
}

impl<'a> Sites<'a> {
    pub fn new(points: Vec<[f64; 2]>, domain: Domain, field: &'a Field<'a>) -> Sites<'a> {
        let places = points.iter().map(|&p| place(&domain, p)).collect();
        let tensors = points.iter().map(|&p| field.at(p)).collect();
        Sites {
            points,
            places,
            tensors,
            domain,
            field,
        }
    }

    /// The approximate anisotropic Delaunay triangulation of the sites.
    pub fn triangulation(&self) -> Vec<[usize; 3]> {
        triangulate(&self.points, &self.tensors)
    }

    /// The metric length of the segment between sites `i` and `j` (their tensors'
    /// mean), as MMG measures it.
    pub fn edge_length(&self, i: usize, j: usize) -> f64 {
        let (p, q) = (self.points[i], self.points[j]);
        length(&mean(&[self.tensors[i], self.tensors[j]]), [q[0] - p[0], q[1] - p[1]])
    }

    /// The apex of the equilateral triangle on the edge `j -> k` in the metric `q`, on
    /// its left (where a counter-clockwise triangle `(i, j, k)` has `i`): in the frame
    /// `x -> L^T x` (`q = L L^T`) the apex is the midpoint plus `sqrt(3)/2` times the
    /// edge turned a quarter counter-clockwise.
    fn ideal_apex(q: &[f64; 3], pj: [f64; 2], pk: [f64; 2]) -> [f64; 2] {
        let l11 = q[0].max(f64::MIN_POSITIVE).sqrt();
        let l21 = q[1] / l11;
        let l22 = (q[2] - l21 * l21).max(f64::MIN_POSITIVE).sqrt();
        let e = [pk[0] - pj[0], pk[1] - pj[1]];
        // e' = L^T e, turned: (-e'_y, e'_x), back: (L^T)^-1
        let e1 = [l11 * e[0] + l21 * e[1], l22 * e[1]];
        let r = [-e1[1], e1[0]];
        let back = [r[0] / l11 - l21 * r[1] / (l11 * l22), r[1] / l22];
        let h = 0.5 * 3f64.sqrt();
        [0.5 * (pj[0] + pk[0]) + h * back[0], 0.5 * (pj[1] + pk[1]) + h * back[1]]
    }

    /// One smoothing step over `triangles` (see the module docs): an interior site moves
    /// towards the mean of the apexes that would make each of its triangles equilateral
    /// in the metric (the mean of its neighbours without triangles).
    pub fn smooth(&mut self, triangles: &[[usize; 3]]) {
        let n = self.points.len();
        let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut apexes: Vec<([f64; 2], usize)> = vec![([0.0, 0.0], 0); n];
        for t in triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                neighbours[a].push(b);
                neighbours[b].push(a);
                let (i, j, l) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
                let q = mean(&[self.tensors[i], self.tensors[j], self.tensors[l]]);
                let apex = Self::ideal_apex(&q, self.points[j], self.points[l]);
                let acc = &mut apexes[i];
                acc.0 = [acc.0[0] + apex[0], acc.0[1] + apex[1]];
                acc.1 += 1;
            }
        }
        let (lo, hi) = (self.domain.min(), self.domain.max());
        let mut moved = self.points.clone();
        for i in 0..n {
            let mut ns = std::mem::take(&mut neighbours[i]);
            ns.sort_unstable();
            ns.dedup();
            if ns.is_empty() {
                continue;
            }
            let p = self.points[i];
            match self.places[i] {
                Place::Corner => {}
                Place::Interior => {
                    let m = match apexes[i] {
                        (sum, count) if count > 0 => [sum[0] / count as f64, sum[1] / count as f64],
                        _ => [0, 1].map(|k| ns.iter().map(|&j| self.points[j][k]).sum::<f64>() / ns.len() as f64),
                    };
                    let target = [p[0] + DAMPING * (m[0] - p[0]), p[1] + DAMPING * (m[1] - p[1])];
                    if (0..2).all(|k| lo[k] < target[k] && target[k] < hi[k]) {
                        moved[i] = target;
                    }
                }
                Place::Side(s) => {
                    if let Some((axis, x)) = self.along_side(p, s, &ns) {
                        moved[i][axis] = x;
                    }
                }
            }
        }
        self.points = moved;
        self.tensors = self.points.iter().map(|&p| self.field.at(p)).collect();
    }

    /// Where one smoothing step moves a site at `p` on side `s` with neighbours `ns`:
    /// `(axis, x)`, the coordinate along the side that changes and its new value, part
    /// of the way to the middle of its two neighbours on the side (corners included);
    /// `None` when it lacks one of them or the move would not stay strictly between them.
    fn along_side(&self, p: [f64; 2], s: u8, ns: &[usize]) -> Option<(usize, f64)> {
        // along the side, between the two neighbours on it
        let axis = if s % 2 == 0 { 0 } else { 1 };
        let along: Vec<f64> = ns
            .iter()
            .filter(|&&j| matches!(self.places[j], Place::Corner) || self.places[j] == Place::Side(s))
            .map(|&j| self.points[j][axis])
            .collect();
        let (below, above) = (
            along
                .iter()
                .copied()
                .filter(|&x| x < p[axis])
                .fold(f64::NEG_INFINITY, f64::max),
            along
                .iter()
                .copied()
                .filter(|&x| x > p[axis])
                .fold(f64::INFINITY, f64::min),
        );
        if below.is_finite() && above.is_finite() {
            let x = p[axis] + DAMPING * (0.5 * (below + above) - p[axis]);
            if x > below && x < above {
                return Some((axis, x));
            }
        }
        None
    }

    /// Splits the long edges and collapses the short ones of `triangles` (see the module
    /// docs). Returns how many sites were added and removed.
    pub fn split_and_collapse(&mut self, triangles: &[[usize; 3]]) -> (usize, usize) {
        let mut edges: Vec<(usize, usize)> = triangles
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let mut removed: HashSet<usize> = HashSet::new();
        let mut busy: HashSet<usize> = HashSet::new();
        let mut added: Vec<[f64; 2]> = Vec::new();
        for &(a, b) in &edges {
            let l = self.edge_length(a, b);
            if l > LONG && !busy.contains(&a) && !busy.contains(&b) {
                let (pa, pb) = (self.points[a], self.points[b]);
                let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
                // a side edge's midpoint stays exactly on the side
                let same_side = match (self.places[a], self.places[b]) {
                    (Place::Side(s), Place::Side(t)) if s == t => Some(s),
                    (Place::Side(s), Place::Corner) | (Place::Corner, Place::Side(s)) => Some(s),
                    _ => None,
                };
                let on_box = |p: [f64; 2]| place(&self.domain, p) != Place::Interior;
                let ok = match same_side {
                    Some(_) => on_box(mid) && mid != pa && mid != pb,
                    None => !on_box(mid),
                };
                if ok {
                    added.push(mid);
                    busy.insert(a);
                    busy.insert(b);
                }
            } else if l < SHORT && !busy.contains(&a) && !busy.contains(&b) {
                let victim = [a, b]
                    .into_iter()
                    .find(|&v| self.places[v] == Place::Interior)
                    .or_else(|| match (self.places[a], self.places[b]) {
                        (Place::Side(s), Place::Side(t)) if s == t => Some(b),
                        (Place::Side(_), Place::Corner) => Some(a),
                        (Place::Corner, Place::Side(_)) => Some(b),
                        _ => None,
                    });
                if let Some(v) = victim {
                    removed.insert(v);
                    busy.insert(a);
                    busy.insert(b);
                }
            }
        }
        let mut points: Vec<[f64; 2]> = (0..self.points.len())
            .filter(|i| !removed.contains(i))
            .map(|i| self.points[i])
            .collect();
        let counts = (added.len(), removed.len());
        points.extend(added);
        *self = Sites::new(points, self.domain, self.field);
        counts
    }
}
