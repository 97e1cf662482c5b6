//! Closed intervals with outward rounding: rigorous enclosures of a polynomial over a
//! box of inputs, for the whole-domain certificate.
//!
//! Every operation computes its endpoints in round-to-nearest and then steps each one
//! outward by one ulp (`next_down` / `next_up`), which encloses the exact result since
//! a correctly rounded result is within half an ulp. A NaN endpoint (from `inf - inf`
//! or `0 * inf`) widens the interval to the whole line, so an enclosure is never lost.
//!
//! # Infinite ends
//!
//! An infinite end means "unbounded on that side", never a value: a lower end is at
//! most `f64::MAX` and an upper end at least `-f64::MAX`. Every interval is built by
//! [`Interval::new`] (or [`Scalar::from_f64`]), which widens a lower end of `+inf` to
//! `f64::MAX` and an upper end of `-inf` to `-f64::MAX`. That is what keeps overflow
//! sound: when an end's exact value exceeds `f64::MAX` it rounds to `f64::MAX` or to
//! `+inf`, and either way `f64::MAX` is a valid lower bound of it. Exact operations
//! (negation, doubling) may overflow too, and go through the same normalisation.
//! Underflow needs no special case: a subnormal result of `+`, `-` or doubling is exact,
//! and one of `*` or `/` errs by at most half the smallest subnormal, which the outward
//! step of one ulp covers.

use super::Scalar;

