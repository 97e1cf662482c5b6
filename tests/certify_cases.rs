//! Regression tests for inputs a new user tried: a false `certified` at the top of the
//! `f64` range, an orphan-free net left undecided, slow answers on diagrams that are not
//! star-shaped, and scale-dependent results. Each verdict is checked against exact
//! evidence (witnesses and orphan points re-verified, certified diagrams walked densely).

use orphanfree::certify::{certify, Certificate, CertifyOptions, Exhausted, Verdict};
use orphanfree::{jittered_grid, verify_witness, walk, Diagram, Distance, Domain, MetricField, Tensor, Witness};
use std::path::Path;
use std::time::Duration;

mod common;
use common::build::{between, grid_mesh, rotated, unit_diagram};

#[path = "../benches/data/fields.rs"]
mod fields;

fn load(name: &str) -> Diagram {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    orphanfree::io::read_input(&path).expect("a valid test input").diagram
}

fn run(d: &Diagram) -> Certificate {
    certify(d, &CertifyOptions::default())
}

/// Every witness and orphan point of a certificate verifies exactly on the diagram, and
/// the verdict agrees with them.
fn assert_evidence_verifies(d: &Diagram, c: &Certificate) {
    for w in &c.witnesses {
        assert!(verify_witness(d, w).is_ok(), "{w:?}");
    }
    for o in &c.orphans {
        assert!(d.nearest_sites(o.point).unwrap().contains(&o.site), "{o:?}");
    }
    match c.verdict {
        Verdict::Certified => assert!(c.witnesses.is_empty() && c.undecided.is_empty()),
        Verdict::Orphans => assert!(!c.orphans.is_empty()),
        Verdict::NotStarShaped => assert!(!c.witnesses.is_empty() && c.orphans.is_empty()),
        Verdict::Undecided => assert!(c.witnesses.is_empty()),
    }
}

/// A dense exact walk finds no violation (what a certified verdict implies).
fn assert_dense_walk_clean(d: &Diagram, n: usize) {
    let report = walk(d, &jittered_grid(d.domain(), n, 5), |_| {}).unwrap();
    assert!(report.no_violation(), "{:?}", report.violations.first());
}

/// The same diagram with every tensor multiplied by `2^k` (identical regions).
fn with_tensors_scaled(d: &Diagram, k: i32) -> Diagram {
    let s = |t: &Tensor| {
        let [a, b, c] = t.entries().map(|x| x * 2f64.powi(k));
        Tensor::new(a, b, c).unwrap()
    };
    let metric = match d.metric() {
        MetricField::Uniform(t) => MetricField::Uniform(s(t)),
        MetricField::PerSite(ts) => MetricField::PerSite(ts.iter().map(s).collect()),
        MetricField::PiecewiseLinear(f) => MetricField::PiecewiseLinear(
            orphanfree::PiecewiseLinear::new(f.mesh().clone(), f.tensors().iter().map(s).collect()).unwrap(),
        ),
        MetricField::PiecewiseConstant(f) => MetricField::PiecewiseConstant(
            orphanfree::PiecewiseConstant::new(f.mesh().clone(), f.tensors().iter().map(s).collect()).unwrap(),
        ),
    };
    Diagram::new(d.distance(), *d.domain(), d.sites().to_vec(), metric).unwrap()
}

#[test]
fn tensors_near_the_top_of_the_f64_range_are_not_falsely_certified() {
    // once `certified` because an overflowing interval end lost its enclosure
    let d = load("overflow_dw_pl.json");
    let known = Witness {
        site: 1,
        point: [0.894775390625, -0.61328125],
        t: 0.9869675252489416,
        t_exact: None,
        competitor: 0,
        per_triangle: Vec::new(),
    };
    assert!(verify_witness(&d, &known).is_ok());
    let c = run(&d);
    assert!(
        matches!(c.verdict, Verdict::NotStarShaped | Verdict::Orphans),
        "{:?}",
        c.verdict
    );
    assert_evidence_verifies(&d, &c);
    // the same regions with tensors divided by 2^1022: the same verdict
    let small = with_tensors_scaled(&d, -1022);
    assert!(verify_witness(&small, &known).is_ok());
    assert_eq!(run(&small).verdict, c.verdict);
}

