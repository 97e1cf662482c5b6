//! Certificate cost on greedy asymmetric nets (the farthest-point construction of
//! `orphanfree::net`) of 1k, 10k and 100k sites over smooth piecewise-linear metrics with
//! anisotropy ratio 10 on a coarse (8 x 8) and a fine (32 x 32) grid mesh, for both
//! distances, side by side with a floating-point raster baseline at 100 pixels per site
//! (`baseline/mod.rs`: label pixels by nearest site, count components per label; not
//! rigorous). Prints a table; run with `cargo bench --bench certify` (add `-- quick` to
//! skip the 100k case). To profile one case, name it: `-- ls 8 10000` keeps the
//! Labelle/Shewchuk rows of the 8 x 8 mesh with 10,000 sites (`dw`, `32`, `1000`,
//! `100000` likewise; `no-raster` skips the baseline, `stats` prints every counter).

use orphanfree::certify::{certify, CertifyOptions};
use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{Diagram, Distance, Domain};
use std::time::Instant;

mod baseline;
mod common;
use common::smooth_pl;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let has = |a: &str| args.iter().any(|x| x == a);
    let quick = has("quick");
    let raster = !has("no-raster");
    let stats = has("stats");
    let sizes: &[usize] = if quick {
        &[1_000, 10_000]
    } else {
        &[1_000, 10_000, 100_000]
    };
    // a named size, mesh or distance keeps only those rows
    let wanted = |names: &[String], this: &str| names.iter().all(|n| !has(n)) || has(this);
    let size_names: Vec<String> = [1_000, 10_000, 100_000].iter().map(|n| n.to_string()).collect();
    let mesh_names: Vec<String> = vec!["8".into(), "32".into()];
    let distance_names: Vec<String> = vec!["ls".into(), "dw".into()];
    println!(
        "| distance | mesh | sites | verdict | certify (s) | cells per site | eps upper | raster (s) | raster split labels | certify / raster |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for k in [8, 32] {
        if !wanted(&mesh_names, &k.to_string()) {
            continue;
        }
        let metric = smooth_pl(k);
        for (distance, name) in [(Distance::LabelleShewchuk, "ls"), (Distance::DuWang, "dw")] {
            if !wanted(&distance_names, name) {
                continue;
            }
            for &n in sizes {
                if !wanted(&size_names, &n.to_string()) {
                    continue;
                }
                let net = NetBuilder::new(distance, Domain::unit(), &metric)
                    .stop(StopAt::Count(n))
                    .build()
                    .unwrap();
                let d = Diagram::new(distance, Domain::unit(), net.sites, metric.clone()).unwrap();
                let start = Instant::now();
                // the verdict and the depth-0 cover bound, as measured before the default
                // cover depth became 6 (benches/README.md)
                let c = certify(&d, &CertifyOptions::default().cover_depth(0));
                let secs = start.elapsed().as_secs_f64();
                if stats {
                    // every counter and the bound to the last bit, to compare runs
                    println!(
                        "{distance:?} {k} {n}: {:?} eps bits {:x}",
                        c.stats,
                        c.stats.eps_upper.to_bits()
                    );
                }
                let side = ((100 * n) as f64).sqrt().round() as usize;
                let start = Instant::now();
                let r = if raster {
                    baseline::raster(&d, side)
                } else {
                    baseline::Raster { split_labels: 0 }
                };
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
