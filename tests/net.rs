//! Epsilon-nets, sigma and the theorems: the greedy net against exact all-pairs
//! checks, the fast packing check against brute force, sigma's rigorous upper bound
//! against sampled ratios, and the thresholds against the paper.

use orphanfree::net::{
    check_packing, check_packing_brute, cover_over_points, dw_threshold, ls_threshold, sigma_lower,
    sigma_ratio_estimate, sigma_upper, sigma_upper_piecewise_linear, Candidates, NetBuilder, NetError, Packing,
    SigmaSamples, StopAt, TheoremCheck,
};
use orphanfree::{
    jittered_grid, Diagram, Distance, Domain, InputError, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor,
};
use proptest::prelude::*;
use std::cmp::Ordering;

mod common;
use common::build::{grid_mesh, rotated, t, unit_diagram};
use common::strategies::runner;

/// Anisotropy ratio up to `ratio`, axes rotating slowly (as in benches/walk.rs).
fn smooth_pl(k: usize, ratio: f64) -> MetricField {
    let mesh = grid_mesh(k);
    let tensors = mesh
        .vertices()
        .iter()
        .map(|p| rotated(1.0 + (ratio - 1.0) * p[1], 1.0, 1.5 * p[0] + 0.7 * p[1]))
        .collect();
    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
}

/// Left half [1, 0, 1], right half [9, 0, 1].
fn pc_jump() -> MetricField {
    let mesh = grid_mesh(4);
    let tensors = (0..mesh.num_triangles())
        .map(|tri| {
            let c = mesh.triangle_corners(tri);
            let x = (c[0][0] + c[1][0] + c[2][0]) / 3.0;
            if x < 0.5 {
                t(1.0, 0.0, 1.0)
            } else {
                t(9.0, 0.0, 1.0)
            }
        })
        .collect();
    MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, tensors).unwrap())
}

fn settings() -> Vec<(&'static str, Distance, MetricField)> {
    let uniform = MetricField::Uniform(t(4.0, 1.0, 1.0));
    vec![
        ("ls uniform", Distance::LabelleShewchuk, uniform.clone()),
        ("dw uniform", Distance::DuWang, uniform),
        ("ls pl", Distance::LabelleShewchuk, smooth_pl(6, 10.0)),
        ("dw pl", Distance::DuWang, smooth_pl(6, 10.0)),
        ("ls pc", Distance::LabelleShewchuk, pc_jump()),
        ("dw pc", Distance::DuWang, pc_jump()),
    ]
}

fn diagram(distance: Distance, sites: Vec<[f64; 2]>, metric: &MetricField) -> Diagram {
    unit_diagram(distance, sites, metric.clone())
}

/// `D(v, p) <= r` exactly.
fn within(d: &Diagram, v: usize, p: [f64; 2], r: f64) -> bool {
    d.compare_radius(v, p, r).unwrap() != Ordering::Greater
}

#[test]
fn greedy_nets_satisfy_the_packing_exactly_for_every_pair() {
    for (name, distance, metric) in settings() {
        let net = NetBuilder::new(distance, Domain::unit(), &metric)
            .candidates(Candidates::PerAxis(30))
            .stop(StopAt::Count(40))
            .build()
            .unwrap();
        assert_eq!(net.count, 40, "{name}");
        assert_eq!(net.sites.len(), net.count);
        assert_eq!(net.packing, Packing::Holds, "{name}");
        let d = diagram(distance, net.sites.clone(), &metric);
        for i in 0..d.sites().len() {
            for j in 0..d.sites().len() {
                if i != j {
                    let both = within(&d, i, d.sites()[j], net.eps) && within(&d, j, d.sites()[i], net.eps);
                    assert!(!both, "{name}: sites {i} and {j} within eps = {} both ways", net.eps);
                }
            }
        }
        assert_eq!(check_packing(&d, net.eps).unwrap(), Packing::Holds, "{name}");
    }
}