#[test]
fn an_orphan_free_net_of_a_rotating_metric_is_certified() {
    let d = load("rotating_dw_pl_net160.json");
    let c = run(&d);
    assert_eq!(c.verdict, Verdict::Certified, "{} undecided cells", c.undecided.len());
    assert_dense_walk_clean(&d, 150);
}

#[test]
fn small_random_diagrams_that_are_not_star_shaped_are_refuted() {
    for k in 0..4 {
        let d = load(&format!("random_dw_pl_{k}.json"));
        let c = run(&d);
        assert!(
            matches!(c.verdict, Verdict::NotStarShaped | Verdict::Orphans),
            "case {k}: {:?}",
            c.verdict
        );
        assert_eq!(c.stats.exhausted, None, "case {k}");
        assert_evidence_verifies(&d, &c);
    }
}

#[test]
fn scaling_by_1e_minus_300_keeps_the_verdict() {
    let (a, b) = (
        load("scaled_crossing_ls_1.json"),
        load("scaled_crossing_ls_1e-300.json"),
    );
    let (ca, cb) = (run(&a), run(&b));
    assert_eq!(ca.verdict, Verdict::Orphans);
    assert_eq!(cb.verdict, ca.verdict);
    assert_evidence_verifies(&a, &ca);
    assert_evidence_verifies(&b, &cb);
}

/// The diagram with coordinates multiplied by `2^k` (exact for these inputs).
fn with_coordinates_scaled(d: &Diagram, k: i32) -> Diagram {
    let s = |p: [f64; 2]| p.map(|x| x * 2f64.powi(k / 2) * 2f64.powi(k - k / 2));
    let domain = Domain::new(s(d.domain().min()), s(d.domain().max())).unwrap();
    let sites = d.sites().iter().map(|&p| s(p)).collect();
    Diagram::new(d.distance(), domain, sites, d.metric().clone()).unwrap()
}

#[test]
fn power_of_two_scalings_give_the_same_certificate() {
    // regions are invariant under exact rescaling, and the certificate works on a
    // normalised copy, so everything but the units is identical
    let base = load("scaled_crossing_ls_1.json");
    let c0 = run(&base);
    for k in [-1074 + 60, -1000, -142, -1, 1, 201, 1000, 1020] {
        let d = with_coordinates_scaled(&base, k);
        let c = run(&d);
        assert_eq!(c.verdict, c0.verdict, "2^{k}");
        assert_eq!(c.stats.cells, c0.stats.cells, "2^{k}");
        assert_eq!(c.witnesses.len(), c0.witnesses.len(), "2^{k}");
        for (w, w0) in c.witnesses.iter().zip(&c0.witnesses) {
            assert_eq!((w.site, w.competitor, w.t), (w0.site, w0.competitor, w0.t), "2^{k}");
            let back = w.point.map(|x| x * 2f64.powi(-k / 2) * 2f64.powi(-(k - k / 2)));
            assert_eq!(back, w0.point, "2^{k}");
        }
        assert_evidence_verifies(&d, &c);
    }
    for k in [-1000, -600, 600, 1000] {
        let d = with_tensors_scaled(&base, k);
        let c = run(&d);
        assert_eq!(
            (c.verdict, c.stats.cells),
            (c0.verdict, c0.stats.cells),
            "tensors 2^{k}"
        );
        assert_evidence_verifies(&d, &c);
    }
}

#[test]
fn a_tiny_domain_and_huge_coordinates_get_verdicts() {
    let d = load("tiny_domain_dw_pc.json");
    let c = run(&d);
    assert_ne!(c.verdict, Verdict::Undecided);
    assert_evidence_verifies(&d, &c);
    let d = load("huge_coords_dw_uniform.json");
    let c = run(&d);
    // one uniform tensor: an affine image of an ordinary Voronoi diagram
    assert_eq!(c.verdict, Verdict::Certified);
}

