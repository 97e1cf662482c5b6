//! `orphanfree certify SOURCE [--json] [--max-depth D] [--max-cells N] [--time-limit SECONDS]
//! [--vtk OUT.vti|OUT.vtu]... [--vtk-size PX]`.
//!
//! SOURCE is `INPUT.json` or `--mesh M --sol S --distance ls|dw --sites F [--domain B]`
//! ([`super::source::Source`]).

use super::stdout_written;
use super::Failure;
use clap::Args;
use orphanfree::certify::{certify, Certificate, CertifyOptions, Verdict};
use orphanfree::io::Reader;
use orphanfree::Diagram;
use std::io::Write;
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
    /// How many times a root cell may be split (in four, or in two across a metric's
    /// fine direction).
    #[arg(long, value_name = "D", default_value_t = CertifyOptions::DEFAULT_MAX_DEPTH, value_parser = clap::value_parser!(u32).range(0..=orphanfree::certify::CertifyOptions::MAX_DEPTH as i64))]
    pub max_depth: u32,
    /// Extra refinement of the final cells, only to tighten the cover-radius bound
    /// `eps_upper` (each level costs about 4x their enclosures; not done for a verdict
    /// with witnesses).
    #[arg(long, value_name = "K", default_value_t = CertifyOptions::DEFAULT_COVER_DEPTH, value_parser = clap::value_parser!(u32).range(0..=8))]
    pub cover_depth: u32,
    /// Stop at the proof that a region is not star-shaped, without looking for orphans:
    /// a negative verdict is then always not_star_shaped, at about the cost of a positive
    /// one.
    #[arg(long)]
    pub no_orphan_search: bool,
    /// The most cells the orphan search may examine (default: twice the first pass's
    /// plus 25,000); a search cut short leaves the verdict not_star_shaped.
    #[arg(long, value_name = "N", conflicts_with = "no_orphan_search")]
    pub orphan_cells: Option<u64>,
    /// The most cells to examine before stopping with what is proven so far (default:
    /// 1000 per site plus a million).
    #[arg(long, value_name = "N")]
    pub max_cells: Option<u64>,
    /// The most seconds to spend before stopping with what is proven so far (default:
    /// no limit).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time_limit: Option<std::time::Duration>,
    /// Also write a VTK file for ParaView; the extension picks the content: .vti a raster
    /// of owner labels of --vtk-size pixels (ImageData, cell fields owner and tied), .vtu
    /// the sites and the certificate's evidence (UnstructuredGrid). Repeat for both.
    #[arg(long, value_name = "OUT.vti|OUT.vtu")]
    pub vtk: Vec<std::path::PathBuf>,
    /// The .vti raster's longer side in pixels (the shorter follows the domain).
    #[arg(long, value_name = "PX", default_value_t = 400, requires = "vtk", value_parser = super::render::size_px)]
    pub vtk_size: usize,
}

/// Runs `certify`: exit 0 certified, 1 orphans or not star-shaped, 3 undecided
/// ([`exit_code`]), 2 for bad input (checked, `--vtk`'s file name included, before the
/// certificate runs).
pub fn run(args: &CertifyArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    let vtk = super::render::vtk_files(&args.vtk)?;
    let diagram = args.source.diagram(reader)?;
    let (certificate, seconds) = certify_with_bar(&diagram, args);
    let raster = || super::render::raster_for(&diagram, args.vtk_size);
    super::render::write_vtk(&vtk, &diagram, raster, Some(&certificate))?;
    stdout_written(write(&certificate, seconds, args.json))?;
    Ok(exit_code(certificate.verdict))
}

/// A non-negative, finite number of seconds.
pub fn parse_seconds(text: &str) -> Result<std::time::Duration, String> {
    let secs: f64 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    std::time::Duration::try_from_secs_f64(secs).map_err(|_| format!("{text:?}: seconds must be finite and >= 0"))
}

/// Exit status of a verdict: 0 certified, 1 orphans or not star-shaped, 3 undecided.
fn exit_code(v: Verdict) -> ExitCode {
    ExitCode::from(match v {
        Verdict::Certified => 0,
        Verdict::Orphans | Verdict::NotStarShaped => 1,
        Verdict::Undecided => 3,
    })
}

/// The certificate's options from the command line's `--max-depth`, `--max-cells` and
/// `--time-limit` (shared by `certify` and `dual`).
pub fn options<'a>(
    max_depth: u32,
    max_cells: Option<u64>,
    time_limit: Option<std::time::Duration>,
) -> CertifyOptions<'a> {
    let mut options = CertifyOptions::default().max_depth(max_depth);
    if let Some(n) = max_cells {
        options = options.max_cells(n);
    }
    if let Some(t) = time_limit {
        options = options.time_limit(t);
    }
    options
}

/// Runs the certificate with the progress line ([`super::Progress`]: root cells done,
/// on a terminal, unless `--json`).
fn certify_with_bar(diagram: &Diagram, args: &CertifyArgs) -> (Certificate, f64) {
    let progress = std::sync::Mutex::new(super::Progress::on_terminal_if(!args.json));
    let start = Instant::now();
    let mut options = options(args.max_depth, args.max_cells, args.time_limit)
        .cover_depth(args.cover_depth)
        .orphan_search(!args.no_orphan_search);
    if let Some(n) = args.orphan_cells {
        options = options.orphan_cells(n);
    }
    let options = options.progress(|done, total| {
        if let Ok(mut p) = progress.lock() {
            p.count("certifying: root cells", done as u64, Some(total as u64));
        }
    });
    let result = certify(diagram, &options);
    drop(options);
    if let Ok(mut p) = progress.into_inner() {
        p.clear();
    }
    (result, start.elapsed().as_secs_f64())
}

/// Writes the certificate as one JSON object or as a summary.
fn write(c: &Certificate, seconds: f64, json: bool) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    if json {
        writeln!(out, "{}", orphanfree::io::certificate::format_certificate(c, seconds))?;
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
            "  witness: site {} sample ({x}, {y}) t = {} {}",
            w.site,
            super::number(w.t),
            super::competitors_text(w)
        )?;
    }
    if c.witnesses.len() > 10 {
        writeln!(out, "  ... and {} more witnesses", c.witnesses.len() - 10)?;
    }
    for o in c.orphans.iter().take(10) {
        let [x, y] = o.point.map(super::number);
        writeln!(
            out,
            "  orphan: site {} owns ({x}, {y}), cut off from the site (area about {})",
            o.site,
            super::number(o.area)
        )?;
    }
    if c.orphans.len() > 10 {
        writeln!(out, "  ... and {} more orphans", c.orphans.len() - 10)?;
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
    if s.exhausted.is_some() {
        writeln!(out, "cover radius: no bound (cells were not examined)")?;
    } else {
        writeln!(out, "cover radius: eps <= {} (rigorous)", super::bound(s.eps_upper))?;
    }
    writeln!(out, "time: {seconds:.3} s")?;
    out.flush()
}
