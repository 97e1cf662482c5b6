//! Site neighborhoods: for a site `b`, a metric ball `E_b(rho)` around it and the few
//! sites that can be at least as close as `b` somewhere in that ball. Every other site
//! is proven strictly farther than `b` at every point of the ball, so for a point `q`
//! of the ball the nearest sites of `q` are among `b` and its neighbors, and for a
//! segment `[b, q]` (which the ball, being convex, contains) so are its competitors.
//! The walk uses this to replace a grid search per sample by a short list per site.
//!
//! # The exclusion (Labelle/Shewchuk)
//!
//! Write `|y|_b^2 = y^T X_b y` for `b`'s tensor and `E_b(rho) = { p : |p - b|_b^2 <= rho }`
//! (`d_b(p) = |p - b|_b^2`). For another site `s` with tensor `X_s`, let `mu` be a lower
//! bound of the generalized eigenvalues of `(X_s, X_b)`, so `X_s >= mu X_b` and
//! `d_s(p) >= mu |p - s|_b^2` for every `p`. Let `D = |s - b|_b` and `r = |p - b|_b <=
//! sqrt(rho)`. By the triangle inequality `|p - s|_b >= D - r`, so for `r <= D`
//!
//! ```text
//! d_s(p) - d_b(p) >= mu (D - r)^2 - r^2,
//! ```
//!
//! which decreases in `r` on `[0, D]`; at `r = sqrt(rho)` it is positive exactly when
//! `sqrt(mu) D > (1 + sqrt(mu)) sqrt(rho)`, that is `mu D^2 > (1 + sqrt(mu))^2 rho`.
//! Since `2 sqrt(mu) <= 1 + mu`, it suffices that `mu D^2 > 2 (1 + mu) rho` (which
//! also implies `sqrt(rho) < D`), and as this is increasing in `mu` once it holds, a
//! lower bound of `mu` and of `D^2` and an upper bound of `rho` suffice. Then `s` is
//! strictly farther than `b` at every point of `E_b(rho)`.
//!
//! The generalized eigenvalues are the roots of `det(X_s - m X_b) = det_b m^2 - T m +
//! det_s` with `T = a_b c_s + c_b a_s - 2 b_b b_s`; the smaller one is
//! `mu = 2 det_s / (T + sqrt(T^2 - 4 det_b det_s))`, evaluated in interval arithmetic
//! on enclosures of the entries (the filter inputs of the site tensors, widened by their
//! error bounds), which gives a rigorous lower bound.
//!
//! Sites far from `b` are excluded without that test: on the ball,
//! `|p - b| <= sqrt(rho / lambda_b)` with `lambda_b` a lower bound of `X_b`'s smallest
//! eigenvalue, and `d_s(p) >= lambda_lo |p - s|^2` with `lambda_lo` the field's, so a
//! site more than `sqrt(rho / lambda_b) + sqrt(rho / lambda_lo)` from `b` (Euclidean) is
//! strictly farther than `b` on the whole ball; the grid proposes every other site.
//!
//! # The radius
//!
//! `rho` only decides how often a neighborhood applies and how long its list is, never
//! what is proven: it is taken as a fixed fraction of the squared metric distance to
//! `b`'s third-nearest site (in `b`'s metric), so that in a well-spaced point set the
//! ball holds `b`'s whole region and the list holds its Voronoi neighbors.

use crate::arith::{Approx, Interval, Scalar};
use crate::index::compact;
use crate::metric::{site_entries, Mesh, MetricField, RefLambda, Tensor, TensorAt, TensorRef};
use crate::predicates::LsFastSite;
use crate::site_grid::{pruning_radius, SiteGrid};
use std::sync::OnceLock;

/// `sqrt(rho)` as a fraction of the metric distance to the third-nearest site.
const RADIUS_FRACTION: f64 = 0.7;

/// At most this many sites in a neighborhood's list: a longer list (very strong or
/// quickly turning anisotropy, where one bound must cover very different tensors)
/// would cost more per sample than the grid search it replaces.
const MAX_LIST: usize = 64;

/// At most this many sites proposed for the exclusion tests of one neighborhood.
const MAX_SCAN: usize = 1024;

/// Whether the grid cells meeting `[lo, hi]` hold at most [`MAX_SCAN`] sites (counted
/// from the cell ranges, without visiting them), so that building a neighborhood costs
/// a bounded amount however the input is spread.
fn worth_scanning(grid: &SiteGrid, lo: [f64; 2], hi: [f64; 2]) -> bool {
    let mut count = 0;
    grid.for_each_range(lo, hi, |r| count += r.len());
    count <= MAX_SCAN
}

/// One site's neighborhood.
#[derive(Debug)]
pub(crate) struct Neighborhood {
    /// The ball's centre `b` and metric `X` (Labelle/Shewchuk: `b`'s tensor; Du/Wang:
    /// the field's tensor at `b`), for [`Neighborhood::holds`].
    pub(crate) ball: LsFastSite,
    /// The ball is `{ p : |p - b|_X^2 <= rho }`.
    pub(crate) rho: f64,
    /// The sites not proven strictly farther than `b` on the ball, `b` excluded, in
    /// increasing index order.
    pub(crate) sites: Box<[u32]>,
    /// Du/Wang: the mesh triangle whose interior holds the whole ball, if one does.
    pub(crate) triangle: Option<u32>,
}

