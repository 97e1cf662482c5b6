//! Greedy eps-nets on a smooth piecewise-linear metric (anisotropy ratio 10, 2048
//! triangles): 10k sites from 100k candidates (criterion) and 100k sites from 1M
//! candidates (one-off timing), plus the packing check and sigma's upper bound.
//! Run: `cargo bench --bench net`.

use criterion::{criterion_group, criterion_main, Criterion};
use orphanfree::net::{
    check_packing, sigma_lower, sigma_upper, threshold, Candidates, NetBuilder, SigmaSamples, StopAt,
};
use orphanfree::{Diagram, Distance, Domain, MetricField};
use std::time::Instant;

mod common;
use common::smooth_pl;

fn build(distance: Distance, metric: &MetricField, sites: usize, candidates: usize) -> orphanfree::net::Net {
    NetBuilder::new(distance, Domain::unit(), metric)
        .candidates(Candidates::Count(candidates))
        .stop(StopAt::Count(sites))
        .build()
        .unwrap()
}

/// One timed run per configuration, printed as a table row, with sigma's bounds and
/// the product `eps * sigma_upper` that Theorems 1 and 2 compare with their thresholds
/// (here `eps` is the cover bound over the candidates, not the whole domain).
fn table(metric: &MetricField) {
    let start = Instant::now();
    let upper = sigma_upper(metric).unwrap();
    let upper_ms = start.elapsed().as_secs_f64() * 1e3;
    let start = Instant::now();
    let lower = sigma_lower(metric, &Domain::unit(), &SigmaSamples::default()).unwrap();
    let lower_ms = start.elapsed().as_secs_f64() * 1e3;
    println!("sigma: rigorous upper bound {upper:.4} ({upper_ms:.1} ms), sampled lower estimate {lower:.4} ({lower_ms:.0} ms)");
    println!("| distance | sites | candidates | net | packing check on the diagram | eps | packing | eps * sigma_upper | threshold |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (sites, candidates) in [(10_000, 100_000), (100_000, 1_000_000)] {
        for (name, distance) in [("LS", Distance::LabelleShewchuk), ("DW", Distance::DuWang)] {
            let start = Instant::now();
            let net = build(distance, metric, sites, candidates);
            let secs = start.elapsed().as_secs_f64();
            let d = Diagram::new(distance, Domain::unit(), net.sites.clone(), metric.clone()).unwrap();
            let start = Instant::now();
            let packing = check_packing(&d, net.eps).unwrap();
            let check = start.elapsed().as_secs_f64();
            println!(
                "| {name} | {} | {} | {secs:.2} s | {check:.2} s | {:.5} | {packing:?} | {:.4} | {:.5} |",
                net.count,
                net.candidates,
                net.eps,
                net.eps * upper,
                threshold(distance)
            );
        }
    }
}

fn bench(crit: &mut Criterion) {
    let metric = smooth_pl(32);
    table(&metric);
    let mut g = crit.benchmark_group("net_10k_sites_100k_candidates");
    g.sample_size(10);
    for (name, distance) in [
        ("ls_pl_ratio10", Distance::LabelleShewchuk),
        ("dw_pl_ratio10", Distance::DuWang),
    ] {
        g.bench_function(name, |b| b.iter(|| build(distance, &metric, 10_000, 100_000).count));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
