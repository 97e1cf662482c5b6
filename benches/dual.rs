//! The dual's cost and verdict on greedy nets of the shipped piecewise-linear metrics
//! (`examples/pl_metric_ls.json`, `examples/pl_metric_dw.json`), 1k to 100k sites,
//! plain and boundary-conforming (`NetBuilder::boundary`), beside the certificate of the
//! same diagram. Prints a table; run with `cargo bench --bench dual` (`-- quick` skips
//! 100k).

use orphanfree::certify::{certify, CertifyOptions};
use orphanfree::dual::{dual, DualOptions};
use orphanfree::net::{Boundary, NetBuilder, StopAt};
use orphanfree::{Diagram, Domain};
use std::path::Path;
use std::time::Instant;

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let sizes: &[usize] = if quick {
        &[1_000, 10_000]
    } else {
        &[1_000, 10_000, 100_000]
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    println!("| metric | net | sites | certificate | certify (s) | dual verdict | disk | covers | dual (s) | dual / certify | triangles | undecided | absence cells |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for name in ["pl_metric_ls", "pl_metric_dw"] {
        let parts = orphanfree::io::read_parts(root.join("examples").join(format!("{name}.json"))).unwrap();
        let domain: Domain = parts.domain;
        for boundary in [false, true] {
            for &n in sizes {
                let mut builder = NetBuilder::new(parts.distance, domain, &parts.metric).stop(StopAt::Count(n));
                if boundary {
                    builder = builder.boundary(Boundary::default());
                }
                let net = builder.build().unwrap();
                let d = Diagram::new(parts.distance, domain, net.sites, parts.metric.clone()).unwrap();
                let start = Instant::now();
                // both without the cover radius refinement, which the dual does not need
                let options = || CertifyOptions::default().cover_depth(0);
                let c = certify(&d, &options());
                let certify_secs = start.elapsed().as_secs_f64();
                let start = Instant::now();
                let du = dual(&d, &DualOptions::default().certify(options())).unwrap();
                let dual_secs = start.elapsed().as_secs_f64();
                assert_eq!(c.verdict, du.certificate.verdict);
                println!(
                    "| {name} | {} | {} | {} | {certify_secs:.3} | {} | {} | {} | {dual_secs:.3} | {:.2} | {} | {} | {} |",
                    if boundary { "boundary" } else { "plain" },
                    d.sites().len(),
                    c.verdict.as_str(),
                    du.verdict.as_str(),
                    du.disk,
                    du.covers_domain,
                    dual_secs / certify_secs,
                    du.triangles.len(),
                    du.undecided.len(),
                    du.stats.absence_cells
                );
            }
        }
    }
}
