//! The `orphanfree` command line.
//!
//! Exit status: 0 when nothing was found (or the property holds), 1 when a violation was
//! found (or the property fails), 2 for bad input or usage (with one line on stderr
//! starting `error: `); `certify` also has 3 for undecided. Each subcommand's module
//! documents its own.

mod cli;

use clap::{Args, Parser, Subcommand};
use orphanfree::io::{IoError, Reader, MAX_INPUT_BYTES};
use orphanfree::WalkReport;
use serde::Serialize;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exact-predicate anisotropic Voronoi diagrams: rigorous orphan tests.
#[derive(Parser)]
#[command(name = "orphanfree", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Read at most this many bytes from each input file, JSON or Medit (a larger file
    /// is refused, exit 2); reading also stops at the first byte that cannot begin or be
    /// part of a JSON object, or at a control byte in an ASCII Medit file.
    #[arg(long, global = true, value_name = "BYTES", default_value_t = MAX_INPUT_BYTES)]
    max_input_bytes: u64,
}

#[derive(Subcommand)]
enum Command {
    /// Walk segments from sites to samples, exactly; exit 1 if one leaves its region.
    ///
    /// For each sample q and each nearest site v of q, decide exactly whether the segment
    /// [v, q] stays in the closed region of v. A violation proves that region is not
    /// star-shaped from its site; no violation proves nothing about other points.
    Walk(WalkArgs),
    /// Prove every region star-shaped over the whole domain, or find a witness.
    ///
    /// Exit 0 certified, 1 orphans or not star-shaped (with witnesses), 3 undecided
    /// within the depth limit, 2 bad input. Supports both distances with every metric.
    Certify(cli::certify::CertifyArgs),
    /// Build a greedy asymmetric eps-net; write it as a complete INPUT.json.
    ///
    /// Greedy farthest-point insertion over a jittered candidate grid, seeded with the
    /// input's sites. The output has the input's distance, domain and metric, the net as
    /// `sites`, and `"net": {"eps", "eps_bound", "count"}`: `eps` is a rigorous cover
    /// radius over the candidate points, `eps_bound` the certificate's rigorous cover
    /// radius over the whole domain. --until-certified grows the net geometrically until
    /// `certify` proves it orphan-free, then bisects to the smallest certified count of
    /// that greedy sequence (certification is not monotone in the count, so this is not
    /// a proven minimum) and reports the count and the number of certify runs on stderr.
    /// Exit 0 written; 1 when no certified net was found within --max-count or the stop
    /// rule needs more sites than --max-count (nothing written), or when two seeds
    /// violate the packing or the cover bound overflows f64 (written, with the reason on
    /// stderr); 2 bad input.
    Net(cli::net::NetArgs),
    /// Decide whether the sites are an asymmetric eps-net for a given eps.
    ///
    /// Cover (every point of the domain within eps of a site): proven with the
    /// certificate's rigorous bound, or refuted by a point decided exactly (searched on a
    /// jittered grid); if neither, it is reported as not holding and stderr says so.
    /// Packing (every pair has D(v, w) > eps or D(w, v) > eps): decided exactly. Exit 0
    /// for a net, 1 if not, 2 bad input.
    CheckNet(cli::check_net::CheckNetArgs),
    /// Check whether Theorem 1 (Du/Wang) or 2 (Labelle/Shewchuk) applies a priori.
    ///
    /// eps is the certificate's rigorous whole-domain cover bound; the theorem applies
    /// when the sites are an asymmetric eps-net (packing decided exactly) and eps times
    /// a rigorous upper bound of the metric's maximum variation sigma is at most the
    /// threshold (0.098684 for Du/Wang, 0.058456 for Labelle/Shewchuk). Exit 0 applies,
    /// 1 does not, 2 bad input. A theorem that does not apply proves nothing against the
    /// diagram.
    Theorem(cli::theorem::TheoremArgs),
    /// Draw the diagram as PNG or SVG, with a certificate's evidence; optionally VTK.
    ///
    /// Each region in its own colour, decided exactly per pixel (ties drawn as
    /// boundary), the sites, optionally the metric ellipses, and with --certificate
    /// (re-verified against the diagram first) or --certify the evidence: orphans,
    /// witness segments, undecided cells. The format follows the extension of -o. Exit
    /// 0 written, 2 bad input (a certificate that does not hold for the diagram names
    /// the item).
    Render(cli::render::RenderArgs),
}

