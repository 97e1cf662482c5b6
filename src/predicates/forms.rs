//! The polynomials, each written once over [`Scalar`].
//!
//! Notation: `g_vw(p) = d_w(p) - d_v(p)`, nonnegative where `v`
//! is at least as close as `w`. Along the segment `p(t) = v + t e`, `e = q - v`, with
//! `f = v - w`, every `g_vw` is a quadratic `h(t) = a t^2 + b t + c` (on each mesh
//! element for Du/Wang). Denominators (barycentric `2 area`, crossing parameters) are
//! multiplied out; their signs are positive by construction.

use crate::arith::Scalar;
use crate::metric::{orient, ScaledTensor};

/// `n0 x^2 + 2 n1 x y + n2 y^2`.
#[inline(always)]
pub fn quad<T: Scalar>(n: &[T; 3], x: &T, y: &T) -> T {
    n[0].mul(&x.square())
        .add(&n[1].mul(&x.mul(y)).double())
        .add(&n[2].mul(&y.square()))
}

/// `n0 x1 x2 + n1 (x1 y2 + y1 x2) + n2 y1 y2`, the symmetric bilinear form.
#[inline(always)]
pub fn bilinear<T: Scalar>(n: &[T; 3], x1: &T, y1: &T, x2: &T, y2: &T) -> T {
    n[0].mul(&x1.mul(x2))
        .add(&n[1].mul(&x1.mul(y2).add(&y1.mul(x2))))
        .add(&n[2].mul(&y1.mul(y2)))
}

/// `x * den` (or `x` when the denominator is 1).
#[inline(always)]
pub fn times_den<T: Scalar>(x: T, den: &Option<T>) -> T {
    match den {
        None => x,
        Some(d) => x.mul(d),
    }
}

/// `a - b` componentwise.
#[inline(always)]
pub fn diff<T: Scalar>(a: &[T; 2], b: &[T; 2]) -> [T; 2] {
    [a[0].sub(&b[0]), a[1].sub(&b[1])]
}

/// `g_vw(p)` with a tensor per site (Labelle/Shewchuk), scaled by `den_v den_w > 0`:
/// `den_v (p-w)^T N_w (p-w) - den_w (p-v)^T N_v (p-v)`.
#[inline(always)]
pub fn gap_per_site<T: Scalar>(p: &[T; 2], v: &[T; 2], tv: &ScaledTensor<T>, w: &[T; 2], tw: &ScaledTensor<T>) -> T {
    let [vx, vy] = diff(p, v);
    let [wx, wy] = diff(p, w);
    let dw = times_den(quad(&tw.n, &wx, &wy), &tv.den);
    let dv = times_den(quad(&tv.n, &vx, &vy), &tw.den);
    dw.sub(&dv)
}

/// `g_vw(p)` with one tensor for both sites (Du/Wang, the metric at `p`), scaled by its
/// positive denominator: `(p-w)^T N (p-w) - (p-v)^T N (p-v)`.
#[inline(always)]
pub fn gap_shared<T: Scalar>(p: &[T; 2], v: &[T; 2], w: &[T; 2], t: &ScaledTensor<T>) -> T {
    let [vx, vy] = diff(p, v);
    let [wx, wy] = diff(p, w);
    quad(&t.n, &wx, &wy).sub(&quad(&t.n, &vx, &vy))
}

/// A quadratic `a t^2 + b t + c` in the segment parameter.
#[derive(Clone, Debug)]
pub struct Quadratic<T> {
    /// `t^2` coefficient.
    pub a: T,
    /// `t` coefficient.
    pub b: T,
    /// Constant term.
    pub c: T,
}

/// A segment parameter `num / den` with `den > 0`.
#[derive(Clone, Debug)]
pub struct Param<T> {
    /// Numerator.
    pub num: T,
    /// Positive denominator.
    pub den: T,
}

impl<T: Scalar> Quadratic<T> {
    /// `den^2 h(num / den)`: same sign as `h` at the parameter.
    pub fn at(&self, t: &Param<T>) -> T {
        self.a
            .mul(&t.num.square())
            .add(&self.b.mul(&t.num).mul(&t.den))
            .add(&self.c.mul(&t.den.square()))
    }

