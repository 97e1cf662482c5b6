//! Certificate cost on what a real mesher makes: the vertices of MMG2D meshes (5.8.0,
//! `mmg2d_O3 -hgrad -1`) adapted to three metrics of anisotropy up to 100, certified
//! under the piecewise-linear background metric they were made for, side by side with a
//! greedy net of the same metric and size (the cost a positive answer has). The inputs,
//! in `benches/data/`: `shock` (sizes 0.0005 across, 0.05 along the curve
//! `x = 0.5 + 0.15 sin(2 pi y)`, growing to 0.05 over about 0.01), `layer` (0.0005 across
//! a boundary layer at `y = 0`, growing to 0.05 at `y = 0.2`), `graded` (isotropic, 0.002
//! at (0.3, 0.4) growing to 0.05 at distance 0.5); `mmg_inputs.py` writes the 64 x 64
//! background meshes and their metrics and says how the MMG2D outputs were made. The
//! background metric is rebuilt here from the same formulas. Meshers' vertex sets are
//! not nets: most of these are not orphan-free, and the point is how fast that is
//! proven. Run with `cargo bench --bench mesher_output` (`-- shock`, `layer`, `graded`,
//! `ls`, `dw` keep those rows; `no-net` leaves the nets out; `certified-net` replaces the
//! net of as many sites by the smallest certified one, up to 64 times as many). Each time
//! is the shortest of three runs. The "no orphan search" columns certify with
//! `orphan_search(false)`: the negative verdict is then the first pass's, with its
//! witnesses.

use orphanfree::certify::{certify, Certificate, CertifyOptions, Verdict};
use orphanfree::io::medit::read_mesh;
use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{Diagram, Distance, Domain};
use std::time::Instant;

#[path = "data/fields.rs"]
mod fields;
use fields::{background, graded, layer, shock, SizeField};

/// The certificate of `d` and the shortest of three timed runs (the certificate is
/// deterministic; the shortest run is the one least disturbed by the machine).
fn best_of_three(d: &Diagram, options: &CertifyOptions<'_>) -> (Certificate, f64) {
    let mut best: Option<(Certificate, f64)> = None;
    for _ in 0..3 {
        let start = Instant::now();
        let c = certify(d, options);
        let seconds = start.elapsed().as_secs_f64();
        if best.as_ref().is_none_or(|(_, b)| seconds < *b) {
            best = Some((c, seconds));
        }
    }
    best.expect("three runs")
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let has = |a: &str| args.iter().any(|x| x == a);
    let wanted = |names: &[&str], this: &str| names.iter().all(|n| !has(n)) || has(this);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/data");
    println!("| input | distance | sites | verdict | witnesses | orphans | undecided | cells per site | certify (s) | µs per site | no orphan search: cells per site | µs per site | net of as many sites (s) | µs per site | ratio |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let inputs: [(&str, SizeField); 3] = [("shock", shock), ("layer", layer), ("graded", graded)];
    for (name, f) in inputs {
        if !wanted(&["shock", "layer", "graded"], name) {
            continue;
        }
        let metric = background(f);
        let sites = read_mesh(format!("{dir}/{name}_mmg.mesh")).unwrap().vertices().to_vec();
        for (distance, dname) in [(Distance::LabelleShewchuk, "ls"), (Distance::DuWang, "dw")] {
            if !wanted(&["ls", "dw"], dname) {
                continue;
            }
            let d = Diagram::new(distance, Domain::unit(), sites.clone(), metric.clone()).unwrap();
            let options = CertifyOptions::default().cover_depth(0);
            let (c, seconds) = best_of_three(&d, &options);
            let (quick, quick_seconds) = best_of_three(&d, &options.clone().orphan_search(false));
            let per_site = |s: f64, n: usize| 1e6 * s / n as f64;
            let row = format!(
                "| {name} | {dname} | {} | {} | {} | {} | {} | {:.1} | {seconds:.3} | {:.0} | {:.1} | {:.0} |",
                sites.len(),
                c.verdict.as_str(),
                c.witnesses.len(),
                c.orphans.len(),
                c.undecided.len(),
                c.stats.cells_per_site,
                per_site(seconds, sites.len()),
                quick.stats.cells_per_site,
                per_site(quick_seconds, sites.len()),
            );
            if has("no-net") {
                println!("{row} | | |");
                continue;
            }
            if has("certified-net") {
                certified_net(distance, &metric, sites.len(), &options, &row);
                continue;
            }
            let net = NetBuilder::new(distance, Domain::unit(), &metric)
                .stop(StopAt::Count(sites.len()))
                .build()
                .unwrap();
            let dn = Diagram::new(distance, Domain::unit(), net.sites, metric.clone()).unwrap();
            let (cn, net_seconds) = best_of_three(&dn, &options);
            println!(
                "{row} {net_seconds:.3} ({}) | {:.0} | {:.1} |",
                cn.verdict.as_str(),
                per_site(net_seconds, dn.sites().len()),
                seconds / net_seconds,
            );
        }
    }
}

/// The smallest greedy net of `metric` with `sites` times a power of two sites (up to
/// 64 times) whose certificate is `certified`, with its cost per site: what a positive
/// answer costs under the same metric (a net as small as a mesher's vertex set is not
/// orphan-free under these metrics).
fn certified_net(
    distance: Distance,
    metric: &orphanfree::MetricField,
    sites: usize,
    options: &CertifyOptions<'_>,
    row: &str,
) {
    for k in 1..=6 {
        let n = sites << k;
        let net = NetBuilder::new(distance, Domain::unit(), metric)
            .stop(StopAt::Count(n))
            .build()
            .unwrap();
        let dn = Diagram::new(distance, Domain::unit(), net.sites, metric.clone()).unwrap();
        let (cn, net_seconds) = best_of_three(&dn, options);
        eprintln!("  net of {n} sites: {} in {net_seconds:.3} s", cn.verdict.as_str());
        if cn.verdict == Verdict::Certified {
            let micros = 1e6 * net_seconds / n as f64;
            println!("{row} {net_seconds:.3} (certified, {n} sites) | {micros:.0} | |");
            return;
        }
    }
    println!("{row} none certified up to {} sites | | |", sites << 6);
}
