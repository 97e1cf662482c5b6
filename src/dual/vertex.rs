//! Voronoi vertices with proofs (`docs/dual.md`, "Evidence").
//!
//! A Voronoi vertex of sites `(a, b, c)` is a point where the three are nearest together:
//! a common zero of `F = (g_ab, g_ac)` (`g_ab = d_b - d_a`) at which every other site is
//! farther. Two proofs are given here.
//!
//! - **A box** `X` inside the domain on which the Poincaré–Miranda theorem proves a zero
//!   of `Y F` (hence of `F`, `Y` being nonsingular) and on which every other site is
//!   proven strictly farther than one of `a, b, c` (the certificate's candidate and
//!   domination tests on `X`). `Y` is an `f64` approximation of the inverse Jacobian at
//!   an approximate vertex; it only conditions the test, which is decided by interval
//!   enclosures of `g` over `X`'s faces. This needs `F` continuous on `X`, which holds
//!   for Labelle/Shewchuk and for Du/Wang with a uniform or piecewise-linear metric, and
//!   for a piecewise-constant metric when `X` meets a single triangle.
//! - **An exact point**, when `a`, `b` and `c` share one plain tensor `Q` (a uniform
//!   metric, or equal per-site tensors): the vertex is then the rational point `p`
//!   solving `2 (b - a)^T Q p = b^T Q b - a^T Q a` and the same for `c`, and the sites
//!   nearest at `p` are decided in rational arithmetic. This also decides degenerate
//!   vertices, where four or more sites are nearest together, which no enclosure can.

use crate::arith::{round_down, round_up, Exact, Interval, Scalar};
use crate::certify::cell::Cell;
use crate::certify::centered::Centered;
use crate::certify::linear::Local;
use crate::certify::model::{Enclosures, Model};
use crate::certify::pairs::{SiftScratch, Tests};
use crate::metric::{ScaledTensor, TensorSource};
use crate::Distance;
use rug::Rational;

/// Where a proven vertex lies, in the coordinates of the diagram worked on.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Located {
    /// A box holding a common zero of `(g_ab, g_ac)`, every other site strictly farther
    /// on it.
    Box([[f64; 2]; 2]),
    /// The exact vertex.
    Exact([Rational; 2]),
}

/// A proven Voronoi vertex: the sites nearest there (three, or more at an exact
/// degenerate vertex), sorted, and where it is.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ProvenVertex {
    pub sites: Vec<usize>,
    pub located: Located,
}

/// `g_vw(p)` and its gradient in plain `f64` for models with one tensor per site or one
/// shared (the tensors' midpoints): an estimate.
fn approx_gap(enc: &Enclosures<'_>, v: usize, w: usize, p: [f64; 2]) -> (f64, [f64; 2]) {
    let part = |s: usize| {
        let q = enc.model.tensor(s).map(|x| x.mid());
        let site = enc.site(s);
        let (dx, dy) = (p[0] - site[0], p[1] - site[1]);
        let qd = [q[0] * dx + q[1] * dy, q[1] * dx + q[2] * dy];
        (dx * qd[0] + dy * qd[1], [2.0 * qd[0], 2.0 * qd[1]])
    };
    let ((dw, gw), (dv, gv)) = (part(w), part(v));
    (dw - dv, [gw[0] - gv[0], gw[1] - gv[1]])
}

/// The `f64` Jacobian of `F` at `p` (rows: `∇g_ab`, `∇g_ac`) and `F(p)`: in plain
/// `f64` for models with site tensors, else under the affine field of the first
/// triangle meeting `p` (midpoints, plain `f64`); `None` where no triangle does.
fn linearize(enc: &Enclosures<'_>, t: [usize; 3], p: [f64; 2]) -> Option<([f64; 2], [[f64; 2]; 2])> {
    if matches!(enc.model, Model::PerSite(_) | Model::Shared(_)) {
        let ((f0, g0), (f1, g1)) = (approx_gap(enc, t[0], t[1], p), approx_gap(enc, t[0], t[2], p));
        return Some(([f0, f1], [g0, g1]));
    }
    // the affine field of the first triangle holding p, in plain f64
    let cell = Cell { lo: p, hi: p, depth: 0 };
    let local = enc.local(&cell);
    let m = Affine::of(local.triangles.first()?, cell.centre().0);
    let ((f0, g0), (f1, g1)) = (m.gap(enc, t[0], t[1], p), m.gap(enc, t[0], t[2], p));
    Some(([f0, f1], [g0, g1]))
}

