//! The certificate's enclosures for Du/Wang with a piecewise-linear metric.
//!
//! On a mesh triangle `T` the metric is affine, `Q(p) = Q(c) + δx Qx + δy Qy` with
//! `p = c + δ`, and exact algebra with `Q(c)`, `Qx`, `Qy` gives each polynomial on the
//! whole cell under `T`'s affine extension. Where an interval tensor stands for the metric
//! ([`LocalMetric::q`]) it encloses `Q_T(p)` for the points `p` of the cell inside `T`:
//! the affine range over the cell's part inside `T`'s bounding box, intersected with the
//! hull of `T`'s corner tensors. The certificate
//! evaluates every quantity under each triangle that meets the cell and requires the
//! conditions under all of them. Inside `T` that is exact, and on an edge the one-sided
//! derivatives of both sides are covered (`docs/certificate.md`, sections 2 and 4).
//!
//! With `f = v - w`, `g_vw(p) = f^T Q(p) (2p - v - w)` (the `p^T Q(p) p` terms cancel)
//! and
//!
//! ```text
//! ∇g_vw(p)·u = 2 u^T Q(p) f + u_x f^T Qx (2p - v - w) + u_y f^T Qy (2p - v - w),
//! ```
//!
//! which the radial criterion needs for `u = p - v` and, with the sign flipped, for
//! `u = p - w`.

use super::centered::Centered;
use crate::arith::{Interval, Scalar};
use crate::index::compact;
use crate::metric::{lift2, orient, PiecewiseConstant, PiecewiseLinear, Tensor};
use crate::predicates::triangle_meets_box;

fn add2(a: &[Interval; 2], b: &[Interval; 2]) -> [Interval; 2] {
    [a[0].add(&b[0]), a[1].add(&b[1])]
}

/// One triangle's field: corner data, and the constant derivatives `Qx`, `Qy`.
struct Element {
    corners: [[f64; 2]; 3],
    tensors: [[Interval; 3]; 3],
    /// Entrywise, the hull of the three corner tensors: at a point of the triangle the
    /// field is a convex combination of them, so it lies in the hull.
    hull: [Interval; 3],
    dx: [Interval; 3],
    dy: [Interval; 3],
    lo: [f64; 2],
    hi: [f64; 2],
}

/// The metric under one triangle over one cell.
#[derive(Clone, Copy)]
pub(crate) struct LocalMetric {
    /// Encloses `Q_T(p)` for `p` in the part of the cell inside `T`: every point of the
    /// cell lies in some triangle meeting it, so the union over those encloses the
    /// metric at every point of the cell. (The affine extension's range over the whole
    /// cell, intersected with the hull of `T`'s corner tensors.)
    pub q: [Interval; 3],
    /// Encloses `Q_T(c)` at the cell's centre `c`.
    pub q0: [Interval; 3],
    /// `∂Q/∂x` on `T`.
    pub dx: [Interval; 3],
    /// `∂Q/∂y` on `T`.
    pub dy: [Interval; 3],
}

/// The metric over one cell: under each triangle meeting it, and the union of those.
pub(crate) struct Local {
    /// The metric under each triangle meeting the cell.
    pub triangles: Vec<LocalMetric>,
    /// Every field of it the union of the triangles' (none when no triangle meets the
    /// cell). Each quantity built from it by interval operations encloses the quantity
    /// under every triangle, so a claim it proves holds under each of them.
    pub union: Option<LocalMetric>,
}

impl Local {
    /// No triangles (models with one tensor per site, or one shared).
    pub fn none() -> Local {
        Local {
            triangles: Vec::new(),
            union: None,
        }
    }

    fn new(triangles: Vec<LocalMetric>) -> Local {
        let join = |x: [Interval; 3], y: &[Interval; 3]| [0, 1, 2].map(|k| x[k].union(&y[k]));
        let union = triangles.split_first().map(|(first, rest)| {
            rest.iter().fold(
                LocalMetric {
                    q: first.q,
                    q0: first.q0,
                    dx: first.dx,
                    dy: first.dy,
                },
                |u, l| LocalMetric {
                    q: join(u.q, &l.q),
                    q0: join(u.q0, &l.q0),
                    dx: join(u.dx, &l.dx),
                    dy: join(u.dy, &l.dy),
                },
            )
        });
        Local { triangles, union }
    }
}

