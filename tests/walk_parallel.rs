//! The parallel walk gives the same report for any number of threads, the same
//! verdicts as the exact-only walk, and the same site and competitor for every sample as
//! the walk without pruning ([`common::brute`]): on random diagrams of every metric kind
//! and both distances, and on adversarial ones (sites one ulp apart, exact ties, extreme
//! magnitudes).

use orphanfree::internals::with_exact_only;
use orphanfree::predicates::proven_farther_on_segment;
use orphanfree::{
    jittered_grid, walk, Diagram, Distance, Domain, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor, WalkReport,
};
use proptest::prelude::*;
use std::cell::Cell;

mod common;
use common::brute::{self, Outcome};
use common::build::{build, field, grid_mesh, rotated, t, unit_diagram, Kind};
use common::strategies::{distance, kind, runner, sites, tensor as tensor_strategy};

use common::lcg as rng;

fn tensor(s: &mut u64, ratio: f64) -> Tensor {
    let (l1, l2, th) = (1.0 + ratio * rng(s), 1.0 + rng(s), 3.2 * rng(s));
    rotated(l1, l2, th)
}

/// Diagrams of every metric kind, both distances, some with near-coincident sites.
fn diagrams() -> Vec<Diagram> {
    let mut s = 99u64;
    let mut out = Vec::new();
    for case in 0..8 {
        let mesh = grid_mesh(3);
        let mut sites: Vec<[f64; 2]> = (0..30).map(|_| [rng(&mut s), rng(&mut s)]).collect();
        // a pair one ulp apart forces ties and the exact stage
        let p = sites[0];
        sites.push([p[0].next_up(), p[1]]);
        let ratio = if case % 2 == 0 { 40.0 } else { 3.0 };
        let (distance, metric) = match case % 4 {
            0 => (
                Distance::LabelleShewchuk,
                MetricField::PerSite(sites.iter().map(|_| tensor(&mut s, ratio)).collect()),
            ),
            1 => (Distance::DuWang, MetricField::Uniform(tensor(&mut s, ratio))),
            2 => {
                let ts = (0..mesh.num_triangles()).map(|_| tensor(&mut s, ratio)).collect();
                (
                    Distance::DuWang,
                    MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, ts).unwrap()),
                )
            }
            _ => {
                let ts = (0..mesh.vertices().len()).map(|_| tensor(&mut s, ratio)).collect();
                (
                    Distance::DuWang,
                    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, ts).unwrap()),
                )
            }
        };
        out.push(unit_diagram(distance, sites, metric));
    }
    out
}

fn walk_on(threads: usize, d: &Diagram, samples: &[[f64; 2]]) -> WalkReport {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| walk(d, samples, |_| {}).unwrap())
}

#[test]
fn the_report_is_the_same_for_one_and_three_threads() {
    let mut violated = 0;
    for (k, d) in diagrams().iter().enumerate() {
        // many chunks; for one diagram also more than one batch of progress reports
        let n = if k == 0 { 260 } else { 120 };
        let samples = jittered_grid(d.domain(), n, 4);
        let one = walk_on(1, d, &samples);
        let three = walk_on(3, d, &samples);
        assert_eq!(one, three);
        assert_eq!(one.samples, samples.len());
        violated += usize::from(!one.no_violation());
    }
    assert!(violated >= 2, "some diagrams must have violations: {violated}");
}

#[test]
fn the_parallel_walk_agrees_with_the_exact_only_walk() {
    for d in diagrams() {
        let samples = jittered_grid(d.domain(), 20, 8);
        let fast = walk(&d, &samples, |_| {}).unwrap();
        let exact = with_exact_only(|| walk(&d, &samples, |_| {}).unwrap());
        assert_eq!(fast.violations.len(), exact.violations.len());
        for (a, b) in fast.violations.iter().zip(&exact.violations) {
            assert_eq!((a.sample, a.witness.site), (b.sample, b.witness.site));
        }
        // the exact-only mode reached the worker threads: no sign came from a filter
        assert_eq!(exact.stages.filter + exact.stages.static_filter, 0);
        assert!(exact.stages.exact > 0);
    }
}

