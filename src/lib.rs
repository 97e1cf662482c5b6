#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![doc = include_str!("../README.md")]

pub mod arith;
pub mod certify;
mod diagram;
mod error;
mod index;
#[cfg(feature = "cli")]
pub mod io;
pub mod metric;
pub mod net;
pub mod predicates;
#[cfg(feature = "render")]
pub mod render;
mod samples;
mod scaling;

pub use arith::Sign;
pub use certify::{verify_witness, walk, walk_stream, SegmentVerdict, Violation, WalkReport, WalkSummary, Witness};
pub use diagram::{Diagram, Distance, Domain};
pub use error::InputError;
pub use metric::{Mesh, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor};
pub use samples::{jittered_grid, jittered_grid_for};
