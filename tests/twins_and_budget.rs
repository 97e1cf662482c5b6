//! Near-coincident sites and the deterministic budget.
//!
//! A certified net plus one site an ulp or a few from one of its sites: the pair's
//! bisector passes within ulps of both, and the two distances agree to the last bits
//! everywhere, so enclosures formed as their difference decide nothing and every cell
//! of the pair's region was refined to the depth limit (75 s without an answer on a
//! 70-site net). The certificate must answer quickly, with a witness that the
//! independent checker accepts. And a run cut short by its cell budget must give the
//! same report for every thread count.

mod common;

use common::checker::check_witness;
use orphanfree::certify::{certify, Certificate, CertifyOptions, Exhausted, Verdict};
use orphanfree::net::{NetBuilder, StopAt};
use orphanfree::{walk, Diagram, Distance, Domain, Mesh, MetricField, PiecewiseLinear, Tensor};

/// A smooth piecewise-linear metric on the 4 x 4 grid mesh of the unit square
/// (anisotropy up to 8, axes turning with the position).
fn smooth_metric() -> MetricField {
    let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 4, 4).unwrap();
    let tensors = mesh
        .vertices()
        .iter()
        .map(|p| common::build::rotated(1.0 + 7.0 * p[1], 1.0, 1.5 * p[0] + 0.7 * p[1]))
        .collect();
    MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
}

/// A greedy net of `n` sites of the smooth metric.
fn net(distance: Distance, n: usize) -> Vec<[f64; 2]> {
    NetBuilder::new(distance, Domain::unit(), &smooth_metric())
        .stop(StopAt::Count(n))
        .build()
        .unwrap()
        .sites
}

/// The site nearest `(0.5, 0.6)`, inside the domain, where the metric varies in every
/// direction (near `y = 0` the field is isotropic along the bottom edge, and a twin
/// shifted in `x` there has exactly its neighbour's tensor: a straight bisector and
/// star-shaped regions, which the certificate proves).
fn host(sites: &[[f64; 2]]) -> usize {
    let d = |p: &[f64; 2]| (p[0] - 0.5).powi(2) + (p[1] - 0.6).powi(2);
    (0..sites.len())
        .min_by(|&a, &b| d(&sites[a]).total_cmp(&d(&sites[b])))
        .unwrap()
}

/// `x` moved by `k` ulps upwards.
fn ulps(x: f64, k: u32) -> f64 {
    (0..k).fold(x, |x, _| x.next_up())
}

/// The net plus a twin of site `host` shifted by `shift` ulps, under the field (the
/// twin's tensor is the field's at its own position) or, for Labelle/Shewchuk, with
/// per-site tensors where the twin's has its neighbour's axes swapped.
fn with_twin(distance: Distance, sites: &[[f64; 2]], host: usize, shift: [u32; 2], per_site: bool) -> Diagram {
    let p = sites[host];
    let mut all = sites.to_vec();
    all.push([ulps(p[0], shift[0]), ulps(p[1], shift[1])]);
    let metric = if per_site {
        let sol = orphanfree::io::medit::sol_at_points(&smooth_metric(), sites).unwrap();
        let mut ts: Vec<Tensor> = (0..sites.len()).map(|s| sol.tensor(s)).collect();
        let [a, b, c] = ts[host].entries();
        ts.push(Tensor::new(c, b, a).unwrap());
        MetricField::PerSite(ts)
    } else {
        smooth_metric()
    };
    Diagram::new(distance, Domain::unit(), all, metric).unwrap()
}

/// The evidence of a certificate passes the independent check.
fn assert_witnesses_check(d: &Diagram, c: &Certificate) {
    for w in &c.witnesses {
        check_witness(d, w).unwrap_or_else(|e| panic!("{e}: {w:?}"));
    }
}

/// Twins at 1 to 4 ulps, in x, in y and diagonally, both distances, in a net the
/// certificate certifies alone: decided with a verified witness, within a small cell
/// count (the twin's pair is resolved along its bisector only), and every witness of a
/// dense walk confirms the region is not star-shaped.
#[test]
fn twin_sites_are_decided_with_a_witness() {
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let sites = net(distance, 70);
        let alone = Diagram::new(distance, Domain::unit(), sites.clone(), smooth_metric()).unwrap();
        let base = certify(&alone, &CertifyOptions::default());
        assert_eq!(base.verdict, Verdict::Certified, "{distance:?}");
        let per_site: &[bool] = if distance == Distance::LabelleShewchuk {
            &[false, true]
        } else {
            &[false]
        };
        for &ps in per_site {
            for shift in [[1, 0], [0, 1], [1, 1], [4, 0], [0, 2]] {
                let d = with_twin(distance, &sites, host(&sites), shift, ps);
                let c = certify(&d, &CertifyOptions::default());
                let case = format!("{distance:?} per-site {ps} shift {shift:?}");
                assert!(
                    matches!(c.verdict, Verdict::NotStarShaped | Verdict::Orphans),
                    "{case}: {:?}",
                    c.verdict
                );
                assert_eq!(c.stats.exhausted, None, "{case}");
                assert!(
                    c.stats.cells < base.stats.cells + 40_000,
                    "{case}: {} cells",
                    c.stats.cells
                );
                assert_witnesses_check(&d, &c);
                // the twin's pair is among the witnesses
                assert!(
                    c.witnesses.iter().any(|w| [w.site, w.competitor].contains(&70)),
                    "{case}"
                );
            }
        }
    }
}