    /// `h(t)` at a plain parameter value.
    pub fn at_value(&self, t: &T) -> T {
        self.a.mul(t).add(&self.b).mul(t).add(&self.c)
    }

    /// `b^2 - 4 a c`.
    pub fn discriminant(&self) -> T {
        self.b.square().sub(&self.a.mul(&self.c).double().double())
    }

    /// Positive iff the vertex `-b / (2a)` lies after `t`, when `a > 0`:
    /// `-b den - 2 a num`.
    pub fn vertex_after(&self, t: &Param<T>) -> T {
        self.b.mul(&t.den).neg().sub(&self.a.mul(&t.num).double())
    }
}

/// The Labelle/Shewchuk `h(t)` for competitor `w` along `[v, q]`, scaled by
/// `den_v den_w`: `a = den_v e^T N_w e - den_w e^T N_v e`, `b = 2 den_v f^T N_w e`,
/// `c = den_v f^T N_w f`.
///
/// `same` declares that both tensors are the same input tensor, so that `a` is
/// identically zero; it is then built as an exact zero instead of a difference the
/// filter could not prove to vanish.
pub fn ls_along<T: Scalar>(
    v: &[T; 2],
    q: &[T; 2],
    tv: &ScaledTensor<T>,
    w: &[T; 2],
    tw: &ScaledTensor<T>,
    same: bool,
) -> Quadratic<T> {
    let [ex, ey] = diff(q, v);
    let [fx, fy] = diff(v, w);
    let a = if same {
        T::from_f64(0.0)
    } else {
        times_den(quad(&tw.n, &ex, &ey), &tv.den).sub(&times_den(quad(&tv.n, &ex, &ey), &tw.den))
    };
    let b = times_den(bilinear(&tw.n, &fx, &fy, &ex, &ey), &tv.den).double();
    let c = times_den(quad(&tw.n, &fx, &fy), &tv.den);
    Quadratic { a, b, c }
}

/// The Du/Wang `h(t)` for competitor `w` along `[v, q]` on one element whose tensor
/// along the segment is `n0 + t n1` (over a positive denominator):
/// `h(t) = f^T (n0 + t n1) (f + 2 t e)`.
/// For a constant tensor pass `n1 = None`.
pub fn dw_along<T: Scalar>(v: &[T; 2], q: &[T; 2], w: &[T; 2], n0: &[T; 3], n1: Option<&[T; 3]>) -> Quadratic<T> {
    let [ex, ey] = diff(q, v);
    let [fx, fy] = diff(v, w);
    let c = quad(n0, &fx, &fy);
    let b0 = bilinear(n0, &fx, &fy, &ex, &ey).double();
    match n1 {
        None => Quadratic {
            a: T::from_f64(0.0),
            b: b0,
            c,
        },
        Some(n1) => Quadratic {
            a: bilinear(n1, &fx, &fy, &ex, &ey).double(),
            b: b0.add(&quad(n1, &fx, &fy)),
            c,
        },
    }
}

/// The orientation of `p(t)` against the directed line `x -> y` is
/// `o(t) = o_v + t (o_q - o_v)`; returns `[o_v, o_q - o_v]`.
pub fn edge_side_along<T: Scalar>(x: &[T; 2], y: &[T; 2], v: &[T; 2], q: &[T; 2]) -> [T; 2] {
    let ov = orient(x, y, v);
    let oq = orient(x, y, q);
    let slope = oq.sub(&ov);
    [ov, slope]
}

/// The six polynomials whose signs decide whether `h` dips below zero on `[lo, hi]`:
/// `h(lo)`, `h(hi)`, `a`, vertex after `lo`, vertex before `hi`, discriminant.
pub fn dip_polys<T: Scalar>(h: &Quadratic<T>, lo: &Param<T>, hi: &Param<T>) -> [T; 6] {
    [
        h.at(lo),
        h.at(hi),
        h.a.clone(),
        h.vertex_after(lo),
        h.vertex_after(hi).neg(),
        h.discriminant(),
    ]
}
