//! The typed error for bad input. Every variant names the offending item so that the
//! message alone tells a user what to fix.

use std::fmt;

/// Why an input was rejected. Produced only at the door (constructors of
/// [`crate::Tensor`], [`crate::Mesh`], [`crate::Diagram`] and the readers in `io`);
/// inside the crate the invariants they establish are relied upon.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum InputError {
    /// A number is NaN or infinite.
    NonFinite {
        /// The item, e.g. `"site 3"`.
        item: String,
    },
    /// A tensor `[a, b, c]` is not positive definite (`a > 0` and `a c - b^2 > 0`,
    /// decided exactly).
    NotPositiveDefinite {
        /// The item, e.g. `"tensor 2 (of triangle 2)"`.
        item: String,
        /// The entries as given.
        entries: [f64; 3],
    },
    /// The domain box has `min >= max` in some coordinate.
    BadDomain {
        /// What is wrong with it.
        reason: String,
    },
    /// A point lies outside the domain box.
    OutsideDomain {
        /// The item, e.g. `"sample 7"`.
        item: String,
        /// Its coordinates.
        point: [f64; 2],
    },
    /// Two sites coincide.
    DuplicateSite {
        /// The earlier index.
        first: usize,
        /// The later index.
        second: usize,
    },
    /// No sites were given.
    NoSites,
    /// More sites were given than [`crate::MAX_ITEMS`].
    TooManySites {
        /// How many were given.
        count: usize,
    },
    /// A site index passed to a query does not exist.
    NoSuchSite {
        /// The index given.
        index: usize,
        /// How many sites there are.
        count: usize,
    },
    /// The number of tensors does not match what the metric kind needs.
    TensorCount {
        /// What the tensors are attached to (`"sites"`, `"triangles"`, `"vertices"`).
        attached_to: &'static str,
        /// How many were needed.
        expected: usize,
        /// How many were given.
        found: usize,
    },
    /// A per-site metric was combined with the Du/Wang distance, which evaluates the
    /// metric at the point, not at the site.
    PerSiteWithDuWang,
    /// The mesh is unusable (index out of range, degenerate or overlapping triangles,
    /// duplicate vertices, coordinates outside the exactly supported range, or it does
    /// not cover the domain); the [`MeshError`] names the item.
    BadMesh(MeshError),
    /// Under Labelle/Shewchuk a site on an edge or vertex shared by piecewise-constant
    /// elements with different tensors has no well-defined metric.
    AmbiguousSiteMetric {
        /// The site index.
        site: usize,
        /// Triangles whose closures contain the site.
        triangles: Vec<usize>,
    },
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::NonFinite { item } => {
                write!(f, "{item}: every number must be finite (no NaN or infinity)")
            }
            InputError::NotPositiveDefinite {
                item,
                entries: [a, b, c],
            } => write!(
                f,
                "{item}: tensor [{a:?}, {b:?}, {c:?}] is not positive definite \
                 (need a > 0 and a*c - b*b > 0, decided exactly)"
            ),
            InputError::BadDomain { reason } => write!(f, "domain: {reason}"),
            InputError::OutsideDomain { item, point: [x, y] } => {
                write!(f, "{item}: point ({x:?}, {y:?}) lies outside the domain")
            }
            InputError::DuplicateSite { first, second } => {
                write!(f, "site {second}: coincides with site {first}; remove one of them")
            }
            InputError::NoSites => write!(f, "sites: at least one site is required"),
            InputError::TooManySites { count } => write!(
                f,
                "sites: {count} given, at most {} are supported; split the domain",
                crate::MAX_ITEMS
            ),
            InputError::NoSuchSite { index, count } => {
                write!(f, "site {index}: no such site (there are {count}, indexed from 0)")
            }
            InputError::TensorCount {
                attached_to,
                expected,
                found,
            } => write!(
                f,
                "metric tensors: expected one per {} ({expected}), found {found}",
                match *attached_to {
                    "vertices" => "vertex",
                    other => other.trim_end_matches('s'),
                }
            ),
            InputError::PerSiteWithDuWang => write!(
                f,
                "metric: a per_site metric is only meaningful for the Labelle/Shewchuk \
                 distance (\"ls\"); Du/Wang (\"dw\") evaluates the metric at the point: \
                 use a uniform, piecewise_constant or piecewise_linear metric"
            ),
            InputError::BadMesh(e) => write!(f, "mesh: {e}"),
            InputError::AmbiguousSiteMetric { site, triangles } => write!(
                f,
                "site {site}: lies on the boundary between piecewise-constant triangles \
                 {triangles:?} with different tensors, so its Labelle/Shewchuk metric is \
                 ambiguous; move the site, or use a per_site or piecewise_linear metric"
            ),
        }
    }
}

impl std::error::Error for InputError {
    /// The [`MeshError`] of [`InputError::BadMesh`]; no other variant wraps an error.
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            InputError::BadMesh(e) => Some(e),
            _ => None,
        }
    }
}

