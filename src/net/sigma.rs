//! The maximum variation `sigma` of a metric (paper, Definition 2): the smallest
//! constant with
//!
//! ```text
//! rho(M_b M_a^-1 - I) <= sigma ||M_a (a - b)||   for all a, b in the domain,
//! ```
//!
//! `M` the symmetric positive definite square root of `Q` (Lemma 1) and `rho` the
//! spectral norm.
//!
//! - [`sigma_lower`]: a sampled lower **estimate** (the largest ratio over sampled
//!   pairs, in plain `f64`).
//! - [`sigma_upper_piecewise_linear`]: a rigorous upper bound, one number per mesh
//!   element, linear time. [`sigma_upper`] dispatches on the field kind.
//!
//! The proof of the upper bound is on [`sigma_upper_piecewise_linear`].

use super::sqrt_up;
use crate::arith::{round_up, Exact, Scalar};
use crate::metric::{triangle_lambda_lo, Location, Mesh, MetricField, PiecewiseConstant, PiecewiseLinear};
use crate::Domain;
use rug::Rational;

/// How [`sigma_lower`] samples pairs `(a, b)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SigmaSamples {
    /// Pairs drawn uniformly from the domain.
    pub pairs: usize,
    /// Points drawn in each mesh element (those inside the domain), each paired with
    /// points at 3 distances (the element's diameter times 1, 0.1 and 0.001) in 4
    /// random directions: the close pairs approach the local derivative ratio.
    pub per_element: usize,
    /// Seed of the generator (SplitMix64).
    pub seed: u64,
}

impl Default for SigmaSamples {
    /// 4096 pairs, 4 points per element, seed 1.
    fn default() -> Self {
        SigmaSamples {
            pairs: 4096,
            per_element: 4,
            seed: 1,
        }
    }
}

/// A sampled lower **estimate** of sigma over the domain.
///
/// - Uniform field: `Some(0.0)` (exact: `M_b M_a^-1 = I`).
/// - Per-site field: `None`; it is not a field over the domain, and sigma is not
///   defined.
/// - Piecewise-constant field: `Some(f64::INFINITY)` when two sampled points of the
///   domain lie strictly inside triangles with different tensors. That is a proof:
///   along the segment between them (inside the convex domain) `M` must jump, and
///   pairs straddling the jump have a fixed numerator and a vanishing denominator.
///   Otherwise `Some(0.0)`, which is only what the samples saw.
/// - Piecewise-linear field: `Some(max ratio)` over the sampled pairs, each ratio
///   computed in plain `f64` (closed-form square roots), so it is an estimate, not a
///   rigorous bound.
///
/// ```
/// use orphanfree::net::{sigma_lower, SigmaSamples};
/// use orphanfree::{Domain, MetricField, Tensor};
/// let uniform = MetricField::Uniform(Tensor::new(3.0, 1.0, 2.0)?);
/// assert_eq!(sigma_lower(&uniform, &Domain::unit(), &SigmaSamples::default()), Some(0.0));
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn sigma_lower(metric: &MetricField, domain: &Domain, samples: &SigmaSamples) -> Option<f64> {
    match metric {
        MetricField::Uniform(_) => Some(0.0),
        MetricField::PerSite(_) => None,
        MetricField::PiecewiseConstant(f) => Some(if pc_jump_seen(f, domain, samples) {
            f64::INFINITY
        } else {
            0.0
        }),
        MetricField::PiecewiseLinear(_) => Some(pl_sampled(metric, domain, samples)),
    }
}

/// A rigorous upper bound of sigma, when one is available: `Some(0.0)` for a uniform
/// field (and a piecewise-constant one whose tensors are all equal), the bound of
/// [`sigma_upper_piecewise_linear`] for a piecewise-linear field, and `None` for a
/// piecewise-constant field with different tensors (sigma is infinite where they
/// meet inside the domain, and the theorems need a continuous metric) and for a
/// per-site field (no field).
pub fn sigma_upper(metric: &MetricField) -> Option<f64> {
    match metric {
        MetricField::Uniform(_) => Some(0.0),
        MetricField::PerSite(_) => None,
        MetricField::PiecewiseConstant(f) => f.tensors().windows(2).all(|w| w[0] == w[1]).then_some(0.0),
        MetricField::PiecewiseLinear(f) => Some(sigma_upper_piecewise_linear(f)),
    }
}