impl Neighborhood {
    /// Whether the ball holds `q` (proven; `false` claims nothing).
    #[inline(always)]
    pub(crate) fn holds(&self, q: [f64; 2]) -> bool {
        self.ball.distance_upper(q) <= self.rho
    }
}

/// The neighborhoods of every site of a Labelle/Shewchuk diagram, each built the first
/// time it is asked for (so what a query finds does not depend on earlier queries).
#[derive(Debug)]
pub(crate) struct Neighborhoods {
    /// Boxed, so that the table costs 16 bytes per site until a neighborhood is built.
    hoods: Box<[OnceLock<Option<Box<Neighborhood>>>]>,
}

/// A clone starts empty: neighborhoods are a cache, rebuilt on demand.
impl Clone for Neighborhoods {
    fn clone(&self) -> Neighborhoods {
        Neighborhoods::new(self.hoods.len())
    }
}

impl Neighborhoods {
    pub(crate) fn new(sites: usize) -> Neighborhoods {
        Neighborhoods {
            hoods: (0..sites).map(|_| OnceLock::new()).collect(),
        }
    }

    /// How many neighborhoods have been built.
    #[cfg(test)]
    pub(crate) fn built(&self) -> usize {
        self.hoods.iter().filter(|h| h.get().is_some()).count()
    }

    /// The neighborhood of site `b`, built by `build` on first use (`None` when no
    /// useful ball exists, e.g. out of the filter's range).
    pub(crate) fn get(&self, b: usize, build: impl FnOnce() -> Option<Neighborhood>) -> Option<&Neighborhood> {
        self.hoods[b].get_or_init(|| build().map(Box::new)).as_deref()
    }
}

/// An enclosure of an entry given as a filter input.
fn entry(e: &Approx) -> Option<Interval> {
    let r = e.error_bound()?;
    let x = e.value();
    Some(Interval::new((x - r).next_down(), (x + r).next_up()))
}

/// Enclosures of a site tensor's entries `[a, b, c]`.
fn entries(e: &[Approx; 3]) -> Option<[Interval; 3]> {
    let [a, b, c] = [entry(&e[0])?, entry(&e[1])?, entry(&e[2])?];
    Some([a, b, c])
}

/// `y^T X y` over intervals.
fn form(x: &[Interval; 3], y: [Interval; 2]) -> Interval {
    let two = Interval::from_f64(2.0);
    x[0].mul(&y[0].square())
        .add(&two.mul(&x[1]).mul(&y[0].mul(&y[1])))
        .add(&x[2].mul(&y[1].square()))
}

/// The coefficients of `det(X_s - m X_b) = det_b m^2 - t m + det_s` and its
/// discriminant `t^2 - 4 det_b det_s`, enclosed.
struct Pencil {
    det_s: Interval,
    det_b: Interval,
    t: Interval,
    disc: Interval,
}

fn pencil(xs: &[Interval; 3], xb: &[Interval; 3]) -> Pencil {
    let det = |x: &[Interval; 3]| x[0].mul(&x[2]).sub(&x[1].square());
    let (det_s, det_b) = (det(xs), det(xb));
    let two = Interval::from_f64(2.0);
    let t = xb[0]
        .mul(&xs[2])
        .add(&xb[2].mul(&xs[0]))
        .sub(&two.mul(&xb[1]).mul(&xs[1]));
    let disc = t.square().sub(&Interval::from_f64(4.0).mul(&det_b).mul(&det_s));
    Pencil { det_s, det_b, t, disc }
}

/// A rigorous lower bound of the smallest generalized eigenvalue of `(X_s, X_b)` (see
/// the module docs), or 0 when none is available.
fn mu_lower(xs: &[Interval; 3], xb: &[Interval; 3]) -> f64 {
    let Pencil { det_s, t, disc, .. } = pencil(xs, xb);
    let root_hi = disc.hi().max(0.0).sqrt().next_up();
    let den_hi = (t.hi() + root_hi).next_up();
    let num_lo = (2.0 * det_s.lo()).next_down();
    if !(num_lo > 0.0 && den_hi > 0.0 && den_hi.is_finite()) {
        return 0.0;
    }
    (num_lo / den_hi).next_down().max(0.0)
}

/// The smallest `rho` for the quick exclusion: `2^-900`, so that `2 (1 + mu) rho` stays
/// normal in [`quick_excluded`] (or overflows, which claims nothing).
const QUICK_MIN: f64 = f64::from_bits((1023 - 900) << 52);

/// Tensors whose largest entry has a binary exponent beyond this (either way) are
/// brought near 1 by a power of two before [`mu_lower`], whose determinant and
/// discriminant would overflow (or underflow) there: the bound is then 0 no more.
const LAMBDA_RESCALE: i32 = 400;

