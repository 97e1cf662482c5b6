//! `orphanfree mesh (INPUT.json | --mesh BG.mesh --sol BG.sol --distance ls|dw
//! [--domain B]) -o OUT.mesh|OUT.meshb|OUT.vtu|OUT.json [--json] [--max-rounds N]
//! [--shape-rounds N]`.
//!
//! The input's metric (INPUT.json needs no sites; any are ignored) becomes a mesh of the
//! domain, proven (certified orphan-free, dual embedded, covering the domain) or
//! reported as not proven. Exit 0 proven, 1 not proven within the rounds (the mesh is
//! still written, with the dual's evidence), 2 bad input.

use super::triangulation::{self, Triangulation};
use super::Failure;
use super::{print_text, Progress};
use clap::Args;
use orphanfree::io::{format_mesh_result, Reader};
use orphanfree::mesher::{mesh, MeshOptions, MeshResult};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mesh`.
#[derive(Args)]
pub struct MeshArgs {
    /// The metric: INPUT.json (its sites, if any, are not used), or --mesh, --sol,
    /// --distance [--domain].
    #[command(flatten)]
    pub source: super::source::Source,
    /// Where to write the mesh: OUT.mesh or OUT.meshb (Medit, with the metric at the
    /// vertices in OUT.sol[b] and the box's sides as edge references 1 to 4), OUT.vtu
    /// (VTK) or OUT.json (the --json object).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: PathBuf,
    /// Print one JSON object on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// How many times the proof may run, adding sites at its evidence in between.
    #[arg(long, value_name = "N", default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub max_rounds: u64,
    /// Rounds of split, collapse and smoothing before the proof (0: the greedy net as
    /// built).
    #[arg(long, value_name = "N", default_value_t = 6, value_parser = clap::value_parser!(u64).range(0..=100))]
    pub shape_rounds: u64,
}

/// Runs `mesh` (see the module docs).
pub fn run(args: &MeshArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    triangulation::format_of(&args.output, "-o")?;
    let parts = args.source.parts(reader)?;
    let mut progress = Progress::on_terminal_if(!args.json);
    let options = MeshOptions::default()
        .max_rounds(args.max_rounds as usize)
        .shape_rounds(args.shape_rounds as usize);
    let result = mesh(&parts.metric, &parts.domain, parts.distance, &options, &mut |message| {
        progress.show(message)
    })
    .map_err(|e| args.source.named(&e))?;
    progress.clear();
    let json = || format_mesh_result(&result);
    let t = Triangulation {
        sites: &result.sites,
        triangles: &result.triangles,
        boundary: &result.dual.boundary,
        covers_domain: result.dual.covers_domain,
        flags: orphanfree::io::dual::evidence_flags(&result.dual),
    };
    triangulation::write(&args.output, &t, &parts.metric, &parts.domain, &json)?;
    if args.json {
        print_text(&format!("{}\n", json()))?;
    } else {
        print_text(&summary(&result))?;
    }
    Ok(ExitCode::from(if result.proven { 0 } else { 1 }))
}

/// The text summary: the proof's verdicts, the rounds, and the quality as MMG prints it.
fn summary(m: &MeshResult) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "proven: {} (certificate: {}, dual: {}, covers the domain: {})",
        if m.proven { "yes" } else { "no" },
        m.dual.certificate.verdict.as_str(),
        m.dual.verdict.as_str(),
        m.dual.covers_domain
    );
    let _ = writeln!(out, "vertices: {}, triangles: {}", m.sites.len(), m.triangles.len());
    for (k, r) in m.rounds.iter().enumerate() {
        let _ = writeln!(
            out,
            "  proof round {}: {} sites, certificate {}, dual {}, {} sites added, {:.3} s",
            k + 1,
            r.sites,
            r.certificate.as_str(),
            r.dual.as_str(),
            r.added,
            r.seconds
        );
    }
    let _ = writeln!(
        out,
        "quality (the field's metric along each edge and over each element):"
    );
    let _ = write!(out, "{}", m.quality);
    let _ = writeln!(out, "quality (MMG's semantics: the metric at the vertices):");
    let _ = write!(out, "{}", m.quality_mmg);
    let _ = writeln!(
        out,
        "seconds: {:.3} shaping, {:.3} in all",
        m.shaping_seconds, m.seconds
    );
    out
}
