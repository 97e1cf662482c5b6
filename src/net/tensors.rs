//! The metric at a point, for the net code: which tensors apply (closure semantics),
//! their plain `f64` values (to guide constructions only), rigorous eigenvalue bounds,
//! and rigorous enclosures of a squared distance.
//!
//! A tensor is referred to by a `u32`: [`UNIFORM`] for the field's single tensor, else
//! the index of a mesh triangle (a piecewise-constant triangle's tensor, or the
//! piecewise-linear interpolation on that triangle at the point in question).

use crate::arith::{round_down, round_up, Exact, Scalar};
use crate::error::InputError;
use crate::metric::{interpolate, lift2, MetricField, Tensor, TensorAt, TensorSource};
use rug::Rational;

/// The reference of the single tensor of a uniform field.
pub(crate) const UNIFORM: u32 = u32::MAX;

/// The tensors of the field that apply at `p`, without repeats: one for a uniform or
/// piecewise-linear field (continuous, so any closed triangle containing `p` gives the
/// same tensor), and one per distinct tensor of the closed triangles containing `p` for
/// a piecewise-constant field. Empty for a per-site field, or when `p` is outside the
/// mesh (callers check coverage first).
pub(crate) fn refs_at(metric: &MetricField, p: [f64; 2]) -> Vec<u32> {
    match metric {
        MetricField::Uniform(_) => vec![UNIFORM],
        MetricField::PerSite(_) => Vec::new(),
        MetricField::PiecewiseLinear(f) => f
            .mesh()
            .locate(p)
            .triangles()
            .first()
            .map(|&t| vec![t as u32])
            .unwrap_or_default(),
        MetricField::PiecewiseConstant(f) => {
            let mut out: Vec<u32> = Vec::new();
            for t in f.mesh().locate(p).triangles() {
                if !out.iter().any(|&s| f.tensor(s as usize) == f.tensor(t)) {
                    out.push(t as u32);
                }
            }
            out
        }
    }
}

/// Where the tensor `r` at point `at` comes from, for the exact predicates.
pub(crate) fn source(metric: &MetricField, r: u32, at: [f64; 2]) -> TensorSource {
    match metric {
        MetricField::Uniform(t) => TensorSource::Plain(*t),
        MetricField::PiecewiseConstant(f) => TensorSource::Plain(*f.tensor(r as usize)),
        MetricField::PiecewiseLinear(f) => TensorSource::Interpolated {
            corners: f.mesh().triangle_corners(r as usize),
            tensors: f.corner_tensors(r as usize),
            at,
        },
        MetricField::PerSite(_) => {
            unreachable!("per-site tensors have no field reference: this is a bug in orphanfree")
        }
    }
}

/// The entries `[a, b, c]` of a tensor in plain `f64` (an estimate: for guiding
/// constructions and sampled estimates, never for a decision).
pub(crate) fn approx_entries(src: &TensorSource) -> [f64; 3] {
    match src {
        TensorSource::Plain(t) => t.entries(),
        TensorSource::Interpolated { corners, tensors, at } => {
            let s = interpolate::<f64>(corners, tensors, &lift2(*at));
            let den = s.den.unwrap_or(1.0);
            s.n.map(|x| x / den)
        }
    }
}

/// Rigorous lower bounds of `lambda_min` of every tensor that each reference can
/// denote, computed once per field: the tensor itself, or (piecewise-linear) the
/// minimum over the triangle's corner tensors, since `lambda_min` is concave and
/// interpolation is a convex combination.
pub(crate) struct RefLambda(Vec<f64>);

impl RefLambda {
    /// The bounds of a uniform, piecewise-constant or piecewise-linear field (empty for
    /// a per-site field).
    pub fn new(metric: &MetricField) -> RefLambda {
        RefLambda(match metric {
            MetricField::Uniform(t) => vec![lambda_min_lower(t)],
            MetricField::PerSite(_) => Vec::new(),
            MetricField::PiecewiseConstant(f) => f.tensors().iter().map(lambda_min_lower).collect(),
            MetricField::PiecewiseLinear(f) => {
                let vertex: Vec<f64> = f.tensors().iter().map(lambda_min_lower).collect();
                (0..f.mesh().num_triangles())
                    .map(|t| {
                        f.mesh()
                            .triangle(t)
                            .iter()
                            .map(|&i| vertex[i])
                            .fold(f64::INFINITY, f64::min)
                    })
                    .collect()
            }
        })
    }

    /// The bound for reference `r`.
    pub fn get(&self, r: u32) -> f64 {
        if r == UNIFORM {
            self.0[0]
        } else {
            self.0[r as usize]
        }
    }
}