/// A rigorous upper bound of sigma for a piecewise-linear field: `S / lambda_lo`
/// below, one exact evaluation per triangle (linear time in the mesh size), every step
/// rounded up. Infinite only if some `lambda_T` underflows to 0.
///
/// # The bound and its proof
///
/// Notation: on a triangle `T` the field is affine, `Q(p) = Q_0 + p_x G_x + p_y G_y`
/// with symmetric `G_x, G_y` (from the gradients of the barycentric coordinates).
/// `lambda_T` is a rigorous lower bound of `lambda_min(Q)` on `T` (the smallest over
/// its corner tensors: `lambda_min` is concave and `Q` a convex combination of them)
/// and `lambda_lo = min_T lambda_T`.
///
/// **Claim.** `sigma <= S / lambda_lo`, where `S = max_T g_T / (2 sqrt(lambda_T))` and
/// `g_T = sqrt(||G_x||_F^2 + ||G_y||_F^2)` (Frobenius norms).
///
/// *Step 1 (Q is Lipschitz on each element).* For `p, q` in `T`,
/// `Q(q) - Q(p) = u_x G_x + u_y G_y` with `u = q - p`, so
/// `||Q(q) - Q(p)||_2 <= ||.||_F <= |u_x| ||G_x||_F + |u_y| ||G_y||_F <= g_T |u|`
/// (the spectral norm is at most the Frobenius norm; Cauchy-Schwarz).
///
/// *Step 2 (the square root is Lipschitz).* For positive definite `A, B` with square
/// roots `S_A, S_B`, `X = S_A - S_B` solves the Sylvester equation
/// `S_A X + X S_B = A - B` (expand: `A - S_A S_B + S_A S_B - B`). Its unique solution
/// is `X = integral_0^inf e^{-t S_A} (A - B) e^{-t S_B} dt`, and
/// `||e^{-t S_A}|| = e^{-t alpha}` with `alpha = sqrt(lambda_min(A))`, so
/// `||S_A - S_B|| <= ||A - B|| / (sqrt(lambda_min(A)) + sqrt(lambda_min(B)))`.
/// (This is the derivative bound `||M'|| <= ||Q'|| / (2 sqrt(lambda_min))`, from
/// `M M' + M' M = Q'`, in integrated form; no differentiability is needed.)
///
/// *Step 3 (along a segment).* The domain is convex and inside the mesh, so `[a, b]`
/// splits at finitely many points `a = p_0, ..., p_m = b` into pieces each inside one
/// closed triangle `T_i`. By steps 1 and 2 each piece has
/// `||M(p_{i+1}) - M(p_i)|| <= g_{T_i} |p_{i+1} - p_i| / (2 sqrt(lambda_{T_i}))`, and
/// summing (triangle inequality) `||M_b - M_a|| <= S |b - a|`.
///
/// *Step 4.* `rho(M_b M_a^-1 - I) = rho((M_b - M_a) M_a^-1) <= ||M_b - M_a|| ||M_a^-1||`
/// and `||M_a^-1|| = 1 / sqrt(lambda_min(Q_a))`, while
/// `||M_a (a - b)|| >= sqrt(lambda_min(Q_a)) |a - b|`. Dividing,
/// `rho(M_b M_a^-1 - I) / ||M_a (a - b)|| <= S / lambda_min(Q_a) <= S / lambda_lo`.
/// Hence `sigma <= S / lambda_lo`. ∎
///
/// The bound is over all pairs in the mesh's convex hull, so it also bounds `sigma`
/// over any convex domain inside it.
///
/// *Rounding.* `g_T^2 / (4 lambda_T)` is a rational function of the inputs and is
/// evaluated exactly (`rug`) and rounded up; the square root and the final division
/// are rounded up; `lambda_T` comes from [`super::lambda_min_lower`] (rounded down) of
/// the corner tensors.
///
/// # Example
///
/// ```
/// use orphanfree::net::sigma_upper_piecewise_linear;
/// use orphanfree::{Mesh, PiecewiseLinear, Tensor};
/// let mesh = Mesh::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], vec![[0, 1, 2]])?;
/// // Q = diag(1 + x, 1): G_x = diag(1, 0), g = 1, lambda_lo = 1, so sigma <= 1/2
/// let t = |a| Tensor::new(a, 0.0, 1.0);
/// let f = PiecewiseLinear::new(mesh, vec![t(1.0)?, t(2.0)?, t(1.0)?])?;
/// let s = sigma_upper_piecewise_linear(&f);
/// assert!(s >= 0.5 && s < 0.5 + 1e-12);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn sigma_upper_piecewise_linear(field: &PiecewiseLinear) -> f64 {
    let mut lambda_lo = f64::INFINITY;
    let mut s2 = 0.0f64;
    for (t, lambda_t) in triangle_lambda_lo(field).into_iter().enumerate() {
        lambda_lo = lambda_lo.min(lambda_t);
        s2 = s2.max(element_bound_squared(field, t, lambda_t));
    }
    if lambda_lo <= 0.0 || !s2.is_finite() {
        return f64::INFINITY;
    }
    let s = sqrt_up(s2);
    if s == 0.0 {
        0.0
    } else {
        (s / lambda_lo).next_up()
    }
}

