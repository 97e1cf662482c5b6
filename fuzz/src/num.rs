//! Number, point and tensor specifications biased towards the hard cases: exact ties
//! (integers times a power of two, mirror images), values a few ulps apart, and huge and
//! tiny magnitudes.

use arbitrary::Arbitrary;
use orphanfree::Tensor;

/// `2^e` exactly, for any `e` (0 below the subnormals, infinite above `2^1023`).
pub fn pow2(e: i32) -> f64 {
    if e > 1023 {
        f64::INFINITY
    } else if e >= -1022 {
        f64::from_bits(((e + 1023) as u64) << 52)
    } else if e >= -1074 {
        f64::from_bits(1u64 << (e + 1074))
    } else {
        0.0
    }
}

/// `x` moved by `k` ulps (`next_up` for `k > 0`, `next_down` for `k < 0`).
pub fn ulps(mut x: f64, k: i32) -> f64 {
    for _ in 0..k.unsigned_abs() {
        x = if k > 0 { x.next_up() } else { x.next_down() };
    }
    x
}

/// A number.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Num {
    /// Any bit pattern (non-finite values make the input be skipped).
    Bits(u64),
    /// `k 2^e`: small integers times a power of two, of any magnitude (exact sums,
    /// differences and mirror images).
    Dyadic {
        /// The integer.
        k: i16,
        /// The exponent (taken modulo the `f64` range).
        e: i16,
    },
    /// `m / 2^32`, in `[0, 1)`.
    Unit(u32),
    /// A power of two times `1 + 2^-52 j`: a value next to a power of two.
    NearPow2 {
        /// The exponent.
        e: i16,
        /// Ulps above the power (negative: below).
        j: i8,
    },
}

impl Num {
    /// The value.
    pub fn value(self) -> f64 {
        match self {
            Num::Bits(b) => f64::from_bits(b),
            Num::Dyadic { k, e } => k as f64 * pow2(exponent(e)),
            Num::Unit(m) => m as f64 * pow2(-32),
            Num::NearPow2 { e, j } => ulps(pow2(exponent(e)), j as i32),
        }
    }
}

/// An exponent in `[-1074, 1023]`, with small exponents the most likely.
fn exponent(e: i16) -> i32 {
    let e = e as i32;
    if e.abs() < 64 {
        e
    } else {
        (e + 1074).rem_euclid(1023 + 1074 + 1) - 1074
    }
}

/// A well-conditioned tensor: `a = (1 + ma 2^-16) 2^ea`, `c` likewise, `b = r sqrt(a c) /
/// 2^15` (so `|b| <= sqrt(ac)`), everything times `2^e`.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub struct Shape {
    /// Mantissa of `a`.
    pub ma: u16,
    /// Exponent of `a`.
    pub ea: i8,
    /// Mantissa of `c`.
    pub mc: u16,
    /// Exponent of `c`.
    pub ec: i8,
    /// Correlation, in units of `2^-15`.
    pub r: i16,
    /// Overall exponent.
    pub e: i16,
}

/// A tensor specification for a diagram: always finite, usually positive definite.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum ShapeSpec {
    /// See [`Shape`].
    Shaped(Shape),
    /// Nearly singular: `b = ±sqrt(a c)` moved `k % 8` ulps towards zero (the
    /// determinant rounds to zero or to the wrong sign in `f64`); `r` is not used.
    NearSingular(Shape, u8),
}

/// A tensor specification for the predicates: a shape, or any three numbers.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum TensorSpec {
    /// A shape.
    Shape(ShapeSpec),
    /// Entries as given (often not positive definite).
    Raw(Num, Num, Num),
}

/// Limits on the tensors a specification may produce.
#[derive(Clone, Copy, Debug)]
pub struct TensorRange {
    /// `|ea|, |ec| <= shape_exp`: diagonal entries in `[2^-shape_exp, 2^(shape_exp + 1))`.
    pub shape_exp: i32,
    /// `|e| <= scale_exp`.
    pub scale_exp: i32,
}

impl ShapeSpec {
    /// The entries `[a, b, c]`, before validation.
    pub fn entries(self, range: TensorRange) -> [f64; 3] {
        let clamp = |x: i32, m: i32| x.clamp(-m, m);
        let man = |m: u16, e: i8| (1.0 + m as f64 * pow2(-16)) * pow2(clamp(e as i32, range.shape_exp));
        let (ShapeSpec::Shaped(s) | ShapeSpec::NearSingular(s, _)) = self;
        let (a, c) = (man(s.ma, s.ea), man(s.mc, s.ec));
        let b = match self {
            ShapeSpec::Shaped(_) => s.r as f64 * pow2(-15) * (a * c).sqrt(),
            ShapeSpec::NearSingular(_, k) => ulps((a * c).sqrt(), -(k as i32 % 8)).copysign(s.r as f64),
        };
        let scale = pow2(clamp(s.e as i32, range.scale_exp));
        [a * scale, b * scale, c * scale]
    }

    /// The validated tensor, `None` when not positive definite (decided by
    /// [`Tensor::new`]).
    pub fn tensor(self, range: TensorRange) -> Option<Tensor> {
        let [a, b, c] = self.entries(range);
        Tensor::new(a, b, c).ok()
    }
}

impl TensorSpec {
    /// The entries `[a, b, c]`, before validation.
    pub fn entries(self, range: TensorRange) -> [f64; 3] {
        match self {
            TensorSpec::Shape(s) => s.entries(range),
            TensorSpec::Raw(a, b, c) => [a.value(), b.value(), c.value()],
        }
    }

    /// The validated tensor, `None` when the entries are not finite and positive
    /// definite (decided by [`Tensor::new`]).
    pub fn tensor(self, range: TensorRange) -> Option<Tensor> {
        let [a, b, c] = self.entries(range);
        Tensor::new(a, b, c).ok()
    }
}
