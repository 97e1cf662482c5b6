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
