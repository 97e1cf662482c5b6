//! The metric shared by the benchmarks.

use orphanfree::{Mesh, MetricField, PiecewiseLinear, Tensor};

/// A smooth piecewise-linear metric on a `k x k` grid mesh of the unit square: tensors
/// with eigenvalues 1 and up to 10 (the ratio grows with `y`), axes rotating slowly.
/// `k = 32` gives the 2048-triangle field the README's numbers use.
pub fn smooth_pl(k: usize) -> MetricField {
    let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], k, k).unwrap();
    let tensors = mesh
        .vertices()
        .iter()
        .map(|p| {
            let th = 1.5 * p[0] + 0.7 * p[1];
            let (l1, l2) = (1.0 + 9.0 * p[1], 1.0);
            let (c, s) = (th.cos(), th.sin());
            Tensor::new(l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c).unwrap()
        })
        .collect();
    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
}