#[test]
fn the_budget_stops_a_run_with_what_is_proven() {
    let d = load("random_dw_pl_1.json");
    // far fewer cells than the first pass needs
    let c = certify(&d, &CertifyOptions::default().max_cells(60));
    assert_eq!(c.stats.exhausted, Some(Exhausted::Cells));
    assert!(c.stats.cells <= 60);
    assert!(c.orphans.is_empty(), "a cut-short run proves no orphan");
    assert!(
        c.stats.eps_upper.is_infinite(),
        "unexamined cells bound nothing: {:?}",
        c.stats
    );
    assert_evidence_verifies(&d, &c);
    let net = load("rotating_dw_pl_net160.json");
    let c = certify(&net, &CertifyOptions::default().time_limit(Duration::ZERO));
    assert_eq!(c.stats.exhausted, Some(Exhausted::Time));
    assert_eq!(c.verdict, Verdict::Undecided);
    assert!(!c.undecided.is_empty());
}

/// Regression: the roots settled by an early witness once depended on where the
/// parallel waves happened to end, so a budget cut gave a different report on two
/// threads than on one (seen on this input at 200 cells). Several thread counts,
/// several cuts, the same report.
#[test]
fn a_negative_run_cut_by_the_budget_is_the_same_on_every_thread_count() {
    let d = load("random_dw_pl_1.json");
    let on = |threads: usize, options: &CertifyOptions| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| certify(&d, options))
    };
    for cells in [60, 100, 150, 200, 300, 400, 1000] {
        let options = CertifyOptions::default().max_cells(cells);
        let one = on(1, &options);
        for threads in [2, 3, 4] {
            assert_eq!(one, on(threads, &options), "max_cells {cells}, {threads} threads");
        }
    }
}

/// Refinement stops where `f64` cannot split a cell, whatever the depth limit: on a
/// domain 4 ulps wide a cell can be split twice, so a depth limit of 2,000 must not
/// produce deeper (degenerate) cells, and the run must end within the default budget.
#[test]
fn refinement_stops_where_f64_cannot_split_a_cell() {
    let ulp4 = |x: f64| (0..4).fold(x, |y, _| y.next_up());
    let domain = Domain::new([1.0, 1.0], [ulp4(1.0), ulp4(1.0)]).unwrap();
    let sites = vec![[1.0, 1.0], [ulp4(1.0), 1.0f64.next_up()]];
    let metric = MetricField::PerSite(vec![
        Tensor::new(1.0, 0.0, 50.0).unwrap(),
        Tensor::new(50.0, 0.0, 1.0).unwrap(),
    ]);
    let d = Diagram::new(Distance::LabelleShewchuk, domain, sites, metric).unwrap();
    let c = certify(&d, &CertifyOptions::default().max_depth(2000));
    assert!(c.stats.deepest <= 2, "deepest level {}", c.stats.deepest);
    assert_eq!(c.stats.exhausted, None);
    assert_eq!(c.stats.max_depth, 2000);
}

/// A small deterministic generator (SplitMix64) for the random diagrams below.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A tensor with eigenvalues in `[1, ratio]` and a random axis.
    fn tensor(&mut self, ratio: f64) -> Tensor {
        let (l1, l2) = (1.0 + (ratio - 1.0) * self.next(), 1.0 + (ratio - 1.0) * self.next());
        rotated(l1, l2, std::f64::consts::PI * self.next())
    }

    fn sites(&mut self, n: usize) -> Vec<[f64; 2]> {
        (0..n).map(|_| [self.next(), self.next()]).collect()
    }
}

