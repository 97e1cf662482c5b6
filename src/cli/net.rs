//! `orphanfree net (INPUT.json | --mesh M --sol S --distance D [--sites F] [--domain B])
//! (--count N | --eps E | --until-certified) [--boundary [--side-ratio R]] [--bound]
//! [-o OUT.json] [--medit OUT]`.
//!
//! Builds a greedy asymmetric eps-net ([`NetBuilder`]) over the input's domain and metric,
//! seeded with the input's sites, and writes a complete `INPUT.json` with the net as
//! `sites` and `"net": {"eps", "count"}`: `eps` is the builder's rigorous cover radius
//! over the candidate points. With `--bound` (and always with `--until-certified`) the
//! object also has `eps_bound`, the certificate's rigorous cover radius over the whole
//! domain ([`orphanfree::certify::CertifyStats::eps_upper`]).
//!
//! `--boundary` builds a boundary-conforming net ([`NetBuilder::boundary`]): the domain's
//! corners and a net of each side come first, and the `net` object says how many
//! (`"boundary": {"sites": k, "side_ratio": r}`).
//!
//! `--until-certified` is the paper's practical algorithm (insert until the diagram is
//! orphan-free), with the certificate deciding "orphan-free": the search is
//! [`NetBuilder::smallest_accepted`] with the certificate as its [`Judge`].

use super::Failure;
use super::{certify_quietly, print_text, Progress};
use clap::{ArgGroup, Args};
use orphanfree::certify::{Certificate, Verdict};
use orphanfree::io::medit::{sol_at_points, write_mesh, write_sol, MeditMesh, MeditSol};
use orphanfree::io::{format_input, write_input, InputParts, NetBoundary, NetInfo, Reader};
use orphanfree::net::{
    Boundary, Candidates, Judge, Judged, Net, NetBuilder, NetError, Packing, SearchError, SearchStep, StopAt,
};
use orphanfree::{Diagram, InputError, MetricField};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `net`.
#[derive(Args)]
#[command(group(ArgGroup::new("stop").required(true).args(["count", "eps", "until_certified"])))]
pub struct NetArgs {
    /// The domain, metric and distance: INPUT.json, or --mesh, --sol, --distance
    /// [--domain]; the sites, if any (INPUT.json's or --sites), seed the net.
    #[command(flatten)]
    pub source: super::source::Source,
    /// Stop at N sites, seeds included (more only past exact ties of the farthest
    /// distance, where the strict packing needs more insertions).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=MAX_SITES))]
    pub count: Option<u64>,
    /// Stop once the cover radius over the candidate points is at most E (a distance,
    /// not squared). The whole-domain bound `eps_bound` may be larger.
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    pub eps: Option<f64>,
    /// Grow the net until `certify` proves its diagram orphan-free, and report the
    /// smallest certified count the search finds (not a proven minimum: certification
    /// is not monotone in the count).
    #[arg(long)]
    pub until_certified: bool,
    /// Write the result here instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "OUT.json")]
    pub output: Option<PathBuf>,
    /// Also write the net for a mesher: the sites as OUT.mesh (Vertices only, vertex
    /// i + 1 = site i) and the metric at them as OUT.sol (SolAtVertices, type 3,
    /// m11 m12 m22; a piecewise-linear value rounded to the nearest f64, a
    /// piecewise-constant one from the lowest-numbered triangle containing the site).
    /// A .mesh or .sol ending of OUT is replaced (--medit out.mesh writes out.mesh and
    /// out.sol); a .meshb or .solb ending writes binary OUT.meshb and OUT.solb.
    #[arg(long, value_name = "OUT")]
    pub medit: Option<PathBuf>,
    /// Choose the net from a jittered grid of at least K points plus the domain corners
    /// [default: about 10 per site, at least 1024; with --until-certified 65536, raised
    /// to 524288 and 4194304 as the net grows].
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..=MAX_CANDIDATES))]
    pub candidates: Option<u64>,
    /// Seed of the candidate grid's jitter.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// The site limit [default: 1000000]. A --count above it is refused (exit 2); an
    /// --eps whose net needs more sites, by the estimate metric area / (pi eps^2) or
    /// when the construction reaches the limit, is refused with the reason (exit 1,
    /// nothing written); --until-certified gives up (exit 1) when no net of at most
    /// this many sites is certified. Memory and time grow linearly with it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=MAX_SITES))]
    pub max_count: Option<u64>,
    /// Also run the whole-domain certificate on the net and write its rigorous cover
    /// bound as `eps_bound` (implied by --until-certified, which certifies anyway).
    /// Without it only `eps`, rigorous over the candidate points, is computed: the net
    /// itself takes seconds for 100,000 sites, the certificate longer.
    #[arg(long)]
    pub bound: bool,
    /// Start the net with the domain's four corners and, along each side, a
    /// farthest-point net of that side whose consecutive gaps are at most --side-ratio
    /// times eps both ways (decided exactly), then grow the interior as usual. The first
    /// `net.boundary.sites` sites of the output are these boundary sites (corners, then
    /// each side counter-clockwise from the bottom); --medit gives them vertex
    /// reference 1. Pairs of two boundary sites are left out of the packing (they are
    /// closer than eps by design), so the output is not an asymmetric eps-net for
    /// check-net or theorem.
    #[arg(long)]
    pub boundary: bool,
    /// With --boundary: the side spacing as a fraction of eps (finite, > 0) [default:
    /// 0.5, denser than the interior so that the Voronoi vertices next to the boundary
    /// lie inside the domain].
    #[arg(long, value_name = "R", requires = "boundary", allow_negative_numbers = true)]
    pub side_ratio: Option<f64>,
    /// Depth limit of the certificate runs (as `certify --max-depth`).
    #[arg(long, value_name = "D", default_value_t = 10, value_parser = clap::value_parser!(u32).range(0..=orphanfree::certify::CertifyOptions::MAX_DEPTH as i64))]
    pub max_depth: u32,
}

