//! Random inputs for the predicates' unit tests (the predicates layer sits below
//! `samples`, so it has its own generator).

use crate::metric::Tensor;

/// A linear congruential generator.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// A uniform value in `[0, 1)`.
    pub(crate) fn next_unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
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
