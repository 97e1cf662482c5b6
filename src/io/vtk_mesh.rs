//! The VTK writer for a triangle mesh with fields, for ParaView: one XML
//! UnstructuredGrid (`.vtu`) of triangles, written through the `vtkio` crate as
//! [`super::vtk`] writes its pictures (base64-encoded binary arrays with a `UInt64`
//! header, little-endian).
//!
//! # Layout
//!
//! - Points: the vertices, in order, with `z = 0`.
//! - Cells: one triangle (VTK type 5) per triangle, in order, with its corners in the
//!   order given (so an inverted triangle stays inverted).
//! - Point fields: each tensor field as a `Float64` array of 3 components per vertex,
//!   **`m11 m12 m22`** (the Medit order, [`Tensor::entries`]).
//! - Cell fields: each real field as `Float64`, each integer field (a flag such as
//!   "inverted", a reference) as `Int64`, one value per triangle.
//!
//! ```
//! use orphanfree::io::TriangleVtu;
//! use orphanfree::Tensor;
//! let vertices = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
//! let triangles = [[0, 1, 2], [1, 3, 2]];
//! let metric = [Tensor::identity(); 4];
//! let xml = TriangleVtu::new(&vertices, &triangles)
//!     .point_tensors("metric", &metric)
//!     .cell_reals("quality", &[0.87, 0.87])
//!     .cell_ints("inverted", &[0, 0])
//!     .to_bytes()?;
//! let text = String::from_utf8(xml).unwrap();
//! assert!(text.contains("NumberOfCells=\"2\"") && text.contains("Name=\"quality\""));
//! # Ok::<(), orphanfree::io::VtuError>(())
//! ```

use super::IoError;
use crate::Tensor;
use std::fmt;
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, ElementType, IOBuffer,
    UnstructuredGridPiece, Version, VertexNumbers,
};
use vtkio::Vtk;

/// Why a triangle mesh and its fields cannot be written. Vertices and triangles are
/// numbered from 0.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum VtuError {
    /// A vertex coordinate is NaN or infinite.
    NonFinite {
        /// The vertex.
        vertex: usize,
    },
    /// A triangle names a vertex that does not exist.
    NoSuchVertex {
        /// The triangle.
        triangle: usize,
        /// The index it gives.
        index: usize,
        /// How many vertices there are.
        vertices: usize,
    },
    /// A field does not have one value per vertex (point fields) or per triangle (cell
    /// fields).
    FieldLength {
        /// The field's name.
        field: String,
        /// `"vertices"` or `"triangles"`.
        attached_to: &'static str,
        /// How many values are needed.
        expected: usize,
        /// How many were given.
        found: usize,
    },
    /// Two point fields, or two cell fields, have the same name.
    DuplicateName {
        /// The name.
        field: String,
    },
}

impl fmt::Display for VtuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VtuError::NonFinite { vertex } => write!(f, "vertex {vertex}: every coordinate must be finite"),
            VtuError::NoSuchVertex {
                triangle,
                index,
                vertices,
            } => write!(
                f,
                "triangle {triangle} uses vertex {index}, but there are {vertices} vertices (0-based)"
            ),
            VtuError::FieldLength {
                field,
                attached_to,
                expected,
                found,
            } => write!(
                f,
                "field {field:?} has {found} values for {expected} {attached_to}: expected one per {}",
                attached_to.trim_end_matches('s').replace("vertice", "vertex")
            ),
            VtuError::DuplicateName { field } => write!(f, "two fields are named {field:?}"),
        }
    }
}

impl std::error::Error for VtuError {}

