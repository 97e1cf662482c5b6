//! The only place where geometry is decided. (One decision sits below this layer: the
//! orientation sign, which the mesh needs to validate its triangles; it lives in
//! `metric` and is this module's [`orientation`] and [`side_of_line`].)
//!
//! Every function here returns a [`Sign`] or an enum named for the answer. Each
//! predicate is one form (a struct of its inputs implementing `filtered::Form`, whose
//! `eval` writes the polynomials of `forms` once for any [`Lift`] scalar), decided by
//! one call of the filtered-predicate wrapper: the static filter where there is one, the
//! `f64` filter, and exact arithmetic only for the signs the filter could not certify.
//! The wrapper counts each decision per predicate and stage ([`predicate_counts`]).
//! The two exact constructions the predicates and the witnesses share (a Du/Wang
//! quadratic and a symbolic parameter as rationals) are in the crate-internal
//! `construct` module: values, not decisions. Inputs are `f64` values exactly as given (every finite `f64` is a
//! dyadic rational), plus tensors described by where they come from
//! ([`TensorAt`], [`AlongTensor`]), so the exact stage recomputes every derived
//! quantity from the inputs. Constructed points are never inputs.

pub(crate) mod construct;
mod edge_cover;
mod filtered;
pub(crate) mod forms;
pub(crate) mod static_filter;

pub(crate) use construct::{dw_quadratic_exact, param_exact};
pub use edge_cover::{edge_cover, EdgeCover};
use filtered::{param, sign, signs, Form};
pub use filtered::{predicate_counts, Predicate, PredicateCounts};
mod dw_owned;
mod ls_fast;
mod owned;

pub(crate) use dw_owned::DwOwned;
pub(crate) use ls_fast::{upper_bound, LsFastSegment, LsFastSite, MAX_FAST};
pub(crate) use owned::{FartherOnSegment, LsOwned};

use crate::arith::{Approx, Exact, Scalar, Sign};
use crate::metric::{lift2, LinearElement, ScaledTensor, Tensor, TensorAt, TensorSource};
use forms::{dip_polys, dw_along, edge_side_along, gap_per_site, gap_shared, ls_along, Param};
use std::cmp::Ordering;

/// A number type predicates can be evaluated in, with access to cached filter values.
pub trait Lift: Scalar {
    /// The tensor as an expression in `Self` (cached for the filter, recomputed exactly).
    fn tensor(t: &TensorAt) -> ScaledTensor<Self>;
    /// `f` of [`Lift::tensor`], without copying the filter's cached value.
    fn with_tensor<R>(t: &TensorAt, f: impl FnOnce(&ScaledTensor<Self>) -> R) -> R {
        f(&Self::tensor(t))
    }
    /// `[n0, n1]` of a tensor `n0 + t n1` along a segment.
    fn along(t: &AlongTensor) -> [[Self; 3]; 2];
    /// A rational input (a parameter): exact in [`Exact`]; in [`Approx`] its nearest
    /// `f64`, which the filtered stage never evaluates (`filtered::Form::filtered`).
    fn rational(r: &rug::Rational) -> Self;
}

impl Lift for Approx {
    #[inline]
    fn tensor(t: &TensorAt) -> ScaledTensor<Self> {
        t.fast.clone()
    }
    #[inline(always)]
    fn with_tensor<R>(t: &TensorAt, f: impl FnOnce(&ScaledTensor<Self>) -> R) -> R {
        f(&t.fast)
    }
    #[inline]
    fn along(t: &AlongTensor) -> [[Self; 3]; 2] {
        t.fast
    }
    fn rational(r: &rug::Rational) -> Self {
        Approx::from_f64(r.to_f64())
    }
}

impl Lift for Exact {
    fn tensor(t: &TensorAt) -> ScaledTensor<Self> {
        t.exact()
    }
    fn along(t: &AlongTensor) -> [[Self; 3]; 2] {
        t.source.lift()
    }
    fn rational(r: &rug::Rational) -> Self {
        Exact(r.clone())
    }
}

/// The metric along a segment `[v, q]` inside one mesh element, as `n0 + t n1` over a
/// positive denominator (which does not affect signs and is dropped).
#[derive(Clone, Debug)]
pub struct AlongTensor {
    fast: [[Approx; 3]; 2],
    source: AlongSource,
}

/// Where an [`AlongTensor`] comes from.
#[derive(Clone, Debug)]
pub enum AlongSource {
    /// A constant tensor: `n1 = 0`.
    Constant(Tensor),
    /// The piecewise-linear interpolation on a triangle, evaluated at `v` and `q`
    /// (affine extension), so `n0 = N(v)`, `n1 = N(q) - N(v)`.
    Linear {
        /// The triangle.
        element: LinearElement,
        /// Segment start.
        v: [f64; 2],
        /// Segment end.
        q: [f64; 2],
    },
}

