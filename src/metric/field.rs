//! Metric fields: uniform, per-site, piecewise-constant and piecewise-linear.

use super::poly::{lift2, orient};
use super::{Location, Mesh, Tensor};
use crate::arith::Scalar;
use crate::error::InputError;

/// A tensor as an exact expression `n / den`, with `den > 0` proven (or absent,
/// meaning 1). Interpolated tensors carry the barycentric denominator `2 area(T)` here
/// instead of dividing by it, so every predicate stays a polynomial.
#[derive(Clone, Debug)]
pub struct ScaledTensor<T> {
    /// The numerator entries `[a, b, c]`.
    pub n: [T; 3],
    /// The positive denominator; `None` is 1.
    pub den: Option<T>,
}

impl<T: Scalar> ScaledTensor<T> {
    /// A tensor with denominator 1.
    #[inline(always)]
    pub fn plain(t: &Tensor) -> Self {
        ScaledTensor { n: t.lift(), den: None }
    }
}

/// The piecewise-linear tensor at `p` on the counter-clockwise triangle `corners`, scaled
/// by `2 area`: `n = sum_i lambda_i(p) Q_i` with `lambda_i` the orientation
/// determinants (affine in `p`, so `p` may lie outside the triangle: the formula is the
/// affine extension), `den = orient(corners)`.
pub fn interpolate<T: Scalar>(corners: &[[f64; 2]; 3], tensors: &[Tensor; 3], p: &[T; 2]) -> ScaledTensor<T> {
    interpolate_lifted(&corners.map(lift2::<T>), &tensors.map(|t| t.lift::<T>()), p)
}

/// [`interpolate`] with the corners and their tensors' entries already lifted.
pub fn interpolate_lifted<T: Scalar>(corners: &[[T; 2]; 3], q: &[[T; 3]; 3], p: &[T; 2]) -> ScaledTensor<T> {
    let [a, b, c] = corners;
    let lambda = [orient(p, b, c), orient(a, p, c), orient(a, b, p)];
    let entry = |k: usize| {
        lambda[0]
            .mul(&q[0][k])
            .add(&lambda[1].mul(&q[1][k]))
            .add(&lambda[2].mul(&q[2][k]))
    };
    ScaledTensor {
        n: [entry(0), entry(1), entry(2)],
        den: Some(orient(a, b, c)),
    }
}

/// A piecewise-constant metric: one tensor per triangle. On a shared edge or vertex
/// every adjacent triangle's tensor applies (closure semantics).
#[derive(Clone, Debug)]
pub struct PiecewiseConstant {
    mesh: Mesh,
    tensors: Vec<Tensor>,
}

/// A piecewise-linear metric: one tensor per mesh vertex, interpolated component-wise
/// with barycentric coordinates (a convex combination of positive definite matrices is
/// positive definite, and the field is continuous).
#[derive(Clone, Debug)]
pub struct PiecewiseLinear {
    mesh: Mesh,
    tensors: Vec<Tensor>,
}

