//! The parallel walk gives the same report for any number of threads, and the same
//! verdicts as the exact-only walk.

use orphanfree::arith::with_exact_only;
use orphanfree::{
    jittered_grid, walk, Diagram, Distance, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor, WalkReport,
};

mod common;
use common::build::{grid_mesh, rotated, unit_diagram};

fn rng(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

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
