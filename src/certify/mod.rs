//! Orphan tests: the exact segment walk and its witnesses.

mod edge;
mod walk;
mod witness;

pub use walk::{verify_witness, walk, SegmentVerdict, Violation, WalkReport};
pub use witness::Witness;
