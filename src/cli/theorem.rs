//! `orphanfree theorem SOURCE [--json]`: whether Theorem 1 (Du/Wang) or Theorem 2
//! (Labelle/Shewchuk) proves the diagram orphan-free a priori.
//!
//! `eps` is the certificate's rigorous bound of the whole-domain cover radius, so the
//! cover half of the net property holds at `eps` by construction; [`TheoremCheck`]
//! decides the packing at `eps` exactly, bounds sigma and compares `eps * sigma_upper`
//! with the theorem's threshold.
//!
//! In the JSON output a number that is not finite is written as `null`, deliberately:
//! `sigma_lower` is `null` when the samples prove sigma infinite (a piecewise-constant
//! metric that jumps inside the domain) or sigma is undefined (a per-site metric);
//! `sigma_upper` and `product` are `null` when no finite rigorous bound exists (such a
//! jump, a per-site metric, or an overflowing bound); `eps` is `null` when the
//! certificate's cover bound overflows the `f64` range (coordinates or tensors so large
//! that `D` itself overflows). An unbounded `eps` is a result, not an error: the theorem
//! does not apply (exit 1) and the text output says why.
//!
//! SOURCE is `INPUT.json` or `--mesh M --sol S --distance ls|dw --sites F [--domain B]`
//! ([`super::source::Source`]).

use super::Failure;
use super::{bound, certify_quietly, number, print_json, print_text};
use clap::Args;
use orphanfree::io::Reader;
use orphanfree::net::{Packing, TheoremCheck};
use orphanfree::{Distance, InputError, MetricField};
use serde::Serialize;
use std::process::ExitCode;

/// Arguments of `theorem`.
#[derive(Args)]
pub struct TheoremArgs {
    /// The diagram: INPUT.json (a `net` object is ignored), or --mesh, --sol,
    /// --distance, --sites [--domain].
    #[command(flatten)]
    pub source: super::source::Source,
    /// Print one JSON object on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Depth limit of the certificate that bounds the cover radius (as `certify`).
    #[arg(long, value_name = "D", default_value_t = 10, value_parser = clap::value_parser!(u32).range(0..=orphanfree::certify::CertifyOptions::MAX_DEPTH as i64))]
    pub max_depth: u32,
}

/// The `--json` output; field order is key order.
#[derive(Serialize)]
struct TheoremJson {
    eps: Option<f64>,
    is_net: bool,
    sigma_lower: Option<f64>,
    sigma_upper: Option<f64>,
    product: Option<f64>,
    threshold: f64,
    theorem_applies: bool,
}

/// `Some(x)` for a finite `x`, else `None` (written as `null`).
fn finite(x: Option<f64>) -> Option<f64> {
    x.filter(|x| x.is_finite())
}

/// The sampled lower estimate of sigma, `None` when sigma is infinite (proven by the
/// samples) or undefined (a per-site metric, which [`TheoremCheck::compute`] reports as 0).
fn sigma_lower(check: &TheoremCheck, metric: &MetricField) -> Option<f64> {
    match metric {
        MetricField::PerSite(_) => None,
        _ => finite(Some(check.sigma_lower)),
    }
}

/// Runs `theorem`: exit 0 when the theorem applies, 1 when not, 2 for bad input.
pub fn run(args: &TheoremArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    let diagram = args.source.diagram(reader)?;
    let named = |e: InputError| args.source.named(&e);
    let eps = certify_quietly(&diagram, args.max_depth).stats.eps_upper;
    let check = TheoremCheck::compute(&diagram, eps).map_err(named)?;
    if args.json {
        print_json(&TheoremJson {
            eps: finite(Some(check.eps)),
            is_net: check.is_net,
            sigma_lower: sigma_lower(&check, diagram.metric()),
            sigma_upper: finite(check.sigma_upper),
            product: finite(check.product),
            threshold: check.threshold,
            theorem_applies: check.theorem_applies,
        })?;
    } else {
        print_text(&summary(&check, diagram.metric()))?;
    }
    Ok(ExitCode::from(if check.theorem_applies { 0 } else { 1 }))
}

