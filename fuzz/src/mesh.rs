//! The `mesh` target: [`Mesh::new`] on arbitrary vertices and triangles, against an
//! exact oracle of what a valid mesh is; exact point location against the oracle's
//! location; the mesh's adjacency; the piecewise-constant and piecewise-linear fields on
//! it, and a Du/Wang diagram over a box it may or may not cover.
//!
//! The oracle ([`expected`]) is written from `Mesh::new`'s documentation: the checks on
//! the input values in the order the docs give them, then the geometry. A set of
//! triangles is a valid mesh exactly when it triangulates the convex hull of the
//! vertices: no two triangles have intersecting interiors, no vertex lies in a closed
//! triangle it is not a corner of (which also rules out unused vertices, since the
//! union is the hull), and the areas add up to the hull's area, every sign and area
//! decided exactly ([`crate::exact`]).

use crate::exact::{area2, convex_hull, in_triangle, interiors_meet, orient_f, rpoint, InTriangle};
use crate::num::{pow2, ulps, Num, TensorRange, TensorSpec};
use crate::{lit2, lit_points};
use arbitrary::Arbitrary;
use orphanfree::metric::Location;
use orphanfree::{
    Diagram, Distance, Domain, InputError, Mesh, MeshError, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor,
};
use std::cmp::Ordering;
use std::fmt;

/// At most this many vertices are generated (edits may add a few).
pub const MAX_VERTICES: usize = 20;
/// At most this many triangles are given.
pub const MAX_TRIANGLES: usize = 28;
/// At most this many edits are applied.
pub const MAX_EDITS: usize = 6;
/// At most this many points are located.
pub const MAX_QUERIES: usize = 8;

/// The smallest nonzero coordinate magnitude of the mesh range, `2^-142`: the oracle's
/// own statement of the README's range (a test checks the library's constants agree).
pub const RANGE_MIN: f64 = f64::from_bits((1023 - 142) << 52);
/// The largest coordinate magnitude of the mesh range, `2^201`.
pub const RANGE_MAX: f64 = f64::from_bits((1023 + 201) << 52);

/// Whether a finite coordinate is in the range where mesh point location is exact (the
/// README's "Input format": 0, or a magnitude from `2^-142` to `2^201`).
pub fn in_range(x: f64) -> bool {
    x == 0.0 || (RANGE_MIN..=RANGE_MAX).contains(&x.abs())
}

/// How a vertex or a query point is placed.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum PointSpec {
    /// `origin + (i, j) 2^scale`.
    Lattice(i8, i8),
    /// Two numbers as given.
    Free(Num, Num),
    /// An earlier point moved `dx`, `dy` ulps.
    Near {
        /// Which earlier point.
        of: u8,
        /// Ulps in x.
        dx: i8,
        /// Ulps in y.
        dy: i8,
    },
    /// `a + (b - a) k / 16` for two earlier points, rounded (on the segment when exact).
    Between {
        /// The first point.
        a: u8,
        /// The second point.
        b: u8,
        /// The fraction, in sixteenths (`k % 17`).
        k: u8,
    },
}

/// Where the lattice sits: `origin + (i, j) 2^scale`.
#[derive(Clone, Copy, Debug)]
struct Frame {
    origin: [f64; 2],
    unit: f64,
}

fn pick(list: &[[f64; 2]], k: u8) -> Option<[f64; 2]> {
    (!list.is_empty()).then(|| list[k as usize % list.len()])
}

impl PointSpec {
    fn place(self, frame: Frame, earlier: &[[f64; 2]]) -> [f64; 2] {
        let lattice = |i: f64, j: f64| [frame.origin[0] + i * frame.unit, frame.origin[1] + j * frame.unit];
        match self {
            PointSpec::Lattice(i, j) => lattice(i as f64, j as f64),
            PointSpec::Free(x, y) => [x.value(), y.value()],
            PointSpec::Near { of, dx, dy } => {
                let o = pick(earlier, of).unwrap_or(frame.origin);
                [ulps(o[0], dx as i32), ulps(o[1], dy as i32)]
            }
            PointSpec::Between { a, b, k } => {
                let (a, b) = (
                    pick(earlier, a).unwrap_or(frame.origin),
                    pick(earlier, b).unwrap_or(lattice(1.0, 1.0)),
                );
                let s = (k % 17) as f64 / 16.0;
                [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s]
            }
        }
    }
}

