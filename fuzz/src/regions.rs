//! An exact oracle of a diagram's regions and of a certificate's evidence, in rationals,
//! written from the README ("Input format" and the witness contract of "The walk")
//! rather than from the library's predicates: the metric at a point, distances, who owns
//! a point, whether a witness or an orphan point holds.
//!
//! - Labelle/Shewchuk: `d_s(p) = (p - s)^T Q_s (p - s)`, with `Q_s` the tensor at the
//!   site (per site, uniform, the site's triangle's, or the piecewise-linear
//!   interpolation at the site).
//! - Du/Wang: `d_s(p) = (p - s)^T Q_p (p - s)`, where every tensor that applies at `p`
//!   gives a view: the uniform tensor, or the tensor of each closed mesh triangle holding
//!   `p` (for a piecewise-linear field, the barycentric interpolation on that triangle).
//! - `p` belongs to `R_v` when `v` is nearest under at least one view (regions are
//!   closed). A witness holds when its point is a valid query point owned by its site,
//!   `t` is in `[0, 1]`, and at `p = v + t (q - v)` under every view the site named for
//!   that view (its `per_triangle` entry, else `competitor`) is strictly closer than `v`.

use crate::exact::{in_triangle, rpoint, InTriangle, RPoint};
use orphanfree::certify::{Orphan, Witness};
use orphanfree::{Diagram, Distance, MetricField, Tensor};
use rug::Rational;

/// A tensor `[a, b, c]` with rational entries.
pub type RTensor = [Rational; 3];

fn rtensor(t: &Tensor) -> RTensor {
    t.entries()
        .map(|x| Rational::from_f64(x).expect("tensor entries are finite"))
}

/// A tensor that applies at a point: the triangle it belongs to (`None` for a uniform
/// field) and its value there.
#[derive(Clone, Debug)]
pub struct View {
    /// The mesh triangle, if any.
    pub triangle: Option<usize>,
    /// The tensor at the point.
    pub tensor: RTensor,
}

/// Whether the rational `p` lies in the closed bounding box of the `f64` points `c`
/// (compared exactly, before any corner is made a rational).
fn in_box(c: &[[f64; 2]; 3], p: &RPoint) -> bool {
    (0..2).all(|k| {
        let lo = c.iter().map(|q| q[k]).fold(f64::INFINITY, f64::min);
        let hi = c.iter().map(|q| q[k]).fold(f64::NEG_INFINITY, f64::max);
        p[k] >= lo && p[k] <= hi
    })
}

/// The closed mesh triangles holding `p`, in increasing order.
fn holding(mesh: &orphanfree::Mesh, p: &RPoint) -> Vec<usize> {
    (0..mesh.num_triangles())
        .filter(|&t| {
            let c = mesh.triangle_corners(t);
            in_box(&c, p) && in_triangle(&c.map(rpoint), p) != InTriangle::Outside
        })
        .collect()
}

/// The piecewise-linear interpolation on triangle `t` at `p`: `sum_i lambda_i T_i`, with
/// `lambda_i` the ratio of the area of `p` and the edge opposite corner `i` to the
/// triangle's.
fn interpolate(f: &orphanfree::PiecewiseLinear, t: usize, p: &RPoint) -> RTensor {
    let mesh = f.mesh();
    let ids = mesh.triangle(t);
    let c = ids.map(|i| rpoint(mesh.vertices()[i]));
    let area = |a: &RPoint, b: &RPoint, q: &RPoint| {
        Rational::from(&b[0] - &a[0]) * Rational::from(&q[1] - &a[1])
            - Rational::from(&b[1] - &a[1]) * Rational::from(&q[0] - &a[0])
    };
    let total = area(&c[0], &c[1], &c[2]);
    let mut out: RTensor = [Rational::new(), Rational::new(), Rational::new()];
    for i in 0..3 {
        let lambda = area(&c[(i + 1) % 3], &c[(i + 2) % 3], p) / &total;
        let ti = rtensor(&f.tensors()[ids[i]]);
        for k in 0..3 {
            out[k] += Rational::from(&lambda * &ti[k]);
        }
    }
    out
}

/// The tensors that apply at `p` (Du/Wang); empty outside the mesh.
pub fn views_at(d: &Diagram, p: &RPoint) -> Vec<View> {
    match d.metric() {
        MetricField::Uniform(u) => vec![View {
            triangle: None,
            tensor: rtensor(u),
        }],
        MetricField::PerSite(_) => panic!("a per-site metric has no tensor at a point"),
        MetricField::PiecewiseConstant(f) => holding(f.mesh(), p)
            .into_iter()
            .map(|t| View {
                triangle: Some(t),
                tensor: rtensor(f.tensor(t)),
            })
            .collect(),
        MetricField::PiecewiseLinear(f) => holding(f.mesh(), p)
            .into_iter()
            .map(|t| View {
                triangle: Some(t),
                tensor: interpolate(f, t, p),
            })
            .collect(),
    }
}

/// The Labelle/Shewchuk tensor of site `s`.
pub fn site_tensor(d: &Diagram, s: usize) -> RTensor {
    let site = rpoint(d.sites()[s]);
    match d.metric() {
        MetricField::PerSite(ts) => rtensor(&ts[s]),
        MetricField::Uniform(u) => rtensor(u),
        // an accepted diagram has no site between different tensors: any view will do
        _ => views_at(d, &site).swap_remove(0).tensor,
    }
}