/// The text output: the theorem, eps, the packing, sigma, the product and the answer.
fn summary(c: &TheoremCheck, metric: &MetricField) -> String {
    let (theorem, name) = match c.distance {
        Distance::DuWang => (1, "Du/Wang"),
        Distance::LabelleShewchuk => (2, "Labelle/Shewchuk"),
    };
    let mut out = format!(
        "Theorem {theorem} ({name}): the diagram of an asymmetric eps-net is orphan-free (every region \
         star-shaped) when eps * sigma <= {}\n",
        number(c.threshold)
    );
    out += &format!(
        "eps = {}: the certificate's rigorous bound of the cover radius over the whole domain\n",
        bound(c.eps)
    );
    out += &match c.packing {
        Packing::Holds => {
            "net: yes: the packing holds at that eps (decided exactly), and the cover by construction\n".to_string()
        }
        Packing::Violated { i, j } => {
            format!("net: no: sites {i} and {j} have D({i}, {j}) <= eps and D({j}, {i}) <= eps (decided exactly)\n")
        }
    };
    out += &sigma_line(c, metric);
    if let Some(p) = c.product.filter(|p| p.is_finite()) {
        out += &format!("eps * sigma <= {} (threshold {})\n", number(p), number(c.threshold));
    }
    if c.theorem_applies {
        out +=
            &format!("applies: yes: by Theorem {theorem} every region is star-shaped from its site, so no orphans\n");
    } else {
        out += &format!(
            "applies: no: {}; this proves nothing against the diagram (`orphanfree certify` decides it)\n",
            why_not(c)
        );
    }
    out
}

/// The sigma line: the sampled estimate and the rigorous bound, or why there is none.
fn sigma_line(c: &TheoremCheck, metric: &MetricField) -> String {
    match (sigma_lower(c, metric), c.sigma_upper.filter(|s| s.is_finite())) {
        (Some(lower), Some(upper)) => format!(
            "sigma: >= {} (sampled estimate), <= {} (rigorous)\n",
            number(lower),
            number(upper)
        ),
        (Some(lower), None) => format!(
            "sigma: >= {} (sampled estimate); no finite rigorous upper bound: {}\n",
            number(lower),
            no_sigma(metric)
        ),
        (None, _) => format!("sigma: {}\n", no_sigma(metric)),
    }
}

/// Why the theorem does not apply: every reason, joined with ", and ".
fn why_not(c: &TheoremCheck) -> String {
    let mut why_not = Vec::new();
    if !c.is_net {
        why_not.push("the sites are not an asymmetric eps-net at the certified eps".to_string());
    }
    match c.product.filter(|p| p.is_finite()) {
        Some(p) if p > c.threshold => why_not.push(format!(
            "eps * sigma_upper = {} exceeds the threshold by a factor {:.3}",
            number(p),
            p / c.threshold
        )),
        Some(_) => {}
        None if !c.eps.is_finite() => why_not.push(
            "the cover bound eps is unbounded (it overflows f64), so no eps-net with a finite eps is known".to_string(),
        ),
        None if c.sigma_upper.is_some_and(|s| s.is_finite()) => {
            why_not.push("eps * sigma_upper overflows f64".to_string())
        }
        None => why_not.push("sigma has no finite rigorous bound".to_string()),
    }
    why_not.join(", and ")
}

/// Why a metric has no finite rigorous sigma bound.
fn no_sigma(metric: &MetricField) -> &'static str {
    match metric {
        MetricField::PerSite(_) => "a per_site metric is not a field over the domain, so sigma is undefined",
        MetricField::PiecewiseConstant(_) => {
            "a piecewise-constant metric with different tensors jumps, so sigma is infinite (the theorems need \
             a continuous metric)"
        }
        MetricField::Uniform(_) | MetricField::PiecewiseLinear(_) => "the bound overflowed",
    }
}
