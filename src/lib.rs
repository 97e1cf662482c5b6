#![forbid(unsafe_code)]
#![deny(missing_docs)]
//! Anisotropic Voronoi diagrams, decided exactly, and proofs of whether they are
//! orphan-free.
//!
//! A [`Diagram`] is a set of sites in a box [`Domain`] with a [`MetricField`] and a
//! [`Distance`]: Labelle/Shewchuk (the metric at the site) or Du/Wang (the metric at the
//! point). Its regions are closed; a point tied between sites belongs to all of them.
//! Every geometric decision is a sign computed exactly: a floating-point filter with a
//! rigorous error bound, then exact rational arithmetic when the filter cannot decide
//! (module [`arith`], predicates in [`predicates`]).
//!
//! # A tour
//!
//! Nearest sites, exactly (ties are reported):
//!
//! ```
//! use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
//! let d = Diagram::new(
//!     Distance::LabelleShewchuk,
//!     Domain::unit(),
//!     vec![[0.25, 0.5], [0.75, 0.5]],
//!     MetricField::Uniform(Tensor::new(1.0, 0.0, 4.0)?),
//! )?;
//! assert_eq!(d.nearest_sites([0.5, 0.2])?, vec![0, 1]);
//! # Ok::<(), orphanfree::InputError>(())
//! ```
//!
//! The segment walk: from each sample to each of its nearest sites, an exact witness
//! when the segment leaves the site's region ([`walk()`], [`Witness`]):
//!
//! ```
//! use orphanfree::{jittered_grid, verify_witness, walk, Diagram, Distance, Domain, MetricField, Tensor};
//! let metric = MetricField::PerSite(vec![Tensor::new(1.0, 0.0, 50.0)?, Tensor::new(50.0, 0.0, 1.0)?]);
//! let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), vec![[0.45, 0.5], [0.55, 0.5]], metric)?;
//! let report = walk(&d, &jittered_grid(d.domain(), 30, 1), |_| {})?;
//! assert!(report.violations.iter().all(|v| verify_witness(&d, &v.witness).is_ok()));
//! assert!(!report.no_violation());
//! # Ok::<(), orphanfree::InputError>(())
//! ```
//!
//! The whole-domain certificate: a proof that every region is star-shaped (hence has no
//! orphan), or witnesses and proven orphans ([`certify()`], [`Certificate`], [`Verdict`];
//! the mathematics is in `docs/certificate.md`):
//!
//! ```
//! use orphanfree::{certify, CertifyOptions, Diagram, Distance, Domain, MetricField, Tensor, Verdict};
//! let metric = MetricField::PerSite(vec![Tensor::new(1.0, 0.0, 50.0)?, Tensor::new(50.0, 0.0, 1.0)?]);
//! let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), vec![[0.45, 0.5], [0.55, 0.5]], metric)?;
//! let c = certify(&d, &CertifyOptions::default());
//! assert_eq!(c.verdict, Verdict::Orphans);
//! # Ok::<(), orphanfree::InputError>(())
//! ```
//!
//! Greedy asymmetric epsilon-nets, whose diagrams the paper's theorems (and, in
//! practice, the certificate) prove orphan-free ([`NetBuilder`], module [`net`]):
//!
//! ```
//! use orphanfree::net::StopAt;
//! use orphanfree::{certify, CertifyOptions, Diagram, Distance, Domain, MetricField, NetBuilder, Tensor, Verdict};
//! let metric = MetricField::Uniform(Tensor::new(4.0, 1.0, 1.0)?);
//! let net = NetBuilder::new(Distance::DuWang, Domain::unit(), &metric).stop(StopAt::Count(50)).build()?;
//! let d = Diagram::new(Distance::DuWang, Domain::unit(), net.sites, metric)?;
//! assert_eq!(certify(&d, &CertifyOptions::default()).verdict, Verdict::Certified);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The paper's theorems, a priori: whether the sites are an asymmetric eps-net at the
//! certificate's rigorous cover bound, and `eps` times a rigorous bound of the metric's
//! variation sigma is below the theorem's threshold ([`net::TheoremCheck`]):
//!
//! ```
//! use orphanfree::net::{sigma_upper, Candidates, StopAt, TheoremCheck};
//! use orphanfree::{certify, CertifyOptions, Diagram, Distance, Domain, MetricField, NetBuilder, Tensor};
//! let metric = MetricField::Uniform(Tensor::identity());
//! let net = NetBuilder::new(Distance::LabelleShewchuk, Domain::unit(), &metric)
//!     .candidates(Candidates::PerAxis(40)).stop(StopAt::Count(30)).build()?;
//! let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), net.sites, metric)?;
//! let eps = certify(&d, &CertifyOptions::default()).stats.eps_upper;
//! let check = TheoremCheck::new(&d, eps, 0.0, sigma_upper(d.metric()))?;
//! // a uniform metric does not vary (sigma = 0): the theorem applies exactly when the
//! // packing holds at the certified eps, which a greedy net may miss by one insertion
//! assert_eq!(check.sigma_upper, Some(0.0));
//! assert_eq!(check.theorem_applies, check.is_net);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Mesh quality as MMG users read it (metric edge lengths, element qualities, MMG2D's
//! summary), under MMG's semantics or this project's metric fields: module [`quality`].
//! These are measurements, in plain `f64`, and decide nothing.
//!
//! File formats (JSON, Medit `.mesh`/`.sol`/`.meshb`/`.solb`, VTK) are in `io`, behind the
//! feature `io`; pictures are in `render`, behind `render`; the binary needs `cli`. All
//! three are default features, and `default-features = false, features = ["io"]` gives the
//! readers and writers without the command line's dependencies. A Medit metric becomes a
//! field the certificate and the mesher take:
//!
//! ```
//! # #[cfg(feature = "io")] {
//! use orphanfree::io::medit::read_metric;
//! use orphanfree::MetricField;
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");
//! let (mesh, field) = read_metric(format!("{dir}/square.mesh"), format!("{dir}/square.sol"))?;
//! assert!(matches!(field, MetricField::PiecewiseLinear(_)));
//! assert!(!mesh.triangles().is_empty());
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ```
//! # #[cfg(all(feature = "io", feature = "render"))] {
//! use orphanfree::render::{Picture, RenderOptions};
//! let input = orphanfree::io::parse_input(
//!     r#"{"distance": "ls", "domain": [[0, 0], [1, 1]], "sites": [[0.25, 0.5], [0.75, 0.5]],
//!         "metric": {"type": "uniform", "tensor": [4, 1, 1]}}"#,
//! )?;
//! let picture = Picture::new(&input.diagram, &RenderOptions::default().size_px(64))?;
//! assert!(picture.to_svg().ends_with("</svg>\n") && picture.to_png().starts_with(b"\x89PNG"));
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The README describes the command-line tool and the measured performance.

pub mod arith;
pub mod certify;
mod diagram;
pub mod dual;
mod error;
mod index;
#[cfg(feature = "io")]
pub mod io;
pub mod mesher;
pub mod metric;
mod neighborhood;
pub mod net;
pub mod predicates;
pub mod quality;
#[cfg(feature = "render")]
pub mod render;
mod samples;
mod scaling;
mod site_grid;
#[cfg(test)]
mod test_support;
// the bench data's size fields name this crate as their users do (test_support::fields)
#[cfg(all(test, feature = "io"))]
extern crate self as orphanfree;
mod walk;

pub mod internals {
    //! Hooks for this crate's own tests, benchmarks and fuzz targets. **Not a stable API**:
    //! anything here may change or go away in any release.
    //!
    //! [`with_exact_only`] switches the filters off on the calling thread, so that every sign
    //! is computed in exact arithmetic: the oracle the tests compare the fast paths with (a
    //! verdict never depends on it). [`decide_traced`] decides one polynomial and says which
    //! [`Stage`] did; [`reset_stage_counts`] clears the thread's stage counters
    //! ([`crate::arith::stage_counts`] reads them). [`dw_quadratic_exact`] and
    //! [`param_exact`] are the exact constructions behind witnesses, which the fuzz crate's
    //! oracle compares with its own. [`forms`] holds the polynomials the predicates decide
    //! (generic over the arithmetic, so a test can evaluate them exactly), and
    //! [`static_filter`] the error bounds of the fastest stage.

    pub use crate::arith::cascade::{decide_traced, reset_stage_counts, with_exact_only, Stage};
    pub use crate::predicates::construct::{dw_quadratic_exact, param_exact};
    /// The polynomials the predicates decide, generic over the arithmetic.
    pub mod forms {
        pub use crate::predicates::forms::*;
    }
    /// The static filter: error bounds of the fastest stage, and its signs.
    pub mod static_filter {
        pub use crate::predicates::static_filter::*;
    }
}

pub use arith::Sign;
pub use certify::{
    certify, verify_witness, walk, walk_stream, Certificate, CertifyOptions, TriangleCompetitor, Verdict, Violation,
    WalkReport, WalkSummary, Witness, WitnessRejected,
};
pub use diagram::{Diagram, Distance, Domain};
pub use error::{InputError, MeshError};
pub use index::MAX_ITEMS;
pub use metric::{Mesh, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor};
pub use net::NetBuilder;
pub use samples::{jittered_grid, jittered_grid_for};
