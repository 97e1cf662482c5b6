//! The greedy asymmetric eps-net (Gonzalez's farthest-point rule, the site always the
//! first argument of `D`), for both distances and every field kind except per-site.
//!
//! What the result guarantees, and why, is documented on [`NetBuilder`].

use super::area::metric_balls;
use super::boundary::{Boundary, BoundarySites};
use super::check::Packing;
use super::farthest::StopAt;
use super::run;
use super::NetError;
use crate::diagram::{check_covers, check_distinct, check_query_point};
use crate::error::InputError;
use crate::metric::MetricField;
use crate::{jittered_grid_for, Distance, Domain};

/// The candidate points the net is chosen from.
#[derive(Clone, Debug, PartialEq)]
pub enum Candidates {
    /// A jittered grid sized from the stop rule: about 10 candidates per expected site
    /// (`10 n` for `StopAt::Count(n)`; for `StopAt::Eps(e)`, 10 times an estimate of
    /// the number of sites, `0.8 A / e^2` with `A` the sampled metric area
    /// `integral sqrt(det Q)`), between 1024 and 2^22, plus the domain corners. An
    /// `e` so small that the estimate exceeds 2^22 / 10 sites gets fewer than 10
    /// candidates per site; [`NetBuilder::max_sites`] refuses such requests up front.
    Auto,
    /// A jittered `k x k` grid plus the domain corners.
    PerAxis(usize),
    /// A jittered grid of at least this many points (`ceil(sqrt(n))` per axis) plus
    /// the domain corners.
    Count(usize),
    /// Exactly these points (no corners added).
    Points(Vec<[f64; 2]>),
}

/// The greedy asymmetric eps-net of a metric over a domain.
///
/// # What the result guarantees
///
/// The construction runs over a finite candidate set `C` (by default a jittered grid
/// over the domain plus its four corners). It starts from the seeds (or, without seeds,
/// from the candidate nearest the domain centre in the Euclidean sense, lowest index on
/// ties) and repeatedly inserts the candidate `c` maximising `min_v D(v, c)` (ties go
/// to the first candidate in the grid's cell order, so runs are reproducible). For the
/// returned sites `V`:
///
/// - `eps` is a rigorous upper bound of `max_{c in C} min_{v in V} D(v, c)`: each
///   candidate's distance to the site the construction assigned it is enclosed
///   ([`crate::Diagram::distance_bounds`]'s arithmetic) and square-rooted upward. It is
///   a cover radius over the **candidates only**; the whole-domain cover radius is at
///   least this and comes from the certificate.
/// - `packing` is the exact verdict ([`super::check_packing`]) of the asymmetric
///   packing at that same `eps`.
///
/// Why the packing holds: when `w` is inserted it is the farthest candidate, so every
/// earlier site `v` has `D(v, w) >= r_w`, the cover radius just before `w`, and the
/// cover radius never increases. So `D(v, w) > eps` for every pair, *provided* the last
/// insertion strictly lowered the cover radius. The paper's "simple induction" glosses
/// over ties: with an exact tie of farthest values (a regular candidate grid under a
/// uniform metric has many), `D(v, w) = eps` both ways is possible and the strict
/// packing fails. The builder therefore, after reaching the stop rule, keeps inserting
/// while the farthest value is tied with the last one picked, then verifies the
/// packing exactly, and keeps inserting (one site at a time, re-verifying) while it
/// fails for a pair that is not two seeds. Two seeds that violate the packing are
/// reported as [`super::Packing::Violated`]: no insertion can be relied on to fix them.
/// So `count` can exceed `StopAt::Count(n)`, but only past exact ties (or when the
/// seeds alone are more than `n`). It stops early when every candidate is a site.
///
/// Approximate `f64` distances choose the farthest point; they never enter `eps` or the
/// packing verdict.
///
/// With a boundary ([`NetBuilder::boundary`]) the net starts with the domain's corners
/// and a net of each side, denser than the interior; the candidates include the side
/// candidates, and boundary sites count as seeds, but pairs of two boundary sites are
/// left out of the packing. That method says exactly what changes.
///
/// # Cost
///
/// Each insertion visits only the candidates in a box that can be improved
/// (`farthest.rs`), about `O(N log n)` distance estimates in all for `N` candidates
/// and `n` sites, plus max-tree refreshes. The final `eps` is one rigorous pass over the
/// candidates and the packing check one grid pass over the sites.
///
/// # Example
///
/// ```
/// use orphanfree::net::{check_packing, Candidates, NetBuilder, StopAt};
/// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
/// let metric = MetricField::Uniform(Tensor::new(4.0, 1.0, 1.0)?);
/// let net = NetBuilder::new(Distance::DuWang, Domain::unit(), &metric)
///     .candidates(Candidates::PerAxis(60))
///     .stop(StopAt::Count(50))
///     .build()?;
/// assert_eq!(net.count, 50);
/// assert!(net.packing.holds());
/// // the history of approximate cover radii never increases
/// assert!(net.history.windows(2).all(|w| w[1] <= w[0]));
/// // the packing re-checks exactly on the diagram
/// let d = Diagram::new(Distance::DuWang, Domain::unit(), net.sites.clone(), metric)?;
/// assert!(check_packing(&d, net.eps)?.holds());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct NetBuilder<'a> {
    pub(super) distance: Distance,
    pub(super) domain: Domain,
    pub(super) metric: &'a MetricField,
    candidates: Candidates,
    jitter_seed: u64,
    pub(super) seeds: Vec<[f64; 2]>,
    pub(super) stop: StopAt,
    pub(super) max_sites: usize,
    pub(super) boundary: Option<Boundary>,
    pub(super) progress: Option<super::Progress>,
}