/// A rigorous lower bound of the smallest eigenvalue of a site tensor given by its
/// filter inputs (0 when none is available). Entries of every magnitude get a useful
/// bound: `lambda_min(2^-e X) = 2^-e lambda_min(X)`, so a tensor of huge or tiny entries
/// is scaled near 1 (each end rounded outward), bounded, and the bound scaled back
/// (rounded down).
pub(crate) fn lambda_lower(inputs: &[Approx; 3]) -> f64 {
    let identity = [
        Interval::from_f64(1.0),
        Interval::from_f64(0.0),
        Interval::from_f64(1.0),
    ];
    let Some(x) = entries(inputs) else {
        return 0.0;
    };
    let big = x.iter().map(|i| i.lo().abs().max(i.hi().abs())).fold(0.0, f64::max);
    if !(big.is_finite() && big > 0.0) {
        return mu_lower(&x, &identity);
    }
    let e = crate::scaling::exponent(big);
    if e.abs() <= LAMBDA_RESCALE {
        return mu_lower(&x, &identity);
    }
    // 2^-e in two normal factors (|e| may exceed 1022)
    let (f1, f2) = (2f64.powi(-e / 2), 2f64.powi(-e - (-e / 2)));
    let scaled = x.map(|i| i.scale(f1).scale(f2));
    let m = mu_lower(&scaled, &identity);
    // back by 2^e: exact while normal; a subnormal or overflowed product is stepped down
    crate::arith::step_down(crate::scaling::mul_pow2(m, e)).max(0.0)
}

/// The exclusion test of the module docs in `f64` with cheaper bounds, for the many
/// sites far from `b`:
///
/// - `mu >= 1 - |X_b - X_s|_2 / lambda_b`, since `X_b^{-1/2} X_s X_b^{-1/2} = I -
///   X_b^{-1/2} (X_b - X_s) X_b^{-1/2}` and `|X_b^{-1/2}|_2^2 = 1 / lambda_min(X_b)`; the
///   norm of a symmetric `[[p, q], [q, r]]` is at most `max(|p|, |r|) + |q|`, and each
///   entry difference is the rounded one (relative error `u`) plus both entries' error
///   bounds;
/// - `mu >= lambda_s / tr_b`, since `X_s >= lambda_s I` and `X_b <= tr_b I`;
/// - `D^2` at least the semi-static filter's estimate minus its error bound.
///
/// The last comparison `mu D^2 (1 - 16u) > 2 (1 + mu) rho (1 + 16u)` covers its own
/// roundings (two on the left, three on the right, all normal for `rho >= 2^-900`, the
/// caller's condition; underflow on the left only lowers it). `true` only when proven.
fn quick_excluded(hood: &QuickBall, s: &LsFastSite, s_err: f64, lambda_s: f64) -> bool {
    const U: f64 = crate::arith::UNIT_ROUNDOFF;
    let b = &hood.site;
    let diff = |k: usize| (b.m[k] - s.m[k]).abs() * (1.0 + 2.0 * U) + (hood.err + s_err);
    let norm = (diff(0).max(diff(2)) + diff(1)) * (1.0 + 8.0 * U);
    let near = 1.0 - (norm / hood.lambda).next_up();
    let mu = near.next_down().max((lambda_s / hood.trace).next_down()).max(0.0);
    let (d, err) = b.distance_with_error(s.p);
    let d2 = (d - err) * (1.0 - 2.0 * U);
    mu * d2 * (1.0 - 16.0 * U) > 2.0 * (1.0 + mu) * hood.rho * (1.0 + 16.0 * U)
}

/// What [`quick_excluded`] reads of the site `b` being built.
struct QuickBall {
    site: LsFastSite,
    /// The largest error bound of `b`'s entries.
    err: f64,
    /// A lower bound of `lambda_min(X_b)`.
    lambda: f64,
    /// An upper bound of `tr X_b`.
    trace: f64,
    rho: f64,
}

/// The largest error bound of a tensor's filter inputs (infinite when one is
/// unavailable).
fn input_error(inputs: &[Approx; 3]) -> f64 {
    inputs
        .iter()
        .map(|e| e.error_bound().unwrap_or(f64::INFINITY))
        .fold(0.0, f64::max)
}

/// What building a Labelle/Shewchuk neighborhood reads.
pub(crate) struct LsInputs<'a> {
    pub(crate) sites: &'a [[f64; 2]],
    pub(crate) entries: &'a [[Approx; 3]],
    pub(crate) fast: &'a [LsFastSite],
    /// Per site, a lower bound of its tensor's smallest eigenvalue ([`lambda_lower`]).
    pub(crate) lambdas: &'a [f64],
    pub(crate) grid: &'a SiteGrid,
    /// A lower bound of the smallest eigenvalue of every site tensor.
    pub(crate) lambda_lo: f64,
}

/// The ball's `rho` for site `b` measured with `ball`'s metric: [`RADIUS_FRACTION`]
/// squared times the squared distance to the third-nearest other site among the first
/// grid rings that hold three (and one ring more). `None` when it is not a positive
/// finite number.
fn ball_radius(ball: &LsFastSite, grid: &SiteGrid, sites: &[[f64; 2]], b: usize) -> Option<f64> {
    let bp = sites[b];
    let mut near: Vec<f64> = Vec::new();
    let mut ring = 0;
    while near.len() < 3 {
        let more = grid.for_each_in_ring(bp, ring, |s| {
            if s != b {
                near.push(ball.distance_with_error(sites[s]).0);
            }
        });
        if !more {
            break;
        }
        ring += 1;
    }
    // one more ring: the third-nearest may lie there
    grid.for_each_in_ring(bp, ring, |s| near.push(ball.distance_with_error(sites[s]).0));
    near.sort_unstable_by(f64::total_cmp);
    let third = *near.get(2).or(near.last())?;
    let rho = RADIUS_FRACTION * RADIUS_FRACTION * third;
    (rho.is_finite() && rho > 0.0).then_some(rho)
}

