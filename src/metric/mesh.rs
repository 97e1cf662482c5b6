//! A triangle mesh held in a spade constrained triangulation, with exact point location.
//!
//! The mesh is given explicitly (vertices and triangles). Every triangle edge becomes a
//! constraint edge of a spade [`ConstrainedDelaunayTriangulation`]; the mesh is accepted
//! only if the triangulation reproduces exactly the given triangles, so spade's exact
//! point location (robust orientation tests) answers "which triangle" for us. Topology
//! questions go through spade's handles; positions are read from `vertices`.

use super::poly::{lift2, orient};
use crate::arith::{decide, Approx, Exact, Sign};
use crate::error::{check_finite, InputError, MeshError};
use crate::index::compact;
use spade::handles::{FixedFaceHandle, InnerTag};
use spade::{ConstrainedDelaunayTriangulation, HierarchyHintGenerator, Intersection, LineIntersectionIterator, Point2};

/// The triangulation holding a mesh. Its hint generator is spade's hierarchy: a
/// lookup that is given a hint writes nothing, so threads locating points at the same
/// time share no mutable state (spade's default generator stores the last vertex found
/// in one atomic, which every lookup writes).
type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>, (), (), (), HierarchyHintGenerator<f64>>;
use spade::{PositionInTriangulation, Triangulation};
use std::collections::HashMap;

/// Where a point lies relative to the mesh. Triangle indices are those of the input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// Strictly inside one triangle.
    Triangle(usize),
    /// On an edge: the one or two triangles sharing it.
    Edge(Vec<usize>),
    /// On a mesh vertex: every triangle around it.
    Vertex(Vec<usize>),
    /// Outside the union of the triangles.
    Outside,
}

impl Location {
    /// The triangles whose closures contain the point, in increasing order.
    pub fn triangles(&self) -> Vec<usize> {
        let mut t = match self {
            Location::Triangle(t) => vec![*t],
            Location::Edge(ts) | Location::Vertex(ts) => ts.clone(),
            Location::Outside => Vec::new(),
        };
        t.sort_unstable();
        t
    }
}

/// Where the last of a run of point locations ended ([`Mesh::locate_with_hint`]): a
/// mesh vertex of the simplex found, and the triangle when the point was strictly
/// inside one. Any value is valid (a wrong hint only costs time).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct LocateHint {
    vertex: usize,
    triangle: Option<usize>,
}

/// A conforming triangle mesh whose union is convex.
#[derive(Clone)]
pub struct Mesh {
    vertices: Vec<[f64; 2]>,
    /// Counter-clockwise vertex indices.
    triangles: Vec<[usize; 3]>,
    cdt: Cdt,
    /// Spade face index to input triangle index.
    face_triangle: Vec<usize>,
    /// Per triangle, the triangles sharing an edge with it (`u32::MAX` past the last),
    /// formed on first use.
    neighbors: std::sync::OnceLock<Vec<[u32; 3]>>,
}

impl std::fmt::Debug for Mesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mesh")
            .field("vertices", &self.vertices.len())
            .field("triangles", &self.triangles.len())
            .finish()
    }
}

/// The smallest nonzero coordinate magnitude a mesh, or a point of a diagram with a mesh
/// metric, may have: `2^-142` (the range in which spade's and robust's orientation tests
/// are exact).
pub const MIN_MESH_COORDINATE: f64 = spade::MIN_ALLOWED_VALUE;

/// The largest coordinate magnitude a mesh, or a point of a diagram with a mesh metric,
/// may have: `2^201`.
pub const MAX_MESH_COORDINATE: f64 = spade::MAX_ALLOWED_VALUE;

