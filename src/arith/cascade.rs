//! The filter-then-exact cascade, with per-stage counters.
//!
//! [`decide`], [`decide_all`] and [`decide_staged`] are the only functions in the crate
//! that turn a polynomial into a sign. Callers pass the *same* generic formula twice,
//! instantiated at [`Approx`] and at [`Exact`]; the exact closure runs only when the
//! filter cannot certify the sign. The two hottest predicates (a distance comparison
//! at a point) put a cheaper *static* filter in front: the formula evaluated in plain
//! `f64` with an error bound derived by hand from its structure
//! ([`crate::predicates::static_filter`] documents the derivation and tests recompute it).
//!
//! Counters are per thread (no atomics on the hot path); [`stage_counts`] reads the
//! current thread's totals and [`reset_stage_counts`] clears them.

use super::{Approx, Exact, Sign};
use std::cell::Cell;

/// Which stage of the cascade decided a sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The static filter: plain `f64` with an a-priori error bound.
    Static,
    /// The `f64` filter with its rigorous, dynamically tracked error bound.
    Filter,
    /// Exact rational arithmetic.
    Exact,
}

/// How many signs each stage has decided on this thread.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StageCounts {
    /// Signs certified by a static filter.
    pub static_filter: u64,
    /// Signs certified by the dynamic floating-point filter.
    pub filter: u64,
    /// Signs that needed exact arithmetic.
    pub exact: u64,
}

impl StageCounts {
    /// Total number of decisions.
    pub fn total(&self) -> u64 {
        self.static_filter + self.filter + self.exact
    }

    /// The sum of two counts (of different threads, say).
    pub fn plus(&self, other: &StageCounts) -> StageCounts {
        StageCounts {
            static_filter: self.static_filter + other.static_filter,
            filter: self.filter + other.filter,
            exact: self.exact + other.exact,
        }
    }

    /// The counts accumulated since `earlier` (a previous reading on the same thread).
    pub fn since(&self, earlier: &StageCounts) -> StageCounts {
        StageCounts {
            static_filter: self.static_filter - earlier.static_filter,
            filter: self.filter - earlier.filter,
            exact: self.exact - earlier.exact,
        }
    }
}

thread_local! {
    static COUNTS: Cell<StageCounts> = const { Cell::new(StageCounts { static_filter: 0, filter: 0, exact: 0 }) };
    static EXACT_ONLY: Cell<bool> = const { Cell::new(false) };
}

/// The counters of the current thread.
pub fn stage_counts() -> StageCounts {
    COUNTS.with(|c| c.get())
}

/// Clears the counters of the current thread.
pub fn reset_stage_counts() {
    COUNTS.with(|c| c.set(StageCounts::default()));
}

/// Runs `f` with the filter switched off on this thread, so that every sign is computed
/// exactly. Tests use it as the oracle for the fast path; it is never needed for
/// correctness.
pub fn with_exact_only<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            EXACT_ONLY.with(|e| e.set(self.0));
        }
    }
    let _restore = Restore(EXACT_ONLY.with(|e| e.replace(true)));
    f()
}

/// Whether the filter is switched off on this thread (inside [`with_exact_only`]).
pub fn is_exact_only() -> bool {
    EXACT_ONLY.with(|e| e.get())
}

/// Runs `f` with the filter switched off if `exact_only` is set, and as usual otherwise:
/// the worker threads of a parallel computation use it to inherit the caller's
/// [`is_exact_only`] setting.
pub fn with_exact_only_if<R>(exact_only: bool, f: impl FnOnce() -> R) -> R {
    if exact_only {
        with_exact_only(f)
    } else {
        f()
    }
}

