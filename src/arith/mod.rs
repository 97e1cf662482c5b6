//! Number types, with no geometry in them.
//!
//! Every predicate in `orphanfree` is one polynomial written once, generically over
//! [`Scalar`], and evaluated first with [`Approx`] (an `f64` that carries a rigorous
//! bound on its own rounding error) and, only when that bound cannot certify the sign,
//! with [`Exact`] (a `rug` rational). The staging, [`decide`], lives in
//! `cascade`: it is about number types, not geometry.

mod approx;
pub(crate) mod cascade;
mod exact;
mod interval;
mod plain;

pub use approx::{Approx, MIN_PRODUCT_PERMANENT, UNIT_ROUNDOFF};
#[cfg(test)]
pub(crate) use cascade::with_exact_only;
pub use cascade::{
    decide, decide_all, decide_all_traced, decide_staged, filter_sign, is_exact_only, stage_counts, with_exact_only_if,
    StageCounts,
};
pub(crate) use cascade::{decide_traced, Stage};
pub use exact::{round_down, round_up, Exact};
pub use interval::Interval;
pub(crate) use interval::{step_down, step_down_finite, step_up, step_up_finite};

use std::cmp::Ordering;

/// The sign of an exactly evaluated quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sign {
    /// Strictly below zero.
    Negative,
    /// Exactly zero.
    Zero,
    /// Strictly above zero.
    Positive,
}

impl Sign {
    /// The sign of `-x` given the sign of `x`.
    pub fn flip(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }

    /// The sign of a product given the signs of its factors.
    pub fn times(self, other: Sign) -> Sign {
        match (self, other) {
            (Sign::Zero, _) | (_, Sign::Zero) => Sign::Zero,
            (a, b) if a == b => Sign::Positive,
            _ => Sign::Negative,
        }
    }

    /// The ordering of `x` against zero.
    pub fn as_ordering(self) -> Ordering {
        match self {
            Sign::Negative => Ordering::Less,
            Sign::Zero => Ordering::Equal,
            Sign::Positive => Ordering::Greater,
        }
    }

    /// `true` for [`Sign::Positive`] and [`Sign::Zero`].
    pub fn is_nonnegative(self) -> bool {
        self != Sign::Negative
    }
}

/// A commutative ring in which predicates are written.
///
/// Implementers must be exact ([`Exact`]) or carry a rigorous error bound so that
/// [`Approx::certain_sign`] never lies. Only `+`, `-`, `*` and doubling are needed:
/// every division in the mathematics is multiplied out by a denominator whose sign is
/// decided first.
pub trait Scalar: Clone {
    /// The exact value of a finite `f64` (callers validate finiteness at the door).
    fn from_f64(x: f64) -> Self;
    /// `self + rhs`.
    fn add(&self, rhs: &Self) -> Self;
    /// `self - rhs`.
    fn sub(&self, rhs: &Self) -> Self;
    /// `self * rhs`.
    fn mul(&self, rhs: &Self) -> Self;
    /// `-self` (exact in every implementation).
    fn neg(&self) -> Self;
    /// `2 * self` (exact in every implementation, barring overflow in `Approx`, which
    /// makes the bound infinite and therefore uncertain).
    fn double(&self) -> Self;
    /// `self * self`.
    fn square(&self) -> Self {
        self.mul(self)
    }
}
