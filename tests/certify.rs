//! The whole-domain certificate: known answers and consistency with the walk.

use orphanfree::certify::{certify, CertifyOptions, Verdict};
use orphanfree::{
    jittered_grid, verify_witness, walk, Diagram, Distance, Domain, InputError, Mesh, MetricField, PiecewiseConstant,
    PiecewiseLinear, Tensor,
};
use proptest::prelude::*;

fn t(a: f64, b: f64, c: f64) -> Tensor {
    Tensor::new(a, b, c).unwrap()
}

fn run(d: &Diagram) -> orphanfree::certify::Certificate {
    certify(d, &CertifyOptions::default().max_depth(8), &|_, _| {}).unwrap()
}

fn grid_mesh(k: usize) -> Mesh {
    let mut vertices = Vec::new();
    for j in 0..=k {
        for i in 0..=k {
            vertices.push([i as f64 / k as f64, j as f64 / k as f64]);
        }
    }
    let id = |i: usize, j: usize| j * (k + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..k {
        for i in 0..k {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(vertices, triangles).unwrap()
}

/// The largest sampled `min_v D(v, q)`: a lower estimate of the cover radius.
fn sampled_cover(d: &Diagram, samples: &[[f64; 2]]) -> f64 {
    samples
        .iter()
        .map(|&q| {
            let v = d.nearest_sites(q).unwrap()[0];
            d.distance_bounds(v, q).unwrap().0.sqrt()
        })
        .fold(0.0, f64::max)
}

#[test]
fn uniform_metrics_are_certified_for_both_distances() {
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let sites = jittered_grid(&Domain::unit(), 6, 21);
        let d = Diagram::new(distance, Domain::unit(), sites, MetricField::Uniform(t(5.0, 2.0, 1.0))).unwrap();
        let c = run(&d);
        assert_eq!(c.verdict, Verdict::Certified, "{distance:?}: {:?}", c.undecided.first());
        assert!(c.witnesses.is_empty() && c.undecided.is_empty());
        // the cover bound is an upper bound of every sampled distance to the nearest site
        let sampled = sampled_cover(&d, &jittered_grid(d.domain(), 60, 4));
        assert!(c.stats.eps_upper >= sampled, "{} < {sampled}", c.stats.eps_upper);
        assert!(
            c.stats.eps_upper < 2.0 * sampled,
            "the bound should be reasonably tight"
        );
    }
}

#[test]
fn crossing_anisotropy_is_not_certified_and_the_witness_verifies() {
    let metric = MetricField::PerSite(vec![t(1.0, 0.0, 50.0), t(50.0, 0.0, 1.0)]);
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.45, 0.5], [0.55, 0.5]],
        metric,
    )
    .unwrap();
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::NotStarShaped);
    assert!(!c.witnesses.is_empty());
    for w in &c.witnesses {
        assert!(verify_witness(&d, w), "{w:?}");
    }
}

#[test]
fn a_fine_sample_of_a_smooth_metric_is_certified() {
    let mesh = grid_mesh(4);
    let tensors = mesh
        .vertices()
        .iter()
        .map(|p| t(1.0 + 2.0 * p[0], 0.3 * p[1], 1.0 + p[1]))
        .collect();
    let field = PiecewiseLinear::new(mesh, tensors).unwrap();
    let sites = jittered_grid(&Domain::unit(), 12, 5);
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        sites,
        MetricField::PiecewiseLinear(field),
    )
    .unwrap();
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Certified, "{:?}", c.undecided.first());
    assert!(c.stats.cells_per_site < 50.0, "{}", c.stats.cells_per_site);
}

#[test]
fn du_wang_on_piecewise_metrics_is_reported_unsupported() {
    let mesh = grid_mesh(1);
    let field = PiecewiseConstant::new(mesh, vec![t(1.0, 0.0, 1.0), t(100.0, 0.0, 1.0)]).unwrap();
    let d = Diagram::new(
        Distance::DuWang,
        Domain::unit(),
        vec![[0.3, 0.4]],
        MetricField::PiecewiseConstant(field),
    )
    .unwrap();
    let e = certify(&d, &CertifyOptions::default(), &|_, _| {}).unwrap_err();
    assert!(matches!(e, InputError::Unsupported { .. }));
    assert!(e.to_string().contains("walk"));
}

#[test]
fn a_depth_limit_of_zero_leaves_undecided_cells_but_never_a_false_certificate() {
    // the crossing pair again, with no refinement allowed: either a witness is found at a
    // root cell or the cells are undecided; never certified
    let metric = MetricField::PerSite(vec![t(1.0, 0.0, 50.0), t(50.0, 0.0, 1.0)]);
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.45, 0.5], [0.55, 0.5]],
        metric,
    )
    .unwrap();
    let c = certify(&d, &CertifyOptions::default().max_depth(0), &|_, _| {}).unwrap();
    assert_ne!(c.verdict, Verdict::Certified);
    assert_eq!(c.stats.deepest, 0);
}

fn tensor() -> impl Strategy<Value = Tensor> {
    (0.2f64..5.0, -1.0f64..1.0, 0.2f64..5.0).prop_map(|(a, r, c)| t(a, r * (a * c).sqrt() * 0.9, c))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn certified_diagrams_never_have_walk_violations(
        sites in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0).prop_map(|(x, y)| [x, y]), 2..10),
        tensors in proptest::collection::vec(tensor(), 10),
        seed in 0u64..100,
    ) {
        let mut sites = sites;
        sites.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        sites.dedup();
        let metric = MetricField::PerSite(tensors[..sites.len()].to_vec());
        let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), sites, metric).unwrap();
        let c = certify(&d, &CertifyOptions::default().max_depth(6), &|_, _| {}).unwrap();
        for w in &c.witnesses {
            prop_assert!(verify_witness(&d, w));
        }
        let report = walk(&d, &jittered_grid(d.domain(), 20, seed), |_| {}).unwrap();
        if c.verdict == Verdict::Certified {
            prop_assert!(report.no_violation(), "{:?}", report.violations.first());
        }
        if !report.no_violation() {
            prop_assert_ne!(c.verdict, Verdict::Certified);
        }
    }
}
