//! The typed error of the Medit readers and writers: the file, where in it (a line of
//! an ASCII file, a byte offset of a binary one), the keyword being read, and what was
//! wrong with a statement of what was expected.

use crate::InputError;
use std::fmt;
use std::path::PathBuf;

/// Where in a Medit file a problem was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// A line of an ASCII file, counted from 1.
    Line(usize),
    /// A byte offset into a binary file, counted from 0.
    Byte(u64),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Line(line) => write!(f, "line {line}"),
            Place::Byte(offset) => write!(f, "byte offset {offset}"),
        }
    }
}

/// What is wrong with a Medit file (or with values given to a Medit writer). Entity
/// numbers in the items (`"vertex 3"`, `"triangle 7"`) are 1-based, as in the file.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum MeditProblem {
    /// The file ends where `expected` should follow.
    Truncated {
        /// What should have followed, e.g. `"the y coordinate of vertex 4"`.
        expected: String,
    },
    /// Something else than what was expected (a keyword where a number belongs, a
    /// fractional index, a bad binary code word or version, ...).
    Unexpected {
        /// What was expected.
        expected: String,
        /// What the file holds instead.
        found: String,
    },
    /// A keyword whose record layout orphanfree does not know: it can neither be read nor
    /// skipped safely, and it might change the meaning of the file.
    UnknownKeyword {
        /// The keyword as written (ASCII) or its code (binary).
        keyword: String,
    },
    /// A keyword or value that changes the meaning of the file in a way orphanfree does
    /// not support (three dimensions, elements other than triangles, several fields, ...).
    Unsupported {
        /// What is not supported, and what is.
        what: String,
    },
    /// A keyword that may appear once appears again.
    Repeated {
        /// The keyword.
        keyword: &'static str,
    },
    /// A required keyword is absent.
    Missing {
        /// What is missing, e.g. `"Vertices"` or `"SolAtVertices or SolAtTriangles"`.
        keyword: &'static str,
    },
    /// A count claims more records than the rest of the file can hold.
    CountTooLarge {
        /// The count in the file.
        count: u64,
        /// The most records the rest of the file (or of the keyword) can hold.
        at_most: u64,
    },
    /// A triangle names a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle, 1-based.
        triangle: usize,
        /// The index as written (1-based).
        index: i64,
        /// How many vertices the mesh has.
        vertices: usize,
    },
    /// An edge or a corner names a vertex that does not exist.
    VertexOutOfRange {
        /// The edge or corner, 1-based, e.g. `"edge 3"` or `"corner 2"`.
        item: String,
        /// The index as written (1-based).
        index: i64,
        /// How many vertices the mesh has.
        vertices: usize,
    },
    /// A boundary edge of a mesh meant to tile a box does not lie on a side of the box
    /// (see [`super::MeditMesh::of_box`]).
    NotOnBox {
        /// The edge's vertices, 1-based, in the counter-clockwise order of its triangle.
        edge: [usize; 2],
        /// Their coordinates.
        points: [[f64; 2]; 2],
    },
    /// A number is NaN or infinite.
    NonFinite {
        /// The item, e.g. `"x of vertex 3"`.
        item: String,
    },
    /// A scalar size `h` is not positive, or `h^-2` is not a positive finite `f64`.
    BadSize {
        /// The item, e.g. `"size at vertex 5"`.
        item: String,
        /// The size as given.
        size: f64,
    },
    /// A vertex of a `Dimension 3` file is off the plane: its z is not exactly 0 (`0.0`
    /// or `-0.0`).
    NotPlanar {
        /// The vertex, 1-based.
        vertex: usize,
        /// Its z as given.
        z: f64,
    },
    /// A `Dimension 3` tensor `m11 m12 m22 m13 m23 m33` is not a planar metric: `m13` or
    /// `m23` is not exactly 0, or `m33` is not positive.
    NotPlanarTensor {
        /// The item, e.g. `"tensor at vertex 5"`.
        item: String,
        /// `"m13"`, `"m23"` or `"m33"`.
        component: &'static str,
        /// The component as given.
        value: f64,
    },
    /// A tensor `m11 m12 m22` is not positive definite (decided exactly).
    NotPositiveDefinite {
        /// The item, e.g. `"tensor at vertex 5"`.
        item: String,
        /// `[m11, m12, m22]` as given.
        entries: [f64; 3],
    },
    /// The number of solution values does not match the mesh.
    CountMismatch {
        /// The solution keyword.
        keyword: &'static str,
        /// The count in the solution file.
        found: u64,
        /// The number of mesh entities (`entities`).
        expected: usize,
        /// `"vertices"` or `"triangles"`.
        entities: &'static str,
    },
    /// The library rejected the mesh (see [`crate::Mesh::new`]); the library numbers
    /// vertices and triangles from 0, one less than the file.
    Mesh(InputError),
    /// A writer was asked to store a value its binary version cannot hold exactly (a real
    /// that is not an `f32` in version 1, an integer beyond 32 bits in versions 1 to 3).
    NotRepresentable {
        /// The item, e.g. `"x of vertex 2"`.
        item: String,
        /// The binary version asked for.
        version: i32,
    },
}

