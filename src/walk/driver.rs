//! The walk over samples: chunks walked in parallel, on an exact rescaling at extreme
//! magnitudes, and the reports assembled in sample order.

use super::segment::{Scratch, SegmentVerdict};
use super::verdict::segment_verdict_with;
use super::{no_pruning, with_no_pruning_if, Witness};
use crate::arith::{is_exact_only, stage_counts, with_exact_only_if, StageCounts};
use crate::diagram::Diagram;
use crate::error::InputError;
use crate::scaling::Scale;
use rayon::prelude::*;

/// One violating sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    /// Index of the sample in the list given to [`walk`].
    pub sample: usize,
    /// The exact witness (already re-verified).
    pub witness: Witness,
}

/// The outcome of [`walk`].
#[derive(Clone, Debug, PartialEq)]
pub struct WalkReport {
    /// How many samples were walked.
    pub samples: usize,
    /// How many segments `[v, q]` were decided (one per owner of each sample, up to
    /// the first violation).
    pub segments: u64,
    /// Every violating sample once, in sample order (for the first owner whose segment
    /// fails).
    pub violations: Vec<Violation>,
    /// How many signs the filter and the exact stage decided.
    pub stages: StageCounts,
    /// How many (segment, competitor) pairs were decided by the predicates, after the
    /// rigorous pruning of competitors that cannot be closer anywhere on the segment.
    pub competitors: u64,
}

impl WalkReport {
    /// `true` when no sample produced a violation.
    pub fn no_violation(&self) -> bool {
        self.violations.is_empty()
    }
}

/// Labelle/Shewchuk: site neighborhoods are used from sample `HOODS_PER_SITE * sites`
/// on (building one costs about as much as a few grid searches).
const HOODS_PER_SITE: usize = 4;

/// Samples per parallel task of [`walk`].
const CHUNK: usize = 1024;

/// Samples between two progress reports of [`walk`] (a multiple of [`CHUNK`]).
const BATCH: usize = 64 * CHUNK;

/// What one chunk of samples produced.
struct ChunkReport {
    segments: u64,
    competitors: u64,
    violations: Vec<Violation>,
    stages: StageCounts,
}

/// An exact power-of-two rescaling of the walked diagram, with magnitudes near 1, and
/// the scale that maps the input to it.
#[derive(Clone, Copy)]
struct Rescaled<'a> {
    work: &'a Diagram,
    scale: Scale,
}

/// Walks `samples[first..first + chunk.len()]` on the current thread.
///
/// With `rescaled`, each sample whose image there is exact and a valid query point
/// ([`Scale::to_work`]) is walked on the rescaled diagram, and every other sample on
/// `diagram` itself, so every sample is walked where it is exactly the input's sample.
/// A witness found on the rescaled diagram (and verified there) holds for `diagram`
/// with the same sites and parameter and the input's sample: the rescaling multiplies
/// every point of the segment by the same power of two and every squared distance by
/// another, so no sign changes. The witness search's estimates do not depend on the
/// scale either (module `estimate`), so either way the witness is the same.
fn walk_chunk(diagram: &Diagram, rescaled: Option<Rescaled<'_>>, chunk: &[[f64; 2]], first: usize) -> ChunkReport {
    let before = stage_counts();
    let mut violations = Vec::new();
    let mut segments = 0;
    // one set of buffers per diagram walked: they keep per-diagram locations
    let (mut on_input, mut on_work) = (Scratch::default(), Scratch::default());
    let mut owners = Vec::new();
    let hoods_from = HOODS_PER_SITE * diagram.sites().len();
    let unpruned = no_pruning();
    for (k, &sample) in chunk.iter().enumerate() {
        let mapped = rescaled.and_then(|r| r.scale.to_work(r.work, sample).map(|q| (r.work, q)));
        let (d, q, scratch) = match mapped {
            Some((work, q)) => (work, q, &mut on_work),
            None => (diagram, sample, &mut on_input),
        };
        // neighborhoods pay once there are several samples per site; switching them
        // on by the sample's index keeps the counters the same for every batching
        scratch.near.use_hoods = first + k >= hoods_from && !unpruned;
        d.nearest_with(q, &mut scratch.near, &mut owners);
        for &v in &owners {
            segments += 1;
            if let SegmentVerdict::Leaves(witness) = segment_verdict_with(d, v, q, scratch) {
                violations.push(Violation {
                    sample: first + k,
                    witness: Witness {
                        point: sample,
                        ..witness
                    },
                });
                break;
            }
        }
    }
    let mut stages = stage_counts().since(&before);
    stages.static_filter += on_input.fast_signs + on_work.fast_signs;
    ChunkReport {
        segments,
        competitors: on_input.tested + on_work.tested,
        violations,
        stages,
    }
}

