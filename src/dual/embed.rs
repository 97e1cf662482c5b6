//! The exact embedding check of a triangle complex.
//!
//! [`check_embedding`] decides whether a complex given by points (as `f64` values,
//! exactly), triangles and lone edges, mapped to the plane linearly on each triangle,
//! is *embedded*: a pure 2-dimensional complex that is a surface with boundary (every
//! edge in one or two triangles, every vertex link one path or one cycle), every
//! triangle non-degenerate, and the map injective on the whole closed complex. The
//! checks are local and combinatorial, plus a test on the boundary cycles alone
//! (pairwise crossings and winding numbers); the degree argument makes them global.
//! The definitions, the theorem and its proof are in `docs/dual.md`, "The embedding
//! verdict".
//!
//! Every decision is exact: orientation signs ([`crate::predicates::orientation`]),
//! comparisons of input coordinates, and the exact sign of a shoelace sum (signed areas
//! of cycles, the area of the complex against the box's). A box tree only proposes
//! pairs of boundary edges.
//!
//! ```
//! use orphanfree::dual::embed::{check_embedding, EmbeddingVerdict};
//! use orphanfree::Domain;
//! // the unit square split along a diagonal, triangles given in either order
//! let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
//! let e = check_embedding(&points, &[[0, 1, 2], [0, 3, 2]], &[], &Domain::unit())?;
//! assert_eq!(e.verdict, EmbeddingVerdict::Embedded);
//! assert_eq!(e.triangles, vec![[0, 1, 2], [0, 2, 3]]); // counter-clockwise
//! assert_eq!(e.boundary, vec![vec![0, 1, 2, 3]]);
//! assert!(e.disk && e.covers_domain);
//! # Ok::<(), orphanfree::dual::embed::EmbedError>(())
//! ```

mod area;
mod boundary;
mod boxtree;
mod complex;
mod error;
mod orient;
mod segment;

pub use error::{ComplexItem, EmbedError};

use crate::arith::Sign;
use crate::predicates::orientation;
use crate::Domain;
use area::ProductSum;
use boundary::Boundary;
use complex::{Edges, FanCounter, Stars};

/// Whether the complex is embedded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EmbeddingVerdict {
    /// A surface with boundary, mapped injectively into the plane (proved by the
    /// checks of `docs/dual.md`; [`Embedding::evidence`] is empty).
    Embedded,
    /// Not embedded; [`Embedding::evidence`] says why.
    NotEmbedded,
}

/// Where a triangle folds over a neighbour.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Fold {
    /// The neighbour (an input triangle index), oriented as its component's majority.
    pub neighbor: usize,
    /// The shared edge, lower vertex index first.
    pub edge: [usize; 2],
}

