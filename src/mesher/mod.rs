//! From a metric to a proven anisotropic mesh: the pipeline of `orphanfree mesh`.
//!
//! Following MMG's convention that the metric prescribes unit edge length:
//!
//! 1. **Sites.** The domain's corners, points along each side about one unit apart in
//!    the metric, and a greedy asymmetric net of the interior seeded with them
//!    ([`crate::net::NetBuilder`], radius [`MeshOptions::net_radius`]).
//! 2. **Shape.** Rounds of MMG-like operations on an approximate anisotropic Delaunay
//!    triangulation (plain `f64`, only where the sites go): edges longer than 1.4 in the
//!    metric are split, shorter than 0.7 collapsed, and the sites smoothed towards the
//!    mean of their neighbours (`relax.rs`).
//! 3. **Proof.** The diagram of the sites is certified orphan-free and its dual computed
//!    with proofs ([`crate::dual::dual`]): the mesh is the dual. Where the certificate
//!    finds a witness or stays undecided, or the dual is not embedded or does not cover
//!    the domain, sites are added at the evidence and the proof runs again, up to
//!    [`MeshOptions::max_rounds`] times.
//! 4. **Quality**, as MMG users read it ([`crate::quality`]): metric edge lengths in
//!    MMG's bins and MMG's element quality, both in this project's piecewise-linear
//!    semantics and in MMG's own (the metric at the vertices).
//!
//! A mesh is *proven* when the certificate is `certified`, the dual `embedded` and it
//! covers the domain exactly; only then does `orphanfree mesh` exit 0.

mod connect;
mod field;
mod relax;
mod repair;
mod sides;

use crate::certify::{CertifyOptions, Verdict};
use crate::dual::{dual, Dual, DualOptions, DualVerdict};
use crate::net::{NetBuilder, NetError, StopAt};
use crate::quality::{quality, quality_mmg, QualityError, QualityReport};
use crate::{Diagram, Distance, Domain, InputError, MetricField, Tensor};
use field::Field;
use relax::Sites;
use std::time::Instant;

/// Options of [`mesh`], built from [`MeshOptions::default`].
#[derive(Clone, Debug, PartialEq)]
pub struct MeshOptions {
    net_radius: f64,
    side_spacing: f64,
    shape_rounds: usize,
    smoothing_steps: usize,
    max_rounds: usize,
}

impl Default for MeshOptions {
    /// Net radius `1/sqrt(3)` (the circumradius of a unit equilateral triangle), side
    /// spacing 1, 6 shape rounds of 4 smoothing steps, and up to 8 proof rounds.
    fn default() -> Self {
        MeshOptions {
            net_radius: 1.0 / 3f64.sqrt(),
            side_spacing: 1.0,
            shape_rounds: 6,
            smoothing_steps: 4,
            max_rounds: 8,
        }
    }
}

impl MeshOptions {
    /// The radius of the initial interior net, in the metric (default `1/sqrt(3)`).
    pub fn net_radius(mut self, radius: f64) -> Self {
        self.net_radius = radius;
        self
    }

    /// The target spacing of the sites along the domain's sides, in the metric
    /// (default 1).
    pub fn side_spacing(mut self, spacing: f64) -> Self {
        self.side_spacing = spacing;
        self
    }

    /// How many rounds of split, collapse and smoothing shape the sites (default 6;
    /// 0 keeps the net as built).
    pub fn shape_rounds(mut self, rounds: usize) -> Self {
        self.shape_rounds = rounds;
        self
    }

    /// Smoothing steps per shape round (default 4).
    pub fn smoothing_steps(mut self, steps: usize) -> Self {
        self.smoothing_steps = steps;
        self
    }

    /// How many times the proof may run, adding sites at the evidence in between
    /// (default 8).
    pub fn max_rounds(mut self, rounds: usize) -> Self {
        self.max_rounds = rounds;
        self
    }
}

