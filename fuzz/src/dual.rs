//! The `dual` target: `orphanfree::dual::dual` on the small adversarial diagrams of the
//! `walk` and `certify` targets (near-coincident sites, lattice ties, every metric
//! kind), its verdict checked exactly ([`crate::exact`], rationals behind a proven
//! `f64` filter) from the definitions, not from the library's embedding check:
//!
//! - **Embedded**: every triangle has three distinct sites and is strictly
//!   counter-clockwise (none flat or inverted); no two edges of the complex meet except
//!   at a shared end (no crossing, touching or overlapping edges); no site of the
//!   complex lies in a closed triangle it is not a corner of; every edge lies in one or
//!   two triangles, and two triangles on an edge lie on opposite sides of it; the
//!   boundary cycles run along the edges in one triangle; a disk has one boundary cycle
//!   and Euler characteristic 1; a dual that covers the domain has the box's exact area
//!   and its sites in the box; no evidence and no undecided cell.
//! - **Not embedded**: the evidence is not empty, and each item of it that is a local
//!   claim is re-checked exactly (a flat triangle is collinear, coincident points are
//!   one point, a non-manifold edge lies in the triangles listed, a lone edge in none,
//!   crossing boundary edges meet, a fold's third vertices are on the same side).
//! - **Every verdict**: the triangles' edges are among the edges; an exact Voronoi
//!   vertex lies in the domain and its sites are exactly the nearest there (the oracle
//!   of [`crate::regions`]); every vertex box is a box in the domain; an edge proven
//!   alone has opposite exact signs of `d_a - d_b` at its segment's ends (or 0 at its one
//!   point); the certificate's verdict agrees with its evidence.

use crate::certify::MAX_DEPTH;
use crate::diagram::{build_metric, DiagramSpec, MetricSpec, Resolved};
use crate::exact::{area2, in_triangle, orient_f, overlap_from_shared_end, rpoint, segments_meet, InTriangle, RPoint};
use crate::regions::Oracle;
use arbitrary::Arbitrary;
use orphanfree::certify::CertifyOptions;
use orphanfree::dual::embed::EmbeddingEvidence;
use orphanfree::dual::{dual, Dual, DualOptions, DualVerdict};
use orphanfree::{Diagram, Distance, Domain, MetricField};
use rug::Rational;
use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// How many times a certificate leaf may be split to prove absences: under a uniform
/// metric, and under the others.
pub const EXTRA_DEPTH: [u32; 2] = [12, 6];
/// How many cells one leaf may examine to prove absences, likewise.
pub const CELLS_PER_LEAF: [u64; 2] = [256, 32];
/// The certificate's cell budget for metrics that are not uniform, whose duals cost 0.05
/// to 5 s at the uniform limits (an exhausted budget makes the dual undecided).
pub const CELLS: u64 = 400;

/// The raw input of the `dual` target.
#[derive(Arbitrary, Clone)]
pub struct DualInput {
    /// The diagram.
    pub diagram: DiagramSpec,
    /// Sites on the domain's boundary too (first), as in a boundary-conforming net, so
    /// that the dual can cover the domain (`boundary % 4`): none, the corners, the
    /// corners and the sides' midpoints, or every multiple of 1/4 on the sides.
    pub boundary: u8,
    /// The diagram's metric is kept when this is at least 192, and is otherwise its
    /// first tensor everywhere: three inputs in four get a uniform metric, where duals
    /// are cheap, exact vertices and degenerate fans occur, and embedded verdicts are
    /// common; mesh metrics cost 10 to 500 times more.
    pub keep_metric: u8,
}