impl AlongSource {
    fn lift<T: Scalar>(&self) -> [[T; 3]; 2] {
        match self {
            AlongSource::Constant(t) => [t.lift(), [T::from_f64(0.0), T::from_f64(0.0), T::from_f64(0.0)]],
            AlongSource::Linear { element, v, q } => {
                let n0 = element.at(&lift2::<T>(*v)).n;
                let nq = element.at(&lift2::<T>(*q)).n;
                let n1 = [nq[0].sub(&n0[0]), nq[1].sub(&n0[1]), nq[2].sub(&n0[2])];
                [n0, n1]
            }
        }
    }
}

impl AlongTensor {
    /// Prepares a source (computes the filter values once).
    pub fn new(source: AlongSource) -> Self {
        AlongTensor {
            fast: source.lift(),
            source,
        }
    }

    fn is_constant(&self) -> bool {
        matches!(self.source, AlongSource::Constant(_))
    }

    /// Where it comes from.
    pub fn source(&self) -> &AlongSource {
        &self.source
    }
}

/// The sign of `g_vw(p) = d_w(p) - d_v(p)` with a tensor per site (Labelle/Shewchuk):
/// `Positive` when `v` is strictly closer, `Zero` on an exact tie, `Negative` when `w`
/// is strictly closer.
#[inline]
pub fn gap_sign(p: [f64; 2], v: [f64; 2], tv: &TensorAt, w: [f64; 2], tw: &TensorAt) -> Sign {
    sign(&Gap { p, v, tv, w, tw })
}

/// [`gap_sign`]'s form.
struct Gap<'a> {
    p: [f64; 2],
    v: [f64; 2],
    tv: &'a TensorAt,
    w: [f64; 2],
    tw: &'a TensorAt,
}

impl Form<1> for Gap<'_> {
    const PREDICATE: Predicate = Predicate::Gap;
    const STATIC: bool = true;
    #[inline(always)]
    fn eval<T: Lift>(&self) -> [T; 1] {
        T::with_tensor(self.tv, |tv| {
            T::with_tensor(self.tw, |tw| {
                [gap_per_site(&lift2(self.p), &lift2(self.v), tv, &lift2(self.w), tw)]
            })
        })
    }
    #[inline(always)]
    fn static_sign(&self) -> Option<Sign> {
        let (tv, tw) = (self.tv, self.tw);
        match (&tv.source, tv.static_magnitude, &tw.source, tw.static_magnitude) {
            (TensorSource::Plain(a), Some(ma), TensorSource::Plain(b), Some(mb)) => {
                static_filter::gap_per_site(self.p, self.v, a, ma, self.w, b, mb)
            }
            _ => None,
        }
    }
}

/// The sign of `g_vw(p)` when both distances use the tensor `t` (Du/Wang: the metric
/// at `p`). Same convention as [`gap_sign`].
#[inline]
pub fn gap_sign_shared(p: [f64; 2], v: [f64; 2], w: [f64; 2], t: &TensorAt) -> Sign {
    sign(&GapShared { p, v, w, t })
}

/// [`gap_sign_shared`]'s form.
struct GapShared<'a> {
    p: [f64; 2],
    v: [f64; 2],
    w: [f64; 2],
    t: &'a TensorAt,
}

impl Form<1> for GapShared<'_> {
    const PREDICATE: Predicate = Predicate::GapShared;
    const STATIC: bool = true;
    #[inline(always)]
    fn eval<T: Lift>(&self) -> [T; 1] {
        T::with_tensor(self.t, |t| {
            [gap_shared(&lift2(self.p), &lift2(self.v), &lift2(self.w), t)]
        })
    }
    #[inline(always)]
    fn static_sign(&self) -> Option<Sign> {
        match (&self.t.source, self.t.static_magnitude) {
            (TensorSource::Plain(a), Some(m)) => static_filter::gap_shared(self.p, self.v, self.w, a, m),
            _ => None,
        }
    }
}

/// The sign of `d_v(p) - r2`: the squared distance from site `v` to `p` under tensor
/// `t` against a squared radius `r2` (an `f64` taken exactly). `Zero` on the circle.
#[inline]
pub fn distance_sign(p: [f64; 2], v: [f64; 2], t: &TensorAt, r2: f64) -> Sign {
    sign(&AgainstRadius::<true> { p, v, t, r: r2 })
}

/// [`distance_sign`]'s (`SQUARED`: `r` is the squared radius) and [`radius_sign`]'s form:
/// `d_v(p) - r` or `d_v(p) - r^2`, the square formed exactly. The two are counted apart.
struct AgainstRadius<'a, const SQUARED: bool> {
    p: [f64; 2],
    v: [f64; 2],
    t: &'a TensorAt,
    r: f64,
}