/// The closed interval `[lo, hi]` (possibly with infinite ends).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    /// The whole line.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// `[lo, hi]`; the whole line if either end is NaN or `lo > hi`. A lower end of
    /// `+inf` becomes `f64::MAX` and an upper end of `-inf` becomes `-f64::MAX` (see the
    /// module docs: an infinite end means unbounded, and a rounded `+inf` stands for a
    /// finite value above `f64::MAX`).
    #[inline]
    pub fn new(lo: f64, hi: f64) -> Interval {
        if lo <= hi {
            Interval {
                lo: lo.min(f64::MAX),
                hi: hi.max(-f64::MAX),
            }
        } else {
            Interval::ENTIRE
        }
    }

    /// Lower end.
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper end.
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// `true` when every point is strictly positive.
    pub fn is_positive(&self) -> bool {
        self.lo > 0.0
    }

    /// `true` when every point is strictly negative.
    pub fn is_negative(&self) -> bool {
        self.hi < 0.0
    }

    /// `[-r, r]` for `r >= 0`.
    pub fn symmetric(r: f64) -> Interval {
        Interval::new(-r, r)
    }

    /// Encloses `{x * x : x in self}` (tighter than `self * self` when the interval
    /// contains zero).
    pub fn square_range(&self) -> Interval {
        let (a, b) = (self.lo.abs(), self.hi.abs());
        let (small, big) = if a < b { (a, b) } else { (b, a) };
        let (small2, big2) = (small * small, big * big);
        if both_finite(small2, big2) {
            // the same steps as below, bit for bit, without the guards
            let lo = if self.lo <= 0.0 && self.hi >= 0.0 {
                0.0
            } else {
                let d = step_down_finite(small2);
                if d > 0.0 {
                    d
                } else {
                    0.0
                }
            };
            return Interval {
                lo,
                hi: step_up_finite(big2),
            };
        }
        self.square_range_general()
    }

    /// [`Interval::square_range`] when a square is not finite.
    #[cold]
    #[inline(never)]
    fn square_range_general(&self) -> Interval {
        let a = self.lo.abs();
        let b = self.hi.abs();
        let big = outward_up(a.max(b) * a.max(b));
        if self.lo <= 0.0 && self.hi >= 0.0 {
            Interval::new(0.0, big)
        } else {
            let small = a.min(b);
            Interval::new(outward_down(small * small).max(0.0), big)
        }
    }

    /// Encloses `self / rhs` for a strictly positive `rhs`; the whole line otherwise.
    pub fn div_positive(&self, rhs: &Interval) -> Interval {
        if rhs.lo.is_nan() || rhs.lo <= 0.0 {
            return Interval::ENTIRE;
        }
        let c = [self.lo / rhs.lo, self.lo / rhs.hi, self.hi / rhs.lo, self.hi / rhs.hi];
        hull(c)
    }

    /// The smallest interval containing both.
    pub fn union(&self, other: &Interval) -> Interval {
        Interval::new(self.lo.min(other.lo), self.hi.max(other.hi))
    }

    /// The overlap of two enclosures of the same values, which encloses them too. True
    /// enclosures always overlap; should NaN ends make the overlap empty, `self` is
    /// kept (a NaN end alone is ignored: `f64::max` and `min` skip it).
    pub fn intersection(&self, other: &Interval) -> Interval {
        let (lo, hi) = (self.lo.max(other.lo), self.hi.min(other.hi));
        if lo <= hi {
            Interval { lo, hi }
        } else {
            *self
        }
    }

    /// [`Scalar::add`] when an end of the sum is not finite.
    #[cold]
    #[inline(never)]
    fn add_slow(&self, rhs: &Self) -> Self {
        if all_finite(self.lo, self.hi, rhs.lo, rhs.hi) {
            return Interval {
                lo: (self.lo + rhs.lo).next_down(),
                hi: (self.hi + rhs.hi).next_up(),
            };
        }
        Interval::new(outward_down(self.lo + rhs.lo), outward_up(self.hi + rhs.hi))
    }

    /// [`Scalar::sub`] when an end of the difference is not finite.
    #[cold]
    #[inline(never)]
    fn sub_slow(&self, rhs: &Self) -> Self {
        if all_finite(self.lo, self.hi, rhs.lo, rhs.hi) {
            return Interval {
                lo: (self.lo - rhs.hi).next_down(),
                hi: (self.hi - rhs.lo).next_up(),
            };
        }
        Interval::new(outward_down(self.lo - rhs.hi), outward_up(self.hi - rhs.lo))
    }

    /// [`Scalar::mul`] when a product of ends is not finite.
    #[cold]
    #[inline(never)]
    fn mul_slow(&self, rhs: &Self) -> Self {
        let c = [self.lo * rhs.lo, self.lo * rhs.hi, self.hi * rhs.lo, self.hi * rhs.hi];
        if all_finite(self.lo, self.hi, rhs.lo, rhs.hi) {
            return Interval {
                lo: min2(min2(c[0], c[1]), min2(c[2], c[3])).next_down(),
                hi: max2(max2(c[0], c[1]), max2(c[2], c[3])).next_up(),
            };
        }
        hull(c)
    }

    /// Encloses `a - b` for numbers `a`, `b`: the same interval as
    /// `Interval::from_f64(a).sub(&Interval::from_f64(b))`, bit for bit.
    #[inline(always)]
    pub fn difference(a: f64, b: f64) -> Interval {
        let d = a - b;
        if both_finite(d, d) {
            return Interval {
                lo: step_down_finite(d),
                hi: step_up_finite(d),
            };
        }
        Interval::from_f64(a).sub(&Interval::from_f64(b))
    }

    /// Encloses `self * k` for a number `k`: the same interval as
    /// `self.mul(&Interval::from_f64(k))`, bit for bit, with two products instead of four.
    #[inline(always)]
    pub fn scale(&self, k: f64) -> Interval {
        let (a, b) = (self.lo * k, self.hi * k);
        if both_finite(a, b) {
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            return Interval {
                lo: step_down_finite(lo),
                hi: step_up_finite(hi),
            };
        }
        self.mul_slow(&Interval::from_f64(k))
    }

    /// Midpoint (for output and for choosing split points only).
    pub fn mid(&self) -> f64 {
        0.5 * self.lo + 0.5 * self.hi
    }
}

#[inline]
fn outward_down(x: f64) -> f64 {
    if x.is_nan() {
        f64::NEG_INFINITY
    } else {
        step_down(x)
    }
}

#[inline]
fn outward_up(x: f64) -> f64 {
    if x.is_nan() {
        f64::INFINITY
    } else {
        step_up(x)
    }
}

/// `x.next_up()` for a finite `x`, bit for bit, without branches: `x + 0.0` turns `-0`
/// into `+0` (and leaves every other value as it is), and then the bit pattern, read as
/// a signed integer, moves one step away from zero for `x >= 0` and one step towards
/// zero for `x < 0`. `f64::MAX` steps to `+inf`, like `next_up`.
#[inline(always)]
pub(crate) fn step_up_finite(x: f64) -> f64 {
    let b = (x + 0.0).to_bits() as i64;
    f64::from_bits(b.wrapping_add((b >> 63) | 1) as u64)
}

