//! A triangle mesh of a box domain, ready for a mesher: its boundary as `Edges` with one
//! reference per side, and the four corners of the box as `Corners` (what MMG reads to
//! keep the sides and corners of the domain), or of a triangulation that may leave part
//! of the box uncovered, its boundary cycles as `Edges` ([`MeditMesh::of_triangulation`]).

use super::error::{MeditError, MeditProblem};
use super::model::MeditMesh;
use crate::Domain;
use std::collections::HashMap;

/// The edge reference of each side of a box in [`MeditMesh::of_box`]: 1 the bottom
/// (`y = ymin`), 2 the right (`x = xmax`), 3 the top (`y = ymax`), 4 the left
/// (`x = xmin`), counter-clockwise from the bottom.
pub const BOX_SIDE_REFERENCES: [(&str, i64); 4] = [("bottom", 1), ("right", 2), ("top", 3), ("left", 4)];

impl MeditMesh {
    /// A mesh of the box `domain`: the vertices and triangles as given (references 0),
    /// every boundary edge as an `Edges` record with the reference of its side
    /// ([`BOX_SIDE_REFERENCES`]: 1 bottom `y = ymin`, 2 right `x = xmax`, 3 top
    /// `y = ymax`, 4 left `x = xmin`), and the box's four corners as `Corners`.
    ///
    /// Boundary edges are oriented counter-clockwise around the box (as in their
    /// counter-clockwise triangle) and listed side by side from the bottom, each side in
    /// that direction (the bottom by increasing x, the right by increasing y, the top by
    /// decreasing x, the left by decreasing y). Corners are listed from `(xmin, ymin)`
    /// counter-clockwise.
    ///
    /// Errors: the triangles are checked as the library checks a mesh ([`crate::Mesh::new`]:
    /// [`MeditProblem::Mesh`], numbering from 0), and a boundary edge whose ends do not
    /// both lie exactly on one side line of the box is [`MeditProblem::NotOnBox`]. Since
    /// the union of the triangles is then convex with every boundary edge on a side, the
    /// union is exactly the box, and the box's corners are vertices.
    ///
    /// ```
    /// use orphanfree::io::medit::MeditMesh;
    /// use orphanfree::{Domain, Mesh};
    /// let grid = Mesh::grid([0.0, 0.0], [2.0, 1.0], 2, 1)?;
    /// let triangles = (0..grid.num_triangles()).map(|t| grid.triangle(t)).collect();
    /// let mesh = MeditMesh::of_box(grid.vertices().to_vec(), triangles, &Domain::new([0.0, 0.0], [2.0, 1.0])?)?;
    /// assert_eq!(mesh.edges(), &[[0, 1], [1, 2], [2, 5], [5, 4], [4, 3], [3, 0]]);
    /// assert_eq!(mesh.edge_references(), &[1, 1, 2, 3, 3, 4]);
    /// assert_eq!(mesh.corners(), &[0, 2, 5, 3]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn of_box(
        vertices: Vec<[f64; 2]>,
        triangles: Vec<[usize; 3]>,
        domain: &Domain,
    ) -> Result<MeditMesh, MeditError> {
        let mesh = MeditMesh::new(vertices, triangles)?;
        let built = mesh
            .to_mesh()
            .map_err(|e| MeditError::new(None, None, MeditProblem::Mesh(e)))?;
        let (min, max) = (domain.min(), domain.max());
        let v = mesh.vertices();
        let ccw: Vec<[usize; 3]> = (0..built.num_triangles()).map(|t| built.triangle(t)).collect();
        let mut count: HashMap<[usize; 2], u32> = HashMap::new();
        let directed = |&tri: &[usize; 3]| (0..3).map(move |k| [tri[k], tri[(k + 1) % 3]]);
        for e in ccw.iter().flat_map(directed) {
            *count.entry([e[0].min(e[1]), e[0].max(e[1])]).or_default() += 1;
        }
        let mut boundary = Vec::new();
        for [a, b] in ccw.iter().flat_map(directed) {
            if count[&[a.min(b), a.max(b)]] != 1 {
                continue;
            }
            let (p, q) = (v[a], v[b]);
            let (side, along) = if p[1] == min[1] && q[1] == min[1] {
                (0, p[0])
            } else if p[0] == max[0] && q[0] == max[0] {
                (1, p[1])
            } else if p[1] == max[1] && q[1] == max[1] {
                (2, -p[0])
            } else if p[0] == min[0] && q[0] == min[0] {
                (3, -p[1])
            } else {
                let problem = MeditProblem::NotOnBox {
                    edge: [a + 1, b + 1],
                    points: [p, q],
                };
                return Err(MeditError::new(None, Some("Edges"), problem));
            };
            boundary.push((side, along, [a, b]));
        }
        boundary.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
        let refs = boundary.iter().map(|b| BOX_SIDE_REFERENCES[b.0].1).collect();
        let edges = boundary.into_iter().map(|b| b.2).collect();
        let corners = [[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]].map(|c| {
            v.iter()
                .position(|&p| p == c)
                .expect("a convex union whose boundary lies on the box is the box: this is a bug in orphanfree")
        });
        mesh.with_edges(edges, refs)?.with_corners(corners.to_vec())
    }

    /// A mesh of a triangulation with its boundary as `Edges`, as `orphanfree dual -o`
    /// and `mesh -o` write it: [`MeditMesh::of_box`] of `covered` when the triangles
    /// cover that box exactly; with `None`, the vertices and triangles as given and the
    /// boundary `cycles` (vertex indices, 0-based, each closed from its last vertex back
    /// to its first) edge by edge as `Edges` with reference 0, and no corners.
    ///
    /// Errors: those of [`MeditMesh::of_box`], or of [`MeditMesh::new`] and
    /// [`MeditMesh::with_edges`].
    ///
    /// ```
    /// use orphanfree::io::medit::MeditMesh;
    /// let v = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    /// let mesh = MeditMesh::of_triangulation(v, vec![[0, 1, 2]], &[vec![0, 1, 2]], None)?;
    /// assert_eq!(mesh.edges(), &[[0, 1], [1, 2], [2, 0]]);
    /// assert_eq!(mesh.edge_references(), &[0, 0, 0]);
    /// assert!(mesh.corners().is_empty());
    /// # Ok::<(), orphanfree::io::medit::MeditError>(())
    /// ```
    pub fn of_triangulation(
        vertices: Vec<[f64; 2]>,
        triangles: Vec<[usize; 3]>,
        cycles: &[Vec<usize>],
        covered: Option<&Domain>,
    ) -> Result<MeditMesh, MeditError> {
        if let Some(domain) = covered {
            return MeditMesh::of_box(vertices, triangles, domain);
        }
        let edges: Vec<[usize; 2]> = cycles
            .iter()
            .flat_map(|c| (0..c.len()).map(move |k| [c[k], c[(k + 1) % c.len()]]))
            .collect();
        let refs = vec![0; edges.len()];
        MeditMesh::new(vertices, triangles)?.with_edges(edges, refs)
    }
}
