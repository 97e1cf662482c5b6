//! The three metrics of the MMG2D vertex sets in this directory, from the formulas
//! `mmg_inputs.py` wrote their background meshes with: `shock`, `layer` and `graded`,
//! each interpolated on a 64 x 64 grid of the unit square. Shared by the `mesher_output`
//! benchmark and the tests that certify those vertex sets.

use orphanfree::metric::{Mesh, MetricField, PiecewiseLinear, Tensor};

/// A metric given by a formula.
pub type SizeField = fn([f64; 2]) -> Tensor;

/// The tensor with size `hn` along the unit normal `(nx, ny)` and `ht` across it.
fn sized(hn: f64, ht: f64, nx: f64, ny: f64) -> Tensor {
    let (a, b) = (1.0 / (hn * hn), 1.0 / (ht * ht));
    Tensor::new(a * nx * nx + b * ny * ny, (a - b) * nx * ny, a * ny * ny + b * nx * nx).unwrap()
}

/// Sizes 0.0005 across the curve `x = 0.5 + 0.15 sin(2 pi y)` and 0.05 along it, the
/// size across growing to 0.05 over about 0.01.
pub fn shock(p: [f64; 2]) -> Tensor {
    let (x, y) = (p[0], p[1]);
    let tau = std::f64::consts::TAU;
    let f = x - 0.5 - 0.15 * (tau * y).sin();
    let (gx, gy): (f64, f64) = (1.0, -0.15 * tau * (tau * y).cos());
    let g = gx.hypot(gy);
    let hn = 0.0005 + (0.05 - 0.0005) * (1.0 - (-(f.abs() / g) / 0.01).exp());
    sized(hn, 0.05, gx / g, gy / g)
}

/// Sizes 0.0005 across a boundary layer at `y = 0`, growing to 0.05 at `y = 0.2`, and
/// 0.05 along it.
pub fn layer(p: [f64; 2]) -> Tensor {
    let hn = 0.0005 + (0.05 - 0.0005) * (p[1] / 0.2).min(1.0);
    sized(hn, 0.05, 0.0, 1.0)
}

/// Isotropic: 0.002 at (0.3, 0.4), growing to 0.05 at distance 0.5.
#[allow(dead_code)]
pub fn graded(p: [f64; 2]) -> Tensor {
    let r = (p[0] - 0.3).hypot(p[1] - 0.4);
    let h = 0.002 + (0.05 - 0.002) * (r / 0.5).min(1.0);
    sized(h, h, 1.0, 0.0)
}

/// `f` interpolated on the 64 x 64 grid mesh of the unit square.
pub fn background(f: SizeField) -> MetricField {
    let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 64, 64).unwrap();
    let tensors = mesh.vertices().iter().map(|&p| f(p)).collect();
    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
}
