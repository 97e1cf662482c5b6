//! File formats: reading diagrams and sample sets from JSON, and writing diagrams back;
//! reading and writing Medit meshes and solutions ([`medit`]); writing a raster of owner
//! labels as VTK ImageData (`.vti`, [`write_vti`]) and the sites with a certificate's
//! evidence as a VTK UnstructuredGrid (`.vtu`, [`write_vtu`]); the
//! certificate's JSON both ways, and its re-verification against a diagram
//! ([`certificate`]); the walk's JSON ([`write_walk_json`]) and the mesher's
//! ([`format_mesh_result`]).
//!
//! This layer only translates text into the library's types. Every geometric check
//! (positive definite tensors, a conforming mesh that covers the domain, distinct sites
//! inside the domain, ...) is done by the library's constructors, whose
//! [`InputError`] names the offending item; this module adds the file name and the
//! JSON syntax and shape errors (which carry a line and column).
//!
//! The input format (`INPUT.json`), a tensor `[a, b, c]` being the symmetric matrix
//! `[[a, b], [b, c]]` and triangle indices being 0-based:
//!
//! ```text
//! {"distance": "ls" | "dw",
//!  "domain": [[xmin, ymin], [xmax, ymax]],
//!  "sites": [[x, y], ...],
//!  "metric": {"type": "uniform", "tensor": [a, b, c]}
//!          | {"type": "per_site", "tensors": [[a, b, c], ...]}
//!          | {"type": "piecewise_constant", "vertices": [[x, y], ...],
//!             "triangles": [[i, j, k], ...], "tensors": [... one per triangle]}
//!          | {"type": "piecewise_linear", "vertices": [...], "triangles": [...],
//!             "tensors": [... one per vertex]},
//!  "net": {"eps": e, "eps_bound": b, "count": n,
//!          "boundary": {"sites": k, "side_ratio": r}}}
//! ```
//!
//! `net` is optional, and so is `sites` for readers that need no diagram
//! ([`parse_parts`]); [`format_input`] writes the format back, every number exactly. The
//! sample format (`SAMPLES.json`) is `{"samples": [[x, y], ...]}`, read whole
//! ([`Reader::samples`]) or in batches in bounded memory ([`SampleStream`]). Unknown fields are
//! rejected everywhere, so a misspelt key is an error rather than a silently ignored
//! setting. Numbers are read with correct rounding (each decimal becomes
//! the nearest `f64`), so a value printed by `orphanfree` reads back exactly.
//!
//! ```
//! let input = orphanfree::io::parse_input(
//!     r#"{"distance": "ls", "domain": [[0, 0], [1, 1]], "sites": [[0.25, 0.5], [0.75, 0.5]],
//!         "metric": {"type": "uniform", "tensor": [4, 1, 1]}}"#,
//! )?;
//! assert_eq!(input.diagram.sites().len(), 2);
//! assert!(input.net.is_none());
//! # Ok::<(), orphanfree::io::IoError>(())
//! ```

pub mod certificate;
pub mod dual;
mod json;
pub mod medit;
mod mesh_report;
mod read;
mod samples_stream;
mod sites_file;
#[cfg(feature = "render")]
pub mod vti;
pub mod vtk;
pub mod vtk_mesh;
mod walk_report;

pub use json::{
    format_input, parse_input, parse_parts, parse_samples, write_input, Input, InputParts, NetBoundary, NetInfo,
};
pub use mesh_report::format_mesh_result;
pub use read::{read_input, read_parts, read_samples, Reader, MAX_INPUT_BYTES};
pub use samples_stream::{SampleStream, SamplesSyntax};
#[cfg(feature = "render")]
pub use vti::{vti_bytes, write_vti};
pub use vtk::{vtu_bytes, vtu_model, write_vtu, VtkCellKind};
pub use vtk_mesh::{TriangleVtu, VtuError};
pub use walk_report::write_walk_json;

use crate::InputError;
use std::fmt;
use std::path::PathBuf;

