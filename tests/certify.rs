//! The whole-domain certificate: known answers and consistency with the walk.

use orphanfree::certify::{certify, CertifyOptions, Verdict};
use orphanfree::{
    jittered_grid, verify_witness, walk, Diagram, Distance, Domain, MetricField, PiecewiseConstant, PiecewiseLinear,
    Tensor,
};
use proptest::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

mod common;
use common::build::{between, crossing_pair, grid_mesh, strong_jump, t, unit_diagram};
use common::strategies::{runner, tensor, unit_point};

fn run(d: &Diagram) -> orphanfree::certify::Certificate {
    certify(d, &CertifyOptions::default().max_depth(8))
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
        let d = unit_diagram(distance, sites, MetricField::Uniform(t(5.0, 2.0, 1.0)));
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

/// `g_vw = 50 (x - .55)^2 - (x - .45)^2 - 49 (y - .5)^2` (see [`crossing_pair`]).
#[test]
fn crossing_anisotropy_has_an_orphan_and_the_witnesses_verify() {
    let d = crossing_pair();
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Orphans);
    assert_eq!(c.orphans.iter().map(|o| o.site).collect::<Vec<_>>(), vec![0]);
    let [x, y] = c.orphans[0].point;
    let g = 50.0 * (x - 0.55f64).powi(2) - (x - 0.45f64).powi(2) - 49.0 * (y - 0.5f64).powi(2);
    assert!(
        x > 0.55 && g > 0.0,
        "the orphan point lies right of the band: {:?}",
        c.orphans[0].point
    );
    assert!(!c.witnesses.is_empty());
    for w in &c.witnesses {
        assert!(verify_witness(&d, w).is_ok(), "{w:?}");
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
    let d = unit_diagram(Distance::LabelleShewchuk, sites, MetricField::PiecewiseLinear(field));
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Certified, "{:?}", c.undecided.first());
    assert!(c.stats.cells_per_site < 50.0, "{}", c.stats.cells_per_site);
}

#[test]
fn du_wang_piecewise_constant_with_one_tensor_is_certified() {
    let mesh = grid_mesh(3);
    let n = mesh.num_triangles();
    let field = PiecewiseConstant::new(mesh, vec![t(2.0, 0.7, 1.0); n]).unwrap();
    let sites = jittered_grid(&Domain::unit(), 5, 8);
    let d = unit_diagram(Distance::DuWang, sites, MetricField::PiecewiseConstant(field));
    let c = run(&d);
    assert_eq!(
        c.verdict,
        Verdict::Certified,
        "{:?} {:?}",
        c.undecided.first(),
        c.witnesses.first()
    );
}

#[test]
/// Right of x = 1/2 horizontal offsets cost 400 times more: sites on the right own thin
/// strips just left of the jump (isotropic there) that are cut off from them.
fn du_wang_piecewise_constant_with_a_strong_jump_has_orphans() {
    let d = strong_jump();
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Orphans);
    for o in &c.orphans {
        // the cut-off pieces of the right-hand sites lie left of the jump
        assert!(o.site == 1 || o.site == 2, "{o:?}");
        assert!(o.point[0] < 0.5, "{o:?}");
        assert!(d.nearest_sites(o.point).unwrap().contains(&o.site));
    }
    assert!(!c.witnesses.is_empty());
    for w in &c.witnesses {
        assert!(verify_witness(&d, w).is_ok(), "{w:?}");
    }
}

#[test]
fn a_depth_limit_of_zero_leaves_undecided_cells_but_never_a_false_certificate() {
    // the crossing pair again, with no refinement allowed: either a witness is found at a
    // root cell or the cells are undecided; never certified
    let d = crossing_pair();
    let c = certify(&d, &CertifyOptions::default().max_depth(0));
    assert_ne!(c.verdict, Verdict::Certified);
    assert_eq!(c.stats.deepest, 0);
}

