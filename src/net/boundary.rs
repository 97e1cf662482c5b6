//! Boundary-conforming nets: the mode of [`NetBuilder`] that starts the net with the
//! domain's corners and a net of each side (`sides.rs`), then grows the interior with
//! all of them as seeds. What changes in the guarantees is documented on
//! [`NetBuilder::boundary`].

use super::area::metric_balls;
use super::run;
use super::sides::SideNets;
use super::{Net, NetBuilder, NetError, StopAt};
use crate::diagram::check_distinct;
use crate::error::InputError;

/// The boundary mode of [`NetBuilder::boundary`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    /// The side spacing over the interior radius: every gap between consecutive sites
    /// of a side is at most `side_ratio * eps`, both ways. Finite and positive; the
    /// default 0.5 keeps the boundary sites denser than the interior ones, so that the
    /// Voronoi vertices next to the boundary lie inside the box.
    pub side_ratio: f64,
}

impl Default for Boundary {
    /// `side_ratio` 0.5.
    fn default() -> Self {
        Boundary { side_ratio: 0.5 }
    }
}

/// The boundary sites of a boundary-conforming net: the first `count` of
/// [`Net::sites`], in the order [`NetBuilder::boundary`] gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundarySites {
    /// How many there are, the four corners included.
    pub count: usize,
    /// The side ratio the net was built with.
    pub side_ratio: f64,
    /// A rigorous upper bound of the largest gap between consecutive sites of a side,
    /// both ways (`max(D(a, b), D(b, a))` enclosed and square-rooted upward); at most
    /// about `side_ratio * eps`, which the gaps meet exactly.
    pub side_gap: f64,
    /// How many times the net was built: the side radius is set before a build and
    /// checked after it, and lowered for another build when a gap exceeds
    /// `side_ratio * eps` (see [`NetBuilder::boundary`]).
    pub builds: usize,
}

/// Greedy nets have `n` about `A / (KAPPA eps^2)` sites, `A` the metric area: a cover
/// needs `n pi eps^2 >= A`, and a packing at `eps` has disjoint balls of radius
/// `eps / 2`, so `n pi eps^2 / 4 <= A` up to the boundary; `KAPPA = pi / 2` is the
/// geometric mean of the two bounds' `pi` and `pi / 4`. (Measured on uniform metrics,
/// 50 to 20,000 sites: 1.4 to 1.9.) It only sets the first side radius for
/// `StopAt::Count`; the check after the build corrects it.
const KAPPA: f64 = std::f64::consts::FRAC_PI_2;

/// The first side radius for `StopAt::Count` is bisected (in `log`) until its bracket
/// is this narrow: the side nets change only when a gap crosses the radius (halving
/// leaves gaps between half the radius and the radius), so a finer radius would
/// hardly change them.
const RADIUS_BRACKET: f64 = 1.0 + 1.0 / 64.0;

