//! The walk's unit tests.

use super::ls::ls_radius;
use super::one_triangle::one_triangle_inside;
use super::pieces::dw_radius;
use super::pieces::{pieces_into, tensor_hull, triangles_met_into, Piece};
use super::segment::{Scratch, SegmentCtx};
use super::verdict::segment_verdict_with;
use super::*;
use crate::predicates::{dw_piece, proven_farther_on_segment, Along, TensorBox};
use crate::{Diagram, Distance, Domain, Mesh, MetricField, PiecewiseLinear, Tensor};

use crate::test_support::lcg_unit as rng;

/// Sites that can be strictly closer than `v` somewhere on `[v, q]`, in increasing
/// index order, `v` excluded. Every other site is proven farther by eigenvalue bounds.
/// The competitors of `[v, q]` (see [`SegmentCtx::competitors_into`]) under the pruning
/// radius the walk uses.
fn competitors(diagram: &Diagram, v: usize, q: [f64; 2]) -> Vec<usize> {
    let (seg, mut out) = (SegmentCtx::new(diagram, v, q), Vec::new());
    let radius = match diagram.distance() {
        Distance::LabelleShewchuk => ls_radius(&seg),
        Distance::DuWang => dw_radius(seg.vp, q, triangles_met(diagram, seg.vp, q).1),
    };
    seg.competitors_into(radius, &mut out);
    out
}

/// [`triangles_met_into`] into a new list, returned with the bounds.
fn triangles_met(diagram: &Diagram, v: [f64; 2], q: [f64; 2]) -> (Vec<usize>, (f64, f64)) {
    let mut triangles = Vec::new();
    let bounds = triangles_met_into(diagram, v, q, &mut Default::default(), &mut triangles);
    (triangles, bounds)
}

/// [`pieces_into`] into a new list.
fn pieces(diagram: &Diagram, v: [f64; 2], q: [f64; 2], triangles: Vec<usize>) -> Vec<Piece> {
    let mut out = Vec::new();
    pieces_into(diagram, v, q, &triangles, &mut out);
    out
}

/// With many samples per site the Labelle/Shewchuk walk answers from site
/// neighborhoods and the semi-static filter; its violations are the unpruned
/// walk's, witness for witness, on a field with orphans and one without.
#[test]
fn neighborhood_walk_matches_the_unpruned_walk() {
    let mut s = 17u64;
    for case in 0..2 {
        let n = 60;
        let sites: Vec<[f64; 2]> = (0..n).map(|_| [rng(&mut s), rng(&mut s)]).collect();
        let tensors = sites
            .iter()
            .map(|p| {
                // a mild, slowly turning metric (case 0), or crossing anisotropy,
                // which makes regions that are not star-shaped
                let (th, l1) = if case == 0 {
                    (0.3 * p[0], 2.0)
                } else {
                    (3.2 * rng(&mut s), 1.0 + 20.0 * rng(&mut s))
                };
                let (l2, c, n) = (1.0, th.cos(), th.sin());
                Tensor::new(l1 * c * c + l2 * n * n, (l1 - l2) * c * n, l1 * n * n + l2 * c * c).unwrap()
            })
            .collect();
        let d = Diagram::new(
            Distance::LabelleShewchuk,
            Domain::unit(),
            sites,
            MetricField::PerSite(tensors),
        )
        .unwrap();
        let samples = crate::jittered_grid(d.domain(), 70, 3 + case);
        let fast = walk(&d, &samples, |_| {}).unwrap();
        let built = d.neighborhoods_built();
        assert!(built > n / 2, "case {case}: {built} neighborhoods built");
        let slow = with_no_pruning(|| walk(&d, &samples, |_| {}).unwrap());
        assert_eq!(fast.violations, slow.violations, "case {case}");
        assert_eq!(fast.segments, slow.segments, "case {case}");
        assert!(fast.competitors < slow.competitors / 3, "case {case}");
        assert_eq!(fast.no_violation(), case == 0, "case {case}");
    }
}

