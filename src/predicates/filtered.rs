//! One filtered predicate, as CGAL's `Filtered_predicate` builds them: a predicate is a
//! [`Form`], one polynomial (or a few sharing their inputs) written once for any
//! [`Lift`] scalar, and [`signs`] decides it by one call: the static filter if the form
//! has one, then the `f64` filter with its rigorous bound, then exact rationals only for
//! the signs the filter could not certify. Every decision is also counted per predicate
//! ([`predicate_counts`]), as geogram keeps its predicate statistics, so a report can
//! say which predicate needed the exact stage.

use super::{Lift, ParamValue};
use crate::arith::{decide_all_traced, decide_staged, decide_traced, Approx, Exact, Sign, Stage, StageCounts};
use std::cell::Cell;

/// The predicates of this module, for the counters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Predicate {
    /// [`super::gap_sign`]: which of two sites is closer, a tensor per site.
    Gap,
    /// [`super::gap_sign_shared`]: the same with one tensor for both.
    GapShared,
    /// [`super::distance_sign`]: a squared distance against a squared radius.
    Distance,
    /// [`super::radius_sign`]: a distance against a radius.
    Radius,
    /// [`super::compare_params`]: two symbolic parameters along a segment.
    CompareParams,
    /// [`super::clip_to_triangle`]: a segment against a triangle's edge line.
    ClipEdge,
    /// [`super::ls_segment`]: a Labelle/Shewchuk gap along a whole segment.
    LsSegment,
    /// [`super::ls_sign_at`]: a Labelle/Shewchuk gap at a parameter.
    LsSignAt,
    /// [`super::dw_piece`]: a Du/Wang gap along a piece in one element.
    DwPiece,
    /// [`super::dw_sign_at`]: a Du/Wang gap at a parameter.
    DwSignAt,
    /// [`super::compare_param_value`]: a symbolic parameter against a value.
    CompareParamValue,
    /// [`super::point_on_segment_in_triangle`]: a point of a segment against an edge line.
    PointInTriangle,
    /// [`super::edge_implication`]: a gap's sign on both sides of a mesh edge.
    EdgeImplication,
}

impl Predicate {
    /// Every predicate, in the order of [`PredicateCounts`].
    pub const ALL: [Predicate; 13] = [
        Predicate::Gap,
        Predicate::GapShared,
        Predicate::Distance,
        Predicate::Radius,
        Predicate::CompareParams,
        Predicate::ClipEdge,
        Predicate::LsSegment,
        Predicate::LsSignAt,
        Predicate::DwPiece,
        Predicate::DwSignAt,
        Predicate::CompareParamValue,
        Predicate::PointInTriangle,
        Predicate::EdgeImplication,
    ];

    /// A short name (the function's).
    pub fn name(self) -> &'static str {
        match self {
            Predicate::Gap => "gap_sign",
            Predicate::GapShared => "gap_sign_shared",
            Predicate::Distance => "distance_sign",
            Predicate::Radius => "radius_sign",
            Predicate::CompareParams => "compare_params",
            Predicate::ClipEdge => "clip_to_triangle",
            Predicate::LsSegment => "ls_segment",
            Predicate::LsSignAt => "ls_sign_at",
            Predicate::DwPiece => "dw_piece",
            Predicate::DwSignAt => "dw_sign_at",
            Predicate::CompareParamValue => "compare_param_value",
            Predicate::PointInTriangle => "point_on_segment_in_triangle",
            Predicate::EdgeImplication => "edge_implication",
        }
    }

    /// The position in [`Predicate::ALL`] (the declaration order).
    fn index(self) -> usize {
        self as usize
    }
}

/// A predicate's polynomials, written once: `eval` at [`Approx`] is the filter, at
/// [`Exact`] the exact stage.
pub(crate) trait Form<const N: usize> {
    /// Which predicate this is (for the counters).
    const PREDICATE: Predicate;
    /// The `N` polynomials at the form's inputs.
    fn eval<T: Lift>(&self) -> [T; N];
    /// Whether the filter can evaluate the form: `false` when an input is not an `f64`
    /// leaf (a rational parameter), which leaves the exact stage.
    fn filtered(&self) -> bool {
        true
    }
    /// Whether [`Form::static_sign`] is worth trying first (one-polynomial forms).
    const STATIC: bool = false;
    /// A static filter's certain sign, or `None` (never a guess).
    fn static_sign(&self) -> Option<Sign> {
        None
    }
}

/// How many signs each stage decided, per predicate, on this thread.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PredicateCounts([StageCounts; Predicate::ALL.len()]);

impl PredicateCounts {
    /// The counts of one predicate.
    pub fn get(&self, p: Predicate) -> StageCounts {
        self.0[p.index()]
    }

    /// The counts accumulated since `earlier` (a previous reading on the same thread).
    pub fn since(&self, earlier: &PredicateCounts) -> PredicateCounts {
        let mut out = *self;
        for (o, e) in out.0.iter_mut().zip(earlier.0.iter()) {
            *o = o.since(e);
        }
        out
    }

    /// The sum of two readings (of different threads, say).
    pub fn plus(&self, other: &PredicateCounts) -> PredicateCounts {
        let mut out = *self;
        for (o, e) in out.0.iter_mut().zip(other.0.iter()) {
            *o = o.plus(e);
        }
        out
    }
}

/// Per predicate and stage (static, filter, exact), one counter each, so that a tally
/// touches one word.
const SLOTS: usize = 3 * Predicate::ALL.len();

thread_local! {
    static PER_PREDICATE: [Cell<u64>; SLOTS] = const { [const { Cell::new(0) }; SLOTS] };
}