/// A problem with a Medit file: which file, where, in which keyword, and what.
#[derive(Clone, Debug, PartialEq)]
pub struct MeditError {
    /// The file, `None` when parsing bytes in memory.
    pub path: Option<PathBuf>,
    /// Where in the file, when the problem has a place (a mesh the library rejects as a
    /// whole has none).
    pub place: Option<Place>,
    /// The keyword being read (canonical spelling), when there is one.
    pub keyword: Option<&'static str>,
    /// What is wrong.
    pub problem: MeditProblem,
}

impl MeditError {
    /// An error without a file name yet.
    pub(crate) fn new(place: Option<Place>, keyword: Option<&'static str>, problem: MeditProblem) -> Self {
        MeditError {
            path: None,
            place,
            keyword,
            problem,
        }
    }

    /// The same error naming `path`.
    pub(crate) fn in_file(mut self, path: &std::path::Path) -> Self {
        self.path = Some(path.to_path_buf());
        self
    }
}

impl fmt::Display for MeditError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(path) = &self.path {
            write!(f, "{}: ", path.display())?;
        }
        match (&self.place, self.keyword) {
            (Some(place), Some(keyword)) => write!(f, "{place} ({keyword}): ")?,
            (Some(place), None) => write!(f, "{place}: ")?,
            (None, Some(keyword)) => write!(f, "{keyword}: ")?,
            (None, None) => {}
        }
        write!(f, "{}", self.problem)
    }
}

impl fmt::Display for MeditProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeditProblem::Truncated { expected } => write!(f, "the file ends where {expected} was expected"),
            MeditProblem::Unexpected { expected, found } => write!(f, "expected {expected}, found {found}"),
            MeditProblem::UnknownKeyword { keyword } => write!(
                f,
                "unknown keyword {keyword}: its record layout is not known, so it can be neither \
                 read nor skipped safely; remove it from the file"
            ),
            MeditProblem::Unsupported { what } => write!(f, "{what}"),
            MeditProblem::Repeated { keyword } => write!(f, "keyword {keyword} appears more than once"),
            MeditProblem::Missing { keyword } => write!(f, "the file has no {keyword} keyword"),
            MeditProblem::CountTooLarge { count, at_most } => write!(
                f,
                "the count {count} is larger than the rest of the file can hold (at most {at_most} records)"
            ),
            MeditProblem::IndexOutOfRange {
                triangle,
                index,
                vertices,
            } => out_of_range(f, format_args!("triangle {triangle}"), *index, *vertices),
            MeditProblem::VertexOutOfRange { item, index, vertices } => out_of_range(f, item, *index, *vertices),
            MeditProblem::NotOnBox { edge, points } => not_on_box(f, edge, points),
            MeditProblem::NonFinite { item } => write!(f, "{item}: every number must be finite (no NaN or infinity)"),
            MeditProblem::BadSize { item, size } => write!(
                f,
                "{item}: the size h = {size:?} must be positive with h^-2 a positive finite f64 \
                 (the tensor is h^-2 I)"
            ),
            MeditProblem::NotPlanar { vertex, z } => write!(
                f,
                "not planar: vertex {vertex} has z = {z:?}; orphanfree reads planar meshes (every z exactly 0; \
                 a Dimension 3 vertex is x y z ref)"
            ),
            MeditProblem::NotPlanarTensor {
                item,
                component: "m33",
                value,
            } => m33_not_positive(f, item, *value),
            MeditProblem::NotPlanarTensor { item, component, value } => not_planar_tensor(f, item, component, *value),
            MeditProblem::NotPositiveDefinite { item, entries } => not_positive_definite(f, item, entries),
            MeditProblem::CountMismatch {
                keyword,
                found,
                expected,
                entities,
            } => write!(
                f,
                "{keyword} has {found} values but the mesh has {expected} {entities}: expected one per {}",
                singular(entities)
            ),
            MeditProblem::Mesh(e) => write!(
                f,
                "{e} (the library numbers vertices and triangles from 0: add 1 for the file's numbers)"
            ),
            MeditProblem::NotRepresentable { item, version } => write!(
                f,
                "{item} cannot be stored exactly in a version {version} binary file (version 1 stores \
                 reals as f32; versions 1 to 3 store integers in 32 bits); choose another version"
            ),
        }
    }
}