/// An approximate vertex of `t` by Newton's method from the centre of `start` (`f64`,
/// a choice of where to look, never a claim), accepted by `keep` (asked after each
/// round of steps, so a hopeless start stops early): `None` if it does not settle,
/// wanders far from `start`, leaves every triangle or is not kept.
pub(crate) fn approximate_vertex(
    enc: &Enclosures<'_>,
    t: [usize; 3],
    start: &Cell,
    around: Option<&Local>,
    keep: &dyn Fn([f64; 2]) -> bool,
) -> Option<[f64; 2]> {
    let (centre, _) = start.centre();
    let reach = (start.hi[0] - start.lo[0]).max(start.hi[1] - start.lo[1]);
    let far = |y: [f64; 2]| (0..2).any(|k| y[k] < start.lo[k] - reach || y[k] > start.hi[k] + reach);
    // mesh models: plain f64 steps under the first triangle's affine field around the
    // start box, then steps under the metric at the point itself
    let affine = around.and_then(|l| l.triangles.first()).map(|m| Affine::of(m, centre));
    // the affine field is exact on the whole start box when one triangle meets it
    let exact_field =
        matches!(enc.model, Model::PerSite(_) | Model::Shared(_)) || around.is_some_and(|l| l.triangles.len() == 1);
    let rounds: &[(usize, bool)] = if exact_field {
        &[(8, true)]
    } else {
        &[(8, true), (3, false)]
    };
    let mut y = centre;
    for &(steps, fast) in rounds {
        if y != centre && !keep(y) {
            return None;
        }
        for _ in 0..steps {
            let (f, j) = match (&affine, fast) {
                (Some(m), true) => {
                    let ((f0, g0), (f1, g1)) = (m.gap(enc, t[0], t[1], y), m.gap(enc, t[0], t[2], y));
                    ([f0, f1], [g0, g1])
                }
                _ => linearize(enc, t, y)?,
            };
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if !det.is_normal() {
                return None;
            }
            let step = [
                (j[1][1] * f[0] - j[0][1] * f[1]) / det,
                (j[0][0] * f[1] - j[1][0] * f[0]) / det,
            ];
            let next = [y[0] - step[0], y[1] - step[1]];
            if !(next[0].is_finite() && next[1].is_finite()) || far(next) {
                return None;
            }
            let moved = (next[0] - y[0]).abs().max((next[1] - y[1]).abs());
            y = next;
            // far below the proof boxes' size (2^-14 to 2^-40 of the distance to the sites)
            if moved <= reach * 2f64.powi(-48) {
                break;
            }
        }
    }
    keep(y).then_some(y)
}

/// Whether, by `f64` estimates at `y`, some site of `others` is clearly nearer than
/// `t[0]` (then `y` is no vertex of `t` and no proof is attempted: a choice of what to
/// try, never a claim).
pub(crate) fn clearly_not_nearest(
    enc: &Enclosures<'_>,
    t: [usize; 3],
    y: [f64; 2],
    others: &[usize],
    around: Option<&Local>,
    centre: [f64; 2],
) -> bool {
    let affine = around.and_then(|l| l.triangles.first()).map(|m| Affine::of(m, centre));
    let site_model = matches!(enc.model, Model::PerSite(_) | Model::Shared(_));
    let scale = {
        let p = enc.site(t[0]);
        let d = (p[0] - y[0]).abs() + (p[1] - y[1]).abs();
        d * d
    };
    others.iter().filter(|x| !t.contains(x)).any(|&x| {
        let g = if site_model {
            approx_gap(enc, t[0], x, y).0 / enc.model.tensor(t[0])[0].mid().abs().max(f64::MIN_POSITIVE)
        } else {
            match &affine {
                Some(m) => m.gap(enc, t[0], x, y).0 / m.q0[0].abs().max(f64::MIN_POSITIVE),
                None => return false,
            }
        };
        g < -scale * 1e-6
    })
}

/// One triangle's affine metric in plain `f64`, `Q(p) = q0 + dx (p - c)_x + dy (p - c)_y`,
/// for estimates.
struct Affine {
    c: [f64; 2],
    q0: [f64; 3],
    dx: [f64; 3],
    dy: [f64; 3],
}

impl Affine {
    /// The midpoints of one triangle's metric around `c`.
    fn of(m: &crate::certify::linear::LocalMetric, c: [f64; 2]) -> Affine {
        Affine {
            c,
            q0: m.q0.map(|x| x.mid()),
            dx: m.dx.map(|x| x.mid()),
            dy: m.dy.map(|x| x.mid()),
        }
    }

