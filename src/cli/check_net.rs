//! `orphanfree check-net SOURCE --eps E [--json]`: whether the sites are an
//! asymmetric eps-net (paper, Definition 1) for a given `eps`.
//!
//! - Cover (`max_p min_v D(v, p) <= eps` over the whole domain): proven when the
//!   certificate's rigorous bound `eps_upper` is at most `eps`; refuted by a point `p`
//!   whose nearest sites are all farther than `eps`, decided exactly
//!   ([`Diagram::compare_radius`]), searched for on a jittered grid. When neither
//!   happens the cover is reported as not holding, with no counterexample, and stderr
//!   says it was neither proven nor refuted.
//! - Packing (every pair has `D(v, w) > eps` or `D(w, v) > eps`): decided exactly
//!   ([`check_packing`]), with the smallest violating pair.
//!
//! SOURCE is `INPUT.json` or `--mesh M --sol S --distance ls|dw --sites F [--domain B]`
//! ([`super::source::Source`]).

use super::Failure;
use super::{bound as bound_text, certify_quietly, number, print_json, print_text};
use clap::Args;
use orphanfree::io::Reader;
use orphanfree::net::{check_packing, cover_over_points, Packing};
use orphanfree::{jittered_grid_for, Diagram, InputError};
use serde::Serialize;
use std::cmp::Ordering;
use std::process::ExitCode;

/// Arguments of `check-net`.
#[derive(Args)]
pub struct CheckNetArgs {
    /// The diagram: INPUT.json (a `net` object is ignored), or --mesh, --sol,
    /// --distance, --sites [--domain].
    #[command(flatten)]
    pub source: super::source::Source,
    /// The radius to check (a distance D, not squared).
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    pub eps: f64,
    /// Print one JSON object on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// When the cover is not proven, look for a counterexample on a jittered N x N grid
    /// (plus the domain corners).
    #[arg(long, value_name = "N", default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub grid: u32,
    /// Seed of that grid's jitter.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Depth limit of the certificate that bounds the cover radius (as `certify`).
    #[arg(long, value_name = "D", default_value_t = 10, value_parser = clap::value_parser!(u32).range(0..=orphanfree::certify::CertifyOptions::MAX_DEPTH as i64))]
    pub max_depth: u32,
}

/// The cover half of the verdict.
enum Cover {
    /// The certificate's bound is at most `eps`.
    Proven,
    /// This point is farther than `eps` from every site (from its nearest sites,
    /// decided exactly; the first one is named).
    Refuted { point: [f64; 2], nearest: usize },
    /// Neither: the bound exceeds `eps` and no sampled point is farther.
    Open { samples: usize },
}

#[derive(Serialize)]
struct CoverJson {
    holds: bool,
    /// `null` when the certificate's bound overflowed (unbounded).
    bound: Option<f64>,
    counterexample: Option<[f64; 2]>,
}

#[derive(Serialize)]
struct PackingJson {
    holds: bool,
    pair: Option<[usize; 2]>,
}

/// The `--json` output; field order is key order.
#[derive(Serialize)]
struct CheckNetJson {
    is_net: bool,
    cover: CoverJson,
    packing: PackingJson,
}