#[test]
fn walk_json_is_byte_identical_for_any_thread_count() {
    let input = common::example("crossing_ls.json");
    let run = |threads: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_orphanfree"))
            .args(["walk", input.to_str().unwrap(), "--json", "--grid", "300"])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "the crossing example has violations");
        out.stdout
    };
    let one = run("1");
    assert!(one.len() > 1000);
    assert_eq!(one, run("2"));
    assert_eq!(one, run("5"));
}

#[test]
fn a_streamed_samples_file_gives_the_same_json_as_the_same_points_in_memory() {
    // `--grid` walks points held in memory; `--samples` streams a file in batches. The
    // same points in the same order must give the same report, byte for byte, across
    // more than one batch (65,536 points) and with violations in both batches.
    let input = common::example("crossing_ls.json");
    let parsed = orphanfree::io::read_input(&input).unwrap();
    let n = 300;
    let points = orphanfree::jittered_grid_for(parsed.diagram.domain(), parsed.diagram.metric(), n, 9);
    let text = format!(
        "{{\"samples\": [{}]}}",
        points
            .iter()
            .map(|p| format!("[{:?}, {:?}]", p[0], p[1]))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let file = common::temp_file("samples.json", &text);
    let run = |extra: &[&str]| {
        let mut args = vec!["walk", input.to_str().unwrap(), "--json"];
        args.extend_from_slice(extra);
        let r = common::run(&args);
        assert_eq!(r.code, 1, "{}", r.stderr);
        r.stdout
    };
    let grid = run(&["--grid", &n.to_string(), "--seed", "9"]);
    let streamed = run(&["--samples", file.to_str().unwrap()]);
    assert!(grid.matches("\"sample\"").count() > 100);
    assert_eq!(grid, streamed);
}

/// What [`cross_check`] compared.
#[derive(Debug, Default, Clone, Copy)]
struct Compared {
    /// Samples compared with the unpruned walk.
    samples: usize,
    /// Of those, samples with a violation.
    violations: usize,
    /// Samples the unpruned walk leaves to the edge closure rule (not compared).
    along_edge: usize,
}

/// The walk on two threads equals the walk on one thread (the whole report, on copies of
/// the samples filling more than one parallel chunk of 1024), the exact-only walk (the
/// violating samples, sites and competitors), and the unpruned walk (the outcome of every
/// sample it decides). Returns the walk's outcomes.
fn cross_check(name: &str, d: &Diagram, samples: &[[f64; 2]]) -> (Compared, Vec<Outcome>) {
    let copies = samples.repeat(1024 / samples.len() + 1);
    let parallel = walk_on(2, d, &copies);
    assert_eq!(parallel, walk_on(1, d, &copies), "{name}: parallel against sequential");
    let all = brute::outcomes(&parallel);
    let outcomes = all[..samples.len()].to_vec();
    assert!(
        all.chunks(samples.len()).all(|c| c == outcomes),
        "{name}: copies of a sample have one outcome"
    );
    let exact = with_exact_only(|| walk(d, samples, |_| {}).unwrap());
    assert_eq!(outcomes, brute::outcomes(&exact), "{name}: against the exact-only walk");
    let mut compared = Compared::default();
    for (k, (&fast, unpruned)) in outcomes.iter().zip(brute::walk(d, samples)).enumerate() {
        if unpruned == Outcome::AlongEdge {
            compared.along_edge += 1;
            continue;
        }
        assert_eq!(
            fast, unpruned,
            "{name}: sample {k} {:?} against the unpruned walk",
            samples[k]
        );
        compared.samples += 1;
        compared.violations += usize::from(fast != Outcome::Stays);
    }
    (compared, outcomes)
}

/// `n` x `n` jittered samples followed by the sites themselves.
fn samples_and_sites(d: &Diagram, n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut samples = jittered_grid(d.domain(), n, seed);
    samples.extend_from_slice(d.sites());
    samples
}

#[test]
fn the_walk_equals_the_unpruned_walk_on_every_metric_kind_and_both_distances() {
    let mut s = 2024u64;
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        for kind in Kind::ALL.into_iter().filter(|k| k.allows(distance)) {
            let mut violations = 0;
            // mild fields with many sites, strong ones with few (large regions, which
            // strong anisotropy bends out of star shape)
            for (ratio, n) in [(3.0, 20), (100.0, 6)] {
                let sites: Vec<[f64; 2]> = (0..n).map(|_| [rng(&mut s), rng(&mut s)]).collect();
                let tensors: Vec<Tensor> = (0..16).map(|_| tensor(&mut s, ratio)).collect();
                let metric = field(kind, grid_mesh(3), sites.len(), &tensors).unwrap();
                let d = unit_diagram(distance, sites, metric);
                let name = format!("{distance:?} {kind:?} ratio {ratio}");
                let (c, _) = cross_check(&name, &d, &samples_and_sites(&d, 12, 6));
                assert!(c.along_edge <= 2, "{name}: {c:?}");
                violations += c.violations;
            }
            // a uniform metric has convex regions; every other kind here has violations
            if kind == Kind::Uniform {
                assert_eq!(violations, 0, "{distance:?} {kind:?}");
            } else {
                assert!(
                    violations > 0,
                    "{distance:?} {kind:?}: the comparison must see violations"
                );
            }
        }
    }
}