/// Whether the filter proves `mu D^2 > 2 (1 + mu) rho` (the module docs' exclusion)
/// with `D^2` the ball metric's squared distance from its centre to `s`, estimated
/// with error bound: `D^2 >= d - err`, the difference rounded once more, and the
/// comparison's own roundings covered by `1 -+ 16u` (normal for `rho >= 2^-900`).
fn ball_excludes(ball: &LsFastSite, mu: f64, rho: f64, s: [f64; 2]) -> bool {
    const U: f64 = crate::arith::UNIT_ROUNDOFF;
    let (d, err) = ball.distance_with_error(s);
    let d2 = (d - err) * (1.0 - 2.0 * U);
    rho >= QUICK_MIN && mu * d2 * (1.0 - 16.0 * U) > 2.0 * (1.0 + mu) * rho * (1.0 + 16.0 * U)
}

/// A rigorous upper bound of the largest generalized eigenvalue of `(X_s, X_b)`:
/// `(T + sqrt(T^2 - 4 det_b det_s)) / (2 det_b)` (see [`mu_lower`]), infinite when none
/// is available.
fn mu_upper(xs: &[Interval; 3], xb: &[Interval; 3]) -> f64 {
    let Pencil { det_b, t, disc, .. } = pencil(xs, xb);
    let root_hi = disc.hi().max(0.0).sqrt().next_up();
    let num_hi = (t.hi() + root_hi).next_up();
    let den_lo = (2.0 * det_b.lo()).next_down();
    if !(den_lo > 0.0 && num_hi.is_finite()) {
        return f64::INFINITY;
    }
    (num_hi / den_lo).next_up()
}

/// What building a Du/Wang neighborhood reads.
pub(crate) struct DwInputs<'a> {
    pub(crate) sites: &'a [[f64; 2]],
    pub(crate) grid: &'a SiteGrid,
    pub(crate) metric: &'a MetricField,
    pub(crate) ref_lambda: &'a RefLambda,
    /// Whether the domain lies within the semi-static filter's range.
    pub(crate) in_range: bool,
}

/// At most this many mesh triangles under one Du/Wang ball (more means a ball much
/// larger than the mesh's elements, where the bounds would be loose anyway).
const MAX_BALL_TRIANGLES: usize = 48;

/// Builds the Du/Wang neighborhood of site `b`, for a mesh field (`None` otherwise).
///
/// The ball is taken in the metric `X` of the field at `b` (from one triangle holding
/// `b`; any positive definite `X` would do). Let `S` be the triangles whose bounding
/// boxes meet the ball's bounding box: a superset of the triangles whose closures meet
/// the ball, found by a breadth-first search over shared edges from a triangle holding
/// `b` (the triangles meeting a convex box form an edge-connected set: a segment
/// between two of them, inside the box and the convex mesh, passes from triangle to
/// triangle across edges or around vertices). Every tensor that applies at a point of
/// the ball, under the closure semantics too, is then a tensor of `S`
/// (piecewise-constant) or a convex combination of the corner tensors of one triangle
/// of `S` (piecewise-linear), so `m_lo X <= Q <= m_hi X` with `m_lo` the smallest lower
/// and `m_hi` the largest upper bound of the generalized eigenvalues of those tensors
/// against `X` ([`mu_lower`], [`mu_upper`]). For `p` in the ball
/// `d_s(p) >= m_lo |p - s|_X^2` and `d_b(p) <= m_hi |p - b|_X^2` under every such
/// tensor, and the module docs' argument with `mu = m_lo / m_hi` (one for the whole
/// ball) excludes every site with `mu D^2 > 2 (1 + mu) rho`. Sites far away need no
/// test: on the ball `|p - b| <= sqrt(rho / lambda_X)`, `d_b(p) <= m_hi rho` and
/// `d_s(p) >= lambda_S |p - s|^2`, `lambda_S` the smallest eigenvalue bound over `S`.
///
/// [`Neighborhood::triangle`] is set when the ball's bounding box lies strictly inside
/// one triangle (proven by the mesh's [`crate::Mesh`] test `proven_strictly_inside`:
/// filter signs only, uncounted), where that triangle's tensor is the only one at every
/// point of the ball.
pub(crate) fn build_dw(inputs: &DwInputs, b: usize) -> Option<Neighborhood> {
    let DwInputs {
        sites,
        grid,
        metric,
        ref_lambda,
        in_range,
    } = *inputs;
    let mesh = metric.mesh()?;
    let bp = sites[b];
    let start = *mesh.locate(bp).triangles().first()?;
    let at_b = TensorAt::new(metric.source_at(TensorRef::Triangle(compact(start)), bp));
    let inputs = site_entries(&at_b);
    let ball = LsFastSite::new(bp, &inputs, in_range);
    let x = entries(&inputs)?;
    let lambda_x = lambda_lower(&inputs);
    let rho = ball_radius(&ball, grid, sites, b)?;
    let (lo, hi) = ball_box(&x, rho, bp)?;
    let set = triangles_meeting(mesh, start, lo, hi)?;
    let (m_lo, m_hi, lambda_s) = tensor_bounds(metric, ref_lambda, &set, &x)?;
    let mu = (m_lo / m_hi).next_down();
    let half = pruning_radius(rho, lambda_x);
    let reach = (half + pruning_radius((m_hi * rho).next_up(), lambda_s)).next_up();
    if !(mu > 0.0 && reach.is_finite()) {
        return None;
    }
    // the mesh's own test, without the exact-only switch: the neighborhood is cached for
    // every later query, so what it holds must not depend on the mode of the query that
    // built it (exact-only queries never read `triangle`)
    let strictly_inside = set.len() == 1
        && [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]
            .iter()
            .all(|&c| mesh.proven_strictly_inside(start, c));
    let (lo, hi) = ([bp[0] - reach, bp[1] - reach], [bp[0] + reach, bp[1] + reach]);
    if !worth_scanning(grid, lo, hi) {
        return None;
    }
    let mut kept = Vec::new();
    grid.for_each_in_box(lo, hi, |s| {
        if s != b && !ball_excludes(&ball, mu, rho, sites[s]) {
            kept.push(compact(s));
        }
    });
    kept.sort_unstable();
    if kept.len() > MAX_LIST {
        return None;
    }
    Some(Neighborhood {
        ball,
        rho,
        sites: kept.into_boxed_slice(),
        triangle: strictly_inside.then_some(compact(start)),
    })
}

