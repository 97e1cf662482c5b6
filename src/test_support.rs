//! Random inputs for the unit tests: the crate's one linear congruential generator
//! (Knuth's MMIX constants), so every unit test's fixed inputs come from the same
//! sequence definition.

use crate::metric::Tensor;

/// The size fields of the mesher bench (shock, boundary layer, graded) and their
/// piecewise-linear background metric.
#[cfg(feature = "io")]
#[path = "../benches/data/fields.rs"]
#[allow(dead_code)]
pub(crate) mod fields;

/// The vertices of an MMG2D mesh of `benches/data` (`shock`, `layer`, `graded`) under
/// the metric it was adapted to.
#[cfg(feature = "io")]
pub(crate) fn mesher_vertices(name: &str, field: fields::SizeField, distance: crate::Distance) -> crate::Diagram {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("benches/data/{name}_mmg.mesh"));
    let sites = crate::io::medit::read_mesh(path).unwrap().vertices().to_vec();
    crate::Diagram::new(distance, crate::Domain::unit(), sites, fields::background(field)).unwrap()
}

/// Advances `state` by one step of the generator and returns it.
pub(crate) fn lcg_next(state: &mut u64) -> u64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    *state
}

/// A uniform value in `[0, 1)` from the next step (its top 53 bits).
pub(crate) fn lcg_unit(state: &mut u64) -> f64 {
    (lcg_next(state) >> 11) as f64 / (1u64 << 53) as f64
}

/// The generator as a value.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// A uniform value in `[0, 1)`.
    pub(crate) fn next_unit(&mut self) -> f64 {
        lcg_unit(&mut self.0)
    }
}

/// A tensor with eigenvalues in `[1, 1 + ratio]` and `[1, 2]`, times `scale`, rotated
/// at random.
pub(crate) fn random_tensor(rng: &mut Lcg, ratio: f64, scale: f64) -> Tensor {
    let (l1, l2, th) = (
        1.0 + ratio * rng.next_unit(),
        1.0 + rng.next_unit(),
        3.2 * rng.next_unit(),
    );
    let (c, s) = (th.cos(), th.sin());
    Tensor::new(
        scale * (l1 * c * c + l2 * s * s),
        scale * ((l1 - l2) * c * s),
        scale * (l1 * s * s + l2 * c * c),
    )
    .unwrap()
}

/// A Du/Wang diagram of `n x n` jittered sites in the unit square under a
/// piecewise-linear metric of anisotropy 30 whose axes turn across the square (on a 4 x 4
/// grid mesh): many of its regions are not star-shaped, so the certificate's pairs fail
/// often.
pub(crate) fn turning_du_wang(n: usize) -> crate::Diagram {
    use crate::metric::{Mesh, MetricField, PiecewiseLinear};
    let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 4, 4).unwrap();
    let tensors = mesh
        .vertices()
        .iter()
        .map(|p| {
            let (s, c) = (3.0 * p[0] + 2.0 * p[1]).sin_cos();
            let (a, b) = (900.0, 1.0);
            Tensor::new(a * c * c + b * s * s, (a - b) * c * s, a * s * s + b * c * c).unwrap()
        })
        .collect();
    let metric = MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap());
    let k = n as f64;
    let sites = (0..n * n)
        .map(|i| {
            let (x, y) = ((i % n) as f64, (i / n) as f64);
            [
                (x + 0.5 + 0.3 * (1.7 * y + x).sin()) / k,
                (y + 0.5 + 0.3 * (2.3 * x).cos()) / k,
            ]
        })
        .collect();
    crate::Diagram::new(crate::Distance::DuWang, crate::Domain::unit(), sites, metric).unwrap()
}
