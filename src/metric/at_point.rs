//! The metric at a point, for the diagram and the net code alike: which tensors of a
//! field apply at `p` (closure semantics), where each comes from (a [`TensorSource`],
//! so the exact stage can rebuild it from the inputs), its plain `f64` value (to guide
//! constructions only), its entries as filter inputs ([`site_entries`], for the
//! Labelle/Shewchuk filters and the site neighborhoods), and rigorous lower bounds of the
//! smallest eigenvalue per tensor and over the whole field.

use super::{
    lambda_max_upper, lambda_min_lower, lift2, Location, MetricField, PiecewiseLinear, Tensor, TensorAt, TensorSource,
};
use crate::arith::Approx;
use crate::error::InputError;
use crate::index::compact;

/// Which tensor of a field applies: the single tensor of a uniform field, or the one a
/// mesh triangle gives (a piecewise-constant triangle's tensor, or the piecewise-linear
/// interpolation on that triangle at the point in question).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TensorRef {
    /// The tensor of a uniform field.
    Uniform,
    /// The tensor mesh triangle `t` gives.
    Triangle(u32),
}

impl MetricField {
    /// The tensors of the field that apply at `p`, without repeats: one for a uniform or
    /// piecewise-linear field (continuous, so any closed triangle containing `p` gives
    /// the same tensor; the lowest-numbered is used), and one per distinct tensor of the
    /// closed triangles containing `p` for a piecewise-constant field (the
    /// lowest-numbered triangle of each, in increasing order). Empty for a per-site
    /// field, or when `p` is outside the mesh (callers check coverage first).
    pub(crate) fn refs_at(&self, p: [f64; 2]) -> Vec<TensorRef> {
        let mut out = Vec::new();
        self.for_each_ref_at(p, |r| out.push(r));
        out
    }

    /// Calls `f` with each of [`MetricField::refs_at`], in order, without collecting them.
    pub(crate) fn for_each_ref_at(&self, p: [f64; 2], f: impl FnMut(TensorRef)) {
        let location = self.mesh().map(|m| m.locate(p));
        self.for_each_ref_located(location.as_ref(), f)
    }

    /// [`MetricField::for_each_ref_at`] for a point whose location on the field's mesh is
    /// already known (`location` is [`crate::Mesh::locate`]'s answer at that point; `None` for
    /// a field without a mesh): the references depend on the point only through it.
    pub(crate) fn for_each_ref_located(&self, location: Option<&Location>, mut f: impl FnMut(TensorRef)) {
        let triangles = || location.map(Location::triangles).unwrap_or_default();
        match self {
            MetricField::Uniform(_) => f(TensorRef::Uniform),
            MetricField::PerSite(_) => {}
            MetricField::PiecewiseLinear(_) => {
                let first = match location {
                    // the common case, without building a list
                    Some(Location::Triangle(t)) => Some(*t),
                    _ => triangles().first().copied(),
                };
                if let Some(t) = first {
                    f(TensorRef::Triangle(compact(t)));
                }
            }
            MetricField::PiecewiseConstant(field) => {
                let triangles = triangles();
                for (k, &t) in triangles.iter().enumerate() {
                    // a tensor an earlier triangle has is already given
                    if !triangles[..k].iter().any(|&s| field.tensor(s) == field.tensor(t)) {
                        f(TensorRef::Triangle(compact(t)));
                    }
                }
            }
        }
    }

    /// Where the tensor `r` at the point `at` comes from, for the exact predicates.
    pub(crate) fn source_at(&self, r: TensorRef, at: [f64; 2]) -> TensorSource {
        match self {
            MetricField::Uniform(t) => TensorSource::Plain(*t),
            MetricField::PiecewiseConstant(f) => TensorSource::Plain(*f.tensor(triangle(r))),
            MetricField::PiecewiseLinear(f) => TensorSource::Interpolated {
                element: f.element(triangle(r)),
                at,
            },
            MetricField::PerSite(_) => {
                unreachable!("per-site tensors have no field reference: this is a bug in orphanfree")
            }
        }
    }