/// Where the vertices and triangles come from.
#[derive(Arbitrary, Clone, Debug)]
pub enum MeshSource {
    /// A grid of `(1 + nx % 4) x (1 + ny % 4)` lattice cells, each split along the
    /// diagonal that bit `k` of `diagonals` picks for cell `k`.
    Grid {
        /// Cells in x, less one, modulo 4.
        nx: u8,
        /// Cells in y, less one, modulo 4.
        ny: u8,
        /// One bit per cell.
        diagonals: u16,
    },
    /// spade's Delaunay triangulation of the lattice points `(0, 0)`, `(8, 0)`, `(8, 8)`,
    /// `(0, 8)` and the given points (a valid mesh when they are in range).
    Delaunay(Vec<PointSpec>),
    /// Vertices and triangles as given (indices modulo the vertex count, plus one so
    /// that an index can be out of range).
    Free {
        /// The vertices.
        vertices: Vec<PointSpec>,
        /// The triangles.
        triangles: Vec<[u8; 3]>,
    },
}

/// An edit of the vertices and triangles.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum MeshEdit {
    /// Move vertex `v` by `dx`, `dy` ulps.
    Move {
        /// The vertex.
        v: u8,
        /// Ulps in x.
        dx: i8,
        /// Ulps in y.
        dy: i8,
    },
    /// Move vertex `v` to a point.
    MoveTo {
        /// The vertex.
        v: u8,
        /// Where.
        to: PointSpec,
    },
    /// Remove triangle `t`.
    Drop(u8),
    /// Give triangle `t` twice (its corners rotated).
    Duplicate(u8),
    /// Reverse the orientation of triangle `t`.
    Reverse(u8),
    /// Replace corner `k` of triangle `t` by vertex `v` (modulo the count, plus one).
    SetCorner {
        /// The triangle.
        t: u8,
        /// The corner.
        k: u8,
        /// The vertex.
        v: u8,
    },
    /// Flip the edge of triangle `t` opposite its corner `k` with the triangle across it.
    Flip {
        /// The triangle.
        t: u8,
        /// The corner.
        k: u8,
    },
    /// Split triangle `t` in three at the weighted mean of its corners (rounded).
    Split {
        /// The triangle.
        t: u8,
        /// The weights (plus one).
        w: [u8; 3],
    },
    /// Split the edge of triangle `t` opposite corner `k` at `a + (b - a) s / 2^16`
    /// (rounded), and both triangles on it.
    SplitEdge {
        /// The triangle.
        t: u8,
        /// The corner.
        k: u8,
        /// Where on the edge.
        s: u16,
    },
    /// Add a vertex no triangle uses.
    AddVertex(PointSpec),
}

/// A point to locate.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum QuerySpec {
    /// A mesh vertex.
    Vertex(u8),
    /// The rounded centroid of a triangle.
    Centroid(u8),
    /// A point on the edge of triangle `t` opposite corner `k`, at `s / 2^16` (rounded).
    OnEdge {
        /// The triangle.
        t: u8,
        /// The corner.
        k: u8,
        /// Where on the edge.
        s: u16,
    },
    /// A point placed as a vertex is.
    Point(PointSpec),
    /// Another query moved by ulps.
    Near {
        /// Which earlier query.
        of: u8,
        /// Ulps in x.
        dx: i8,
        /// Ulps in y.
        dy: i8,
    },
}

/// The raw input of the `mesh` target.
#[derive(Arbitrary, Clone)]
pub struct MeshInput {
    /// The lattice's exponent, `scale mod 361 - 150`, from `2^-150` to `2^210` (the mesh
    /// range is `2^-142` to `2^201`).
    pub scale: i16,
    /// The lattice's origin, in lattice units times `2^-8` (often 0).
    pub origin: (i8, i8),
    /// The vertices and triangles.
    pub source: MeshSource,
    /// Edits (the first [`MAX_EDITS`]).
    pub edits: Vec<MeshEdit>,
    /// Points to locate (the first [`MAX_QUERIES`]).
    pub queries: Vec<QuerySpec>,
    /// Tensors of the fields, cycled (an invalid one is the identity).
    pub tensors: Vec<TensorSpec>,
    /// Give the fields one tensor too many (bit 0) or too few (bit 1).
    pub wrong_counts: u8,
    /// Two queries whose box is the domain of a Du/Wang diagram on the mesh.
    pub domain: (u8, u8),
}

/// Tensors with diagonal entries in `[2^-8, 2^9)` and a scale `2^e`, `|e| <= 20`.
const RANGE: TensorRange = TensorRange {
    shape_exp: 8,
    scale_exp: 20,
};

/// A resolved input: what [`check_case`] checks.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshCase {
    /// The vertices.
    pub vertices: Vec<[f64; 2]>,
    /// The triangles, as given to `Mesh::new`.
    pub triangles: Vec<[usize; 3]>,
    /// The points to locate.
    pub queries: Vec<[f64; 2]>,
    /// The fields' tensors, cycled.
    pub tensors: Vec<Tensor>,
    /// See [`MeshInput::wrong_counts`].
    pub wrong_counts: u8,
    /// Indices into `queries` of the domain's corners.
    pub domain: (usize, usize),
}

