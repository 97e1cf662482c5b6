//! The `orphanfree` binary, end to end: exit codes, the `--json` contract, independent
//! re-verification of every reported witness with the library, and one clear line on
//! stderr for each kind of bad input.

use orphanfree::io::read_input;
use orphanfree::{verify_witness, Witness};
use serde_json::Value;
use std::path::Path;

mod common;
use common::{example, run, temp_file};

/// Runs `walk --json` and parses stdout, which must be exactly one JSON object.
fn walk_json(input: &Path, extra: &[&str]) -> (i32, Value) {
    let mut args = vec!["walk", input.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let r = run(&args);
    assert!(r.stderr.is_empty(), "no progress or errors on stderr: {}", r.stderr);
    assert_eq!(r.stdout.lines().count(), 1, "one line of JSON: {}", r.stdout);
    let v: Value = serde_json::from_str(&r.stdout).expect("stdout is JSON");
    check_key_order(&r.stdout, &v);
    let keys: Vec<&str> = v.as_object().expect("an object").keys().map(String::as_str).collect();
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, ["samples", "verdict", "violations"], "exactly these keys");
    (r.code, v)
}

/// `Value` sorts keys, so the declared order is checked on the text itself.
fn check_key_order(text: &str, v: &Value) {
    let head = format!(
        r#"{{"verdict":{},"samples":{},"violations":["#,
        v["verdict"], v["samples"]
    );
    assert!(text.starts_with(&head), "{text}");
    for x in v["violations"].as_array().unwrap() {
        let f = |key: &str| serde_json::to_string(&x[key]).unwrap();
        let mut object = format!(
            r#"{{"sample":{},"point":{},"site":{},"competitor":{},"t":{}"#,
            f("sample"),
            f("point"),
            f("site"),
            f("competitor"),
            f("t")
        );
        if x.get("t_exact").is_some() {
            object += &format!(r#","t_exact":{}"#, f("t_exact"));
        }
        object.push('}');
        assert!(text.contains(&object), "{object} not in the output");
    }
}

fn point(v: &Value) -> [f64; 2] {
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 2);
    [a[0].as_f64().unwrap(), a[1].as_f64().unwrap()]
}

fn index(v: &Value, key: &str) -> usize {
    v[key].as_u64().unwrap_or_else(|| panic!("{key} is an index: {v}")) as usize
}

/// Checks the shape of every violation and re-verifies its witness with the library.
fn check_violations(input: &Path, out: &Value) -> Vec<usize> {
    let diagram = read_input(input).unwrap().diagram;
    let mut samples_seen = Vec::new();
    for v in out["violations"].as_array().unwrap() {
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        assert!(
            keys == ["competitor", "point", "sample", "site", "t"]
                || keys == ["competitor", "point", "sample", "site", "t", "t_exact"],
            "violation keys {keys:?}"
        );
        let t = v["t"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&t), "t = {t}");
        let t_exact = v.get("t_exact").map(|s| {
            let s = s.as_str().unwrap();
            assert!(s.contains('/'), "t_exact is num/den: {s}");
            s.parse::<rug::Rational>().unwrap()
        });
        let w = Witness {
            site: index(v, "site"),
            point: point(&v["point"]),
            t,
            t_exact,
            competitor: index(v, "competitor"),
            per_triangle: Vec::new(),
        };
        assert_ne!(w.site, w.competitor);
        assert!(verify_witness(&diagram, &w).is_ok(), "the witness re-verifies: {v}");
        samples_seen.push(index(v, "sample"));
    }
    assert!(
        samples_seen.windows(2).all(|p| p[0] < p[1]),
        "samples strictly increase: {samples_seen:?}"
    );
    samples_seen
}