/// Why [`mesh`] could not run.
#[derive(Debug)]
pub enum MeshError {
    /// Bad input (naming the item).
    Input(InputError),
    /// The initial net could not be built.
    Net(NetError),
    /// A per-site metric has no value away from its sites: a mesh needs a field.
    PerSiteMetric,
    /// An option out of range (its name and why).
    BadOption(&'static str),
    /// The quality could not be measured.
    Quality(QualityError),
}

impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeshError::Input(e) => write!(f, "{e}"),
            MeshError::Net(e) => write!(f, "the initial net: {e}"),
            MeshError::PerSiteMetric => write!(
                f,
                "a per-site metric has tensors at its sites only; a mesh needs a metric field (uniform, piecewise constant or piecewise linear)"
            ),
            MeshError::BadOption(why) => write!(f, "{why}"),
            MeshError::Quality(e) => write!(f, "measuring the quality: {e}"),
        }
    }
}

impl std::error::Error for MeshError {}

impl From<InputError> for MeshError {
    fn from(e: InputError) -> Self {
        MeshError::Input(e)
    }
}

/// One run of the proof.
#[derive(Clone, Debug, PartialEq)]
pub struct ProofRound {
    /// Sites in the diagram.
    pub sites: usize,
    /// The certificate's verdict.
    pub certificate: Verdict,
    /// The dual's verdict.
    pub dual: DualVerdict,
    /// Whether the dual covers the domain.
    pub covers_domain: bool,
    /// Sites added after it (0 for the last round).
    pub added: usize,
    /// Seconds it took.
    pub seconds: f64,
}

/// What [`mesh`] produced.
#[derive(Clone, Debug)]
pub struct MeshResult {
    /// The sites: the mesh's vertices.
    pub sites: Vec<[f64; 2]>,
    /// The mesh's triangles (counter-clockwise site indices): the dual's.
    pub triangles: Vec<[usize; 3]>,
    /// The dual of the last proof round, with its certificate.
    pub dual: Dual,
    /// Whether the mesh is proven: certified orphan-free, embedded, covering the domain.
    pub proven: bool,
    /// The quality in this project's piecewise-linear semantics (the field's metric
    /// along every edge and over every element).
    pub quality: QualityReport,
    /// The quality in MMG's semantics (the metric at the vertices, MMG2D's formulas).
    pub quality_mmg: QualityReport,
    /// Every proof round.
    pub rounds: Vec<ProofRound>,
    /// Seconds spent building and shaping the sites.
    pub shaping_seconds: f64,
    /// Seconds in all.
    pub seconds: f64,
}

/// Builds a proven mesh of `domain` for `metric` under `distance` (see the module
/// docs). `progress` receives a short message at each stage.
///
/// ```
/// use orphanfree::mesher::{mesh, MeshOptions};
/// use orphanfree::{Distance, Domain, MetricField, Tensor};
/// // unit edges of about 1/8 across and 1/4 along y
/// let metric = MetricField::Uniform(Tensor::new(64.0, 0.0, 16.0)?);
/// let m = mesh(&metric, &Domain::unit(), Distance::LabelleShewchuk, &MeshOptions::default(), &mut |_| {})?;
/// assert!(m.proven);
/// assert!(m.quality.quality.mean > 0.8);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn mesh(
    metric: &MetricField,
    domain: &Domain,
    distance: Distance,
    options: &MeshOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<MeshResult, MeshError> {
    let start = Instant::now();
    check_options(metric, options)?;
    let field = Field::new(metric);
    let mut points = shaped_sites(metric, domain, distance, options, &field, progress)?;
    let shaping_seconds = start.elapsed().as_secs_f64();
    let mut rounds = Vec::new();
    let max_rounds = options.max_rounds.max(1);
    loop {
        progress(&format!(
            "proving: round {} of at most {max_rounds}, {} sites",
            rounds.len() + 1,
            points.len()
        ));
        let round_start = Instant::now();
        let diagram = Diagram::new(distance, *domain, points.clone(), metric.clone())?;
        // the proof needs the verdicts, not the cover radius bound
        let d = dual(
            &diagram,
            &DualOptions::default().certify(CertifyOptions::default().cover_depth(0)),
        )?;
        let proven =
            d.certificate.verdict == Verdict::Certified && d.verdict == DualVerdict::Embedded && d.covers_domain;
        let added = if proven || rounds.len() + 1 >= max_rounds {
            Vec::new()
        } else {
            repair::sites_to_add(&diagram, &d)
        };
        rounds.push(ProofRound {
            sites: points.len(),
            certificate: d.certificate.verdict,
            dual: d.verdict,
            covers_domain: d.covers_domain,
            added: added.len(),
            seconds: round_start.elapsed().as_secs_f64(),
        });
        if added.is_empty() {
            progress("measuring the quality");
            let triangles = d.triangles.clone();
            let (q, q_mmg) = qualities(metric, &field, &points, &triangles)?;
            return Ok(MeshResult {
                sites: points,
                triangles,
                dual: d,
                proven,
                quality: q,
                quality_mmg: q_mmg,
                rounds,
                shaping_seconds,
                seconds: start.elapsed().as_secs_f64(),
            });
        }
        points.extend(added);
    }
}