impl MeshInput {
    fn frame(&self) -> Frame {
        let e = (self.scale as i32).rem_euclid(361) - 150;
        let unit = pow2(e);
        Frame {
            origin: [self.origin.0 as f64 * unit / 256.0, self.origin.1 as f64 * unit / 256.0],
            unit,
        }
    }

    /// The resolved case.
    pub fn resolve(&self) -> MeshCase {
        let frame = self.frame();
        let (mut vertices, mut triangles) = source(&self.source, frame);
        for edit in self.edits.iter().take(MAX_EDITS) {
            apply(*edit, frame, &mut vertices, &mut triangles);
        }
        triangles.truncate(MAX_TRIANGLES);
        let mut queries: Vec<[f64; 2]> = Vec::new();
        for q in self.queries.iter().take(MAX_QUERIES) {
            let p = query(*q, frame, &vertices, &triangles, &queries);
            queries.push(p);
        }
        let tensors: Vec<Tensor> = self
            .tensors
            .iter()
            .take(8)
            .map(|s| s.tensor(RANGE).unwrap_or_else(Tensor::identity))
            .collect();
        let n = queries.len().max(1);
        MeshCase {
            vertices,
            triangles,
            queries,
            tensors,
            wrong_counts: self.wrong_counts % 4,
            domain: (self.domain.0 as usize % n, self.domain.1 as usize % n),
        }
    }
}

fn source(spec: &MeshSource, frame: Frame) -> (Vec<[f64; 2]>, Vec<[usize; 3]>) {
    match spec {
        MeshSource::Grid { nx, ny, diagonals } => {
            let (nx, ny) = (1 + *nx as usize % 4, 1 + *ny as usize % 4);
            let mut vertices = Vec::new();
            for j in 0..=ny {
                for i in 0..=nx {
                    vertices.push(PointSpec::Lattice(i as i8, j as i8).place(frame, &[]));
                }
            }
            let id = |i: usize, j: usize| j * (nx + 1) + i;
            let mut triangles = Vec::new();
            for j in 0..ny {
                for i in 0..nx {
                    let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                    if diagonals >> ((j * nx + i) % 16) & 1 == 0 {
                        triangles.extend([[a, b, c], [a, c, d]]);
                    } else {
                        triangles.extend([[a, b, d], [b, c, d]]);
                    }
                }
            }
            (vertices, triangles)
        }
        MeshSource::Delaunay(points) => {
            let mut vertices: Vec<[f64; 2]> = [(0, 0), (8, 0), (8, 8), (0, 8)]
                .map(|(i, j)| PointSpec::Lattice(i, j).place(frame, &[]))
                .to_vec();
            for p in points.iter().take(MAX_VERTICES) {
                let q = p.place(frame, &vertices);
                vertices.push(q);
            }
            delaunay(&vertices).unwrap_or((vertices, Vec::new()))
        }
        MeshSource::Free {
            vertices: specs,
            triangles,
        } => {
            let mut vertices: Vec<[f64; 2]> = Vec::new();
            for p in specs.iter().take(MAX_VERTICES) {
                let q = p.place(frame, &vertices);
                vertices.push(q);
            }
            let m = vertices.len() + 1;
            let triangles = triangles
                .iter()
                .take(MAX_TRIANGLES)
                .map(|t| t.map(|i| i as usize % m))
                .collect();
            (vertices, triangles)
        }
    }
}

/// Vertices and triangles.
type Triangulation = (Vec<[f64; 2]>, Vec<[usize; 3]>);

/// spade's Delaunay triangulation of the points: its vertices (duplicates merged) and
/// faces; `None` when spade refuses a coordinate.
fn delaunay(points: &[[f64; 2]]) -> Option<Triangulation> {
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
    for p in points {
        dt.insert(Point2::new(p[0], p[1])).ok()?;
    }
    let vertices = dt.vertices().map(|v| [v.position().x, v.position().y]).collect();
    let triangles = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index()))
        .collect();
    Some((vertices, triangles))
}