#[test]
fn eps_bounds_the_cover_over_the_candidates_exactly() {
    let candidates = jittered_grid(&Domain::unit(), 25, 9);
    for (name, distance, metric) in settings() {
        let net = NetBuilder::new(distance, Domain::unit(), &metric)
            .candidates(Candidates::Points(candidates.clone()))
            .stop(StopAt::Count(30))
            .build()
            .unwrap();
        let d = diagram(distance, net.sites.clone(), &metric);
        let mut tight = false;
        for &c in &candidates {
            let v = d.nearest_sites(c).unwrap();
            assert!(
                v.iter().any(|&v| within(&d, v, c, net.eps)),
                "{name}: candidate {c:?} not covered"
            );
            // the bound is tight to rounding: some candidate is not within eps (1 - 1e-9)
            tight |= v.iter().all(|&v| !within(&d, v, c, net.eps * (1.0 - 1e-9)));
        }
        assert!(tight, "{name}: eps = {} is not the cover radius", net.eps);
        let sampled = cover_over_points(&d, &candidates).unwrap();
        assert!(sampled.lower <= net.eps, "{name}");
        assert!(
            net.eps <= sampled.upper * (1.0 + 1e-12) && sampled.upper <= net.eps * (1.0 + 1e-12),
            "{name}"
        );
    }
}

#[test]
fn history_never_increases_and_ends_at_eps() {
    for (name, distance, metric) in settings() {
        let net = NetBuilder::new(distance, Domain::unit(), &metric)
            .candidates(Candidates::Count(2000))
            .stop(StopAt::Count(120))
            .build()
            .unwrap();
        assert_eq!(net.history.len(), net.count, "{name}");
        assert!(
            net.history.windows(2).all(|w| w[1] <= w[0]),
            "{name}: {:?}",
            net.history
        );
        let last = *net.history.last().unwrap();
        assert!(
            last <= net.eps && net.eps <= last * (1.0 + 1e-12),
            "{name}: {last} vs {}",
            net.eps
        );
        // 45 x 45 jittered points plus the 4 corners
        assert_eq!(net.candidates, 45 * 45 + 4, "{name}");
    }
}

#[test]
fn eps_mode_stops_at_or_below_the_radius() {
    for (name, distance, metric) in settings() {
        let mut previous = 0;
        for e in [0.3, 0.15, 0.08] {
            let net = NetBuilder::new(distance, Domain::unit(), &metric)
                .candidates(Candidates::PerAxis(50))
                .stop(StopAt::Eps(e))
                .build()
                .unwrap();
            assert!(net.eps <= e, "{name}: eps {} > {e}", net.eps);
            assert!(net.packing.holds(), "{name}");
            // one fewer site would not have reached e
            assert!(net.history[net.count - 2] > e, "{name}");
            assert!(net.count > previous, "{name}");
            previous = net.count;
        }
    }
}

#[test]
fn exact_ties_are_extended_until_the_packing_is_strict() {
    // a regular grid under the identity: farthest-point values tie exactly
    let points: Vec<[f64; 2]> = (0..121)
        .map(|i| [(i % 11) as f64 / 10.0, (i / 11) as f64 / 10.0])
        .collect();
    let metric = MetricField::Uniform(Tensor::identity());
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        for n in [2, 5, 6, 9, 13] {
            let net = NetBuilder::new(distance, Domain::unit(), &metric)
                .candidates(Candidates::Points(points.clone()))
                .stop(StopAt::Count(n))
                .build()
                .unwrap();
            assert!(net.count >= n);
            let d = diagram(distance, net.sites.clone(), &metric);
            assert_eq!(check_packing_brute(&d, net.eps).unwrap(), Packing::Holds, "n = {n}");
        }
    }
    // the centre, then the four corners tie at 0.707 and then the four edge midpoints
    // at 0.5: stopping inside a tie run would leave a pair at distance eps both ways
    for (n, expected) in [(2, 5), (6, 9)] {
        let net = NetBuilder::new(Distance::DuWang, Domain::unit(), &metric)
            .candidates(Candidates::Points(points.clone()))
            .stop(StopAt::Count(n))
            .build()
            .unwrap();
        assert_eq!(net.count, expected, "n = {n}");
    }
}