    /// The Du/Wang `g_vw(p) = f^T Q(p) (2p - v - w)` (`f = v - w`) and its gradient
    /// `2 Q(p) f + (f^T Qx s, f^T Qy s)`, `s = 2p - v - w`.
    fn gap(&self, enc: &Enclosures<'_>, v: usize, w: usize, p: [f64; 2]) -> (f64, [f64; 2]) {
        let (pv, pw) = (enc.site(v), enc.site(w));
        let f = [pv[0] - pw[0], pv[1] - pw[1]];
        let s = [2.0 * p[0] - pv[0] - pw[0], 2.0 * p[1] - pv[1] - pw[1]];
        let (ex, ey) = (p[0] - self.c[0], p[1] - self.c[1]);
        let q: [f64; 3] = [0, 1, 2].map(|k| self.q0[k] + self.dx[k] * ex + self.dy[k] * ey);
        let form = |m: &[f64; 3], a: &[f64; 2], b: &[f64; 2]| {
            m[0] * a[0] * b[0] + m[1] * (a[0] * b[1] + a[1] * b[0]) + m[2] * a[1] * b[1]
        };
        let qf = [q[0] * f[0] + q[1] * f[1], q[1] * f[0] + q[2] * f[1]];
        (
            form(&q, &f, &s),
            [
                2.0 * qf[0] + form(&self.dx, &f, &s),
                2.0 * qf[1] + form(&self.dy, &f, &s),
            ],
        )
    }
}

/// `Y F` on a face of a box: the enclosure of `y0 g_ab + y1 g_ac` over the face, from
/// the pieces' forms written around the box's centre `c` (each recentred exactly on
/// the face's centre), the union over the pieces. `None` without pieces.
fn combined_range(ab: &[Centered], ac: &[Centered], c: [f64; 2], face: &Cell, y: [f64; 2]) -> Option<Interval> {
    let (fc, h) = face.centre();
    let shift = [Interval::difference(fc[0], c[0]), Interval::difference(fc[1], c[1])];
    ab.iter()
        .zip(ac)
        .map(|(p, q)| p.scale(y[0]).add(&q.scale(y[1])).recentred(&shift).range(h))
        .reduce(|a, b| a.union(&b))
}

/// Opposite strict signs on two opposite faces.
fn opposite(a: Option<Interval>, b: Option<Interval>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => (a.is_negative() && b.is_positive()) || (a.is_positive() && b.is_negative()),
        _ => false,
    }
}

/// The Poincaré–Miranda test for `Y F` on the box `[lo, hi]`: each component has
/// opposite strict signs on a pair of opposite faces. Then `Y F`, continuous on the box,
/// has a zero in it (the theorem), and so has `F`. `ab` and `ac` are the pieces of
/// `g_ab` and `g_ac` around the box's centre `c` (valid on the whole box).
fn miranda(ab: &[Centered], ac: &[Centered], c: [f64; 2], lo: [f64; 2], hi: [f64; 2], y: [[f64; 2]; 2]) -> bool {
    let face = |a: [f64; 2], b: [f64; 2]| Cell { lo: a, hi: b, depth: 0 };
    let left = face(lo, [lo[0], hi[1]]);
    let right = face([hi[0], lo[1]], hi);
    let bottom = face(lo, [hi[0], lo[1]]);
    let top = face([lo[0], hi[1]], hi);
    let g = |f: &Cell, row: usize| combined_range(ab, ac, c, f, y[row]);
    opposite(g(&left, 0), g(&right, 0)) && opposite(g(&bottom, 1), g(&top, 1))
}

/// Whether `F` is continuous on a box whose metric is `local`: always but for a
/// piecewise-constant metric, where the box must meet a single triangle (the tensor
/// jumps across edges); a piecewise-linear box must meet some triangle.
fn continuous_on(enc: &Enclosures<'_>, local: &Local) -> bool {
    match &enc.model {
        Model::Constant(_) => local.triangles.len() == 1,
        Model::Linear(_) => !local.triangles.is_empty(),
        Model::PerSite(_) | Model::Shared(_) => true,
    }
}

/// The sites that can be nearest somewhere in `cell` and are not proven strictly
/// farther than another on all of it, from `candidates` (which must hold every site
/// that can be nearest in the cell), sorted; `local` is the metric over the cell, if
/// already known.
pub(crate) fn alive_in(
    enc: &Enclosures<'_>,
    cell: &Cell,
    candidates: &[usize],
    local: Option<&Local>,
    scratch: &mut SiftScratch,
) -> Vec<usize> {
    let (c, h) = cell.centre();
    let owned;
    let local = match local {
        Some(l) => l,
        None => {
            owned = enc.local(cell);
            &owned
        }
    };
    let (kept, _) = enc.cell_candidates(candidates, cell, local);
    let (mut alive, _) = enc.sift(kept, c, h, local, scratch, Tests::DominationOnly);
    alive.sort_unstable();
    alive
}

