//! The certificate's budget: a limit on the cells examined, and an optional time limit.
//!
//! A run that exhausts its budget stops refining: every cell not yet examined is
//! reported undecided, so the verdict is whatever was proven up to then (witnesses found
//! so far, or `Undecided`), never a claim about the cells that were not examined.
//!
//! # The cell budget is deterministic
//!
//! Root cells are refined in parallel, but the budget is spent as if they were refined
//! one after another in their fixed order: root cell `i` gets whatever the roots before
//! it left, and its own refinement (depth first, in a fixed order) stops after that many
//! cells. So which cells are examined, and hence the whole report, is the same for
//! every number of threads (`Run::all` in `refine.rs` says how the parallel run
//! reproduces it). The time limit is an outer guard: where it ends a run, what was
//! examined depends on the machine, and the report says so (`"exhausted": "time"`).

use std::sync::atomic::{AtomicU64, AtomicU8, Ordering};
use std::time::{Duration, Instant};

/// Which limit stopped a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exhausted {
    /// The cell limit ([`crate::certify::CertifyOptions::max_cells`]): the report is the
    /// same for every thread count.
    Cells,
    /// The time limit ([`crate::certify::CertifyOptions::time_limit`]): what was
    /// examined before it depends on the machine and the threads.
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

/// Shared by the threads of one run: the cells left (spent in root order by the thread
/// that schedules the roots) and the deadline.
pub(crate) struct Budget {
    left: AtomicU64,
    deadline: Option<Instant>,
    state: AtomicU8,
}

impl Budget {
    /// A budget of `max_cells` cells and, when given, `time_limit` from now.
    pub fn new(max_cells: u64, time_limit: Option<Duration>) -> Budget {
        Budget {
            left: AtomicU64::new(max_cells),
            deadline: time_limit.and_then(|t| Instant::now().checked_add(t)),
            state: AtomicU8::new(NOT_EXHAUSTED),
        }
    }

    /// A budget for one phase of the run: at most `cells` of the cells left, and the
    /// same deadline. What the phase spends is charged back with [`Budget::charge`].
    pub fn part(&self, cells: u64) -> Budget {
        Budget {
            left: AtomicU64::new(cells.min(self.left())),
            deadline: self.deadline,
            state: AtomicU8::new(NOT_EXHAUSTED),
        }
    }

    /// Charges what `part` (made by [`Budget::part`] with `cells`) spent. Its time limit
    /// is the run's, and so is its cell limit when it was all the run had left; a part
    /// stopped by its own, smaller allowance leaves the run's budget unexhausted.
    pub fn charge(&self, part: &Budget, cells: u64) {
        let given = cells.min(self.left());
        self.spend(given - part.left());
        match part.exhausted() {
            Some(Exhausted::Time) => self.exhaust(Exhausted::Time),
            // the part had all the run had left, and spent it
            Some(Exhausted::Cells) if self.left() == 0 => self.exhaust(Exhausted::Cells),
            _ => {}
        }
    }

    /// The cells left.
    pub fn left(&self) -> u64 {
        self.left.load(Ordering::Relaxed)
    }

    /// Spends `cells` (at most what is left).
    pub fn spend(&self, cells: u64) {
        let left = self.left();
        self.left.store(left.saturating_sub(cells), Ordering::Relaxed);
    }

    /// Whether the time limit has passed (then it is recorded as the limit that stopped
    /// the run, unless the cell limit came first).
    pub fn out_of_time(&self) -> bool {
        let out = self.deadline.is_some_and(|d| Instant::now() >= d);
        if out {
            self.exhaust(Exhausted::Time);
        }
        out
    }

    /// Records that a limit stopped the run (the first one recorded is reported).
    pub fn exhaust(&self, why: Exhausted) {
        let code = match why {
            Exhausted::Cells => CELLS,
            Exhausted::Time => TIME,
        };
        let _ = self
            .state
            .compare_exchange(NOT_EXHAUSTED, code, Ordering::Relaxed, Ordering::Relaxed);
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
    fn spending_saturates_and_the_first_limit_sticks() {
        let b = Budget::new(3, None);
        b.spend(2);
        assert_eq!(b.left(), 1);
        b.spend(5);
        assert_eq!(b.left(), 0);
        assert_eq!(b.exhausted(), None);
        b.exhaust(Exhausted::Cells);
        b.exhaust(Exhausted::Time);
        assert_eq!(b.exhausted(), Some(Exhausted::Cells));
        assert!(!b.out_of_time());
    }

    /// A part stopped by its own allowance leaves the run unexhausted; one that had all
    /// the run had left and spent it exhausts the run; what it spent is charged.
    #[test]
    fn a_part_is_charged_and_exhausts_the_run_only_when_it_had_all_of_it() {
        let run = Budget::new(10, None);
        let part = run.part(4);
        assert_eq!(part.left(), 4);
        part.spend(4);
        part.exhaust(Exhausted::Cells);
        run.charge(&part, 4);
        assert_eq!((run.left(), run.exhausted()), (6, None));
        let part = run.part(100);
        assert_eq!(part.left(), 6);
        part.spend(6);
        part.exhaust(Exhausted::Cells);
        run.charge(&part, 100);
        assert_eq!((run.left(), run.exhausted()), (0, Some(Exhausted::Cells)));
        let timed = Budget::new(10, Some(Duration::ZERO));
        let part = timed.part(5);
        assert!(part.out_of_time());
        timed.charge(&part, 5);
        assert_eq!((timed.left(), timed.exhausted()), (10, Some(Exhausted::Time)));
    }

    #[test]
    fn a_past_deadline_is_out_of_time() {
        let b = Budget::new(u64::MAX, Some(Duration::ZERO));
        assert!(b.out_of_time());
        assert_eq!(b.exhausted(), Some(Exhausted::Time));
    }
}