#[test]
fn random_du_wang_diagrams_on_coarse_meshes_are_certified_only_when_a_dense_walk_agrees() {
    let mut rng = Rng(2026);
    let mut certified = 0;
    let mut refuted = 0;
    for case in 0..24 {
        let k = 2 + case % 2;
        let mesh = grid_mesh(k);
        // mild fields are mostly orphan-free, strong ones mostly not
        let ratio = if case % 3 == 0 { 30.0 } else { 3.0 };
        let metric = if case % 4 < 2 {
            let ts = (0..mesh.vertices().len()).map(|_| rng.tensor(ratio)).collect();
            MetricField::PiecewiseLinear(orphanfree::PiecewiseLinear::new(mesh, ts).unwrap())
        } else {
            let ts = (0..mesh.num_triangles()).map(|_| rng.tensor(ratio)).collect();
            MetricField::PiecewiseConstant(orphanfree::PiecewiseConstant::new(mesh, ts).unwrap())
        };
        let sites = rng.sites(4 + case % 5);
        let d = unit_diagram(Distance::DuWang, sites, metric);
        let c = certify(&d, &CertifyOptions::default().max_depth(8));
        assert_evidence_verifies(&d, &c);
        match c.verdict {
            Verdict::Certified => {
                certified += 1;
                assert_dense_walk_clean(&d, 120);
            }
            Verdict::Orphans | Verdict::NotStarShaped => refuted += 1,
            Verdict::Undecided => {}
        }
    }
    // the test means something only if both kinds of verdict occurred
    assert!(
        certified >= 3 && refuted >= 3,
        "certified {certified}, refuted {refuted}"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(5), ..Default::default() })]

    /// Scaling coordinates (with the domain) and tensors by powers of two leaves the
    /// regions unchanged, so the certificate must not change either.
    #[test]
    fn power_of_two_scaling_never_changes_the_certificate(
        seed in 0u64..1_000_000,
        coords in -960i32..1000,
        tensors in -1000i32..1000,
    ) {
        let mut rng = Rng(seed);
        let n = 3 + (seed % 3) as usize;
        let metric = MetricField::PerSite((0..n).map(|_| rng.tensor(40.0)).collect());
        let d = unit_diagram(Distance::LabelleShewchuk, rng.sites(n), metric);
        let options = CertifyOptions::default().max_depth(6);
        let c0 = certify(&d, &options);
        let scaled = with_tensors_scaled(&with_coordinates_scaled(&d, coords), tensors);
        let c = certify(&scaled, &options);
        proptest::prop_assert_eq!(c.verdict, c0.verdict);
        proptest::prop_assert_eq!(c.stats.cells, c0.stats.cells);
        proptest::prop_assert_eq!(c.witnesses.len(), c0.witnesses.len());
        proptest::prop_assert_eq!(c.orphans.len(), c0.orphans.len());
        assert_evidence_verifies(&scaled, &c);
    }
}

#[test]
fn at_two_to_the_minus_1000_every_witness_has_an_f64_parameter() {
    // the walk once printed `t_exact` for most violations of the crossing example at this
    // scale although an f64 parameter verified: the estimate of the dip's vertex
    // underflowed, and the f64s next to the exact vertex were never tried. The dips are
    // as wide in `t` as at scale 1, where every witness has an f64 parameter.
    let base = load("scaled_crossing_ls_1.json");
    let tiny = with_coordinates_scaled(&base, -1000);
    let samples = jittered_grid(tiny.domain(), 60, 3);
    let report = walk(&tiny, &samples, |_| {}).unwrap();
    assert!(report.violations.len() > 50, "{}", report.violations.len());
    for v in &report.violations {
        assert_eq!(v.witness.t_exact, None, "{v:?}");
        assert!(verify_witness(&tiny, &v.witness).is_ok());
    }
    let at_one = walk(&base, &jittered_grid(base.domain(), 60, 3), |_| {}).unwrap();
    assert_eq!(at_one.violations.len(), report.violations.len());
}