fn apply(edit: MeshEdit, frame: Frame, vertices: &mut Vec<[f64; 2]>, triangles: &mut Vec<[usize; 3]>) {
    let nv = vertices.len();
    let nt = triangles.len();
    let tri = |t: u8| (nt > 0).then(|| t as usize % nt);
    match edit {
        MeshEdit::Move { v, dx, dy } if nv > 0 => {
            let p = &mut vertices[v as usize % nv];
            *p = [ulps(p[0], dx as i32), ulps(p[1], dy as i32)];
        }
        MeshEdit::MoveTo { v, to } if nv > 0 => {
            let p = to.place(frame, vertices);
            vertices[v as usize % nv] = p;
        }
        MeshEdit::Drop(t) => {
            if let Some(t) = tri(t) {
                triangles.remove(t);
            }
        }
        MeshEdit::Duplicate(t) => {
            if let Some(t) = tri(t) {
                let [a, b, c] = triangles[t];
                triangles.push([b, c, a]);
            }
        }
        MeshEdit::Reverse(t) => {
            if let Some(t) = tri(t) {
                triangles[t].swap(1, 2);
            }
        }
        MeshEdit::SetCorner { t, k, v } => {
            if let Some(t) = tri(t) {
                triangles[t][k as usize % 3] = v as usize % (nv + 1);
            }
        }
        MeshEdit::Flip { t, k } => {
            if let Some(t) = tri(t) {
                flip(triangles, t, k as usize % 3);
            }
        }
        MeshEdit::Split { t, w } => {
            if let Some(t) = tri(t) {
                let c = triangles[t].map(|i| vertices.get(i).copied().unwrap_or([0.0, 0.0]));
                let w = w.map(|x| x as f64 + 1.0);
                let total = w[0] + w[1] + w[2];
                let p = [0, 1].map(|k| (w[0] * c[0][k] + w[1] * c[1][k] + w[2] * c[2][k]) / total);
                vertices.push(p);
                let [a, b, cc] = triangles[t];
                let m = vertices.len() - 1;
                triangles[t] = [a, b, m];
                triangles.extend([[b, cc, m], [cc, a, m]]);
            }
        }
        MeshEdit::SplitEdge { t, k, s } => {
            if let Some(t) = tri(t) {
                split_edge(vertices, triangles, t, k as usize % 3, s as f64 / 65536.0);
            }
        }
        MeshEdit::AddVertex(p) => {
            let q = p.place(frame, vertices);
            vertices.push(q);
        }
        MeshEdit::Move { .. } | MeshEdit::MoveTo { .. } => {}
    }
}

/// The other triangle with the edge `{x, y}`, and its third corner.
fn across(triangles: &[[usize; 3]], t: usize, x: usize, y: usize) -> Option<(usize, usize)> {
    triangles.iter().enumerate().find_map(|(u, tri)| {
        (u != t && tri.contains(&x) && tri.contains(&y))
            .then(|| tri.iter().copied().find(|&i| i != x && i != y))
            .flatten()
            .map(|d| (u, d))
    })
}

fn flip(triangles: &mut [[usize; 3]], t: usize, k: usize) {
    let tri = triangles[t];
    let (c, x, y) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
    if let Some((u, d)) = across(triangles, t, x, y) {
        triangles[t] = [c, x, d];
        triangles[u] = [c, d, y];
    }
}

fn split_edge(vertices: &mut Vec<[f64; 2]>, triangles: &mut Vec<[usize; 3]>, t: usize, k: usize, s: f64) {
    let tri = triangles[t];
    let (c, x, y) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
    let (Some(&a), Some(&b)) = (vertices.get(x), vertices.get(y)) else {
        return;
    };
    let other = across(triangles, t, x, y);
    vertices.push([a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s]);
    let m = vertices.len() - 1;
    triangles[t] = [c, x, m];
    triangles.push([c, m, y]);
    if let Some((u, d)) = other {
        triangles[u] = [d, y, m];
        triangles.push([d, m, x]);
    }
}

fn query(
    spec: QuerySpec,
    frame: Frame,
    vertices: &[[f64; 2]],
    triangles: &[[usize; 3]],
    earlier: &[[f64; 2]],
) -> [f64; 2] {
    let corner = |i: usize| vertices.get(i).copied().unwrap_or(frame.origin);
    let tri = |t: u8| (!triangles.is_empty()).then(|| triangles[t as usize % triangles.len()].map(corner));
    let p = match spec {
        QuerySpec::Vertex(v) => pick(vertices, v).unwrap_or(frame.origin),
        QuerySpec::Centroid(t) => match tri(t) {
            Some(c) => [0, 1].map(|k| (c[0][k] + c[1][k] + c[2][k]) / 3.0),
            None => frame.origin,
        },
        QuerySpec::OnEdge { t, k, s } => match tri(t) {
            Some(c) => {
                let (a, b) = (c[(k as usize + 1) % 3], c[(k as usize + 2) % 3]);
                let s = s as f64 / 65536.0;
                [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s]
            }
            None => frame.origin,
        },
        QuerySpec::Point(p) => p.place(frame, vertices),
        QuerySpec::Near { of, dx, dy } => {
            let o = pick(earlier, of).unwrap_or(frame.origin);
            [ulps(o[0], dx as i32), ulps(o[1], dy as i32)]
        }
    };
    // a query must be in the mesh range: flush tiny coordinates as the library's own
    // points are (huge or non-finite ones are skipped by the check)
    orphanfree::metric::flush_to_mesh_range(p)
}