/// Refuses what [`mesh`] cannot run on: a per-site `metric`, or `options` with a net
/// radius or side spacing that is not finite and positive.
fn check_options(metric: &MetricField, options: &MeshOptions) -> Result<(), MeshError> {
    if matches!(metric, MetricField::PerSite(_)) {
        return Err(MeshError::PerSiteMetric);
    }
    if !(options.net_radius.is_finite() && options.net_radius > 0.0) {
        return Err(MeshError::BadOption("the net radius must be finite and positive"));
    }
    if !(options.side_spacing.is_finite() && options.side_spacing > 0.0) {
        return Err(MeshError::BadOption("the side spacing must be finite and positive"));
    }
    Ok(())
}

/// Steps 1 and 2 of the module docs: the boundary sites and the interior net of
/// `domain` for `metric` (in `f64` as `field`) under `distance`, then shaped by the
/// rounds of `options`. Returns the sites; `progress` receives a message per stage and
/// per shape round.
fn shaped_sites(
    metric: &MetricField,
    domain: &Domain,
    distance: Distance,
    options: &MeshOptions,
    field: &Field<'_>,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<[f64; 2]>, MeshError> {
    progress("placing the boundary and the interior net");
    let boundary = sides::boundary_sites(domain, field, options.side_spacing);
    let net = NetBuilder::new(distance, *domain, metric)
        .seeds(boundary)
        .stop(StopAt::Eps(options.net_radius))
        .build()
        .map_err(MeshError::Net)?;
    let mut sites = Sites::new(net.sites, *domain, field);
    for round in 0..options.shape_rounds {
        progress(&format!(
            "shaping: round {} of {}, {} sites",
            round + 1,
            options.shape_rounds,
            sites.points.len()
        ));
        let triangles = sites.triangulation();
        sites.split_and_collapse(&triangles);
        // two smoothing steps per triangulation: the neighbours barely change
        let mut triangles = sites.triangulation();
        for step in 0..options.smoothing_steps {
            if step > 0 && step % 2 == 0 {
                triangles = sites.triangulation();
            }
            sites.smooth(&triangles);
        }
    }
    // a last few steps with fresh neighbours each time, after the sites stopped changing
    for _ in 0..options.smoothing_steps {
        let triangles = sites.triangulation();
        sites.smooth(&triangles);
    }
    Ok(sites.points)
}

/// The quality of the mesh of `points` and `triangles`: `(ours, MMG's)`, in this
/// project's semantics under `metric` and in MMG's with the tensors of `field` at the
/// points (the identity where a tensor is not valid).
fn qualities(
    metric: &MetricField,
    field: &Field<'_>,
    points: &[[f64; 2]],
    triangles: &[[usize; 3]],
) -> Result<(QualityReport, QualityReport), MeshError> {
    let tensors: Vec<Tensor> = points
        .iter()
        .map(|&p| {
            let [a, b, c] = field.at(p);
            Tensor::new(a, b, c).unwrap_or(Tensor::identity())
        })
        .collect();
    let q = quality(metric, points, triangles).map_err(MeshError::Quality)?;
    let q_mmg = quality_mmg(&tensors, points, triangles).map_err(MeshError::Quality)?;
    Ok((q, q_mmg))
}