#[test]
fn seeds_come_first_and_a_violating_seed_pair_is_reported() {
    let metric = MetricField::Uniform(Tensor::identity());
    let seeds = vec![[0.2, 0.2], [0.8, 0.7]];
    let net = NetBuilder::new(Distance::DuWang, Domain::unit(), &metric)
        .seeds(seeds.clone())
        .candidates(Candidates::PerAxis(20))
        .stop(StopAt::Count(10))
        .build()
        .unwrap();
    assert_eq!(&net.sites[..2], &seeds[..]);
    assert_eq!((net.seeds, net.count), (2, 10));
    assert!(net.packing.holds());
    // two seeds 1e-9 apart can never be packed by inserting more sites
    let close = vec![[0.5, 0.5], [0.5 + 1e-9, 0.5]];
    let net = NetBuilder::new(Distance::DuWang, Domain::unit(), &metric)
        .seeds(close)
        .candidates(Candidates::PerAxis(20))
        .stop(StopAt::Count(10))
        .build()
        .unwrap();
    assert_eq!(net.packing, Packing::Violated { i: 0, j: 1 });
    assert_eq!(net.count, 10);
}

#[test]
fn check_rejects_two_near_coincident_sites() {
    // paper, Figure 1: two sites 1e-9 apart under an isotropic metric
    let metric = MetricField::Uniform(t(2.0, 0.0, 2.0));
    let mut sites: Vec<[f64; 2]> = (0..25)
        .map(|i| [(i % 5) as f64 / 5.0 + 0.1, (i / 5) as f64 / 5.0 + 0.1])
        .collect();
    let near = [sites[7][0] + 1e-9, sites[7][1]];
    sites.push(near);
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let d = diagram(distance, sites.clone(), &metric);
        let expected = Packing::Violated { i: 7, j: 25 };
        assert_eq!(check_packing(&d, 0.1).unwrap(), expected);
        assert_eq!(check_packing_brute(&d, 0.1).unwrap(), expected);
        assert_eq!(check_packing(&d, 1e-12).unwrap(), Packing::Holds);
        assert_eq!(check_packing(&d, -1.0).unwrap(), Packing::Holds);
        assert!(matches!(check_packing(&d, f64::NAN), Err(InputError::NonFinite { .. })));
    }
}

#[test]
fn packing_ties_count_as_violations() {
    // D = 0.5 exactly both ways (identity metric): packing at 0.5 fails, just below holds
    let metric = MetricField::Uniform(Tensor::identity());
    let d = diagram(Distance::LabelleShewchuk, vec![[0.25, 0.5], [0.75, 0.5]], &metric);
    assert_eq!(check_packing(&d, 0.5).unwrap(), Packing::Violated { i: 0, j: 1 });
    assert_eq!(check_packing(&d, 0.5f64.next_down()).unwrap(), Packing::Holds);
}

#[test]
fn asymmetric_packing_needs_only_one_direction() {
    // LS per-site: from site 0 (metric 1) the other is at 0.1, from site 1 (metric 100)
    // site 0 is at 1.0: packing at eps = 0.5 holds through one direction
    let metric = MetricField::PerSite(vec![t(1.0, 0.0, 1.0), t(100.0, 0.0, 100.0)]);
    let d = diagram(Distance::LabelleShewchuk, vec![[0.4, 0.5], [0.5, 0.5]], &metric);
    assert_eq!(check_packing(&d, 0.5).unwrap(), Packing::Holds);
    assert_eq!(check_packing(&d, 1.0).unwrap(), Packing::Violated { i: 0, j: 1 });
}