impl<const SQUARED: bool> Form<1> for AgainstRadius<'_, SQUARED> {
    const PREDICATE: Predicate = if SQUARED {
        Predicate::Distance
    } else {
        Predicate::Radius
    };
    #[inline(always)]
    fn eval<T: Lift>(&self) -> [T; 1] {
        T::with_tensor(self.t, |s| {
            let [dx, dy] = forms::diff(&lift2(self.p), &lift2(self.v));
            let r = T::from_f64(self.r);
            let r2 = if SQUARED { r } else { r.square() };
            [forms::quad(&s.n, &dx, &dy).sub(&forms::times_den(r2, &s.den))]
        })
    }
}

/// The sign of `d_v(p) - r^2` for a radius `r` (the square is formed exactly, inside
/// the polynomial): compares the distance `D = sqrt(d)` with `r` without rounding.
#[inline]
pub fn radius_sign(p: [f64; 2], v: [f64; 2], t: &TensorAt, r: f64) -> Sign {
    sign(&AgainstRadius::<false> { p, v, t, r })
}

/// Whether `g_vw` stays nonnegative along a closed parameter interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Along {
    /// `g_vw(p(t)) >= 0` on the whole interval (ties count as staying: regions are closed).
    Stays,
    /// `g_vw(p(t)) < 0` somewhere on the interval, at the place named.
    Dips(DipAt),
}

/// Where a dip below zero was proven.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DipAt {
    /// At the interval's lower end.
    Lower,
    /// At the interval's upper end.
    Upper,
    /// At the vertex `-b / (2a)` of the parabola, strictly inside the interval.
    Vertex,
}

/// Symbolic endpoint of a parameter interval along `[v, q]`: decided by what defines
/// it, never by a rounded value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamSource {
    /// `t = 0` (the site).
    Zero,
    /// `t = 1` (the sample).
    One,
    /// Where the segment crosses the line `x -> y`; `rising` records the proven sign of
    /// the orientation's slope (positive: the segment enters the left side).
    Crossing {
        /// Line start.
        x: [f64; 2],
        /// Line end.
        y: [f64; 2],
        /// Slope sign.
        rising: bool,
    },
}

impl ParamSource {
    /// `num / den` with `den > 0`.
    pub fn eval<T: Scalar>(&self, v: &[T; 2], q: &[T; 2]) -> Param<T> {
        match self {
            ParamSource::Zero => Param {
                num: T::from_f64(0.0),
                den: T::from_f64(1.0),
            },
            ParamSource::One => Param {
                num: T::from_f64(1.0),
                den: T::from_f64(1.0),
            },
            ParamSource::Crossing { x, y, rising } => {
                let [ov, slope] = edge_side_along(&lift2(*x), &lift2(*y), v, q);
                // o(t) = ov + t slope = 0 at t = -ov / slope
                if *rising {
                    Param {
                        num: ov.neg(),
                        den: slope,
                    }
                } else {
                    Param {
                        num: ov,
                        den: slope.neg(),
                    }
                }
            }
        }
    }
}

/// Compares two parameters along `[v, q]` exactly.
pub fn compare_params(v: [f64; 2], q: [f64; 2], s: &ParamSource, r: &ParamSource) -> Ordering {
    sign(&CompareParams { v, q, s, r }).as_ordering()
}

/// [`compare_params`]'s form.
struct CompareParams<'a> {
    v: [f64; 2],
    q: [f64; 2],
    s: &'a ParamSource,
    r: &'a ParamSource,
}

impl Form<1> for CompareParams<'_> {
    const PREDICATE: Predicate = Predicate::CompareParams;
    fn eval<T: Lift>(&self) -> [T; 1] {
        let (v, q) = (lift2::<T>(self.v), lift2::<T>(self.q));
        let a = self.s.eval(&v, &q);
        let b = self.r.eval(&v, &q);
        [a.num.mul(&b.den).sub(&b.num.mul(&a.den))]
    }
}

/// The part of `[v, q]` inside a closed triangle, as a parameter interval of positive
/// length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clip {
    /// Lower end.
    pub lo: ParamSource,
    /// Upper end.
    pub hi: ParamSource,
    /// The piece runs along one of the triangle's edges (the segment is collinear with it).
    pub on_edge: bool,
}