/// One reason why a complex is not embedded. Each item names input indices only and
/// can be re-checked exactly from the input; each on its own proves
/// [`EmbeddingVerdict::NotEmbedded`] (what it proves is said by variant). Triangles are
/// named by their index in the input (and in [`Embedding::triangles`]), edges by their
/// two vertex indices.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum EmbeddingEvidence {
    /// Two distinct vertices of the complex are the same point (`first < second`;
    /// `0.0` and `-0.0` are one coordinate). The map is not injective on vertices.
    CoincidentPoints {
        /// The lower index.
        first: usize,
        /// The higher index.
        second: usize,
    },
    /// An edge in no triangle: the complex is not a pure 2-dimensional one.
    LoneEdge {
        /// Its two vertices, as given.
        edge: [usize; 2],
    },
    /// A triangle whose three points are collinear (orientation exactly 0): it is
    /// mapped onto a segment, not injectively.
    Flat {
        /// The triangle.
        triangle: usize,
    },
    /// An edge in three or more triangles: the complex is not a surface there, and the
    /// map is not injective (of three triangles on one segment, one is flat or two lie
    /// on the same side of it and overlap next to it).
    NonManifoldEdge {
        /// The edge, lower vertex index first.
        edge: [usize; 2],
        /// All triangles that contain it, in increasing index order.
        triangles: Vec<usize>,
    },
    /// A vertex whose star splits into `fans >= 2` fans: classes of its triangles such
    /// that no two triangles of different classes share an edge through the vertex
    /// (its link is disconnected, so not one path or one cycle). The complex is pinched
    /// there (the "bowtie"), not a surface.
    NonManifoldVertex {
        /// The vertex.
        vertex: usize,
        /// How many fans its star splits into.
        fans: usize,
    },
    /// A closed walk of triangles, each sharing an edge with the next and the last with
    /// the first, along which a combinatorial orientation, carried from each triangle
    /// to the next so that the two run along their shared edge in opposite directions,
    /// comes back reversed. No orientation is consistent, so the component is not
    /// orientable (it holds a Moebius strip) and cannot be embedded in the plane.
    /// Reported once per component, which then gets no `Inverted` items.
    NonOrientable {
        /// The walk, as input triangle indices.
        triangles: Vec<usize>,
    },
    /// In its (orientable) component, consistently oriented, this triangle's exact
    /// geometric orientation is the opposite of the majority's (ties: of the lowest
    /// index non-flat triangle). A connected consistently oriented component with both
    /// orientations is not embedded: on a path of triangles from one to the other,
    /// some triangle is flat or two neighbours have opposite orientations, which puts
    /// their third vertices strictly on the same side of their common edge, so the two
    /// overlap next to it.
    Inverted {
        /// The triangle.
        triangle: usize,
        /// A neighbour with the majority's orientation, if there is one: the pair
        /// itself is then the fold (third vertices strictly on the same side of the
        /// shared edge's line), a local proof.
        fold: Option<Fold>,
    },
    /// Two boundary edges (each in exactly one triangle) that meet other than at a
    /// shared endpoint (a crossing, a touch, or a collinear overlap, decided exactly).
    /// Near such a point the boundary is not a simple curve, and the map is not
    /// injective there. Edges are directed along their cycle in [`Embedding::boundary`].
    CrossingEdges {
        /// The edge listed first in [`Embedding::boundary`].
        first: [usize; 2],
        /// The other one.
        second: [usize; 2],
    },
    /// Points just to the left of boundary cycle `cycle` (the side of its triangles),
    /// next to its vertex `vertex`, are covered by `depth >= 2` triangles: the total
    /// winding number of all boundary cycles there is `depth` (the degree argument),
    /// so two triangles overlap. Reported when the boundary cycles are simple and
    /// pairwise disjoint.
    BadNesting {
        /// The cycle, an index into [`Embedding::boundary`].
        cycle: usize,
        /// Its first vertex, where the winding numbers were taken.
        vertex: usize,
        /// How many triangles cover points just left of the cycle near `vertex`.
        depth: usize,
    },
}

/// What [`check_embedding`] found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Embedding {
    /// The verdict.
    pub verdict: EmbeddingVerdict,
    /// The input triangles in input order, each listed counter-clockwise (by exact
    /// orientation, keeping its first vertex first) when it is not flat; a flat one as
    /// given.
    pub triangles: Vec<[usize; 3]>,
    /// Why the complex is not embedded: empty iff [`EmbeddingVerdict::Embedded`].
    /// Grouped by kind in the order of the variants of [`EmbeddingEvidence`], each kind
    /// sorted by the indices it names (lone edges in input order, crossings by their
    /// edges' places in [`Embedding::boundary`]). Not every reason need be listed: the
    /// orientation checks run only when no edge is in three triangles, the boundary
    /// checks only once every other check passed, `BadNesting` only without
    /// `CrossingEdges`.
    pub evidence: Vec<EmbeddingEvidence>,
    /// The boundary cycles as vertex index sequences (each edge from a vertex to the
    /// next, the last back to the first), each starting at its lowest index, with the
    /// triangles on their left: counter-clockwise outer cycles first, then clockwise
    /// hole cycles, each group by first vertex. Filled when the local checks passed
    /// (the complex is a consistently counter-clockwise surface with boundary; no
    /// evidence other than `CrossingEdges` and `BadNesting`), empty otherwise.
    pub boundary: Vec<Vec<usize>>,
    /// Embedded, connected, with exactly one boundary cycle and Euler characteristic
    /// `V - E + F = 1`: a triangulated disk.
    pub disk: bool,
    /// Embedded, with at least one triangle, every boundary edge on the boundary of the
    /// domain box, and the exact sum of the triangles' areas equal to the box's: the
    /// union of the triangles is exactly the closed domain box.
    pub covers_domain: bool,
}

