//! The dual's JSON, as `orphanfree dual --json` prints it ([`format_dual`]):
//!
//! ```text
//! {"verdict": "embedded" | "not_embedded" | "undecided",
//!  "disk": bool, "covers_domain": bool,
//!  "triangles": [[i, j, k], ...],            (counter-clockwise site indices)
//!  "vertices": [{"sites": [i, j, k, ...], "box": [[x0, y0], [x1, y1]],
//!                "exact": ["num/den", "num/den"]  (only for exact vertices)}, ...],
//!  "degenerate": [{"sites": [...], "point": ["num/den", "num/den"],
//!                  "triangles": [[i, j, k], ...]}, ...],
//!  "edges": [{"sites": [a, b], "segment": [[x, y], [x, y]]}, ...],
//!  "evidence": [{"kind": "...", ...}, ...],
//!  "undecided": [{"box": [[x0, y0], [x1, y1]], "sets": [[a, b], [a, b, c], ...]}, ...],
//!  "certificate": "certified" | "orphans" | "not_star_shaped" | "undecided",
//!  "stats": {"sites": n, "triangles": t, "edges": e, "vertices": v, "degenerate": d,
//!            "leaves": l, "absence_cells": c, "seconds": s}}
//! ```
//!
//! `vertices` are the proven Voronoi vertices: a closed box holding the vertex on which
//! every other site is strictly farther, or the box around an exact vertex (whose
//! rationals are given). `degenerate` lists the vertices where four or more regions
//! meet, with the fan that triangulates them (sites counter-clockwise around the
//! vertex, fanned from the lowest index). `edges` are the edges proven by a sign change
//! that belong to no proven vertex. Evidence items name triangles by their sites:
//! `{"kind": "flat", "triangle": [i, j, k]}`, `"inverted"` (with `"fold": null` or
//! `{"neighbor": [..], "edge": [a, b]}`), `"non_manifold_edge"` (`"edge"`,
//! `"triangles"`), `"non_manifold_vertex"` (`"vertex"`, `"fans"`), `"non_orientable"`
//! (`"triangles"`), `"lone_edge"` (`"edge"`), `"crossing_edges"` (`"first"`,
//! `"second"`), `"bad_nesting"` (`"cycle"` as its vertices, `"vertex"`, `"depth"`),
//! `"coincident_points"` (`"first"`, `"second"`). Numbers print in shortest round-trip
//! form.
//!
//! [`evidence_flags`] gives the per-triangle `flag` that `dual -o` and `mesh -o` write
//! as a VTK cell field.

use crate::dual::embed::EmbeddingEvidence;
use crate::dual::Dual;
use rug::Rational;
use serde_json::{json, Value};

fn rational(r: &Rational) -> String {
    format!("{}/{}", r.numer(), r.denom())
}

/// One evidence item, triangles named by their sites.
fn evidence(dual: &Dual, e: &EmbeddingEvidence) -> Value {
    let t = |k: usize| dual.triangles[k];
    match e {
        EmbeddingEvidence::CoincidentPoints { first, second } => {
            json!({"kind": "coincident_points", "first": first, "second": second})
        }
        EmbeddingEvidence::LoneEdge { edge } => json!({"kind": "lone_edge", "edge": edge}),
        EmbeddingEvidence::Flat { triangle } => json!({"kind": "flat", "triangle": t(*triangle)}),
        EmbeddingEvidence::NonManifoldEdge { edge, triangles } => json!({
            "kind": "non_manifold_edge",
            "edge": edge,
            "triangles": triangles.iter().map(|&k| t(k)).collect::<Vec<_>>(),
        }),
        EmbeddingEvidence::NonManifoldVertex { vertex, fans } => {
            json!({"kind": "non_manifold_vertex", "vertex": vertex, "fans": fans})
        }
        EmbeddingEvidence::NonOrientable { triangles } => json!({
            "kind": "non_orientable",
            "triangles": triangles.iter().map(|&k| t(k)).collect::<Vec<_>>(),
        }),
        EmbeddingEvidence::Inverted { triangle, fold } => json!({
            "kind": "inverted",
            "triangle": t(*triangle),
            "fold": fold.as_ref().map(|f| json!({"neighbor": t(f.neighbor), "edge": f.edge})),
        }),
        EmbeddingEvidence::CrossingEdges { first, second } => {
            json!({"kind": "crossing_edges", "first": first, "second": second})
        }
        EmbeddingEvidence::BadNesting { cycle, vertex, depth } => json!({
            "kind": "bad_nesting",
            "cycle": dual.boundary.get(*cycle),
            "vertex": vertex,
            "depth": depth,
        }),
    }
}

/// One flag per triangle of `dual`: 1 where an evidence item names the triangle (a
/// flat, inverted or non-orientable one, or one at a non-manifold edge), else 0.
pub fn evidence_flags(dual: &Dual) -> Vec<i64> {
    let mut out = vec![0; dual.triangles.len()];
    for e in &dual.evidence {
        let named: Vec<usize> = match e {
            EmbeddingEvidence::Flat { triangle } | EmbeddingEvidence::Inverted { triangle, .. } => vec![*triangle],
            EmbeddingEvidence::NonManifoldEdge { triangles, .. } | EmbeddingEvidence::NonOrientable { triangles } => {
                triangles.clone()
            }
            _ => Vec::new(),
        };
        for k in named {
            out[k] = 1;
        }
    }
    out
}

/// The dual as one JSON object (see the module docs); `sites` is the diagram's site
/// count.
pub fn format_dual(dual: &Dual, sites: usize) -> String {
    let vertices: Vec<Value> = dual
        .vertices
        .iter()
        .map(|v| {
            let mut o = json!({"sites": v.sites, "box": v.bounds});
            if let Some(p) = &v.exact {
                o["exact"] = json!([rational(&p[0]), rational(&p[1])]);
            }
            o
        })
        .collect();
    let degenerate: Vec<Value> = dual
        .degenerate
        .iter()
        .map(|d| {
            json!({
                "sites": d.sites,
                "point": [rational(&d.point[0]), rational(&d.point[1])],
                "triangles": d.triangles,
            })
        })
        .collect();
    let edges: Vec<Value> = dual
        .edge_proofs
        .iter()
        .map(|e| json!({"sites": e.sites, "segment": e.segment}))
        .collect();
    let undecided: Vec<Value> = dual
        .undecided
        .iter()
        .map(|u| json!({"box": u.bounds, "sets": u.sets}))
        .collect();
    json!({
        "verdict": dual.verdict.as_str(),
        "disk": dual.disk,
        "covers_domain": dual.covers_domain,
        "triangles": dual.triangles,
        "vertices": vertices,
        "degenerate": degenerate,
        "edges": edges,
        "evidence": dual.evidence.iter().map(|e| evidence(dual, e)).collect::<Vec<_>>(),
        "undecided": undecided,
        "certificate": dual.certificate.verdict.as_str(),
        "stats": {
            "sites": sites,
            "triangles": dual.triangles.len(),
            "edges": dual.edges.len(),
            "vertices": dual.vertices.len(),
            "degenerate": dual.degenerate.len(),
            "leaves": dual.stats.leaves,
            "absence_cells": dual.stats.absence_cells,
            "seconds": dual.stats.seconds,
        },
    })
    .to_string()
}
