//! Certificate cost on greedy asymmetric nets (the farthest-point construction of
//! `orphanfree::net`) of 1k, 10k and 100k sites over smooth piecewise-linear metrics with
//! anisotropy ratio 10 on a coarse (8 x 8) and a fine (32 x 32) grid mesh, for both
//! distances, side by side with a floating-point raster baseline at 100 pixels per site
//! (`baseline/mod.rs`: label pixels by nearest site, count components per label; not
//! rigorous). Prints a table; run with `cargo bench --bench certify` (add `-- quick` to
//! skip the 100k case).

use orphanfree::certify::{certify, CertifyOptions};
use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{Diagram, Distance, Domain};
use std::time::Instant;

mod baseline;
mod common;
use common::smooth_pl;

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let sizes: &[usize] = if quick {
        &[1_000, 10_000]
    } else {
        &[1_000, 10_000, 100_000]
    };
    println!(
        "| distance | mesh | sites | verdict | certify (s) | cells per site | eps upper | raster (s) | raster split labels | certify / raster |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for k in [8, 32] {
        let metric = smooth_pl(k);
        for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
            for &n in sizes {
                let net = NetBuilder::new(distance, Domain::unit(), &metric)
                    .stop(StopAt::Count(n))
                    .build()
                    .unwrap();
                let d = Diagram::new(distance, Domain::unit(), net.sites, metric.clone()).unwrap();
                let start = Instant::now();
                let c = certify(&d, &CertifyOptions::default()).unwrap();
                let secs = start.elapsed().as_secs_f64();
                let side = ((100 * n) as f64).sqrt().round() as usize;
                let start = Instant::now();
                let r = baseline::raster(&d, side);
                let raster_secs = start.elapsed().as_secs_f64();
                println!(
                    "| {distance:?} | {k}x{k} | {n} | {} | {secs:.2} | {:.1} | {:.4} | {raster_secs:.2} | {} | {:.2} |",
                    c.verdict.as_str(),
                    c.stats.cells_per_site,
                    c.stats.eps_upper,
                    r.split_labels,
                    secs / raster_secs
                );
            }
        }
    }
}