/// A certified diagram has no walk violation, on random per-site, piecewise-linear and
/// piecewise-constant diagrams whose tensors vary mildly (nearly convex regions, which the
/// certificate is meant to certify) or strongly (the walk finds violations) around a base
/// tensor. The 40 cases come from a fixed seed and are counted: the test fails unless
/// both kinds of outcome occur often, so that the check is not vacuous. (At depth 5 the
/// piecewise-constant cases with tensor jumps end undecided or refuted, not certified.)
#[test]
fn certified_diagrams_never_have_walk_violations() {
    let mut runner = runner(40, 7);
    let strategy = (
        proptest::collection::vec(unit_point(), 2..10),
        proptest::collection::vec(tensor(0.2, 5.0, 0.9), 10),
        0u64..100,
        0u8..3,
        tensor(0.2, 5.0, 0.9),
        prop_oneof![Just(0.003), Just(0.02), Just(0.1), Just(1.0)],
    );
    let (certified, violated) = (AtomicUsize::new(0), AtomicUsize::new(0));
    runner
        .run(&strategy, |(mut sites, tensors, seed, kind, base, spread)| {
            // mostly mild variation around `base` (often certified), sometimes none
            let tensors: Vec<Tensor> = tensors.iter().map(|t| between(&base, t, spread)).collect();
            sites.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
            sites.dedup();
            let (distance, metric) = match kind {
                0 => (
                    Distance::LabelleShewchuk,
                    MetricField::PerSite(tensors[..sites.len()].to_vec()),
                ),
                1 => {
                    let mesh = grid_mesh(2);
                    let n = mesh.vertices().len();
                    let field = PiecewiseLinear::new(mesh, tensors[..n].to_vec()).unwrap();
                    (Distance::DuWang, MetricField::PiecewiseLinear(field))
                }
                _ => {
                    let mesh = grid_mesh(2);
                    let n = mesh.num_triangles();
                    let field = PiecewiseConstant::new(mesh, tensors[..n].to_vec()).unwrap();
                    (Distance::DuWang, MetricField::PiecewiseConstant(field))
                }
            };
            let d = unit_diagram(distance, sites, metric);
            let c = certify(&d, &CertifyOptions::default().max_depth(5));
            for w in &c.witnesses {
                prop_assert!(verify_witness(&d, w).is_ok());
            }
            let report = walk(&d, &jittered_grid(d.domain(), 20, seed), |_| {}).unwrap();
            if c.verdict == Verdict::Certified {
                certified.fetch_add(1, Ordering::Relaxed);
                prop_assert!(report.no_violation(), "{:?}", report.violations.first());
            }
            if !report.no_violation() {
                violated.fetch_add(1, Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap();
    let (certified, violated) = (certified.into_inner(), violated.into_inner());
    assert!(
        certified >= 8 && violated >= 8,
        "of 40 cases {certified} certified, {violated} with walk violations"
    );
}

/// `v = (0, 0)` with diag(1, 3) and `w = (0.1, 0)` with diag(2, 2): `g_vw = (x - 0.2)^2 -
/// 0.02 - y^2`, a hyperbola. `R_v` is the outside of both branches; the piece right of the
/// right branch, `x >= 0.2 + sqrt(0.02 + y^2)`, is cut off from `v`.
#[test]
fn an_analytically_known_orphan_is_proven_with_its_area() {
    let domain = Domain::new([-1.0, -1.0], [1.0, 1.0]).unwrap();
    let metric = MetricField::PerSite(vec![t(1.0, 0.0, 3.0), t(2.0, 0.0, 2.0)]);
    let d = Diagram::new(Distance::LabelleShewchuk, domain, vec![[0.0, 0.0], [0.1, 0.0]], metric).unwrap();
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Orphans);
    assert_eq!(c.orphans.len(), 1, "{:?}", c.orphans);
    let o = &c.orphans[0];
    assert_eq!(o.site, 0);
    let [x, y] = o.point;
    assert!(
        x >= 0.2 + (0.02 + y * y).sqrt(),
        "the point lies in the cut-off piece: {:?}",
        o.point
    );
    assert!(
        d.nearest_sites(o.point).unwrap().contains(&0),
        "the point is owned by site 0"
    );
    // area = integral over |y| <= sqrt(0.62) of (0.8 - sqrt(0.02 + y^2)) dy (Simpson)
    let ymax = 0.62f64.sqrt();
    let n = 2000;
    let f = |y: f64| 0.8 - (0.02 + y * y).sqrt();
    let hstep = 2.0 * ymax / n as f64;
    let mut area = f(-ymax) + f(ymax);
    for i in 1..n {
        area += f(-ymax + i as f64 * hstep) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    area *= hstep / 3.0;
    assert!(
        (o.area - area).abs() < 0.05 * area,
        "estimated {} vs analytic {area}",
        o.area
    );
    // the walk agrees that R_0 is not star-shaped
    assert!(!c.witnesses.is_empty());
}

fn smooth_field(k: usize, tensor: impl Fn([f64; 2]) -> Tensor) -> MetricField {
    let mesh = grid_mesh(k);
    let tensors = mesh.vertices().iter().map(|&p| tensor(p)).collect();
    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
}

#[test]
fn du_wang_piecewise_linear_with_one_tensor_is_certified() {
    let metric = smooth_field(3, |_| t(3.0, 1.0, 2.0));
    let d = unit_diagram(Distance::DuWang, jittered_grid(&Domain::unit(), 5, 2), metric);
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Certified, "{:?}", c.undecided.first());
}

#[test]
fn du_wang_on_a_fine_sample_of_a_smooth_field_is_certified() {
    let metric = smooth_field(4, |p| t(1.0 + 2.0 * p[0], 0.3 * p[1], 1.0 + p[1]));
    let d = unit_diagram(Distance::DuWang, jittered_grid(&Domain::unit(), 12, 5), metric);
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Certified, "{:?}", c.undecided.first());
    let sampled = sampled_cover(&d, &jittered_grid(d.domain(), 60, 4));
    assert!(c.stats.eps_upper >= sampled);
}

#[test]
fn du_wang_with_a_steep_field_is_not_certified_when_the_walk_finds_violations() {
    // tensors swing from diag(1, 60) to diag(60, 1) across the square
    let metric = smooth_field(2, |p| t(1.0 + 59.0 * p[0], 0.0, 60.0 - 59.0 * p[0]));
    let sites = vec![[0.2, 0.5], [0.8, 0.5], [0.5, 0.1], [0.5, 0.9]];
    let d = unit_diagram(Distance::DuWang, sites, metric);
    let report = walk(&d, &jittered_grid(d.domain(), 40, 14), |_| {}).unwrap();
    let c = run(&d);
    for w in &c.witnesses {
        assert!(verify_witness(&d, w).is_ok(), "{w:?}");
    }
    if !report.no_violation() {
        assert_ne!(c.verdict, Verdict::Certified);
    }
    assert_ne!(
        c.verdict,
        Verdict::Undecided,
        "depth 8 decides this case: {:?}",
        c.undecided.len()
    );
}

#[test]
fn cover_refinement_tightens_the_bound_and_keeps_it_above_samples() {
    let sites = jittered_grid(&Domain::unit(), 8, 3);
    let d = unit_diagram(Distance::DuWang, sites, MetricField::Uniform(t(3.0, 1.0, 1.0)));
    let coarse = certify(&d, &CertifyOptions::default().cover_depth(0)).stats.eps_upper;
    let fine = certify(&d, &CertifyOptions::default().cover_depth(3)).stats.eps_upper;
    let sampled = sampled_cover(&d, &jittered_grid(d.domain(), 80, 9));
    assert!(fine < coarse, "coarse {coarse}, fine {fine}");
    assert!(fine >= sampled, "{fine} < {sampled}");
    // the remaining excess is mostly the sampling's own gap to the true maximum
    assert!(
        fine - sampled < 0.6 * (coarse - sampled),
        "coarse {coarse}, fine {fine}, sampled {sampled}"
    );
}

/// Regression: near-coincident sites under one tensor used to need refinement down to
/// their separation along the whole bisector, and ended undecided at the depth limit.
/// With identical tensors the radial criterion holds identically on the bisector.
#[test]
fn near_coincident_sites_with_one_tensor_are_certified_without_refinement() {
    let mut sites = jittered_grid(&Domain::unit(), 10, 17);
    sites.push([0.5, 0.5]);
    sites.push([0.5 + 1e-9, 0.5]);
    sites.push([0.5, 0.5f64.next_up()]);
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let d = unit_diagram(distance, sites.clone(), MetricField::Uniform(t(4.0, 1.0, 1.0)));
        let c = run(&d);
        assert_eq!(
            c.verdict,
            Verdict::Certified,
            "{distance:?}: {} undecided",
            c.undecided.len()
        );
        assert_eq!(c.stats.deepest, 0);
    }
    // per-site tensors that happen to be equal count as one tensor too
    let metric = MetricField::PerSite(vec![t(2.0, 0.3, 1.0); sites.len()]);
    let d = unit_diagram(Distance::LabelleShewchuk, sites, metric);
    assert_eq!(run(&d).verdict, Verdict::Certified);
}
