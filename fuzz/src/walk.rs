//! The `walk` target: the segment walk on a small diagram and arbitrary samples.

use crate::diagram::{write_rust, DiagramSpec, MetricSpec, PlaceSpec};
use arbitrary::Arbitrary;
use orphanfree::internals::with_exact_only;
use orphanfree::{verify_witness, walk, Diagram, WalkReport};
use std::fmt;

/// At most this many samples are walked.
pub const MAX_SAMPLES: usize = 32;

/// The raw input of the `walk` target.
#[derive(Arbitrary, Clone)]
pub struct WalkInput {
    /// The diagram.
    pub diagram: DiagramSpec,
    /// The samples (the first [`MAX_SAMPLES`]).
    pub samples: Vec<PlaceSpec>,
}

impl WalkInput {
    /// The resolved samples.
    pub fn samples(&self) -> Vec<[f64; 2]> {
        self.diagram.samples(&self.samples, MAX_SAMPLES)
    }
}

/// Prints the diagram and the samples as Rust.
impl fmt::Debug for WalkInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "// orphanfree walk fuzz case")?;
        write_rust(
            f,
            &self.diagram,
            &self.samples(),
            "orphanfree_fuzz::walk::check_diagram",
        )
    }
}

/// The fuzz target's body. Returns whether the input was exercised: `false` when it
/// specifies no valid diagram (rejected by `Diagram::new`, and skipped).
pub fn check(input: &WalkInput) -> bool {
    let Ok(r) = input.diagram.resolve() else { return false };
    check_diagram(&r.diagram, &input.samples(), r.metric == MetricSpec::Uniform);
    true
}

/// `(sample, site, competitor)` of each violation.
pub fn violating(r: &WalkReport) -> Vec<(usize, usize, usize)> {
    r.violations
        .iter()
        .map(|v| (v.sample, v.witness.site, v.witness.competitor))
        .collect()
}

/// Every walk property on one diagram and sample list. `uniform`: the metric is one
/// tensor everywhere, so every region is convex (an affine image of a Euclidean Voronoi
/// cell) and the walk must find no violation.
pub fn check_diagram(d: &Diagram, samples: &[[f64; 2]], uniform: bool) {
    for (k, &q) in samples.iter().enumerate() {
        let fast = d.nearest_sites(q).expect("samples lie in the unit square");
        assert!(!fast.is_empty(), "sample {k}: no nearest site");
        assert_eq!(
            fast,
            d.nearest_sites_brute(q).unwrap(),
            "sample {k}: nearest_sites against brute force"
        );
        assert_eq!(
            fast,
            with_exact_only(|| d.nearest_sites(q).unwrap()),
            "sample {k}: nearest_sites exact-only"
        );
    }
    for (i, &s) in d.sites().iter().enumerate() {
        assert_eq!(
            d.nearest_sites(s).unwrap(),
            vec![i],
            "site {i} is the only site nearest to itself"
        );
    }
    let report = walk(d, samples, |_| {}).expect("samples lie in the unit square");
    assert_eq!(report.samples, samples.len());
    let mut last = None;
    for v in &report.violations {
        assert!(verify_witness(d, &v.witness).is_ok(), "witness does not verify: {v:?}");
        assert_eq!(v.witness.point, samples[v.sample], "witness point is the sample: {v:?}");
        assert!(
            d.nearest_sites(v.witness.point).unwrap().contains(&v.witness.site),
            "witness site owns the sample: {v:?}"
        );
        assert!(last < Some(v.sample), "violations once per sample, in sample order");
        last = Some(v.sample);
    }
    let exact = with_exact_only(|| walk(d, samples, |_| {}).unwrap());
    assert_eq!(
        violating(&report),
        violating(&exact),
        "walk against the exact-only walk"
    );
    assert_eq!(report.segments, exact.segments, "segments against the exact-only walk");
    if uniform {
        assert!(
            report.no_violation(),
            "a uniform metric has convex regions: {:?}",
            report.violations
        );
    }
}