/// The message of a vertex index out of range: `item` (`"triangle 7"`, `"edge 3"`)
/// names vertex `index`, but the mesh has `vertices` vertices.
fn out_of_range(f: &mut fmt::Formatter<'_>, item: impl fmt::Display, index: i64, vertices: usize) -> fmt::Result {
    write!(
        f,
        "{item} uses vertex {index}, but the mesh has {vertices} vertices \
         (indices are 1-based: expected 1 to {vertices})"
    )
}

/// The message of [`MeditProblem::NotOnBox`]: the boundary edge `edge` (1-based
/// vertices) from `points[0]` to `points[1]` lies on no side of the box.
fn not_on_box(f: &mut fmt::Formatter<'_>, edge: &[usize; 2], points: &[[f64; 2]; 2]) -> fmt::Result {
    write!(
        f,
        "boundary edge {} {} ({:?} to {:?}) lies on no side of the box: the triangles must tile the \
         box exactly",
        edge[0], edge[1], points[0], points[1]
    )
}

/// The message of [`MeditProblem::NotPlanarTensor`] for `m33`: the `m33` of the
/// tensor `item` is `value`, not positive.
fn m33_not_positive(f: &mut fmt::Formatter<'_>, item: &str, value: f64) -> fmt::Result {
    write!(
        f,
        "{item}: m33 = {value:?} must be positive: m33 is ignored in the plane, but the Dimension 3 \
         tensor m11 m12 m22 m13 m23 m33 must still be a metric"
    )
}

/// The message of [`MeditProblem::NotPlanarTensor`] for `m13` or `m23`: that
/// `component` of the tensor `item` is `value`, not 0.
fn not_planar_tensor(f: &mut fmt::Formatter<'_>, item: &str, component: &str, value: f64) -> fmt::Result {
    write!(
        f,
        "not planar: {item} has {component} = {value:?}; orphanfree reads a Dimension 3 tensor \
         m11 m12 m22 m13 m23 m33 as the planar m11 m12 m22 only when m13 and m23 are exactly 0"
    )
}

/// The message of [`MeditProblem::NotPositiveDefinite`]: the tensor `item` with
/// entries `[m11, m12, m22]` is not positive definite.
fn not_positive_definite(f: &mut fmt::Formatter<'_>, item: &str, [a, b, c]: &[f64; 3]) -> fmt::Result {
    write!(
        f,
        "{item}: tensor m11 m12 m22 = {a:?} {b:?} {c:?} is not positive definite \
         (need m11 > 0 and m11*m22 - m12*m12 > 0, decided exactly)"
    )
}

/// `"vertex"` for `"vertices"`, `"triangle"` for `"triangles"`.
fn singular(entities: &str) -> &str {
    match entities {
        "vertices" => "vertex",
        "triangles" => "triangle",
        other => other,
    }
}

impl std::error::Error for MeditError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.problem {
            MeditProblem::Mesh(e) => Some(e),
            _ => None,
        }
    }
}
