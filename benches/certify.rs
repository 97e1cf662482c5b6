//! Certificate cost on greedy asymmetric nets (the farthest-point construction of
//! `orphanfree::net`) of 1k, 10k and 100k sites over a smooth piecewise-linear metric
//! with anisotropy ratio 10, for both distances. Prints a table; run with
//! `cargo bench --bench certify` (add `-- quick` to skip the 100k case).

use orphanfree::certify::{certify, CertifyOptions};
use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{Diagram, Distance, Domain};
use std::time::Instant;

mod common;
use common::smooth_pl;

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let metric = smooth_pl(32);
    let sizes: &[usize] = if quick {
        &[1_000, 10_000]
    } else {
        &[1_000, 10_000, 100_000]
    };
    println!("| distance | sites | verdict | time (s) | cells | cells per site | eps upper |");
    println!("|---|---|---|---|---|---|---|");
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let mut previous: Option<f64> = None;
        for &n in sizes {
            let net = NetBuilder::new(distance, Domain::unit(), &metric)
                .stop(StopAt::Count(n))
                .build()
                .unwrap();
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
