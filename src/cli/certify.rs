//! `orphanfree certify SOURCE [--json] [--max-depth D] [--max-cells N] [--time-limit SECONDS]`.
//!
//! SOURCE is `INPUT.json` or `--mesh M --sol S --distance ls|dw --sites F [--domain B]`
//! ([`super::source::Source`]).

use clap::Args;
use orphanfree::certify::{certify, Certificate, CertifyOptions, Verdict};
use orphanfree::Diagram;
use serde::Serialize;
use std::io::{IsTerminal, Write};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `certify`.
#[derive(Args)]
pub struct CertifyArgs {
    /// The diagram: INPUT.json, or --mesh, --sol, --distance, --sites [--domain].
    #[command(flatten)]
    pub source: super::source::Source,
    /// Print one JSON object on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// How many times a root cell may be split in four.
    #[arg(long, value_name = "D", default_value_t = 10, value_parser = clap::value_parser!(u32).range(0..=30))]
    pub max_depth: u32,
    /// Extra refinement of the final cells, only to tighten the cover-radius bound
    /// `eps_upper` (each level costs about 4x their enclosures).
    #[arg(long, value_name = "K", default_value_t = super::COVER_DEPTH, value_parser = clap::value_parser!(u32).range(0..=8))]
    pub cover_depth: u32,
    /// The most cells to examine before stopping with what is proven so far (default:
    /// 1000 per site plus a million).
    #[arg(long, value_name = "N")]
    pub max_cells: Option<u64>,
    /// The most seconds to spend before stopping with what is proven so far (default:
    /// no limit).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time_limit: Option<std::time::Duration>,
}

/// A non-negative, finite number of seconds.
fn parse_seconds(text: &str) -> Result<std::time::Duration, String> {
    let secs: f64 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    std::time::Duration::try_from_secs_f64(secs).map_err(|_| format!("{text:?}: seconds must be finite and >= 0"))
}

#[derive(Serialize)]
struct WitnessJson {
    site: usize,
    point: [f64; 2],
    t: f64,
    competitor: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    t_exact: Option<String>,
}

#[derive(Serialize)]
struct OrphanJson {
    site: usize,
    point: [f64; 2],
    area: f64,
}

#[derive(Serialize)]
struct StatsJson {
    sites: usize,
    cells: u64,
    cells_per_site: f64,
    leaves: u64,
    eps_upper: f64,
    deepest: u32,
    max_depth: u32,
    /// `"cells"` or `"time"` when the budget stopped the run, `null` otherwise.
    exhausted: Option<&'static str>,
    seconds: f64,
}

#[derive(Serialize)]
struct CertificateJson {
    verdict: &'static str,
    witnesses: Vec<WitnessJson>,
    orphans: Vec<OrphanJson>,
    undecided: Vec<[[f64; 2]; 2]>,
    stats: StatsJson,
}

/// Exit status of a verdict: 0 certified, 1 orphans or not star-shaped, 3 undecided.
pub fn exit_code(v: Verdict) -> ExitCode {
    ExitCode::from(match v {
        Verdict::Certified => 0,
        Verdict::Orphans | Verdict::NotStarShaped => 1,
        Verdict::Undecided => 3,
    })
}

/// Runs the certificate with an indicatif bar on stderr when `show` is set.
pub fn run(diagram: &Diagram, args: &CertifyArgs) -> Result<(Certificate, f64), orphanfree::InputError> {
    let show = !args.json && std::io::stderr().is_terminal();
    let bar = indicatif::ProgressBar::hidden();
    if show {
        bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        bar.set_style(
            indicatif::ProgressStyle::with_template("certifying {bar:40} {pos}/{len} root cells ({eta})")
                .expect("a valid template: this is a bug in orphanfree"),
        );
    }
    let start = Instant::now();
    let mut options = CertifyOptions::default()
        .max_depth(args.max_depth)
        .cover_depth(args.cover_depth);
    if let Some(n) = args.max_cells {
        options = options.max_cells(n);
    }
    if let Some(t) = args.time_limit {
        options = options.time_limit(t);
    }
    let result = certify(diagram, &options, &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    });
    bar.finish_and_clear();
    result.map(|c| (c, start.elapsed().as_secs_f64()))
}

fn to_json(c: &Certificate, seconds: f64) -> CertificateJson {
    CertificateJson {
        verdict: c.verdict.as_str(),
        witnesses: c
            .witnesses
            .iter()
            .map(|w| WitnessJson {
                site: w.site,
                point: w.point,
                t: w.t,
                competitor: w.competitor,
                t_exact: w.t_exact.as_ref().map(|r| format!("{}/{}", r.numer(), r.denom())),
            })
            .collect(),
        orphans: c
            .orphans
            .iter()
            .map(|o| OrphanJson {
                site: o.site,
                point: o.point,
                area: o.area,
            })
            .collect(),
        undecided: c.undecided.clone(),
        stats: StatsJson {
            sites: (c.stats.cells as f64 / c.stats.cells_per_site).round() as usize,
            cells: c.stats.cells,
            cells_per_site: c.stats.cells_per_site,
            leaves: c.stats.leaves,
            eps_upper: c.stats.eps_upper,
            deepest: c.stats.deepest,
            max_depth: c.stats.max_depth,
            exhausted: c.stats.exhausted.map(|e| e.as_str()),
            seconds,
        },
    }
}

/// Writes the certificate as one JSON object or as a summary.
pub fn write(c: &Certificate, seconds: f64, json: bool) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    if json {
        let text =
            serde_json::to_string(&to_json(c, seconds)).expect("plain structs serialize: this is a bug in orphanfree");
        writeln!(out, "{text}")?;
        return out.flush();
    }
    let meaning = match c.verdict {
        Verdict::Certified => "every region is star-shaped from its site, so no region has an orphan (a proof)",
        Verdict::Orphans => "some region is proven disconnected",
        Verdict::NotStarShaped => {
            "some region is proven not star-shaped (a witness below); no disconnection was proven"
        }
        Verdict::Undecided if c.stats.exhausted.is_some() => {
            "no proof and no witness within the budget; raise --max-cells or --time-limit"
        }
        Verdict::Undecided => "no proof and no witness within the depth limit; try a larger --max-depth",
    };
    writeln!(out, "verdict: {} ({meaning})", c.verdict.as_str())?;
    for w in c.witnesses.iter().take(10) {
        let [x, y] = w.point.map(super::number);
        writeln!(
            out,
            "  witness: site {} sample ({x}, {y}) t = {} competitor {}",
            w.site,
            super::number(w.t),
            w.competitor
        )?;
    }
    if c.witnesses.len() > 10 {
        writeln!(out, "  ... and {} more witnesses", c.witnesses.len() - 10)?;
    }
    if !c.undecided.is_empty() {
        writeln!(out, "undecided cells: {}", c.undecided.len())?;
    }
    let s = &c.stats;
    writeln!(
        out,
        "cells: {} ({:.2} per site, {} leaves, deepest level {} of {})",
        s.cells, s.cells_per_site, s.leaves, s.deepest, s.max_depth
    )?;
    if let Some(e) = s.exhausted {
        let limit = match e {
            orphanfree::certify::Exhausted::Cells => "cell limit (--max-cells)",
            orphanfree::certify::Exhausted::Time => "time limit (--time-limit)",
        };
        writeln!(
            out,
            "stopped: the {limit} was reached; cells not examined are undecided"
        )?;
    }
    writeln!(out, "cover radius: eps <= {} (rigorous)", super::bound(s.eps_upper))?;
    writeln!(out, "time: {seconds:.3} s")?;
    out.flush()
}
