//! Sample sets for the walk.

use crate::Domain;

/// A jittered `n x n` grid over the domain: one point uniformly at random in each cell,
/// from a fixed-seed generator (SplitMix64), so runs are reproducible. Points are
/// clamped into the closed domain.
///
/// ```
/// let d = orphanfree::Domain::unit();
/// let s = orphanfree::jittered_grid(&d, 10, 7);
/// assert_eq!(s.len(), 100);
/// assert!(s.iter().all(|&p| d.contains(p)));
/// assert_eq!(s, orphanfree::jittered_grid(&d, 10, 7));
/// ```
pub fn jittered_grid(domain: &Domain, n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut state = seed;
    let mut next = move || {
        // SplitMix64
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    };
    let (lo, hi) = (domain.min(), domain.max());
    let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
    let mut out = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let x = lo[0] + w * ((i as f64 + next()) / n as f64);
            let y = lo[1] + h * ((j as f64 + next()) / n as f64);
            out.push([x.clamp(lo[0], hi[0]), y.clamp(lo[1], hi[1])]);
        }
    }
    out
}
