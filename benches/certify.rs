//! Certificate cost on greedy asymmetric nets (the farthest-point construction of
//! `orphanfree::net`) of 1k, 10k and 100k sites over a smooth piecewise-linear metric
//! with anisotropy ratio 10, for both distances. Prints a table; run with
//! `cargo bench --bench certify` (add `-- quick` to skip the 100k case).

use orphanfree::certify::{certify, CertifyOptions};
use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{Diagram, Distance, Domain, Mesh, MetricField, PiecewiseLinear, Tensor};
use std::time::Instant;

/// A 32 x 32 grid mesh of the unit square; tensors with eigenvalues 1 and up to 10,
/// axes rotating slowly.
fn smooth_pl() -> MetricField {
    let k = 32;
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

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let metric = smooth_pl();
    let sizes: &[usize] = if quick { &[1_000, 10_000] } else { &[1_000, 10_000, 100_000] };
    println!("| distance | sites | verdict | time (s) | cells | cells per site | eps upper |");
    println!("|---|---|---|---|---|---|---|");
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let mut previous: Option<f64> = None;
        for &n in sizes {
            let net = NetBuilder::new(distance, Domain::unit(), &metric).stop(StopAt::Count(n)).build().unwrap();
            let sites = net.sites;
            let d = Diagram::new(distance, Domain::unit(), sites, metric.clone()).unwrap();
            let start = Instant::now();
            let c = certify(&d, &CertifyOptions::default(), &|_, _| {}).unwrap();
            let secs = start.elapsed().as_secs_f64();
            println!(
                "| {distance:?} | {} | {} | {secs:.2} | {} | {:.2} | {:.4} |",
                n,
                c.verdict.as_str(),
                c.stats.cells,
                c.stats.cells_per_site,
                c.stats.eps_upper
            );
            if let Some(p) = previous {
                println!("|  |  | growth x{:.1} |  |  |  |  |", secs / p);
            }
            previous = Some(secs);
        }
    }
}
