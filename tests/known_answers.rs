//! Known answers from the mathematics.

use orphanfree::{
    jittered_grid, verify_witness, walk, Distance, Domain, Mesh, MetricField, PiecewiseConstant, PiecewiseLinear,
    Tensor,
};

mod common;
use common::build::{crossing_pair, grid_mesh, strong_jump, t, unit_diagram};

fn scattered(n: usize, seed: u64) -> Vec<[f64; 2]> {
    jittered_grid(&Domain::unit(), n, seed)
}

#[test]
fn crossing_anisotropy_under_ls_violates() {
    let d = crossing_pair();
    let report = walk(&d, &scattered(40, 3), |_| {}).unwrap();
    assert!(!report.violations.is_empty());
    for v in &report.violations {
        assert!(verify_witness(&d, &v.witness).is_ok(), "{v:?}");
        assert!(v.witness.t > 0.0 && v.witness.t < 1.0);
    }
}

#[test]
fn uniform_metric_never_violates_either_distance() {
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let metric = MetricField::Uniform(t(4.0, 1.9, 1.0));
        let d = unit_diagram(distance, scattered(7, 11), metric);
        let report = walk(&d, &scattered(50, 5), |_| {}).unwrap();
        assert!(report.no_violation(), "{distance:?}: {:?}", report.violations.first());
        assert!(report.segments >= 2500);
    }
}

#[test]
fn per_site_metric_with_equal_tensors_never_violates() {
    let sites = scattered(6, 2);
    let metric = MetricField::PerSite(vec![t(2.0, -0.5, 3.0); sites.len()]);
    let d = unit_diagram(Distance::LabelleShewchuk, sites, metric);
    assert!(walk(&d, &scattered(40, 9), |_| {}).unwrap().no_violation());
}

#[test]
fn piecewise_constant_with_one_tensor_never_violates_under_dw() {
    let mesh = grid_mesh(3);
    let n = mesh.num_triangles();
    let metric = MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, vec![t(3.0, 1.0, 2.0); n]).unwrap());
    let d = unit_diagram(Distance::DuWang, scattered(5, 4), metric);
    assert!(walk(&d, &scattered(30, 8), |_| {}).unwrap().no_violation());
}

#[test]
fn piecewise_constant_strong_jump_under_dw_violates() {
    // left half isotropic, right half strongly stretched in x: a site just left of
    // the jump owns points far to the right through the cheap y direction
    let d = strong_jump();
    let report = walk(&d, &scattered(40, 6), |_| {}).unwrap();
    assert!(!report.violations.is_empty());
    for v in &report.violations {
        assert!(verify_witness(&d, &v.witness).is_ok(), "{v:?}");
    }
}

#[test]
fn piecewise_linear_with_one_tensor_never_violates() {
    let mesh = grid_mesh(4);
    let n = mesh.vertices().len();
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let field = PiecewiseLinear::new(mesh.clone(), vec![t(1.0, 0.3, 2.0); n]).unwrap();
        let d = unit_diagram(distance, scattered(5, 12), MetricField::PiecewiseLinear(field));
        assert!(
            walk(&d, &scattered(30, 13), |_| {}).unwrap().no_violation(),
            "{distance:?}"
        );
    }
}

/// A tensor-product mesh with the given vertex coordinates, two triangles per cell.
fn product_mesh(xs: &[f64], ys: &[f64]) -> Mesh {
    let mut vertices = Vec::new();
    for &y in ys {
        for &x in xs {
            vertices.push([x, y]);
        }
    }
    let id = |i: usize, j: usize| j * xs.len() + i;
    let mut triangles = Vec::new();
    for j in 0..ys.len() - 1 {
        for i in 0..xs.len() - 1 {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(vertices, triangles).unwrap()
}

#[test]
fn piecewise_linear_crossing_anisotropy_under_ls_violates_and_witnesses_verify() {
    // diag(1, 50) up to x = 0.45, diag(50, 1) from x = 0.55, linear in between: the
    // sites see exactly the per-site crossing pair
    let mesh = product_mesh(&[0.0, 0.45, 0.55, 1.0], &[0.0, 0.5, 1.0]);
    let tensors: Vec<Tensor> = mesh
        .vertices()
        .iter()
        .map(|p| {
            if p[0] < 0.5 {
                t(1.0, 0.0, 50.0)
            } else {
                t(50.0, 0.0, 1.0)
            }
        })
        .collect();
    for distance in [Distance::LabelleShewchuk, Distance::DuWang] {
        let field = PiecewiseLinear::new(mesh.clone(), tensors.clone()).unwrap();
        let sites = vec![[0.45, 0.5], [0.55, 0.5]];
        let d = unit_diagram(distance, sites, MetricField::PiecewiseLinear(field));
        let report = walk(&d, &scattered(40, 14), |_| {}).unwrap();
        for v in &report.violations {
            assert!(verify_witness(&d, &v.witness).is_ok(), "{distance:?} {v:?}");
        }
        if distance == Distance::LabelleShewchuk {
            assert!(!report.violations.is_empty());
        }
    }
}

#[test]
fn tampered_witnesses_fail_verification() {
    let d = crossing_pair();
    let report = walk(&d, &scattered(40, 3), |_| {}).unwrap();
    let w = report.violations[0].witness.clone();
    let mut at_site = w.clone();
    at_site.t = 0.0; // the site itself is always strictly in its own region
    assert!(verify_witness(&d, &at_site).is_err());
    let mut swapped = w.clone();
    std::mem::swap(&mut swapped.site, &mut swapped.competitor);
    assert!(verify_witness(&d, &swapped).is_err());
    let mut outside = w.clone();
    outside.t = 1.5;
    assert!(verify_witness(&d, &outside).is_err());
}