/// Random tensors of a field, with `sites` sites.
fn random_field(kind: Kind, sites: usize, s: &mut u64) -> MetricField {
    let tensors: Vec<Tensor> = (0..16).map(|_| tensor(s, 20.0)).collect();
    field(kind, grid_mesh(2), sites, &tensors).unwrap()
}

#[test]
fn the_walk_equals_the_unpruned_walk_on_sites_one_ulp_apart() {
    let mut s = 5u64;
    let mut exact = 0;
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        for kind in Kind::ALL.into_iter().filter(|k| k.allows(distance)) {
            let mut sites: Vec<[f64; 2]> = (0..8).map(|_| [rng(&mut s), rng(&mut s)]).collect();
            let p = sites[0];
            sites.push([p[0].next_up(), p[1]]);
            sites.push([p[0], p[1].next_up()]);
            sites.push([p[0].next_down(), p[1].next_down()]);
            let metric = random_field(kind, sites.len(), &mut s);
            let d = unit_diagram(distance, sites, metric);
            let mut samples = samples_and_sites(&d, 10, 2);
            // samples next to the cluster, one ulp off its sites and beside it
            samples.extend([
                [p[0].next_up().next_up(), p[1]],
                [p[0], p[1].next_down()],
                [p[0] + 1e-3, p[1] + 1e-3],
                [p[0] - 0.1, p[1]].map(|x| x.clamp(0.0, 1.0)),
            ]);
            let name = format!("{distance:?} {kind:?}");
            cross_check(&name, &d, &samples);
            exact += walk(&d, &samples, |_| {}).unwrap().stages.exact;
        }
    }
    // under one tensor for both, sites one ulp apart are told apart by the exact stage
    assert!(exact > 0, "the exact stage must decide some signs");
}