/// Checks a point against the range in which mesh point location is exact: each
/// coordinate zero, or of magnitude in [`MIN_MESH_COORDINATE`]`..=`[`MAX_MESH_COORDINATE`].
/// `item` names the point in the error.
///
/// ```
/// use orphanfree::metric::check_mesh_range;
/// assert!(check_mesh_range(|| "sample 3".into(), [0.0, 0.5]).is_ok());
/// let e = check_mesh_range(|| "sample 3".into(), [1e-50, 0.5]).unwrap_err();
/// assert!(e.to_string().contains("sample 3: coordinate 1e-50 is outside the range"), "{e}");
/// ```
pub fn check_mesh_range(item: impl Fn() -> String, p: [f64; 2]) -> Result<(), InputError> {
    check_finite(&item, &p)?;
    for v in p {
        if spade::validate_coordinate(v).is_err() {
            return Err(InputError::BadMesh(MeshError::OutsideExactRange {
                item: item(),
                value: v,
            }));
        }
    }
    Ok(())
}

/// `p` with every coordinate of magnitude below [`MIN_MESH_COORDINATE`] (2^-142)
/// replaced by 0, for points the crate generates (samples, candidates) and for a caller's
/// own generated points: what comes out of a box in the range is in the range. For `p` in a
/// box whose corners pass [`check_mesh_range`], the result is in the same box and passes
/// it too: a coordinate `x != 0` with `|x| < 2^-142` lies between corners `lo <= x <= hi`
/// that are each 0 or of magnitude at least 2^-142, so `lo <= 0 <= hi`; and
/// `|x| <= max(|lo|, |hi|) <= 2^201` already.
///
/// ```
/// use orphanfree::metric::{check_mesh_range, flush_to_mesh_range};
/// let p = flush_to_mesh_range([1e-50, 0.5]);
/// assert_eq!(p, [0.0, 0.5]);
/// assert!(check_mesh_range(String::new, p).is_ok());
/// ```
pub fn flush_to_mesh_range(p: [f64; 2]) -> [f64; 2] {
    p.map(|x| if x.abs() < spade::MIN_ALLOWED_VALUE { 0.0 } else { x })
}

/// The orientation of `(a, b, c)`, decided exactly: `Positive` when `c` lies strictly
/// left of the directed line from `a` to `b` (a counter-clockwise turn), `Negative`
/// strictly right, `Zero` on the line. Exact for every finite input (the cascade of
/// [`crate::arith::decide`] on the polynomial [`orient`]), including magnitudes outside
/// the range of mesh point location.
///
/// This is the one geometric decision below `predicates`: the mesh needs it to validate
/// and orient its triangles, and `predicates::orientation` and `predicates::side_of_line`
/// are this function.
pub(crate) fn orientation(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Sign {
    decide(
        || orient(&lift2::<Approx>(a), &lift2(b), &lift2(c)),
        || orient(&lift2::<Exact>(a), &lift2(b), &lift2(c)),
    )
}

/// Every vertex in the exact range, and no two the same point.
fn check_vertices(vertices: &[[f64; 2]]) -> Result<(), InputError> {
    for (i, v) in vertices.iter().enumerate() {
        check_mesh_range(|| format!("mesh vertex {i}"), *v)?;
    }
    let mut seen: HashMap<(u64, u64), usize> = HashMap::new();
    for (i, v) in vertices.iter().enumerate() {
        // +0.0 and -0.0 are the same point
        let key = ((v[0] + 0.0).to_bits(), (v[1] + 0.0).to_bits());
        if let Some(j) = seen.insert(key, i) {
            return Err(InputError::BadMesh(MeshError::DuplicateVertex { first: j, second: i }));
        }
    }
    Ok(())
}

/// The given triangles, checked and oriented.
struct Oriented {
    /// Counter-clockwise vertex indices, by triangle.
    triangles: Vec<[usize; 3]>,
    /// The triangle of each sorted vertex triple.
    by_vertices: HashMap<[usize; 3], usize>,
    /// Every edge once, as sorted vertex pairs, in increasing order.
    edges: Vec<[usize; 2]>,
}

/// The triangles made counter-clockwise (decided exactly), after checking their vertex
/// indices, degeneracy and duplicates.
fn orient_triangles(vertices: &[[f64; 2]], triangles: &[[usize; 3]]) -> Result<Oriented, InputError> {
    let bad = |e: MeshError| Err(InputError::BadMesh(e));
    let mut oriented = Vec::with_capacity(triangles.len());
    let mut by_vertices: HashMap<[usize; 3], usize> = HashMap::new();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i >= vertices.len()) {
            let vertices = vertices.len();
            return bad(MeshError::NoSuchVertex {
                triangle: t,
                index,
                vertices,
            });
        }
        let [a, b, c] = *tri;
        let ccw = match orientation(vertices[a], vertices[b], vertices[c]) {
            Sign::Positive => [a, b, c],
            Sign::Negative => [a, c, b],
            Sign::Zero => {
                return bad(MeshError::DegenerateTriangle {
                    triangle: t,
                    vertices: *tri,
                })
            }
        };
        oriented.push(ccw);
        let mut key = *tri;
        key.sort_unstable();
        if let Some(u) = by_vertices.insert(key, t) {
            return bad(MeshError::DuplicateTriangle { first: u, second: t });
        }
        for k in 0..3 {
            let (x, y) = (ccw[k], ccw[(k + 1) % 3]);
            edges.push([x.min(y), x.max(y)]);
        }
    }
    edges.sort_unstable();
    edges.dedup();
    Ok(Oriented {
        triangles: oriented,
        by_vertices,
        edges,
    })
}

