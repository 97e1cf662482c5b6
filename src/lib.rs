#![forbid(unsafe_code)]
#![deny(missing_docs)]
//! Exact anisotropic Voronoi diagrams and rigorous orphan tests.

pub mod arith;
mod error;
pub mod metric;
pub mod predicates;

pub use arith::Sign;
pub use error::InputError;
pub use metric::{Mesh, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor};
mod diagram;
mod index;

pub use diagram::{Diagram, Distance, Domain};
pub mod certify;
mod samples;

pub use certify::{verify_witness, walk, SegmentVerdict, Violation, WalkReport, Witness};
pub use samples::jittered_grid;
#[cfg(feature = "cli")]
pub mod io;
