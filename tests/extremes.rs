//! The resource layer: every subcommand on a table of extreme but valid inputs finishes
//! with a verdict (exit 0, 1 or 3; never 2, which is bad input, and never a crash)
//! within a memory and time bound.
//!
//! The table is one small diagram (five sites in the box `[0, 2]^2`, each metric kind)
//! scaled by powers of two across the `f64` range (the whole range without a mesh;
//! 2^-141 to 2^199 with one, the range where mesh point location is exact for every
//! coordinate of the diagram), plus subnormal coordinates, coordinates near `f64::MAX`,
//! tensors of 1e+-200 and anisotropy 1e12. Scaling by a power of two is exact, so every
//! row is the same diagram up to rounding of the generated samples.
//!
//! Each command gets small options (a 16 x 16 walk grid, certificate depth 4, a net of
//! 8 sites from 1024 candidates), so the bound checked is that of the input's
//! magnitudes, not of the options. Bounds: [`MAX_MIB`] MiB resident and [`MAX_SECONDS`]
//! seconds per run of the debug binary (the release binary is several times faster).

use std::path::PathBuf;

mod common;
use common::{run_bounded, temp_file};

/// Resident memory bound of one run, MiB.
const MAX_MIB: u64 = 256;
/// Time bound of one run (debug build), seconds.
const MAX_SECONDS: f64 = 60.0;

/// The metric kinds of the table.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Labelle/Shewchuk with crossing per-site tensors.
    LsPerSite,
    /// Du/Wang with one anisotropic tensor.
    DwUniform,
    /// Du/Wang, piecewise linear on a 2 x 2 grid mesh.
    DwLinear,
    /// Du/Wang, piecewise constant with jumps from [1, 0, 20] to [20, 0, 1].
    DwConstant,
}

const SITES: [[f64; 2]; 5] = [[0.5, 0.5], [1.5, 0.5], [0.5, 1.5], [1.5, 1.5], [1.0, 1.0]];
const PER_SITE: [[f64; 3]; 5] = [
    [1.0, 0.0, 50.0],
    [50.0, 0.0, 1.0],
    [1.0, 0.5, 2.0],
    [3.0, 1.0, 1.0],
    [1.0, 0.0, 1.0],
];

/// A JSON number (Rust's `{:?}` is shortest round-trip and valid JSON for finite values).
fn n(x: f64) -> String {
    assert!(x.is_finite());
    format!("{x:?}")
}

fn point(p: [f64; 2]) -> String {
    format!("[{}, {}]", n(p[0]), n(p[1]))
}

fn tensor(t: [f64; 3]) -> String {
    format!("[{}, {}, {}]", n(t[0]), n(t[1]), n(t[2]))
}

fn list(items: impl Iterator<Item = String>) -> String {
    format!("[{}]", items.collect::<Vec<_>>().join(", "))
}