/// What `Mesh::new` must answer, by the oracle.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Expected {
    /// A valid mesh.
    Valid,
    /// Vertex `i` has a coordinate that is not finite.
    NonFinite(usize),
    /// Vertex `i` has a coordinate outside the mesh range.
    OutOfRange(usize),
    /// Vertex `second` is the same point as `first` (`first < second`).
    DuplicateVertex(usize, usize),
    /// No triangles.
    NoTriangles,
    /// Triangle `t` names a vertex that does not exist.
    NoSuchVertex(usize),
    /// Triangle `t` is degenerate (collinear or repeated corners).
    Degenerate(usize),
    /// Triangle `second` has the same corners as `first`.
    DuplicateTriangle(usize, usize),
    /// The triangles do not triangulate the convex hull of the vertices.
    NotATiling(&'static str),
}

/// The oracle: what `Mesh::new(vertices, triangles)` must answer (see the module docs).
pub fn expected(vertices: &[[f64; 2]], triangles: &[[usize; 3]]) -> Expected {
    for (i, v) in vertices.iter().enumerate() {
        if !v.iter().all(|x| x.is_finite()) {
            return Expected::NonFinite(i);
        }
        if !v.iter().all(|&x| in_range(x)) {
            return Expected::OutOfRange(i);
        }
    }
    // the first vertex equal to an earlier one (0.0 and -0.0 are equal)
    for (i, v) in vertices.iter().enumerate() {
        if let Some(j) = (0..i).rev().find(|&j| vertices[j] == *v) {
            return Expected::DuplicateVertex(j, i);
        }
    }
    if triangles.is_empty() {
        return Expected::NoTriangles;
    }
    for (t, tri) in triangles.iter().enumerate() {
        if tri.iter().any(|&i| i >= vertices.len()) {
            return Expected::NoSuchVertex(t);
        }
        let [a, b, c] = tri.map(|i| vertices[i]);
        if orient_f(a, b, c) == Ordering::Equal {
            return Expected::Degenerate(t);
        }
        let mut key = *tri;
        key.sort_unstable();
        if let Some(u) = triangles[..t].iter().position(|s| {
            let mut k = *s;
            k.sort_unstable();
            k == key
        }) {
            return Expected::DuplicateTriangle(u, t);
        }
    }
    let corners: Vec<[[f64; 2]; 3]> = triangles.iter().map(|t| t.map(|i| vertices[i])).collect();
    for s in 0..corners.len() {
        for t in s + 1..corners.len() {
            if interiors_meet(&corners[s], &corners[t]) {
                return Expected::NotATiling("two triangles overlap");
            }
        }
    }
    for (t, tri) in triangles.iter().enumerate() {
        for (i, v) in vertices.iter().enumerate() {
            if !tri.contains(&i) && in_triangle(&corners[t], v) != InTriangle::Outside {
                return Expected::NotATiling("a vertex lies in a triangle it is not a corner of");
            }
        }
    }
    let hull: Vec<_> = convex_hull(vertices).into_iter().map(|i| rpoint(vertices[i])).collect();
    let mut sum = rug::Rational::new();
    for c in &corners {
        sum += area2(&c.map(rpoint)).abs();
    }
    if sum != area2(&hull) {
        return Expected::NotATiling("the triangles do not cover the convex hull");
    }
    Expected::Valid
}

/// Whether `Mesh::new`'s error is the one the oracle expects.
fn error_matches(e: &InputError, x: &Expected) -> bool {
    use MeshError::*;
    match (e, x) {
        (InputError::NonFinite { item }, Expected::NonFinite(i)) => *item == format!("mesh vertex {i}"),
        (InputError::BadMesh(OutsideExactRange { item, .. }), Expected::OutOfRange(i)) => {
            *item == format!("mesh vertex {i}")
        }
        (InputError::BadMesh(DuplicateVertex { first, second }), Expected::DuplicateVertex(a, b)) => {
            (*first, *second) == (*a, *b)
        }
        (InputError::BadMesh(NoTriangles), Expected::NoTriangles) => true,
        (InputError::BadMesh(NoSuchVertex { triangle, .. }), Expected::NoSuchVertex(t)) => triangle == t,
        (InputError::BadMesh(DegenerateTriangle { triangle, .. }), Expected::Degenerate(t)) => triangle == t,
        (InputError::BadMesh(DuplicateTriangle { first, second }), Expected::DuplicateTriangle(a, b)) => {
            (*first, *second) == (*a, *b)
        }
        (InputError::BadMesh(CrossingEdge { .. } | NotConvex { .. } | Overlapping { .. }), Expected::NotATiling(_)) => {
            true
        }
        _ => false,
    }
}