#[test]
fn the_walk_equals_the_unpruned_walk_on_exact_ties() {
    // a 3 x 3 lattice of sites under one tensor per diagram (uniform, equal per-site or
    // mesh tensors) or the identity and diag(30, 1) alternating on the mesh: lattice
    // samples at multiples of 1/8 lie on bisectors, and cell corners are 4-way ties
    let sites: Vec<[f64; 2]> = (0..3)
        .flat_map(|j| (0..3).map(move |i| [0.25 + 0.25 * i as f64, 0.25 + 0.25 * j as f64]))
        .collect();
    let lattice: Vec<[f64; 2]> = (0..=8)
        .flat_map(|j| (0..=8).map(move |i| [i as f64 / 8.0, j as f64 / 8.0]))
        .collect();
    let (mut ties, mut violations) = (0, 0);
    for tensors in [
        vec![Tensor::identity()],
        vec![t(2.0, 0.0, 1.0)],
        vec![Tensor::identity(), t(30.0, 0.0, 1.0)],
    ] {
        for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
            for kind in Kind::ALL.into_iter().filter(|k| k.allows(distance)) {
                let metric = field(kind, grid_mesh(2), sites.len(), &tensors).unwrap();
                // an LS site on a jump between different mesh tensors is rejected
                let Ok(d) = Diagram::new(distance, Domain::unit(), sites.clone(), metric) else {
                    assert!(distance == Distance::LabelleShewchuk && tensors.len() > 1 && kind == Kind::Constant);
                    continue;
                };
                ties += lattice
                    .iter()
                    .filter(|&&q| d.nearest_sites(q).unwrap().len() > 1)
                    .count();
                let (c, _) = cross_check(&format!("{distance:?} {kind:?} {tensors:?}"), &d, &lattice);
                violations += c.violations;
            }
        }
    }
    assert!(ties > 100, "the lattice samples must tie: {ties}");
    assert!(violations > 0, "the tensor jumps must bend some regions");
}

/// `x 2^k`, exact while the result is a normal number (two factors, so each stays in
/// range).
fn pow2_scaled(x: f64, k: i32) -> f64 {
    x * 2f64.powi(k / 2) * 2f64.powi(k - k / 2)
}

/// The diagram with coordinates (and the domain) times `2^k` and tensors times `2^e`:
/// every distance is multiplied by `2^(2k + e)` (Labelle/Shewchuk and Du/Wang alike), so
/// the regions, and the walk's outcome for each scaled sample, are those of `d`.
fn scaled(d: &Diagram, k: i32, e: i32) -> Diagram {
    let p = |p: [f64; 2]| p.map(|x| pow2_scaled(x, k));
    let ts = |ts: &[Tensor]| -> Vec<Tensor> {
        ts.iter()
            .map(|t| {
                let [a, b, c] = t.entries().map(|x| pow2_scaled(x, e));
                Tensor::new(a, b, c).unwrap()
            })
            .collect()
    };
    let metric = match d.metric() {
        MetricField::Uniform(t) => MetricField::Uniform(ts(&[*t])[0]),
        MetricField::PerSite(t) => MetricField::PerSite(ts(t)),
        MetricField::PiecewiseConstant(f) => {
            assert_eq!(k, 0, "mesh coordinates stay in the range of exact point location");
            MetricField::PiecewiseConstant(PiecewiseConstant::new(f.mesh().clone(), ts(f.tensors())).unwrap())
        }
        MetricField::PiecewiseLinear(f) => {
            assert_eq!(k, 0, "mesh coordinates stay in the range of exact point location");
            MetricField::PiecewiseLinear(PiecewiseLinear::new(f.mesh().clone(), ts(f.tensors())).unwrap())
        }
    };
    let domain = Domain::new(p(d.domain().min()), p(d.domain().max())).unwrap();
    Diagram::new(d.distance(), domain, d.sites().iter().map(|&s| p(s)).collect(), metric).unwrap()
}