/// The layer above for fields that vary mildly, where the certificate can certify
/// piecewise-constant fields too: Du/Wang piecewise-linear fields on coarse grid meshes
/// whose vertex tensors lie close to one base tensor of anisotropy up to 50, and
/// piecewise-constant fields that take the base tensor except on the grid cell at the
/// origin, where a nearby tensor makes a jump. Every certified verdict must survive a
/// dense exact walk, and both kinds of field must be certified.
#[test]
fn mildly_varying_du_wang_fields_on_coarse_meshes_are_certified_only_when_a_dense_walk_agrees() {
    let mut rng = Rng(77);
    let (mut linear, mut constant) = (0, 0);
    for case in 0..16 {
        // piecewise-linear on 2 x 2 and 3 x 3 meshes, piecewise-constant on 3 x 3 (the
        // cell at the origin is a ninth of the square)
        let pl = case % 2 == 0;
        let k = if pl { 2 + case / 2 % 2 } else { 3 };
        let mesh = grid_mesh(k);
        let base = rng.tensor(50.0);
        let spread = [0.001, 0.01, 0.05][case % 3];
        let metric = if pl {
            let ts = (0..mesh.vertices().len())
                .map(|_| between(&base, &rng.tensor(50.0), spread))
                .collect();
            MetricField::PiecewiseLinear(orphanfree::PiecewiseLinear::new(mesh, ts).unwrap())
        } else {
            let near = between(&base, &rng.tensor(50.0), spread);
            let at_origin = |c: [[f64; 2]; 3]| (0..2).all(|i| (c[0][i] + c[1][i] + c[2][i]) / 3.0 < 1.0 / k as f64);
            let ts = (0..mesh.num_triangles())
                .map(|t| {
                    if at_origin(mesh.triangle_corners(t)) {
                        near
                    } else {
                        base
                    }
                })
                .collect();
            MetricField::PiecewiseConstant(orphanfree::PiecewiseConstant::new(mesh, ts).unwrap())
        };
        let sites = rng.sites(3 + case % 4);
        let d = unit_diagram(Distance::DuWang, sites, metric);
        let c = certify(&d, &CertifyOptions::default().max_depth(8));
        assert_evidence_verifies(&d, &c);
        if c.verdict == Verdict::Certified {
            *if pl { &mut linear } else { &mut constant } += 1;
            assert_dense_walk_clean(&d, 80);
        }
    }
    assert!(
        linear >= 2 && constant >= 2,
        "certified: {linear} piecewise-linear, {constant} piecewise-constant"
    );
}

/// Regions about `2^-1000` of the domain wide (issue: depth is not a budget): a crossing
/// Labelle/Shewchuk pair with tensors near `1e300`, `10^7` apart, among four sites near
/// `±1e308` with tensors near `1e-300`. The pair's regions reach about `1.4e8` from the
/// origin in a domain `3.4e308` wide. Before root cells were sized to such regions the
/// certificate was `undecided` at every depth the cell budget allowed; now it finds a
/// witness within the default depth, off the domain's split lines too, and at every
/// power-of-two scale of the coordinates.
#[test]
fn regions_2_to_the_minus_1000_of_the_domain_get_a_witness_at_the_default_depth() {
    let d = load("tiny_regions_ls.json");
    let moved = {
        // the pair off the split lines (which all pass through the origin)
        let mut sites = d.sites().to_vec();
        sites[0] = [3.1e21, 7.3e21];
        sites[1] = [3.1e21 + 1e7, 7.3e21];
        Diagram::new(d.distance(), *d.domain(), sites, d.metric().clone()).unwrap()
    };
    for (name, d) in [
        ("as given", d.clone()),
        ("moved", moved),
        ("coordinates 2^-1000", with_coordinates_scaled(&d, -1000)),
    ] {
        let c = run(&d);
        assert!(
            matches!(c.verdict, Verdict::NotStarShaped | Verdict::Orphans),
            "{name}: {:?} {:?}",
            c.verdict,
            c.stats
        );
        assert_eq!(c.stats.exhausted, None, "{name}: within the budget");
        assert!(
            c.witnesses.iter().any(|w| w.site < 2 || w.competitor < 2),
            "{name}: {:?}",
            c.witnesses
        );
        assert_evidence_verifies(&d, &c);
    }
}

/// Two sites `1e-301` apart with crossing anisotropy, among four whose tensors are
/// `1e-100`: the pair's regions reach about `1e-50` while the sites' own separation is
/// `2^-1000`. The root cells are sized to what the pair shares with the sites around
/// it (not to their separation), and the certificate refutes star-shapedness at the
/// default depth.
#[test]
fn a_near_coincident_crossing_pair_far_below_the_domain_scale_is_refuted() {
    let d = load("coincident_crossing_ls.json");
    let c = run(&d);
    assert!(
        matches!(c.verdict, Verdict::NotStarShaped | Verdict::Orphans),
        "{:?}",
        c.stats
    );
    assert_eq!(c.stats.exhausted, None);
    assert_evidence_verifies(&d, &c);
}

/// The vertices of an MMG2D mesh of `benches/data` under the metric it was adapted to.
fn mesher_vertices(name: &str, field: fields::SizeField, distance: Distance) -> Diagram {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("benches/data/{name}_mmg.mesh"));
    let sites = orphanfree::io::medit::read_mesh(path).unwrap().vertices().to_vec();
    Diagram::new(distance, Domain::unit(), sites, fields::background(field)).unwrap()
}