/// Walks every sample (see the module docs). Samples must lie in the domain.
///
/// Samples are walked in parallel (rayon) in chunks of fixed size, and the report is
/// assembled in sample order, so it is the same for every number of threads. A diagram
/// whose magnitudes are far from 1 is walked on an exact power-of-two rescaling of it
/// (as the certificate does), so the cost does not grow at the ends of the `f64` range;
/// the witnesses are the same, with the input's samples.
/// `progress(done)` is called on the calling thread every 65,536 samples and at the end.
/// The stage counters of the report add up every thread's decisions; a walk inside
/// [`crate::internals::with_exact_only`] is exact-only on every thread. An invalid sample
/// is an error naming the first one ([`Diagram::check_point`]); the samples before its
/// batch of 65,536 have been walked by then (the result is the same, only the time).
///
/// ```
/// use orphanfree::{walk, Diagram, Distance, Domain, MetricField, Tensor};
/// // crossing anisotropy under Labelle/Shewchuk: regions are not star-shaped
/// let sites = vec![[0.45, 0.5], [0.55, 0.5]];
/// let metric = MetricField::PerSite(vec![Tensor::new(1.0, 0.0, 50.0)?, Tensor::new(50.0, 0.0, 1.0)?]);
/// let diagram = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), sites, metric)?;
/// let samples = orphanfree::jittered_grid(diagram.domain(), 20, 1);
/// let report = walk(&diagram, &samples, |_| {})?;
/// assert!(!report.no_violation());
/// for v in &report.violations {
///     assert!(orphanfree::verify_witness(&diagram, &v.witness).is_ok());
/// }
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn walk(diagram: &Diagram, samples: &[[f64; 2]], progress: impl FnMut(usize)) -> Result<WalkReport, InputError> {
    let mut violations = Vec::new();
    let summary = walk_stream(
        diagram,
        samples.chunks(BATCH).map(Ok::<_, InputError>),
        |v| violations.push(v),
        progress,
    )?;
    Ok(summary.with_violations(violations))
}

/// What [`walk_stream`] returns: a [`WalkReport`] without the violations, which went to
/// the caller one by one.
#[derive(Clone, Debug, PartialEq)]
pub struct WalkSummary {
    /// How many samples were walked.
    pub samples: usize,
    /// How many segments `[v, q]` were decided (as [`WalkReport::segments`]).
    pub segments: u64,
    /// How many violations were delivered.
    pub violations: usize,
    /// How many signs the filter and the exact stage decided.
    pub stages: StageCounts,
    /// How many (segment, competitor) pairs were decided by the predicates.
    pub competitors: u64,
}

impl WalkSummary {
    /// The report with the violations delivered (in sample order).
    pub fn with_violations(self, violations: Vec<Violation>) -> WalkReport {
        debug_assert_eq!(violations.len(), self.violations);
        WalkReport {
            samples: self.samples,
            segments: self.segments,
            violations,
            stages: self.stages,
            competitors: self.competitors,
        }
    }
}

/// Walks samples that arrive in batches (for example from
/// `orphanfree::io::SampleStream`), holding one batch at a time: the same walk as [`walk`]
/// on their concatenation, with sample indices counted across batches.
///
/// `on_violation` receives every violation in sample order, as soon as its batch is
/// walked; `progress(done)` is called after each batch and at the end. A batch may have
/// any length (each is walked in parallel in chunks of 1024 samples).
///
/// Errors: the first `Err` batch, or an invalid sample ([`Diagram::check_point`], named
/// by its index in the whole stream). In the second case the rest of the stream is read
/// first (and not walked), so that an error in the stream itself takes precedence, as it
/// does when a whole file is parsed before the walk. Memory: one batch and its
/// violations.
///
/// ```
/// use orphanfree::{walk, walk_stream, Diagram, Distance, Domain, MetricField, Tensor};
/// let sites = vec![[0.45, 0.5], [0.55, 0.5]];
/// let metric = MetricField::PerSite(vec![Tensor::new(1.0, 0.0, 50.0)?, Tensor::new(50.0, 0.0, 1.0)?]);
/// let diagram = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), sites, metric)?;
/// let samples = orphanfree::jittered_grid(diagram.domain(), 20, 1);
/// let batches = samples.chunks(7).map(|c| Ok::<_, orphanfree::InputError>(c.to_vec()));
/// let mut found = Vec::new();
/// let summary = walk_stream(&diagram, batches, |v| found.push(v), |_| {})?;
/// assert_eq!(summary.with_violations(found), walk(&diagram, &samples, |_| {})?);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn walk_stream<B, E>(
    diagram: &Diagram,
    batches: impl IntoIterator<Item = Result<B, E>>,
    mut on_violation: impl FnMut(Violation),
    mut progress: impl FnMut(usize),
) -> Result<WalkSummary, E>
where
    B: AsRef<[[f64; 2]]>,
    E: From<InputError>,
{
    let (exact_only, unpruned) = (is_exact_only(), no_pruning());
    // walk an exact power-of-two rescaling whose magnitudes are near 1, as the
    // certificate does: every sign is the same there, and the filters keep their
    // precision (module `scaling`)
    let scale = Scale::normalizing(diagram);
    let rescaled_diagram = if scale.is_identity() {
        None
    } else {
        scale.apply(diagram).ok()
    };
    let rescaled = rescaled_diagram.as_ref().map(|work| Rescaled { work, scale });
    let mut summary = WalkSummary {
        samples: 0,
        segments: 0,
        violations: 0,
        stages: StageCounts::default(),
        competitors: 0,
    };
    let mut batches = batches.into_iter();
    while let Some(batch) = batches.next() {
        let batch = batch?;
        let batch = batch.as_ref();
        let first = summary.samples;
        if let Some(e) = batch
            .iter()
            .enumerate()
            .find_map(|(k, &q)| diagram.check_point(|| format!("sample {}", first + k), q).err())
        {
            // an error in the rest of the stream comes first
            for rest in batches {
                rest?;
            }
            return Err(e.into());
        }
        let parts: Vec<ChunkReport> = batch
            .par_chunks(CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                with_exact_only_if(exact_only, || {
                    with_no_pruning_if(unpruned, || walk_chunk(diagram, rescaled, chunk, first + c * CHUNK))
                })
            })
            .collect();
        for part in parts {
            summary.segments += part.segments;
            summary.competitors += part.competitors;
            summary.violations += part.violations.len();
            summary.stages = summary.stages.plus(&part.stages);
            part.violations.into_iter().for_each(&mut on_violation);
        }
        summary.samples += batch.len();
        progress(summary.samples);
    }
    if summary.samples == 0 {
        progress(0);
    }
    Ok(summary)
}