/// `(p - s)^T M (p - s)`.
pub fn quadratic(m: &RTensor, s: &RPoint, p: &RPoint) -> Rational {
    let (x, y) = (Rational::from(&p[0] - &s[0]), Rational::from(&p[1] - &s[1]));
    let xy = Rational::from(&x * &y);
    (&m[0] * x.square()) + (&m[1] * xy) * 2u32 + (&m[2] * y.square())
}

/// A diagram as the oracle reads it: its sites as rationals and, under
/// Labelle/Shewchuk, each site's tensor, found once (a check that evaluates many points
/// of one diagram would otherwise locate every site in the mesh at each point).
pub struct Oracle<'a> {
    d: &'a Diagram,
    sites: Vec<RPoint>,
    /// Per site under Labelle/Shewchuk; empty under Du/Wang.
    site_tensors: Vec<RTensor>,
}

impl<'a> Oracle<'a> {
    /// The oracle of `d`.
    pub fn new(d: &'a Diagram) -> Self {
        let sites = d.sites().iter().map(|&s| rpoint(s)).collect();
        let site_tensors = match d.distance() {
            Distance::LabelleShewchuk => (0..d.sites().len()).map(|s| site_tensor(d, s)).collect(),
            Distance::DuWang => Vec::new(),
        };
        Oracle { d, sites, site_tensors }
    }

    /// The distances of the sites `which` to `p` under each view, in that order
    /// (Labelle/Shewchuk: one view, each site under its own tensor). Empty when no
    /// tensor applies at `p`.
    pub fn distances_of(&self, p: &RPoint, which: &[usize]) -> Vec<(Option<usize>, Vec<Rational>)> {
        match self.d.distance() {
            Distance::LabelleShewchuk => {
                let ds = which
                    .iter()
                    .map(|&s| quadratic(&self.site_tensors[s], &self.sites[s], p))
                    .collect();
                vec![(None, ds)]
            }
            Distance::DuWang => views_at(self.d, p)
                .into_iter()
                .map(|v| {
                    let ds = which.iter().map(|&s| quadratic(&v.tensor, &self.sites[s], p)).collect();
                    (v.triangle, ds)
                })
                .collect(),
        }
    }

    /// The distances of every site to `p` under each view.
    pub fn distances(&self, p: &RPoint) -> Vec<(Option<usize>, Vec<Rational>)> {
        let all: Vec<usize> = (0..self.sites.len()).collect();
        self.distances_of(p, &all)
    }
}

/// The distances of every site to `p` under each view (Labelle/Shewchuk: one view, each
/// site under its own tensor). Empty when no tensor applies at `p`.
pub fn distances(d: &Diagram, p: &RPoint) -> Vec<(Option<usize>, Vec<Rational>)> {
    Oracle::new(d).distances(p)
}

/// Whether `q` is a valid query point: finite, in the closed domain and, with a mesh, in
/// the range where point location is exact (README, "Input format").
pub fn valid_point(d: &Diagram, q: [f64; 2]) -> bool {
    q.iter().all(|x| x.is_finite())
        && d.domain().contains(q)
        && (d.metric().mesh().is_none() || q.iter().all(|&x| crate::mesh::in_range(x)))
}

/// Whether site `v` owns the valid query point `q`: nearest under at least one view.
pub fn owns(d: &Diagram, v: usize, q: [f64; 2]) -> bool {
    distances(d, &rpoint(q))
        .iter()
        .any(|(_, ds)| ds.iter().all(|x| *x >= ds[v]))
}

/// Whether a witness holds for `d` (see the module docs), with the library's
/// documented extra rules: every index names a site, no named site is the witness's
/// site, and each `per_triangle` entry names a triangle whose tensor applies at `p`,
/// once.
pub fn witness_holds(d: &Diagram, w: &Witness) -> bool {
    let n = d.sites().len();
    let named: Vec<usize> = std::iter::once(w.competitor)
        .chain(w.per_triangle.iter().map(|c| c.competitor))
        .collect();
    if w.site >= n || named.iter().any(|&c| c >= n || c == w.site) {
        return false;
    }
    if !valid_point(d, w.point) || !owns(d, w.site, w.point) {
        return false;
    }
    let t = match &w.t_exact {
        Some(r) => r.clone(),
        None => match Rational::from_f64(w.t) {
            Some(t) => t,
            None => return false,
        },
    };
    if !(Rational::new()..=Rational::from(1)).contains(&t) {
        return false;
    }
    let (v, q) = (rpoint(d.sites()[w.site]), rpoint(w.point));
    let p: RPoint = [0, 1].map(|k| Rational::from(&q[k] - &v[k]) * &t + &v[k]);
    let views = distances(d, &p);
    if views.is_empty() {
        return false;
    }
    for (k, c) in w.per_triangle.iter().enumerate() {
        let applies = views.iter().any(|(tri, _)| *tri == Some(c.triangle));
        if !applies || w.per_triangle[..k].iter().any(|e| e.triangle == c.triangle) {
            return false;
        }
    }
    views.iter().all(|(tri, ds)| {
        let named = w
            .per_triangle
            .iter()
            .find(|c| Some(c.triangle) == *tri)
            .map_or(w.competitor, |c| c.competitor);
        ds[named] < ds[w.site]
    })
}

/// Whether an orphan's point is a valid query point in its site's closed region (all a
/// certificate check can verify of an orphan).
pub fn orphan_holds(d: &Diagram, o: &Orphan) -> bool {
    o.site < d.sites().len() && valid_point(d, o.point) && owns(d, o.site, o.point)
}