impl DualInput {
    /// The diagram (`None` when it is not valid: skipped).
    pub fn resolve(&self) -> Option<Resolved> {
        let mut spec = self.diagram.clone();
        if self.keep_metric < 192 {
            spec.metric = MetricSpec::Uniform;
        }
        let r = spec.resolve().ok()?;
        let per_side = [0, 1, 2, 4][self.boundary as usize % 4];
        if per_side == 0 {
            return Some(r);
        }
        // counter-clockwise from (0, 0), `per_side` sites a side
        let mut sites: Vec<[f64; 2]> = Vec::new();
        for side in 0..4 {
            for k in 0..per_side {
                let s = k as f64 / per_side as f64;
                sites.push([[s, 0.0], [1.0, s], [1.0 - s, 1.0], [0.0, 1.0 - s]][side]);
            }
        }
        for s in &r.sites {
            if !sites.contains(s) {
                sites.push(*s);
            }
        }
        let tensors = match r.metric {
            MetricSpec::PerSite => (0..sites.len()).map(|k| r.tensors[k % r.tensors.len()]).collect(),
            _ => r.tensors.clone(),
        };
        let diagram = Diagram::new(
            r.distance,
            Domain::unit(),
            sites.clone(),
            build_metric(r.metric, &tensors),
        )
        .ok()?;
        Some(Resolved {
            sites,
            tensors,
            diagram,
            ..r
        })
    }
}

/// Prints the diagram as Rust and the call of the check.
impl fmt::Debug for DualInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "// orphanfree dual fuzz case")?;
        match self.resolve() {
            Some(r) => {
                writeln!(f, "{}", r.rust())?;
                writeln!(f, "orphanfree_fuzz::dual::check_diagram(&diagram);")
            }
            None => write!(
                f,
                "// skipped: not a valid diagram\n// spec: {:?}, boundary {}, keep_metric {}",
                self.diagram, self.boundary, self.keep_metric
            ),
        }
    }
}

/// The options of the run: the certificate at the `certify` target's depth, and small
/// absence budgets (an input must stay cheap; what they leave open is undecided); for a
/// metric that is not uniform, smaller ones and a cell budget ([`CELLS`]).
pub fn options(d: &Diagram) -> DualOptions<'static> {
    let mut certify = CertifyOptions::default().max_depth(MAX_DEPTH);
    let k = usize::from(!matches!(d.metric(), MetricField::Uniform(_)));
    if k == 1 {
        certify = certify.max_cells(CELLS);
    }
    DualOptions::default()
        .certify(certify)
        .extra_depth(EXTRA_DEPTH[k])
        .cells_per_leaf(CELLS_PER_LEAF[k])
}

/// The fuzz target's body. Returns the verdict, `None` when the input specifies no
/// valid diagram (skipped).
pub fn check(input: &DualInput) -> Option<DualVerdict> {
    Some(check_diagram(&input.resolve()?.diagram))
}

/// Every property of the module docs on one diagram. Returns the verdict.
pub fn check_diagram(d: &Diagram) -> DualVerdict {
    let du = dual(d, &options(d)).expect("a valid diagram");
    let sites = d.sites();
    assert_eq!(du.certificate.contradiction(), None, "the certificate's verdict");
    let edges: BTreeSet<[usize; 2]> = du.edges.iter().copied().collect();
    assert_eq!(edges.len(), du.edges.len(), "edges are listed once");
    assert!(du.edges.windows(2).all(|w| w[0] < w[1]), "edges are sorted");
    for (k, t) in du.triangles.iter().enumerate() {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
            "triangle {k} {t:?} repeats a site"
        );
        for e in sides(t) {
            assert!(edges.contains(&e), "the side {e:?} of triangle {k} is an edge");
        }
    }
    check_vertices(d, &du);
    check_edge_proofs(d, &du);
    match du.verdict {
        DualVerdict::Embedded => check_embedded(d, &du, sites),
        DualVerdict::NotEmbedded => check_evidence(&du, sites),
        DualVerdict::Undecided => {
            assert!(!du.undecided.is_empty(), "an undecided dual lists its undecided cells");
            assert!(!du.disk && !du.covers_domain);
        }
    }
    du.verdict
}

/// The three sides of a triangle, as sorted pairs.
fn sides(t: &[usize; 3]) -> [[usize; 2]; 3] {
    [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]].map(|[a, b]| [a.min(b), a.max(b)])
}