    /// The Labelle/Shewchuk metric of site `i` at `s` (in the domain, covered by the
    /// mesh): the per-site tensor `i` (the caller checked there is one per site), or the
    /// one tensor the field takes at `s`. Errors
    /// when `s` lies on a boundary between piecewise-constant triangles with different
    /// tensors, where the site's metric is ambiguous.
    pub(crate) fn site_source(&self, i: usize, s: [f64; 2]) -> Result<TensorSource, InputError> {
        if let MetricField::PerSite(ts) = self {
            return Ok(TensorSource::Plain(ts[i]));
        }
        match self.refs_at(s)[..] {
            [r] => Ok(self.source_at(r, s)),
            [] => panic!("site {i} outside the mesh: this is a bug in orphanfree"),
            _ => Err(InputError::AmbiguousSiteMetric {
                site: i,
                triangles: self.locate(s).map(|l| l.triangles()).unwrap_or_default(),
            }),
        }
    }

    /// The first tensor that applies at `p` ([`MetricField::refs_at`]) in plain `f64`
    /// ([`approx_entries`], an estimate); `None` for a per-site field or outside the mesh.
    pub(crate) fn approx_at(&self, p: [f64; 2]) -> Option<[f64; 3]> {
        let r = *self.refs_at(p).first()?;
        Some(approx_entries(&self.source_at(r, p)))
    }

    /// Rigorous bounds `(lo, hi)` on the eigenvalues of every tensor the field can take
    /// ([`Tensor::eigenvalue_bounds`] of each input tensor: interpolation is a convex
    /// combination, and `lambda_min` is concave and `lambda_max` convex, so vertex
    /// tensors bound a piecewise-linear field).
    pub fn eigenvalue_bounds(&self) -> (f64, f64) {
        self.input_tensors()
            .iter()
            .map(Tensor::eigenvalue_bounds)
            .fold((f64::INFINITY, 0.0), |(lo, hi), (l, h)| (lo.min(l), hi.max(h)))
    }

    /// The largest diagonal entry `Q[axis][axis]` over the input tensors: every tensor
    /// the field takes has its entry at most this (an interpolated entry is a convex
    /// combination of its corners'). Plain `f64`, for sizing constructions.
    pub(crate) fn max_diagonal(&self, axis: usize) -> f64 {
        self.input_tensors()
            .iter()
            .map(|t| t.entries()[2 * axis])
            .fold(0.0, f64::max)
    }

    fn input_tensors(&self) -> &[Tensor] {
        match self {
            MetricField::Uniform(t) => std::slice::from_ref(t),
            MetricField::PerSite(ts) => ts,
            MetricField::PiecewiseConstant(f) => f.tensors(),
            MetricField::PiecewiseLinear(f) => f.tensors(),
        }
    }
}

/// The triangle of a mesh field's reference.
fn triangle(r: TensorRef) -> usize {
    match r {
        TensorRef::Triangle(t) => t as usize,
        TensorRef::Uniform => unreachable!("a mesh field's tensor is a triangle's: this is a bug in orphanfree"),
    }
}

/// The entries `[a, b, c]` of a tensor in plain `f64` (an estimate: for guiding
/// constructions and sampled estimates, never for a decision).
pub(crate) fn approx_entries(src: &TensorSource) -> [f64; 3] {
    match src {
        TensorSource::Plain(t) => t.entries(),
        TensorSource::Interpolated { element, at } => {
            let s = element.at::<f64>(&lift2(*at));
            let den = s.den.unwrap_or(1.0);
            s.n.map(|x| x / den)
        }
    }
}

