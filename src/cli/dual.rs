//! `orphanfree dual SOURCE [--json] [-o OUT.mesh|OUT.meshb|OUT.vtu|OUT.json]
//! [--max-depth D] [--max-cells N] [--time-limit SECONDS]`.
//!
//! SOURCE is `INPUT.json` or `--mesh M --sol S --distance ls|dw --sites F [--domain B]`
//! ([`super::source::Source`]). Exit 0 embedded, 1 not embedded, 3 undecided, 2 bad
//! input.

use super::triangulation::{self, Triangulation};
use super::Failure;
use super::{print_text, Progress};
use clap::Args;
use orphanfree::dual::{dual, Dual, DualOptions, DualVerdict};
use orphanfree::io::Reader;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `dual`.
#[derive(Args)]
pub struct DualArgs {
    /// The diagram: INPUT.json, or --mesh, --sol, --distance, --sites [--domain].
    #[command(flatten)]
    pub source: super::source::Source,
    /// Print one JSON object on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Also write the dual: OUT.mesh or OUT.meshb (Medit, with OUT.sol[b], the metric at
    /// the vertices), OUT.vtu (VTK) or OUT.json (the --json object).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// How many times a root cell of the certificate may be split (in four, or in two
    /// across a metric's fine direction).
    #[arg(long, value_name = "D", default_value_t = orphanfree::certify::CertifyOptions::DEFAULT_MAX_DEPTH, value_parser = clap::value_parser!(u32).range(0..=orphanfree::certify::CertifyOptions::MAX_DEPTH as i64))]
    pub max_depth: u32,
    /// The most cells the certificate may examine (default: 1000 per site plus a
    /// million).
    #[arg(long, value_name = "N")]
    pub max_cells: Option<u64>,
    /// The most seconds the certificate may spend (default: no limit).
    #[arg(long, value_name = "SECONDS", value_parser = super::certify::parse_seconds)]
    pub time_limit: Option<std::time::Duration>,
}

/// Runs `dual` (see the module docs).
pub fn run(args: &DualArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    if let Some(path) = &args.output {
        triangulation::format_of(path, "-o")?;
    }
    let diagram = args.source.diagram(reader)?;
    let progress = std::sync::Mutex::new(Progress::on_terminal_if(!args.json));
    let certify = super::certify::options(args.max_depth, args.max_cells, args.time_limit).progress(|done, total| {
        if let Ok(mut p) = progress.lock() {
            p.count("dual: certifying, root cells", done as u64, Some(total as u64));
            if done == total {
                p.show("dual: vertices and absences");
            }
        }
    });
    let result = dual(&diagram, &DualOptions::default().certify(certify));
    if let Ok(mut p) = progress.lock() {
        p.clear();
    }
    let result = result.map_err(|e| args.source.named(&e))?;
    let json = || orphanfree::io::dual::format_dual(&result, diagram.sites().len());
    if let Some(path) = &args.output {
        let t = Triangulation {
            sites: diagram.sites(),
            triangles: &result.triangles,
            boundary: &result.boundary,
            covers_domain: result.covers_domain,
            flags: orphanfree::io::dual::evidence_flags(&result),
        };
        triangulation::write(path, &t, diagram.metric(), diagram.domain(), &json)?;
    }
    if args.json {
        print_text(&format!("{}\n", json()))?;
    } else {
        print_text(&summary(&result))?;
    }
    Ok(ExitCode::from(match result.verdict {
        DualVerdict::Embedded => 0,
        DualVerdict::NotEmbedded => 1,
        DualVerdict::Undecided => 3,
    }))
}

/// The text summary.
fn summary(d: &Dual) -> String {
    let mut out = String::new();
    let meaning = match d.verdict {
        DualVerdict::Embedded => "the dual is an embedded triangulation, every element and absence proven",
        DualVerdict::NotEmbedded => "the dual is not embedded (evidence below)",
        DualVerdict::Undecided => "some cells stayed undecided (listed below); nothing is claimed",
    };
    let _ = writeln!(out, "verdict: {} ({meaning})", d.verdict.as_str());
    let _ = writeln!(
        out,
        "triangles: {}, edges: {}, vertices proven: {} ({} degenerate)",
        d.triangles.len(),
        d.edges.len(),
        d.vertices.len(),
        d.degenerate.len()
    );
    if d.verdict == DualVerdict::Embedded {
        let _ = writeln!(
            out,
            "disk: {}, covers the domain: {}, boundary cycles: {}",
            d.disk,
            d.covers_domain,
            d.boundary.len()
        );
    }
    let _ = writeln!(out, "certificate of the same run: {}", d.certificate.verdict.as_str());
    for e in d.evidence.iter().take(10) {
        let _ = writeln!(out, "  evidence: {e:?}");
    }
    if d.evidence.len() > 10 {
        let _ = writeln!(out, "  ... and {} more", d.evidence.len() - 10);
    }
    for u in d.undecided.iter().take(10) {
        let _ = writeln!(out, "  undecided: box {:?}, open sets {:?}", u.bounds, u.sets);
    }
    if d.undecided.len() > 10 {
        let _ = writeln!(out, "  ... and {} more undecided cells", d.undecided.len() - 10);
    }
    let _ = writeln!(
        out,
        "leaves: {}, absence cells: {}, seconds: {:.3}",
        d.stats.leaves, d.stats.absence_cells, d.stats.seconds
    );
    out
}