#[test]
fn fast_packing_check_matches_brute_force() {
    let mut runner = runner(30, 11);
    let settings = settings();
    // up to 196 jittered sites (small grid cells, so a pruning box that is too small
    // would miss pairs), radii from well below to above the spacing 1/14
    let strategy = (0..settings.len(), 2usize..196, 0u64..1000, 0.005f64..0.15);
    runner
        .run(&strategy, |(which, n, seed, eps)| {
            let (_, distance, metric) = &settings[which];
            let mut sites = jittered_grid(&Domain::unit(), 14, seed);
            sites.truncate(n);
            let d = diagram(*distance, sites, metric);
            prop_assert_eq!(check_packing(&d, eps).unwrap(), check_packing_brute(&d, eps).unwrap());
            Ok(())
        })
        .unwrap();
}

#[test]
fn sigma_upper_bounds_every_sampled_ratio_on_pl_metrics() {
    let mut runner = runner(12, 5);
    let tensor = (0.2f64..20.0, -1.0f64..1.0, 0.2f64..20.0).prop_map(|(a, r, c)| t(a, 0.95 * r * (a * c).sqrt(), c));
    let strategy = (2usize..5, proptest::collection::vec(tensor, 25), 0u64..100);
    runner
        .run(&strategy, |(k, tensors, seed)| {
            let mesh = grid_mesh(k);
            let n = mesh.vertices().len();
            let field = PiecewiseLinear::new(mesh, tensors[..n].to_vec()).unwrap();
            let upper = sigma_upper_piecewise_linear(&field);
            let metric = MetricField::PiecewiseLinear(field);
            let samples = SigmaSamples {
                pairs: 500,
                per_element: 6,
                seed,
            };
            let lower = sigma_lower(&metric, &Domain::unit(), &samples).unwrap();
            prop_assert!(lower > 0.0 && lower <= upper, "lower {} upper {}", lower, upper);
            Ok(())
        })
        .unwrap();
}

#[test]
fn sigma_upper_is_reasonably_tight_on_a_one_dimensional_field() {
    // Q = diag(q(x), 1), q from 1 to 4: on the x axis M = diag(sqrt q, 1), and the ratio
    // for close pairs at x = 0 tends to (sqrt q)' / q = q'/(2 q^1.5) = 3/2
    let mesh = grid_mesh(4);
    let tensors = mesh.vertices().iter().map(|p| t(1.0 + 3.0 * p[0], 0.0, 1.0)).collect();
    let field = PiecewiseLinear::new(mesh, tensors).unwrap();
    let upper = sigma_upper_piecewise_linear(&field);
    let metric = MetricField::PiecewiseLinear(field);
    let close = sigma_ratio_estimate(&metric, [0.0, 0.5], [1e-6, 0.5]).unwrap();
    assert!((close - 1.5).abs() < 1e-4, "{close}");
    assert!((1.5..=1.5 * (1.0 + 1e-12)).contains(&upper), "{upper}");
    let lower = sigma_lower(&metric, &Domain::unit(), &SigmaSamples::default()).unwrap();
    assert!(lower > 1.2 && lower <= upper, "{lower}");
}

#[test]
fn sigma_of_a_uniform_metric_is_zero() {
    let metric = MetricField::Uniform(t(5.0, 2.0, 1.0));
    assert_eq!(
        sigma_lower(&metric, &Domain::unit(), &SigmaSamples::default()),
        Some(0.0)
    );
    assert_eq!(sigma_upper(&metric), Some(0.0));
    // a piecewise-linear field with equal vertex tensors is uniform too
    let mesh = grid_mesh(3);
    let n = mesh.vertices().len();
    let field = PiecewiseLinear::new(mesh, vec![t(5.0, 2.0, 1.0); n]).unwrap();
    assert_eq!(sigma_upper_piecewise_linear(&field), 0.0);
    let metric = MetricField::PiecewiseLinear(field);
    assert!(sigma_lower(&metric, &Domain::unit(), &SigmaSamples::default()).unwrap() < 1e-6);
}