#[test]
fn the_walk_equals_the_unpruned_walk_at_extreme_magnitudes() {
    let mut s = 77u64;
    let mut violations = 0;
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        for kind in Kind::ALL.into_iter().filter(|k| k.allows(distance)) {
            let sites: Vec<[f64; 2]> = (0..8).map(|_| [rng(&mut s), rng(&mut s)]).collect();
            let tensors: Vec<Tensor> = (0..16).map(|_| tensor(&mut s, 60.0)).collect();
            let metric = field(kind, grid_mesh(2), sites.len(), &tensors).unwrap();
            let d = unit_diagram(distance, sites, metric);
            let samples = samples_and_sites(&d, 10, 3);
            let name = format!("{distance:?} {kind:?}");
            let (_, base) = cross_check(&name, &d, &samples);
            violations += base.iter().filter(|&&o| o != Outcome::Stays).count();
            // coordinates near 1e-300 and 1e300 (2^-997, 2^997) for uniform and per-site
            // metrics (mesh coordinates must stay in the range of exact point location),
            // tensors near 1e300 and 1e-300 for every kind
            let scalings: &[(i32, i32)] = match kind {
                Kind::Uniform | Kind::PerSite => &[(-997, 0), (997, 0), (-997, 997), (997, -997), (0, 997), (0, -997)],
                _ => &[(0, 997), (0, -997)],
            };
            for &(k, e) in scalings {
                let name = format!("{name} coordinates 2^{k} tensors 2^{e}");
                let samples: Vec<[f64; 2]> = samples.iter().map(|q| q.map(|x| pow2_scaled(x, k))).collect();
                let (_, outcomes) = cross_check(&name, &scaled(&d, k, e), &samples);
                assert_eq!(outcomes, base, "{name}: against scale 1");
            }
        }
    }
    assert!(
        violations > 10,
        "the scaled diagrams must have violations: {violations}"
    );
}