impl Embedding {
    /// Whether the verdict is [`EmbeddingVerdict::Embedded`].
    pub fn is_embedded(&self) -> bool {
        self.verdict == EmbeddingVerdict::Embedded
    }
}

/// Decides exactly whether the complex with vertices `points` (indices into it),
/// `triangles` (unordered index triples) and `lone_edges` (edges that belong to no
/// triangle, usually none) is embedded in the plane, and whether it covers `domain`.
///
/// Errors are input that is not a complex: a non-finite point, an index out of range,
/// an item naming a point twice, a triangle or lone edge given twice, a lone edge that
/// is a side of a triangle. Points no item names are ignored (except for finiteness).
///
/// Cost: the `3F` triangle sides bucketed by vertex, sorts of the triangles' and
/// points' keys, linear passes over triangles and stars, and a box tree over the `B`
/// boundary edges with one query per edge and one ray per boundary cycle: `O(F log F +
/// B log B)` plus the pairs of boundary edges whose boxes meet and the edges whose
/// boxes the rays meet (a few per edge and per ray for the boundary of a mesh). About
/// 150 ms for 200k triangles (`docs/dual.md`, section 9).
pub fn check_embedding(
    points: &[[f64; 2]],
    triangles: &[[usize; 3]],
    lone_edges: &[[usize; 2]],
    domain: &Domain,
) -> Result<Embedding, EmbedError> {
    error::check_items(points, triangles, lone_edges)?;
    let edges = Edges::new(points.len(), triangles);
    error::check_lone_edges(lone_edges, &edges)?;
    let stars = Stars::new(points.len(), triangles);
    let signs: Vec<Sign> = triangles
        .iter()
        .map(|&[a, b, c]| orientation(points[a], points[b], points[c]))
        .collect();
    let ccw: Vec<[usize; 3]> = triangles
        .iter()
        .zip(&signs)
        .map(|(&[a, b, c], s)| if *s == Sign::Negative { [a, c, b] } else { [a, b, c] })
        .collect();

    let mut evidence = coincident_points(points, triangles, lone_edges);
    evidence.extend(lone_edges.iter().map(|&edge| EmbeddingEvidence::LoneEdge { edge }));
    evidence.extend(
        (0..triangles.len())
            .filter(|&t| signs[t] == Sign::Zero)
            .map(|triangle| EmbeddingEvidence::Flat { triangle }),
    );
    let manifold_edges = non_manifold_edges(&edges, &mut evidence);
    non_manifold_vertices(points.len(), triangles, &edges, &stars, &mut evidence);
    let components = manifold_edges.then(|| orient::orient(triangles, &edges, &signs, &mut evidence));

    let mut boundary = None;
    if evidence.is_empty() {
        boundary = Some(checked_boundary(points, &ccw, &edges, &mut evidence));
    }
    let embedded = evidence.is_empty();
    let (disk, covers_domain) = match (&boundary, &components) {
        (Some(b), Some(c)) if embedded => {
            let euler = stars.used() as i64 - edges.len() as i64 + triangles.len() as i64;
            let disk = c.count == 1 && b.cycles.len() == 1 && euler == 1;
            (disk, covers(points, &ccw, b, domain))
        }
        _ => (false, false),
    };
    Ok(Embedding {
        verdict: if embedded {
            EmbeddingVerdict::Embedded
        } else {
            EmbeddingVerdict::NotEmbedded
        },
        triangles: ccw,
        evidence,
        boundary: boundary.map(|b| b.cycles).unwrap_or_default(),
        disk,
        covers_domain,
    })
}

