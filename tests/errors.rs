//! Typed errors from the library's entry points: each names the offending item.

use orphanfree::{Diagram, Distance, Domain, InputError, MetricField, Tensor};
use std::cmp::Ordering;

fn two_sites() -> Diagram {
    let metric = MetricField::Uniform(Tensor::new(2.0, 0.5, 1.0).unwrap());
    Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.25, 0.5], [0.75, 0.5]],
        metric,
    )
    .unwrap()
}

#[test]
fn compare_names_a_bad_site_index_instead_of_panicking() {
    let d = two_sites();
    assert_eq!(d.compare([0.1, 0.5], 0, 1), Ok(Ordering::Less));
    for (v, w, bad) in [(2, 0, 2), (0, 7, 7), (usize::MAX, 1, usize::MAX)] {
        let e = d.compare([0.5, 0.5], v, w).unwrap_err();
        assert_eq!(e, InputError::NoSuchSite { index: bad, count: 2 });
        assert!(e.to_string().starts_with(&format!("site {bad}: no such site")), "{e}");
    }
    // a bad point is still reported as such
    assert!(matches!(
        d.compare([2.0, 0.5], 0, 1),
        Err(InputError::OutsideDomain { .. })
    ));
}

#[test]
fn rejected_witnesses_say_why() {
    use orphanfree::{jittered_grid, verify_witness, walk, WitnessRejected};
    let metric = MetricField::PerSite(vec![
        Tensor::new(1.0, 0.0, 50.0).unwrap(),
        Tensor::new(50.0, 0.0, 1.0).unwrap(),
    ]);
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.45, 0.5], [0.55, 0.5]],
        metric,
    )
    .unwrap();
    let report = walk(&d, &jittered_grid(d.domain(), 30, 1), |_| {}).unwrap();
    let w = report.violations[0].witness.clone();
    assert_eq!(verify_witness(&d, &w), Ok(()));
    let with = |f: &dyn Fn(&mut orphanfree::Witness)| {
        let mut x = w.clone();
        f(&mut x);
        verify_witness(&d, &x)
    };
    assert_eq!(
        with(&|x| x.competitor = 5),
        Err(WitnessRejected::NoSuchSite { index: 5, sites: 2 })
    );
    assert_eq!(with(&|x| x.competitor = x.site), Err(WitnessRejected::CompetitorIsSite));
    let outside = with(&|x| x.point = [1.5, 0.5]);
    assert!(
        matches!(
            outside,
            Err(WitnessRejected::BadPoint(InputError::OutsideDomain { .. }))
        ),
        "{outside:?}"
    );
    assert!(outside.unwrap_err().to_string().contains("outside the domain"));
    assert_eq!(
        with(&|x| std::mem::swap(&mut x.site, &mut x.competitor)),
        Err(WitnessRejected::NotOwned)
    );
    for t in [1.5, -0.25, f64::NAN] {
        assert_eq!(with(&|x| x.t = t), Err(WitnessRejected::ParameterOutOfRange));
    }
    // the site itself is strictly inside its own region
    assert_eq!(
        with(&|x| x.t = 0.0),
        Err(WitnessRejected::CompetitorNotCloser { triangle: None })
    );
}

#[test]
fn a_point_on_an_element_boundary_needs_a_closer_site_under_every_tensor() {
    use orphanfree::{verify_witness, Mesh, PiecewiseConstant, Witness, WitnessRejected};
    // two columns of two triangles; triangles 0 and 3 share the edge x = 0.5
    let t = |b: f64| Tensor::new(1.0, b, 1.0).unwrap();
    let diagram = |b0: f64, b3: f64| {
        let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 2, 1).unwrap();
        let field = PiecewiseConstant::new(mesh, vec![t(b0), t(0.0), t(0.0), t(b3)]).unwrap();
        let metric = MetricField::PiecewiseConstant(field);
        Diagram::new(Distance::DuWang, Domain::unit(), vec![[0.25, 0.5], [0.75, 0.5]], metric).unwrap()
    };
    // at (0.5, 0.75), d_0 - d_1 = b / 4: site 1 is strictly closer under b > 0 only
    let w = Witness {
        site: 0,
        point: [0.5, 0.75],
        t: 1.0,
        t_exact: None,
        competitor: 1,
        per_triangle: Vec::new(),
    };
    // the point lies on the closed triangles 0 and 3, and the competitor must be closer
    // under both tensors (no other site could be named for either)
    assert_eq!(
        verify_witness(&diagram(0.5, -0.5), &w),
        Err(WitnessRejected::CompetitorNotCloser { triangle: Some(3) })
    );
    assert_eq!(
        verify_witness(&diagram(-0.5, 0.5), &w),
        Err(WitnessRejected::CompetitorNotCloser { triangle: Some(0) })
    );
    let e = verify_witness(&diagram(0.5, -0.5), &w).unwrap_err().to_string();
    assert!(e.contains("triangle 3"), "{e}");
    // a per-triangle entry must name a triangle whose tensor applies at the point
    let listed = |triangle: usize| Witness {
        per_triangle: vec![orphanfree::TriangleCompetitor {
            triangle,
            competitor: 1,
        }],
        ..w.clone()
    };
    assert_eq!(
        verify_witness(&diagram(0.5, -0.5), &listed(1)),
        Err(WitnessRejected::NotApplicable { triangle: 1 })
    );
    assert_eq!(
        verify_witness(&diagram(0.5, -0.5), &listed(3)),
        Err(WitnessRejected::CompetitorNotCloser { triangle: Some(3) })
    );
}