/// `--max-count` when not given.
const DEFAULT_MAX_COUNT: u64 = 1_000_000;
/// Largest `--count` and `--max-count`.
const MAX_SITES: u64 = 1 << 24;
/// Largest `--candidates`.
const MAX_CANDIDATES: u64 = 1 << 24;

/// Runs `net`: exit 0 with the result written; 1 when `--until-certified` found no
/// certified net or the stop rule needs more than `--max-count` sites (nothing
/// written), or two seeds violate the packing or `eps` overflows (written anyway); 2
/// for bad input.
pub fn run(args: &NetArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    let parts = args.source.parts(reader)?;
    let seeds = parts.sites.clone().unwrap_or_default();
    if !seeds.is_empty() {
        // the sites as a diagram: errors name "site i", as every other command's do
        args.source.diagram_of(parts.clone())?;
    }
    let max_count = checked_limits(args, seeds.len())?;
    let setting = Setting {
        parts: &parts,
        boundary: checked_boundary(args)?,
        seeds,
        seed: args.seed,
        max_depth: args.max_depth,
        max_sites: max_count as usize,
    };
    match build_and_certify(&setting, args) {
        Ok((net, certificate)) => write_net(&parts, net, certificate.as_ref(), args),
        Err(failed) => gave_up(failed, args),
    }
}

/// The site limit `--max-count` (or its default), after refusing an `--eps` that is not
/// a radius and a `--count` or a seed set beyond the limit.
fn checked_limits(args: &NetArgs, seeds: usize) -> Result<u64, Failure> {
    if let Some(e) = args.eps {
        if !(e.is_finite() && e >= 0.0) {
            return Err(Failure(format!("--eps: {e} is not a finite radius >= 0")));
        }
    }
    let max_count = args.max_count.unwrap_or(DEFAULT_MAX_COUNT);
    if let Some(n) = args.count.filter(|&n| n > max_count) {
        return Err(Failure(format!(
            "--count: {n} is more than the site limit --max-count {max_count}{}",
            if args.max_count.is_none() {
                " (the default); raise --max-count"
            } else {
                ""
            }
        )));
    }
    if args.until_certified && seeds as u64 > max_count {
        return Err(Failure(format!(
            "--max-count: {max_count} is less than the {seeds} sites of {} that seed the net",
            args.source.label()
        )));
    }
    Ok(max_count)
}

/// The boundary mode of `--boundary` with `--side-ratio` (or its default), after refusing
/// a ratio that is not finite and positive.
fn checked_boundary(args: &NetArgs) -> Result<Option<Boundary>, Failure> {
    if !args.boundary {
        return Ok(None);
    }
    let mut boundary = Boundary::default();
    if let Some(r) = args.side_ratio {
        if !(r.is_finite() && r > 0.0) {
            return Err(Failure(format!("--side-ratio: {r} is not a finite ratio > 0")));
        }
        boundary.side_ratio = r;
    }
    Ok(Some(boundary))
}