/// The boundary layer turned a quarter (at `x = 0` instead of `y = 0`: sites and tensors
/// transposed) is refuted in as few cells: cells are halved across either axis.
#[test]
fn a_boundary_layer_along_either_axis_is_refuted_in_few_cells_a_site() {
    let d = mesher_vertices("layer", fields::layer, Distance::DuWang);
    let MetricField::PiecewiseLinear(f) = d.metric() else {
        unreachable!("the mesher bench's metrics are piecewise linear")
    };
    let mesh = orphanfree::metric::Mesh::grid([0.0, 0.0], [1.0, 1.0], 64, 64).unwrap();
    let tensors = mesh
        .vertices()
        .iter()
        .map(|p| {
            // the vertex (p_y, p_x) of the same grid, transposed
            let [a, b, c] = fields::layer([p[1], p[0]]).entries();
            Tensor::new(c, b, a).unwrap()
        })
        .collect();
    assert_eq!(f.mesh().vertices().len(), mesh.vertices().len());
    let metric = MetricField::PiecewiseLinear(orphanfree::metric::PiecewiseLinear::new(mesh, tensors).unwrap());
    let sites = d.sites().iter().map(|p| [p[1], p[0]]).collect();
    let turned = Diagram::new(Distance::DuWang, Domain::unit(), sites, metric).unwrap();
    for (name, d) in [("layer", &d), ("turned", &turned)] {
        let c = certify(d, &CertifyOptions::default().cover_depth(0));
        assert!(
            matches!(c.verdict, Verdict::Orphans | Verdict::NotStarShaped),
            "{name}: {:?}",
            c.verdict
        );
        assert_evidence_verifies(d, &c);
        assert!(
            c.stats.cells_per_site < 6.0,
            "{name}: {} cells a site",
            c.stats.cells_per_site
        );
    }
}

/// A mesher's vertices around a shock and in a boundary layer (anisotropy 100) are not
/// star-shaped under Du/Wang. The answer must cost about what a positive one does: once a
/// witness settles the verdict, the rest of the domain is not refined for more suspects,
/// and the orphan search starts from the witnessed sites, tests only their pairs, and stops
/// at the first depth that proves one. This took 60 and 72 cells a site before; a
/// certified net takes 1 to 3.
#[test]
fn a_meshers_shock_and_boundary_layer_are_refuted_in_few_cells_a_site() {
    for (name, field) in [("shock", fields::shock as fields::SizeField), ("layer", fields::layer)] {
        let d = mesher_vertices(name, field, Distance::DuWang);
        let c = certify(&d, &CertifyOptions::default().cover_depth(0));
        assert!(
            matches!(c.verdict, Verdict::Orphans | Verdict::NotStarShaped),
            "{name}: {:?}",
            c.verdict
        );
        assert_evidence_verifies(&d, &c);
        // at f9a2c74 they were 60 and 72 cells a site; the layer's cells are halved
        // across it alone since (13.5 cells a site with quarters)
        let most = if name == "shock" { 15.0 } else { 6.0 };
        assert!(
            c.stats.cells_per_site < most,
            "{name}: {} cells a site",
            c.stats.cells_per_site
        );
        // without the orphan search the answer is the first pass's: the same witnesses,
        // in about as many cells a site as the certified graded set's 2.2
        let quick = certify(&d, &CertifyOptions::default().cover_depth(0).orphan_search(false));
        assert_eq!(quick.verdict, Verdict::NotStarShaped, "{name}");
        assert_eq!(quick.witnesses, c.witnesses, "{name}");
        assert!(
            quick.stats.cells_per_site < 2.5,
            "{name}: {}",
            quick.stats.cells_per_site
        );
        if name == "shock" {
            // the shock's witnessed sites have cut-off pieces, found at the first depth
            assert_eq!(c.verdict, Verdict::Orphans);
            let witnessed: Vec<usize> = c.witnesses.iter().flat_map(|w| [w.site, w.competitor]).collect();
            assert!(c.orphans.iter().all(|o| witnessed.contains(&o.site)), "{:?}", c.orphans);
        }
    }
}
