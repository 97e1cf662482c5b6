//! Nearest sites and the walk on random diagrams of every metric kind: fast paths
//! against brute force and exact-only evaluation.

use orphanfree::internals::with_exact_only;
use orphanfree::{
    jittered_grid, verify_witness, walk, Diagram, Distance, Domain, InputError, Mesh, MetricField, PiecewiseConstant,
    Tensor,
};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

mod common;
use common::build::{build, unit_diagram};
use common::strategies::{distance, kind, site, sites, tensor};

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, rng_seed: RngSeed::Fixed(1), ..ProptestConfig::default() })]

    #[test]
    fn nearest_sites_match_brute_force_and_exact_only(
        kind in kind(), distance in distance(), sites in sites(25),
        tensors in proptest::collection::vec(tensor(0.05, 20.0, 0.99), 1..8),
        queries in proptest::collection::vec(site(), 1..30),
    ) {
        // invalid combinations (per-site with DW, LS site on a tensor jump) are errors
        let built = build(kind, distance, sites, &tensors);
        prop_assume!(built.is_ok());
        let d = built.unwrap();
        for q in queries {
            let fast = d.nearest_sites(q).unwrap();
            prop_assert_eq!(&fast, &d.nearest_sites_brute(q).unwrap());
            prop_assert_eq!(&fast, &with_exact_only(|| d.nearest_sites(q).unwrap()));
            prop_assert!(!fast.is_empty());
        }
    }

    #[test]
    fn every_walk_witness_reverifies_and_fast_walk_equals_exact_walk(
        kind in kind(), distance in distance(), sites in sites(12),
        tensors in proptest::collection::vec(tensor(0.05, 20.0, 0.99), 1..6), seed in 0u64..1000,
    ) {
        let built = build(kind, distance, sites, &tensors);
        prop_assume!(built.is_ok());
        let d = built.unwrap();
        let samples = jittered_grid(d.domain(), 9, seed);
        let report = walk(&d, &samples, |_| {}).unwrap();
        for v in &report.violations {
            prop_assert!(verify_witness(&d, &v.witness).is_ok(), "{:?}", v);
            prop_assert_eq!(v.witness.point, samples[v.sample]);
        }
        let exact = with_exact_only(|| walk(&d, &samples, |_| {}).unwrap());
        let violating = |r: &orphanfree::WalkReport| r.violations.iter().map(|v| (v.sample, v.witness.site, v.witness.competitor)).collect::<Vec<_>>();
        prop_assert_eq!(violating(&report), violating(&exact));
    }

    #[test]
    fn uniform_metric_never_violates(distance in distance(), sites in sites(30), t in tensor(0.05, 20.0, 0.99), seed in 0u64..1000) {
        let d = unit_diagram(distance, sites, MetricField::Uniform(t));
        let report = walk(&d, &jittered_grid(d.domain(), 12, seed), |_| {}).unwrap();
        prop_assert!(report.no_violation(), "{:?}", report.violations.first());
    }
}

#[test]
fn grid_sites_tie_exactly_on_shared_bisectors() {
    // a 3x3 lattice of sites, isotropic: the cell corners are 4-way ties
    let sites: Vec<[f64; 2]> = (0..3)
        .flat_map(|j| (0..3).map(move |i| [0.25 + 0.25 * i as f64, 0.25 + 0.25 * j as f64]))
        .collect();
    let d = unit_diagram(Distance::DuWang, sites, MetricField::Uniform(Tensor::identity()));
    assert_eq!(d.nearest_sites([0.375, 0.375]).unwrap(), vec![0, 1, 3, 4]);
    assert_eq!(d.nearest_sites([0.375, 0.3]).unwrap(), vec![0, 1]);
    assert_eq!(d.nearest_sites([0.3, 0.3]).unwrap(), vec![0]);
}

