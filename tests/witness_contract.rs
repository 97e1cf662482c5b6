//! The witness contract, re-checked by an independent checker written from the README
//! alone (`common::checker`, rational arithmetic, none of the crate's predicates): every
//! witness the walk and the certificate report, through the library and through the
//! CLI's JSON, on every shipped example and test input.

mod common;

use common::build::t;
use common::checker::check_witness;
use orphanfree::certify::{certify, CertifyOptions, TriangleCompetitor};
use orphanfree::{
    jittered_grid, jittered_grid_for, verify_witness, walk, Diagram, Distance, Domain, Mesh, MetricField,
    PiecewiseConstant, Witness,
};
use std::path::{Path, PathBuf};

/// A fan of four triangles around `(0.5, 0.5)`, Du/Wang, piecewise constant: below
/// the diagonal from `(0, 0)` to `(0.5, 0.5)` the tensor `[2, -1, 1]`, left of it
/// `[1, 0, 64]`, and `[2, -1.9, 2]` (cheap along the diagonal) on the two triangles
/// beyond the centre. The segment from site 0 at `(0.125, 0.125)` to `(0.625, 0.625)`
/// runs along the diagonal edges; on the first one, where two tensors apply, site 1 is
/// closer under the one and site 2 under the other: a point outside `R_0` that no
/// single competitor proves to be.
fn diagonal_jump() -> Diagram {
    let vertices = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    let triangles = vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]];
    let (below, left, beyond) = (t(2.0, -1.0, 1.0), t(1.0, 0.0, 64.0), t(2.0, -1.9, 2.0));
    let field = PiecewiseConstant::new(
        Mesh::new(vertices, triangles).unwrap(),
        vec![below, beyond, beyond, left],
    );
    let sites = vec![[0.125, 0.125], [0.3125, 0.0625], [0.125, 0.6875]];
    let metric = MetricField::PiecewiseConstant(field.unwrap());
    Diagram::new(Distance::DuWang, Domain::unit(), sites, metric).unwrap()
}

/// The audit's case: the segment from site 0 to `(0.625, 0.625)` runs along the
/// diagonal edge; its witness must hold under both tensors there, with a competitor
/// per triangle where no one site is closer under both.
#[test]
fn a_witness_on_a_piecewise_constant_edge_names_a_closer_site_for_every_tensor() {
    let d = diagonal_jump();
    let r = walk(&d, &[[0.625, 0.625]], |_| {}).unwrap();
    let [v] = &r.violations[..] else {
        panic!("one violation expected: {:?}", r.violations)
    };
    let w = &v.witness;
    check_witness(&d, w).unwrap();
    assert_eq!((w.site, w.competitor, w.t), (0, 1, 0.65625));
    assert_eq!(
        w.per_triangle,
        [TriangleCompetitor {
            triangle: 3,
            competitor: 2
        }]
    );
    // the violating point lies on the diagonal, where two tensors apply
    let p = w.violating_point(d.sites()[w.site]);
    assert_eq!(p[0], p[1], "{w:?}");
    assert!(!w.per_triangle.is_empty(), "{w:?}");
    // dropping the per-triangle competitors breaks the proof, exactly as a re-checker sees it
    let single = Witness {
        per_triangle: Vec::new(),
        ..w.clone()
    };
    assert!(check_witness(&d, &single).is_err());
    assert!(verify_witness(&d, &single).is_err());
}

/// Every witness of a dense walk of that diagram verifies, by both checkers.
#[test]
fn every_witness_of_the_diagonal_jump_verifies_independently() {
    let d = diagonal_jump();
    let r = walk(&d, &jittered_grid(d.domain(), 64, 1), |_| {}).unwrap();
    assert!(r.violations.len() > 100);
    for v in &r.violations {
        check_witness(&d, &v.witness).unwrap_or_else(|e| panic!("{e}: {v:?}"));
    }
    let c = certify(&d, &CertifyOptions::default());
    assert!(!c.witnesses.is_empty());
    for w in &c.witnesses {
        check_witness(&d, w).unwrap_or_else(|e| panic!("{e}: {w:?}"));
    }
}

/// Every shipped example and test input with sites.
fn inputs() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in ["examples", "tests/data"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_str().unwrap().to_owned();
            // sample files and site-free metrics (inputs for `net`) have no diagram to walk
            if name.ends_with(".json") && !name.contains("samples") && !name.contains("metric") {
                out.push(path);
            }
        }
    }
    out.sort();
    assert!(out.len() >= 14, "{out:?}");
    out
}

/// A witness from the JSON of `walk --json` (a violation) or `certify --json`.
fn witness_from_json(w: &serde_json::Value) -> Witness {
    let index = |key: &str| w[key].as_u64().unwrap_or_else(|| panic!("{key} in {w}")) as usize;
    let point = [w["point"][0].as_f64().unwrap(), w["point"][1].as_f64().unwrap()];
    let t_exact = w
        .get("t_exact")
        .map(|r| rug::Rational::parse(r.as_str().unwrap()).unwrap().into());
    let per_triangle = w.get("per_triangle").map_or(Vec::new(), |list| {
        list.as_array()
            .unwrap()
            .iter()
            .map(|c| TriangleCompetitor {
                triangle: c["triangle"].as_u64().unwrap() as usize,
                competitor: c["competitor"].as_u64().unwrap() as usize,
            })
            .collect()
    });
    Witness {
        t_exact,
        per_triangle,
        ..Witness::new(index("site"), point, w["t"].as_f64().unwrap(), index("competitor"))
    }
}

/// The library's walk and certificate and the CLI's JSON output, on every input: each
/// witness passes the independent check.
#[test]
fn every_witness_on_every_test_input_passes_the_independent_check() {
    let mut checked = 0;
    for path in inputs() {
        let d = orphanfree::io::read_input(&path).unwrap().diagram;
        let name = path.display().to_string();
        let r = walk(&d, &jittered_grid_for(d.domain(), d.metric(), 96, 2), |_| {}).unwrap();
        let c = certify(&d, &CertifyOptions::default());
        let library = r.violations.into_iter().map(|v| v.witness).chain(c.witnesses);
        let cli = ["walk", "certify"].into_iter().flat_map(|command| {
            let run = common::run(&[command, &name, "--json"]);
            assert!(matches!(run.code, 0 | 1 | 3), "{command} {name}: {}", run.stderr);
            let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
            let key = if command == "walk" { "violations" } else { "witnesses" };
            json[key]
                .as_array()
                .unwrap()
                .iter()
                .map(witness_from_json)
                .collect::<Vec<_>>()
        });
        for w in library.chain(cli) {
            check_witness(&d, &w).unwrap_or_else(|e| panic!("{name}: {e}: {w:?}"));
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked} witnesses checked");
}