/// Runs `check-net`: exit 0 for an asymmetric eps-net, 1 if not (or if the cover was
/// neither proven nor refuted), 2 for bad input.
pub fn run(args: &CheckNetArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    let diagram = args.source.diagram(reader)?;
    let eps = args.eps;
    if !(eps.is_finite() && eps >= 0.0) {
        return Err(Failure(format!("--eps: {eps} is not a finite radius >= 0")));
    }
    let named = |e: InputError| args.source.named(&e);
    let bound = certify_quietly(&diagram, args.max_depth).stats.eps_upper;
    let cover = if bound <= eps {
        Cover::Proven
    } else {
        // valid query points by construction (with a mesh, tiny coordinates flushed to 0)
        let mut points = jittered_grid_for(diagram.domain(), diagram.metric(), args.grid as usize, args.seed);
        let (lo, hi) = (diagram.domain().min(), diagram.domain().max());
        points.extend([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]]);
        counterexample(&diagram, &points, eps)
            .unwrap_or_else(|e| panic!("the generated probe points were rejected ({e}): this is a bug in orphanfree"))
    };
    let packing = check_packing(&diagram, eps).map_err(named)?;
    let is_net = matches!(cover, Cover::Proven) && packing.holds();
    if let Cover::Open { samples } = cover {
        eprintln!(
            "check-net: the cover at eps = {} was neither proven nor refuted: the certificate bounds the \
             cover radius by {} > eps, and none of {samples} sampled points is farther than eps from its \
             nearest site; try a larger --max-depth or --grid",
            number(eps),
            bound_text(bound)
        );
    }
    if args.json {
        print_json(&CheckNetJson {
            is_net,
            cover: CoverJson {
                holds: matches!(cover, Cover::Proven),
                bound: Some(bound).filter(|b| b.is_finite()),
                counterexample: match cover {
                    Cover::Refuted { point, .. } => Some(point),
                    _ => None,
                },
            },
            packing: PackingJson {
                holds: packing.holds(),
                pair: match packing {
                    Packing::Holds => None,
                    Packing::Violated { i, j } => Some([i, j]),
                },
            },
        })?;
    } else {
        print_text(&summary(eps, bound, &cover, packing, is_net))?;
    }
    Ok(ExitCode::from(if is_net { 0 } else { 1 }))
}

/// A point of `points` with `min_v D(v, p) > eps`, decided exactly: the farthest point
/// by the rigorous enclosures first, then the others in order.
fn counterexample(diagram: &Diagram, points: &[[f64; 2]], eps: f64) -> Result<Cover, InputError> {
    let farthest = cover_over_points(diagram, points)?.farthest.map(|(k, _)| k);
    for k in farthest.into_iter().chain(0..points.len()) {
        let p = points[k];
        let nearest = diagram.nearest_sites(p)?;
        let mut outside = true;
        for &v in &nearest {
            // the smallest distance is attained by a nearest site, so checking them all
            // decides min_v D(v, p) > eps
            if diagram.compare_radius(v, p, eps)? != Ordering::Greater {
                outside = false;
                break;
            }
        }
        if outside {
            return Ok(Cover::Refuted {
                point: p,
                nearest: nearest[0],
            });
        }
    }
    Ok(Cover::Open { samples: points.len() })
}

fn summary(eps: f64, bound: f64, cover: &Cover, packing: Packing, is_net: bool) -> String {
    let bound = bound_text(bound);
    let mut out = format!(
        "asymmetric eps-net at eps = {}: {}\n",
        number(eps),
        if is_net { "yes" } else { "no" }
    );
    out += &match cover {
        Cover::Proven => format!(
            "cover: holds: the certificate bounds max_p min_v D(v, p) by {bound} <= eps over the whole domain\n"
        ),
        Cover::Refuted { point, nearest } => format!(
            "cover: fails: the point ({}, {}) is farther than eps from its nearest site {nearest} \
             (decided exactly); the certificate's bound is {bound}\n",
            number(point[0]),
            number(point[1])
        ),
        Cover::Open { samples } => format!(
            "cover: not decided: the certificate's bound {bound} exceeds eps, and none of {samples} sampled \
             points is farther than eps\n"
        ),
    };
    out += &match packing {
        Packing::Holds => {
            "packing: holds: every pair of sites has D(v, w) > eps or D(w, v) > eps (decided exactly)\n".to_string()
        }
        Packing::Violated { i, j } => format!(
            "packing: fails: sites {i} and {j} have D({i}, {j}) <= eps and D({j}, {i}) <= eps (decided exactly)\n"
        ),
    };
    out
}
