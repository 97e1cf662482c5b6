//! Asymmetric epsilon-nets, the maximum variation sigma, and the paper's theorems.
//!
//! The paper (Canas and Gortler, section 2) calls a site set `V` an *asymmetric
//! eps-net* with respect to `D` (the site always first) when
//!
//! 1. cover: every point `p` of the domain has `min_v D(v, p) <= eps`, and
//! 2. packing: every pair `v != w` has `D(v, w) > eps` **or** `D(w, v) > eps`.
//!
//! Its theorems then say that the Du/Wang diagram of such a net is orphan-free when
//! `eps * sigma <= 0.09868` (Theorem 1) and the Labelle/Shewchuk diagram when
//! `eps * sigma <= 0.0584` (Theorem 2), where `sigma` is the metric's maximum variation
//! (Definition 2).
//!
//! This module has one file per concept:
//!
//! - [`NetBuilder`] (`greedy.rs`): the greedy farthest-point construction (Gonzalez)
//!   over a candidate set, with a rigorous cover bound over the candidates and the
//!   packing verified exactly; [`NetBuilder::smallest_accepted`] (`search.rs`) grows
//!   it until a [`Judge`] (the binary's: the certificate) accepts its diagram, then
//!   bisects to the smallest accepted count. [`NetBuilder::boundary`]
//!   (`boundary.rs`, with the side nets in `sides.rs` and the lazy placement of fixed
//!   sites in `pending.rs`) starts the net with the domain's corners and a net of each
//!   side, for meshers.
//! - [`check_packing`], [`cover_over_points`] (`check.rs`): verification of any site
//!   set: packing decided exactly, and a *sampled* cover bound. The rigorous
//!   whole-domain cover bound comes from the certificate
//!   ([`crate::certify`](mod@crate::certify)).
//! - [`sigma_lower`], [`sigma_upper`] (`sigma.rs`): a sampled lower estimate of sigma
//!   and a rigorous upper bound for piecewise-linear metrics, with its proof.
//! - [`threshold`], [`TheoremCheck`] (`theorem.rs`): the thresholds computed as
//!   certified roots of the proofs' bounds, and whether a theorem applies.
//!
//! Every verdict here (packing, the theorem) is decided with exact predicates; every
//! bound is rounded outward. Approximate `f64` values only guide the construction.

mod area;
mod boundary;
mod check;
mod farthest;
mod greedy;
mod pending;
mod run;
mod search;
mod sides;
mod sigma;
mod theorem;
mod tree;

pub use crate::metric::lambda_min_lower;
pub use boundary::{Boundary, BoundarySites};

/// A progress callback of [`NetBuilder::progress`]: told how many sites the net has.
#[derive(Clone)]
pub struct Progress(pub std::sync::Arc<dyn Fn(usize) + Send + Sync>);

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Progress(Fn(sites))")
    }
}

impl PartialEq for Progress {
    /// Progress callbacks never change a net: any two are equal.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
pub use check::{check_packing, check_packing_brute, cover_over_points, CoverOverPoints, Packing};
pub use farthest::StopAt;
pub use greedy::{Candidates, Net, NetBuilder};
pub use search::{Accepted, Judge, Judged, SearchError, SearchStep};
pub use sides::SIDE_NAMES;
pub use sigma::{sigma_lower, sigma_ratio_estimate, sigma_upper, sigma_upper_piecewise_linear, SigmaSamples};
pub use theorem::{dw_threshold, ls_threshold, threshold, TheoremCheck};

use crate::error::InputError;
use std::fmt;

/// Why a net could not be built.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum NetError {
    /// Bad input (a seed or candidate outside the domain, a mesh that does not cover
    /// the domain, duplicate seeds, ...), naming the item.
    Input(InputError),
    /// A per-site metric has a tensor for each given site only, so it cannot measure
    /// from the new sites the greedy construction places.
    PerSiteMetric,
    /// The candidate set is empty (after removing, under Labelle/Shewchuk with a
    /// piecewise-constant metric, candidates whose site metric would be ambiguous).
    NoCandidates,
    /// The stop rule `StopAt::Count(0)` without seeds: a net needs at least one site.
    ZeroCount,
    /// The stop rule `StopAt::Eps(eps)` with a negative or non-finite radius.
    BadEps {
        /// The radius given.
        eps: f64,
    },
    /// The stop rule needs more sites than [`NetBuilder::max_sites`] allows: refused up
    /// front when the estimate for `StopAt::Eps` or the count exceeds the limit, or when
    /// the construction reaches the limit first. A resource limit, not bad input.
    TooManySites {
        /// The limit.
        limit: usize,
        /// For an up-front refusal of `StopAt::Eps`: the estimated number of sites a
        /// net at that radius needs over the domain (see [`NetBuilder::max_sites`]).
        estimate: Option<f64>,
        /// When the limit was reached: the approximate cover radius over the
        /// candidates at that point.
        radius: Option<f64>,
    },
    /// `StopAt::Eps` cannot be met: the cover radius over the candidates overflows the
    /// `f64` range (coordinates or tensors so large that `D` overflows), so no finite
    /// radius is reachable. A property of the input's scale, not a malformed input.
    Unbounded,
    /// A [`Boundary`] whose side ratio is not finite and positive.
    BadSideRatio {
        /// The ratio given.
        side_ratio: f64,
    },
    /// Under Labelle/Shewchuk with a piecewise-constant field, a domain corner (a site of
    /// every boundary-conforming net) lies on a boundary between triangles with
    /// different tensors, so it has no well-defined site metric.
    AmbiguousCorner {
        /// The corner, counter-clockwise from `(xmin, ymin)`: 0 to 3.
        corner: usize,
        /// Its position.
        at: [f64; 2],
        /// The triangles whose closures contain it.
        triangles: Vec<usize>,
    },
    /// A seed coincides with a site of the boundary (a corner or a side site).
    SeedOnBoundary {
        /// The seed's index among the seeds.
        seed: usize,
        /// The boundary site's index in the net.
        site: usize,
    },
    /// A side of a boundary-conforming net cannot be refined to its radius: two
    /// consecutive sites farther apart have no side candidate between them (a radius
    /// below the candidates' resolution, such as 0).
    SideUnrefinable {
        /// The side: `bottom`, `right`, `top` or `left` ([`SIDE_NAMES`]).
        side: &'static str,
        /// The side radius.
        radius: f64,
    },
}