/// The input triangle of each spade face; an error names a face of the triangulation
/// that is not among the given triangles (the union is not a convex tiling).
fn match_faces(cdt: &Cdt, by_vertices: &HashMap<[usize; 3], usize>) -> Result<Vec<usize>, InputError> {
    let mut face_triangle = vec![usize::MAX; cdt.num_all_faces()];
    for face in cdt.inner_faces() {
        let mut key = face.vertices().map(|v| v.fix().index());
        key.sort_unstable();
        match by_vertices.get(&key) {
            Some(&t) => face_triangle[face.fix().index()] = t,
            None => return Err(InputError::BadMesh(MeshError::NotConvex { vertices: key })),
        }
    }
    Ok(face_triangle)
}

impl Mesh {
    /// Builds and validates a mesh. Errors name the offending vertex or triangle
    /// ([`MeshError`]): non-finite or out-of-range coordinates, duplicate vertices,
    /// indices out of range, degenerate triangles (decided exactly), overlapping
    /// triangles, and triangle sets whose union is not convex (holes, concavities, a
    /// vertex inside a triangle).
    pub fn new(vertices: Vec<[f64; 2]>, triangles: Vec<[usize; 3]>) -> Result<Mesh, InputError> {
        check_vertices(&vertices)?;
        if triangles.is_empty() {
            return Err(InputError::BadMesh(MeshError::NoTriangles));
        }
        for (what, count) in [("vertices", vertices.len()), ("triangles", triangles.len())] {
            crate::index::within_limit(count)
                .map_err(|count| InputError::BadMesh(MeshError::TooLarge { what, count }))?;
        }
        let Oriented {
            triangles: oriented,
            by_vertices,
            edges,
        } = orient_triangles(&vertices, &triangles)?;
        let points: Vec<Point2<f64>> = vertices.iter().map(|v| Point2::new(v[0], v[1])).collect();
        let mut conflict = None;
        let cdt = Cdt::try_bulk_load_cdt(points, edges, |e| {
            conflict.get_or_insert(e);
        })
        .expect("spade rejects only coordinates, and check_vertices checked them as spade does: this is a bug in orphanfree");
        if let Some([x, y]) = conflict {
            return Err(InputError::BadMesh(MeshError::CrossingEdge { vertices: [x, y] }));
        }
        assert_eq!(
            cdt.num_vertices(),
            vertices.len(),
            "spade merges only equal points, and check_vertices rejects them: this is a bug in orphanfree"
        );
        let face_triangle = match_faces(&cdt, &by_vertices)?;
        if cdt.num_inner_faces() != triangles.len() {
            return Err(InputError::BadMesh(MeshError::Overlapping {
                given: triangles.len(),
                formed: cdt.num_inner_faces(),
            }));
        }
        Ok(Mesh {
            vertices,
            triangles: oriented,
            cdt,
            face_triangle,
            neighbors: std::sync::OnceLock::new(),
        })
    }

