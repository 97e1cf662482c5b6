//! Walk throughput: segments per second for 10k sites and 100k samples.
//! Run: `cargo bench --bench walk`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use orphanfree::{jittered_grid, walk, Diagram, Distance, Domain, MetricField, Tensor};
use std::time::Instant;

mod common;
use common::smooth_pl;

fn bench(crit: &mut Criterion) {
    let domain = Domain::unit();
    let sites = jittered_grid(&domain, 100, 1); // 10k sites
    let samples = jittered_grid(&domain, 316, 2); // ~100k samples
    let configs: Vec<(&str, Distance, MetricField)> = vec![
        (
            "ls_uniform",
            Distance::LabelleShewchuk,
            MetricField::Uniform(Tensor::new(4.0, 1.0, 1.0).unwrap()),
        ),
        (
            "dw_uniform",
            Distance::DuWang,
            MetricField::Uniform(Tensor::new(4.0, 1.0, 1.0).unwrap()),
        ),
        ("ls_pl_ratio10", Distance::LabelleShewchuk, smooth_pl(32)),
        ("dw_pl_ratio10", Distance::DuWang, smooth_pl(32)),
    ];
    let mut g = crit.benchmark_group("walk_10k_sites_100k_samples");
    g.sample_size(10);
    g.throughput(Throughput::Elements(samples.len() as u64));
    for (name, distance, metric) in configs {
        let d = Diagram::new(distance, domain, sites.clone(), metric).unwrap();
        let start = Instant::now();
        let r = walk(&d, &samples, |_| {}).unwrap();
        let secs = start.elapsed().as_secs_f64();
        println!(
            "{name}: {} segments in {secs:.2} s = {:.0} segments/s, {} violations; of {} signs: static filter {}, dynamic filter {}, exact {}",
            r.segments,
            r.segments as f64 / secs,
            r.violations.len(),
            r.stages.total(),
            r.stages.static_filter,
            r.stages.filter,
            r.stages.exact
        );
        g.bench_function(name, |b| b.iter(|| walk(&d, &samples, |_| {}).unwrap().segments));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
