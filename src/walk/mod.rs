//! The segment walk: for each sample `q` and each nearest site `v` of `q`, decide
//! exactly whether `[v, q]` lies in the closed region `R_v`.
//!
//! A region that is star-shaped from its site contains every such segment, so a
//! violation proves the region is not star-shaped; it does not by itself prove an
//! orphan. No violation on a set of samples proves nothing about other points.

mod driver;
mod dw;
mod edge;
mod estimate;
mod ls;
mod one_triangle;
mod pieces;
mod segment;
#[cfg(test)]
mod tests;
mod verdict;
mod witness;

pub use driver::{walk, walk_stream, Violation, WalkReport, WalkSummary};
pub use segment::SegmentVerdict;
pub(crate) use verdict::segment_verdict;
pub use witness::{verify_witness, TriangleCompetitor, Witness, WitnessRejected};

thread_local! {
    static NO_PRUNING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with the walk's pruning switched off on this thread and on the walk's
/// worker threads: every other site is a competitor of every segment, no competitor is
/// dropped by a bound, and no shortcut (uniform fields, one-sided tests, the Du/Wang
/// single-triangle shortcuts) is taken; the same exact predicates then decide. A test
/// oracle for the pruning: the report must be the same (the test of it is in
/// `tests/walk_parallel.rs`). The previous setting is restored when `f` returns or
/// panics, as [`crate::internals::with_exact_only`] does.
#[doc(hidden)]
pub fn with_no_pruning<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            NO_PRUNING.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(NO_PRUNING.with(|c| c.replace(true)));
    f()
}

/// Whether pruning is switched off on this thread (inside [`with_no_pruning`]).
fn no_pruning() -> bool {
    NO_PRUNING.with(|c| c.get())
}

/// Runs `f` with pruning switched off if `on` is set, and as usual otherwise: the
/// walk's worker threads inherit the caller's setting with it.
fn with_no_pruning_if<R>(on: bool, f: impl FnOnce() -> R) -> R {
    if on {
        with_no_pruning(f)
    } else {
        f()
    }
}