/// Whether every site of `candidates` but `t` is proven strictly farther than `t[0]`
/// on the whole box `c ± h` (`g_ax > 0` there, under every piece of the metric): then
/// at a common point of `t` every other candidate is strictly farther than all three.
fn others_farther(
    enc: &Enclosures<'_>,
    t: [usize; 3],
    candidates: &[usize],
    c: [f64; 2],
    h: [f64; 2],
    local: &Local,
    scratch: &mut SiftScratch,
) -> bool {
    candidates.iter().filter(|x| !t.contains(x)).all(|&x| {
        let pieces = enc.gap_pieces(t[0], x, c, h, local, &mut scratch.differences);
        !pieces.is_empty() && pieces.iter().all(|g| g.range(h).is_positive())
    })
}

/// Whether the closed box `[lo, hi]` lies in the closed domain.
fn in_domain(enc: &Enclosures<'_>, lo: [f64; 2], hi: [f64; 2]) -> bool {
    let (dlo, dhi) = (enc.diagram.domain().min(), enc.diagram.domain().max());
    (0..2).all(|k| dlo[k] <= lo[k] && hi[k] <= dhi[k])
}

/// A box around the approximate vertex `y` of `t` proven to hold a vertex (see the
/// module docs), trying a few sizes relative to the vertex's distance from its sites;
/// `candidates` must hold every site that can be nearest in a box around `y` of that
/// size (`None` for: take them from the site grid).
pub(crate) fn prove_box(
    enc: &Enclosures<'_>,
    t: [usize; 3],
    y: [f64; 2],
    candidates: Option<&[usize]>,
    scratch: &mut SiftScratch,
) -> Option<[[f64; 2]; 2]> {
    let (_, j) = linearize(enc, t, y)?;
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    if !det.is_normal() {
        return None;
    }
    let inverse = [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]];
    // Y must be nonsingular: its determinant, enclosed, excludes 0
    let iv = |x: f64| Interval::from_f64(x);
    let det_y = iv(inverse[0][0])
        .mul(&iv(inverse[1][1]))
        .sub(&iv(inverse[0][1]).mul(&iv(inverse[1][0])));
    if !(det_y.is_positive() || det_y.is_negative()) || inverse.iter().flatten().any(|x| !x.is_finite()) {
        return None;
    }
    let scale = t
        .iter()
        .map(|&s| {
            let p = enc.site(s);
            (p[0] - y[0]).abs().max((p[1] - y[1]).abs())
        })
        .fold(0.0f64, f64::max);
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    for shift in [26, 40, 14] {
        let r = scale * 2f64.powi(-shift);
        let lo = [(y[0] - r).next_down(), (y[1] - r).next_down()];
        let hi = [(y[0] + r).next_up(), (y[1] + r).next_up()];
        if !(in_domain(enc, lo, hi) && lo[0] < hi[0] && lo[1] < hi[1]) {
            continue;
        }
        let cell = Cell { lo, hi, depth: 0 };
        let (c, h) = cell.centre();
        let local = enc.local(&cell);
        if !continuous_on(enc, &local) {
            continue;
        }
        let ab = enc.gap_pieces(t[0], t[1], c, h, &local, &mut scratch.differences);
        let ac = enc.gap_pieces(t[0], t[2], c, h, &local, &mut scratch.differences);
        if !miranda(&ab, &ac, c, lo, hi, inverse) {
            continue;
        }
        let owned;
        let candidates = match candidates {
            Some(c) => c,
            None => {
                owned = enc.root_candidates(&cell, &local);
                &owned
            }
        };
        if others_farther(enc, t, candidates, c, h, &local, scratch) {
            return Some([lo, hi]);
        }
    }
    None
}

/// The one plain tensor `a`, `b` and `c` share, exactly, if they do.
fn shared_tensor(enc: &Enclosures<'_>, t: [usize; 3]) -> Option<[Rational; 3]> {
    let d = enc.diagram;
    let plain = |s: usize| match (d.distance(), d.metric()) {
        (Distance::DuWang, crate::MetricField::Uniform(q)) => Some(*q),
        (Distance::LabelleShewchuk, _) => match &d.site_tensor(s).source {
            TensorSource::Plain(q) => Some(*q),
            TensorSource::Interpolated { .. } => None,
        },
        _ => None,
    };
    let q = plain(t[0])?;
    (plain(t[1])? == q && plain(t[2])? == q).then(|| q.entries().map(exact))
}