#[test]
fn piecewise_constant_edge_points_belong_to_the_nearest_under_either_tensor() {
    // two triangles with very different tensors; a point on their shared diagonal
    let mesh = Mesh::new(
        vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    let field = PiecewiseConstant::new(
        mesh,
        vec![
            Tensor::new(100.0, 0.0, 1.0).unwrap(),
            Tensor::new(1.0, 0.0, 100.0).unwrap(),
        ],
    )
    .unwrap();
    let sites = vec![[0.5, 0.1], [0.1, 0.5]];
    let d = unit_diagram(Distance::DuWang, sites, MetricField::PiecewiseConstant(field));
    // under diag(100, 1) vertical offsets are cheap: site 0 (below) wins; under
    // diag(1, 100) horizontal offsets are cheap: site 1 (left) wins
    assert_eq!(d.nearest_sites([0.5, 0.5]).unwrap(), vec![0, 1]);
}

#[test]
fn bad_diagrams_are_rejected_naming_the_item() {
    let t = Tensor::identity();
    let dup = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.1, 0.1], [0.2, 0.2], [0.1, 0.1]],
        MetricField::Uniform(t),
    );
    assert_eq!(dup.unwrap_err(), InputError::DuplicateSite { first: 0, second: 2 });
    let out = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.1, 1.5]],
        MetricField::Uniform(t),
    );
    assert!(out.unwrap_err().to_string().contains("site 0"));
    let dw = Diagram::new(
        Distance::DuWang,
        Domain::unit(),
        vec![[0.1, 0.5]],
        MetricField::PerSite(vec![t]),
    );
    assert_eq!(dw.unwrap_err(), InputError::PerSiteWithDuWang);
    let count = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.1, 0.5], [0.2, 0.5]],
        MetricField::PerSite(vec![t]),
    );
    assert!(matches!(
        count.unwrap_err(),
        InputError::TensorCount {
            expected: 2,
            found: 1,
            ..
        }
    ));
    assert!(Domain::new([0.0, 1.0], [1.0, 1.0]).is_err());
    assert!(Domain::new([0.0, f64::NAN], [1.0, 1.0]).is_err());
    // an LS site on a tensor jump of a piecewise-constant metric
    let mesh = Mesh::new(
        vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    let field = PiecewiseConstant::new(mesh, vec![t, Tensor::new(2.0, 0.0, 1.0).unwrap()]).unwrap();
    let amb = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.5, 0.5]],
        MetricField::PiecewiseConstant(field),
    );
    let msg = amb.unwrap_err().to_string();
    assert!(msg.contains("site 0") && msg.contains("per_site"), "{msg}");
}

#[test]
fn bad_meshes_are_rejected_naming_the_item() {
    let sq = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let err = |v: Vec<[f64; 2]>, t: Vec<[usize; 3]>| Mesh::new(v, t).unwrap_err().to_string();
    assert!(err(sq.clone(), vec![[0, 1, 7]]).contains("triangle 0"));
    assert!(err(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], vec![[0, 1, 2]]).contains("degenerate"));
    // two triangles covering the same square twice (crossing diagonals)
    assert!(err(sq.clone(), vec![[0, 1, 2], [0, 2, 3], [0, 1, 3]]).contains("overlap"));
    // a hole: only one triangle of the square, and the domain is the square
    let half = Mesh::new(sq[..3].to_vec(), vec![[0, 1, 2]]).unwrap();
    // a triangle set whose union is not convex is rejected as such
    assert!(err(sq.clone(), vec![[0, 1, 2]]).contains("convex"));
    let field = PiecewiseConstant::new(half, vec![Tensor::identity()]).unwrap();
    let e = Diagram::new(
        Distance::DuWang,
        Domain::unit(),
        vec![[0.9, 0.1]],
        MetricField::PiecewiseConstant(field),
    )
    .unwrap_err();
    assert!(e.to_string().contains("cover"), "{e}");
    let mut dupv = sq.clone();
    dupv.push([1.0, 1.0]);
    assert!(err(dupv, vec![[0, 1, 2]]).contains("coincides"));
    assert!(err(vec![[0.0, 0.0], [1e-300, 0.0], [0.0, 1.0]], vec![[0, 1, 2]]).contains("range"));
}
