//! Walk throughput: segments per second for 10k sites and 100k samples.
//! Run: `cargo bench --bench walk`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use orphanfree::{jittered_grid, walk, Diagram, Distance, Domain, Mesh, MetricField, PiecewiseLinear, Tensor};
use std::time::Instant;

fn smooth_pl(k: usize) -> MetricField {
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
    // anisotropy ratio up to 10, rotating slowly
    let tensors = vertices
        .iter()
        .map(|p| {
            let th = 1.5 * p[0] + 0.7 * p[1];
            let (l1, l2) = (1.0 + 9.0 * p[1], 1.0);
            let (c, s) = (th.cos(), th.sin());
            Tensor::new(l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c).unwrap()
        })
        .collect();
    MetricField::PiecewiseLinear(PiecewiseLinear::new(Mesh::new(vertices, triangles).unwrap(), tensors).unwrap())
}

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