/// The same for Du/Wang on piecewise-linear and piecewise-constant fields: with
/// many samples per site most balls are built and the violations are the unpruned
/// walk's.
#[test]
fn du_wang_neighborhood_walk_matches_the_unpruned_walk() {
    let mut s = 23u64;
    for case in 0..2 {
        let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 2, 2).unwrap();
        let tensors: Vec<Tensor> = (0..mesh.vertices().len())
            .map(|_| {
                let (l1, th) = (1.0 + 8.0 * rng(&mut s), 3.2 * rng(&mut s));
                let (c, n) = (th.cos(), th.sin());
                Tensor::new(l1 * c * c + n * n, (l1 - 1.0) * c * n, l1 * n * n + c * c).unwrap()
            })
            .collect();
        let metric = if case == 0 {
            MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
        } else {
            let per = (0..mesh.num_triangles())
                .map(|t| tensors[mesh.triangle(t)[0]])
                .collect();
            MetricField::PiecewiseConstant(crate::PiecewiseConstant::new(mesh, per).unwrap())
        };
        let n = 300;
        let sites: Vec<[f64; 2]> = (0..n).map(|_| [rng(&mut s), rng(&mut s)]).collect();
        let d = Diagram::new(Distance::DuWang, Domain::unit(), sites, metric).unwrap();
        let samples = crate::jittered_grid(d.domain(), 110, 3 + case);
        let fast = walk(&d, &samples, |_| {}).unwrap();
        let built = (0..n).filter(|&v| d.neighborhood(v).is_some()).count();
        assert!(built > n / 3, "case {case}: {built} neighborhoods");
        let slow = with_no_pruning(|| walk(&d, &samples, |_| {}).unwrap());
        assert_eq!(fast.violations, slow.violations, "case {case}");
        assert_eq!(fast.segments, slow.segments, "case {case}");
        assert!(!slow.no_violation(), "case {case}: the field must have violations");
    }
}

/// Pruning never drops a competitor the brute-force walk needs: every competitor
/// that `proven_farther_on_segment` drops stays farther on every piece of the
/// segment, as the exact piece predicate decides, on random anisotropic
/// piecewise-linear and piecewise-constant fields.
#[test]
fn pruned_competitors_never_dip_on_any_piece() {
    let mut s = 7u64;
    let mut pruned = 0;
    for case in 0..12 {
        let k = 1 + case % 3;
        let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], k, k).unwrap();
        let tensors: Vec<Tensor> = (0..mesh.vertices().len())
            .map(|_| {
                let (l1, l2, th) = (1.0 + 30.0 * rng(&mut s), 1.0 + 3.0 * rng(&mut s), 3.2 * rng(&mut s));
                let (c, n) = (th.cos(), th.sin());
                Tensor::new(l1 * c * c + l2 * n * n, (l1 - l2) * c * n, l1 * n * n + l2 * c * c).unwrap()
            })
            .collect();
        let metric = if case % 2 == 0 {
            MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
        } else {
            // a piecewise-constant field: each triangle takes its first corner's tensor
            let per_triangle = (0..mesh.num_triangles())
                .map(|t| tensors[mesh.triangle(t)[0]])
                .collect();
            MetricField::PiecewiseConstant(crate::PiecewiseConstant::new(mesh, per_triangle).unwrap())
        };
        let sites: Vec<[f64; 2]> = (0..20).map(|_| [rng(&mut s), rng(&mut s)]).collect();
        let d = Diagram::new(Distance::DuWang, Domain::unit(), sites, metric).unwrap();
        for _ in 0..200 {
            let q = [rng(&mut s), rng(&mut s)];
            let v = d.nearest_unchecked(q)[0];
            let vp = d.sites()[v];
            if vp == q {
                continue;
            }
            let triangles = triangles_met(&d, vp, q).0;
            let hull = tensor_hull(&d, &triangles).expect("a mesh field has a hull");
            let pieces = pieces(&d, vp, q, triangles);
            let hull = TensorBox::new(&hull).expect("finite tensors");
            for w in competitors(&d, v, q) {
                let wp = d.sites()[w];
                if proven_farther_on_segment(&hull, vp, q, wp) {
                    pruned += 1;
                    for p in &pieces {
                        assert_eq!(dw_piece(vp, q, wp, &p.tensor, &p.lo, &p.hi), Along::Stays);
                    }
                }
            }
        }
    }
    assert!(pruned > 1000, "the test must exercise pruning: {pruned}");
}

