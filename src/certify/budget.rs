//! The certificate's budget: a limit on the cells examined and on the time spent.
//!
//! A run that exhausts its budget stops refining: every cell not yet examined is
//! reported undecided, so the verdict is whatever was proven up to then (witnesses found
//! so far, or `Undecided`), never a claim about the cells that were not examined.

use std::sync::atomic::{AtomicU64, AtomicU8, Ordering};
use std::time::{Duration, Instant};

/// Which limit stopped a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exhausted {
    /// The cell limit ([`crate::certify::CertifyOptions::max_cells`]).
    Cells,
    /// The time limit ([`crate::certify::CertifyOptions::time_limit`]).
    Time,
}

impl Exhausted {
    /// The name used in JSON output.
    pub fn as_str(&self) -> &'static str {
        match self {
            Exhausted::Cells => "cells",
            Exhausted::Time => "time",
        }
    }
}

const NOT_EXHAUSTED: u8 = 0;
const CELLS: u8 = 1;
const TIME: u8 = 2;

/// Shared by the threads of one run.
pub(crate) struct Budget {
    used: AtomicU64,
    max_cells: u64,
    deadline: Option<Instant>,
    state: AtomicU8,
}

impl Budget {
    /// A budget of `max_cells` cells and, when given, `time_limit` from now.
    pub fn new(max_cells: u64, time_limit: Option<Duration>) -> Budget {
        Budget {
            used: AtomicU64::new(0),
            max_cells,
            deadline: time_limit.and_then(|t| Instant::now().checked_add(t)),
            state: AtomicU8::new(NOT_EXHAUSTED),
        }
    }

    /// Takes one cell from the budget; `false` once it is exhausted (and from then on).
    pub fn charge(&self) -> bool {
        if self.state.load(Ordering::Relaxed) != NOT_EXHAUSTED {
            return false;
        }
        if self.used.fetch_add(1, Ordering::Relaxed) >= self.max_cells {
            self.exhaust(CELLS);
            return false;
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.exhaust(TIME);
            return false;
        }
        true
    }

    fn exhaust(&self, why: u8) {
        // the first limit reached is the one reported
        let _ = self
            .state
            .compare_exchange(NOT_EXHAUSTED, why, Ordering::Relaxed, Ordering::Relaxed);
    }

    /// Which limit was reached, if any.
    pub fn exhausted(&self) -> Option<Exhausted> {
        match self.state.load(Ordering::Relaxed) {
            CELLS => Some(Exhausted::Cells),
            TIME => Some(Exhausted::Time),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cell_limit_is_exact_and_sticks() {
        let b = Budget::new(3, None);
        assert!((0..3).all(|_| b.charge()));
        assert_eq!(b.exhausted(), None);
        assert!(!b.charge());
        assert!(!b.charge());
        assert_eq!(b.exhausted(), Some(Exhausted::Cells));
    }

    #[test]
    fn a_past_deadline_stops_at_once() {
        let b = Budget::new(u64::MAX, Some(Duration::ZERO));
        assert!(!b.charge());
        assert_eq!(b.exhausted(), Some(Exhausted::Time));
    }
}
