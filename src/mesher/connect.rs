//! An approximate anisotropic Delaunay triangulation of the sites, for the mesher's
//! smoothing (plain `f64`: it proposes neighbours, the proven dual is computed from the
//! diagram at the end).
//!
//! The Euclidean Delaunay triangulation (spade) is flipped, edge by edge, towards the
//! Delaunay triangulation of the metric: an edge `ab` between triangles `abc` and
//! `bad` is flipped to `cd` when `d` lies inside the circumscribed ellipse of `abc`
//! under the mean tensor of the four sites, and the quadrilateral is convex.

use super::field::mean;
use crate::index::compact;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// Flips at most this many times the number of triangles (the criterion takes a
/// different mean tensor for each quadrilateral, so in principle flips could cycle).
const FLIPS_PER_TRIANGLE: usize = 20;

/// No neighbour.
const NONE: u32 = u32::MAX;

/// The triangles (counter-clockwise site indices) of an approximate Delaunay
/// triangulation of `points` under the tensors `q` (one per point).
pub(crate) fn triangulate(points: &[[f64; 2]], q: &[[f64; 3]]) -> Vec<[usize; 3]> {
    let vertices: Vec<Site> = points
        .iter()
        .enumerate()
        .map(|(index, p)| Site {
            at: Point2::new(p[0], p[1]),
            index,
        })
        .collect();
    let Ok(dt) = DelaunayTriangulation::<Site>::bulk_load(vertices) else {
        return Vec::new();
    };
    let mut triangles: Vec<[usize; 3]> = dt.inner_faces().map(|f| f.vertices().map(|v| v.data().index)).collect();
    flip_all(points, q, &mut triangles);
    triangles
}

/// A site for spade, with its index.
struct Site {
    at: Point2<f64>,
    index: usize,
}

impl HasPosition for Site {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.at
    }
}

/// For each triangle and corner `k`, the triangle across the edge opposite corner `k`.
fn adjacency(triangles: &[[usize; 3]]) -> Vec<[u32; 3]> {
    let mut directed: Vec<(usize, usize, u32, u8)> = Vec::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            directed.push((tri[(k + 1) % 3], tri[(k + 2) % 3], compact(t), k as u8));
        }
    }
    directed.sort_unstable_by_key(|&(u, v, _, _)| (u, v));
    let mut adj = vec![[NONE; 3]; triangles.len()];
    for &(u, v, t, k) in &directed {
        // the opposite directed edge (v, u)
        if let Ok(i) = directed.binary_search_by_key(&(v, u), |&(a, b, _, _)| (a, b)) {
            adj[t as usize][k as usize] = directed[i].2;
        }
    }
    adj
}

/// Lawson's flips under the anisotropic criterion, with a stack of edges to check.
fn flip_all(points: &[[f64; 2]], q: &[[f64; 3]], triangles: &mut [[usize; 3]]) {
    let mut adj = adjacency(triangles);
    let mut stack: Vec<(u32, u8)> = Vec::with_capacity(3 * triangles.len());
    for (t, across) in adj.iter().enumerate() {
        for (k, &n) in across.iter().enumerate() {
            if n != NONE && compact(t) < n {
                stack.push((compact(t), k as u8));
            }
        }
    }
    let mut budget = FLIPS_PER_TRIANGLE * triangles.len();
    while let Some((t1, k1)) = stack.pop() {
        let (t1, k1) = (t1 as usize, k1 as usize);
        let t2 = adj[t1][k1];
        if t2 == NONE {
            continue;
        }
        let t2 = t2 as usize;
        let Some(k2) = (0..3).find(|&k| adj[t2][k] == compact(t1)) else {
            continue;
        };
        let (c, a, b) = (
            triangles[t1][k1],
            triangles[t1][(k1 + 1) % 3],
            triangles[t1][(k1 + 2) % 3],
        );
        let d = triangles[t2][k2];
        let (pa, pb, pc, pd) = (points[a], points[b], points[c], points[d]);
        let m = mean(&[q[a], q[b], q[c], q[d]]);
        let convex = orient(pc, pd, pa) < 0.0 && orient(pc, pd, pb) > 0.0;
        if !(convex && in_ellipse(&m, pc, pa, pb, pd)) {
            continue;
        }
        if budget == 0 {
            break;
        }
        budget -= 1;
        // the outer neighbours: of t1 = (c, a, b) across (b, c) and (c, a); of
        // t2 = (d, b, a) across (a, d) and (d, b)
        let n1a = adj[t1][(k1 + 1) % 3]; // opposite a: edge (b, c)
        let n1b = adj[t1][(k1 + 2) % 3]; // opposite b: edge (c, a)
        let n2b = adj[t2][(k2 + 1) % 3]; // opposite b: edge (a, d)
        let n2a = adj[t2][(k2 + 2) % 3]; // opposite a: edge (d, b)
                                         // t1' = (c, a, d): opposite c: (a, d) -> n2b; opposite a: (d, c) -> t2';
                                         // opposite d: (c, a) -> n1b. t2' = (d, b, c): opposite d: (b, c) -> n1a;
                                         // opposite b: (c, d) -> t1'; opposite c: (d, b) -> n2a
        triangles[t1] = [c, a, d];
        triangles[t2] = [d, b, c];
        adj[t1] = [n2b, compact(t2), n1b];
        adj[t2] = [n1a, compact(t1), n2a];
        let relink = |adj: &mut Vec<[u32; 3]>, n: u32, from: usize, to: usize| {
            if n != NONE {
                for slot in adj[n as usize].iter_mut() {
                    if *slot == compact(from) {
                        *slot = compact(to);
                    }
                }
            }
        };
        relink(&mut adj, n2b, t2, t1);
        relink(&mut adj, n1a, t1, t2);
        for (t, k) in [(t1, 0), (t1, 2), (t2, 0), (t2, 2)] {
            stack.push((compact(t), k as u8));
        }
    }
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `d` lies strictly inside the circle through `a, b, c` (counter-clockwise)
/// after the map `p -> L^T p` with `Q = L L^T` (the circumscribed ellipse of `Q`).
fn in_ellipse(q: &[f64; 3], a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let l11 = q[0].max(f64::MIN_POSITIVE).sqrt();
    let l21 = q[1] / l11;
    let l22 = (q[2] - l21 * l21).max(f64::MIN_POSITIVE).sqrt();
    let map = |p: [f64; 2]| {
        let (x, y) = (p[0] - d[0], p[1] - d[1]);
        [l11 * x + l21 * y, l22 * y]
    };
    let (a, b, c) = (map(a), map(b), map(c));
    let lift = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1];
    let det = (a[0] * (b[1] * lift(c) - c[1] * lift(b))) - (a[1] * (b[0] * lift(c) - c[0] * lift(b)))
        + (lift(a) * (b[0] * c[1] - c[0] * b[1]));
    det > 0.0
}