/// Exact vertices: in the domain, their sites exactly the nearest there (under a
/// uniform metric or Labelle/Shewchuk, where the oracle's one view is the tensor they
/// share); box vertices: boxes in the domain.
fn check_vertices(d: &Diagram, du: &Dual) {
    let (lo, hi) = (rpoint(d.domain().min()), rpoint(d.domain().max()));
    let oracle = Oracle::new(d);
    for v in &du.vertices {
        let [b0, b1] = v.bounds;
        assert!(b0[0] <= b1[0] && b0[1] <= b1[1], "a vertex box {:?}", v.bounds);
        assert!(
            d.domain().contains(b0) && d.domain().contains(b1),
            "a vertex box in the domain: {:?}",
            v.bounds
        );
        let Some(p) = &v.exact else { continue };
        assert!(
            (0..2).all(|k| lo[k] <= p[k] && p[k] <= hi[k]),
            "an exact vertex {p:?} outside the domain"
        );
        let (rb0, rb1) = (rpoint(b0), rpoint(b1));
        assert!(
            (0..2).all(|k| rb0[k] <= p[k] && p[k] <= rb1[k]),
            "the exact vertex lies in its box"
        );
        if d.distance() == Distance::LabelleShewchuk || matches!(d.metric(), MetricField::Uniform(_)) {
            let views = oracle.distances(p);
            let (_, ds) = &views[0];
            let min = ds.iter().min().expect("sites");
            let nearest: Vec<usize> = (0..ds.len()).filter(|&s| ds[s] == *min).collect();
            assert_eq!(
                nearest, v.sites,
                "the sites of the exact vertex {p:?} are the nearest there"
            );
        }
    }
}

/// Edges proven alone: `d_a - d_b` has opposite exact signs at the two ends of the
/// segment, or is exactly 0 at its one point, under every tensor that applies there (the
/// oracle of [`crate::regions`]). (That no other site is nearest on the segment rests on
/// the certificate's enclosures and is not re-checked.)
fn check_edge_proofs(d: &Diagram, du: &Dual) {
    let oracle = Oracle::new(d);
    let sign = |p: [f64; 2], pair: [usize; 2]| {
        let views = oracle.distances_of(&rpoint(p), &pair);
        let signs: BTreeSet<Ordering> = views.iter().map(|(_, ds)| ds[0].cmp(&ds[1])).collect();
        assert_eq!(
            signs.len(),
            1,
            "an edge proof's point {p:?} where the tensors that apply disagree"
        );
        signs.into_iter().next().expect("one sign")
    };
    for e in &du.edge_proofs {
        let [u, w] = e.segment;
        let (su, sw) = (sign(u, e.sites), sign(w, e.sites));
        let proven = if u == w {
            su == Ordering::Equal
        } else {
            su != Ordering::Equal && su == sw.reverse()
        };
        assert!(proven, "edge proof {e:?}: signs {su:?} and {sw:?}");
    }
}