/// The exact sign of a polynomial, with the stage that decided it.
///
/// `fast` and `exact` must evaluate the same formula; `fast` is tried first and `exact`
/// only runs when the filter's bound does not exclude zero.
#[inline]
pub fn decide_traced(fast: impl FnOnce() -> Approx, exact: impl FnOnce() -> Exact) -> (Sign, Stage) {
    if !EXACT_ONLY.with(|e| e.get()) {
        if let Some(sign) = fast().certain_sign() {
            count(Stage::Filter);
            return (sign, Stage::Filter);
        }
    }
    count(Stage::Exact);
    (exact().sign(), Stage::Exact)
}

/// The filter stage alone, for one-sided tests that need only some signs: the sign of
/// `fast` when its bound certifies it (counted as a filter decision), `None` when it
/// does not, and always `None` under [`with_exact_only`] (the caller then takes its
/// exact path).
#[inline]
pub fn filter_sign(fast: impl FnOnce() -> Approx) -> Option<Sign> {
    if EXACT_ONLY.with(|e| e.get()) {
        return None;
    }
    let sign = fast().certain_sign()?;
    count(Stage::Filter);
    Some(sign)
}

/// Bumps one counter.
#[inline(always)]
fn count(stage: Stage) {
    COUNTS.with(|c| {
        let mut s = c.get();
        match stage {
            Stage::Static => s.static_filter += 1,
            Stage::Filter => s.filter += 1,
            Stage::Exact => s.exact += 1,
        }
        c.set(s)
    });
}

/// [`decide_traced`] with a static filter in front ([`Stage::Static`], e.g.
/// `predicates::static_filter`): `static_filter` returns a certain sign or `None` (never a
/// guess).
#[inline]
pub fn decide_staged(
    static_filter: impl FnOnce() -> Option<Sign>,
    fast: impl FnOnce() -> Approx,
    exact: impl FnOnce() -> Exact,
) -> (Sign, Stage) {
    if !EXACT_ONLY.with(|e| e.get()) {
        if let Some(sign) = static_filter() {
            count(Stage::Static);
            return (sign, Stage::Static);
        }
    }
    // out of line, so the hot static path stays small
    #[cold]
    #[inline(never)]
    fn slow(fast: impl FnOnce() -> Approx, exact: impl FnOnce() -> Exact) -> (Sign, Stage) {
        decide_traced(fast, exact)
    }
    slow(fast, exact)
}

/// The exact sign of a polynomial: [`decide_traced`] without the stage.
#[inline]
pub fn decide(fast: impl FnOnce() -> Approx, exact: impl FnOnce() -> Exact) -> Sign {
    decide_traced(fast, exact).0
}

/// The exact signs of several polynomials that share their inputs.
///
/// `fast` evaluates all of them in the filter; `exact` runs at most once, and only if
/// at least one filter sign is uncertain; it then supplies the uncertain signs. Each
/// sign is counted under the stage that decided it.
pub fn decide_all<const N: usize>(fast: impl FnOnce() -> [Approx; N], exact: impl FnOnce() -> [Exact; N]) -> [Sign; N] {
    decide_all_traced(fast, exact).0
}

/// [`decide_all`], with how many of the signs the exact stage supplied.
pub fn decide_all_traced<const N: usize>(
    fast: impl FnOnce() -> [Approx; N],
    exact: impl FnOnce() -> [Exact; N],
) -> ([Sign; N], usize) {
    let exact_only = EXACT_ONLY.with(|e| e.get());
    let certain: [Option<Sign>; N] = if exact_only {
        [None; N]
    } else {
        fast().map(|x| x.certain_sign())
    };
    let uncertain = certain.iter().filter(|s| s.is_none()).count() as u64;
    COUNTS.with(|c| {
        let mut s = c.get();
        s.filter += N as u64 - uncertain;
        s.exact += uncertain;
        c.set(s)
    });
    if uncertain == 0 {
        return (certain.map(|s| s.expect("checked above")), 0);
    }
    let exact = exact();
    let mut out = [Sign::Zero; N];
    for i in 0..N {
        out[i] = certain[i].unwrap_or_else(|| exact[i].sign());
    }
    (out, uncertain as usize)
}