fn exact(x: f64) -> Rational {
    Rational::from_f64(x).expect("finite inputs: this is a bug in orphanfree")
}

/// `(p - s)^T Q (p - s)` in rationals.
fn quadratic(q: &[Rational; 3], s: &[Rational; 2], p: &[Rational; 2]) -> Rational {
    let (dx, dy) = (Rational::from(&p[0] - &s[0]), Rational::from(&p[1] - &s[1]));
    let xx = Rational::from(&dx * &dx) * &q[0];
    let xy = Rational::from(&dx * &dy) * &q[1] * 2u32;
    let yy = Rational::from(&dy * &dy) * &q[2];
    xx + xy + yy
}

/// Site `s`'s squared distance at the rational point `p`, exactly: Labelle/Shewchuk
/// under its own tensor, Du/Wang under the uniform one (the only Du/Wang case that
/// reaches here).
fn exact_distance(enc: &Enclosures<'_>, s: usize, p: &[Rational; 2]) -> Rational {
    let d = enc.diagram;
    let site = d.sites()[s].map(exact);
    let q: [Rational; 3] = match (d.distance(), d.metric()) {
        (Distance::DuWang, crate::MetricField::Uniform(q)) => q.entries().map(exact),
        _ => {
            let ScaledTensor { n, den } = d.site_tensor(s).source.lift::<Exact>();
            n.map(|x| match &den {
                Some(den) => x.0 / &den.0,
                None => x.0,
            })
        }
    };
    quadratic(&q, &site, p)
}

/// The exact vertex of `t` when its sites share one plain tensor (see the module docs)
/// and it lies in the closed domain, with every site nearest there; `None` otherwise
/// (no shared tensor, collinear sites, outside the domain, or `t` not all nearest).
pub(crate) fn exact_vertex(enc: &Enclosures<'_>, t: [usize; 3]) -> Option<ProvenVertex> {
    let q = shared_tensor(enc, t)?;
    let [a, b, c] = t.map(|s| enc.site(s).map(exact));
    let qa = quadratic(&q, &[Rational::new(), Rational::new()], &a);
    let row = |s: &[Rational; 2]| {
        // 2 (s - a)^T Q p = s^T Q s - a^T Q a
        let (ex, ey) = (Rational::from(&s[0] - &a[0]), Rational::from(&s[1] - &a[1]));
        let m0 = (Rational::from(&q[0] * &ex) + Rational::from(&q[1] * &ey)) * 2u32;
        let m1 = (Rational::from(&q[1] * &ex) + Rational::from(&q[2] * &ey)) * 2u32;
        let rhs = quadratic(&q, &[Rational::new(), Rational::new()], s) - &qa;
        (m0, m1, rhs)
    };
    let ((m00, m01, r0), (m10, m11, r1)) = (row(&b), row(&c));
    let det = Rational::from(&m00 * &m11) - Rational::from(&m01 * &m10);
    if det == 0 {
        return None;
    }
    let px = (Rational::from(&r0 * &m11) - Rational::from(&m01 * &r1)) / &det;
    let py = (Rational::from(&m00 * &r1) - Rational::from(&r0 * &m10)) / &det;
    let p = [px, py];
    let (dlo, dhi) = (enc.diagram.domain().min(), enc.diagram.domain().max());
    if !(0..2).all(|k| p[k] >= dlo[k] && p[k] <= dhi[k]) {
        return None;
    }
    let lo = [round_down(&p[0]), round_down(&p[1])];
    let hi = [round_up(&p[0]), round_up(&p[1])];
    let cell = Cell { lo, hi, depth: 0 };
    let candidates = enc.root_candidates(&cell, &enc.local(&cell));
    let distances: Vec<(usize, Rational)> = candidates.iter().map(|&s| (s, exact_distance(enc, s, &p))).collect();
    let best = distances.iter().map(|(_, d)| d).min()?.clone();
    let mut sites: Vec<usize> = distances
        .into_iter()
        .filter(|(_, d)| *d == best)
        .map(|(s, _)| s)
        .collect();
    sites.sort_unstable();
    t.iter().all(|s| sites.contains(s)).then_some(ProvenVertex {
        sites,
        located: Located::Exact(p),
    })
}