#[test]
fn sigma_of_piecewise_constant_and_per_site_fields() {
    let jump = pc_jump();
    let samples = SigmaSamples::default();
    assert_eq!(sigma_lower(&jump, &Domain::unit(), &samples), Some(f64::INFINITY));
    assert_eq!(sigma_upper(&jump), None);
    // the jump at x = 0.5 is outside the domain [0, 0.4] x [0, 1]
    let left = Domain::new([0.0, 0.0], [0.4, 1.0]).unwrap();
    assert_eq!(sigma_lower(&jump, &left, &samples), Some(0.0));
    let per_site = MetricField::PerSite(vec![Tensor::identity()]);
    assert_eq!(sigma_lower(&per_site, &Domain::unit(), &samples), None);
    assert_eq!(sigma_upper(&per_site), None);
}

#[test]
fn thresholds_match_the_paper_and_the_design_notes() {
    let (dw, ls) = (dw_threshold(), ls_threshold());
    // the paper's digits (Theorems 1 and 2) are safe, and just below the roots
    assert!((0.09868..0.09869).contains(&dw), "{dw}");
    assert!((0.0584..0.0585).contains(&ls), "{ls}");
    // the roots of the proofs' bounds: 0.0986841... and 0.0584566...
    assert_eq!(format!("{dw:.7}"), "0.0986841");
    assert_eq!(format!("{ls:.7}"), "0.0584566");
    // the DW margin in f64 changes sign at the threshold (exactly checked in the unit tests)
    let f_dw = |x: f64| 1.0 / (2.0 * (1.0 + x).powi(2)) - (2.0 * x * x + 4.0 * x);
    assert!(f_dw(dw - 1e-9) > 0.0 && f_dw(dw + 1e-9) < 0.0);
}

#[test]
fn the_theorem_applies_to_a_fine_net_of_a_uniform_metric() {
    let metric = MetricField::Uniform(t(3.0, 1.0, 2.0));
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let net = NetBuilder::new(distance, Domain::unit(), &metric)
            .candidates(Candidates::PerAxis(30))
            .stop(StopAt::Count(25))
            .build()
            .unwrap();
        let d = diagram(distance, net.sites.clone(), &metric);
        let check = TheoremCheck::compute(&d, net.eps).unwrap();
        assert!(check.is_net && check.theorem_applies, "{check:?}");
        assert_eq!((check.sigma_lower, check.sigma_upper), (0.0, Some(0.0)));
        assert_eq!(check.threshold, orphanfree::net::threshold(distance));
    }
}

#[test]
fn the_theorem_decision_follows_eps_times_sigma() {
    let metric = smooth_pl(6, 10.0);
    let upper = sigma_upper(&metric).unwrap();
    let lower = sigma_lower(&metric, &Domain::unit(), &SigmaSamples::default()).unwrap();
    assert!(lower <= upper);
    let distance = Distance::DuWang;
    // eps just at the threshold / sigma: applies; a coarse net's eps: does not
    let small_eps = dw_threshold() / upper / 2.0;
    let d = diagram(distance, vec![[0.3, 0.3], [0.7, 0.7]], &metric);
    let check = TheoremCheck::new(&d, small_eps, lower, Some(upper)).unwrap();
    assert!(check.theorem_applies, "{check:?}");
    assert!(check.product.unwrap() <= check.threshold);
    let check = TheoremCheck::new(&d, 0.2, lower, Some(upper)).unwrap();
    assert!(check.is_net && !check.theorem_applies, "{check:?}");
    // no sigma bound: never applies; a packing violation: never applies
    let check = TheoremCheck::new(&d, small_eps, lower, None).unwrap();
    assert!(!check.theorem_applies && check.product.is_none());
    let close = diagram(distance, vec![[0.3, 0.3], [0.3 + 1e-9, 0.3]], &metric);
    let check = TheoremCheck::new(&close, small_eps, lower, Some(upper)).unwrap();
    assert!(!check.is_net && !check.theorem_applies);
    assert_eq!(check.packing, Packing::Violated { i: 0, j: 1 });
}