#[derive(Args)]
struct WalkArgs {
    /// The diagram: INPUT.json, or --mesh, --sol, --distance, --sites [--domain].
    #[command(flatten)]
    source: cli::source::Source,
    /// Walk the samples of this file ({"samples": [[x, y], ...]}) instead of a grid.
    #[arg(long, value_name = "SAMPLES.json", conflicts_with = "grid")]
    samples: Option<PathBuf>,
    /// Walk a jittered N x N grid over the domain [default: 64].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_GRID))]
    grid: Option<u32>,
    /// Seed of the jittered grid.
    #[arg(long, value_name = "S", default_value_t = 1, conflicts_with = "samples")]
    seed: u64,
    /// Print one JSON object on stdout instead of a summary.
    #[arg(long)]
    json: bool,
}

/// Default grid size: 64 x 64 = 4096 samples.
const DEFAULT_GRID: u32 = 64;
/// Largest grid accepted (16.7 million samples); larger sets belong in a file.
const MAX_GRID: i64 = 4096;
/// How many violations the summary lists.
const LISTED: usize = 10;

/// Exit status for bad input or usage (clap uses it for usage errors too).
const EXIT_BAD_INPUT: u8 = 2;

/// A failure to report as `error: <message>`.
struct Failure(String);

fn main() -> ExitCode {
    let cli = Cli::parse();
    let reader = Reader::new().max_bytes(cli.max_input_bytes);
    let outcome = match &cli.command {
        Command::Walk(args) => run_walk(args, &reader),
        Command::Certify(args) => run_certify(args, &reader),
        Command::Net(args) => cli::net::run(args, &reader),
        Command::CheckNet(args) => cli::check_net::run(args, &reader),
        Command::Theorem(args) => cli::theorem::run(args, &reader),
        Command::Render(args) => cli::render::run(args, &reader),
    };
    match outcome {
        Ok(code) => code,
        Err(Failure(message)) => {
            // one line, whatever the message's source
            eprintln!("error: {}", message.replace(['\n', '\r'], " "));
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

fn run_walk(args: &WalkArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    let diagram = args.source.diagram(reader)?;
    let show = !args.json && std::io::stderr().is_terminal();
    let report = match &args.samples {
        // read in batches: the samples are never all in memory, the violations are
        Some(path) => {
            let stream = reader.sample_stream(path).map_err(|e| io_failure(path, e))?;
            let mut violations = Vec::new();
            let summary = orphanfree::walk_stream(&diagram, stream, |v| violations.push(v), progress(show, None))
                .map_err(|e| io_failure(path, e));
            end_progress(show);
            summary?.with_violations(violations)
        }
        None => {
            let n = args.grid.unwrap_or(DEFAULT_GRID) as usize;
            let samples = orphanfree::jittered_grid_for(diagram.domain(), diagram.metric(), n, args.seed);
            let report = orphanfree::walk(&diagram, &samples, progress(show, Some(samples.len())));
            end_progress(show);
            // the grid is valid by construction (`jittered_grid_for`): never the user's input
            report.unwrap_or_else(|e| panic!("the generated grid was rejected ({e}): this is a bug in orphanfree"))
        }
    };
    let written = if args.json {
        write_json(&report)
    } else {
        write_summary(&report)
    };
    match written {
        Ok(()) => {}
        // a closed pipe (`| head`) is the reader's choice, not an error
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        Err(e) => return Err(Failure(format!("cannot write to stdout: {e}"))),
    }
    Ok(ExitCode::from(if report.no_violation() { 0 } else { 1 }))
}

fn run_certify(args: &cli::certify::CertifyArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    if let Some(path) = &args.vtk {
        cli::render::check_vtu_name(path)?;
    }
    let diagram = args.source.diagram(reader)?;
    let (certificate, seconds) = cli::certify::run(&diagram, args).map_err(|e| args.source.named(&e))?;
    cli::certify::write_vtk(&diagram, &certificate, args)?;
    match cli::certify::write(&certificate, seconds, args.json) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        Err(e) => return Err(Failure(format!("cannot write to stdout: {e}"))),
    }
    Ok(cli::certify::exit_code(certificate.verdict))
}

/// The message for a file error; library errors get the file name in front.
fn io_failure(path: &Path, e: IoError) -> Failure {
    match e {
        IoError::Input(e) => Failure(format!("{}: {e}", path.display())),
        other => Failure(other.to_string()),
    }
}

/// A progress callback showing `\r`-updated progress on stderr when `show` is set (out
/// of `total` samples when known).
fn progress(show: bool, total: Option<usize>) -> impl FnMut(usize) {
    let mut stderr = std::io::stderr();
    move |done| {
        if show {
            // progress is a courtesy: a failed write must not stop the walk
            let _ = match total {
                Some(total) => {
                    let percent = (done * 100).checked_div(total).unwrap_or(100);
                    write!(stderr, "\rwalking: {done}/{total} samples ({percent}%)")
                }
                None => write!(stderr, "\rwalking: {done} samples"),
            };
            let _ = stderr.flush();
        }
    }
}

/// Clears the progress line.
fn end_progress(show: bool) {
    if show {
        let mut stderr = std::io::stderr();
        let _ = write!(stderr, "\r{:60}\r", "");
        let _ = stderr.flush();
    }
}

#[derive(Serialize)]
struct ViolationJson {
    sample: usize,
    point: [f64; 2],
    site: usize,
    competitor: usize,
    t: f64,
    /// `"num/den"`, only when no `f64` parameter works.
    #[serde(skip_serializing_if = "Option::is_none")]
    t_exact: Option<String>,
}

fn verdict(report: &WalkReport) -> &'static str {
    if report.no_violation() {
        "no_violation"
    } else {
        "violated"
    }
}

/// The `--json` output, `{"verdict": ..., "samples": n, "violations": [...]}` on one line
/// (these keys in this order), written element by element.
fn write_json(report: &WalkReport) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    out.write_all(b"{\"verdict\":")?;
    json_value(&mut out, &verdict(report))?;
    out.write_all(b",\"samples\":")?;
    json_value(&mut out, &report.samples)?;
    out.write_all(b",\"violations\":[")?;
    for (k, v) in report.violations.iter().enumerate() {
        if k > 0 {
            out.write_all(b",")?;
        }
        let element = ViolationJson {
            sample: v.sample,
            point: v.witness.point,
            site: v.witness.site,
            competitor: v.witness.competitor,
            t: v.witness.t,
            t_exact: v
                .witness
                .t_exact
                .as_ref()
                .map(|r| format!("{}/{}", r.numer(), r.denom())),
        };
        json_value(&mut out, &element)?;
    }
    out.write_all(b"]}\n")?;
    out.flush()
}