/// What is wrong with a mesh ([`InputError::BadMesh`]), naming the vertex, triangle or
/// edge. Vertex and triangle indices are 0-based, in input order.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum MeshError {
    /// A coordinate lies outside the range in which point location is exact: it must be
    /// 0 or of magnitude between `spade::MIN_ALLOWED_VALUE` (2^-142) and
    /// `spade::MAX_ALLOWED_VALUE` (2^201). Checked for mesh vertices and, with a mesh
    /// field, for the domain corners, the sites and every query point.
    OutsideExactRange {
        /// The item, e.g. `"mesh vertex 3"` or `"site 2"`.
        item: String,
        /// The offending coordinate.
        value: f64,
    },
    /// Two vertices are the same point.
    DuplicateVertex {
        /// The earlier index.
        first: usize,
        /// The later index.
        second: usize,
    },
    /// No triangles were given.
    NoTriangles,
    /// More vertices or triangles were given than [`crate::MAX_ITEMS`].
    TooLarge {
        /// `"vertices"` or `"triangles"`.
        what: &'static str,
        /// How many were given.
        count: usize,
    },
    /// A triangle names a vertex index that does not exist.
    NoSuchVertex {
        /// The triangle.
        triangle: usize,
        /// The index it names.
        index: usize,
        /// How many vertices there are.
        vertices: usize,
    },
    /// A triangle's vertices are collinear or repeated (decided exactly).
    DegenerateTriangle {
        /// The triangle.
        triangle: usize,
        /// Its vertex indices as given.
        vertices: [usize; 3],
    },
    /// Two triangles have the same three vertices.
    DuplicateTriangle {
        /// The earlier index.
        first: usize,
        /// The later index.
        second: usize,
    },
    /// The edge between two vertices crosses another triangle edge: triangles overlap.
    CrossingEdge {
        /// The edge's vertex indices.
        vertices: [usize; 2],
    },
    /// The triangles do not tile a convex region: these vertices span a triangle of
    /// their convex hull that is not among the given triangles (a hole, a concavity,
    /// overlapping triangles, or a vertex inside a triangle).
    NotConvex {
        /// The spanning vertices, in increasing order.
        vertices: [usize; 3],
    },
    /// The triangles overlap: fewer non-overlapping triangles result than were given.
    Overlapping {
        /// How many triangles were given.
        given: usize,
        /// How many non-overlapping ones they form.
        formed: usize,
    },
    /// [`crate::Mesh::grid`] was asked for no cells along an axis.
    EmptyGrid {
        /// Cells along x.
        nx: usize,
        /// Cells along y.
        ny: usize,
    },
    /// The triangles do not cover the domain box.
    DomainNotCovered,
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::OutsideExactRange { item, value } => write!(
                f,
                "{item}: coordinate {value:?} is outside the range where point location is exact \
                 (0 or magnitude between {:e} and {:e}); rescale the input",
                spade::MIN_ALLOWED_VALUE,
                spade::MAX_ALLOWED_VALUE
            ),
            MeshError::DuplicateVertex { first, second } => {
                write!(f, "vertex {second} coincides with vertex {first}")
            }
            MeshError::NoTriangles => write!(f, "no triangles"),
            MeshError::TooLarge { what, count } => write!(
                f,
                "{count} {what} given, at most {} are supported; split the mesh",
                crate::MAX_ITEMS
            ),
            MeshError::NoSuchVertex {
                triangle,
                index,
                vertices,
            } => write!(
                f,
                "triangle {triangle} uses vertex index {index}, but there are only {vertices} vertices \
                 (indices are 0-based)"
            ),
            MeshError::DegenerateTriangle { triangle, vertices } => write!(
                f,
                "triangle {triangle} {vertices:?} is degenerate (its vertices are collinear or repeated)"
            ),
            MeshError::DuplicateTriangle { first, second } => {
                write!(f, "triangles {first} and {second} have the same vertices")
            }
            MeshError::CrossingEdge { vertices: [x, y] } => write!(
                f,
                "the edge between vertices {x} and {y} crosses another triangle edge: triangles overlap"
            ),
            MeshError::NotConvex { vertices } => write!(
                f,
                "the triangles do not tile a convex region: vertices {vertices:?} span a \
                 triangle of their convex hull that is not among the given triangles \
                 (a hole, a concavity, overlapping triangles, or a vertex inside a triangle)"
            ),
            MeshError::Overlapping { given, formed } => write!(
                f,
                "{given} triangles were given but they form {formed} non-overlapping ones: some overlap"
            ),
            MeshError::EmptyGrid { nx, ny } => {
                write!(f, "a grid needs at least one cell per axis (got {nx} x {ny})")
            }
            MeshError::DomainNotCovered => write!(
                f,
                "the triangles do not cover the domain; the domain must lie inside the mesh"
            ),
        }
    }
}

impl std::error::Error for MeshError {}

/// Checks that every coordinate of `p` is finite.
pub(crate) fn check_finite(item: impl FnOnce() -> String, values: &[f64]) -> Result<(), InputError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(InputError::NonFinite { item: item() })
    }
}