/// A limit of the request or a search that gave up, not bad input: says why on stderr,
/// writes nothing, exit 1. Bad input (a net or judge error) is exit 2.
fn gave_up(failed: SearchError<InputError>, args: &NetArgs) -> Result<ExitCode, Failure> {
    match failed {
        SearchError::Net(limit @ NetError::TooManySites { .. }) => {
            let larger_eps = if args.eps.is_some() {
                ", or ask for a larger --eps"
            } else {
                ""
            };
            eprintln!("net: {limit}; nothing written (raise --max-count{larger_eps})");
        }
        SearchError::Net(NetError::Unbounded) => eprintln!("net: {}; nothing written", NetError::Unbounded),
        SearchError::CandidatesExhausted { candidates, judged } => eprintln!(
            "net: every one of the {candidates} candidates is a site and the diagram is not certified (after {}); \
             raise --candidates",
            runs(judged)
        ),
        SearchError::LimitReached {
            limit,
            judged,
            last_count,
            last_verdict,
        } => eprintln!(
            "net: no certified net up to --max-count {limit} sites (after {}; the last, at {last_count} sites, was \
             {last_verdict})",
            runs(judged)
        ),
        SearchError::Net(e @ NetError::SideUnrefinable { .. }) => {
            return Err(Failure(format!(
                "--boundary: {e} (with --eps, a larger --eps; or a larger --side-ratio)"
            )))
        }
        SearchError::Net(e) => return Err(args.source.named(&e)),
        SearchError::Judge(e) => return Err(args.source.named(&e)),
    }
    Ok(ExitCode::from(1))
}

/// A net and, when one was run, its certificate.
type NetAndBound = (Net, Option<Certificate>);

/// The net of the stop rule and its certificate (with `--until-certified`, the
/// smallest certified net the search found, said on stderr).
fn build_and_certify(setting: &Setting, args: &NetArgs) -> Result<NetAndBound, SearchError<InputError>> {
    Ok(if args.until_certified {
        let mut certifier = Certifier {
            setting,
            progress: Progress::on_terminal(),
        };
        let found = setting
            .builder()
            .smallest_accepted(args.candidates.map(|k| k as usize), &mut certifier);
        certifier.progress.clear();
        let found = found?;
        eprintln!(
            "net: certified at {} sites ({} candidates) after {}; the smallest certified count this search found, \
             not a proven minimum (certification is not monotone in the count)",
            found.net.count,
            found.net.candidates,
            runs(found.judged)
        );
        (found.net, Some(found.evidence))
    } else {
        let stop = match (args.count, args.eps) {
            (Some(n), _) => StopAt::Count(n as usize),
            (None, Some(e)) => StopAt::Eps(e),
            (None, None) => unreachable!("clap requires a stop rule: this is a bug in orphanfree"),
        };
        let candidates = match args.candidates {
            Some(k) => Candidates::Count(k as usize),
            None => Candidates::Auto,
        };
        let progress = std::sync::Arc::new(std::sync::Mutex::new(Progress::on_terminal()));
        let total = match stop {
            StopAt::Count(n) => Some(n as u64),
            StopAt::Eps(_) => None,
        };
        let shown = progress.clone();
        let net = setting
            .builder()
            .candidates(candidates)
            .stop(stop)
            .progress(move |sites| {
                if let Ok(mut p) = shown.lock() {
                    p.count("net: sites", sites as u64, total);
                }
            })
            .build();
        if let Ok(mut p) = progress.lock() {
            p.clear();
        }
        let net = net?;
        let certificate = if args.bound {
            if let Ok(mut p) = progress.lock() {
                p.show(&format!("net: certifying {} sites for the cover bound", net.count));
            }
            let c = setting.certify(&net).map_err(SearchError::Judge);
            if let Ok(mut p) = progress.lock() {
                p.clear();
            }
            Some(c?)
        } else {
            None
        };
        (net, certificate)
    })
}