/// The oracle's location of `p` in a valid mesh: the closed triangles that hold it, and
/// whether it is a vertex, on an edge or inside one triangle.
pub fn expected_location(vertices: &[[f64; 2]], triangles: &[[usize; 3]], p: [f64; 2]) -> Location {
    let mut holding = Vec::new();
    let (mut corner, mut edge) = (false, false);
    for (t, tri) in triangles.iter().enumerate() {
        match in_triangle(&tri.map(|i| vertices[i]), &p) {
            InTriangle::Outside => continue,
            InTriangle::Interior => {}
            InTriangle::Edge => edge = true,
            InTriangle::Corner => corner = true,
        }
        holding.push(t);
    }
    match holding.len() {
        0 => Location::Outside,
        _ if corner => Location::Vertex(holding),
        _ if edge => Location::Edge(holding),
        1 => Location::Triangle(holding[0]),
        _ => panic!("the oracle finds {p:?} inside several triangles {holding:?} of a valid mesh"),
    }
}

/// The fuzz target's body. Returns whether `Mesh::new` accepted the mesh.
pub fn check(input: &MeshInput) -> bool {
    check_case(&input.resolve())
}

/// The oracle's answer for an input (for statistics).
pub fn expected_for(input: &MeshInput) -> Expected {
    let c = input.resolve();
    expected(&c.vertices, &c.triangles)
}

/// Every property on one case: `Mesh::new` answers as the oracle; an accepted mesh keeps
/// the vertices, orients every triangle counter-clockwise, locates every query as the
/// oracle does and has the oracle's adjacency; the fields accept exactly one tensor per
/// triangle or vertex; a Du/Wang diagram on the piecewise-linear field accepts exactly
/// the domains the mesh covers, and finds the nearest sites brute force finds. Returns
/// whether the mesh was accepted.
pub fn check_case(case: &MeshCase) -> bool {
    let (vertices, triangles) = (&case.vertices, &case.triangles);
    let want = expected(vertices, triangles);
    let mesh = match Mesh::new(vertices.clone(), triangles.clone()) {
        Ok(mesh) => mesh,
        Err(e) => {
            assert!(
                error_matches(&e, &want),
                "Mesh::new refused with {e:?}; the oracle says {want:?}"
            );
            assert!(!e.to_string().is_empty());
            return false;
        }
    };
    assert_eq!(want, Expected::Valid, "Mesh::new accepted a mesh the oracle refuses");
    assert_eq!(mesh.vertices(), &vertices[..]);
    assert_eq!(mesh.num_triangles(), triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        let ccw = mesh.triangle(t);
        let (mut a, mut b) = (ccw, *tri);
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b, "triangle {t} keeps its corners");
        let [p, q, r] = ccw.map(|i| vertices[i]);
        assert_eq!(
            orient_f(p, q, r),
            Ordering::Greater,
            "triangle {t} is counter-clockwise"
        );
        assert_eq!(mesh.triangle_corners(t), [p, q, r]);
        let mut neighbors: Vec<usize> = mesh.triangle_neighbors(t).collect();
        neighbors.sort_unstable();
        let want: Vec<usize> = (0..triangles.len())
            .filter(|&u| u != t && triangles[u].iter().filter(|i| tri.contains(i)).count() == 2)
            .collect();
        assert_eq!(neighbors, want, "the neighbours of triangle {t}");
    }
    for i in 0..vertices.len() {
        let want: Vec<usize> = (0..triangles.len()).filter(|&t| triangles[t].contains(&i)).collect();
        assert_eq!(mesh.triangles_around(i), want, "the triangles around vertex {i}");
    }
    for &p in case
        .queries
        .iter()
        .filter(|p| p.iter().all(|&x| x.is_finite() && in_range(x)))
    {
        let found = mesh.locate(p);
        let mut found_sorted = found.clone();
        if let Location::Edge(ts) | Location::Vertex(ts) = &mut found_sorted {
            ts.sort_unstable();
        }
        let want = expected_location(vertices, triangles, p);
        assert_eq!(found_sorted, want, "locate({}) against the oracle", lit2(p));
    }
    check_fields(case, mesh);
    true
}