/// `x.next_down()` for a finite `x`, bit for bit: `-(-x).next_up()`.
#[inline(always)]
pub(crate) fn step_down_finite(x: f64) -> f64 {
    -step_up_finite(-x)
}

/// `x.next_up()` for every `x`, bit for bit (`+inf` and NaN are returned unchanged).
#[inline(always)]
pub(crate) fn step_up(x: f64) -> f64 {
    if x < f64::INFINITY {
        step_up_finite(x)
    } else {
        x
    }
}

/// `x.next_down()` for every `x`, bit for bit (`-inf` and NaN are returned unchanged).
#[inline(always)]
pub(crate) fn step_down(x: f64) -> f64 {
    if x > f64::NEG_INFINITY {
        step_down_finite(x)
    } else {
        x
    }
}

/// The outward-rounded hull of four candidate endpoints.
#[inline]
fn hull(c: [f64; 4]) -> Interval {
    if c.iter().any(|x| x.is_nan()) {
        return Interval::ENTIRE;
    }
    let lo = c[0].min(c[1]).min(c[2]).min(c[3]);
    let hi = c[0].max(c[1]).max(c[2]).max(c[3]);
    Interval::new(outward_down(lo), outward_up(hi))
}

/// Whether all four values are finite.
/// With finite operands `+`, `-` and `*` never give NaN, so the fast paths below need no
/// NaN checks; an overflowed end is `±inf` and the outward step maps a lower `+inf` to
/// `f64::MAX` (and an upper `-inf` to `-f64::MAX`), as [`Interval::new`] would.
#[inline(always)]
fn all_finite(a: f64, b: f64, c: f64, d: f64) -> bool {
    a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite()
}

/// Whether both values are finite (neither infinite nor NaN); `&` rather than `&&`
/// keeps it free of branches.
#[inline(always)]
fn both_finite(a: f64, b: f64) -> bool {
    a.is_finite() & b.is_finite()
}