#[test]
fn uniform_metric_has_no_violation_on_the_default_grid() {
    let input = example("uniform.json");
    let (code, out) = walk_json(&input, &[]);
    assert_eq!(code, 0);
    assert_eq!(out["verdict"], "no_violation");
    assert_eq!(out["samples"], 4096);
    assert_eq!(out["violations"].as_array().unwrap().len(), 0);
    for n in [1usize, 7, 30] {
        let (code, out) = walk_json(&input, &["--grid", &n.to_string()]);
        assert_eq!(code, 0);
        assert_eq!(out["samples"].as_u64().unwrap() as usize, n * n);
    }
}

#[test]
fn crossing_anisotropy_is_violated_and_every_witness_verifies() {
    let input = example("crossing_ls.json");
    let (code, out) = walk_json(&input, &[]);
    assert_eq!(code, 1);
    assert_eq!(out["verdict"], "violated");
    assert_eq!(out["samples"], 4096);
    let seen = check_violations(&input, &out);
    assert!(!seen.is_empty());
    // the default samples are the 64 x 64 jittered grid with seed 1
    let diagram = read_input(&input).unwrap().diagram;
    let grid = orphanfree::jittered_grid(diagram.domain(), 64, 1);
    for v in out["violations"].as_array().unwrap() {
        assert_eq!(point(&v["point"]), grid[index(v, "sample")], "points read back exactly");
    }
    // another seed gives other samples (and still verifiable witnesses)
    let (code, other) = walk_json(&input, &["--seed", "5", "--grid", "20"]);
    assert_eq!(code, 1);
    assert_eq!(other["samples"], 400);
    check_violations(&input, &other);
    let grid5 = orphanfree::jittered_grid(diagram.domain(), 20, 5);
    let first = &other["violations"][0];
    assert_eq!(point(&first["point"]), grid5[index(first, "sample")]);
}

#[test]
fn piecewise_constant_jump_under_du_wang_is_violated() {
    let input = example("pc_jump_dw.json");
    let (code, out) = walk_json(&input, &["--grid", "32"]);
    assert_eq!(code, 1);
    assert_eq!(out["verdict"], "violated");
    check_violations(&input, &out);
}

#[test]
fn smooth_piecewise_linear_example_has_no_violation() {
    let (code, out) = walk_json(&example("pl_smooth.json"), &["--grid", "32"]);
    assert_eq!(code, 0);
    assert_eq!(out["verdict"], "no_violation");
    assert_eq!(out["samples"], 1024);
}