#[test]
fn bad_settings_are_rejected() {
    let uniform = MetricField::Uniform(Tensor::identity());
    let per_site = MetricField::PerSite(vec![Tensor::identity()]);
    let build = |m: &MetricField, b: fn(NetBuilder) -> NetBuilder| {
        b(NetBuilder::new(Distance::DuWang, Domain::unit(), m)).build()
    };
    assert_eq!(build(&per_site, |b| b).unwrap_err(), NetError::PerSiteMetric);
    assert_eq!(
        build(&uniform, |b| b.stop(StopAt::Count(0))).unwrap_err(),
        NetError::ZeroCount
    );
    assert_eq!(
        build(&uniform, |b| b.stop(StopAt::Eps(-1.0))).unwrap_err(),
        NetError::BadEps { eps: -1.0 }
    );
    // the messages name the rule as written
    assert_eq!(
        NetError::ZeroCount.to_string(),
        "stop rule: Count(0) without seeds: a net needs at least one site"
    );
    assert_eq!(
        NetError::BadEps { eps: f64::NAN }.to_string(),
        "stop rule: Eps(NaN): the radius must be finite and >= 0"
    );
    assert_eq!(
        build(&uniform, |b| b.candidates(Candidates::Points(vec![]))).unwrap_err(),
        NetError::NoCandidates
    );
    assert!(matches!(
        build(&uniform, |b| b.candidates(Candidates::Points(vec![[0.5, 2.0]]))),
        Err(NetError::Input(InputError::OutsideDomain { .. }))
    ));
    assert!(matches!(
        build(&uniform, |b| b.seeds(vec![[0.5, 0.5], [0.5, 0.5]])),
        Err(NetError::Input(InputError::DuplicateSite { first: 0, second: 1 }))
    ));
}

#[test]
fn ls_with_piecewise_constant_drops_ambiguous_candidates() {
    let metric = pc_jump();
    // candidates on the jump line x = 0.5 have no Labelle/Shewchuk metric
    let points = vec![[0.5, 0.3], [0.2, 0.2], [0.8, 0.8], [0.5, 0.9]];
    let net = NetBuilder::new(Distance::LabelleShewchuk, Domain::unit(), &metric)
        .candidates(Candidates::Points(points.clone()))
        .stop(StopAt::Count(4))
        .build()
        .unwrap();
    assert_eq!((net.candidates, net.count), (2, 2));
    let err = NetBuilder::new(Distance::LabelleShewchuk, Domain::unit(), &metric)
        .seeds(vec![[0.5, 0.3]])
        .build()
        .unwrap_err();
    assert!(matches!(
        err,
        NetError::Input(InputError::AmbiguousSiteMetric { site: 0, .. })
    ));
    // under Du/Wang they are fine (the smallest of the adjacent tensors applies)
    let net = NetBuilder::new(Distance::DuWang, Domain::unit(), &metric)
        .candidates(Candidates::Points(points))
        .stop(StopAt::Count(4))
        .build()
        .unwrap();
    assert_eq!(net.count, 4);
}

#[test]
fn cover_over_points_encloses_known_distances() {
    let metric = MetricField::Uniform(t(4.0, 0.0, 1.0));
    let d = diagram(Distance::DuWang, vec![[0.0, 0.0], [1.0, 1.0]], &metric);
    // (0.5, 0): D from site 0 = sqrt(4 * 0.25) = 1; (0, 0.5): 0.5; (1, 0.9): 0.1
    let c = cover_over_points(&d, &[[0.0, 0.5], [0.5, 0.0], [1.0, 0.9]]).unwrap();
    assert!(c.lower <= 1.0 && 1.0 <= c.upper, "{c:?}");
    assert!(c.upper - c.lower < 1e-12);
    assert_eq!(c.farthest, Some((1, 0)));
    let empty = cover_over_points(&d, &[]).unwrap();
    assert_eq!((empty.upper, empty.farthest), (0.0, None));
    assert!(cover_over_points(&d, &[[2.0, 0.0]]).is_err());
}