/// The per-predicate counters of the current thread. Signs of a rational parameter,
/// which skip the filter, count as exact here (the thread's stage totals,
/// [`crate::arith::stage_counts`], do not count them).
pub fn predicate_counts() -> PredicateCounts {
    PER_PREDICATE.with(|c| {
        let mut out = PredicateCounts::default();
        for (i, s) in out.0.iter_mut().enumerate() {
            *s = StageCounts {
                static_filter: c[3 * i].get(),
                filter: c[3 * i + 1].get(),
                exact: c[3 * i + 2].get(),
            };
        }
        out
    })
}

#[inline(always)]
fn tally(p: Predicate, stage: Stage, n: u64) {
    let slot = 3 * p.index()
        + match stage {
            Stage::Static => 0,
            Stage::Filter => 1,
            Stage::Exact => 2,
        };
    PER_PREDICATE.with(|c| c[slot].set(c[slot].get() + n));
}

/// The exact signs of a form's polynomials, filter first (see the module docs); the
/// exact stage runs once, for the signs the filter could not certify.
#[inline]
pub(crate) fn signs<const N: usize, F: Form<N>>(form: &F) -> [Sign; N] {
    if !form.filtered() {
        tally(F::PREDICATE, Stage::Exact, N as u64);
        return form.eval::<Exact>().map(|x| x.sign());
    }
    let (out, exact) = decide_all_traced(|| form.eval::<Approx>(), || form.eval::<Exact>());
    tally(F::PREDICATE, Stage::Filter, (N - exact) as u64);
    tally(F::PREDICATE, Stage::Exact, exact as u64);
    out
}

/// The exact sign of a one-polynomial form: its static filter if it has one
/// ([`Form::STATIC`]), then the `f64` filter, then exact.
#[inline]
pub(crate) fn sign<F: Form<1>>(form: &F) -> Sign {
    if !form.filtered() {
        tally(F::PREDICATE, Stage::Exact, 1);
        let [x] = form.eval::<Exact>();
        return x.sign();
    }
    let fast = || {
        let [x] = form.eval::<Approx>();
        x
    };
    let exact = || {
        let [x] = form.eval::<Exact>();
        x
    };
    let (sign, stage) = if F::STATIC {
        decide_staged(|| form.static_sign(), fast, exact)
    } else {
        decide_traced(fast, exact)
    };
    tally(F::PREDICATE, stage, 1);
    sign
}

/// A parameter value as a scalar: an `f64` as itself; a rational exactly, and in the
/// filter as its nearest `f64` (never evaluated there: forms at a rational parameter are
/// not [`Form::filtered`]).
pub(crate) fn param<T: Lift>(t: &ParamValue) -> T {
    match t {
        ParamValue::Float(x) => T::from_f64(*x),
        ParamValue::Rational(r) => T::rational(r),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{distance_sign, gap_sign, ls_sign_at, radius_sign, Predicate};
    use super::*;
    use crate::metric::{Tensor, TensorAt, TensorSource};

    fn plain(a: f64, b: f64, c: f64) -> TensorAt {
        TensorAt::new(TensorSource::Plain(Tensor::new(a, b, c).expect("a valid tensor")))
    }

    #[test]
    fn all_lists_the_predicates_in_declaration_order() {
        for (i, p) in Predicate::ALL.iter().enumerate() {
            assert_eq!(p.index(), i, "{}", p.name());
        }
    }

    #[test]
    fn a_distance_and_a_radius_are_counted_apart() {
        let t = plain(4.0, 0.0, 1.0);
        let before = predicate_counts();
        // d = 4 * 0.5^2 = 1: against r2 = 1 and against r = 1
        assert_eq!(distance_sign([0.5, 0.0], [0.0, 0.0], &t, 1.0), Sign::Zero);
        assert_eq!(radius_sign([0.5, 0.0], [0.0, 0.0], &t, 1.0), Sign::Zero);
        assert_eq!(radius_sign([0.5, 0.0], [0.0, 0.0], &t, 2.0), Sign::Negative);
        let since = predicate_counts().since(&before);
        assert_eq!(since.get(Predicate::Distance).total(), 1);
        assert_eq!(since.get(Predicate::Radius).total(), 2);
    }

    #[test]
    fn each_predicate_counts_the_stage_that_decided_it() {
        let t = plain(2.0, 0.5, 3.0);
        let before = predicate_counts();
        // a clear answer: a filter decides it
        assert_eq!(gap_sign([0.1, 0.0], [0.0, 0.0], &t, [1.0, 0.0], &t), Sign::Positive);
        // an exact tie (the point on the bisector of a uniform metric): only exact
        // arithmetic can say Zero
        assert_eq!(
            gap_sign([0.5, 0.0], [0.0, 0.0], &t, [1.0, 0.0], &plain(2.0, 0.5, 3.0)),
            Sign::Zero
        );
        let gap = predicate_counts().since(&before).get(Predicate::Gap);
        assert_eq!(gap.total(), 2);
        assert_eq!(gap.exact, 1, "{gap:?}");
        // a rational parameter skips the filter and counts as exact
        let half = ParamValue::Rational(rug::Rational::from((1, 2)));
        let at = predicate_counts();
        let s = ls_sign_at([0.0, 0.0], [1.0, 0.0], &t, [1.0, 0.0], &t, &half);
        assert_eq!(s, Sign::Zero);
        let ls = predicate_counts().since(&at).get(Predicate::LsSignAt);
        assert_eq!((ls.exact, ls.filter, ls.static_filter), (1, 0, 0));
        // the other predicates did not move
        for p in Predicate::ALL {
            if !matches!(p, Predicate::LsSignAt) {
                assert_eq!(predicate_counts().since(&at).get(p).total(), 0, "{}", p.name());
            }
        }
    }
}