/// Why a file could not be turned into library values. Each variant displays as one
/// line naming the file (when there is one) and, where possible, how to fix it.
#[derive(Debug)]
#[non_exhaustive]
pub enum IoError {
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The file could not be written.
    Write {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not JSON, or not JSON of the expected shape (a missing or unknown
    /// field, a wrong type, a number out of the `f64` range). The message of `source`
    /// gives the line and column.
    Json {
        /// The file, `None` when parsing a string.
        path: Option<PathBuf>,
        /// serde_json's error.
        source: serde_json::Error,
        /// Advice added to serde_json's message, when the mistake is recognised.
        hint: Option<&'static str>,
    },
    /// The file is larger than the reader's limit ([`Reader::max_bytes`]); nothing was
    /// parsed.
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
    /// Reading stopped at a byte that cannot be part of the expected JSON object (see
    /// [`Reader`]), before the rest of the file was read.
    NotJson {
        /// The file.
        path: PathBuf,
        /// The byte's line, from 1.
        line: usize,
        /// The byte's column in bytes, from 1.
        column: usize,
        /// The byte.
        byte: u8,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A sites file is neither JSON nor a Medit mesh by its first bytes
    /// ([`Reader::sites_or_vertices`]); reading stopped there.
    NotSites {
        /// The file.
        path: PathBuf,
        /// What the file holds instead, and where (`"'Dimension' at line 2 column 1"`).
        found: String,
    },
    /// A samples file read as a stream ([`SampleStream`]) is not
    /// `{"samples": [[x, y], ...]}` at this line and column.
    Samples {
        /// The file.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
        /// The column in bytes, from 1.
        column: usize,
        /// What is wrong, and what was expected.
        syntax: SamplesSyntax,
    },
    /// The content has the right shape but the library rejected it; the error names the
    /// item (a site, a tensor, a triangle, ...).
    Input(InputError),
    /// A Medit file is malformed or unsupported; the error names the file, the line or
    /// byte offset, the keyword, and what was expected.
    Medit(medit::MeditError),
    /// A triangle mesh or its fields cannot be written as VTK ([`TriangleVtu`]).
    Vtu(VtuError),
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IoError::Read { path, source } => write!(f, "{}: cannot read the file: {source}", path.display()),
            IoError::Write { path, source } => write!(f, "{}: cannot write the file: {source}", path.display()),
            IoError::Json { path, source, hint } => {
                if let Some(path) = path {
                    write!(f, "{}: ", path.display())?;
                }
                let kind = match source.classify() {
                    serde_json::error::Category::Syntax | serde_json::error::Category::Eof => "invalid JSON: ",
                    serde_json::error::Category::Data | serde_json::error::Category::Io => "",
                };
                write!(f, "{kind}{source}")?;
                if let Some(hint) = hint {
                    write!(f, "; {hint}")?;
                }
                Ok(())
            }
            IoError::TooLarge { path, limit } => write!(
                f,
                "{}: larger than the input limit of {limit} bytes; nothing was parsed (raise --max-input-bytes)",
                path.display()
            ),
            IoError::NotJson {
                path,
                line,
                column,
                byte,
                reason,
            } => write!(
                f,
                "{}: invalid JSON at line {line} column {column} (byte {byte:#04x}): {reason}",
                path.display()
            ),
            IoError::NotSites { path, found } => write!(
                f,
                "{}: not a sites file: expected JSON {{\"sites\": [[x, y], ...]}} (`{{` first, after \
                 whitespace), an ASCII Medit mesh (MeshVersionFormatted first, after whitespace and # comments) \
                 or a binary Medit mesh (the code word 1 in the first four bytes); found {found}",
                path.display()
            ),
            IoError::Samples {
                path,
                line,
                column,
                syntax,
            } => write!(
                f,
                "{}: invalid samples file at line {line} column {column}: {syntax}",
                path.display()
            ),
            IoError::Input(e) => write!(f, "{e}"),
            IoError::Medit(e) => write!(f, "{e}"),
            IoError::Vtu(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            IoError::Read { source, .. } | IoError::Write { source, .. } => Some(source),
            IoError::Json { source, .. } => Some(source),
            IoError::Input(e) => Some(e),
            IoError::Medit(e) => Some(e),
            IoError::Vtu(e) => Some(e),
            IoError::TooLarge { .. } | IoError::NotJson { .. } | IoError::NotSites { .. } | IoError::Samples { .. } => {
                None
            }
        }
    }
}

impl From<InputError> for IoError {
    fn from(e: InputError) -> Self {
        IoError::Input(e)
    }
}