/// Writes `value` as compact JSON, as serde_json writes it inside a larger value.
fn json_value<T: Serialize>(out: &mut impl Write, value: &T) -> std::io::Result<()> {
    serde_json::to_writer(out, value).map_err(std::io::Error::from)
}

fn write_summary(report: &WalkReport) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    if report.no_violation() {
        writeln!(
            out,
            "verdict: no violation (every segment [site, sample] stays in its closed region; \
             other points are not covered)"
        )?;
    } else {
        writeln!(
            out,
            "verdict: violated (some regions are not star-shaped from their sites)"
        )?;
    }
    writeln!(out, "samples: {}", report.samples)?;
    writeln!(out, "segments: {}", report.segments)?;
    writeln!(out, "violations: {}", report.violations.len())?;
    if report.segments > 0 {
        writeln!(
            out,
            "competitors decided: {} ({:.2} per segment, after rigorous pruning)",
            report.competitors,
            report.competitors as f64 / report.segments as f64
        )?;
    }
    for v in report.violations.iter().take(LISTED) {
        let w = &v.witness;
        let exact = match &w.t_exact {
            Some(r) => format!(" (exactly {}/{})", r.numer(), r.denom()),
            None => String::new(),
        };
        let [x, y] = w.point.map(cli::number);
        writeln!(
            out,
            "  sample {}: point ({x}, {y}), site {}, competitor {}, t = {}{exact}",
            v.sample,
            w.site,
            w.competitor,
            cli::number(w.t)
        )?;
    }
    if report.violations.len() > LISTED {
        writeln!(out, "  ... and {} more", report.violations.len() - LISTED)?;
    }
    let stages = &report.stages;
    let total = stages.total();
    let percent = |n: u64| {
        if total == 0 {
            0.0
        } else {
            100.0 * n as f64 / total as f64
        }
    };
    writeln!(
        out,
        "signs decided: {total} (static filter {} = {:.2}%, dynamic filter {} = {:.2}%, exact {} = {:.2}%)",
        stages.static_filter,
        percent(stages.static_filter),
        stages.filter,
        percent(stages.filter),
        stages.exact,
        percent(stages.exact)
    )?;
    out.flush()
}
