//! Random inputs for the unit tests: the crate's one linear congruential generator
//! (Knuth's MMIX constants), so every unit test's fixed inputs come from the same
//! sequence definition.

use crate::metric::Tensor;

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
