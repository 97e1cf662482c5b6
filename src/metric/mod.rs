//! Tensors, metric fields and the mesh they live on, and the metric at a point.

mod at_point;
mod field;
mod mesh;
mod poly;
mod tensor;

pub(crate) use at_point::{approx_entries, site_entries, triangle_lambda_lo, RefLambda, TensorRef};
pub use field::{
    interpolate, interpolate_lifted, LinearElement, MetricField, PiecewiseConstant, PiecewiseLinear, ScaledTensor,
    TensorAt, TensorSource,
};
pub use mesh::{check_mesh_range, flush_to_mesh_range, MAX_MESH_COORDINATE, MIN_MESH_COORDINATE};
pub(crate) use mesh::{orientation, LocateHint};
pub use mesh::{Location, Mesh};
pub use poly::{lift2, orient};
pub use tensor::{lambda_max_upper, lambda_min_lower, static_magnitude, Tensor, MAX_STATIC_ENTRY};