/// Clips `[v, q]` (`v != q`) against the closed counter-clockwise triangle `corners`.
/// `None` when the intersection is empty or a single point.
pub fn clip_to_triangle(v: [f64; 2], q: [f64; 2], corners: &[[f64; 2]; 3]) -> Option<Clip> {
    let mut lo = ParamSource::Zero;
    let mut hi = ParamSource::One;
    let mut on_edge = false;
    for k in 0..3 {
        let (x, y) = (corners[k], corners[(k + 1) % 3]);
        let [ov, slope] = signs(&EdgeAlong { x, y, v, q });
        match slope {
            Sign::Zero => match ov {
                Sign::Negative => return None,
                Sign::Zero => on_edge = true,
                Sign::Positive => {}
            },
            Sign::Positive => {
                let c = ParamSource::Crossing { x, y, rising: true };
                if compare_params(v, q, &c, &lo) == Ordering::Greater {
                    lo = c;
                }
            }
            Sign::Negative => {
                let c = ParamSource::Crossing { x, y, rising: false };
                if compare_params(v, q, &c, &hi) == Ordering::Less {
                    hi = c;
                }
            }
        }
    }
    (compare_params(v, q, &lo, &hi) == Ordering::Less).then_some(Clip { lo, hi, on_edge })
}

/// [`clip_to_triangle`]'s form: the side of the line `x -> y` at `v` and its slope
/// along `[v, q]`.
struct EdgeAlong {
    x: [f64; 2],
    y: [f64; 2],
    v: [f64; 2],
    q: [f64; 2],
}

impl Form<2> for EdgeAlong {
    const PREDICATE: Predicate = Predicate::ClipEdge;
    fn eval<T: Lift>(&self) -> [T; 2] {
        edge_side_along(&lift2(self.x), &lift2(self.y), &lift2(self.v), &lift2(self.q))
    }
}

fn classify(s: [Sign; 6]) -> Along {
    if s[0] == Sign::Negative {
        Along::Dips(DipAt::Lower)
    } else if s[1] == Sign::Negative {
        Along::Dips(DipAt::Upper)
    } else if s[2..].iter().all(|&x| x == Sign::Positive) {
        Along::Dips(DipAt::Vertex)
    } else {
        Along::Stays
    }
}

/// Both tensors are the same plain input tensor (then `a = 0` identically).
pub(crate) fn same_plain(tv: &TensorAt, tw: &TensorAt) -> bool {
    matches!((&tv.source, &tw.source), (TensorSource::Plain(a), TensorSource::Plain(b)) if a == b)
}

/// Labelle/Shewchuk: does `g_vw` stay nonnegative on the whole segment `[v, q]`?
///
/// Assumes nothing about `q`; the walk calls it for owners `v` of `q`. Ties are
/// `Stays`. A `Dips` result is a proof that some point of the closed segment is strictly
/// closer to `w` than to `v`.
pub fn ls_segment(v: [f64; 2], q: [f64; 2], tv: &TensorAt, w: [f64; 2], tw: &TensorAt) -> Along {
    classify(signs(&LsSegment { v, q, tv, w, tw }))
}

/// [`ls_segment`]'s form: [`dip_polys`] of the gap along the whole segment.
struct LsSegment<'a> {
    v: [f64; 2],
    q: [f64; 2],
    tv: &'a TensorAt,
    w: [f64; 2],
    tw: &'a TensorAt,
}

impl Form<6> for LsSegment<'_> {
    const PREDICATE: Predicate = Predicate::LsSegment;
    fn eval<T: Lift>(&self) -> [T; 6] {
        let (lv, lq) = (lift2(self.v), lift2(self.q));
        let same = same_plain(self.tv, self.tw);
        let h = ls_along(&lv, &lq, &T::tensor(self.tv), &lift2(self.w), &T::tensor(self.tw), same);
        let lo = ParamSource::Zero.eval(&lv, &lq);
        let hi = ParamSource::One.eval(&lv, &lq);
        dip_polys(&h, &lo, &hi)
    }
}

/// A parameter value on a segment: an `f64`, or an exact rational (for witnesses whose
/// violating interval holds no `f64`).
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// An `f64` parameter (exactly that dyadic rational).
    Float(f64),
    /// An exact rational parameter.
    Rational(rug::Rational),
}

impl ParamValue {
    /// Whether it is an `f64` (which the filter can take as an input).
    pub fn is_float(&self) -> bool {
        matches!(self, ParamValue::Float(_))
    }

    /// Whether the parameter lies in the closed interval `[0, 1]` (exact; NaN does not).
    pub fn is_in_unit_interval(&self) -> bool {
        match self {
            ParamValue::Float(x) => (0.0..=1.0).contains(x),
            ParamValue::Rational(r) => *r >= 0 && *r <= 1,
        }
    }
}