/// Writes OUT.json and says on stderr what it does not prove: exit 0, or 1 when the
/// sites are not an asymmetric net at `eps`.
fn write_net(
    parts: &InputParts,
    net: Net,
    certificate: Option<&Certificate>,
    args: &NetArgs,
) -> Result<ExitCode, Failure> {
    let eps_bound = certificate.map(|c| c.stats.eps_upper);
    let out = InputParts {
        sites: Some(net.sites.clone()),
        net: Some(NetInfo {
            eps: net.eps,
            eps_bound,
            count: net.count,
            boundary: net.boundary.map(|b| NetBoundary {
                sites: b.count,
                side_ratio: b.side_ratio,
            }),
        }),
        ..parts.clone()
    };
    // computed before anything is written, so that an error leaves no partial output
    let medit = match &args.medit {
        Some(base) => {
            let paths = medit_paths(base);
            let boundary = net.boundary.map_or(0, |b| b.count);
            let files = medit_net(&parts.metric, &net.sites, boundary, &paths)?;
            Some((paths, files))
        }
        None => None,
    };
    write_out(&out, args.output.as_deref())?;
    if let Some((paths, (mesh, sol))) = medit {
        write_medit(&paths, &mesh, &sol)?;
    }
    if eps_bound.is_some_and(|b| !b.is_finite()) {
        eprintln!(
            "net: eps_bound is null: the certificate's whole-domain cover bound overflows f64 (coordinates or \
             tensors too large for a finite bound)"
        );
    }
    if !net.eps.is_finite() {
        eprintln!(
            "net: eps is null: the cover radius over the candidates overflows f64, so the sites are not an \
             asymmetric eps-net for any finite eps that could be proven"
        );
        return Ok(ExitCode::from(1));
    }
    if let Packing::Violated { i, j } = net.packing {
        let boundary = net.boundary.map_or(0, |b| b.count);
        let kind = |k: usize| if k < boundary { "boundary site" } else { "seed" };
        let pair = if boundary == 0 {
            format!("seeds {i} and {j}")
        } else {
            format!("sites {i} and {j} ({} and {})", kind(i), kind(j))
        };
        eprintln!(
            "net: {pair} are within eps = {} of each other both ways, so the sites are not an asymmetric \
             eps-net (no insertion can fix two seeds)",
            super::number(net.eps)
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// `OUT` with `extension` appended (`net` gives `net.mesh`, `out.v2` gives `out.v2.mesh`).
fn with_suffix(base: &Path, extension: &str) -> PathBuf {
    let mut name = base.as_os_str().to_owned();
    name.push(".");
    name.push(extension);
    PathBuf::from(name)
}

/// The two files of `--medit OUT`.
#[derive(Debug, PartialEq)]
struct MeditPaths {
    mesh: PathBuf,
    sol: PathBuf,
}

/// The files of `--medit OUT`: `OUT.mesh` and `OUT.sol`, with a known ending of OUT
/// (`.mesh`, `.sol`, `.meshb`, `.solb`, in any case) replaced rather than extended; a
/// binary ending (`.meshb`, `.solb`) gives `OUT.meshb` and `OUT.solb`, which the writers
/// write as binary (libMeshb version 2, little-endian, or 4 when an integer needs it).
/// Any other ending is kept: `out.v2` gives `out.v2.mesh`.
fn medit_paths(base: &Path) -> MeditPaths {
    let ending = base.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let (stem, b) = match ending.as_deref() {
        Some("mesh" | "sol") => (base.with_extension(""), ""),
        Some("meshb" | "solb") => (base.with_extension(""), "b"),
        _ => (base.to_path_buf(), ""),
    };
    MeditPaths {
        mesh: with_suffix(&stem, &format!("mesh{b}")),
        sol: with_suffix(&stem, &format!("sol{b}")),
    }
}

/// The net as a Medit mesh of vertices (the first `boundary` with reference 1, the
/// others 0) and the metric at them ([`sol_at_points`]); an error names the site and
/// the file it was meant for.
fn medit_net(
    metric: &MetricField,
    sites: &[[f64; 2]],
    boundary: usize,
    paths: &MeditPaths,
) -> Result<(MeditMesh, MeditSol), Failure> {
    let in_file = |e: &dyn std::fmt::Display, path: &Path| Failure(format!("--medit: {}: {e}", path.display()));
    let refs = (0..sites.len()).map(|i| i64::from(i < boundary)).collect();
    let mesh = MeditMesh::with_references(sites.to_vec(), refs, Vec::new(), Vec::new())
        .map_err(|e| in_file(&e, &paths.mesh))?;
    let sol = sol_at_points(metric, sites).map_err(|e| in_file(&e, &paths.sol))?;
    Ok((mesh, sol))
}

/// Writes the mesh and the solution of `--medit` ([`medit_paths`]).
fn write_medit(paths: &MeditPaths, mesh: &MeditMesh, sol: &MeditSol) -> Result<(), Failure> {
    write_mesh(&paths.mesh, mesh).map_err(|e| Failure(e.to_string()))?;
    write_sol(&paths.sol, sol).map_err(|e| Failure(e.to_string()))
}

/// Writes OUT.json to `path`, or to stdout.
fn write_out(parts: &InputParts, path: Option<&Path>) -> Result<(), Failure> {
    match path {
        Some(path) => write_input(path, parts).map_err(|e| Failure(e.to_string())),
        None => print_text(&format_input(parts).map_err(|e| Failure(format!("output: {e}")))?),
    }
}

/// What every build and certificate of one `net` run shares.
struct Setting<'a> {
    parts: &'a InputParts,
    /// `--boundary` with its side ratio.
    boundary: Option<Boundary>,
    seeds: Vec<[f64; 2]>,
    seed: u64,
    max_depth: u32,
    /// `--max-count`.
    max_sites: usize,
}

impl Setting<'_> {
    /// The builder of every net of the run; the stop rule and candidates are set per net.
    fn builder(&self) -> NetBuilder<'_> {
        let builder = NetBuilder::new(self.parts.distance, self.parts.domain, &self.parts.metric)
            .jitter_seed(self.seed)
            .seeds(self.seeds.clone())
            .max_sites(self.max_sites);
        match self.boundary {
            Some(boundary) => builder.boundary(boundary),
            None => builder,
        }
    }

    /// The certificate of the net's diagram (its `eps_upper` is the whole-domain bound).
    fn certify(&self, net: &Net) -> Result<Certificate, InputError> {
        let p = self.parts;
        let diagram = Diagram::new(p.distance, p.domain, net.sites.clone(), p.metric.clone())?;
        Ok(certify_quietly(&diagram, self.max_depth))
    }
}