impl fmt::Display for NetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NetError::Input(e) => write!(f, "{e}"),
            NetError::PerSiteMetric => write!(
                f,
                "metric: a per_site metric has tensors only for the given sites, so a net cannot \
                 place new sites under it; use a uniform, piecewise_constant or piecewise_linear metric"
            ),
            NetError::NoCandidates => write!(f, "candidates: no usable candidate points"),
            NetError::ZeroCount => write!(f, "stop rule: Count(0) without seeds: a net needs at least one site"),
            NetError::BadEps { eps } => write!(f, "stop rule: Eps({eps:?}): the radius must be finite and >= 0"),
            NetError::TooManySites {
                limit,
                estimate,
                radius,
            } => {
                write!(f, "the net needs more than {limit} sites (the site limit)")?;
                if let Some(n) = estimate {
                    let about = if n.is_finite() {
                        format!("about {n:.3e}")
                    } else {
                        "more than 1.8e308".into()
                    };
                    write!(
                        f,
                        ": a net at that eps needs {about} sites over the domain (estimated as the metric \
                         area over pi eps^2)"
                    )?;
                }
                if let Some(r) = radius {
                    write!(
                        f,
                        ": with {limit} sites the cover radius over the candidates is still about {r:?}"
                    )?;
                }
                Ok(())
            }
            NetError::Unbounded => write!(
                f,
                "the cover radius over the candidates overflows f64 (the distances exceed 1.8e308), so no finite \
                 eps can be reached; rescale the coordinates or the tensors"
            ),
            NetError::BadSideRatio { side_ratio } => {
                write!(f, "boundary: side ratio {side_ratio:?}: it must be finite and > 0")
            }
            NetError::AmbiguousCorner { corner, at, triangles } => write!(
                f,
                "boundary: corner {corner} {at:?} of the domain lies on the boundary between piecewise-constant \
                 triangles {triangles:?} with different tensors, so under ls it has no site metric and cannot be a \
                 boundary site; use dw, a piecewise_linear metric, or a domain whose corners lie inside one tensor"
            ),
            NetError::SeedOnBoundary { seed, site } => write!(
                f,
                "seed {seed}: coincides with boundary site {site} (a corner or a side site of the boundary); remove \
                 the seed"
            ),
            NetError::SideUnrefinable { side, radius } => write!(
                f,
                "boundary: the {side} side cannot be refined to gaps of at most {radius:?}: two consecutive side \
                 sites farther apart have no side candidate between them; ask for a larger radius or side ratio"
            ),
        }
    }
}

impl std::error::Error for NetError {}

impl From<InputError> for NetError {
    fn from(e: InputError) -> Self {
        NetError::Input(e)
    }
}

/// `sqrt(x)` rounded up: a rigorous upper bound of the exact square root of `x >= 0`
/// (`f64::sqrt` is correctly rounded, so one step up is enough). `0` stays `0`.
pub(crate) fn sqrt_up(x: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else {
        x.sqrt().next_up()
    }
}

/// `sqrt(x)` rounded down (`0` for `x <= 0`).
pub(crate) fn sqrt_down(x: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else {
        x.sqrt().next_down().max(0.0)
    }
}