/// An anisotropic tensor: eigenvalues in `[1, 1 + ratio]` and `[1, 2]`, at random axes.
fn random_tensor(s: &mut u64, ratio: f64) -> Tensor {
    let (l1, l2, th) = (1.0 + ratio * rng(s), 1.0 + rng(s), 3.2 * rng(s));
    let (c, n) = (th.cos(), th.sin());
    Tensor::new(l1 * c * c + l2 * n * n, (l1 - l2) * c * n, l1 * n * n + l2 * c * c).unwrap()
}

/// On piecewise-linear and piecewise-constant fields with many sites, the
/// single-triangle shortcuts of `dw_verdict` decide most segments, every verdict
/// equals the one without any shortcut or pruning (`with_no_pruning`), and so does
/// the whole walk, witness for witness. Both kinds have violations elsewhere, so
/// the comparison sees segments that leave their region too.
#[test]
fn the_single_triangle_shortcuts_decide_most_segments_and_change_no_verdict() {
    let mut s = 31u64;
    for piecewise_linear in [true, false] {
        let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 4, 4).unwrap();
        let metric = if piecewise_linear {
            let tensors = (0..mesh.vertices().len())
                .map(|_| random_tensor(&mut s, 60.0))
                .collect();
            MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap())
        } else {
            let tensors = (0..mesh.num_triangles()).map(|_| random_tensor(&mut s, 60.0)).collect();
            MetricField::PiecewiseConstant(crate::PiecewiseConstant::new(mesh, tensors).unwrap())
        };
        let sites: Vec<[f64; 2]> = (0..300).map(|_| [rng(&mut s), rng(&mut s)]).collect();
        let d = Diagram::new(Distance::DuWang, Domain::unit(), sites, metric).unwrap();
        let samples = crate::jittered_grid(d.domain(), 36, 5);
        let (mut scratch, mut owners) = (Scratch::default(), Vec::new());
        let (mut segments, mut shortcuts, mut leaves) = (0u64, 0u64, 0);
        for &q in &samples {
            d.nearest_with(q, &mut scratch.near, &mut owners);
            let mut left = false;
            for &v in &owners {
                segments += 1;
                // the walk's shortcut on the same segment, with the same recorded query
                // (it only reads the scratch's location of q and caches)
                let seg = SegmentCtx::new(&d, v, q);
                shortcuts += u64::from(seg.vp != q && one_triangle_inside(&seg, &mut scratch));
                let verdict = segment_verdict_with(&d, v, q, &mut scratch);
                let unpruned = with_no_pruning(|| segment_verdict(&d, v, q));
                assert_eq!(verdict, unpruned, "{v} {q:?} (piecewise-linear: {piecewise_linear})");
                left |= verdict != SegmentVerdict::Inside;
            }
            // samples with a segment that leaves its region
            leaves += usize::from(left);
        }
        assert!(
            shortcuts * 10 > segments * 6,
            "piecewise-linear {piecewise_linear}: {shortcuts} shortcuts for {segments} segments"
        );
        let report = walk(&d, &samples, |_| {}).unwrap();
        let unpruned = with_no_pruning(|| walk(&d, &samples, |_| {}).unwrap());
        assert_eq!(report.violations, unpruned.violations);
        assert_eq!(report.segments, unpruned.segments);
        assert_eq!(report.violations.len(), leaves);
        assert!(
            leaves > 0,
            "piecewise-linear {piecewise_linear}: the walk must see violations"
        );
    }
}

/// `with_no_pruning` restores the previous setting when its closure panics, as it does
/// when the closure returns, also when nested.
#[test]
fn with_no_pruning_restores_the_setting_on_panic() {
    assert!(!no_pruning());
    let caught = std::panic::catch_unwind(|| with_no_pruning(|| panic!("inside")));
    assert!(caught.is_err());
    assert!(!no_pruning(), "restored after a panic");
    with_no_pruning(|| {
        let inner = std::panic::catch_unwind(|| with_no_pruning(|| panic!("nested")));
        assert!(inner.is_err());
        assert!(no_pruning(), "the outer setting is restored after a nested panic");
    });
    assert!(!no_pruning());
}