/// Triangles bucketed by bounding box, with their interval data.
pub(crate) struct LinearModel {
    elements: Vec<Element>,
    min: [f64; 2],
    cell: [f64; 2],
    dims: [usize; 2],
    buckets: Vec<Vec<u32>>,
}

impl LinearModel {
    /// Prepares the field's triangles over the domain box `[min, max]`.
    pub fn new(field: &PiecewiseLinear, min: [f64; 2], max: [f64; 2]) -> LinearModel {
        let mesh = field.mesh();
        LinearModel::from_elements(
            (0..mesh.num_triangles()).map(|t| (mesh.triangle_corners(t), field.corner_tensors(t))),
            min,
            max,
        )
    }

    /// Prepares a piecewise-constant field: each triangle's tensor at all three corners
    /// (so `Qx`, `Qy` enclose zero).
    pub fn constant(field: &PiecewiseConstant, min: [f64; 2], max: [f64; 2]) -> LinearModel {
        let mesh = field.mesh();
        LinearModel::from_elements(
            (0..mesh.num_triangles()).map(|t| (mesh.triangle_corners(t), [*field.tensor(t); 3])),
            min,
            max,
        )
    }

    fn from_elements(
        source: impl Iterator<Item = ([[f64; 2]; 3], [Tensor; 3])>,
        min: [f64; 2],
        max: [f64; 2],
    ) -> LinearModel {
        let elements: Vec<Element> = source
            .map(|(corners, corner_tensors)| {
                let tensors = corner_tensors.map(|q| q.lift::<Interval>());
                let [a, b, c] = corners.map(lift2::<Interval>);
                let den = orient(&a, &b, &c);
                // ∂λ_i/∂x, ∂λ_i/∂y of the barycentric coordinates (times den)
                let gx = [b[1].sub(&c[1]), c[1].sub(&a[1]), a[1].sub(&b[1])];
                let gy = [c[0].sub(&b[0]), a[0].sub(&c[0]), b[0].sub(&a[0])];
                let combine = |g: &[Interval; 3]| {
                    [0, 1, 2].map(|k| {
                        g[0].mul(&tensors[0][k])
                            .add(&g[1].mul(&tensors[1][k]))
                            .add(&g[2].mul(&tensors[2][k]))
                            .div_positive(&den)
                    })
                };
                let lo = [0, 1].map(|k| corners[0][k].min(corners[1][k]).min(corners[2][k]));
                let hi = [0, 1].map(|k| corners[0][k].max(corners[1][k]).max(corners[2][k]));
                let hull = [0, 1, 2].map(|k| tensors[0][k].union(&tensors[1][k]).union(&tensors[2][k]));
                Element {
                    corners,
                    dx: combine(&gx),
                    dy: combine(&gy),
                    hull,
                    tensors,
                    lo,
                    hi,
                }
            })
            .collect();
        let n = (elements.len() as f64).sqrt().ceil().max(1.0) as usize;
        let dims = [n.min(2048), n.min(2048)];
        let cell = [0, 1].map(|k| ((max[k] - min[k]) / dims[k] as f64).max(f64::MIN_POSITIVE));
        let mut model = LinearModel {
            elements,
            min,
            cell,
            dims,
            buckets: vec![Vec::new(); dims[0] * dims[1]],
        };
        for t in 0..model.elements.len() {
            let (lo, hi) = (model.elements[t].lo, model.elements[t].hi);
            let (a, b) = (model.bucket(lo), model.bucket(hi));
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    model.buckets[y * dims[0] + x].push(compact(t));
                }
            }
        }
        model
    }

    fn bucket(&self, p: [f64; 2]) -> [usize; 2] {
        [0, 1].map(|k| {
            let x = ((p[k] - self.min[k]) / self.cell[k]).floor();
            if x.is_nan() || x < 0.0 {
                0
            } else {
                (x as usize).min(self.dims[k] - 1)
            }
        })
    }

    /// Every triangle that meets the closed box `[lo, hi]`, decided exactly. The buckets
    /// only propose: [`LinearModel::bucket`] is monotone in each coordinate (a rounded
    /// subtraction, a division by a positive constant and `floor` all are), so a triangle
    /// whose bounding box overlaps the box sits in a bucket the box's range visits.
    fn meeting(&self, lo: [f64; 2], hi: [f64; 2]) -> Vec<usize> {
        let (a, b) = (self.bucket(lo), self.bucket(hi));
        let mut out = Vec::new();
        for y in a[1]..=b[1] {
            for x in a[0]..=b[0] {
                for &t in &self.buckets[y * self.dims[0] + x] {
                    let e = &self.elements[t as usize];
                    if triangle_meets_box(&e.corners, lo, hi) {
                        out.push(t as usize);
                    }
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The metric under each triangle meeting the cell `[lo, hi]`, around its centre `c`.
    pub fn local(&self, lo: [f64; 2], hi: [f64; 2], c: [f64; 2]) -> Local {
        let triangles = self
            .meeting(lo, hi)
            .into_iter()
            .map(|t| {
                let e = &self.elements[t];
                // from the first corner along the field's gradient: Q(c) = Q(a) + Qx (c -
                // a)_x + Qy (c - a)_y, exactly, with every term enclosed
                let (ux, uy) = (
                    Interval::difference(c[0], e.corners[0][0]),
                    Interval::difference(c[1], e.corners[0][1]),
                );
                let q0 = [0, 1, 2].map(|k| e.tensors[0][k].add(&e.dx[k].mul(&ux)).add(&e.dy[k].mul(&uy)));
                // the part of the cell inside the triangle lies in the part of the cell
                // inside the triangle's bounding box: the affine field over that box,
                // whose extension over the whole cell can go far out of the triangle's
                // range (even negative) when the cell is much larger than the triangle;
                // the hull of the corners holds there too
                let offset = |k: usize| {
                    let (from, to) = (lo[k].max(e.lo[k]), hi[k].min(e.hi[k]));
                    Interval::new(
                        Interval::difference(from, c[k]).lo(),
                        Interval::difference(to, c[k]).hi(),
                    )
                };
                let (ox, oy) = (offset(0), offset(1));
                let q = [0, 1, 2].map(|k| {
                    q0[k]
                        .add(&e.dx[k].mul(&ox))
                        .add(&e.dy[k].mul(&oy))
                        .intersection(&e.hull[k])
                });
                LocalMetric {
                    q,
                    q0,
                    dx: e.dx,
                    dy: e.dy,
                }
            })
            .collect();
        Local::new(triangles)
    }
}

/// `Q v` for a symmetric interval tensor.
pub(crate) fn apply(q: &[Interval; 3], v: &[Interval; 2]) -> [Interval; 2] {
    [
        q[0].mul(&v[0]).add(&q[1].mul(&v[1])),
        q[1].mul(&v[0]).add(&q[2].mul(&v[1])),
    ]
}

/// `a·b` for interval vectors.
pub(crate) fn dot(a: &[Interval; 2], b: &[Interval; 2]) -> Interval {
    a[0].mul(&b[0]).add(&a[1].mul(&b[1]))
}

/// `g_vw` under one triangle's affine field as a centred form around the cell centre `c`
/// (exact algebra: the form equals `g_vw` under `T`'s affine extension everywhere), with
/// `a = c - w`, `b = c - v`, `f = v - w`.
///
/// With `p = c + δ`, `Q(p) = Q0 + δx Qx + δy Qy` and `2p - v - w = M0 + 2δ`, `M0 = a + b`:
///
/// ```text
/// g = f^T Q0 M0 + (2 Q0 f + (f^T Qx M0, f^T Qy M0))·δ
///     + 2 δx (Qx f)·δ + 2 δy (Qy f)·δ
/// ```
///
/// so `K2 = [[2 (Qx f)_x, (Qx f)_y + (Qy f)_x], [., 2 (Qy f)_y]]`.
pub(crate) fn gap_form(m: &LocalMetric, a: &[Interval; 2], b: &[Interval; 2], f: &[Interval; 2]) -> Centered {
    let m0 = add2(a, b);
    let q0f = apply(&m.q0, f);
    let (qxf, qyf) = (apply(&m.dx, f), apply(&m.dy, f));
    Centered::new(
        dot(&q0f, &m0),
        [
            q0f[0].double().add(&dot(&qxf, &m0)),
            q0f[1].double().add(&dot(&qyf, &m0)),
        ],
        [qxf[0].double(), qxf[1].add(&qyf[0]), qyf[1].double()],
    )
}

#[cfg(test)]
mod tests {
    use super::LinearModel;
    use crate::arith::{Exact, Interval};
    use crate::metric::{lift2, Location, Mesh, PiecewiseLinear, Tensor};
    use crate::test_support::Lcg;
    use rug::Rational;

    fn contains(i: &Interval, x: &Rational) -> bool {
        Rational::from_f64(i.lo()).is_some_and(|lo| lo <= *x) && Rational::from_f64(i.hi()).is_some_and(|hi| hi >= *x)
    }

    /// A field like a shock's: sizes 100 times finer along `x = 0.5`, growing quickly
    /// away from it, with axes that turn, on a 6 x 6 grid mesh.
    fn shock_like() -> PiecewiseLinear {
        let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 6, 6).unwrap();
        let tensors = mesh
            .vertices()
            .iter()
            .map(|p| {
                let across = 1e4 * (-30.0 * (p[0] - 0.5).abs()).exp() + 1.0;
                let (s, c) = (2.0 * p[1]).sin_cos();
                let (a, b) = (across, 1.0);
                Tensor::new(a * c * c + b * s * s, (a - b) * c * s, a * s * s + b * c * c).unwrap()
            })
            .collect();
        PiecewiseLinear::new(mesh, tensors).unwrap()
    }

    /// Each triangle's interval tensor over a cell encloses the exact metric at every
    /// point of the cell inside that triangle (checked exactly at random points, on
    /// cells from the whole domain down to 2^-8 of it), and on cells much larger than
    /// the triangles it stays positive on the diagonal, where the affine extension over
    /// the whole cell goes negative.
    #[test]
    fn a_triangles_tensor_over_a_cell_encloses_the_metric_where_the_triangle_is() {
        let field = shock_like();
        let model = LinearModel::new(&field, [0.0, 0.0], [1.0, 1.0]);
        let mut rng = Lcg(5);
        let mut checked = 0;
        for round in 0..200 {
            let side = 2f64.powi(-(round % 9));
            let lo = [rng.next_unit() * (1.0 - side), rng.next_unit() * (1.0 - side)];
            let hi = [lo[0] + side, lo[1] + side];
            let c = [0.5 * lo[0] + 0.5 * hi[0], 0.5 * lo[1] + 0.5 * hi[1]];
            let local = model.local(lo, hi, c);
            let ids = model.meeting(lo, hi);
            assert_eq!(ids.len(), local.triangles.len());
            if side == 1.0 {
                for l in &local.triangles {
                    assert!(l.q[0].lo() > 0.0 && l.q[2].lo() > 0.0, "{:?}", l.q);
                }
            }
            for _ in 0..20 {
                let p = [lo[0] + side * rng.next_unit(), lo[1] + side * rng.next_unit()];
                let holding = match field.mesh().locate(p) {
                    Location::Triangle(t) => vec![t],
                    Location::Edge(ts) | Location::Vertex(ts) => ts,
                    Location::Outside => unreachable!("the mesh covers the square"),
                };
                for t in holding {
                    let k = ids
                        .binary_search(&t)
                        .expect("a triangle holding a point of the cell meets it");
                    let exact = field.at::<Exact>(t, &lift2::<Exact>(p));
                    let den = exact.den.map_or(Rational::from(1), |d| d.0);
                    for (entry, q) in exact.n.iter().zip(&local.triangles[k].q) {
                        let value = Rational::from(&entry.0 / &den);
                        assert!(contains(q, &value), "{q:?} misses {value} at {p:?} in triangle {t}");
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
    }
}