/// A greedy net: the sites in insertion order (boundary sites first, if any, then the
/// seeds), with the rigorous cover bound over the candidates and the exact packing
/// verdict at that bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Net {
    /// The sites: the boundary sites of a boundary-conforming net (see
    /// [`NetBuilder::boundary`]), then the seeds, then the greedy sites in insertion
    /// order.
    pub sites: Vec<[f64; 2]>,
    /// A rigorous upper bound of `max over candidates c of min_v D(v, c)`.
    pub eps: f64,
    /// `sites.len()`.
    pub count: usize,
    /// The approximate cover radius over the candidates after each insertion (`f64`
    /// estimates, for tests and plots; `history[k]` is with `k + 1` sites). In a
    /// boundary-conforming net the boundary sites and seeds are placed out of order,
    /// so their entries are `+inf` (not estimated), but for the last, which is the
    /// radius with all of them.
    pub history: Vec<f64>,
    /// How many of the sites are seeds (after the boundary sites, if any).
    pub seeds: usize,
    /// How many candidates were used (with a boundary, the side candidates included).
    pub candidates: usize,
    /// The asymmetric packing at `eps`, decided exactly; in a boundary-conforming net,
    /// over every pair that is not two boundary sites.
    pub packing: Packing,
    /// The boundary sites of a boundary-conforming net; `None` without a boundary.
    pub boundary: Option<BoundarySites>,
}

impl<'a> NetBuilder<'a> {
    /// A builder with the defaults: [`Candidates::Auto`], jitter seed 1, no seeds,
    /// `StopAt::Count(100)`, no site limit (the candidate set bounds the net).
    pub fn new(distance: Distance, domain: Domain, metric: &'a MetricField) -> Self {
        NetBuilder {
            distance,
            domain,
            metric,
            candidates: Candidates::Auto,
            jitter_seed: 1,
            seeds: Vec::new(),
            stop: StopAt::Count(100),
            max_sites: usize::MAX,
            progress: None,
            boundary: None,
        }
    }