/// The sign of the Labelle/Shewchuk `g_vw(v + t (q - v))` at a parameter.
pub fn ls_sign_at(v: [f64; 2], q: [f64; 2], tv: &TensorAt, w: [f64; 2], tw: &TensorAt, t: &ParamValue) -> Sign {
    sign(&LsSignAt { v, q, tv, w, tw, t })
}

/// [`ls_sign_at`]'s form.
struct LsSignAt<'a> {
    v: [f64; 2],
    q: [f64; 2],
    tv: &'a TensorAt,
    w: [f64; 2],
    tw: &'a TensorAt,
    t: &'a ParamValue,
}

impl Form<1> for LsSignAt<'_> {
    const PREDICATE: Predicate = Predicate::LsSignAt;
    fn eval<T: Lift>(&self) -> [T; 1] {
        let h = ls_along(
            &lift2(self.v),
            &lift2(self.q),
            &T::tensor(self.tv),
            &lift2(self.w),
            &T::tensor(self.tw),
            same_plain(self.tv, self.tw),
        );
        [h.at_value(&param(self.t))]
    }
    fn filtered(&self) -> bool {
        self.t.is_float()
    }
}

/// Du/Wang on one element: does `g_vw` stay nonnegative on the piece `[lo, hi]` of
/// `[v, q]`, where the metric along the piece is `tensor`?
pub fn dw_piece(
    v: [f64; 2],
    q: [f64; 2],
    w: [f64; 2],
    tensor: &AlongTensor,
    lo: &ParamSource,
    hi: &ParamSource,
) -> Along {
    classify(signs(&DwPiece {
        v,
        q,
        w,
        tensor,
        lo,
        hi,
    }))
}

/// [`dw_piece`]'s form: [`dip_polys`] of the gap along the piece.
struct DwPiece<'a> {
    v: [f64; 2],
    q: [f64; 2],
    w: [f64; 2],
    tensor: &'a AlongTensor,
    lo: &'a ParamSource,
    hi: &'a ParamSource,
}

impl Form<6> for DwPiece<'_> {
    const PREDICATE: Predicate = Predicate::DwPiece;
    fn eval<T: Lift>(&self) -> [T; 6] {
        let (lv, lq) = (lift2(self.v), lift2(self.q));
        let [n0, n1] = T::along(self.tensor);
        let h = dw_along(
            &lv,
            &lq,
            &lift2(self.w),
            &n0,
            (!self.tensor.is_constant()).then_some(&n1),
        );
        dip_polys(&h, &self.lo.eval(&lv, &lq), &self.hi.eval(&lv, &lq))
    }
}

/// The sign of the Du/Wang `g_vw(v + t (q - v))` on an element, at a parameter.
pub fn dw_sign_at(v: [f64; 2], q: [f64; 2], w: [f64; 2], tensor: &AlongTensor, t: &ParamValue) -> Sign {
    sign(&DwSignAt { v, q, w, tensor, t })
}

/// [`dw_sign_at`]'s form.
struct DwSignAt<'a> {
    v: [f64; 2],
    q: [f64; 2],
    w: [f64; 2],
    tensor: &'a AlongTensor,
    t: &'a ParamValue,
}

impl Form<1> for DwSignAt<'_> {
    const PREDICATE: Predicate = Predicate::DwSignAt;
    fn eval<T: Lift>(&self) -> [T; 1] {
        let [n0, n1] = T::along(self.tensor);
        let h = dw_along(
            &lift2(self.v),
            &lift2(self.q),
            &lift2(self.w),
            &n0,
            (!self.tensor.is_constant()).then_some(&n1),
        );
        [h.at_value(&param(self.t))]
    }
    fn filtered(&self) -> bool {
        self.t.is_float()
    }
}

/// Compares a symbolic parameter with a parameter value exactly.
pub fn compare_param_value(v: [f64; 2], q: [f64; 2], s: &ParamSource, t: &ParamValue) -> Ordering {
    sign(&CompareParamValue { v, q, s, t }).as_ordering()
}

/// [`compare_param_value`]'s form.
struct CompareParamValue<'a> {
    v: [f64; 2],
    q: [f64; 2],
    s: &'a ParamSource,
    t: &'a ParamValue,
}

impl Form<1> for CompareParamValue<'_> {
    const PREDICATE: Predicate = Predicate::CompareParamValue;
    fn eval<T: Lift>(&self) -> [T; 1] {
        let a = self.s.eval(&lift2::<T>(self.v), &lift2(self.q));
        [a.num.sub(&param::<T>(self.t).mul(&a.den))]
    }
    fn filtered(&self) -> bool {
        self.t.is_float()
    }
}