/// The bounding box of the ball `{ p : (p - b)^T X (p - b) <= rho }`, rounded outward:
/// the ellipse `y^T X y <= rho` reaches `sqrt(rho (X^-1)_kk)` along axis k,
/// `X^-1 = [c, -b; -b, a] / det`. `None` when `det` is not proven positive or a reach
/// is not finite.
fn ball_box(x: &[Interval; 3], rho: f64, bp: [f64; 2]) -> Option<([f64; 2], [f64; 2])> {
    let det = x[0].mul(&x[2]).sub(&x[1].square());
    let reach_along = |diag: &Interval| {
        let r = Interval::from_f64(rho).mul(diag).div_positive(&det).hi();
        (det.lo() > 0.0 && r.is_finite()).then(|| r.max(0.0).sqrt().next_up())
    };
    let (hx, hy) = (reach_along(&x[2])?, reach_along(&x[0])?);
    let lo = [(bp[0] - hx).next_down(), (bp[1] - hy).next_down()];
    let hi = [(bp[0] + hx).next_up(), (bp[1] + hy).next_up()];
    Some((lo, hi))
}

/// The triangles whose bounding boxes meet the box `[lo, hi]`, by a breadth-first
/// search over shared edges from `start` (see [`build_dw`]); `None` when there are more
/// than [`MAX_BALL_TRIANGLES`].
fn triangles_meeting(mesh: &Mesh, start: usize, lo: [f64; 2], hi: [f64; 2]) -> Option<Vec<usize>> {
    let meets = |t: usize| {
        let c = mesh.triangle_corners(t);
        let tmin = [0, 1].map(|k| c[0][k].min(c[1][k]).min(c[2][k]));
        let tmax = [0, 1].map(|k| c[0][k].max(c[1][k]).max(c[2][k]));
        (0..2).all(|k| tmin[k] <= hi[k] && lo[k] <= tmax[k])
    };
    let mut set = vec![start];
    let mut next = 0;
    while next < set.len() {
        let t = set[next];
        next += 1;
        for n in mesh.triangle_neighbors(t) {
            if !set.contains(&n) && meets(n) {
                set.push(n);
            }
        }
        if set.len() > MAX_BALL_TRIANGLES {
            return None;
        }
    }
    Some(set)
}

/// Over the tensors of the triangles `set` (piecewise-linear: their corner tensors),
/// `(m_lo, m_hi, lambda_s)`: the smallest lower and the largest upper bound of their
/// generalized eigenvalues against `x` ([`mu_lower`], [`mu_upper`]), and the smallest
/// eigenvalue bound of the triangles. `None` for a field without a mesh.
fn tensor_bounds(
    metric: &MetricField,
    ref_lambda: &RefLambda,
    set: &[usize],
    x: &[Interval; 3],
) -> Option<(f64, f64, f64)> {
    let (mut m_lo, mut m_hi, mut lambda_s) = (f64::INFINITY, 0.0f64, f64::INFINITY);
    for &t in set {
        let tensors: Vec<Tensor> = match metric {
            MetricField::PiecewiseConstant(f) => vec![*f.tensor(t)],
            MetricField::PiecewiseLinear(f) => f.corner_tensors(t).to_vec(),
            _ => return None,
        };
        for m in &tensors {
            let xm = m.entries().map(Interval::from_f64);
            m_lo = m_lo.min(mu_lower(&xm, x));
            m_hi = m_hi.max(mu_upper(&xm, x));
        }
        lambda_s = lambda_s.min(ref_lambda.get(TensorRef::Triangle(compact(t))));
    }
    Some((m_lo, m_hi, lambda_s))
}

