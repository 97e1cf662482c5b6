//! The epsilon-net commands of the binary, end to end: `net` (its OUT.json re-reads,
//! `certify` accepts it, `--count`, `--eps` and `--until-certified` keep their promises,
//! checked with the library), `check-net` (cover and packing, with exact
//! counterexamples) and `theorem` (the JSON contract, and that an applying theorem is
//! never contradicted by the certificate), plus exit codes and bad input.
//!
//! Inputs are small (uniform metrics, the piecewise-linear Labelle/Shewchuk example with
//! a few thousand candidates) so that the debug binary runs each case in seconds.

use orphanfree::certify::{certify, CertifyOptions, Verdict};
use orphanfree::io::{parse_input, parse_parts, Input};
use orphanfree::net::{check_packing, Packing};
use orphanfree::Diagram;
use serde_json::Value;
use std::cmp::Ordering;
use std::path::Path;

mod common;
use common::{assert_rejected, run, s, temp_dir, temp_file, Run};

const UNIFORM_LS: &str =
    r#"{"distance": "ls", "domain": [[0, 0], [1, 1]], "metric": {"type": "uniform", "tensor": [1, 0, 1]}}"#;
const ANISOTROPIC_DW: &str =
    r#"{"distance": "dw", "domain": [[0, 0], [2, 1]], "metric": {"type": "uniform", "tensor": [4, 1, 1]}}"#;
const PL_LS: &str = "examples/pl_metric_ls.json";

/// Runs `net` on `input` with `extra`, expecting success with OUT.json on stdout and
/// nothing on stderr; returns the text and the parsed result.
fn net(input: &Path, extra: &[&str]) -> (String, Input) {
    let mut args = vec!["net", s(input)];
    args.extend_from_slice(extra);
    let r = run(&args);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    assert!(r.stderr.is_empty(), "quiet without --until-certified: {}", r.stderr);
    let parsed = parse_input(&r.stdout).unwrap_or_else(|e| panic!("OUT.json re-reads: {e}\n{}", r.stdout));
    (r.stdout, parsed)
}

/// The `net` object of a result.
fn info(out: &Input) -> orphanfree::io::NetInfo {
    out.net.expect("OUT.json has a net object")
}

/// Parses stdout as exactly one line of JSON and checks its keys, in order.
fn json(r: &Run, keys: &[&str]) -> Value {
    assert_eq!(r.stdout.lines().count(), 1, "one line of JSON: {}", r.stdout);
    let v: Value = serde_json::from_str(&r.stdout).unwrap_or_else(|e| panic!("{e}: {}", r.stdout));
    let found: Vec<&str> = v.as_object().expect("an object").keys().map(String::as_str).collect();
    let mut sorted = keys.to_vec();
    sorted.sort_unstable();
    assert_eq!(found, sorted, "exactly these keys: {}", r.stdout);
    // `Value` sorts keys, so the declared order is checked on the text
    let positions: Vec<usize> = keys
        .iter()
        .map(|k| r.stdout.find(&format!("\"{k}\":")).unwrap())
        .collect();
    assert!(
        positions.windows(2).all(|w| w[0] < w[1]),
        "key order {keys:?}: {}",
        r.stdout
    );
    v
}