impl NetBuilder<'_> {
    /// Builds a boundary-conforming net: the domain box's four corners, then along each
    /// side a farthest-point net of that side, then the interior net as without a
    /// boundary, with all of those (and then the seeds) as seeds. For a mesher: the
    /// dual of the net must cover the box, which needs boundary sites close enough that
    /// the Voronoi vertices next to the boundary lie in it.
    ///
    /// # The sides
    ///
    /// Each side is a one-dimensional net (`sides.rs`): candidates exactly on the side
    /// (`x == xmin` exactly on the left side), starting from its two corners; a gap
    /// between consecutive sites `a`, `b` is split by the candidate between them that
    /// maximises `min(D(a, c), D(b, c))`, until every gap has `D(a, b) <= r` and
    /// `D(b, a) <= r`, decided exactly. The distance is the builder's, the site first
    /// as everywhere: the metric at `a` for `D(a, b)` under Labelle/Shewchuk, at `b`
    /// under Du/Wang. Both directions are required, so the guarantee does not depend on
    /// which end is the site.
    ///
    /// The side radius `r` is `side_ratio` times the interior radius, which is not known
    /// before the interior is built:
    ///
    /// - `StopAt::Eps(e)`: first `r = side_ratio * e`.
    /// - `StopAt::Count(n)`: the `n` sites are shared between the boundary and the
    ///   interior. `r` is first the solution of `n - seeds = B(r) + A / (KAPPA (r /
    ///   side_ratio)^2)`, with `B(r)` the exact number of boundary sites of side radius
    ///   `r` and the second term an estimate of the interior sites at radius `r /
    ///   side_ratio` from the metric area `A` (`KAPPA = pi / 2`, between the cover and
    ///   packing bounds), bisected in `log r`.
    ///
    /// After each build, every gap is checked exactly against `side_ratio * eps`
    /// (rounded down). If one exceeds it, the net is built again with `r` just below the
    /// smallest such gap (but not below `side_ratio * eps`), which splits exactly the
    /// gaps that exceeded it ([`BoundarySites::builds`] counts the builds). Each
    /// rebuild adds boundary sites (the side candidates are kept while they are fine
    /// enough, and the refinement at a smaller radius splits every gap it split at a
    /// larger one), so this ends; one to three builds are usual. The sides are not
    /// coarsened again after a pass: coarsening them to `side_ratio * eps` gives the
    /// interior more sites, hence a smaller `eps`, and on every net measured (uniform
    /// and smooth piecewise-linear metrics, 200 to 20,000 sites, both distances) the
    /// coarser net failed the check, at the cost of a build.
    ///
    /// In one dimension the farthest-point rule halves: on a side of uniform metric
    /// every gap is the side's length over a power of two. So the realized gaps lie
    /// between about half of `side_ratio * eps` and `side_ratio * eps`, and a small
    /// `StopAt::Count` can leave most sites on the boundary: with `n = 200`, a uniform
    /// metric of side lengths 2 and 1 in the metric and the default ratio, the sides
    /// need 96 sites at gap 1/16 (then `eps` is about 0.1, so the ratio would be 0.6)
    /// or 192 at gap 1/32, and the net has 192.
    ///
    /// # The order of the sites
    ///
    /// [`Net::sites`] starts with the boundary sites ([`BoundarySites::count`] of them):
    /// the corners `(xmin, ymin)`, `(xmax, ymin)`, `(xmax, ymax)`, `(xmin, ymax)`, then
    /// the sites strictly inside each side, counter-clockwise: bottom (increasing `x`),
    /// right (increasing `y`), top (decreasing `x`), left (decreasing `y`). The seeds
    /// follow, then the interior sites in insertion order.
    ///
    /// # What the result guarantees
    ///
    /// Everything [`NetBuilder`] documents, with these changes:
    ///
    /// - Sides: every corner is a site, every other boundary site lies exactly on its
    ///   side, and every gap between consecutive sites of a side is at most
    ///   `side_ratio * eps` both ways, decided exactly ([`BoundarySites::side_gap`] is
    ///   a rigorous upper bound of the largest).
    /// - `eps` is, as always, a rigorous upper bound of the cover radius over the
    ///   candidates, which now include the side candidates.
    /// - `packing` is decided over every pair except two boundary sites, which are
    ///   closer than `eps` by design (`side_ratio < 1`). Each interior site was the
    ///   farthest candidate when it was inserted, so it is packed against the boundary
    ///   sites exactly as against the other sites, with the same extension past exact
    ///   ties. The boundary sites count as seeds: a violating pair of a boundary site
    ///   and a seed, or of two seeds, is reported as [`super::Packing::Violated`], since
    ///   no insertion fixes it. So the sites are not an asymmetric eps-net of the
    ///   paper's Definition 1 (and the theorems do not apply); the certificate proves
    ///   or refutes the diagram directly.
    /// - The count includes the boundary sites, so `StopAt::Count(n)` gives more than
    ///   `n` sites also when the boundary sites and seeds are more than `n` (at least
    ///   the four corners).
    /// - `history` has `+inf` for the boundary sites and seeds but the last (they are
    ///   placed lazily, see `pending.rs`; the greedy choices are those of placing them
    ///   first).
    /// - The nets of growing counts are not prefixes of one sequence (the side radius
    ///   depends on the count), which [`NetBuilder::smallest_accepted`] takes into
    ///   account.
    ///
    /// # Known limits
    ///
    /// The sides only bound the gaps. Under a uniform metric that keeps every Voronoi
    /// vertex in the box away from the corners (an interior site is at least the cover
    /// radius from every other site, so gaps below `sqrt(2)` times it suffice), and
    /// measured nets of 100 to 5000 sites had all of them in the box for side ratios up
    /// to 1.4. At a corner whose angle in the metric is acute, the triangle of the
    /// corner and the first site of each side has its circumcentre outside when the two
    /// first gaps `a`, `b` have `b < a cos(angle)`, and halving leaves `b / a` anywhere
    /// between 1/2 and 2 (README, "Boundary-conforming nets"). And boundary cells are
    /// thinner than interior ones, so where the metric varies across their depth a small
    /// net can fail the certificate where one without a boundary passes.
    ///
    /// Errors, besides [`NetBuilder::build`]'s: a side ratio that is not finite and
    /// positive ([`NetError::BadSideRatio`]); under Labelle/Shewchuk a corner on a
    /// boundary between different piecewise-constant tensors
    /// ([`NetError::AmbiguousCorner`]); a seed at a boundary site
    /// ([`NetError::SeedOnBoundary`]); a side that cannot be refined to its radius
    /// ([`NetError::SideUnrefinable`], for a radius below the resolution of the side
    /// candidates, such as `StopAt::Eps(0)`); more boundary sites and seeds than
    /// [`NetBuilder::max_sites`].
    ///
    /// ```
    /// use orphanfree::net::{Boundary, Candidates, NetBuilder, StopAt};
    /// use orphanfree::{Distance, Domain, MetricField, Tensor};
    /// let metric = MetricField::Uniform(Tensor::new(4.0, 1.0, 1.0)?);
    /// let net = NetBuilder::new(Distance::LabelleShewchuk, Domain::unit(), &metric)
    ///     .boundary(Boundary::default())
    ///     .stop(StopAt::Count(200))
    ///     .build()?;
    /// let boundary = net.boundary.unwrap();
    /// assert_eq!(&net.sites[..4], &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    /// assert!(net.sites[4..boundary.count].iter().all(|p| p[0] == 0.0 || p[0] == 1.0 || p[1] == 0.0 || p[1] == 1.0));
    /// assert!(boundary.side_gap <= 0.5 * net.eps * (1.0 + 1e-12));
    /// assert!(net.count >= 200 && net.packing.holds());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn boundary(mut self, boundary: Boundary) -> Self {
        self.boundary = Some(boundary);
        self
    }

    /// Under Labelle/Shewchuk with a piecewise-constant field, a corner on a boundary
    /// between different tensors cannot be a site.
    pub(super) fn check_corners(&self) -> Result<(), NetError> {
        if self.boundary.is_none() {
            return Ok(());
        }
        for (corner, at) in corners(self).into_iter().enumerate() {
            if let Err(InputError::AmbiguousSiteMetric { triangles, .. }) = self.check_site(corner, at) {
                return Err(NetError::AmbiguousCorner { corner, at, triangles });
            }
        }
        Ok(())
    }

    /// [`NetBuilder::build`] with a boundary, over the interior candidates: the builds
    /// of [`NetBuilder::boundary`], refining the sides until the check passes.
    pub(super) fn build_conforming(&self, boundary: Boundary, mut interior: Vec<[f64; 2]>) -> Result<Net, NetError> {
        let ratio = boundary.side_ratio;
        let corners = corners(self);
        interior.retain(|p| !corners.contains(p));
        let mut radius = match self.stop {
            StopAt::Eps(e) => ratio * e,
            StopAt::Count(n) => self.count_radius(ratio, n),
        };
        let mut resolution = [0; 4];
        for builds in 1.. {
            let sides = self.side_nets(radius, &mut resolution)?;
            let net = self.run_conforming(&interior, &sides)?;
            // the exact product is at least its rounding one step down
            let checked = (ratio * net.eps).next_down().max(0.0);
            if sides.gaps_within(self.metric, checked) {
                return Ok(Net {
                    boundary: Some(BoundarySites {
                        count: sides.count(),
                        side_ratio: ratio,
                        side_gap: sides.gap_bound(self.metric),
                        builds,
                    }),
                    ..net
                });
            }
            radius = sides.next_radius(self.metric, checked);
        }
        unreachable!("the loop returns: this is a bug in orphanfree")
    }

    /// The side nets of `radius`, over candidates at least as fine as `resolution`
    /// (raised to what `radius` needs); a net of more than the site limit is refused
    /// naming it.
    fn side_nets(&self, radius: f64, resolution: &mut [usize; 4]) -> Result<SideNets, NetError> {
        for (side, r) in resolution.iter_mut().enumerate() {
            *r = (*r).max(SideNets::resolution(&self.domain, self.metric, side, radius));
        }
        let limit = self.max_sites.saturating_sub(self.seeds.len());
        SideNets::new(self.distance, &self.domain, self.metric, radius, *resolution, limit).map_err(|e| match e {
            NetError::TooManySites { .. } => NetError::TooManySites {
                limit: self.max_sites,
                estimate: None,
                radius: None,
            },
            other => other,
        })
    }

    /// The first side radius for `StopAt::Count(n)` (see [`NetBuilder::boundary`]):
    /// plain `f64` estimates, never a decision.
    fn count_radius(&self, ratio: f64, n: usize) -> f64 {
        let budget = n.saturating_sub(self.seeds.len()) as f64;
        let interior = |r: f64| metric_balls(&self.domain, self.metric, r / ratio) / KAPPA;
        let total = |r: f64| {
            let resolution = std::array::from_fn(|side| SideNets::resolution(&self.domain, self.metric, side, r));
            match SideNets::new(self.distance, &self.domain, self.metric, r, resolution, usize::MAX) {
                Ok(sides) => sides.count() as f64 + interior(r),
                Err(_) => f64::INFINITY,
            }
        };
        // the corners alone: a radius beyond every side's length in the metric
        let mut hi = (0..4)
            .map(|side| SideNets::length_bound(&self.domain, self.metric, side))
            .fold(0.0, f64::max);
        if !(hi.is_finite() && hi > 0.0) || total(hi) > budget {
            return hi;
        }
        // the interior alone would use the whole budget there (interior ~ r^-2)
        let mut lo = hi * (interior(hi) / budget).sqrt();
        if !(lo > 0.0 && lo < hi) {
            return hi;
        }
        while hi / lo > RADIUS_BRACKET {
            let mid = lo.sqrt() * hi.sqrt();
            if !(mid > lo && mid < hi) {
                break;
            }
            if total(mid) <= budget {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// One build over the interior candidates and the side nets: corners placed first,
    /// the other boundary sites and the seeds when first needed.
    fn run_conforming(&self, interior: &[[f64; 2]], sides: &SideNets) -> Result<Net, NetError> {
        let mut fixed = sides.sites();
        let boundary = fixed.len();
        fixed.extend_from_slice(&self.seeds);
        check_distinct(&fixed).map_err(|e| match e {
            InputError::DuplicateSite { first, second } => NetError::SeedOnBoundary {
                seed: second - boundary,
                site: first,
            },
            other => NetError::Input(other),
        })?;
        let mut candidates = interior.to_vec();
        candidates.extend(sides.candidates());
        let mut engine = run::engine(self, &candidates);
        engine.place_fixed(&fixed[..4]);
        engine.defer_fixed(&fixed[4..]);
        run::finish(self, &mut engine, candidates.len(), boundary)
    }
}

/// The domain's corners, counter-clockwise from `(xmin, ymin)`.
fn corners(builder: &NetBuilder<'_>) -> [[f64; 2]; 4] {
    let (lo, hi) = (builder.domain.min(), builder.domain.max());
    [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::net::farthest::Farthest;
    use crate::net::Candidates;
    use crate::{Distance, Domain, Mesh, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor};

    fn fields() -> Vec<MetricField> {
        let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 4, 4).unwrap();
        let pl = mesh
            .vertices()
            .iter()
            .map(|p| Tensor::new(1.0 + 8.0 * p[1], 0.5 * p[0], 1.0 + p[0]).unwrap())
            .collect();
        let pc = (0..mesh.num_triangles())
            .map(|t| {
                let x = mesh.triangle_corners(t)[0][0];
                if x < 0.5 {
                    Tensor::identity()
                } else {
                    Tensor::new(9.0, 0.0, 1.0).unwrap()
                }
            })
            .collect();
        vec![
            MetricField::Uniform(Tensor::new(4.0, 1.0, 1.0).unwrap()),
            MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh.clone(), pl).unwrap()),
            MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, pc).unwrap()),
        ]
    }

    /// The lazy placement of the fixed sites (`pending.rs`) makes the greedy choices of
    /// placing them all first.
    #[test]
    fn deferred_fixed_sites_give_the_net_of_placing_them_first() {
        for metric in fields() {
            for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
                if distance == Distance::LabelleShewchuk && matches!(metric, MetricField::PiecewiseConstant(_)) {
                    continue;
                }
                let builder = NetBuilder::new(distance, Domain::unit(), &metric)
                    .seeds(vec![[0.3, 0.4], [0.61, 0.62]])
                    .candidates(Candidates::Count(3000))
                    .stop(StopAt::Count(300));
                let interior = builder.candidate_points().unwrap();
                let resolution = std::array::from_fn(|s| SideNets::resolution(&builder.domain, &metric, s, 0.1));
                let sides = SideNets::new(distance, &builder.domain, &metric, 0.1, resolution, usize::MAX).unwrap();
                let lazy = builder.run_conforming(&interior, &sides).unwrap();
                let mut fixed = sides.sites();
                fixed.extend_from_slice(&builder.seeds);
                let mut candidates = interior.clone();
                candidates.extend(sides.candidates());
                let mut eager = Farthest::new(distance, builder.domain, &metric, &candidates);
                eager.place_fixed(&fixed);
                let (eps, packing) = eager.run(builder.stop, usize::MAX, sides.count()).unwrap();
                let (sites, history) = eager.net_order();
                assert_eq!(lazy.sites, sites, "{distance:?} {metric:?}");
                assert_eq!((lazy.packing, lazy.eps), (packing, eps), "{distance:?}");
                // the lazy history is +inf for the fixed sites but the last
                let fixed = fixed.len();
                assert!(
                    lazy.count >= fixed + 100,
                    "{} of {}: pick interior sites",
                    fixed,
                    lazy.count
                );
                assert!(lazy.history[..fixed - 1].iter().all(|h| h.is_infinite()));
                assert_eq!(lazy.history[fixed - 1..], history[fixed - 1..]);
            }
        }
    }
}