/// `(g_T / (2 sqrt(lambda_T)))^2 = g_T^2 / (4 lambda_T)`, exactly, rounded up.
///
/// With corners `p_0, p_1, p_2` (counter-clockwise) and `A2 = orient(p_0, p_1, p_2)`,
/// `A2 grad(lambda_0) = (y_1 - y_2, x_2 - x_1)` and cyclically, so
/// `A2 G_x = sum_i (A2 d_x lambda_i) Q_i`, likewise `G_y`, and
/// `g_T^2 = sum_entries w_k ((A2 G_x)_k^2 + (A2 G_y)_k^2) / A2^2` with weights
/// `(1, 2, 1)` for `[a, b, c]` (`b` appears twice in the matrix).
fn element_bound_squared(field: &PiecewiseLinear, t: usize, lambda_t: f64) -> f64 {
    if lambda_t <= 0.0 {
        return f64::INFINITY;
    }
    let p = field
        .mesh()
        .triangle_corners(t)
        .map(|c| c.map(|x| Exact::from_f64(x).0));
    let q = field
        .corner_tensors(t)
        .map(|t| t.entries().map(|x| Exact::from_f64(x).0));
    let sub = |a: &Rational, b: &Rational| Rational::from(a - b);
    // A2 * grad(lambda_i), i = 0, 1, 2
    let grad = [
        [sub(&p[1][1], &p[2][1]), sub(&p[2][0], &p[1][0])],
        [sub(&p[2][1], &p[0][1]), sub(&p[0][0], &p[2][0])],
        [sub(&p[0][1], &p[1][1]), sub(&p[1][0], &p[0][0])],
    ];
    let a2 = Rational::from(&grad[2][1] * &grad[1][0]) - Rational::from(&grad[1][1] * &grad[2][0]);
    let mut num = Rational::new();
    for (k, weight) in [1u32, 2, 1].iter().enumerate() {
        for axis in 0..2 {
            let mut g = Rational::new();
            for (grad_i, q_i) in grad.iter().zip(&q) {
                g += Rational::from(&grad_i[axis] * &q_i[k]);
            }
            num += Rational::from(&g * &g) * *weight;
        }
    }
    let den = Rational::from(&a2 * &a2) * Exact::from_f64(lambda_t).0 * 4u32;
    round_up(&(num / den))
}

/// The ratio `rho(M_b M_a^-1 - I) / ||M_a (a - b)||` for one pair, in plain `f64`
/// (closed-form square roots): an **estimate**. `None` when `a == b`, for a per-site
/// field, or when a point is outside the mesh.
pub fn sigma_ratio_estimate(metric: &MetricField, a: [f64; 2], b: [f64; 2]) -> Option<f64> {
    let qa = metric.approx_at(a)?;
    let qb = metric.approx_at(b)?;
    let ma = sqrt_spd(qa);
    let mb = sqrt_spd(qb);
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    let den = ((ma[0] * dx + ma[1] * dy).powi(2) + (ma[1] * dx + ma[2] * dy).powi(2)).sqrt();
    if den == 0.0 || !den.is_finite() {
        return None;
    }
    // M_a^-1 = [[c, -b], [-b, a]] / det
    let det = ma[0] * ma[2] - ma[1] * ma[1];
    let inv = [ma[2] / det, -ma[1] / det, ma[0] / det];
    // X = M_b M_a^-1 - I (not symmetric)
    let x = [
        mb[0] * inv[0] + mb[1] * inv[1] - 1.0,
        mb[0] * inv[1] + mb[1] * inv[2],
        mb[1] * inv[0] + mb[2] * inv[1],
        mb[1] * inv[1] + mb[2] * inv[2] - 1.0,
    ];
    Some(spectral_norm(x) / den)
}

