//! The `certify` target: the whole-domain certificate on a small diagram, checked
//! against exact re-verification and the walk.

use crate::diagram::{write_rust, DiagramSpec, MetricSpec, PlaceSpec};
use arbitrary::Arbitrary;
use orphanfree::certify::{certify, CertifyOptions, Verdict};
use orphanfree::{verify_witness, walk, Diagram};
use std::cmp::Ordering;
use std::fmt;

/// The depth limit of the certificate.
pub const MAX_DEPTH: u32 = 5;

/// At most this many samples are walked.
pub const MAX_SAMPLES: usize = 16;

/// The raw input of the `certify` target.
#[derive(Arbitrary, Clone)]
pub struct CertifyInput {
    /// The diagram.
    pub diagram: DiagramSpec,
    /// Samples for the walk (the first [`MAX_SAMPLES`]).
    pub samples: Vec<PlaceSpec>,
}

impl CertifyInput {
    /// The resolved samples.
    pub fn samples(&self) -> Vec<[f64; 2]> {
        self.diagram.samples(&self.samples, MAX_SAMPLES)
    }
}

/// Prints the diagram and the samples as Rust.
impl fmt::Debug for CertifyInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "// orphanfree certify fuzz case (max_depth {MAX_DEPTH})")?;
        write_rust(
            f,
            &self.diagram,
            &self.samples(),
            "orphanfree_fuzz::certify::check_diagram",
        )
    }
}

/// The fuzz target's body. Returns whether the input was exercised: `false` when it
/// specifies no valid diagram (rejected by `Diagram::new`, and skipped).
pub fn check(input: &CertifyInput) -> bool {
    let Ok(r) = input.diagram.resolve() else { return false };
    check_diagram(&r.diagram, &input.samples(), r.metric == MetricSpec::Uniform);
    true
}

/// Every certificate property on one diagram. `uniform`: regions are convex, so no
/// witness and no orphan may exist.
pub fn check_diagram(d: &Diagram, samples: &[[f64; 2]], uniform: bool) {
    let c = certify(d, &CertifyOptions::default().max_depth(MAX_DEPTH));
    for w in &c.witnesses {
        assert!(
            verify_witness(d, w).is_ok(),
            "certificate witness does not verify: {w:?}"
        );
    }
    for o in &c.orphans {
        let owners = d.nearest_sites(o.point).expect("orphan points lie in the domain");
        assert!(
            owners.contains(&o.site),
            "orphan point not owned by its site: {o:?}, owners {owners:?}"
        );
        assert_ne!(o.point, d.sites()[o.site], "an orphan point is cut off from its site");
    }
    assert_eq!(c.contradiction(), None, "the verdict contradicts the evidence: {c:?}");
    assert!(
        c.stats.deepest <= MAX_DEPTH,
        "deepest {} beyond the limit",
        c.stats.deepest
    );
    if uniform {
        assert!(
            c.witnesses.is_empty() && c.orphans.is_empty(),
            "a uniform metric has convex regions: {c:?}"
        );
    }
    // eps_upper bounds the distance from every point to its nearest site
    for &q in samples.iter().chain(d.sites()) {
        let v = d.nearest_sites(q).unwrap()[0];
        assert_ne!(
            d.compare_radius(v, q, c.stats.eps_upper).unwrap(),
            Ordering::Greater,
            "eps_upper {} below the distance from {q:?} to its nearest site {v}",
            c.stats.eps_upper
        );
    }
    if c.verdict == Verdict::Certified {
        let report = walk(d, samples, |_| {}).expect("samples lie in the unit square");
        assert!(
            report.no_violation(),
            "certified, but the walk finds {:?}",
            report.violations.first()
        );
    }
}