fn check_embedded(d: &Diagram, du: &Dual, sites: &[[f64; 2]]) {
    assert!(
        du.evidence.is_empty(),
        "an embedded dual has no evidence: {:?}",
        du.evidence
    );
    assert!(du.undecided.is_empty(), "an embedded dual has every element decided");
    // triangles: strictly counter-clockwise
    for (k, t) in du.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| sites[i]);
        assert_eq!(
            orient_f(a, b, c),
            Ordering::Greater,
            "triangle {k} {t:?} is flat, inverted or clockwise"
        );
    }
    // edges: in one or two triangles, on opposite sides when two
    let mut on_edge: BTreeMap<[usize; 2], Vec<usize>> = du.edges.iter().map(|&e| (e, Vec::new())).collect();
    for (k, t) in du.triangles.iter().enumerate() {
        for e in sides(t) {
            on_edge.get_mut(&e).expect("checked above").push(k);
        }
    }
    for (e, ts) in &on_edge {
        assert!((1..=2).contains(&ts.len()), "edge {e:?} in {} triangles", ts.len());
        if let [s, t] = ts[..] {
            let third = |t: usize| {
                du.triangles[t]
                    .into_iter()
                    .find(|i| !e.contains(i))
                    .expect("a third corner")
            };
            let (a, b) = (sites[e[0]], sites[e[1]]);
            let (x, y) = (orient_f(a, b, sites[third(s)]), orient_f(a, b, sites[third(t)]));
            assert!(
                x != Ordering::Equal && x == y.reverse(),
                "triangles {s} and {t} fold over edge {e:?}"
            );
        }
    }
    // no two edges meet but at a shared end
    let pts: Vec<RPoint> = sites.iter().map(|&s| rpoint(s)).collect();
    let es = &du.edges;
    for i in 0..es.len() {
        for j in i + 1..es.len() {
            let ([a, b], [c, dd]) = (es[i], es[j]);
            let shared: Vec<usize> = [a, b].into_iter().filter(|x| [c, dd].contains(x)).collect();
            let meet = match shared[..] {
                [] => segments_meet(&sites[a], &sites[b], &sites[c], &sites[dd]),
                [s] => {
                    let other = |e: [usize; 2]| if e[0] == s { e[1] } else { e[0] };
                    overlap_from_shared_end(&sites[s], &sites[other(es[i])], &sites[other(es[j])])
                }
                _ => unreachable!("edges are listed once"),
            };
            assert!(
                !meet,
                "edges {:?} and {:?} meet other than at a shared end",
                es[i], es[j]
            );
        }
    }
    // no site of the complex in a closed triangle it is not a corner of
    let used: BTreeSet<usize> = du.edges.iter().flatten().copied().collect();
    for (k, t) in du.triangles.iter().enumerate() {
        let corners = t.map(|i| sites[i]);
        for &s in used.iter().filter(|s| !t.contains(s)) {
            assert_eq!(
                in_triangle(&corners, &sites[s]),
                InTriangle::Outside,
                "site {s} lies in triangle {k} {t:?}"
            );
        }
    }
    // the boundary runs along edges of one triangle
    for cycle in &du.boundary {
        for k in 0..cycle.len() {
            let (a, b) = (cycle[k], cycle[(k + 1) % cycle.len()]);
            let e = [a.min(b), a.max(b)];
            assert_eq!(
                on_edge.get(&e).map(Vec::len),
                Some(1),
                "boundary edge {e:?} lies in one triangle"
            );
        }
    }
    let boundary_edges: usize = du.boundary.iter().map(Vec::len).sum();
    assert_eq!(
        boundary_edges,
        on_edge.values().filter(|ts| ts.len() == 1).count(),
        "every edge in one triangle is on the boundary"
    );
    if du.disk {
        assert_eq!(du.boundary.len(), 1, "a disk has one boundary cycle");
        let euler = used.len() as i64 - du.edges.len() as i64 + du.triangles.len() as i64;
        assert_eq!(euler, 1, "a disk has Euler characteristic 1");
    }
    if du.covers_domain {
        let (lo, hi) = (d.domain().min(), d.domain().max());
        assert!(used.iter().all(|&s| d.domain().contains(sites[s])));
        let mut sum = Rational::new();
        for t in &du.triangles {
            sum += area2(&t.map(|i| pts[i].clone()));
        }
        let side = |k: usize| Rational::from(&rpoint(hi)[k] - &rpoint(lo)[k]);
        let box_area2 = side(0) * side(1) * 2u32;
        assert_eq!(sum, box_area2, "a dual covering the domain has its exact area");
    }
}