    /// A regular grid of `nx x ny` rectangles over the box `[min, max]`, each split into
    /// two triangles along the diagonal from its lower-left to its upper-right corner.
    /// Vertices are numbered row by row from `min`; the last row and column are exactly
    /// `max`.
    ///
    /// ```
    /// let m = orphanfree::Mesh::grid([0.0, 0.0], [1.0, 2.0], 3, 2)?;
    /// assert_eq!((m.vertices().len(), m.num_triangles()), (12, 12));
    /// assert_eq!(m.vertices()[11], [1.0, 2.0]);
    /// # Ok::<(), orphanfree::InputError>(())
    /// ```
    pub fn grid(min: [f64; 2], max: [f64; 2], nx: usize, ny: usize) -> Result<Mesh, InputError> {
        if nx == 0 || ny == 0 {
            return Err(InputError::BadMesh(MeshError::EmptyGrid { nx, ny }));
        }
        let at = |k: usize, i: usize, n: usize| {
            if i == n {
                max[k]
            } else {
                min[k] + (max[k] - min[k]) * (i as f64 / n as f64)
            }
        };
        let mut vertices = Vec::with_capacity((nx + 1) * (ny + 1));
        for j in 0..=ny {
            for i in 0..=nx {
                vertices.push([at(0, i, nx), at(1, j, ny)]);
            }
        }
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut triangles = Vec::with_capacity(2 * nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Mesh::new(vertices, triangles)
    }

    /// The vertices.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// The number of triangles.
    pub fn num_triangles(&self) -> usize {
        self.triangles.len()
    }

    /// The vertex indices of triangle `t`, counter-clockwise.
    pub fn triangle(&self, t: usize) -> [usize; 3] {
        self.triangles[t]
    }

    /// The corner positions of triangle `t`, counter-clockwise.
    pub fn triangle_corners(&self, t: usize) -> [[f64; 2]; 3] {
        self.triangles[t].map(|i| self.vertices[i])
    }

    fn face_to_triangle(&self, f: FixedFaceHandle<InnerTag>) -> usize {
        let t = self.face_triangle[f.index()];
        assert!(t != usize::MAX, "unmapped mesh face: this is a bug in orphanfree");
        t
    }

    /// Exact point location. `p` must satisfy the mesh coordinate range (checked at
    /// the door by `Diagram::new` and the walk's inputs).
    pub fn locate(&self, p: [f64; 2]) -> Location {
        self.location_of(self.cdt.locate(Point2::new(p[0], p[1])))
    }

    /// [`Mesh::locate`] for a run of nearby queries, with the same answer (see
    /// [`LocateHint`]): first, whether `p` lies strictly inside the triangle the last
    /// query found, which holds when the filter proves the three orientation signs of
    /// `p` against its counter-clockwise edges positive (a certain filter sign is the
    /// exact sign, and strictly left of every edge is the open triangle, the one
    /// location of such a point); otherwise, also when a sign is uncertain, spade's walk
    /// started at the last query's vertex. Both ways are exact, so the hint changes the
    /// cost, never the answer. The filter signs are not counted as the cascade's
    /// decisions ([`crate::arith::stage_counts`]) and are skipped under
    /// [`crate::internals::with_exact_only`]: they only choose between two ways to the same
    /// answer, and the walk's counts must not depend on where a run of locations
    /// started, which varies with the order in which threads reach the sites.
    pub(crate) fn locate_with_hint(&self, p: [f64; 2], hint: &mut LocateHint) -> Location {
        if let Some(t) = hint.triangle.filter(|_| !crate::arith::is_exact_only()) {
            if self.proven_strictly_inside(t, p) {
                return Location::Triangle(t);
            }
        }
        let location = self.locate_from(p, &mut hint.vertex);
        hint.triangle = match location {
            Location::Triangle(t) => Some(t),
            _ => None,
        };
        location
    }

    /// Whether `p` is proven to lie strictly inside triangle `t` (in the open triangle):
    /// the filter proves the three orientation signs of `p` against the triangle's
    /// counter-clockwise edges positive (a certain filter sign is the exact sign, and
    /// strictly left of every edge is the open triangle). `false` claims nothing. The
    /// signs are not counted as the cascade's decisions ([`crate::arith::stage_counts`])
    /// and the answer does not depend on [`crate::internals::with_exact_only`]; a caller
    /// that must follow it, as [`Mesh::locate_with_hint`] does, checks it first.
    pub(crate) fn proven_strictly_inside(&self, t: usize, p: [f64; 2]) -> bool {
        let c = self.triangle_corners(t);
        let left = |k: usize| orient(&lift2::<Approx>(c[k]), &lift2(c[(k + 1) % 3]), &lift2(p)).certain_sign();
        (0..3).all(|k| left(k) == Some(Sign::Positive))
    }

    /// [`Mesh::locate`] starting the search at mesh vertex `*hint` (any index; one out
    /// of range starts at vertex 0), which is then set to a vertex of the simplex
    /// found. The answer is the same as [`Mesh::locate`]'s: both are spade's one
    /// location walk (`locate_with_hint_fixed_core`), which decides with exact
    /// orientation tests only and stops at the unique face, edge or vertex holding
    /// `p`; the start changes the path, never the answer.
    fn locate_from(&self, p: [f64; 2], hint: &mut usize) -> Location {
        let start = spade::handles::FixedVertexHandle::from_index(*hint);
        let position = self.cdt.locate_with_hint(Point2::new(p[0], p[1]), start);
        *hint = match position {
            PositionInTriangulation::OnFace(f) => self.cdt.face(f).vertices()[0].fix().index(),
            PositionInTriangulation::OnEdge(e) => self.cdt.directed_edge(e).from().fix().index(),
            PositionInTriangulation::OnVertex(v) => v.index(),
            PositionInTriangulation::OutsideOfConvexHull(e) => self.cdt.directed_edge(e).from().fix().index(),
            PositionInTriangulation::NoTriangulation => 0,
        };
        self.location_of(position)
    }

    fn location_of(&self, position: PositionInTriangulation) -> Location {
        match position {
            PositionInTriangulation::OnFace(f) => Location::Triangle(self.face_to_triangle(f)),
            PositionInTriangulation::OnEdge(e) => {
                let e = self.cdt.directed_edge(e);
                let ts = [e.face(), e.rev().face()]
                    .iter()
                    .filter_map(|f| f.as_inner().map(|f| self.face_to_triangle(f.fix())))
                    .collect();
                Location::Edge(ts)
            }
            PositionInTriangulation::OnVertex(v) => {
                let ts = self
                    .cdt
                    .vertex(v)
                    .out_edges()
                    .filter_map(|e| e.face().as_inner().map(|f| self.face_to_triangle(f.fix())))
                    .collect();
                Location::Vertex(ts)
            }
            PositionInTriangulation::OutsideOfConvexHull(_) | PositionInTriangulation::NoTriangulation => {
                Location::Outside
            }
        }
    }

    /// Every triangle whose closure meets the segment `[a, b]` (a superset is allowed:
    /// callers clip exactly), in increasing order.
    pub fn triangles_along(&self, a: [f64; 2], b: [f64; 2]) -> Vec<usize> {
        let mut out = self.locate(a).triangles();
        out.extend(self.locate(b).triangles());
        self.push_crossed(a, b, &mut out);
        out.sort_unstable();
        out.dedup();
        out
    }

    /// [`Mesh::triangles_along`] into `out` (cleared first), locating the ends with
    /// [`Mesh::locate_with_hint`] (the same locations), for a run of nearby segments.
    pub(crate) fn triangles_along_into(&self, a: [f64; 2], b: [f64; 2], hint: &mut LocateHint, out: &mut Vec<usize>) {
        out.clear();
        for p in [a, b] {
            match self.locate_with_hint(p, hint) {
                Location::Triangle(t) => out.push(t),
                Location::Edge(ts) | Location::Vertex(ts) => out.extend(ts),
                Location::Outside => {}
            }
        }
        self.push_crossed(a, b, out);
        out.sort_unstable();
        out.dedup();
    }

    /// Pushes the triangles on both sides of every edge and around every vertex that
    /// spade's line walk from `a` to `b` meets (with repeats).
    fn push_crossed(&self, a: [f64; 2], b: [f64; 2], out: &mut Vec<usize>) {
        let from = Point2::new(a[0], a[1]);
        let to = Point2::new(b[0], b[1]);
        if from != to {
            for event in LineIntersectionIterator::new(&self.cdt, from, to) {
                match event {
                    Intersection::EdgeIntersection(e) | Intersection::EdgeOverlap(e) => {
                        for f in [e.face(), e.rev().face()] {
                            if let Some(f) = f.as_inner() {
                                out.push(self.face_to_triangle(f.fix()));
                            }
                        }
                    }
                    Intersection::VertexIntersection(v) => {
                        for e in v.out_edges() {
                            if let Some(f) = e.face().as_inner() {
                                out.push(self.face_to_triangle(f.fix()));
                            }
                        }
                    }
                }
            }
        }
    }

    /// Every edge shared by two triangles, as `(x, y, left, right)`: the vertex indices of
    /// the edge and the triangles on its left and right when walking from `x` to `y`.
    pub fn interior_edges(&self) -> Vec<(usize, usize, usize, usize)> {
        self.cdt
            .undirected_edges()
            .filter_map(|e| {
                let d = e.as_directed();
                let (left, right) = (d.face().as_inner()?, d.rev().face().as_inner()?);
                let [x, y] = [d.from(), d.to()].map(|v| v.fix().index());
                Some((
                    x,
                    y,
                    self.face_to_triangle(left.fix()),
                    self.face_to_triangle(right.fix()),
                ))
            })
            .collect()
    }

    /// The triangles sharing an edge with triangle `t` (one to three).
    pub fn triangle_neighbors(&self, t: usize) -> impl Iterator<Item = usize> + '_ {
        let all = self.neighbors.get_or_init(|| {
            let mut n = vec![[u32::MAX; 3]; self.triangles.len()];
            let mut add = |a: usize, b: usize| {
                if let Some(slot) = n[a].iter_mut().find(|x| **x == u32::MAX) {
                    *slot = compact(b);
                }
            };
            for (_, _, left, right) in self.interior_edges() {
                add(left, right);
                add(right, left);
            }
            n
        });
        all[t].iter().take_while(|&&x| x != u32::MAX).map(|&x| x as usize)
    }

    /// The triangles around mesh vertex `i`.
    pub fn triangles_around(&self, i: usize) -> Vec<usize> {
        let handle = spade::handles::FixedVertexHandle::from_index(i);
        let mut t: Vec<usize> = self
            .cdt
            .vertex(handle)
            .out_edges()
            .filter_map(|e| e.face().as_inner().map(|f| self.face_to_triangle(f.fix())))
            .collect();
        t.sort_unstable();
        t.dedup();
        t
    }

    /// `true` when the closed box `[min, max]` lies inside the union of the triangles
    /// (the union is convex, so checking the four corners is exact and sufficient).
    pub fn covers_box(&self, min: [f64; 2], max: [f64; 2]) -> bool {
        [[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]]
            .iter()
            .all(|&c| self.locate(c) != Location::Outside)
    }
}