/// Whether `v + t (q - v)` lies in the closed triangle `corners`.
pub fn point_on_segment_in_triangle(v: [f64; 2], q: [f64; 2], t: &ParamValue, corners: &[[f64; 2]; 3]) -> bool {
    (0..3).all(|k| {
        let (x, y) = (corners[k], corners[(k + 1) % 3]);
        sign(&PointInTriangle { x, y, v, q, t }).is_nonnegative()
    })
}

/// [`point_on_segment_in_triangle`]'s form: the side of the line `x -> y` at the point.
struct PointInTriangle<'a> {
    x: [f64; 2],
    y: [f64; 2],
    v: [f64; 2],
    q: [f64; 2],
    t: &'a ParamValue,
}

impl Form<1> for PointInTriangle<'_> {
    const PREDICATE: Predicate = Predicate::PointInTriangle;
    fn eval<T: Lift>(&self) -> [T; 1] {
        let [ov, slope] = edge_side_along(&lift2::<T>(self.x), &lift2(self.y), &lift2(self.v), &lift2(self.q));
        [ov.add(&slope.mul(&param(self.t)))]
    }
    fn filtered(&self) -> bool {
        self.t.is_float()
    }
}

/// Along the mesh edge `x -> y` (`e(s) = x + s (y - x)`, `s` in `[0, 1]`), with constant
/// tensors `far` and `near` on its two sides: is `g_vw >= 0` under `near` wherever
/// `g_vw >= 0` under `far`? Exact. On a constant-tensor element
/// `g_vw(e(s)) = f^T Q (2x - v - w) + 2 s f^T Q (y - x)`, `f = v - w`, is affine in `s`,
/// so the set where it is nonnegative under `far` is an interval `I`, and the implication
/// fails iff `g_vw < 0` under `near` at an end of `I`.
pub fn edge_implication(x: [f64; 2], y: [f64; 2], v: [f64; 2], w: [f64; 2], far: &Tensor, near: &Tensor) -> bool {
    /// `[alpha_far, alpha_far + beta_far, alpha_near, alpha_near + beta_near,
    ///   alpha_near beta_far - beta_near alpha_far, beta_far]`.
    fn polys<T: Scalar>(x: [f64; 2], y: [f64; 2], v: [f64; 2], w: [f64; 2], far: &Tensor, near: &Tensor) -> [T; 6] {
        let (lx, ly, lv, lw) = (lift2::<T>(x), lift2::<T>(y), lift2::<T>(v), lift2::<T>(w));
        let f = forms::diff(&lv, &lw);
        let [mx, my] = {
            let a = forms::diff(&lx, &lv);
            let b = forms::diff(&lx, &lw);
            [a[0].add(&b[0]), a[1].add(&b[1])]
        };
        let [ex, ey] = forms::diff(&ly, &lx);
        let ab = |q: &Tensor| {
            let n = q.lift::<T>();
            let alpha = forms::bilinear(&n, &f[0], &f[1], &mx, &my);
            let beta = forms::bilinear(&n, &f[0], &f[1], &ex, &ey).double();
            (alpha, beta)
        };
        let (af, bf) = ab(far);
        let (an, bn) = ab(near);
        [
            af.clone(),
            af.add(&bf),
            an.clone(),
            an.add(&bn),
            an.mul(&bf).sub(&bn.mul(&af)),
            bf,
        ]
    }
    /// The form of the six polynomials.
    struct Polys<'a>([[f64; 2]; 4], &'a Tensor, &'a Tensor);
    impl Form<6> for Polys<'_> {
        const PREDICATE: Predicate = Predicate::EdgeImplication;
        fn eval<T: Lift>(&self) -> [T; 6] {
            let [x, y, v, w] = self.0;
            polys(x, y, v, w, self.1, self.2)
        }
    }
    let [f0, f1, n0, n1, cross, bf] = signs(&Polys([x, y, v, w], far, near));
    // the sign of g_near at the root of g_far is sign(cross) * sign(beta_far)
    let near_at_root_negative = cross.times(bf) == Sign::Negative;
    let (far0, far1) = (f0.is_nonnegative(), f1.is_nonnegative());
    let (bad0, bad1) = (n0 == Sign::Negative, n1 == Sign::Negative);
    match (far0, far1) {
        (true, true) => !(bad0 || bad1),
        (false, false) => true,
        (true, false) => !(bad0 || near_at_root_negative),
        (false, true) => !(near_at_root_negative || bad1),
    }
}

/// The orientation of `(a, b, p)`: `Positive` when `p` lies strictly left of the directed
/// line from `a` to `b` (counter-clockwise turn), `Negative` strictly right, `Zero` on
/// the line (exactly). Exact for every finite input, including magnitudes outside the
/// range of mesh point location. The mesh validates its triangles with this same
/// function (it lives in `metric`, below this layer; see `ARCHITECTURE.md`).
#[inline]
pub fn orientation(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> Sign {
    crate::metric::orientation(a, b, p)
}

/// Where a point lies relative to a directed line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Strictly to the left (a counter-clockwise turn from the line's direction).
    Left,
    /// Exactly on the line.
    On,
    /// Strictly to the right.
    Right,
}

