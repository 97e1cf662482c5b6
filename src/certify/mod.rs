//! Orphan tests: the exact segment walk, the whole-domain certificate, and witnesses.

mod budget;
mod centered;
mod certificate;
mod edge;
mod jumps;
mod linear;
mod orphans;
mod probe;
mod walk;
mod witness;

pub use budget::Exhausted;
pub use certificate::{certify, Certificate, CertifyOptions, CertifyStats, Verdict};
pub use orphans::Orphan;
pub use walk::{walk, walk_stream, SegmentVerdict, Violation, WalkReport, WalkSummary};
pub use witness::{verify_witness, Witness, WitnessRejected};