/// A tensor's entries `[a, b, c]` as filter inputs: exact for a plain input tensor; for
/// an interpolated one `N / den`, an `f64` within a few ulps of the exact rational
/// entry ([`Approx::within_ulps`]), from the filter's enclosures of `N` and `den`, or
/// from the exact rationals when those are too loose. Lets filters skip the
/// interpolation's denominator.
pub(crate) fn site_entries(t: &TensorAt) -> [Approx; 3] {
    if let TensorSource::Plain(t) = &t.source {
        return t.entries().map(<Approx as crate::arith::Scalar>::from_f64);
    }
    let den = t.fast.den.map_or(Some((1.0, 1.0)), |d| d.lower().zip(d.upper()));
    let fast = |n: &Approx| -> Option<Approx> {
        // X = N / den lies in [lo, hi], so within (hi - lo) / ulp(x) ulps of any x there
        let (dl, dh) = den.filter(|&(dl, _)| dl > 0.0)?;
        let (nl, nh) = (n.lower()?, n.upper()?);
        let lo = (nl / dl).min(nl / dh).next_down();
        let hi = (nh / dl).max(nh / dh).next_up();
        let x = lo;
        let ulp = x.abs().next_up() - x.abs();
        let ulps = ((hi - lo).next_up() / ulp).next_up().ceil();
        (x.is_normal() && ulps.is_finite() && ulps <= 1024.0).then(|| Approx::within_ulps(x, ulps as u32))
    };
    let entries = t.fast.n.each_ref().map(fast);
    if let [Some(a), Some(b), Some(c)] = entries {
        return [a, b, c];
    }
    let e = t.exact();
    e.n.map(|n| {
        let value = match &e.den {
            Some(d) => rug::Rational::from(&n.0 / &d.0),
            None => n.0,
        };
        let x = value.to_f64();
        Approx::within_ulps(x, u32::from(value != x))
    })
}

/// Rigorous bounds of the eigenvalues of every tensor that each reference can denote,
/// computed once per field.
#[derive(Clone, Debug)]
pub(crate) struct RefLambda {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl RefLambda {
    /// The bounds of a uniform, piecewise-constant or piecewise-linear field (empty for
    /// a per-site field): [`lambda_min_lower`] and [`lambda_max_upper`] of the tensor
    /// itself, or per piecewise-linear triangle [`triangle_lambda_lo`] and
    /// [`triangle_lambda_hi`].
    pub fn new(metric: &MetricField) -> RefLambda {
        let each = |ts: &[Tensor]| -> (Vec<f64>, Vec<f64>) {
            (
                ts.iter().map(lambda_min_lower).collect(),
                ts.iter().map(lambda_max_upper).collect(),
            )
        };
        let (lo, hi) = match metric {
            MetricField::Uniform(t) => each(std::slice::from_ref(t)),
            MetricField::PerSite(_) => (Vec::new(), Vec::new()),
            MetricField::PiecewiseConstant(f) => each(f.tensors()),
            MetricField::PiecewiseLinear(f) => (triangle_lambda_lo(f), triangle_lambda_hi(f)),
        };
        RefLambda { lo, hi }
    }

    /// The lower bound for reference `r`.
    pub fn get(&self, r: TensorRef) -> f64 {
        self.bounds(r).0
    }

    /// The bounds `(lo, hi)` for reference `r`.
    pub fn bounds(&self, r: TensorRef) -> (f64, f64) {
        let i = match r {
            TensorRef::Uniform => 0,
            TensorRef::Triangle(t) => t as usize,
        };
        (self.lo[i], self.hi[i])
    }
}

/// Per triangle, a rigorous lower bound of `lambda_min` over the triangle's closure:
/// the minimum of [`lambda_min_lower`] over its corner tensors, since `lambda_min` is
/// concave and interpolation is a convex combination.
pub(crate) fn triangle_lambda_lo(field: &PiecewiseLinear) -> Vec<f64> {
    per_triangle(field, lambda_min_lower, f64::INFINITY, f64::min)
}

/// Per triangle, a rigorous upper bound of `lambda_max` over the triangle's closure:
/// the maximum of [`lambda_max_upper`] over its corner tensors (`lambda_max` is convex).
pub(crate) fn triangle_lambda_hi(field: &PiecewiseLinear) -> Vec<f64> {
    per_triangle(field, lambda_max_upper, 0.0, f64::max)
}

fn per_triangle(field: &PiecewiseLinear, bound: fn(&Tensor) -> f64, start: f64, pick: fn(f64, f64) -> f64) -> Vec<f64> {
    let vertex: Vec<f64> = field.tensors().iter().map(bound).collect();
    (0..field.mesh().num_triangles())
        .map(|t| field.mesh().triangle(t).iter().map(|&i| vertex[i]).fold(start, pick))
        .collect()
}