#[test]
fn mesh_errors_name_the_vertex_triangle_or_edge() {
    use orphanfree::{Mesh, MeshError};
    let square = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let bad = |vertices: Vec<[f64; 2]>, triangles: Vec<[usize; 3]>| match Mesh::new(vertices, triangles) {
        Err(InputError::BadMesh(e)) => e,
        other => panic!("expected a mesh error, got {other:?}"),
    };
    assert_eq!(bad(square.clone(), vec![]), MeshError::NoTriangles);
    assert_eq!(
        bad(square.clone(), vec![[0, 1, 2], [0, 2, 9]]),
        MeshError::NoSuchVertex {
            triangle: 1,
            index: 9,
            vertices: 4
        }
    );
    let collinear = vec![[0.0, 0.0], [1.0, 1.0], [0.5, 0.5]];
    assert_eq!(
        bad(collinear, vec![[0, 1, 2]]),
        MeshError::DegenerateTriangle {
            triangle: 0,
            vertices: [0, 1, 2]
        }
    );
    assert_eq!(
        bad(vec![[0.0, 0.0], [1.0, 0.0], [-0.0, 0.0]], vec![[0, 1, 2]]),
        MeshError::DuplicateVertex { first: 0, second: 2 }
    );
    assert_eq!(
        bad(square.clone(), vec![[0, 1, 2], [2, 1, 0]]),
        MeshError::DuplicateTriangle { first: 0, second: 1 }
    );
    // both diagonals: the edges cross
    assert!(matches!(
        bad(square.clone(), vec![[0, 1, 2], [0, 2, 3], [0, 1, 3]]),
        MeshError::CrossingEdge { .. }
    ));
    // three of the four triangles around the square's centre: a concavity
    let with_centre = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    let e = bad(with_centre, vec![[0, 1, 4], [1, 2, 4], [2, 3, 4]]);
    assert!(matches!(e, MeshError::NotConvex { .. }), "{e:?}");
    assert!(e.to_string().contains("do not tile a convex region"), "{e}");
    let tiny = bad(vec![[0.0, 0.0], [1e-200, 0.0], [0.0, 1.0]], vec![[0, 1, 2]]);
    assert_eq!(
        tiny,
        MeshError::OutsideExactRange {
            item: "mesh vertex 1".into(),
            value: 1e-200
        }
    );
    assert!(matches!(
        Mesh::grid([0.0, 0.0], [1.0, 1.0], 0, 3),
        Err(InputError::BadMesh(MeshError::EmptyGrid { nx: 0, ny: 3 }))
    ));
    // a mesh that misses part of the domain
    let half = Mesh::grid([0.0, 0.0], [0.5, 1.0], 1, 1).unwrap();
    let field = orphanfree::PiecewiseConstant::new(half, vec![Tensor::new(1.0, 0.0, 1.0).unwrap(); 2]).unwrap();
    let e = Diagram::new(
        Distance::DuWang,
        Domain::unit(),
        vec![[0.25, 0.5]],
        MetricField::PiecewiseConstant(field),
    )
    .unwrap_err();
    assert_eq!(e, InputError::BadMesh(MeshError::DomainNotCovered));
    assert_eq!(
        e.to_string(),
        "mesh: the triangles do not cover the domain; the domain must lie inside the mesh"
    );
}

/// A rejected mesh is an `InputError` whose `source()` is the `MeshError` naming the
/// item, so error chains (`anyhow`, `eyre`) show both; other variants wrap nothing.
#[test]
fn a_bad_mesh_error_has_its_mesh_error_as_source() {
    use std::error::Error;
    let e = orphanfree::Mesh::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], Vec::new()).unwrap_err();
    let source = e.source().expect("a mesh error as source");
    let mesh = source.downcast_ref::<orphanfree::MeshError>().expect("a MeshError");
    assert_eq!(*mesh, orphanfree::MeshError::NoTriangles);
    assert!(e.to_string().contains(&mesh.to_string()), "{e} / {mesh}");
    let other = Tensor::new(f64::NAN, 0.0, 1.0).unwrap_err();
    assert!(other.source().is_none(), "{other:?}");
}