/// `--until-certified`'s judge: the certificate, with the search's progress on stderr.
struct Certifier<'a> {
    setting: &'a Setting<'a>,
    progress: Progress,
}

impl Judge for Certifier<'_> {
    type Evidence = Certificate;
    type Error = InputError;

    fn judge(&mut self, net: &Net) -> Result<Judged<Certificate>, InputError> {
        let certificate = self.setting.certify(net)?;
        Ok(Judged {
            accepted: certificate.verdict == Verdict::Certified,
            verdict: certificate.verdict.as_str(),
            evidence: certificate,
        })
    }

    fn progress(&mut self, step: SearchStep) {
        self.progress.show(&match step {
            SearchStep::Building {
                sites,
                candidates,
                judged,
            } => format!(
                "net: building {sites} sites from {candidates} candidates ({} so far)",
                runs(judged)
            ),
            SearchStep::Judging { sites, run } => format!("net: certifying {sites} sites (certify run {run})"),
        });
    }
}

/// `"1 certify run"`, `"2 certify runs"`.
fn runs(n: usize) -> String {
    format!("{n} certify run{}", if n == 1 { "" } else { "s" })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_medit_ending_is_replaced_and_a_binary_one_kept_binary() {
        let paths = |base: &str| {
            let p = medit_paths(Path::new(base));
            (
                p.mesh.to_str().unwrap().to_string(),
                p.sol.to_str().unwrap().to_string(),
            )
        };
        let both = |mesh: &str, sol: &str| (mesh.to_string(), sol.to_string());
        assert_eq!(paths("net"), both("net.mesh", "net.sol"));
        assert_eq!(paths("out.mesh"), both("out.mesh", "out.sol"));
        assert_eq!(paths("out.sol"), both("out.mesh", "out.sol"));
        assert_eq!(paths("d.x/OUT.MESH"), both("d.x/OUT.mesh", "d.x/OUT.sol"));
        assert_eq!(paths("out.meshb"), both("out.meshb", "out.solb"));
        assert_eq!(paths("out.Solb"), both("out.meshb", "out.solb"));
        assert_eq!(paths("out.v2"), both("out.v2.mesh", "out.v2.sol"));
        assert_eq!(paths("out.mesh.json"), both("out.mesh.json.mesh", "out.mesh.json.sol"));
        assert_eq!(paths(".mesh"), both(".mesh.mesh", ".mesh.sol"));
    }
}
