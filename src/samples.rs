//! Sample sets for the walk, the nets and the cover search.

use crate::metric::flush_to_mesh_range;
use crate::{Domain, MetricField};

/// A jittered `n x n` grid over the domain: one point uniformly at random in each cell,
/// from a fixed-seed generator (SplitMix64), so runs are reproducible. Points are
/// clamped into the closed domain, so every point is finite and in the domain for every
/// finite domain, including one wider than the largest `f64` (`[-f64::MAX, f64::MAX]`):
/// the position is interpolated without forming the overflowing width.
///
/// For a diagram with a mesh metric use [`jittered_grid_for`], whose points also lie in
/// the mesh's exact coordinate range.
///
/// ```
/// let d = orphanfree::Domain::unit();
/// let s = orphanfree::jittered_grid(&d, 10, 7);
/// assert_eq!(s.len(), 100);
/// assert!(s.iter().all(|&p| d.contains(p)));
/// assert_eq!(s, orphanfree::jittered_grid(&d, 10, 7));
/// // a domain as wide as f64 allows: still spread over the whole domain
/// let wide = orphanfree::Domain::new([-f64::MAX, -f64::MAX], [f64::MAX, f64::MAX])?;
/// let s = orphanfree::jittered_grid(&wide, 4, 1);
/// assert!(s.iter().all(|&p| wide.contains(p)));
/// assert!(s.iter().any(|p| p[0] < 0.0) && s.iter().any(|p| p[0] > 0.0));
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn jittered_grid(domain: &Domain, n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = SplitMix64(seed);
    let mut next = move || rng.next_unit();
    let (lo, hi) = (domain.min(), domain.max());
    let mut out = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let x = between(lo[0], hi[0], (i as f64 + next()) / n as f64);
            let y = between(lo[1], hi[1], (j as f64 + next()) / n as f64);
            out.push([x.clamp(lo[0], hi[0]), y.clamp(lo[1], hi[1])]);
        }
    }
    out
}

/// The point at fraction `f` (in `[0, 1]`) of `[lo, hi]`: `lo + (hi - lo) f`, or, when
/// the width overflows (then `lo < 0 < hi`), `lo (1 - f) + hi f`, whose two terms have
/// opposite signs and cannot overflow. Plain `f64`: it only places samples.
fn between(lo: f64, hi: f64, f: f64) -> f64 {
    let w = hi - lo;
    if w.is_finite() {
        lo + w * f
    } else {
        lo * (1.0 - f) + hi * f
    }
}

/// [`jittered_grid`], with every point a valid query point of a diagram over `domain`
/// with this `metric`. Without a mesh the two are the same. With a mesh (piecewise
/// constant or linear) the mesh's exact point location needs each coordinate to be 0 or
/// of magnitude between 2^-142 and 2^201 (see [`crate::Diagram::new`]), so a coordinate of
/// magnitude below 2^-142 is **flushed to 0**. The point stays in the domain: the
/// domain's corners are in that range (which [`crate::Diagram::new`] requires), so a
/// domain holding such a coordinate spans 0 in that axis. Flushed points are an
/// `n x n`-sample artefact of domains that straddle 0 at scales near 2^-142; the other
/// points are unchanged.
///
/// ```
/// use orphanfree::{jittered_grid_for, Diagram, Distance, Domain, Mesh, MetricField, PiecewiseConstant, Tensor};
/// let (lo, hi) = ([-1e-40, -1e-40], [3e-40, 3e-40]);
/// let mesh = Mesh::grid(lo, hi, 1, 1)?;
/// let field = PiecewiseConstant::new(mesh, vec![Tensor::identity(); 2])?;
/// let d = Diagram::new(Distance::DuWang, Domain::new(lo, hi)?, vec![[0.0, 0.0]], MetricField::PiecewiseConstant(field))?;
/// let samples = jittered_grid_for(d.domain(), d.metric(), 64, 1);
/// // jittered_grid alone places some coordinates below 2^-142; none is left here
/// assert!(samples.iter().all(|&p| d.check_point(|| "sample".into(), p).is_ok()));
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn jittered_grid_for(domain: &Domain, metric: &MetricField, n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut points = jittered_grid(domain, n, seed);
    if metric.mesh().is_some() {
        for p in &mut points {
            *p = flush_to_mesh_range(*p);
        }
    }
    points
}

/// The SplitMix64 generator (Steele, Lea and Flood), for reproducible jitter and
/// sampling: uniform numbers in `[0, 1)` with 53 random bits.
#[derive(Clone, Debug)]
pub(crate) struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next number in `[0, 1)`.
    pub fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}