/// Pushes `NonManifoldEdge` to `evidence` for every edge of `edges` in three triangles
/// or more, in edge order. Returns whether there is none.
fn non_manifold_edges(edges: &Edges, evidence: &mut Vec<EmbeddingEvidence>) -> bool {
    let mut manifold_edges = true;
    for e in 0..edges.len() {
        if edges.triangles(e).len() >= 3 {
            manifold_edges = false;
            evidence.push(EmbeddingEvidence::NonManifoldEdge {
                edge: edges.vertices[e],
                triangles: edges.triangles(e).to_vec(),
            });
        }
    }
    manifold_edges
}

/// Pushes `NonManifoldVertex` to `evidence` for every one of the `points` vertices whose
/// star (in `stars`, of `triangles` with their `edges`) falls into two fans or more, in
/// vertex order.
fn non_manifold_vertices(
    points: usize,
    triangles: &[[usize; 3]],
    edges: &Edges,
    stars: &Stars,
    evidence: &mut Vec<EmbeddingEvidence>,
) {
    let mut fans = FanCounter::new(triangles.len(), edges.len());
    for vertex in 0..points {
        let star = stars.of(vertex);
        if star.len() >= 2 {
            let fans = fans.fans(vertex, star, triangles, edges);
            if fans >= 2 {
                evidence.push(EmbeddingEvidence::NonManifoldVertex { vertex, fans });
            }
        }
    }
}

/// The boundary of the counter-clockwise triangles `ccw` (their sides in `edges`), for a
/// complex that passed the local checks, after its own checks: the crossings, then the
/// nesting when nothing crosses, each pushing its evidence to `evidence`.
fn checked_boundary(
    points: &[[f64; 2]],
    ccw: &[[usize; 3]],
    edges: &Edges,
    evidence: &mut Vec<EmbeddingEvidence>,
) -> Boundary {
    let b = Boundary::new(points, ccw, edges);
    b.crossings(points, evidence);
    if evidence.is_empty() {
        b.nesting(points, evidence);
    }
    b
}

/// `CoincidentPoints` for every vertex of an item that is the same point as a lower
/// vertex (exact: equal coordinates, `-0.0` as `0.0`), paired with the lowest one.
fn coincident_points(
    points: &[[f64; 2]],
    triangles: &[[usize; 3]],
    lone_edges: &[[usize; 2]],
) -> Vec<EmbeddingEvidence> {
    let mut used = vec![false; points.len()];
    for &v in triangles.iter().flatten().chain(lone_edges.iter().flatten()) {
        used[v] = true;
    }
    // sorted by the coordinates' bits (`-0.0` made `0.0`), then by index: equal points
    // are adjacent, the lowest index first
    let mut keyed: Vec<([u64; 2], usize)> = (0..points.len())
        .filter(|&v| used[v])
        .map(|v| (points[v].map(|x| (x + 0.0).to_bits()), v))
        .collect();
    keyed.sort_unstable();
    let mut pairs = Vec::new();
    let mut first = 0;
    for i in 1..keyed.len() {
        if keyed[i].0 != keyed[first].0 {
            first = i;
        } else {
            pairs.push((keyed[first].1, keyed[i].1));
        }
    }
    pairs.sort_unstable();
    pairs
        .into_iter()
        .map(|(first, second)| EmbeddingEvidence::CoincidentPoints { first, second })
        .collect()
}

/// For an embedded complex: whether the union of its triangles is the closed domain
/// box. Both conditions are checked: every boundary edge on the box's boundary, and
/// the exact sum of the doubled triangle areas equal to the box's doubled area. For an
/// embedded complex with a triangle the first implies the second (`docs/dual.md`), so
/// a disagreement is a bug.
fn covers(points: &[[f64; 2]], ccw: &[[usize; 3]], boundary: &Boundary, domain: &Domain) -> bool {
    let (lo, hi) = (domain.min(), domain.max());
    if ccw.is_empty() || !boundary.on_box(points, lo, hi) {
        return false;
    }
    let mut sum = ProductSum::default();
    for t in ccw {
        sum.add_shoelace(t.iter().map(|&v| points[v]), false);
    }
    sum.add_shoelace([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]], true);
    assert!(
        sum.sign() == Sign::Zero,
        "an embedded complex bounded by the domain's boundary has another area than the domain: this is a bug in orphanfree"
    );
    true
}