impl PiecewiseConstant {
    /// One tensor per triangle of `mesh`, in triangle order.
    pub fn new(mesh: Mesh, tensors: Vec<Tensor>) -> Result<Self, InputError> {
        if tensors.len() != mesh.num_triangles() {
            return Err(InputError::TensorCount {
                attached_to: "triangles",
                expected: mesh.num_triangles(),
                found: tensors.len(),
            });
        }
        Ok(PiecewiseConstant { mesh, tensors })
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The tensor of triangle `t`.
    pub fn tensor(&self, t: usize) -> &Tensor {
        &self.tensors[t]
    }

    /// All tensors, by triangle.
    pub fn tensors(&self) -> &[Tensor] {
        &self.tensors
    }
}

impl PiecewiseLinear {
    /// One tensor per vertex of `mesh`, in vertex order.
    pub fn new(mesh: Mesh, tensors: Vec<Tensor>) -> Result<Self, InputError> {
        if tensors.len() != mesh.vertices().len() {
            return Err(InputError::TensorCount {
                attached_to: "vertices",
                expected: mesh.vertices().len(),
                found: tensors.len(),
            });
        }
        Ok(PiecewiseLinear { mesh, tensors })
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The vertex tensors of triangle `t`, counter-clockwise like its corners.
    pub fn corner_tensors(&self, t: usize) -> [Tensor; 3] {
        self.mesh.triangle(t).map(|i| self.tensors[i])
    }

    /// Triangle `t` with its corner tensors.
    pub fn element(&self, t: usize) -> LinearElement {
        LinearElement {
            corners: self.mesh.triangle_corners(t),
            tensors: self.corner_tensors(t),
        }
    }

    /// All tensors, by vertex.
    pub fn tensors(&self) -> &[Tensor] {
        &self.tensors
    }

    /// The tensor at `p` as an exact expression on triangle `t` (whose closure must
    /// contain `p` for this to be the metric at `p`).
    pub fn at<T: Scalar>(&self, t: usize, p: &[T; 2]) -> ScaledTensor<T> {
        interpolate(&self.mesh.triangle_corners(t), &self.corner_tensors(t), p)
    }
}

/// A field of metric tensors over the domain.
#[derive(Clone, Debug)]
pub enum MetricField {
    /// The same tensor everywhere.
    Uniform(Tensor),
    /// One tensor per site (Labelle/Shewchuk only).
    PerSite(Vec<Tensor>),
    /// One tensor per triangle.
    PiecewiseConstant(PiecewiseConstant),
    /// One tensor per vertex, interpolated.
    PiecewiseLinear(PiecewiseLinear),
}

impl MetricField {
    /// The mesh of a mesh-based field.
    pub fn mesh(&self) -> Option<&Mesh> {
        match self {
            MetricField::PiecewiseConstant(f) => Some(f.mesh()),
            MetricField::PiecewiseLinear(f) => Some(f.mesh()),
            _ => None,
        }
    }

    /// Where `p` lies on the field's mesh (`None` for mesh-free fields).
    pub fn locate(&self, p: [f64; 2]) -> Option<Location> {
        self.mesh().map(|m| m.locate(p))
    }
}

/// Where a tensor used by a predicate comes from: a plain input tensor, or the
/// piecewise-linear interpolation at an input point on a given triangle. It can be
/// lifted to any number type, so the exact stage recomputes it from the inputs.
#[derive(Clone, Debug)]
pub enum TensorSource {
    /// An input tensor.
    Plain(Tensor),
    /// The interpolated tensor at `at` on a triangle of a piecewise-linear field.
    Interpolated {
        /// The triangle.
        element: LinearElement,
        /// The point.
        at: [f64; 2],
    },
}

/// One triangle of a piecewise-linear field: its corners and their tensors, from which
/// the tensor at any point (the affine extension of the triangle's field) is an exact
/// expression over any number type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearElement {
    /// Counter-clockwise corners.
    pub corners: [[f64; 2]; 3],
    /// Their tensors.
    pub tensors: [Tensor; 3],
}

impl LinearElement {
    /// The tensor at `p` as an exact expression over `T` (see [`interpolate`]).
    pub fn at<T: Scalar>(&self, p: &[T; 2]) -> ScaledTensor<T> {
        interpolate(&self.corners, &self.tensors, p)
    }
}

impl TensorSource {
    /// The tensor as an exact expression over `T`.
    pub fn lift<T: Scalar>(&self) -> ScaledTensor<T> {
        match self {
            TensorSource::Plain(t) => ScaledTensor::plain(t),
            TensorSource::Interpolated { element, at } => element.at(&lift2(*at)),
        }
    }
}

/// A tensor ready for predicates: its source plus the cached filter-stage value.
#[derive(Clone, Debug)]
pub struct TensorAt {
    /// The filter-stage expression, computed once.
    pub fast: ScaledTensor<crate::arith::Approx>,
    /// How to recompute it exactly.
    pub source: TensorSource,
    /// For a plain tensor admitting the static filter, `max(a, c) + |b|` rounded up.
    pub static_magnitude: Option<f64>,
}

impl TensorAt {
    /// Prepares a source.
    pub fn new(source: TensorSource) -> Self {
        let static_magnitude = match &source {
            TensorSource::Plain(t) => super::tensor::static_magnitude(t),
            TensorSource::Interpolated { .. } => None,
        };
        TensorAt {
            fast: source.lift(),
            source,
            static_magnitude,
        }
    }

    /// The exact expression.
    pub fn exact(&self) -> ScaledTensor<crate::arith::Exact> {
        self.source.lift()
    }
}
