//! Exact rational arithmetic (`rug::Rational`): every finite `f64` is a dyadic rational,
//! so every predicate polynomial has an exact value here.

use super::{Scalar, Sign};
use rug::Rational;
use std::cmp::Ordering;

/// An exact rational number.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Exact(pub Rational);

impl Exact {
    /// The exact sign.
    pub fn sign(&self) -> Sign {
        match self.0.cmp0() {
            Ordering::Less => Sign::Negative,
            Ordering::Equal => Sign::Zero,
            Ordering::Greater => Sign::Positive,
        }
    }

    /// The nearest `f64` (for output only; never fed back into a decision).
    pub fn to_f64(&self) -> f64 {
        self.0.to_f64()
    }
}

impl Scalar for Exact {
    fn from_f64(x: f64) -> Self {
        Exact(Rational::from_f64(x).expect("non-finite f64 reached a predicate: this is a bug in orphanfree"))
    }

    fn add(&self, rhs: &Self) -> Self {
        Exact(Rational::from(&self.0 + &rhs.0))
    }

    fn sub(&self, rhs: &Self) -> Self {
        Exact(Rational::from(&self.0 - &rhs.0))
    }

    fn mul(&self, rhs: &Self) -> Self {
        Exact(Rational::from(&self.0 * &rhs.0))
    }

    fn neg(&self) -> Self {
        Exact(Rational::from(-&self.0))
    }

    fn double(&self) -> Self {
        Exact(Rational::from(&self.0 * 2u32))
    }
}

/// The smallest `f64` at least the exact rational (an upper bound, equal when exact).
pub fn round_up(r: &Rational) -> f64 {
    let x = r.to_f64();
    if *r == x {
        x
    } else {
        x.next_up()
    }
}

/// The largest `f64` at most the exact rational (a lower bound, equal when exact).
pub fn round_down(r: &Rational) -> f64 {
    let x = r.to_f64();
    if *r == x {
        x
    } else {
        x.next_down()
    }
}