/// A rigorous lower bound of the smallest eigenvalue of a tensor `[a, b, c]`, tight to
/// a few ulps (tighter than [`Tensor::eigenvalue_bounds`], which uses `det / trace`).
///
/// `lambda_min = det / lambda_max` with `lambda_max = (tr + sqrt(disc)) / 2`,
/// `disc = (a - c)^2 + 4 b^2`. `det`, `tr` and `disc` are formed exactly (rationals),
/// `det` is rounded down, `tr` and `disc` up, and every later `f64` step is rounded in
/// the safe direction. Returns `0` only when the determinant underflows.
///
/// ```
/// use orphanfree::{net::lambda_min_lower, Tensor};
/// let lo = lambda_min_lower(&Tensor::new(10.0, 0.0, 1.0)?);
/// assert!(lo <= 1.0 && lo > 0.999_999_999);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn lambda_min_lower(t: &Tensor) -> f64 {
    let [a, b, c] = t.entries().map(|x| Exact::from_f64(x).0);
    let det = Rational::from(&a * &c) - Rational::from(&b * &b);
    let amc = Rational::from(&a - &c);
    let disc = Rational::from(&amc * &amc) + Rational::from(&b * &b) * 4u32;
    let trace = Rational::from(&a + &c);
    let lmax_up = ((round_up(&trace) + sqrt_up_f(round_up(&disc))).next_up() / 2.0).next_up();
    let det_lo = round_down(&det).max(0.0);
    (det_lo / lmax_up).next_down().max(0.0)
}

fn sqrt_up_f(x: f64) -> f64 {
    super::sqrt_up(x)
}

/// `n0 dx^2 + 2 n1 dx dy + n2 dy^2` in plain `f64` (an estimate).
#[inline(always)]
pub(crate) fn quad_f64(q: &[f64; 3], dx: f64, dy: f64) -> f64 {
    q[0] * dx * dx + 2.0 * q[1] * dx * dy + q[2] * dy * dy
}

/// The tensors that measure distances from each site, for packing checks: `D(v, w)`
/// uses `of[v]` under Labelle/Shewchuk (the metric at the site `v`) and `of[w]` under
/// Du/Wang (the metric at the point `w`, which is also a site). Several tensors for one
/// site means a piecewise-constant element boundary (Du/Wang): the distance is the
/// smallest of them, as in [`crate::Diagram::compare_radius`].
pub(crate) struct SiteTensors {
    /// Per site, the range of its tensors in `tensors`.
    offsets: Vec<u32>,
    tensors: Vec<TensorAt>,
    /// Per site, a rigorous lower bound of `lambda_min` over its tensors.
    pub lambda_lo: Vec<f64>,
}

impl SiteTensors {
    /// Builds the tensors of `sites` (validated: in the domain, covered by the mesh);
    /// a per-site metric (Labelle/Shewchuk only) gives site `i` its tensor `i`.
    pub fn new(metric: &MetricField, sites: &[[f64; 2]]) -> Result<SiteTensors, InputError> {
        let mut out = SiteTensors {
            offsets: vec![0],
            tensors: Vec::with_capacity(sites.len()),
            lambda_lo: Vec::with_capacity(sites.len()),
        };
        let lambda = RefLambda::new(metric);
        for (i, &s) in sites.iter().enumerate() {
            let (sources, lo): (Vec<TensorSource>, f64) = match metric {
                MetricField::PerSite(ts) => {
                    let t = ts.get(i).ok_or(InputError::TensorCount {
                        attached_to: "sites",
                        expected: sites.len(),
                        found: ts.len(),
                    })?;
                    (vec![TensorSource::Plain(*t)], lambda_min_lower(t))
                }
                _ => {
                    let refs = refs_at(metric, s);
                    assert!(!refs.is_empty(), "site outside the mesh: this is a bug in orphanfree");
                    let lo = refs.iter().map(|&r| lambda.get(r)).fold(f64::INFINITY, f64::min);
                    (refs.iter().map(|&r| source(metric, r, s)).collect(), lo)
                }
            };
            out.tensors.extend(sources.into_iter().map(TensorAt::new));
            out.offsets.push(out.tensors.len() as u32);
            out.lambda_lo.push(lo);
        }
        Ok(out)
    }

    /// The tensors of site `i`.
    pub fn of(&self, i: usize) -> &[TensorAt] {
        &self.tensors[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
}

/// A rigorous lower bound of `lambda_min` over every tensor the field takes (vertex
/// tensors bound a piecewise-linear field by concavity of `lambda_min`).
pub(crate) fn field_lambda_lo(metric: &MetricField) -> f64 {
    let tensors: &[Tensor] = match metric {
        MetricField::Uniform(t) => std::slice::from_ref(t),
        MetricField::PerSite(ts) => ts,
        MetricField::PiecewiseConstant(f) => f.tensors(),
        MetricField::PiecewiseLinear(f) => f.tensors(),
    };
    tensors.iter().map(lambda_min_lower).fold(f64::INFINITY, f64::min)
}