/// Random diagrams of every kind (fixed seed): the walk equals the unpruned walk, and the
/// pruning filter of the piecewise-linear Du/Wang walk never proves farther a competitor
/// that is closer somewhere on the segment. The cases are counted so that the test fails
/// if they compare nothing: violations must occur, and the filter must prune.
#[test]
fn pruning_never_drops_a_competitor_the_unpruned_walk_needs() {
    let mut runner = runner(64, 13);
    let strategy = (
        kind(),
        distance(),
        sites(14),
        proptest::collection::vec(tensor_strategy(0.05, 20.0, 0.99), 1..10),
        0u64..1000,
    );
    let (violations, closer, pruned) = (Cell::new(0), Cell::new(0), Cell::new(0));
    runner
        .run(&strategy, |(kind, distance, sites, tensors, seed)| {
            // invalid combinations (per-site with DW, LS site on a tensor jump) are errors
            let built = build(kind, distance, sites, &tensors);
            prop_assume!(built.is_ok());
            let d = built.unwrap();
            let samples = samples_and_sites(&d, 8, seed);
            let report = walk(&d, &samples, |_| {}).unwrap();
            for (k, (fast, unpruned)) in brute::outcomes(&report)
                .into_iter()
                .zip(brute::walk(&d, &samples))
                .enumerate()
            {
                if unpruned != Outcome::AlongEdge {
                    prop_assert_eq!(fast, unpruned, "sample {} {:?}", k, samples[k]);
                    violations.set(violations.get() + usize::from(fast != Outcome::Stays));
                }
            }
            if d.distance() == Distance::DuWang && kind == Kind::Linear {
                // the filter's claim holds for any segment from a site, owned or not
                for &q in samples.iter().take(24) {
                    for v in 0..d.sites().len() {
                        let vp = d.sites()[v];
                        if vp == q {
                            continue;
                        }
                        let hull = brute::tensor_hull(&d, &brute::pieces(&d, vp, q)).expect("finite tensors");
                        let needed = brute::closer_somewhere(&d, v, q);
                        for w in (0..d.sites().len()).filter(|&w| w != v) {
                            let farther = proven_farther_on_segment(&hull, vp, q, d.sites()[w]);
                            prop_assert!(
                                !(farther && needed.contains(&w)),
                                "site {} proven farther on [{:?}, {:?}]",
                                w,
                                vp,
                                q
                            );
                            pruned.set(pruned.get() + usize::from(farther));
                        }
                        closer.set(closer.get() + needed.len());
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    let (violations, closer, pruned) = (violations.get(), closer.get(), pruned.get());
    assert!(
        violations >= 20 && closer >= 500 && pruned >= 50,
        "{violations} violating samples; piecewise-linear Du/Wang: {closer} closer competitors, {pruned} pruned"
    );
}

/// The walk's own switch for pruning (`certify::with_no_pruning`: every site a
/// competitor, no bound, no shortcut) gives the same report, witnesses included, on
/// every metric kind and both distances, on one thread and on several.
#[test]
fn the_walk_equals_its_unpruned_run_witness_for_witness() {
    let mut s = 5u64;
    let mut all = diagrams();
    let mesh = grid_mesh(3);
    let ls = Distance::LabelleShewchuk;
    let sites = |s: &mut u64| (0..25).map(|_| [rng(s), rng(s)]).collect::<Vec<_>>();
    let pl: Vec<Tensor> = (0..mesh.vertices().len()).map(|_| tensor(&mut s, 40.0)).collect();
    let pc: Vec<Tensor> = (0..mesh.num_triangles()).map(|_| tensor(&mut s, 40.0)).collect();
    all.push(unit_diagram(
        ls,
        sites(&mut s),
        MetricField::Uniform(tensor(&mut s, 40.0)),
    ));
    all.push(unit_diagram(
        ls,
        sites(&mut s),
        MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh.clone(), pl).unwrap()),
    ));
    all.push(unit_diagram(
        Distance::DuWang,
        sites(&mut s),
        MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, pc).unwrap()),
    ));
    let mut violated = 0;
    for d in &all {
        let samples = jittered_grid(d.domain(), 24, 3);
        let pruned = walk_on(2, d, &samples);
        // the switch is read on the thread that calls walk, so it goes inside install
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let unpruned = pool.install(|| orphanfree::certify::with_no_pruning(|| walk(d, &samples, |_| {}).unwrap()));
        assert_eq!(pruned.violations, unpruned.violations);
        assert_eq!(pruned.segments, unpruned.segments);
        // every other site was decided as a competitor of every segment
        assert!(unpruned.competitors > pruned.competitors);
        violated += usize::from(!pruned.no_violation());
    }
    assert!(
        violated >= 3,
        "the test must see violations: {violated} diagrams had some"
    );
}

/// The walk rescales a diagram exactly before walking it, so at extreme magnitudes it
/// finds the same violations (at the same sites, parameters and input samples) with no
/// more exact signs than at scale 1: the cost does not explode.
#[test]
fn extreme_magnitudes_cost_what_scale_one_costs() {
    let sites = vec![[0.45, 0.5], [0.55, 0.5], [0.3, 0.2]];
    let metric = MetricField::PerSite(vec![
        Tensor::new(1.0, 0.0, 50.0).unwrap(),
        Tensor::new(50.0, 0.0, 1.0).unwrap(),
        Tensor::new(3.0, 1.0, 2.0).unwrap(),
    ]);
    let d = unit_diagram(Distance::LabelleShewchuk, sites, metric);
    let samples = orphanfree::jittered_grid(d.domain(), 40, 5);
    let base = walk(&d, &samples, |_| {}).unwrap();
    assert!(base.violations.len() > 100, "{}", base.violations.len());
    for (k, e) in [(-997, 0), (997, 0), (-997, 997), (0, -997)] {
        let scaled_samples: Vec<[f64; 2]> = samples.iter().map(|q| q.map(|x| pow2_scaled(x, k))).collect();
        let r = walk(&scaled(&d, k, e), &scaled_samples, |_| {}).unwrap();
        assert_eq!(r.violations.len(), base.violations.len(), "2^{k}, 2^{e}");
        for (a, b) in base.violations.iter().zip(&r.violations) {
            assert_eq!(
                (a.sample, a.witness.site, a.witness.competitor),
                (b.sample, b.witness.site, b.witness.competitor)
            );
            assert_eq!(a.witness.t, b.witness.t, "2^{k}, 2^{e}");
            assert_eq!(b.witness.point, scaled_samples[b.sample], "the input's sample");
        }
        assert!(
            r.stages.exact <= base.stages.exact,
            "2^{k}, 2^{e}: {:?} against {:?}",
            r.stages,
            base.stages
        );
    }
}