/// A triangle mesh and the fields to write with it (see the [module docs](self) for
/// the layout). Built with [`TriangleVtu::new`] and the field methods; checked when
/// written.
#[derive(Clone, Debug)]
pub struct TriangleVtu<'a> {
    vertices: &'a [[f64; 2]],
    triangles: &'a [[usize; 3]],
    point_tensors: Vec<(String, &'a [Tensor])>,
    cell_reals: Vec<(String, &'a [f64])>,
    cell_ints: Vec<(String, &'a [i64])>,
}

impl<'a> TriangleVtu<'a> {
    /// The mesh, without fields.
    pub fn new(vertices: &'a [[f64; 2]], triangles: &'a [[usize; 3]]) -> Self {
        TriangleVtu {
            vertices,
            triangles,
            point_tensors: Vec::new(),
            cell_reals: Vec::new(),
            cell_ints: Vec::new(),
        }
    }

    /// Adds a tensor per vertex, written as 3 components `m11 m12 m22`.
    pub fn point_tensors(mut self, name: &str, tensors: &'a [Tensor]) -> Self {
        self.point_tensors.push((name.into(), tensors));
        self
    }

    /// Adds a real per triangle (a quality, for instance).
    pub fn cell_reals(mut self, name: &str, values: &'a [f64]) -> Self {
        self.cell_reals.push((name.into(), values));
        self
    }

    /// Adds an integer per triangle (a flag such as "inverted", a reference).
    pub fn cell_ints(mut self, name: &str, values: &'a [i64]) -> Self {
        self.cell_ints.push((name.into(), values));
        self
    }

    /// Checks the mesh and the fields' lengths and names.
    fn check(&self) -> Result<(), VtuError> {
        let nv = self.vertices.len();
        if let Some(vertex) = self
            .vertices
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(VtuError::NonFinite { vertex });
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i >= nv) {
                return Err(VtuError::NoSuchVertex {
                    triangle: t,
                    index,
                    vertices: nv,
                });
            }
        }
        let length = |field: &str, attached_to, expected, found| {
            if found == expected {
                Ok(())
            } else {
                Err(VtuError::FieldLength {
                    field: field.into(),
                    attached_to,
                    expected,
                    found,
                })
            }
        };
        for (name, t) in &self.point_tensors {
            length(name, "vertices", nv, t.len())?;
        }
        let nt = self.triangles.len();
        for (name, v) in &self.cell_reals {
            length(name, "triangles", nt, v.len())?;
        }
        for (name, v) in &self.cell_ints {
            length(name, "triangles", nt, v.len())?;
        }
        let point_names = self.point_tensors.iter().map(|f| &f.0);
        unique(point_names)?;
        unique(
            self.cell_reals
                .iter()
                .map(|f| &f.0)
                .chain(self.cell_ints.iter().map(|f| &f.0)),
        )
    }

    /// The VTK model. Errors: [`VtuError`]. Cost: linear in the mesh and fields.
    pub fn model(&self) -> Result<Vtk, VtuError> {
        self.check()?;
        let points: Vec<f64> = self.vertices.iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
        let connectivity: Vec<u64> = self.triangles.iter().flatten().map(|&i| i as u64).collect();
        let offsets: Vec<u64> = (1..=self.triangles.len() as u64).map(|k| 3 * k).collect();
        let array = |name: &str, num_comp: u32, data: IOBuffer| {
            Attribute::DataArray(DataArray {
                name: name.into(),
                elem: ElementType::Scalars {
                    num_comp,
                    lookup_table: None,
                },
                data,
            })
        };
        let point = self
            .point_tensors
            .iter()
            .map(|(name, t)| array(name, 3, IOBuffer::F64(t.iter().flat_map(Tensor::entries).collect())))
            .collect();
        let reals = self
            .cell_reals
            .iter()
            .map(|(name, v)| array(name, 1, IOBuffer::F64(v.to_vec())));
        let ints = self
            .cell_ints
            .iter()
            .map(|(name, v)| array(name, 1, IOBuffer::I64(v.to_vec())));
        let piece = UnstructuredGridPiece {
            points: IOBuffer::F64(points),
            cells: Cells {
                cell_verts: VertexNumbers::XML { connectivity, offsets },
                types: vec![CellType::Triangle; self.triangles.len()],
            },
            data: Attributes {
                point,
                cell: reals.chain(ints).collect(),
            },
        };
        Ok(Vtk {
            version: Version::new_xml(1, 0),
            byte_order: ByteOrder::LittleEndian,
            title: "orphanfree mesh".into(),
            file_path: None,
            data: DataSet::inline(piece),
        })
    }

    /// The `.vtu` XML document, as bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>, VtuError> {
        let mut out = Vec::new();
        self.model()?
            .write_xml(&mut out)
            .expect("a consistent unstructured grid writes to memory: this is a bug in orphanfree");
        Ok(out)
    }

    /// Writes the `.vtu` document to `path`; errors name the file ([`IoError::Write`]) or
    /// the problem with the mesh ([`IoError::Vtu`]).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), IoError> {
        let path = path.as_ref();
        let bytes = self.to_bytes().map_err(IoError::Vtu)?;
        std::fs::write(path, bytes).map_err(|source| IoError::Write {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// [`VtuError::DuplicateName`] for the first repeated name.
fn unique<'n>(names: impl Iterator<Item = &'n String>) -> Result<(), VtuError> {
    let mut seen = std::collections::HashSet::new();
    for name in names {
        if !seen.insert(name) {
            return Err(VtuError::DuplicateName { field: name.clone() });
        }
    }
    Ok(())
}