/// Builds the Labelle/Shewchuk neighborhood of site `b` (see the module docs).
pub(crate) fn build_ls(inputs: &LsInputs, b: usize) -> Option<Neighborhood> {
    let LsInputs {
        sites,
        entries: inputs,
        fast,
        lambdas,
        grid,
        lambda_lo,
    } = *inputs;
    let xb = entries(&inputs[b])?;
    let bp = sites[b];
    let rho = ball_radius(&fast[b], grid, sites, b)?;
    // every site outside this Euclidean radius is strictly farther on the ball
    let lambda_b = lambdas[b];
    let reach = (pruning_radius(rho, lambda_b) + pruning_radius(rho, lambda_lo)).next_up();
    if !reach.is_finite() {
        return None;
    }
    let rho_i = Interval::from_f64(rho);
    // the quick exclusion's right side, `2 (1 + mu) rho` with `mu` at most `mu_quick`'s
    // bound, is formed per site below; it needs `rho` in the normal range
    let quick = rho >= QUICK_MIN;
    let ball = QuickBall {
        site: fast[b],
        err: input_error(&inputs[b]),
        lambda: lambda_b,
        trace: (xb[0].hi() + xb[2].hi()).next_up(),
        rho,
    };
    let (lo, hi) = ([bp[0] - reach, bp[1] - reach], [bp[0] + reach, bp[1] + reach]);
    if !worth_scanning(grid, lo, hi) {
        return None;
    }
    let mut kept = Vec::new();
    grid.for_each_in_box(lo, hi, |s| {
        if s == b {
            return;
        }
        if quick && quick_excluded(&ball, &fast[s], input_error(&inputs[s]), lambdas[s]) {
            return;
        }
        let excluded = entries(&inputs[s]).is_some_and(|xs| {
            let mu = mu_lower(&xs, &xb);
            let d2 = form(&xb, [0, 1].map(|k| Interval::difference(sites[s][k], bp[k]))).lo();
            // mu D^2 > 2 (1 + mu) rho, with the left side rounded down, the right up
            let lhs = Interval::from_f64(mu).mul(&Interval::from_f64(d2.max(0.0))).lo();
            let rhs = Interval::from_f64(2.0)
                .mul(&Interval::from_f64(1.0).add(&Interval::from_f64(mu)))
                .mul(&rho_i)
                .hi();
            mu > 0.0 && lhs > rhs
        });
        if !excluded {
            kept.push(compact(s));
        }
    });
    kept.sort_unstable();
    if kept.len() > MAX_LIST {
        return None;
    }
    Some(Neighborhood {
        ball: fast[b],
        rho,
        sites: kept.into_boxed_slice(),
        triangle: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::Sign;
    use crate::{Diagram, Distance, Domain, MetricField, Tensor};
    use std::cmp::Ordering;

    pub(super) use crate::test_support::lcg_unit as rng;

    fn tensor(s: &mut u64, ratio: f64, th: f64) -> Tensor {
        let (l1, l2) = (1.0 + ratio * rng(s), 1.0 + rng(s));
        let (c, n) = (th.cos(), th.sin());
        Tensor::new(l1 * c * c + l2 * n * n, (l1 - l2) * c * n, l1 * n * n + l2 * c * c).unwrap()
    }

    /// The eigenvalue bound is rigorous and useful at every scale: `X - L I` is positive
    /// semidefinite (checked in exact rationals) and `L` is within a factor 2 of the
    /// smallest eigenvalue, for tensors of anisotropy up to 100 scaled up to `2^1000`
    /// (where the determinant overflows), and down to the filter's range; below it,
    /// rigorous only.
    #[test]
    fn the_eigenvalue_bound_holds_and_is_tight_at_every_scale() {
        use rug::Rational;
        let mut state = 5u64;
        let mut tight = 0;
        for k in (-1000..=1000).step_by(50) {
            for _ in 0..20 {
                let th = 3.2 * rng(&mut state);
                let t = tensor(&mut state, 99.0, th);
                let [a, b, c] = t.entries().map(|x| crate::scaling::mul_pow2(x, k));
                let inputs = [a, b, c].map(<Approx as crate::arith::Scalar>::from_f64);
                let l = lambda_lower(&inputs);
                let r = |x: f64| Rational::from_f64(x).unwrap();
                let (am, cm) = (r(a) - r(l), r(c) - r(l));
                let det = Rational::from(&am * &cm) - r(b) * r(b);
                assert!(
                    am >= 0 && cm >= 0 && det >= 0,
                    "2^{k}: {l} above lambda_min of {:?}",
                    [a, b, c]
                );
                // lambda_min from the closed form, in f64 on the unscaled tensor
                let [a0, b0, c0] = t.entries();
                let mid = 0.5 * (a0 + c0);
                let lambda = mid - (0.25 * (a0 - c0) * (a0 - c0) + b0 * b0).sqrt();
                let lambda = crate::scaling::mul_pow2(lambda, k);
                // (below the filter's range the inputs have no enclosure, and the bound is
                // 0: the neighborhoods are not built there anyway)
                if entries(&inputs).is_some() {
                    assert!(l >= 0.5 * lambda, "2^{k}: {l} far below {lambda}");
                    tight += 1;
                }
            }
        }
        // every scale from the filter's lower limit up to 2^1000 was checked for tightness
        assert!(tight >= 20 * 30, "{tight}");
    }

    /// At random points of each ball (decided exactly), every site left out of the
    /// neighborhood is strictly farther than its site, and the lists are short.
    #[test]
    fn sites_left_out_are_strictly_farther_everywhere_in_the_ball() {
        let mut s = 3u64;
        let (mut points, mut left_out, mut total) = (0, 0, 0);
        for case in 0..6 {
            let n = 150;
            let sites: Vec<[f64; 2]> = (0..n).map(|_| [rng(&mut s), rng(&mut s)]).collect();
            // slowly rotating anisotropy (ratio up to 30), or random per site
            let tensors = sites
                .iter()
                .map(|p| {
                    let th = if case % 2 == 0 {
                        2.0 * p[0] + p[1]
                    } else {
                        3.2 * rng(&mut s)
                    };
                    tensor(&mut s, 30.0, th)
                })
                .collect();
            let d = Diagram::new(
                Distance::LabelleShewchuk,
                Domain::unit(),
                sites.clone(),
                MetricField::PerSite(tensors),
            )
            .unwrap();
            let ls = d.ls_sites();
            let inputs = LsInputs {
                sites: d.sites(),
                entries: &ls.entries,
                fast: &ls.fast,
                lambdas: &ls.lambdas,
                grid: d.grid(),
                lambda_lo: d.field_eigenvalue_bounds().0,
            };
            for (b, site) in sites.iter().enumerate() {
                let hood = build_ls(&inputs, b).expect("a neighborhood for an in-range site");
                total += hood.sites.len();
                let half = pruning_radius(hood.rho, ls.lambdas[b]);
                for _ in 0..20 {
                    let p = [
                        (site[0] + half * (2.0 * rng(&mut s) - 1.0)).clamp(0.0, 1.0),
                        (site[1] + half * (2.0 * rng(&mut s) - 1.0)).clamp(0.0, 1.0),
                    ];
                    if d.compare_distance(b, p, hood.rho).unwrap() == Ordering::Greater {
                        continue;
                    }
                    points += 1;
                    for w in (0..n).filter(|&w| w != b && !hood.sites.contains(&compact(w))) {
                        left_out += 1;
                        let view = crate::diagram::View::PerSite;
                        assert_eq!(d.gap_in_view(&view, p, b, w), Sign::Positive, "case {case} b {b} w {w}");
                    }
                }
            }
        }
        assert!(points > 2000, "{points} points in balls");
        assert!(left_out > 100 * points, "{left_out} exclusions");
        let mean = total as f64 / 900.0;
        assert!(mean < 30.0, "lists hold {mean} sites on average");
    }

    /// Du/Wang on piecewise-linear and piecewise-constant fields: at random points of
    /// each ball, every site left out is strictly farther than the ball's site; balls
    /// exist for most sites, and the lists are short.
    #[test]
    fn du_wang_sites_left_out_are_strictly_farther_everywhere_in_the_ball() {
        let mut s = 29u64;
        let (mut points, mut left_out, mut built, mut total) = (0, 0, 0, 0);
        for case in 0..4 {
            let mesh = crate::Mesh::grid([0.0, 0.0], [1.0, 1.0], 3, 3).unwrap();
            let tensors: Vec<Tensor> = mesh
                .vertices()
                .iter()
                .map(|p| tensor(&mut s, 10.0, 1.5 * p[0] + 0.7 * p[1]))
                .collect();
            let metric = if case % 2 == 0 {
                MetricField::PiecewiseLinear(crate::PiecewiseLinear::new(mesh, tensors).unwrap())
            } else {
                let per = (0..mesh.num_triangles())
                    .map(|t| tensors[mesh.triangle(t)[0]])
                    .collect();
                MetricField::PiecewiseConstant(crate::PiecewiseConstant::new(mesh, per).unwrap())
            };
            let n = 600;
            let sites: Vec<[f64; 2]> = (0..n).map(|_| [rng(&mut s), rng(&mut s)]).collect();
            let d = Diagram::new(Distance::DuWang, Domain::unit(), sites.clone(), metric).unwrap();
            let ref_lambda = RefLambda::new(d.metric());
            let inputs = DwInputs {
                sites: d.sites(),
                grid: d.grid(),
                metric: d.metric(),
                ref_lambda: &ref_lambda,
                in_range: true,
            };
            for (b, site) in sites.iter().enumerate() {
                let Some(hood) = build_dw(&inputs, b) else {
                    continue;
                };
                built += 1;
                total += hood.sites.len();
                // a box around the ball (for sampling only: `holds` decides)
                let [a, bb, c] = hood.ball.m;
                let lambda = crate::metric::lambda_min_lower(&Tensor::new(a, bb, c).unwrap());
                let half = (hood.rho / lambda).sqrt() * 1.01;
                for _ in 0..10 {
                    let p = [
                        site[0] + half * (2.0 * rng(&mut s) - 1.0),
                        site[1] + half * (2.0 * rng(&mut s) - 1.0),
                    ];
                    if !hood.holds(p) || !d.domain().contains(p) {
                        continue;
                    }
                    points += 1;
                    for w in (0..n).filter(|&w| w != b && !hood.sites.contains(&compact(w))) {
                        left_out += 1;
                        assert_eq!(d.compare(p, b, w).unwrap(), Ordering::Less, "case {case} b {b} w {w}");
                    }
                }
            }
        }
        assert!(built > 800, "{built} of 2400 sites have a neighborhood");
        assert!(
            points > 3000 && left_out > 200 * points,
            "{points} points, {left_out} exclusions"
        );
        let mean = total as f64 / built as f64;
        assert!(mean < 25.0, "lists hold {mean} sites on average");
    }

    /// The quick test claims an exclusion only where the interval test (the module
    /// docs' criterion with tight bounds) does too, on random pairs; it does claim many.
    #[test]
    fn the_quick_exclusion_implies_the_interval_one() {
        let mut s = 8u64;
        let (mut quick, mut both) = (0, 0);
        for _ in 0..20_000 {
            let th = 3.2 * rng(&mut s);
            let tb = tensor(&mut s, 10.0, th);
            let turn = 0.2 * rng(&mut s);
            let ts = tensor(&mut s, 10.0, th + turn);
            let inputs = |t: &Tensor| t.entries().map(<Approx as Scalar>::from_f64);
            let (b, p) = (
                [0.5, 0.5],
                [0.5 + 0.2 * rng(&mut s) - 0.1, 0.5 + 0.2 * rng(&mut s) - 0.1],
            );
            let (fb, fs) = (
                LsFastSite::new(b, &inputs(&tb), true),
                LsFastSite::new(p, &inputs(&ts), true),
            );
            let rho = 1e-3 * rng(&mut s);
            let xb = entries(&inputs(&tb)).unwrap();
            let xs = entries(&inputs(&ts)).unwrap();
            let ball = QuickBall {
                site: fb,
                err: 0.0,
                lambda: lambda_lower(&inputs(&tb)),
                trace: (xb[0].hi() + xb[2].hi()).next_up(),
                rho,
            };
            if quick_excluded(&ball, &fs, 0.0, lambda_lower(&inputs(&ts))) {
                quick += 1;
                let mu = mu_lower(&xs, &xb);
                let d2 = form(&xb, [0, 1].map(|k| Interval::difference(p[k], b[k]))).lo();
                // the quick bounds are weaker than these, so these must exclude too
                if mu * d2 > 2.0 * (1.0 + mu) * rho * (1.0 + 1e-12) {
                    both += 1;
                }
            }
        }
        assert!(quick > 2000, "{quick}");
        assert_eq!(quick, both);
    }
}

#[cfg(test)]
mod nearest_tests {
    use super::tests::rng;
    use crate::diagram::NearScratch;
    use crate::{Diagram, Distance, Domain, Mesh, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor};

    /// The nearest-site query through neighborhoods equals the brute-force oracle, for
    /// both distances and every mesh kind, at random points and at points on the mesh's
    /// edges (where a piecewise-constant field has several tensors), with most sites
    /// having a neighborhood.
    #[test]
    fn nearest_sites_through_neighborhoods_equal_the_brute_force_ones() {
        let mut s = 41u64;
        let mut built = 0;
        let mut total = 0;
        for case in 0..6 {
            let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 4, 4).unwrap();
            let tensors: Vec<Tensor> = mesh
                .vertices()
                .iter()
                .map(|p| {
                    let (l1, th) = (1.0 + 6.0 * rng(&mut s), 2.0 * p[0] + p[1] + 0.3 * rng(&mut s));
                    let (c, n) = (th.cos(), th.sin());
                    Tensor::new(l1 * c * c + n * n, (l1 - 1.0) * c * n, l1 * n * n + c * c).unwrap()
                })
                .collect();
            let (distance, metric) = match case % 3 {
                0 => (
                    Distance::LabelleShewchuk,
                    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap()),
                ),
                1 => (
                    Distance::DuWang,
                    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap()),
                ),
                _ => {
                    let per = (0..mesh.num_triangles())
                        .map(|t| tensors[mesh.triangle(t)[0]])
                        .collect();
                    (
                        Distance::DuWang,
                        MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, per).unwrap()),
                    )
                }
            };
            // sites off the mesh's edges (a Labelle/Shewchuk site on a jump is refused)
            let sites: Vec<[f64; 2]> = (0..400)
                .map(|_| [0.01 + 0.98 * rng(&mut s), 0.01 + 0.98 * rng(&mut s)])
                .filter(|p| p.iter().all(|x| (x * 4.0).fract() != 0.0))
                .collect();
            let d = Diagram::new(distance, Domain::unit(), sites, metric).unwrap();
            let mut scratch = NearScratch::default();
            scratch.use_hoods = true;
            let mut out = Vec::new();
            for k in 0..3000 {
                let p = match k % 3 {
                    0 => [rng(&mut s), rng(&mut s)],
                    // on a grid line, and on a diagonal edge
                    1 => [0.25 * (1 + k % 3) as f64, rng(&mut s)],
                    _ => {
                        let t = rng(&mut s) * 0.25;
                        [0.5 + t, 0.25 + t]
                    }
                };
                d.nearest_with(p, &mut scratch, &mut out);
                assert_eq!(out, d.nearest_sites_brute(p).unwrap(), "case {case} point {p:?}");
                total += 1;
            }
            built += (0..d.sites().len()).filter(|&b| d.neighborhood(b).is_some()).count();
        }
        assert!(total == 18_000 && built > 1000, "{built} neighborhoods");
    }
}