fn check_fields(case: &MeshCase, mesh: Mesh) {
    let (nv, nt) = (case.vertices.len(), case.triangles.len());
    let cycled = |n: usize| -> Vec<Tensor> {
        (0..n)
            .map(|k| {
                case.tensors
                    .get(k % case.tensors.len().max(1))
                    .copied()
                    .unwrap_or_else(Tensor::identity)
            })
            .collect()
    };
    let delta = |n: usize| match case.wrong_counts {
        1 => n + 1,
        2 => n - 1,
        _ => n,
    };
    let pc = PiecewiseConstant::new(mesh.clone(), cycled(delta(nt)));
    assert_eq!(
        pc.is_ok(),
        delta(nt) == nt,
        "piecewise constant with {} tensors for {nt} triangles",
        delta(nt)
    );
    let Ok(pl) = PiecewiseLinear::new(mesh, cycled(delta(nv))) else {
        assert_ne!(delta(nv), nv, "piecewise linear with one tensor per vertex");
        return;
    };
    assert_eq!(
        delta(nv),
        nv,
        "piecewise linear with {} tensors for {nv} vertices",
        delta(nv)
    );
    let Some((&a, &b)) = case.queries.get(case.domain.0).zip(case.queries.get(case.domain.1)) else {
        return;
    };
    let (lo, hi) = ([a[0].min(b[0]), a[1].min(b[1])], [a[0].max(b[0]), a[1].max(b[1])]);
    let Ok(domain) = Domain::new(lo, hi) else { return };
    let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    let covered = corners.iter().all(|c| {
        c.iter().all(|&x| in_range(x))
            && case
                .triangles
                .iter()
                .any(|t| in_triangle(&t.map(|i| case.vertices[i]), c) != InTriangle::Outside)
    });
    let diagram = Diagram::new(Distance::DuWang, domain, vec![lo, hi], MetricField::PiecewiseLinear(pl));
    assert_eq!(
        diagram.is_ok(),
        covered,
        "a diagram on the box {} {} (covered by the oracle: {covered}): {:?}",
        lit2(lo),
        lit2(hi),
        diagram.as_ref().err()
    );
    if let Ok(d) = diagram {
        for &q in case.queries.iter().filter(|q| domain.contains(**q)) {
            assert_eq!(
                d.nearest_sites(q).unwrap(),
                d.nearest_sites_brute(q).unwrap(),
                "nearest sites at {}",
                lit2(q)
            );
        }
    }
}

