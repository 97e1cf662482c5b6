//! Walk throughput: segments per second for 10,000 sites (a jittered grid) and 1,000,000
//! samples (a jittered 1000 x 1000 grid), for both distances and uniform,
//! piecewise-constant and piecewise-linear metrics (anisotropy ratio 10, 32 x 32 grid
//! mesh), and for greedy 10,000-site nets of the 8 x 8 mesh's metric, on one thread and
//! on all threads, with the competitors decided per segment. Prints a table. Run:
//! `cargo bench --bench walk` (add `-- quick` for 100,000 samples).

use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{jittered_grid, walk, Diagram, Distance, Domain, MetricField, PiecewiseConstant, Tensor};
use std::time::Instant;

mod common;
use common::smooth_pl;

/// The smooth field's tensors, one per triangle (at its first corner).
fn smooth_pc() -> MetricField {
    let MetricField::PiecewiseLinear(f) = smooth_pl(32) else {
        unreachable!()
    };
    let tensors = (0..f.mesh().num_triangles()).map(|t| f.corner_tensors(t)[0]).collect();
    MetricField::PiecewiseConstant(PiecewiseConstant::new(f.mesh().clone(), tensors).unwrap())
}

/// The sites and the metric of one configuration.
type Input = (Vec<[f64; 2]>, MetricField);

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let domain = Domain::unit();
    let sites = jittered_grid(&domain, 100, 1);
    let samples = jittered_grid(&domain, if quick { 316 } else { 1000 }, 2);
    let uniform = || MetricField::Uniform(Tensor::new(4.0, 1.0, 1.0).unwrap());
    let net = |distance: Distance| {
        let metric = smooth_pl(8);
        let net = NetBuilder::new(distance, domain, &metric)
            .stop(StopAt::Count(10_000))
            .build()
            .unwrap();
        (net.sites, metric)
    };
    let grid = |metric: MetricField| (sites.clone(), metric);
    let configs: Vec<(&str, Distance, Input)> = vec![
        ("LS uniform", Distance::LabelleShewchuk, grid(uniform())),
        ("DW uniform", Distance::DuWang, grid(uniform())),
        ("LS piecewise-linear", Distance::LabelleShewchuk, grid(smooth_pl(32))),
        ("DW piecewise-constant", Distance::DuWang, grid(smooth_pc())),
        ("DW piecewise-linear", Distance::DuWang, grid(smooth_pl(32))),
        (
            "LS net, 8 x 8 piecewise-linear",
            Distance::LabelleShewchuk,
            net(Distance::LabelleShewchuk),
        ),
        (
            "DW net, 8 x 8 piecewise-linear",
            Distance::DuWang,
            net(Distance::DuWang),
        ),
    ];
    let threads = rayon::current_num_threads();
    println!(
        "{} sites, {} samples; segments per second on 1 thread and on {threads}",
        sites.len(),
        samples.len()
    );
    println!("| configuration | segments | 1 thread (M/s) | {threads} threads (M/s) | competitors per segment | signs per segment | exact signs |");
    println!("|---|---|---|---|---|---|---|");
    for (name, distance, (sites, metric)) in configs {
        let d = Diagram::new(distance, domain, sites, metric).unwrap();
        // every timed run walks a fresh copy, so each pays what the walk builds on
        // first use (the site tensors' filter data, the site neighborhoods)
        let timed = |pool: &rayon::ThreadPool| {
            let fresh = d.clone();
            let start = Instant::now();
            let r = pool.install(|| walk(&fresh, &samples, |_| {}).unwrap());
            (r, start.elapsed().as_secs_f64())
        };
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let all = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let (r1, s1) = timed(&one);
        let (r, s) = timed(&all);
        assert_eq!(r1, r, "the report does not depend on the thread count");
        let seg = r.segments as f64;
        println!(
            "| {name} | {} | {:.2} | {:.2} | {:.2} | {:.1} | {} |",
            r.segments,
            seg / s1 / 1e6,
            seg / s / 1e6,
            r.competitors as f64 / seg,
            r.stages.total() as f64 / seg,
            r.stages.exact
        );
    }
}