#[test]
fn a_samples_file_is_walked_exactly() {
    let samples_path = example("samples.json");
    let text = std::fs::read_to_string(&samples_path).unwrap();
    let samples = orphanfree::io::parse_samples(&text).unwrap();
    assert!(samples.len() >= 5);
    let (code, out) = walk_json(&example("uniform.json"), &["--samples", samples_path.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert_eq!(out["samples"].as_u64().unwrap() as usize, samples.len());
    // under crossing anisotropy, reported points are those samples, at their indices
    let input = example("crossing_ls.json");
    let (code, out) = walk_json(&input, &["--samples", samples_path.to_str().unwrap()]);
    assert_eq!(out["samples"].as_u64().unwrap() as usize, samples.len());
    let seen = check_violations(&input, &out);
    assert_eq!(code, if seen.is_empty() { 0 } else { 1 });
    for v in out["violations"].as_array().unwrap() {
        assert_eq!(point(&v["point"]), samples[index(v, "sample")]);
    }
    // violating points written with 25 significant digits (not the shortest form) read
    // back to the same f64: the reader rounds correctly
    let (_, grid_out) = walk_json(&input, &[]);
    let points: Vec<[f64; 2]> = grid_out["violations"].as_array().unwrap()[..20]
        .iter()
        .map(|v| point(&v["point"]))
        .collect();
    let text: Vec<String> = points.iter().map(|[x, y]| format!("[{x:.24e}, {y:.24e}]")).collect();
    let long = temp_file("long.json", &format!(r#"{{"samples": [{}]}}"#, text.join(", ")));
    let (code, out) = walk_json(&input, &["--samples", long.to_str().unwrap()]);
    assert_eq!(code, 1);
    let reported: Vec<[f64; 2]> = out["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| point(&v["point"]))
        .collect();
    assert_eq!(reported, points, "every point is again a violation, bit for bit");
}

#[test]
fn human_summary_lists_ten_violations_and_the_rest_as_a_count() {
    let r = run(&["walk", "examples/crossing_ls.json"]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.is_empty(),
        "no progress when stderr is not a terminal: {}",
        r.stderr
    );
    assert!(r.stdout.starts_with("verdict: violated"), "{}", r.stdout);
    assert!(r.stdout.contains("samples: 4096"));
    assert_eq!(
        r.stdout
            .lines()
            .filter(|l| l.trim_start().starts_with("sample "))
            .count(),
        10
    );
    let (_, out) = walk_json(&example("crossing_ls.json"), &[]);
    let n = out["violations"].as_array().unwrap().len();
    assert!(r.stdout.contains(&format!("violations: {n}\n")));
    assert!(r.stdout.contains(&format!("... and {} more", n - 10)));
    let decisions = r
        .stdout
        .lines()
        .find(|l| l.starts_with("signs decided: "))
        .expect("a signs-decided line");
    assert!(
        decisions.contains("filter ") && decisions.contains("exact ") && decisions.ends_with("%)"),
        "{decisions}"
    );
    let r = run(&["walk", "examples/uniform.json", "--grid", "4"]);
    assert_eq!(r.code, 0);
    assert!(r.stdout.starts_with("verdict: no violation"), "{}", r.stdout);
    assert!(r.stdout.contains("samples: 16\n") && r.stdout.contains("violations: 0\n"));
}

#[test]
fn help_and_version_exit_zero_and_usage_errors_exit_two() {
    assert_eq!(run(&["--help"]).code, 0);
    assert_eq!(run(&["walk", "--help"]).code, 0);
    let v = run(&["--version"]);
    assert_eq!(v.code, 0);
    assert!(v.stdout.contains(env!("CARGO_PKG_VERSION")));
    assert_eq!(run(&[]).code, 2);
    assert_eq!(run(&["frobnicate"]).code, 2);
    assert_eq!(run(&["walk"]).code, 2);
    assert_eq!(run(&["walk", "examples/uniform.json", "--grid", "0"]).code, 2);
    assert_eq!(run(&["walk", "examples/uniform.json", "--grid", "x"]).code, 2);
    let both = run(&[
        "walk",
        "examples/uniform.json",
        "--samples",
        "examples/samples.json",
        "--grid",
        "3",
    ]);
    assert_eq!(both.code, 2);
    assert!(both.stdout.is_empty());
    assert!(both.stderr.starts_with("error:") && both.stderr.contains("cannot be used with"));
}

/// Runs `args` with and without `--json` and checks the bad-input contract each time
/// ([`common::assert_rejected`]).
fn assert_rejected(args: &[&str], needles: &[&str]) {
    for json in [false, true] {
        let mut all = args.to_vec();
        if json {
            all.push("--json");
        }
        common::assert_rejected(&all, needles);
    }
}

/// Writes an input file and checks that `walk` rejects it naming `needles` and the file.
fn assert_bad_input(name: &str, text: &str, needles: &[&str]) {
    let path = temp_file(name, text);
    let mut all = needles.to_vec();
    all.push(name);
    assert_rejected(&["walk", path.to_str().unwrap()], &all);
}

/// An LS input on the unit square with the given sites and metric.
fn ls(sites: &str, metric: &str) -> String {
    format!(r#"{{"distance": "ls", "domain": [[0, 0], [1, 1]], "sites": {sites}, "metric": {metric}}}"#)
}

const UNIFORM: &str = r#"{"type": "uniform", "tensor": [1, 0, 1]}"#;
const SQUARE_MESH: &str = r#""vertices": [[0, 0], [1, 0], [1, 1], [0, 1]], "triangles": [[0, 1, 2], [0, 2, 3]]"#;

#[test]
fn json_syntax_and_shape_errors() {
    assert_bad_input(
        "malformed.json",
        "{\"distance\": \"ls\",\n \"domain\": [[0, 0], [1, 1]]\n \"sites\": []}",
        &["invalid JSON", "line 3 column 2"],
    );
    assert_bad_input("truncated.json", "{\"distance\": \"ls\",", &["invalid JSON", "line 1"]);
    assert_bad_input(
        "unknown_top.json",
        r#"{"distance": "ls", "domain": [[0, 0], [1, 1]], "sites": [[0.5, 0.5]], "metric": {"type": "uniform", "tensor": [1, 0, 1]}, "colour": 1}"#,
        &["unknown field `colour`", "expected one of", "`metric`"],
    );
    assert_bad_input(
        "unknown_metric_field.json",
        &ls(
            "[[0.5, 0.5]]",
            r#"{"type": "uniform", "tensor": [1, 0, 1], "tensors": []}"#,
        ),
        &["unknown field `tensors`, expected `tensor`"],
    );
    assert_bad_input(
        "unknown_metric_type.json",
        &ls("[[0.5, 0.5]]", r#"{"type": "riemannian", "tensor": [1, 0, 1]}"#),
        &["unknown variant `riemannian`", "piecewise_linear"],
    );
    assert_bad_input(
        "missing_metric.json",
        r#"{"distance": "ls", "domain": [[0, 0], [1, 1]], "sites": [[0.5, 0.5]]}"#,
        &["missing field `metric`"],
    );
    assert_bad_input(
        "bad_distance.json",
        &ls("[[0.5, 0.5]]", UNIFORM).replace("\"ls\"", "\"euclid\""),
        &["unknown variant `euclid`, expected `ls` or `dw`"],
    );
}

#[test]
fn non_finite_numbers() {
    assert_bad_input(
        "huge.json",
        &ls("[[0.5, 1e999]]", UNIFORM),
        &["number out of range", "line 1 column", "finite"],
    );
    assert_bad_input(
        "nan.json",
        &ls("[[0.5, 0.5]]", r#"{"type": "uniform", "tensor": [NaN, 0, 1]}"#),
        &["line 1 column", "no NaN or Infinity"],
    );
}

#[test]
fn bad_tensors_are_named() {
    assert_bad_input(
        "not_pd_uniform.json",
        &ls("[[0.5, 0.5]]", r#"{"type": "uniform", "tensor": [1, 2, 1]}"#),
        &["metric.tensor: tensor [1.0, 2.0, 1.0] is not positive definite"],
    );
    assert_bad_input(
        "not_pd_site.json",
        &ls(
            "[[0.2, 0.5], [0.8, 0.5]]",
            r#"{"type": "per_site", "tensors": [[1, 0, 1], [1, 2, 1]]}"#,
        ),
        &["metric.tensors[1] (site 1)", "not positive definite"],
    );
    assert_bad_input(
        "not_pd_triangle.json",
        &ls(
            "[[0.7, 0.2]]",
            &format!(r#"{{"type": "piecewise_constant", {SQUARE_MESH}, "tensors": [[1, 0, 1], [1, 2, 1]]}}"#),
        ),
        &["metric.tensors[1] (triangle 1)", "not positive definite"],
    );
    assert_bad_input(
        "count_sites.json",
        &ls(
            "[[0.2, 0.5], [0.8, 0.5]]",
            r#"{"type": "per_site", "tensors": [[1, 0, 1]]}"#,
        ),
        &["expected one per site (2), found 1"],
    );
    assert_bad_input(
        "count_vertices.json",
        &ls(
            "[[0.7, 0.2]]",
            &format!(r#"{{"type": "piecewise_linear", {SQUARE_MESH}, "tensors": [[1, 0, 1], [1, 0, 1]]}}"#),
        ),
        &["metric tensors: expected one per vertex (4), found 2"],
    );
    assert_bad_input(
        "short_tensor.json",
        &ls("[[0.5, 0.5]]", r#"{"type": "uniform", "tensor": [1, 0]}"#),
        &["invalid length 2, expected an array of length 3"],
    );
    assert_bad_input(
        "per_site_dw.json",
        &ls(
            "[[0.2, 0.5], [0.8, 0.5]]",
            r#"{"type": "per_site", "tensors": [[1, 0, 1], [2, 0, 1]]}"#,
        )
        .replace("\"ls\"", "\"dw\""),
        &["per_site", "Du/Wang"],
    );
}

fn mesh_metric(vertices: &str, triangles: &str, tensors: &str) -> String {
    format!(
        r#"{{"type": "piecewise_constant", "vertices": {vertices}, "triangles": {triangles}, "tensors": {tensors}}}"#
    )
}

#[test]
fn bad_meshes_are_named() {
    let square = "[[0, 0], [1, 0], [1, 1], [0, 1]]";
    let two = "[[1, 0, 1], [1, 0, 1]]";
    assert_bad_input(
        "index_range.json",
        &ls("[[0.5, 0.2]]", &mesh_metric(square, "[[0, 1, 2], [0, 2, 7]]", two)),
        &["triangle 1 uses vertex index 7", "0-based"],
    );
    assert_bad_input(
        "degenerate.json",
        &ls(
            "[[0.5, 0.2]]",
            &mesh_metric(
                "[[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]",
                "[[0, 1, 2], [0, 2, 3], [0, 4, 2]]",
                "[[1, 0, 1], [1, 0, 1], [1, 0, 1]]",
            ),
        ),
        &["triangle 2", "degenerate"],
    );
    assert_bad_input(
        "overlap.json",
        &ls(
            "[[0.5, 0.2]]",
            &mesh_metric(
                square,
                "[[0, 1, 2], [0, 2, 3], [0, 1, 3]]",
                "[[1, 0, 1], [1, 0, 1], [1, 0, 1]]",
            ),
        ),
        &["mesh:", "overlap"],
    );
    assert_bad_input(
        "not_covering.json",
        &ls(
            "[[0.2, 0.2]]",
            &mesh_metric("[[0, 0], [0.5, 0], [0.5, 1], [0, 1]]", "[[0, 1, 2], [0, 2, 3]]", two),
        ),
        &["do not cover the domain"],
    );
    assert_bad_input(
        "ambiguous_site.json",
        &ls(
            "[[0.5, 0.5], [0.9, 0.1]]",
            &mesh_metric(square, "[[0, 1, 2], [0, 2, 3]]", "[[1, 0, 1], [4, 0, 1]]"),
        ),
        &["site 0", "per_site or piecewise_linear"],
    );
}

#[test]
fn bad_domains_and_sites_are_named() {
    assert_bad_input(
        "inverted.json",
        &ls("[[0.5, 0.5]]", UNIFORM).replace("[[0, 0], [1, 1]]", "[[1, 0], [0, 1]]"),
        &["domain: empty or inverted in x"],
    );
    assert_bad_input(
        "duplicate.json",
        &ls("[[0.5, 0.5], [0.1, 0.1], [0.5, 0.5]]", UNIFORM),
        &["site 2: coincides with site 0"],
    );
    assert_bad_input(
        "outside.json",
        &ls("[[0.5, 0.5], [1.5, 0.5]]", UNIFORM),
        &["site 1: point (1.5, 0.5) lies outside the domain"],
    );
    assert_bad_input("no_sites.json", &ls("[]", UNIFORM), &["at least one site"]);
}

#[test]
fn bad_samples_and_missing_files_are_named() {
    let samples = temp_file(
        "outside_samples.json",
        r#"{"samples": [[0.5, 0.5], [0.1, 0.9], [1.25, 0.5]]}"#,
    );
    assert_rejected(
        &["walk", "examples/uniform.json", "--samples", samples.to_str().unwrap()],
        &[
            "outside_samples.json",
            "sample 2: point (1.25, 0.5) lies outside the domain",
        ],
    );
    let samples = temp_file("samples_typo.json", r#"{"sample": [[0.5, 0.5]]}"#);
    assert_rejected(
        &["walk", "examples/uniform.json", "--samples", samples.to_str().unwrap()],
        &["samples_typo.json", "unknown field `sample`, expected `samples`"],
    );
    assert_rejected(&["walk", "no/such/input.json"], &["no/such/input.json", "cannot read"]);
    assert_rejected(
        &["walk", "examples/uniform.json", "--samples", "no_such_samples.json"],
        &["no_such_samples.json", "cannot read"],
    );
}

/// Runs `certify --json` and parses stdout, which must be exactly one JSON object.
fn certify_json(input: &Path, extra: &[&str]) -> (i32, Value) {
    let mut args = vec!["certify", input.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let r = run(&args);
    assert!(r.stderr.is_empty(), "no progress or errors on stderr: {}", r.stderr);
    assert_eq!(r.stdout.lines().count(), 1, "one line of JSON: {}", r.stdout);
    let v: Value = serde_json::from_str(&r.stdout).expect("stdout is JSON");
    assert!(r.stdout.starts_with(r#"{"verdict":"#), "{}", r.stdout);
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["orphans", "stats", "undecided", "verdict", "witnesses"]);
    (r.code, v)
}

#[test]
fn certify_proves_the_uniform_example_and_bounds_the_cover_radius() {
    let (code, v) = certify_json(&example("uniform.json"), &[]);
    assert_eq!(code, 0);
    assert_eq!(v["verdict"], "certified");
    assert!(v["witnesses"].as_array().unwrap().is_empty());
    assert!(v["undecided"].as_array().unwrap().is_empty());
    let stats = &v["stats"];
    for key in ["cells", "cells_per_site", "eps_upper", "leaves", "sites"] {
        assert!(stats[key].as_f64().unwrap() > 0.0, "{key}: {stats}");
    }
    assert_eq!(stats["sites"], 20);
    // the bound holds at sampled points
    let diagram = read_input(example("uniform.json")).unwrap().diagram;
    let eps = stats["eps_upper"].as_f64().unwrap();
    for q in orphanfree::jittered_grid(diagram.domain(), 30, 3) {
        let s = diagram.nearest_sites(q).unwrap()[0];
        assert!(diagram.compare_radius(s, q, eps).unwrap().is_le(), "{q:?}");
    }
}

#[test]
fn certify_proves_the_orphan_of_the_crossing_pair_and_its_witnesses_verify() {
    let (code, v) = certify_json(&example("crossing_ls.json"), &["--max-depth", "8"]);
    assert_eq!(code, 1);
    assert_eq!(v["verdict"], "orphans");
    let diagram = read_input(example("crossing_ls.json")).unwrap().diagram;
    let orphans = v["orphans"].as_array().unwrap();
    assert!(!orphans.is_empty());
    for o in orphans {
        let site = o["site"].as_u64().unwrap() as usize;
        let p = [o["point"][0].as_f64().unwrap(), o["point"][1].as_f64().unwrap()];
        assert!(diagram.nearest_sites(p).unwrap().contains(&site));
        assert!(o["area"].as_f64().unwrap() > 0.0);
    }
    for w in v["witnesses"].as_array().unwrap() {
        let witness = Witness {
            site: w["site"].as_u64().unwrap() as usize,
            point: [w["point"][0].as_f64().unwrap(), w["point"][1].as_f64().unwrap()],
            t: w["t"].as_f64().unwrap(),
            t_exact: None,
            competitor: w["competitor"].as_u64().unwrap() as usize,
            per_triangle: Vec::new(),
        };
        assert!(verify_witness(&diagram, &witness).is_ok(), "{w}");
    }
}

/// `--no-orphan-search` stops at the witnesses: the same first pass, no orphans, the
/// verdict not star-shaped, and fewer cells than with the search.
#[test]
fn certify_without_the_orphan_search_reports_the_witnesses_alone() {
    let (_, full) = certify_json(&example("crossing_ls.json"), &["--max-depth", "8"]);
    let (code, v) = certify_json(
        &example("crossing_ls.json"),
        &["--max-depth", "8", "--no-orphan-search"],
    );
    assert_eq!(code, 1);
    assert_eq!(full["verdict"], "orphans");
    assert_eq!(v["verdict"], "not_star_shaped");
    assert!(v["orphans"].as_array().unwrap().is_empty());
    assert_eq!(v["witnesses"], full["witnesses"]);
    assert!(v["stats"]["cells"].as_u64() < full["stats"]["cells"].as_u64(), "{v}");
    let text = run(&["certify", "examples/crossing_ls.json", "--no-orphan-search"]);
    assert!(text.stdout.contains("verdict: not_star_shaped"), "{}", text.stdout);
}

/// `--orphan-cells` bounds the orphan search: a search cut short proves nothing, the
/// verdict stays not star-shaped, and the budget is not reported exhausted.
#[test]
fn certify_with_a_small_orphan_allowance_stops_at_the_witnesses() {
    let (_, first) = certify_json(&example("crossing_ls.json"), &["--no-orphan-search"]);
    let (code, v) = certify_json(&example("crossing_ls.json"), &["--orphan-cells", "1000"]);
    assert_eq!(code, 1);
    assert_eq!(v["verdict"], "not_star_shaped");
    assert!(v["stats"]["exhausted"].is_null(), "{v}");
    let first_cells = first["stats"]["cells"].as_u64().unwrap();
    let cells = v["stats"]["cells"].as_u64().unwrap();
    assert!(
        cells > first_cells && cells <= first_cells + 1000,
        "{first_cells} then {cells}"
    );
    let (_, full) = certify_json(&example("crossing_ls.json"), &[]);
    assert_eq!(full["verdict"], "orphans");
    let both = run(&[
        "certify",
        "examples/crossing_ls.json",
        "--no-orphan-search",
        "--orphan-cells",
        "5",
    ]);
    assert_eq!(both.code, 2);
}

#[test]
fn certify_refutes_the_piecewise_constant_jump_and_rejects_bad_depths() {
    let (code, v) = certify_json(&example("pc_jump_dw.json"), &[]);
    assert_eq!(code, 1);
    assert!(v["verdict"] == "not_star_shaped" || v["verdict"] == "orphans", "{v}");
    assert!(!v["witnesses"].as_array().unwrap().is_empty());
    let r = run(&[
        "certify",
        example("uniform.json").to_str().unwrap(),
        "--max-depth",
        "2101",
    ]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.starts_with("error:"), "{}", r.stderr);
}

#[test]
fn certify_with_no_refinement_is_undecided_or_refuted_never_certified() {
    let (code, v) = certify_json(&example("crossing_ls.json"), &["--max-depth", "0"]);
    assert_ne!(v["verdict"], "certified");
    assert_eq!(code, if v["verdict"] == "undecided" { 3 } else { 1 });
}

/// The text summary lists the orphans as it lists the witnesses (site, point, area),
/// and they agree with the JSON.
#[test]
fn certify_text_lists_the_orphans() {
    let (_, v) = certify_json(&example("pc_jump_dw.json"), &[]);
    let r = run(&["certify", example("pc_jump_dw.json").to_str().unwrap()]);
    assert_eq!(r.code, 1);
    let orphans = v["orphans"].as_array().unwrap();
    assert!(!orphans.is_empty());
    let lines: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| l.trim_start().starts_with("orphan:"))
        .collect();
    assert_eq!(lines.len(), orphans.len().min(10), "{}", r.stdout);
    for (line, o) in lines.iter().zip(orphans) {
        let site = o["site"].as_u64().unwrap();
        assert!(line.contains(&format!("site {site} owns")), "{line}");
        let x = o["point"][0].as_f64().unwrap();
        assert!(line.contains(&format!("{x:?}")), "{line}");
    }
}