/// The table's diagram of `kind`, coordinates multiplied by `scale`, tensors by
/// `tensor_scale`, and the first tensor entry of every tensor by `stretch` (anisotropy).
fn diagram(kind: Kind, scale: f64, tensor_scale: f64, stretch: f64) -> String {
    let at = |p: [f64; 2]| [p[0] * scale, p[1] * scale];
    let t = |q: [f64; 3]| [q[0] * tensor_scale * stretch, q[1] * tensor_scale, q[2] * tensor_scale];
    let sites = list(SITES.iter().map(|&p| point(at(p))));
    let domain = format!("[{}, {}]", point(at([0.0, 0.0])), point(at([2.0, 2.0])));
    let grid: Vec<[f64; 2]> = (0..3).flat_map(|j| (0..3).map(move |i| [i as f64, j as f64])).collect();
    let vertices = list(grid.iter().map(|&p| point(at(p))));
    let id = |i: usize, j: usize| j * 3 + i;
    let mut triangles = Vec::new();
    for j in 0..2 {
        for i in 0..2 {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let triangles = list(triangles.iter().map(|t| format!("[{}, {}, {}]", t[0], t[1], t[2])));
    let (distance, metric) = match kind {
        Kind::LsPerSite => (
            "ls",
            format!(
                r#"{{"type": "per_site", "tensors": {}}}"#,
                list(PER_SITE.iter().map(|&q| tensor(t(q))))
            ),
        ),
        Kind::DwUniform => (
            "dw",
            format!(r#"{{"type": "uniform", "tensor": {}}}"#, tensor(t([4.0, 1.0, 1.0]))),
        ),
        Kind::DwLinear => (
            "dw",
            format!(
                r#"{{"type": "piecewise_linear", "vertices": {vertices}, "triangles": {triangles}, "tensors": {}}}"#,
                list(
                    grid.iter()
                        .map(|p| tensor(t([1.0 + p[0], 0.25 * p[1], 1.0 + 2.0 * p[1]])))
                )
            ),
        ),
        Kind::DwConstant => (
            "dw",
            format!(
                r#"{{"type": "piecewise_constant", "vertices": {vertices}, "triangles": {triangles}, "tensors": {}}}"#,
                list((0..8).map(|k| tensor(t(if k % 2 == 0 { [1.0, 0.0, 20.0] } else { [20.0, 0.0, 1.0] }))))
            ),
        ),
    };
    format!(r#"{{"distance": "{distance}", "domain": {domain}, "sites": {sites}, "metric": {metric}}}"#)
}

/// Runs every subcommand on `json`; each must end with a verdict within the bounds.
/// `eps` is the radius given to `check-net` (any value gives a verdict; one near the
/// diagram's scale exercises both the cover and the packing).
fn every_command_answers(name: &str, json: &str, eps: f64, per_site: bool) {
    let path: PathBuf = temp_file(&format!("{name}.json"), json);
    let input = path.to_str().expect("a UTF-8 path");
    let eps = n(eps);
    let mut commands = vec![
        vec!["walk", input, "--grid", "16", "--json"],
        vec!["certify", input, "--max-depth", "4", "--json"],
        vec![
            "check-net",
            input,
            "--eps",
            &eps,
            "--grid",
            "16",
            "--max-depth",
            "4",
            "--json",
        ],
        vec!["theorem", input, "--max-depth", "4", "--json"],
    ];
    if !per_site {
        // a per-site metric has no tensor for new sites: net rejects it as bad input
        commands.push(vec![
            "net",
            input,
            "--count",
            "8",
            "--candidates",
            "1024",
            "--max-depth",
            "4",
        ]);
    }
    answers(name, &commands, MAX_MIB, MAX_SECONDS);
}

/// Each command ends with a verdict within `max_mib` and `max_seconds`; the cost of
/// each is printed (`--nocapture` shows it).
fn answers(name: &str, commands: &[Vec<&str>], max_mib: u64, max_seconds: f64) {
    for args in commands {
        let r = run_bounded(args, max_mib, max_seconds);
        assert!(
            [0, 1, 3].contains(&r.code),
            "{name}: {args:?} exited {} (stderr: {})",
            r.code,
            r.stderr
        );
        assert!(!r.stderr.contains("error:"), "{name}: {args:?}: {}", r.stderr);
        assert!(!r.stdout.is_empty(), "{name}: {args:?}: a verdict on stdout");
        if args.contains(&"--json") {
            let v: serde_json::Value = serde_json::from_str(&r.stdout)
                .unwrap_or_else(|e| panic!("{name}: {args:?}: stdout is not JSON ({e}): {}", r.stdout));
            assert!(v.is_object(), "{name}: {args:?}");
        }
        eprintln!(
            "{name}: {} exit {}: {} MiB, {:.2} s",
            args[0],
            r.code,
            r.peak_kib / 1024,
            r.seconds
        );
    }
}

/// One row: `kind` at `scale` (coordinates) with plain tensors.
fn scaled(kind: Kind, scale: f64) {
    let name = format!("{kind:?}_{scale:e}");
    let per_site = matches!(kind, Kind::LsPerSite);
    every_command_answers(&name, &diagram(kind, scale, 1.0, 1.0), 0.5 * scale, per_site);
}

/// `2^k`, exactly, also below 2^-1022 (`powi` would form `1 / 2^1065 = 0`): halving
/// or doubling is exact down to 2^-1074.
fn pow2(k: i32) -> f64 {
    let step = if k < 0 { 0.5 } else { 2.0 };
    (0..k.unsigned_abs()).fold(1.0, |x, _| x * step)
}

macro_rules! rows {
    ($($name:ident: $kind:expr, $k:expr;)*) => {$(
        #[test]
        fn $name() {
            scaled($kind, pow2($k));
        }
    )*};
}

rows! {
    ls_per_site_at_2_pow_minus_1000: Kind::LsPerSite, -1000;
    ls_per_site_at_2_pow_minus_142: Kind::LsPerSite, -142;
    ls_per_site_at_1: Kind::LsPerSite, 0;
    ls_per_site_at_2_pow_201: Kind::LsPerSite, 201;
    ls_per_site_at_2_pow_1000: Kind::LsPerSite, 1000;
    dw_uniform_at_2_pow_minus_1000: Kind::DwUniform, -1000;
    dw_uniform_at_2_pow_minus_142: Kind::DwUniform, -142;
    dw_uniform_at_1: Kind::DwUniform, 0;
    dw_uniform_at_2_pow_201: Kind::DwUniform, 201;
    dw_uniform_at_2_pow_1000: Kind::DwUniform, 1000;
    dw_linear_at_2_pow_minus_141: Kind::DwLinear, -141;
    dw_linear_at_1: Kind::DwLinear, 0;
    dw_linear_at_2_pow_199: Kind::DwLinear, 199;
    dw_constant_at_2_pow_minus_141: Kind::DwConstant, -141;
    dw_constant_at_1: Kind::DwConstant, 0;
    dw_constant_at_2_pow_199: Kind::DwConstant, 199;
}

/// Subnormal coordinates (the sites at 2^-1066 to 2^-1064): no mesh allows them.
#[test]
fn subnormal_coordinates() {
    for kind in [Kind::LsPerSite, Kind::DwUniform] {
        let s = pow2(-1065);
        assert!(0.0 < s && s < f64::MIN_POSITIVE);
        let per_site = matches!(kind, Kind::LsPerSite);
        every_command_answers(&format!("subnormal_{kind:?}"), &diagram(kind, s, 1.0, 1.0), s, per_site);
    }
}

/// Coordinates near `f64::MAX`: the domain's width overflows, and so do the distances.
#[test]
fn coordinates_near_f64_max() {
    let huge = [-1.7e308, 1.7e308];
    let sites = "[[-1.7e308, 0], [1.7e308, 0], [0, 1.7e308], [0, -1.7e308], [0, 0], [1e308, 1e308]]";
    let domain = format!("[[{0:?}, {0:?}], [{1:?}, {1:?}]]", huge[0], huge[1]);
    let dw = format!(
        r#"{{"distance": "dw", "domain": {domain}, "sites": {sites}, "metric": {{"type": "uniform", "tensor": [1e300, 1e299, 1e300]}}}}"#
    );
    every_command_answers("huge_dw", &dw, 1e300, false);
    let ls = format!(
        r#"{{"distance": "ls", "domain": {domain}, "sites": {sites}, "metric": {{"type": "per_site", "tensors": [[1, 0, 50], [50, 0, 1], [1, 0.5, 2], [3, 1, 1], [1, 0, 1], [2, 0, 7]]}}}}"#
    );
    every_command_answers("huge_ls", &ls, 1.0, true);
    // the sites at f64::MAX itself
    let max = format!(
        r#"{{"distance": "ls", "domain": [[{m:?}, {m:?}], [{x:?}, {x:?}]], "sites": [[{m:?}, {m:?}], [{x:?}, {x:?}], [0, 0]], "metric": {{"type": "uniform", "tensor": [1, 0, 1]}}}}"#,
        m = -f64::MAX,
        x = f64::MAX
    );
    every_command_answers("f64_max_ls", &max, 1e308, false);
}

/// Tensors of 1e200 and 1e-200 at unit scale.
#[test]
fn tensors_of_1e200_and_1e_minus_200() {
    for t in [1e200, 1e-200] {
        for kind in [Kind::LsPerSite, Kind::DwUniform, Kind::DwLinear] {
            let per_site = matches!(kind, Kind::LsPerSite);
            // D scales with sqrt(t): an eps at the diagram's metric scale
            every_command_answers(
                &format!("tensors_{t:e}_{kind:?}"),
                &diagram(kind, 1.0, t, 1.0),
                0.5 * t.sqrt(),
                per_site,
            );
        }
    }
}

/// Anisotropy 1e12 (the first entry of every tensor stretched).
#[test]
fn anisotropy_1e12() {
    for kind in [Kind::LsPerSite, Kind::DwUniform, Kind::DwLinear, Kind::DwConstant] {
        let per_site = matches!(kind, Kind::LsPerSite);
        every_command_answers(
            &format!("anisotropy_{kind:?}"),
            &diagram(kind, 1.0, 1.0, 1e12),
            1e5,
            per_site,
        );
    }
}

/// The same table with every command at its defaults (a 64 x 64 walk grid, certificate
/// depth 10 with its default cell budget, nets of 100 sites from automatic candidates):
/// slower, so ignored by `cargo test`; run it with `cargo test --release --test extremes
/// -- --ignored`.
#[test]
#[ignore]
fn every_command_at_its_defaults_answers_on_the_whole_table() {
    let mut rows: Vec<(String, String, f64, bool)> = Vec::new();
    for (kind, range) in [
        (Kind::LsPerSite, &[-1000, -142, 0, 201, 1000, -1065][..]),
        (Kind::DwUniform, &[-1000, -142, 0, 201, 1000, -1065][..]),
        (Kind::DwLinear, &[-141, 0, 199][..]),
        (Kind::DwConstant, &[-141, 0, 199][..]),
    ] {
        for &k in range {
            let s = pow2(k);
            let per_site = matches!(kind, Kind::LsPerSite);
            rows.push((
                format!("defaults_{kind:?}_2^{k}"),
                diagram(kind, s, 1.0, 1.0),
                0.5 * s,
                per_site,
            ));
        }
    }
    for (t, stretch) in [(1e200f64, 1.0f64), (1e-200, 1.0), (1.0, 1e12)] {
        for kind in [Kind::LsPerSite, Kind::DwUniform, Kind::DwLinear] {
            let per_site = matches!(kind, Kind::LsPerSite);
            let eps = 0.5 * (t * stretch).sqrt();
            let name = format!("defaults_{kind:?}_t{t:e}_a{stretch:e}");
            rows.push((name, diagram(kind, 1.0, t, stretch), eps, per_site));
        }
    }
    for (name, json, eps, per_site) in rows {
        let path: PathBuf = temp_file(&format!("{name}.json"), &json);
        let input = path.to_str().expect("a UTF-8 path");
        let eps = n(eps);
        let mut commands = vec![
            vec!["walk", input, "--json"],
            vec!["certify", input, "--json"],
            vec!["check-net", input, "--eps", &eps, "--json"],
            vec!["theorem", input, "--json"],
        ];
        if !per_site {
            commands.push(vec!["net", input, "--count", "100"]);
        }
        answers(&name, &commands, 1024, 600.0);
    }
}