/// The same report, witness for witness and cell for cell, on 1 and 2 threads, for
/// runs the cell budget cuts short at many points and for the complete run.
#[test]
fn a_budget_cut_gives_the_same_report_for_every_thread_count() {
    let sites = net(Distance::LabelleShewchuk, 70);
    let d = with_twin(Distance::LabelleShewchuk, &sites, host(&sites), [1, 0], false);
    let full = certify(&d, &CertifyOptions::default());
    let on = |threads: usize, options: &CertifyOptions| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| certify(&d, options))
    };
    let mut cut = 0;
    for cells in [
        1,
        50,
        300,
        1000,
        3000,
        6000,
        full.stats.cells - 1,
        full.stats.cells,
        u64::MAX,
    ] {
        let options = CertifyOptions::default().max_cells(cells);
        let (one, two) = (on(1, &options), on(2, &options));
        assert_eq!(one, two, "max_cells {cells}");
        assert!(one.stats.cells <= cells);
        assert_witnesses_check(&d, &one);
        if one.stats.exhausted == Some(Exhausted::Cells) {
            cut += 1;
            assert_ne!(one.verdict, Verdict::Certified);
        } else {
            assert_eq!(one, full, "max_cells {cells}");
        }
    }
    assert!(cut >= 6, "{cut} runs cut short");
}

/// A walk over the twin's neighbourhood confirms what the certificate says: the
/// segments from the twin leave its region.
#[test]
fn the_walk_confirms_the_twin_regions_are_not_star_shaped() {
    let sites = net(Distance::LabelleShewchuk, 70);
    let h = host(&sites);
    let d = with_twin(Distance::LabelleShewchuk, &sites, h, [1, 0], false);
    let samples = orphanfree::jittered_grid(d.domain(), 300, 1);
    let r = walk(&d, &samples, |_| {}).unwrap();
    let pair = |v: &orphanfree::Violation| {
        let mut p = [v.witness.site, v.witness.competitor];
        p.sort();
        p
    };
    assert!(r.violations.iter().any(|v| pair(v) == [h, 70]));
    for v in &r.violations {
        check_witness(&d, &v.witness).unwrap();
    }
}

/// A twin with exactly its neighbour's tensor has a straight bisector between them, so
/// both regions stay star-shaped: the certificate proves it, quickly, for a per-site
/// copy and for the field's own tensor where the field does not vary along the shift
/// (isotropic along the bottom edge of the domain).
#[test]
fn a_twin_with_the_same_tensor_is_certified() {
    let sites = net(Distance::LabelleShewchuk, 70);
    let h = host(&sites);
    let sol = orphanfree::io::medit::sol_at_points(&smooth_metric(), &sites).unwrap();
    let mut tensors: Vec<Tensor> = (0..sites.len()).map(|s| sol.tensor(s)).collect();
    tensors.push(tensors[h]);
    let mut all = sites.clone();
    all.push([ulps(sites[h][0], 1), sites[h][1]]);
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        all,
        MetricField::PerSite(tensors),
    )
    .unwrap();
    let c = certify(&d, &CertifyOptions::default());
    assert_eq!(c.verdict, Verdict::Certified);
    // the site nearest the bottom edge: the field is the identity along y = 0 on the
    // bottom row of triangles, so its tensors vary in y only there
    let low = (0..sites.len())
        .filter(|&s| (0.1..0.9).contains(&sites[s][0]))
        .min_by(|&a, &b| sites[a][1].total_cmp(&sites[b][1]))
        .unwrap();
    assert!(sites[low][1] < 0.125, "{:?}", sites[low]);
    let d = with_twin(Distance::LabelleShewchuk, &sites, low, [1, 0], false);
    let c = certify(&d, &CertifyOptions::default());
    assert_eq!(c.verdict, Verdict::Certified);
    assert!(c.stats.cells < 2_000, "{}", c.stats.cells);
}
