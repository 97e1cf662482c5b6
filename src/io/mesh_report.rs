//! The mesher's JSON: [`format_mesh_result`] gives the object `orphanfree mesh --json`
//! prints.
//!
//! The format (one object on one line, keys sorted):
//!
//! ```text
//! {"proven": bool,
//!  "certificate": "certified" | "orphans" | "not_star_shaped" | "undecided",
//!  "dual": "embedded" | "not_embedded" | "undecided",
//!  "covers_domain": bool,
//!  "vertices": n, "triangles": t,
//!  "quality": {"edges": e, "length_mean": l, ...},      (QualityReport::numbers)
//!  "quality_mmg": {...},                                (the same numbers, MMG's semantics)
//!  "rounds": [{"sites": n, "certificate": "...", "dual": "...", "covers_domain": bool,
//!              "added": k, "seconds": s}, ...],
//!  "seconds": {"shaping": s, "total": s}}
//! ```
//!
//! The verdicts are those of the last proof round; every number is in shortest
//! round-trip form (a quality number that is not finite is `null`).

use crate::mesher::{MeshResult, ProofRound};
use crate::quality::QualityReport;
use serde_json::{json, Map, Value};

/// A quality report's numbers ([`QualityReport::numbers`]) as one JSON object.
fn quality(q: &QualityReport) -> Value {
    let mut o = Map::new();
    for (name, value) in q.numbers() {
        o.insert(name, json!(value));
    }
    Value::Object(o)
}

/// One proof round.
fn round(r: &ProofRound) -> Value {
    json!({
        "sites": r.sites,
        "certificate": r.certificate.as_str(),
        "dual": r.dual.as_str(),
        "covers_domain": r.covers_domain,
        "added": r.added,
        "seconds": r.seconds,
    })
}

/// The mesher's result as one line of JSON (see the module docs): the verdicts, the
/// counts, both qualities, the rounds and the seconds.
pub fn format_mesh_result(m: &MeshResult) -> String {
    json!({
        "proven": m.proven,
        "certificate": m.dual.certificate.verdict.as_str(),
        "dual": m.dual.verdict.as_str(),
        "covers_domain": m.dual.covers_domain,
        "vertices": m.sites.len(),
        "triangles": m.triangles.len(),
        "quality": quality(&m.quality),
        "quality_mmg": quality(&m.quality_mmg),
        "rounds": m.rounds.iter().map(round).collect::<Vec<_>>(),
        "seconds": {"shaping": m.shaping_seconds, "total": m.seconds},
    })
    .to_string()
}