impl Side {
    /// `true` for [`Side::Left`] and [`Side::On`]: in the closed left half-plane.
    pub fn is_left_or_on(self) -> bool {
        self != Side::Right
    }
}

/// Which side of the directed line from `a` to `b` (`a != b`) the point `p` lies on,
/// decided exactly ([`orientation`] as a named answer). A point on the line, between
/// `a` and `b` or not, is [`Side::On`].
#[inline]
pub fn side_of_line(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> Side {
    match orientation(a, b, p) {
        Sign::Positive => Side::Left,
        Sign::Zero => Side::On,
        Sign::Negative => Side::Right,
    }
}

/// Whether the closed boxes `[a_lo, a_hi]` and `[b_lo, b_hi]` share a point (touching
/// counts). Exact: it compares input coordinates only.
#[inline]
pub fn boxes_meet(a_lo: [f64; 2], a_hi: [f64; 2], b_lo: [f64; 2], b_hi: [f64; 2]) -> bool {
    (0..2).all(|k| a_lo[k] <= b_hi[k] && b_lo[k] <= a_hi[k])
}

/// Whether the closed counter-clockwise triangle `corners` and the closed box
/// `[lo, hi]` share a point, decided exactly. Two compact convex polygons are disjoint
/// iff a line parallel to an edge of one of them separates them strictly: for the box
/// that is a coordinate comparison, for a triangle edge it means that every box corner
/// lies strictly on the outer side of the edge's line.
pub fn triangle_meets_box(corners: &[[f64; 2]; 3], lo: [f64; 2], hi: [f64; 2]) -> bool {
    let tmin = [0, 1].map(|k| corners[0][k].min(corners[1][k]).min(corners[2][k]));
    let tmax = [0, 1].map(|k| corners[0][k].max(corners[1][k]).max(corners[2][k]));
    if !boxes_meet(tmin, tmax, lo, hi) {
        return false;
    }
    // every box corner is strictly right of the edge's line iff the one farthest to its
    // left is: `orient(a, b, p) = (b - a)_x (p - a)_y - (b - a)_y (p - a)_x` is affine in
    // `p`, so over the box it is largest at the corner picked by the signs of `(b - a)`,
    // which plain comparisons of the corners give exactly
    (0..3).all(|k| {
        let (a, b) = (corners[k], corners[(k + 1) % 3]);
        let leftmost = [
            if b[1] > a[1] { lo[0] } else { hi[0] },
            if b[0] > a[0] { hi[1] } else { lo[1] },
        ];
        side_of_line(a, b, leftmost) != Side::Right
    })
}

/// An entrywise box of symmetric tensors, `|Q - mid| <= rad` in each of `a, b, c`.
#[derive(Clone, Copy, Debug)]
pub struct TensorBox {
    mid: [f64; 3],
    rad: [f64; 3],
}

impl TensorBox {
    /// The box enclosing an interval tensor; `None` when an end is infinite.
    pub fn new(entries: &[crate::arith::Interval; 3]) -> Option<TensorBox> {
        use crate::arith::Interval;
        let mid = entries.map(|e| e.mid());
        // the radius rounded up: the larger distance from the midpoint to an end
        let rad = [0, 1, 2].map(|k| {
            let (m, e) = (Interval::from_f64(mid[k]), entries[k]);
            let up = Interval::from_f64(e.hi()).sub(&m).hi();
            let down = m.sub(&Interval::from_f64(e.lo())).hi();
            up.max(down).max(0.0)
        });
        (mid.iter().chain(&rad).all(|x| x.is_finite())).then_some(TensorBox { mid, rad })
    }
}

/// A one-sided filter for the Du/Wang segment walk: `true` only when it is proven that
/// `w` is strictly farther than `v` at every point of `[v, q]` under every metric whose
/// tensors on the segment lie in `tensors` (`false` means "not proven", not the
/// opposite). With `f = v - w`, `e = q - v` and one tensor `Q = Q(p)` for both sites at
/// `p = v + t e`, the `t^2` terms cancel: `g_vw(p) = f^T Q f + t · 2 e^T Q f`, affine in
/// `t` for a fixed `Q`, so `g_vw > 0` on the segment if `f^T Q f > 0` and
/// `f^T Q (f + 2 e) > 0` for every `Q` of the box. Each is at least its value at `mid`
/// minus `sum_k rad_k |coefficient_k|`, with the coefficients bounded through `|f_k|`
/// and `|e_k|` (their signs are exact: a rounded difference of `f64`s has the sign of the
/// exact one). Both lower bounds are evaluated with the rigorous `f64` filter
/// ([`Approx`]); an uncertain sign proves nothing.
pub fn proven_farther_on_segment(tensors: &TensorBox, v: [f64; 2], q: [f64; 2], w: [f64; 2]) -> bool {
    FartherOnSegment::new(tensors, v, q).proven(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One orientation per edge decides what testing all four box corners decides, on
    /// random triangles and boxes with few distinct coordinates (so that corners on an
    /// edge's line, and boxes of zero width, are common) and with arbitrary ones.
    #[test]
    fn triangle_meets_box_equals_the_test_of_every_box_corner() {
        let every_corner = |t: &[[f64; 2]; 3], lo: [f64; 2], hi: [f64; 2]| {
            let tmin = [0, 1].map(|k| t[0][k].min(t[1][k]).min(t[2][k]));
            let tmax = [0, 1].map(|k| t[0][k].max(t[1][k]).max(t[2][k]));
            let box_corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
            boxes_meet(tmin, tmax, lo, hi)
                && (0..3).all(|k| {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    !box_corners.iter().all(|&p| side_of_line(a, b, p) == Side::Right)
                })
        };
        let mut state = 11u64;
        let (mut met, mut missed) = (0, 0);
        for round in 0..20_000 {
            let mut next = || {
                let r = crate::test_support::lcg_next(&mut state);
                if round % 2 == 0 {
                    ((r >> 60) as f64) * 0.25
                } else {
                    (r >> 11) as f64 / (1u64 << 53) as f64 * 4.0
                }
            };
            let mut t = [[next(), next()], [next(), next()], [next(), next()]];
            if orientation(t[0], t[1], t[2]) == Sign::Negative {
                t.swap(1, 2);
            }
            let (x, y) = ([next(), next()], [next(), next()]);
            let (lo, hi) = ([x[0].min(x[1]), y[0].min(y[1])], [x[0].max(x[1]), y[0].max(y[1])]);
            let meets = triangle_meets_box(&t, lo, hi);
            assert_eq!(meets, every_corner(&t, lo, hi), "{t:?} [{lo:?}, {hi:?}]");
            if meets {
                met += 1;
            } else {
                missed += 1;
            }
        }
        assert!(met > 2_000 && missed > 2_000, "{met} {missed}");
    }

    #[test]
    fn side_of_line_names_the_three_cases_exactly() {
        let (a, b) = ([0.0, 0.0], [1.0, 1.0]);
        assert_eq!(side_of_line(a, b, [0.0, 1.0]), Side::Left);
        assert_eq!(side_of_line(a, b, [1.0, 0.0]), Side::Right);
        assert_eq!(side_of_line(a, b, [3.0, 3.0]), Side::On);
        // 1 ulp off the line, and magnitudes far outside the mesh range
        assert_eq!(side_of_line(a, b, [0.5, 0.5f64.next_up()]), Side::Left);
        assert_eq!(side_of_line([0.0, 0.0], [1e-300, 1e-300], [1e-300, 2e-300]), Side::Left);
        assert_eq!(side_of_line([1e300, 0.0], [0.0, 1e300], [5e299, 5e299]), Side::On);
        assert!(Side::On.is_left_or_on() && Side::Left.is_left_or_on() && !Side::Right.is_left_or_on());
    }

    #[test]
    fn side_of_line_agrees_with_robust_in_the_mesh_range() {
        let mut state = 7u64;
        // few distinct values, so collinear triples are common
        let mut next = move || ((crate::test_support::lcg_next(&mut state) >> 59) as f64) * 0.125 - 1.0;
        for _ in 0..2000 {
            let [a, b, p] = [[next(), next()], [next(), next()], [next(), next()]];
            let c = |q: [f64; 2]| robust::Coord { x: q[0], y: q[1] };
            let o = robust::orient2d(c(a), c(b), c(p));
            let expected = if o > 0.0 {
                Side::Left
            } else if o < 0.0 {
                Side::Right
            } else {
                Side::On
            };
            assert_eq!(side_of_line(a, b, p), expected, "{a:?} {b:?} {p:?}");
        }
    }

    #[test]
    fn closed_boxes_meet_when_they_touch() {
        assert!(boxes_meet([0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [2.0, 2.0]));
        assert!(!boxes_meet([0.0, 0.0], [1.0, 1.0], [1.0f64.next_up(), 0.0], [2.0, 2.0]));
        assert!(boxes_meet([0.0, 0.0], [3.0, 3.0], [1.0, 1.0], [2.0, 2.0]));
    }
}