/// Re-checks the local items of the evidence of a dual that is not embedded.
fn check_evidence(du: &Dual, sites: &[[f64; 2]]) {
    assert!(!du.evidence.is_empty(), "a dual that is not embedded says why");
    assert!(!du.disk && !du.covers_domain);
    let tri = |t: usize| du.triangles[t];
    for e in &du.evidence {
        match e {
            EmbeddingEvidence::CoincidentPoints { first, second } => {
                assert!(first < second && sites[*first] == sites[*second], "{e:?}")
            }
            EmbeddingEvidence::Flat { triangle } => {
                let [a, b, c] = tri(*triangle).map(|i| sites[i]);
                assert_eq!(orient_f(a, b, c), Ordering::Equal, "{e:?}");
            }
            EmbeddingEvidence::NonManifoldEdge { edge, triangles } => {
                assert!(triangles.len() >= 3, "{e:?}");
                assert!(
                    triangles
                        .iter()
                        .all(|&t| tri(t).contains(&edge[0]) && tri(t).contains(&edge[1])),
                    "{e:?}"
                );
            }
            EmbeddingEvidence::LoneEdge { edge } => {
                assert!(
                    !du.triangles
                        .iter()
                        .any(|t| t.contains(&edge[0]) && t.contains(&edge[1])),
                    "{e:?}"
                );
            }
            EmbeddingEvidence::CrossingEdges { first, second } => {
                let p = |i: usize| sites[i];
                let shared: Vec<usize> = first.iter().copied().filter(|x| second.contains(x)).collect();
                let meet = match shared[..] {
                    [] => segments_meet(&p(first[0]), &p(first[1]), &p(second[0]), &p(second[1])),
                    [s] => {
                        let other = |e: &[usize; 2]| if e[0] == s { e[1] } else { e[0] };
                        overlap_from_shared_end(&p(s), &p(other(first)), &p(other(second)))
                    }
                    _ => false,
                };
                assert!(meet, "{e:?}: the edges do not meet other than at a shared end");
            }
            EmbeddingEvidence::Inverted {
                triangle,
                fold: Some(fold),
            } => {
                let third = |t: usize| {
                    tri(t)
                        .into_iter()
                        .find(|i| !fold.edge.contains(i))
                        .expect("a third corner")
                };
                let (a, b) = (sites[fold.edge[0]], sites[fold.edge[1]]);
                let (x, y) = (
                    orient_f(a, b, sites[third(*triangle)]),
                    orient_f(a, b, sites[third(fold.neighbor)]),
                );
                assert!(
                    x != Ordering::Equal && x == y,
                    "{e:?}: the third vertices are not on one side"
                );
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use orphanfree::{Domain, Tensor};

    #[test]
    fn known_duals() {
        // the library's own example: five sites under a uniform metric, an embedded disk
        let sites = vec![[0.2, 0.2], [0.8, 0.25], [0.75, 0.8], [0.25, 0.7], [0.5, 0.45]];
        let metric = MetricField::Uniform(Tensor::new(2.0, 0.5, 1.0).unwrap());
        let d = Diagram::new(Distance::DuWang, Domain::unit(), sites, metric).unwrap();
        assert_eq!(check_diagram(&d), DualVerdict::Embedded);
        // a 3 x 3 grid of sites under the identity: four degenerate vertices, fanned
        let grid: Vec<[f64; 2]> = (0..9).map(|k| [(k % 3) as f64 / 2.0, (k / 3) as f64 / 2.0]).collect();
        let d = Diagram::new(
            Distance::LabelleShewchuk,
            Domain::unit(),
            grid,
            MetricField::Uniform(Tensor::identity()),
        )
        .unwrap();
        let du = dual(&d, &options(&d)).unwrap();
        assert_eq!(du.degenerate.len(), 4);
        assert_eq!(check_diagram(&d), DualVerdict::Embedded);
        assert!(du.covers_domain);
    }

    #[test]
    fn the_embedded_checks_catch_a_fold() {
        // a dual whose triangles are made to fold must fail check_embedded
        let grid: Vec<[f64; 2]> = (0..9).map(|k| [(k % 3) as f64 / 2.0, (k / 3) as f64 / 2.0]).collect();
        let d = Diagram::new(
            Distance::LabelleShewchuk,
            Domain::unit(),
            grid.clone(),
            MetricField::Uniform(Tensor::identity()),
        )
        .unwrap();
        let mut du = dual(&d, &options(&d)).unwrap();
        du.triangles[0].swap(1, 2);
        let folded = std::panic::catch_unwind(|| check_embedded(&d, &du, &grid));
        assert!(folded.is_err(), "a clockwise triangle is caught");
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use arbitrary::Unstructured;

    #[test]
    #[ignore]
    fn time_by_seed() {
        for seed in 0..40 {
            let data = crate::pseudo_random_bytes(seed, 512);
            let Ok(input) = DualInput::arbitrary(&mut Unstructured::new(&data)) else {
                continue;
            };
            let Some(r) = input.resolve() else { continue };
            let start = std::time::Instant::now();
            let du = dual(&r.diagram, &options(&r.diagram)).unwrap();
            println!(
                "seed {seed} {:?} {:?} {} sites: {:?} {:.3}s leaves {} absence {}",
                r.distance,
                r.metric,
                r.sites.len(),
                du.verdict,
                start.elapsed().as_secs_f64(),
                du.stats.leaves,
                du.stats.absence_cells
            );
        }
    }
}

/// The slowest input of the recorded `dual` run (17 s there, `fuzz/README.md`): 18 sites,
/// 16 of them on the boundary, under Du/Wang with a piecewise-linear metric whose vertex
/// tensors jump by `2^30`. The certificate stops at its 400-cell budget in 0.06 s; the
/// absences take seconds, in the exclusion tests of the many sites alive per leaf.
/// `cargo test --release --lib slow_unit -- --ignored --nocapture` prints both times.
#[cfg(test)]
mod slow {
    use super::*;
    use orphanfree::{PiecewiseLinear, Tensor};

    #[test]
    #[ignore]
    fn slow_unit() {
        let t = |a, b, c| Tensor::new(a, b, c).unwrap();
        let sites = vec![
            [0.0, 0.0],
            [0.25, 0.0],
            [0.5, 0.0],
            [0.75, 0.0],
            [1.0, 0.0],
            [1.0, 0.25],
            [1.0, 0.5],
            [1.0, 0.75],
            [1.0, 1.0],
            [0.75, 1.0],
            [0.5, 1.0],
            [0.25, 1.0],
            [0.0, 1.0],
            [0.0, 0.75],
            [0.0, 0.5],
            [0.0, 0.25],
            [0.3125, 0.0],
            [0.9375, 0.375],
        ];
        let tensors = vec![
            t(1.0, 0.53125, 1.0),
            t(1.0, 0.0, 1.0),
            t(1.00390625, 0.0, 1.0),
            t(1073741824.0, 0.0, 1073741824.0),
            t(1.0, 0.0, 1.0),
            t(1.0, 0.0, 1.0),
            t(1.0, 0.0, 1.0),
            t(1.2538909912109375, 1.1197727408768876, 1.0),
            t(1.0, 0.0, 1.0),
        ];
        let d = Diagram::new(
            Distance::DuWang,
            Domain::unit(),
            sites,
            MetricField::PiecewiseLinear(PiecewiseLinear::new(crate::diagram::grid_mesh_2x2(), tensors).unwrap()),
        )
        .unwrap();
        let start = std::time::Instant::now();
        let c = orphanfree::certify::certify(&d, &CertifyOptions::default().max_depth(MAX_DEPTH).max_cells(CELLS));
        println!(
            "certify: {:?} {} cells {:?} in {:.2}s",
            c.verdict,
            c.stats.cells,
            c.stats.exhausted,
            start.elapsed().as_secs_f64()
        );
        let start = std::time::Instant::now();
        let du = dual(&d, &options(&d)).unwrap();
        println!(
            "dual: {:?} leaves {} absence cells {} vertices {} in {:.2}s",
            du.verdict,
            du.stats.leaves,
            du.stats.absence_cells,
            du.stats.vertices,
            start.elapsed().as_secs_f64()
        );
    }
}