fn check_net(input: &Path, eps: f64, extra: &[&str]) -> (Run, Value) {
    let eps = format!("{eps:?}");
    let mut args = vec!["check-net", s(input), "--eps", &eps, "--json"];
    args.extend_from_slice(extra);
    let r = run(&args);
    let v = json(&r, &["is_net", "cover", "packing"]);
    let cover: Vec<&str> = v["cover"].as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(cover, ["bound", "counterexample", "holds"]);
    assert!(r.stdout.contains(r#""cover":{"holds":"#) && r.stdout.contains(r#","packing":{"holds":"#));
    let packing: Vec<&str> = v["packing"].as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(packing, ["holds", "pair"]);
    let is_net = v["is_net"].as_bool().unwrap();
    assert_eq!(
        is_net,
        v["cover"]["holds"].as_bool().unwrap() && v["packing"]["holds"].as_bool().unwrap()
    );
    assert_eq!(r.code, if is_net { 0 } else { 1 }, "{}", r.stderr);
    (r, v)
}

const THEOREM_KEYS: [&str; 7] = [
    "eps",
    "is_net",
    "sigma_lower",
    "sigma_upper",
    "product",
    "threshold",
    "theorem_applies",
];

fn theorem(input: &Path) -> Value {
    let r = run(&["theorem", s(input), "--json"]);
    let v = json(&r, &THEOREM_KEYS);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert_eq!(r.code, if v["theorem_applies"].as_bool().unwrap() { 0 } else { 1 });
    v
}

fn certificate(diagram: &Diagram) -> orphanfree::certify::Certificate {
    // the CLI refines final cells up to six more times for the cover bound
    certify(diagram, &CertifyOptions::default().cover_depth(6))
}

#[test]
fn net_count_gives_that_many_sites_with_the_packing_verified_by_the_library() {
    for (text, n) in [(UNIFORM_LS, 12), (ANISOTROPIC_DW, 20)] {
        let input = temp_file("metric.json", text);
        let (_, out) = net(&input, &["--count", &n.to_string(), "--candidates", "600", "--bound"]);
        let sites = out.diagram.sites();
        let net = info(&out);
        // more than n only past exact ties of the farthest distance (NetBuilder's docs)
        assert!(sites.len() >= n, "{} < {n}", sites.len());
        assert_eq!(net.count, sites.len());
        assert_eq!(check_packing(&out.diagram, net.eps).unwrap(), Packing::Holds);
        // eps_bound is the certificate's rigorous whole-domain bound for these sites
        let bound = net.eps_bound.expect("--bound writes eps_bound");
        assert_eq!(bound, certificate(&out.diagram).stats.eps_upper);
        // the whole domain holds the candidates: its bound cannot be below their radius
        // (up to the enclosures' last-bit rounding)
        assert!(bound >= net.eps * (1.0 - 1e-12), "{net:?}");
    }
}

#[test]
fn without_bound_the_net_is_written_without_a_certificate() {
    let input = temp_file("metric.json", ANISOTROPIC_DW);
    let (text, out) = net(&input, &["--count", "9", "--candidates", "400"]);
    let net = info(&out);
    assert_eq!(net.eps_bound, None, "no certificate without --bound");
    assert!(!text.contains("eps_bound"), "{text}");
    // the same sites and eps as with --bound: the certificate only adds its bound
    let (_, bounded) = net_with_bound(&input);
    assert_eq!(bounded.diagram.sites(), out.diagram.sites());
    assert_eq!(info(&bounded).eps, net.eps);
    assert!(info(&bounded).eps_bound.is_some());
}

fn net_with_bound(input: &Path) -> (String, Input) {
    net(input, &["--count", "9", "--candidates", "400", "--bound"])
}

#[test]
fn out_json_keeps_the_input_reads_back_exactly_and_every_command_accepts_it() {
    let input = temp_file("metric.json", ANISOTROPIC_DW);
    let out_path = temp_dir().join("out.json");
    let r = run(&[
        "net",
        s(&input),
        "--count",
        "9",
        "--candidates",
        "400",
        "--bound",
        "-o",
        s(&out_path),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.is_empty() && r.stderr.is_empty(), "-o writes only the file");
    let text = std::fs::read_to_string(&out_path).unwrap();
    // the same result as on stdout, bit for bit
    let (stdout_text, _) = net(&input, &["--count", "9", "--candidates", "400", "--bound"]);
    assert_eq!(text, stdout_text);
    let keys: Vec<usize> = ["\"distance\"", "\"domain\"", "\"sites\"", "\"metric\"", "\"net\""]
        .iter()
        .map(|k| text.find(k).unwrap_or_else(|| panic!("{k} in {text}")))
        .collect();
    assert!(keys.windows(2).all(|w| w[0] < w[1]), "key order: {text}");
    let parts = parse_parts(&text).unwrap();
    let given = parse_parts(ANISOTROPIC_DW).unwrap();
    assert_eq!(parts.distance, given.distance);
    assert_eq!(parts.domain, given.domain);
    assert_eq!(format!("{:?}", parts.metric), format!("{:?}", given.metric));
    let net = parts.net.unwrap();
    assert_eq!(net.count, parts.sites.as_ref().unwrap().len());
    // certify reads it, and its bound is eps_bound, bit for bit
    let r = run(&["certify", s(&out_path), "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["verdict"], "certified");
    assert_eq!(Some(v["stats"]["eps_upper"].as_f64().unwrap()), net.eps_bound);
    assert_eq!(v["stats"]["sites"].as_u64().unwrap() as usize, net.count);
    // the other commands accept the net object too
    assert_eq!(run(&["walk", s(&out_path), "--grid", "8"]).code, 0);
    assert_ne!(run(&["theorem", s(&out_path)]).code, 2);
    assert_ne!(run(&["check-net", s(&out_path), "--eps", "0.5"]).code, 2);
    // and a net can be grown from a net: its sites are the seeds
    let (_, grown) = net_from(&out_path, 15);
    assert_eq!(&grown.diagram.sites()[..9], &parts.sites.unwrap()[..]);
}

fn net_from(input: &Path, n: usize) -> (String, Input) {
    net(input, &["--count", &n.to_string(), "--candidates", "400"])
}

#[test]
fn input_sites_seed_the_net_and_growing_repeats_the_greedy_order() {
    let seeded = temp_file(
        "seeded.json",
        &UNIFORM_LS.replace(r#""metric""#, r#""sites": [[0.1, 0.9], [0.8, 0.25]], "metric""#),
    );
    let (_, out) = net(&seeded, &["--count", "7", "--candidates", "300"]);
    assert_eq!(&out.diagram.sites()[..2], &[[0.1, 0.9], [0.8, 0.25]]);
    assert!(out.diagram.sites().len() >= 7);
    // the greedy order over fixed candidates is deterministic, so a smaller net is a
    // prefix of a larger one, and growing a net from its own sites gives the larger net:
    // what `--until-certified` relies on
    let pl = Path::new(PL_LS);
    let (_, small) = net(pl, &["--count", "10", "--candidates", "2000"]);
    let (_, large) = net(pl, &["--count", "25", "--candidates", "2000"]);
    assert_eq!(&large.diagram.sites()[..10], small.diagram.sites());
    let (small_text, _) = net(pl, &["--count", "10", "--candidates", "2000"]);
    let (_, regrown) = net(
        &temp_file("small.json", &small_text),
        &["--count", "25", "--candidates", "2000"],
    );
    assert_eq!(regrown.diagram.sites(), large.diagram.sites());
    assert_eq!(info(&regrown).eps, info(&large).eps);
}

#[test]
fn net_eps_reaches_that_cover_radius_over_the_candidates() {
    let input = temp_file("metric.json", ANISOTROPIC_DW);
    for e in [0.5, 0.3] {
        let (_, out) = net(&input, &["--eps", &e.to_string(), "--candidates", "800"]);
        let net = info(&out);
        assert!(net.eps <= e, "{} > {e}", net.eps);
        assert_eq!(check_packing(&out.diagram, net.eps).unwrap(), Packing::Holds);
    }
}

#[test]
fn until_certified_finds_a_bracketed_smallest_count() {
    // a uniform metric is certified at the start: 16 sites, one run
    let input = temp_file("metric.json", UNIFORM_LS);
    let r = run(&["net", s(&input), "--until-certified", "--candidates", "500"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.starts_with("net: certified at 16 sites"), "{}", r.stderr);
    assert!(r.stderr.contains("after 1 certify run;"), "{}", r.stderr);
    assert_eq!(parse_input(&r.stdout).unwrap().diagram.sites().len(), 16);
    // the anisotropic piecewise-linear example needs more; the result is certified and
    // the count below it (in the same greedy sequence) is not
    let out_path = temp_dir().join("certified.json");
    let until_certified = ["net", PL_LS, "--until-certified", "--candidates", "4096"];
    let r = run(&[&until_certified[..], &["-o", s(&out_path)]].concat());
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.is_empty());
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains("not a proven minimum"), "{}", r.stderr);
    let out = parse_input(&std::fs::read_to_string(&out_path).unwrap()).unwrap();
    let n = out.diagram.sites().len();
    assert!(n > 16, "{n}");
    assert!(
        r.stderr.starts_with(&format!("net: certified at {n} sites (")),
        "{}",
        r.stderr
    );
    let c = certificate(&out.diagram);
    assert_eq!(c.verdict, Verdict::Certified);
    assert_eq!(
        info(&out).eps_bound,
        Some(c.stats.eps_upper),
        "--until-certified always writes the bound"
    );
    let (_, below) = net(
        Path::new(PL_LS),
        &["--count", &(n - 1).to_string(), "--candidates", "4096"],
    );
    assert_eq!(below.diagram.sites().len(), n - 1);
    assert_ne!(certificate(&below.diagram).verdict, Verdict::Certified);
    // a cap below that count: exit 1, nothing written, one line saying so
    let r = run(&[&until_certified[..], &["--max-count", "17"]].concat());
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(
        r.stderr.starts_with("net: no certified net up to --max-count 17 sites"),
        "{}",
        r.stderr
    );
}

#[test]
fn check_net_proves_the_cover_at_a_greedy_nets_own_bound() {
    let input = temp_file("metric.json", UNIFORM_LS);
    // five sites (a central one and the four corners): the fifth insertion drops the
    // cover radius from about 0.70 to about 0.49, so the packing still holds at the
    // certificate's bound and the sites are a net at eps_bound
    let (text, out) = net(&input, &["--count", "5", "--candidates", "2000", "--bound"]);
    let five = temp_file("five.json", &text);
    let bound = info(&out).eps_bound.expect("--bound");
    let (_, v) = check_net(&five, bound, &[]);
    assert_eq!(v["is_net"], true, "{v}");
    assert_eq!(v["cover"]["bound"].as_f64().unwrap(), bound);
    assert!(v["cover"]["counterexample"].is_null() && v["packing"]["pair"].is_null());
    // in general the cover half always holds at a net's own bound (the same certificate);
    // the packing at that larger radius is what the library decides
    let (text, out) = net(&input, &["--count", "30", "--candidates", "2000", "--bound"]);
    let thirty = temp_file("thirty.json", &text);
    let bound = info(&out).eps_bound.expect("--bound");
    let (_, v) = check_net(&thirty, bound, &[]);
    assert_eq!(v["cover"]["holds"], true);
    let packing = check_packing(&out.diagram, bound).unwrap();
    assert_eq!(v["packing"]["holds"].as_bool().unwrap(), packing.holds());
    if let Packing::Violated { i, j } = packing {
        assert_eq!(v["packing"]["pair"], serde_json::json!([i, j]));
    }
}

#[test]
fn check_net_rejects_near_coincident_sites_and_finds_exact_counterexamples() {
    let close = temp_file(
        "close.json",
        &UNIFORM_LS.replace(
            r#""metric""#,
            r#""sites": [[0.5, 0.5], [0.500000001, 0.5], [0.1, 0.1], [0.9, 0.9]], "metric""#,
        ),
    );
    let (_, v) = check_net(&close, 0.1, &["--grid", "16"]);
    assert_eq!(v["is_net"], false);
    assert_eq!(v["packing"]["holds"], false);
    assert_eq!(v["packing"]["pair"], serde_json::json!([0, 1]));
    // four sites cannot cover the unit square at 0.1: a point farther than 0.1 from
    // every site, which the library confirms exactly
    assert_eq!(v["cover"]["holds"], false);
    let p = v["cover"]["counterexample"].as_array().expect("a counterexample");
    let p = [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()];
    let diagram = parse_input(&std::fs::read_to_string(&close).unwrap()).unwrap().diagram;
    for site in 0..diagram.sites().len() {
        assert_eq!(diagram.compare_radius(site, p, 0.1).unwrap(), Ordering::Greater);
    }
    // the human summary says the same
    let r = run(&["check-net", s(&close), "--eps", "0.1", "--grid", "16"]);
    assert_eq!(r.code, 1);
    assert!(
        r.stdout.starts_with("asymmetric eps-net at eps = 0.1: no\n"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("cover: fails: the point ("), "{}", r.stdout);
    assert!(r.stdout.contains("packing: fails: sites 0 and 1 have"), "{}", r.stdout);
}

#[test]
fn check_net_says_when_the_cover_is_neither_proven_nor_refuted() {
    // one site at the centre: the cover radius is sqrt(1/2), attained at the corners;
    // the f64 nearest sqrt(1/2) lies above it but below the certificate's bound
    let one = temp_file(
        "one.json",
        &UNIFORM_LS.replace(r#""metric""#, r#""sites": [[0.5, 0.5]], "metric""#),
    );
    let eps = 0.5f64.sqrt();
    let (r, v) = check_net(&one, eps, &["--grid", "16"]);
    assert_eq!(v["cover"]["holds"], false);
    assert!(v["cover"]["counterexample"].is_null());
    assert!(v["cover"]["bound"].as_f64().unwrap() > eps);
    assert_eq!(v["packing"]["holds"], true);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains("neither proven nor refuted"), "{}", r.stderr);
    // at the bound itself it is proven
    let (_, v) = check_net(&one, v["cover"]["bound"].as_f64().unwrap(), &[]);
    assert_eq!(v["is_net"], true);
}

#[test]
fn theorem_json_and_an_applying_theorem_agrees_with_the_certificate() {
    // uniform metric (sigma = 0) and a net at its own bound: Theorem 2 applies
    let input = temp_file("metric.json", UNIFORM_LS);
    let (text, out) = net(&input, &["--count", "5", "--candidates", "2000", "--bound"]);
    let five = temp_file("five.json", &text);
    let v = theorem(&five);
    assert_eq!(v["theorem_applies"], true, "{v}");
    assert_eq!(v["eps"].as_f64(), info(&out).eps_bound);
    assert_eq!(v["sigma_lower"].as_f64(), Some(0.0));
    assert_eq!(v["sigma_upper"].as_f64(), Some(0.0));
    assert_eq!(v["product"].as_f64(), Some(0.0));
    assert_eq!(v["threshold"].as_f64().unwrap(), orphanfree::net::ls_threshold());
    let c = certificate(&out.diagram);
    assert!(c.witnesses.is_empty() && c.orphans.is_empty(), "the theorem is a proof");
    // the piecewise-linear example: a rigorous sigma, a finite product, and the theorem
    // does not apply to a small net
    let (text, _) = net(Path::new(PL_LS), &["--count", "24", "--candidates", "2000"]);
    let pl = temp_file("pl.json", &text);
    let v = theorem(&pl);
    assert_eq!(v["theorem_applies"], false);
    let (lower, upper) = (v["sigma_lower"].as_f64().unwrap(), v["sigma_upper"].as_f64().unwrap());
    assert!(0.0 < lower && lower <= upper, "{v}");
    assert!(v["product"].as_f64().unwrap() >= v["eps"].as_f64().unwrap() * upper * (1.0 - 1e-15));
    // a piecewise-constant jump: sigma is infinite, written as null (valid JSON)
    let v = theorem(Path::new("examples/pc_jump_dw.json"));
    assert_eq!(v["theorem_applies"], false);
    assert!(
        v["sigma_lower"].is_null() && v["sigma_upper"].is_null() && v["product"].is_null(),
        "{v}"
    );
    assert_eq!(v["threshold"].as_f64().unwrap(), orphanfree::net::dw_threshold());
    // the summaries name the theorem and say why
    let r = run(&["theorem", s(&five)]);
    assert_eq!(r.code, 0);
    assert!(r.stdout.starts_with("Theorem 2 (Labelle/Shewchuk)"), "{}", r.stdout);
    assert!(r.stdout.contains("applies: yes"), "{}", r.stdout);
    let r = run(&["theorem", "examples/pc_jump_dw.json"]);
    assert_eq!(r.code, 1);
    assert!(r.stdout.starts_with("Theorem 1 (Du/Wang)"), "{}", r.stdout);
    assert!(
        r.stdout.contains("applies: no: ") && r.stdout.contains("sigma is infinite"),
        "{}",
        r.stdout
    );
}

#[test]
fn bad_input_exits_two_with_one_line_naming_the_item() {
    let per_site = temp_file(
        "per_site.json",
        r#"{"distance": "ls", "domain": [[0, 0], [1, 1]], "sites": [[0.2, 0.5], [0.7, 0.5]],
            "metric": {"type": "per_site", "tensors": [[1, 0, 1], [2, 0, 1]]}}"#,
    );
    assert_rejected(
        &["net", s(&per_site), "--count", "5"],
        &["per_site.json", "per_site metric"],
    );
    let outside = temp_file(
        "outside.json",
        &UNIFORM_LS.replace(r#""metric""#, r#""sites": [[0.2, 0.5], [1.7, 0.5]], "metric""#),
    );
    assert_rejected(
        &["net", s(&outside), "--count", "5"],
        &["outside.json", "site 1", "outside the domain"],
    );
    let duplicate = temp_file(
        "duplicate.json",
        &UNIFORM_LS.replace(r#""metric""#, r#""sites": [[0.2, 0.5], [0.2, 0.5]], "metric""#),
    );
    assert_rejected(
        &["net", s(&duplicate), "--until-certified"],
        &["site 1", "coincides with site 0"],
    );
    let uniform = temp_file("uniform.json", UNIFORM_LS);
    assert_rejected(&["net", s(&uniform), "--eps", "NaN"], &["--eps"]);
    assert_rejected(&["net", s(&uniform), "--eps", "-1"], &["--eps"]);
    assert_rejected(&["check-net", s(&uniform), "--eps", "0.1"], &["uniform.json", "sites"]);
    assert_rejected(&["check-net", "examples/uniform.json", "--eps", "inf"], &["--eps"]);
    assert_rejected(&["theorem", s(&uniform)], &["uniform.json", "sites"]);
    let malformed = temp_file(
        "malformed.json",
        "{\"distance\": \"ls\",\n \"domain\": [[0, 0] [1, 1]]}",
    );
    for command in ["net", "check-net", "theorem"] {
        let mut args = vec![command, s(&malformed)];
        match command {
            "net" => args.extend(["--count", "3"]),
            "check-net" => args.extend(["--eps", "0.1"]),
            _ => {}
        }
        assert_rejected(&args, &["malformed.json", "invalid JSON", "line 2 column"]);
    }
    assert_rejected(
        &["net", "no/such/file.json", "--count", "3"],
        &["no/such/file.json", "cannot read"],
    );
    assert_rejected(
        &["net", s(&uniform), "--count", "3", "-o", "no/such/dir/out.json"],
        &["no/such/dir/out.json", "cannot write"],
    );
}

#[test]
fn usage_errors_exit_two_and_help_exits_zero() {
    for command in ["net", "check-net", "theorem"] {
        let r = run(&[command, "--help"]);
        assert_eq!(r.code, 0);
        assert!(r.stdout.contains("Usage: orphanfree "), "{}", r.stdout);
    }
    let uniform = "examples/uniform.json";
    for args in [
        vec!["net", uniform],
        vec!["net", uniform, "--count", "3", "--eps", "0.1"],
        // --max-count is the site limit of every stop rule: a count above it is refused
        vec!["net", uniform, "--count", "10", "--max-count", "9"],
        vec!["net", uniform, "--count", "0"],
        vec!["check-net", uniform],
        vec!["theorem"],
    ] {
        let r = run(&args);
        assert_eq!(r.code, 2, "{args:?}");
        assert!(r.stdout.is_empty());
        assert!(r.stderr.starts_with("error:"), "{}", r.stderr);
    }
}

/// `net --boundary` on both shipped piecewise-linear examples and a uniform metric, at
/// 200 and 2000 sites, then `certify` of the result: certified except the two 200-site
/// nets of the piecewise-linear metric, whose boundary cells are long and thin (the
/// interior is sparse there: about 40 of the 200 sites) and bend with the metric, so
/// `certify` proves two neighbouring side sites' regions not star-shaped.
#[test]
fn boundary_nets_are_certified_from_2000_sites_and_say_how_many_sites_are_on_the_boundary() {
    let uniform_ls = temp_file("uniform_ls.json", &ANISOTROPIC_DW.replace(r#""dw""#, r#""ls""#));
    let uniform_dw = temp_file("uniform_dw.json", ANISOTROPIC_DW);
    let pl_dw = Path::new("examples/pl_metric_dw.json");
    for (input, pl) in [
        (uniform_ls.as_path(), false),
        (uniform_dw.as_path(), false),
        (Path::new(PL_LS), true),
        (pl_dw, true),
    ] {
        for n in [200, 2000] {
            let (text, written) = net(input, &["--count", &n.to_string(), "--boundary"]);
            let out = temp_file("boundary_net.json", &text);
            let info = info(&written);
            let boundary = info.boundary.expect("--boundary writes the boundary object");
            assert_eq!(boundary.side_ratio, 0.5);
            let sites = written.diagram.sites();
            assert!(boundary.sites >= 4 && boundary.sites < info.count && info.count >= n);
            let (lo, hi) = (written.diagram.domain().min(), written.diagram.domain().max());
            assert_eq!(&sites[..4], &[lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]]);
            let on_boundary = |p: &[f64; 2]| p[0] == lo[0] || p[0] == hi[0] || p[1] == lo[1] || p[1] == hi[1];
            assert!(sites[..boundary.sites].iter().all(on_boundary), "{input:?}");
            let r = run(&["certify", s(&out)]);
            let expected = if pl && n == 200 { "not_star_shaped" } else { "certified" };
            assert!(
                r.stdout.starts_with(&format!("verdict: {expected} ")),
                "{input:?} {n}: {}",
                r.stdout
            );
            if expected == "not_star_shaped" {
                // every witness is a side site against its neighbour on the side
                let witnesses: Vec<(usize, usize)> = r
                    .stdout
                    .lines()
                    .filter_map(|l| {
                        let words: Vec<&str> = l.split_whitespace().collect();
                        let at = |key: &str| {
                            words
                                .iter()
                                .position(|w| *w == key)
                                .map(|k| words[k + 1].parse().unwrap())
                        };
                        Some((at("site")?, at("competitor")?))
                    })
                    .collect();
                assert!(!witnesses.is_empty(), "{}", r.stdout);
                for (v, w) in witnesses {
                    assert!(
                        v < boundary.sites && w < boundary.sites && v.abs_diff(w) == 1,
                        "{v} {w}"
                    );
                }
            }
        }
    }
}

#[test]
fn boundary_options_are_checked_and_medit_marks_the_boundary_sites() {
    let uniform = temp_file("uniform.json", UNIFORM_LS);
    assert_rejected(
        &["net", s(&uniform), "--count", "50", "--boundary", "--side-ratio", "0"],
        &["--side-ratio", "finite ratio > 0"],
    );
    assert_rejected(
        &["net", s(&uniform), "--count", "50", "--boundary", "--side-ratio", "NaN"],
        &["--side-ratio"],
    );
    // --side-ratio needs --boundary: a usage error
    let r = run(&["net", s(&uniform), "--count", "50", "--side-ratio", "0.5"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("--boundary"), "{}", r.stderr);
    let seeded = temp_file(
        "seeded.json",
        &UNIFORM_LS.replace(r#""metric""#, r#""sites": [[0.5, 0.5], [0, 1]], "metric""#),
    );
    assert_rejected(
        &["net", s(&seeded), "--count", "50", "--boundary"],
        &["seeded.json", "seed 1", "boundary site 3"],
    );
    // a seed 1e-9 from a corner: a pair no insertion can fix, written, exit 1
    let close = temp_file(
        "close.json",
        &UNIFORM_LS.replace(r#""metric""#, r#""sites": [[1e-9, 0]], "metric""#),
    );
    let r = run(&["net", s(&close), "--count", "50", "--boundary"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let written = parse_input(&r.stdout).unwrap();
    let k = info(&written).boundary.unwrap().sites;
    assert_eq!(written.diagram.sites()[k], [1e-9, 0.0]);
    assert!(
        r.stderr
            .contains(&format!("sites 0 and {k} (boundary site and seed) are within eps")),
        "{}",
        r.stderr
    );
    let dir = temp_dir();
    let base = dir.join("net");
    let (text, out) = net(
        &uniform,
        &[
            "--count",
            "60",
            "--boundary",
            "--side-ratio",
            "0.75",
            "--medit",
            s(&base),
        ],
    );
    let boundary = info(&out).boundary.unwrap();
    assert_eq!(boundary.side_ratio, 0.75);
    assert!(
        text.contains(&format!(
            r#""boundary": {{"sites": {}, "side_ratio": 0.75}}"#,
            boundary.sites
        )),
        "{text}"
    );
    let mesh = std::fs::read_to_string(dir.join("net.mesh")).unwrap();
    let lines: Vec<&str> = mesh.lines().collect();
    let at = lines.iter().position(|l| l.trim() == "Vertices").unwrap();
    let refs: Vec<&str> = lines[at + 2..at + 2 + out.diagram.sites().len()]
        .iter()
        .map(|l| l.split_whitespace().last().unwrap())
        .collect();
    assert!(refs[..boundary.sites].iter().all(|r| *r == "1"), "{refs:?}");
    assert!(refs[boundary.sites..].iter().all(|r| *r == "0"), "{refs:?}");
}