    /// Refuses ([`NetError::TooManySites`]) a net of more than `n` sites, seeds
    /// included, so that time and memory stay bounded by the request:
    ///
    /// - up front, `StopAt::Count(m)` with `m > n`, more than `n` seeds, and
    ///   `StopAt::Eps(e)` when a net at radius `e` needs more than `n` sites by the
    ///   estimate `A / (pi e^2)`, with `A` the sampled metric area
    ///   `integral sqrt(det Q)` over the domain (the area of a metric ball of radius `e`
    ///   is `pi e^2` in metric units, so a cover needs about this many balls; an
    ///   estimate, exact for a uniform metric up to the packing of the balls);
    /// - during the construction, when the stop rule (or the extension past ties and
    ///   packing failures) would insert site `n + 1`.
    ///
    /// ```
    /// use orphanfree::net::{NetBuilder, NetError, StopAt};
    /// use orphanfree::{Distance, Domain, MetricField, Tensor};
    /// let metric = MetricField::Uniform(Tensor::identity());
    /// let b = NetBuilder::new(Distance::DuWang, Domain::unit(), &metric).max_sites(1000);
    /// // eps = 1e-300 would need about 3e599 sites (beyond f64): refused before any work
    /// let refused = b.clone().stop(StopAt::Eps(1e-300)).build();
    /// assert!(matches!(refused, Err(NetError::TooManySites { limit: 1000, estimate: Some(n), .. }) if n > 1e300));
    /// assert!(b.stop(StopAt::Eps(0.1)).build()?.count <= 1000);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn max_sites(mut self, n: usize) -> Self {
        self.max_sites = n;
        self
    }

    /// Sets the candidate points.
    pub fn candidates(mut self, candidates: Candidates) -> Self {
        self.candidates = candidates;
        self
    }

    /// Sets the seed of the jittered candidate grid (reproducible runs).
    pub fn jitter_seed(mut self, seed: u64) -> Self {
        self.jitter_seed = seed;
        self
    }

    /// Starts from these sites (kept first, in order) instead of the candidate nearest
    /// the domain centre.
    pub fn seeds(mut self, sites: Vec<[f64; 2]>) -> Self {
        self.seeds = sites;
        self
    }

    /// Sets the stop rule.
    pub fn stop(mut self, stop: StopAt) -> Self {
        self.stop = stop;
        self
    }

    /// Calls `progress(sites)` every few thousand insertions while the net grows (on the
    /// calling thread; it does not change the net).
    pub fn progress(mut self, progress: impl Fn(usize) + Send + Sync + 'static) -> Self {
        self.progress = Some(super::Progress(std::sync::Arc::new(progress)));
        self
    }

    /// Runs the construction (see [`NetBuilder`] for what the result guarantees).
    ///
    /// Errors: a per-site metric; a mesh that does not cover the domain; a seed or
    /// explicit candidate that is non-finite, outside the domain or outside the mesh's
    /// exact coordinate range; duplicate seeds; under Labelle/Shewchuk with a
    /// piecewise-constant metric, a seed on a boundary between different tensors
    /// (candidates there are dropped instead); no candidates; a stop rule that cannot
    /// be met.
    pub fn build(&self) -> Result<Net, NetError> {
        self.check_setting()?;
        self.check_seeds()?;
        self.check_size()?;
        let candidates = self.candidate_points()?;
        if let Some(boundary) = self.boundary {
            return self.build_conforming(boundary, candidates);
        }
        if candidates.is_empty() {
            return Err(NetError::NoCandidates);
        }
        let mut engine = run::engine(self, &candidates);
        if self.seeds.is_empty() {
            engine.place_start(nearest_to_centre(&self.domain, &candidates));
        }
        engine.place_fixed(&self.seeds);
        run::finish(self, &mut engine, candidates.len(), 0)
    }

    fn check_setting(&self) -> Result<(), NetError> {
        if matches!(self.metric, MetricField::PerSite(_)) {
            return Err(NetError::PerSiteMetric);
        }
        match self.stop {
            StopAt::Count(0) if self.seeds.is_empty() => return Err(NetError::ZeroCount),
            StopAt::Eps(eps) if !(eps.is_finite() && eps >= 0.0) => return Err(NetError::BadEps { eps }),
            _ => {}
        }
        if let Some(Boundary { side_ratio }) = self.boundary {
            if !(side_ratio.is_finite() && side_ratio > 0.0) {
                return Err(NetError::BadSideRatio { side_ratio });
            }
        }
        check_covers(&self.domain, self.metric)?;
        self.check_corners()
    }

    /// The up-front refusals of [`NetBuilder::max_sites`].
    fn check_size(&self) -> Result<(), NetError> {
        let too_many = |estimate| NetError::TooManySites {
            limit: self.max_sites,
            estimate,
            radius: None,
        };
        let corners = if self.boundary.is_some() { 4 } else { 0 };
        if self.seeds.len().saturating_add(corners) > self.max_sites {
            return Err(too_many(None));
        }
        match self.stop {
            StopAt::Count(n) if n > self.max_sites => Err(too_many(None)),
            StopAt::Eps(e) => {
                let needed = metric_balls(&self.domain, self.metric, e) / std::f64::consts::PI;
                // a NaN estimate (0 times an infinite quotient) is refused too
                if self.max_sites < usize::MAX && (needed.is_nan() || needed > self.max_sites as f64) {
                    Err(too_many(Some(needed)))
                } else {
                    Ok(())
                }
            }
            StopAt::Count(_) => Ok(()),
        }
    }

    pub(super) fn check_point(&self, item: impl Fn() -> String, p: [f64; 2]) -> Result<(), InputError> {
        check_query_point(&self.domain, self.metric, item, p)
    }

    /// Under Labelle/Shewchuk a site on a piecewise-constant boundary between different
    /// tensors has no well-defined metric (as in [`crate::Diagram::new`]): the error
    /// names it as site `i`. Only such a field can make a site ambiguous, so no other
    /// is located.
    pub(super) fn check_site(&self, i: usize, p: [f64; 2]) -> Result<(), InputError> {
        match (self.distance, self.metric) {
            (Distance::LabelleShewchuk, MetricField::PiecewiseConstant(_)) => self.metric.site_source(i, p).map(drop),
            _ => Ok(()),
        }
    }

    fn check_seeds(&self) -> Result<(), NetError> {
        for (i, &s) in self.seeds.iter().enumerate() {
            self.check_point(|| format!("seed {i}"), s)?;
            self.check_site(i, s)?;
        }
        Ok(check_distinct(&self.seeds)?)
    }

    pub(super) fn candidate_points(&self) -> Result<Vec<[f64; 2]>, NetError> {
        let per_axis = match &self.candidates {
            Candidates::Points(points) => {
                for (i, &p) in points.iter().enumerate() {
                    self.check_point(|| format!("candidate {i}"), p)?;
                }
                return Ok(points
                    .iter()
                    .copied()
                    .filter(|&p| self.check_site(0, p).is_ok())
                    .collect());
            }
            Candidates::PerAxis(k) => *k,
            Candidates::Count(n) => (*n as f64).sqrt().ceil() as usize,
            Candidates::Auto => (self.auto_count() as f64).sqrt().ceil() as usize,
        };
        let (lo, hi) = (self.domain.min(), self.domain.max());
        // valid by construction: in the domain and, with a mesh, in its exact range (the
        // domain corners were checked by `check_setting`)
        let mut points = jittered_grid_for(&self.domain, self.metric, per_axis, self.jitter_seed);
        points.extend([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]]);
        for (i, &p) in points.iter().enumerate() {
            assert!(
                self.check_point(String::new, p).is_ok(),
                "generated candidate {i} {p:?} is not a valid query point: this is a bug in orphanfree"
            );
        }
        Ok(points.into_iter().filter(|&p| self.check_site(0, p).is_ok()).collect())
    }

    fn auto_count(&self) -> usize {
        let sites = match self.stop {
            StopAt::Count(n) => n as f64,
            StopAt::Eps(e) => 0.8 * metric_balls(&self.domain, self.metric, e),
        };
        let n = 10.0 * sites;
        if n.is_nan() {
            AUTO_MAX
        } else {
            (n as usize).clamp(AUTO_MIN, AUTO_MAX)
        }
    }
}

/// Bounds of [`Candidates::Auto`].
const AUTO_MIN: usize = 1024;
const AUTO_MAX: usize = 1 << 22;

/// The candidate nearest the domain centre (Euclidean, plain `f64`: it only picks the
/// start), lowest index on ties.
fn nearest_to_centre(domain: &Domain, candidates: &[[f64; 2]]) -> [f64; 2] {
    let (lo, hi) = (domain.min(), domain.max());
    let centre = [lo[0] / 2.0 + hi[0] / 2.0, lo[1] / 2.0 + hi[1] / 2.0];
    let d2 = |p: &[f64; 2]| (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2);
    *candidates
        .iter()
        .min_by(|a, b| d2(a).total_cmp(&d2(b)))
        .expect("candidates are not empty: this is a bug in orphanfree")
}
