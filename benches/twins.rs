//! Near-coincident sites: a greedy net of the smooth piecewise-linear metric (the 8 x 8
//! mesh of `common::smooth_pl`), certified alone and then with one more site placed 1,
//! 2 or 4 ulps from one of its sites, in x, in y and diagonally, for both distances
//! (the twin takes the field's tensor at its own position, which differs from its
//! neighbour's by about an ulp) and, for Labelle/Shewchuk, with per-site tensors where
//! the twin's tensor is the neighbour's with its axes swapped. Prints a table; run with
//! `cargo bench --bench twins` (`-- quick` keeps the 70- and 1,000-site nets).

use orphanfree::certify::{certify, CertifyOptions};
use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
use std::time::Instant;

mod common;
use common::smooth_pl;

/// `x` moved by `k` ulps upwards.
fn ulps(x: f64, k: u32) -> f64 {
    (0..k).fold(x, |x, _| x.next_up())
}

/// The certificate's verdict, seconds and cells of a diagram.
fn run(d: &Diagram) -> (String, f64, u64) {
    let start = Instant::now();
    let c = certify(d, &CertifyOptions::default().cover_depth(0));
    (
        c.verdict.as_str().to_owned(),
        start.elapsed().as_secs_f64(),
        c.stats.cells,
    )
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let sizes: &[usize] = if quick { &[70, 1_000] } else { &[70, 1_000, 10_000] };
    let metric = smooth_pl(8);
    println!("| distance | tensors | sites | twin at | verdict | seconds | cells | net alone: verdict, seconds |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut worst: f64 = 0.0;
    for (distance, name) in [(Distance::LabelleShewchuk, "ls"), (Distance::DuWang, "dw")] {
        for &n in sizes {
            let net = NetBuilder::new(distance, Domain::unit(), &metric)
                .stop(StopAt::Count(n))
                .build()
                .unwrap();
            let base = Diagram::new(distance, Domain::unit(), net.sites.clone(), metric.clone()).unwrap();
            let (alone, alone_secs, _) = run(&base);
            // per-site tensors for Labelle/Shewchuk: the field's at each site
            let sol = orphanfree::io::medit::sol_at_points(&metric, &net.sites).unwrap();
            let per_site: Vec<Tensor> = (0..n).map(|s| sol.tensor(s)).collect();
            let kinds: &[&str] = if distance == Distance::LabelleShewchuk {
                &["field", "per-site"]
            } else {
                &["field"]
            };
            let host = n / 2;
            let p = net.sites[host];
            for &kind in kinds {
                for (dir, shift) in [("x", [1, 0]), ("y", [0, 1]), ("xy", [1, 1])] {
                    for k in [1, 2, 4] {
                        let twin = [ulps(p[0], k * shift[0]), ulps(p[1], k * shift[1])];
                        let mut sites = net.sites.clone();
                        sites.push(twin);
                        let field = match kind {
                            "field" => metric.clone(),
                            _ => {
                                let mut ts = per_site.clone();
                                let [a, b, c] = ts[host].entries();
                                ts.push(Tensor::new(c, b, a).unwrap());
                                MetricField::PerSite(ts)
                            }
                        };
                        let d = Diagram::new(distance, Domain::unit(), sites, field).unwrap();
                        let (verdict, secs, cells) = run(&d);
                        worst = worst.max(secs);
                        println!(
                            "| {name} | {kind} | {n} + 1 | {k} ulp {dir} | {verdict} | {secs:.3} | {cells} | {alone}, {alone_secs:.3} |"
                        );
                    }
                }
            }
        }
    }
    println!("\nslowest twin case: {worst:.3} s");
}