/// The smaller of two non-NaN values (a plain compare, cheaper than `f64::min`).
#[inline(always)]
fn min2(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// The larger of two non-NaN values.
#[inline(always)]
fn max2(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

impl Scalar for Interval {
    fn from_f64(x: f64) -> Self {
        Interval::new(x, x)
    }

    #[inline(always)]
    fn add(&self, rhs: &Self) -> Self {
        // finite sums come only from finite operands (an infinite or NaN operand gives
        // an infinite or NaN sum), and then the plain outward step is what `new` would do
        let (lo, hi) = (self.lo + rhs.lo, self.hi + rhs.hi);
        if both_finite(lo, hi) {
            return Interval {
                lo: step_down_finite(lo),
                hi: step_up_finite(hi),
            };
        }
        self.add_slow(rhs)
    }

    #[inline(always)]
    fn sub(&self, rhs: &Self) -> Self {
        let (lo, hi) = (self.lo - rhs.hi, self.hi - rhs.lo);
        if both_finite(lo, hi) {
            return Interval {
                lo: step_down_finite(lo),
                hi: step_up_finite(hi),
            };
        }
        self.sub_slow(rhs)
    }

    #[inline(always)]
    fn mul(&self, rhs: &Self) -> Self {
        // four finite products come only from finite operands (an infinite operand end
        // times anything is infinite or NaN), so none is NaN and plain compares order them
        let c = [self.lo * rhs.lo, self.lo * rhs.hi, self.hi * rhs.lo, self.hi * rhs.hi];
        if both_finite(c[0], c[1]) && both_finite(c[2], c[3]) {
            return Interval {
                lo: step_down_finite(min2(min2(c[0], c[1]), min2(c[2], c[3]))),
                hi: step_up_finite(max2(max2(c[0], c[1]), max2(c[2], c[3]))),
            };
        }
        self.mul_slow(rhs)
    }

    fn neg(&self) -> Self {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }

    fn double(&self) -> Self {
        // exact, except that an end may overflow: `new` keeps the enclosure
        Interval::new(2.0 * self.lo, 2.0 * self.hi)
    }

    fn square(&self) -> Self {
        self.square_range()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rug::Rational;

    fn contains(i: &Interval, x: &Rational) -> bool {
        (i.lo == f64::NEG_INFINITY || Rational::from_f64(i.lo).unwrap() <= *x)
            && (i.hi == f64::INFINITY || Rational::from_f64(i.hi).unwrap() >= *x)
    }

    #[test]
    fn operations_enclose_exact_results() {
        let xs = [0.1, -0.3, 1e-300, 3e300, -7.25, 0.0, 1.0 / 3.0];
        for &a in &xs {
            for &b in &xs {
                let (ia, ib) = (Interval::from_f64(a), Interval::from_f64(b));
                let (ra, rb) = (Rational::from_f64(a).unwrap(), Rational::from_f64(b).unwrap());
                assert!(contains(&ia.add(&ib), &Rational::from(&ra + &rb)));
                assert!(contains(&ia.sub(&ib), &Rational::from(&ra - &rb)));
                assert!(contains(&ia.mul(&ib), &Rational::from(&ra * &rb)));
                assert!(contains(&ia.square(), &Rational::from(&ra * &ra)));
            }
        }
    }

    /// Values at the edges of the `f64` range: zero, subnormals, the smallest normal,
    /// moderate values, and values whose doubles, sums or squares overflow.
    fn edge_values() -> Vec<f64> {
        let tiny = f64::from_bits(1); // 2^-1074
        let mut v = vec![
            0.0,
            tiny,
            3.0 * tiny,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE - tiny,
            1e-300,
            1.0 / 3.0,
            1.0,
            2f64.powi(511),
            2f64.powi(1022),
            2f64.powi(1023),
            1.5 * 2f64.powi(1023),
            f64::MAX,
        ];
        let negatives: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(negatives);
        v
    }

    fn rational(x: f64) -> Rational {
        Rational::from_f64(x).expect("edge values are finite")
    }

    /// Every interval `[a, b]` with ends from [`edge_values`].
    fn edge_intervals() -> Vec<Interval> {
        let v = edge_values();
        let mut out = Vec::new();
        for &a in &v {
            for &b in &v {
                if a <= b {
                    out.push(Interval::new(a, b));
                }
            }
        }
        out
    }

    /// An infinite end must mean "unbounded", never a finite value's bound.
    fn assert_well_formed(i: &Interval) {
        assert!(i.lo() <= i.hi(), "{i:?}");
        assert!(
            i.lo() <= f64::MAX && i.hi() >= -f64::MAX,
            "an infinite end that is not unbounded: {i:?}"
        );
    }

    #[test]
    fn operations_enclose_exact_results_at_overflow_and_underflow() {
        let intervals = edge_intervals();
        for x in &intervals {
            let ends = [rational(x.lo()), rational(x.hi())];
            let neg = x.neg();
            let dbl = x.double();
            let sq = x.square();
            for r in [&neg, &dbl, &sq] {
                assert_well_formed(r);
            }
            for e in &ends {
                assert!(contains(&neg, &Rational::from(-e)), "-{e} not in {neg:?}");
                assert!(
                    contains(&dbl, &Rational::from(e * 2u32)),
                    "2 * {e} not in {dbl:?} (from {x:?})"
                );
                assert!(contains(&sq, &Rational::from(e * e)), "{e}^2 not in {sq:?}");
            }
            for y in &intervals {
                let yends = [rational(y.lo()), rational(y.hi())];
                let (sum, diff, prod) = (x.add(y), x.sub(y), x.mul(y));
                for r in [&sum, &diff, &prod] {
                    assert_well_formed(r);
                }
                for a in &ends {
                    for b in &yends {
                        assert!(contains(&sum, &Rational::from(a + b)), "{x:?} + {y:?} = {sum:?}");
                        assert!(contains(&diff, &Rational::from(a - b)), "{x:?} - {y:?} = {diff:?}");
                        assert!(contains(&prod, &Rational::from(a * b)), "{x:?} * {y:?} = {prod:?}");
                    }
                }
                if y.lo() > 0.0 {
                    let quo = x.div_positive(y);
                    assert_well_formed(&quo);
                    for a in &ends {
                        for b in &yends {
                            assert!(contains(&quo, &Rational::from(a / b)), "{x:?} / {y:?} = {quo:?}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn an_overflowing_double_stays_an_enclosure() {
        // the defect that once made a certificate unsound: 2 * [2^1023, 2^1023] became
        // [inf, inf], and adding a negative number then gave a finite lower end that
        // exceeded the exact value
        let big = Interval::from_f64(2f64.powi(1023));
        let d = big.double();
        assert_eq!(d.lo(), f64::MAX);
        assert_eq!(d.hi(), f64::INFINITY);
        let shifted = d.add(&Interval::from_f64(-f64::MAX));
        let exact = rational(2f64.powi(1023)) * 2u32 - rational(f64::MAX);
        assert!(contains(&shifted, &exact), "{shifted:?}");
        // an infinite f64 can only stand for an unbounded value
        assert_eq!(Interval::from_f64(f64::INFINITY).lo(), f64::MAX);
        assert_eq!(Interval::from_f64(f64::NEG_INFINITY).hi(), -f64::MAX);
    }

    #[test]
    fn the_fast_square_is_the_general_one_bit_for_bit() {
        for x in edge_intervals() {
            let (a, b) = (x.square_range(), x.square_range_general());
            assert_eq!(
                (a.lo().to_bits(), a.hi().to_bits()),
                (b.lo().to_bits(), b.hi().to_bits()),
                "{x:?}"
            );
        }
    }

    #[test]
    fn the_difference_of_numbers_is_the_difference_of_points_bit_for_bit() {
        let mut xs = edge_values();
        xs.extend([f64::INFINITY, f64::NEG_INFINITY]);
        for &a in &xs {
            for &b in &xs {
                let (d, e) = (
                    Interval::difference(a, b),
                    Interval::from_f64(a).sub(&Interval::from_f64(b)),
                );
                assert_eq!(
                    (d.lo().to_bits(), d.hi().to_bits()),
                    (e.lo().to_bits(), e.hi().to_bits()),
                    "{a:e} - {b:e}"
                );
            }
        }
    }

    #[test]
    fn scaling_is_the_product_with_a_point_bit_for_bit() {
        let intervals = edge_intervals();
        for x in &intervals {
            for k in edge_values().into_iter().chain([f64::INFINITY, f64::NEG_INFINITY]) {
                let (a, b) = (x.scale(k), x.mul(&Interval::from_f64(k)));
                assert_eq!(
                    (a.lo().to_bits(), a.hi().to_bits()),
                    (b.lo().to_bits(), b.hi().to_bits()),
                    "{x:?} * {k:e}"
                );
            }
        }
    }

    #[test]
    fn the_branch_free_steps_are_next_up_and_next_down_bit_for_bit() {
        let mut xs = edge_values();
        xs.extend([f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN, -0.0]);
        xs.push(f64::from_bits(0x7fff_ffff_ffff_ffff));
        xs.push(f64::from_bits(0xffff_ffff_ffff_ffff));
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..100_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            xs.push(f64::from_bits(state));
        }
        for x in xs {
            assert_eq!(step_up(x).to_bits(), x.next_up().to_bits(), "{x:e}");
            assert_eq!(step_down(x).to_bits(), x.next_down().to_bits(), "{x:e}");
            if x.is_finite() {
                assert_eq!(step_up_finite(x).to_bits(), x.next_up().to_bits(), "{x:e}");
                assert_eq!(step_down_finite(x).to_bits(), x.next_down().to_bits(), "{x:e}");
            }
        }
    }

    #[test]
    fn nan_widens_to_the_whole_line() {
        let inf = Interval::new(f64::INFINITY, f64::INFINITY);
        let d = inf.sub(&inf);
        assert_eq!(d, Interval::ENTIRE);
        assert_eq!(Interval::from_f64(0.0).mul(&Interval::ENTIRE), Interval::ENTIRE);
    }

    #[test]
    fn square_of_a_straddling_interval_starts_at_zero() {
        let i = Interval::new(-1.0, 2.0);
        assert_eq!(i.square().lo(), 0.0);
        assert!(i.square().hi() >= 4.0);
        assert!(i.mul(&i).lo() <= -2.0);
    }
}