/// Prints the case as Rust.
impl fmt::Debug for MeshInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = self.resolve();
        let triangles: Vec<String> = c
            .triangles
            .iter()
            .map(|t| format!("[{}, {}, {}]", t[0], t[1], t[2]))
            .collect();
        let tensors: Vec<String> = c.tensors.iter().map(crate::lit_tensor).collect();
        writeln!(f, "// orphanfree mesh fuzz case")?;
        writeln!(f, "let case = orphanfree_fuzz::mesh::MeshCase {{")?;
        writeln!(f, "    vertices: {},", lit_points(&c.vertices))?;
        writeln!(f, "    triangles: vec![{}],", triangles.join(", "))?;
        writeln!(f, "    queries: {},", lit_points(&c.queries))?;
        writeln!(f, "    tensors: vec![{}],", tensors.join(", "))?;
        writeln!(f, "    wrong_counts: {},", c.wrong_counts)?;
        writeln!(f, "    domain: ({}, {}),", c.domain.0, c.domain.1)?;
        writeln!(f, "}};")?;
        writeln!(f, "orphanfree_fuzz::mesh::check_case(&case);")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Triangles = Vec<[usize; 3]>;

    #[test]
    fn the_oracles_range_is_the_librarys() {
        assert_eq!(RANGE_MIN, orphanfree::metric::MIN_MESH_COORDINATE);
        assert_eq!(RANGE_MAX, orphanfree::metric::MAX_MESH_COORDINATE);
        assert_eq!((RANGE_MIN, RANGE_MAX), (2f64.powi(-142), 2f64.powi(201)));
    }

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    fn case(vertices: &[[f64; 2]], triangles: &[[usize; 3]], queries: &[[f64; 2]]) -> MeshCase {
        MeshCase {
            vertices: vertices.to_vec(),
            triangles: triangles.to_vec(),
            queries: queries.to_vec(),
            tensors: vec![Tensor::identity()],
            wrong_counts: 0,
            domain: (0, 1),
        }
    }

    #[test]
    fn the_oracle_and_mesh_new_agree_on_known_meshes() {
        let with = |extra: [f64; 2]| [&SQUARE[..], &[extra]].concat();
        let known: Vec<(Vec<[f64; 2]>, Triangles, Expected)> = vec![
            (SQUARE.to_vec(), vec![[0, 1, 2], [0, 3, 2]], Expected::Valid),
            // the bottom side split at (0.5, 0): conforming, then with the new vertex unused
            (with([0.5, 0.0]), vec![[0, 4, 3], [4, 1, 2], [4, 2, 3]], Expected::Valid),
            (
                with([0.5, 0.0]),
                vec![[0, 1, 2], [0, 2, 3]],
                Expected::NotATiling("a vertex lies in a triangle it is not a corner of"),
            ),
            // a hanging vertex: (0.5, 0.5) on the diagonal of one triangle only
            (
                with([0.5, 0.5]),
                vec![[0, 1, 4], [1, 2, 4], [0, 2, 3]],
                Expected::NotATiling("a vertex lies in a triangle it is not a corner of"),
            ),
            // two triangles folded over one another
            (
                with([0.5, 0.25]),
                vec![[0, 1, 2], [0, 1, 4], [0, 2, 3]],
                Expected::NotATiling("two triangles overlap"),
            ),
            // an L of three unit squares' halves is not convex
            (
                vec![
                    [0.0, 0.0],
                    [1.0, 0.0],
                    [1.0, 1.0],
                    [0.0, 1.0],
                    [2.0, 0.0],
                    [2.0, 1.0],
                    [0.0, 2.0],
                    [1.0, 2.0],
                ],
                vec![[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2], [3, 2, 7], [3, 7, 6]],
                Expected::NotATiling("the triangles do not cover the convex hull"),
            ),
            (
                SQUARE.to_vec(),
                vec![[0, 1, 2], [2, 0, 1]],
                Expected::DuplicateTriangle(0, 1),
            ),
            (SQUARE.to_vec(), vec![[0, 1, 4]], Expected::NoSuchVertex(0)),
            (SQUARE.to_vec(), vec![[0, 1, 1]], Expected::Degenerate(0)),
            (SQUARE.to_vec(), vec![], Expected::NoTriangles),
            (
                vec![[0.0, 0.0], [1.0, 0.0], [-0.0, 0.0]],
                vec![[0, 1, 2]],
                Expected::DuplicateVertex(0, 2),
            ),
            (
                vec![[0.0, 0.0], [1.0, 1e-50], [0.0, 1.0]],
                vec![[0, 1, 2]],
                Expected::OutOfRange(1),
            ),
            (
                vec![[0.0, 0.0], [1.0, 0.0], [0.0, f64::NAN]],
                vec![[0, 1, 2]],
                Expected::NonFinite(2),
            ),
            // the mesh range's ends are in it, one ulp beyond is not
            (
                vec![[0.0, 0.0], [RANGE_MAX, 0.0], [0.0, RANGE_MIN]],
                vec![[0, 1, 2]],
                Expected::Valid,
            ),
            (
                vec![[0.0, 0.0], [RANGE_MAX.next_up(), 0.0], [0.0, 1.0]],
                vec![[0, 1, 2]],
                Expected::OutOfRange(1),
            ),
            (
                vec![[0.0, 0.0], [1.0, 0.0], [0.0, RANGE_MIN.next_down()]],
                vec![[0, 1, 2]],
                Expected::OutOfRange(2),
            ),
        ];
        for (vertices, triangles, want) in known {
            assert_eq!(expected(&vertices, &triangles), want, "{vertices:?} {triangles:?}");
            let accepted = check_case(&case(&vertices, &triangles, &[[0.5, 0.5], [0.25, 0.0]]));
            assert_eq!(accepted, want == Expected::Valid, "{vertices:?} {triangles:?}");
        }
    }

    #[test]
    fn locations_on_the_split_square() {
        let (v, t) = (SQUARE.to_vec(), vec![[0, 1, 2], [0, 3, 2]]);
        assert_eq!(expected_location(&v, &t, [0.5, 0.5]), Location::Edge(vec![0, 1]));
        assert_eq!(expected_location(&v, &t, [0.5, 0.0]), Location::Edge(vec![0]));
        assert_eq!(expected_location(&v, &t, [0.75, 0.25]), Location::Triangle(0));
        assert_eq!(expected_location(&v, &t, [0.0, 0.0]), Location::Vertex(vec![0, 1]));
        assert_eq!(
            expected_location(&v, &t, [0.5, 0.5f64.next_up()]),
            Location::Triangle(1)
        );
        assert_eq!(expected_location(&v, &t, [1.0, 1.0f64.next_up()]), Location::Outside);
        // the library agrees on the same points, and on a domain it covers and one it does not
        let points = [
            [0.5, 0.5],
            [0.5, 0.0],
            [0.75, 0.25],
            [0.0, 0.0],
            [0.5, 0.5f64.next_up()],
            [1.0, 1.0f64.next_up()],
        ];
        assert!(check_case(&MeshCase {
            domain: (3, 2),
            ..case(&v, &t, &points)
        }));
        assert!(check_case(&MeshCase {
            domain: (3, 5),
            ..case(&v, &t, &points)
        }));
    }
}
