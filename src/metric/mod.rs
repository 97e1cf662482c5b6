//! Tensors, metric fields and the mesh they live on.

mod field;
mod mesh;
mod tensor;

pub use field::{
    interpolate, lift2, orient, MetricField, PiecewiseConstant, PiecewiseLinear, ScaledTensor, TensorAt, TensorSource,
};
pub(crate) use mesh::{check_mesh_range, flush_to_mesh_range, orientation};
pub use mesh::{Location, Mesh};
pub use tensor::{static_magnitude, Tensor, MAX_STATIC_ENTRY};