/// The symmetric positive definite square root of `[a, b, c]`, closed form
/// `(Q + sqrt(det) I) / sqrt(trace + 2 sqrt(det))` (plain `f64`, an estimate).
fn sqrt_spd(q: [f64; 3]) -> [f64; 3] {
    let s = (q[0] * q[2] - q[1] * q[1]).max(0.0).sqrt();
    let t = (q[0] + q[2] + 2.0 * s).sqrt();
    [(q[0] + s) / t, q[1] / t, (q[2] + s) / t]
}

/// The largest singular value of `[[x0, x1], [x2, x3]]`:
/// `sigma_max^2 = (F + sqrt(F^2 - 4 det^2)) / 2` with `F` the squared Frobenius norm.
fn spectral_norm(x: [f64; 4]) -> f64 {
    let f = x.iter().map(|v| v * v).sum::<f64>();
    let det = x[0] * x[3] - x[1] * x[2];
    ((f + (f * f - 4.0 * det * det).max(0.0).sqrt()) / 2.0).sqrt()
}

/// Uniform points for the sampled sigma estimate.
struct Rng(crate::samples::SplitMix64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0.next_unit()
    }

    fn in_domain(&mut self, d: &Domain) -> [f64; 2] {
        let (lo, hi) = (d.min(), d.max());
        let p = [
            lo[0] + (hi[0] - lo[0]) * self.next(),
            lo[1] + (hi[1] - lo[1]) * self.next(),
        ];
        [p[0].clamp(lo[0], hi[0]), p[1].clamp(lo[1], hi[1])]
    }

    fn in_triangle(&mut self, c: &[[f64; 2]; 3]) -> [f64; 2] {
        let (mut s, mut t) = (self.next(), self.next());
        if s + t > 1.0 {
            (s, t) = (1.0 - s, 1.0 - t);
        }
        let r = 1.0 - s - t;
        [
            r * c[0][0] + s * c[1][0] + t * c[2][0],
            r * c[0][1] + s * c[1][1] + t * c[2][1],
        ]
    }
}

fn diameter(c: &[[f64; 2]; 3]) -> f64 {
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    d(c[0], c[1]).max(d(c[1], c[2])).max(d(c[2], c[0]))
}

/// Calls `f(a, b)` for the sampled pairs of [`SigmaSamples`] (both in the domain).
fn for_each_pair(mesh: Option<&Mesh>, domain: &Domain, samples: &SigmaSamples, mut f: impl FnMut([f64; 2], [f64; 2])) {
    let mut rng = Rng(crate::samples::SplitMix64(samples.seed));
    for _ in 0..samples.pairs {
        let (a, b) = (rng.in_domain(domain), rng.in_domain(domain));
        f(a, b);
    }
    let Some(mesh) = mesh else { return };
    for t in 0..mesh.num_triangles() {
        let corners = mesh.triangle_corners(t);
        let diam = diameter(&corners);
        for _ in 0..samples.per_element {
            let a = rng.in_triangle(&corners);
            if !domain.contains(a) {
                continue;
            }
            for scale in [1.0, 1e-1, 1e-3] {
                for _ in 0..4 {
                    let angle = std::f64::consts::TAU * rng.next();
                    let b = [a[0] + scale * diam * angle.cos(), a[1] + scale * diam * angle.sin()];
                    if domain.contains(b) {
                        f(a, b);
                    }
                }
            }
        }
    }
}

fn pl_sampled(metric: &MetricField, domain: &Domain, samples: &SigmaSamples) -> f64 {
    let mut best = 0.0f64;
    for_each_pair(metric.mesh(), domain, samples, |a, b| {
        if let Some(r) = sigma_ratio_estimate(metric, a, b) {
            if r.is_finite() {
                best = best.max(r);
            }
        }
    });
    best
}

/// Whether two sampled domain points lie strictly inside triangles with different
/// tensors (exact location, exact tensor comparison).
fn pc_jump_seen(field: &PiecewiseConstant, domain: &Domain, samples: &SigmaSamples) -> bool {
    let mut first = None;
    let mut seen = false;
    let mut visit = |p: [f64; 2]| {
        if let Location::Triangle(t) = field.mesh().locate(p) {
            let tensor = *field.tensor(t);
            match first {
                None => first = Some(tensor),
                Some(f) if f != tensor => seen = true,
                _ => {}
            }
        }
    };
    for_each_pair(Some(field.mesh()), domain, samples, |a, b| {
        visit(a);
        visit(b);
    });
    seen
}
