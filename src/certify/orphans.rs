//! Proofs of actual orphans from the certificate's cells (`docs/certificate.md`, section 9).
//!
//! `R_v` is contained in the union of the closed leaf cells where `v` is a candidate
//! (everywhere else some site is proven strictly closer). A path inside `R_v` therefore
//! moves through such cells, from one to another across a shared point, and stays in one
//! connected component of them. A cell of a component that does not contain `v` holds a
//! point exactly verified to lie in `R_v`: then that point cannot be joined to `v` inside
//! `R_v`, and `R_v` is disconnected. That is an orphan.

use super::probe::Probe;

/// A proven orphan: a piece of `R_site` cut off from `site`.
#[derive(Clone, Debug, PartialEq)]
pub struct Orphan {
    /// The site whose region is disconnected.
    pub site: usize,
    /// A point exactly verified to lie in `R_site`, in the cut-off piece.
    pub point: [f64; 2],
    /// The approximate area of the piece.
    pub area: f64,
}

/// A leaf cell and the sites that can be nearest in it.
#[derive(Clone, Debug)]
pub(crate) struct Leaf {
    pub lo: [f64; 2],
    pub hi: [f64; 2],
    pub kept: Vec<usize>,
}

/// A closed box.
pub(crate) type Bounds = ([f64; 2], [f64; 2]);

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Connected components of closed boxes (touching at a point counts), as a component
/// index per box.
pub(crate) fn components(boxes: &[Bounds]) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..boxes.len()).collect();
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0[0].total_cmp(&boxes[b].0[0]));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].0[0] > boxes[i].1[0] {
                break;
            }
            if boxes[j].0[1] <= boxes[i].1[1] && boxes[i].0[1] <= boxes[j].1[1] {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                parent[a] = b;
            }
        }
    }
    (0..boxes.len()).map(|i| find(&mut parent, i)).collect()
}

/// Whether two closed boxes meet (touching at a point counts).
pub(crate) fn meet(a: &Bounds, b: &Bounds) -> bool {
    (0..2).all(|k| a.0[k] <= b.1[k] && b.0[k] <= a.1[k])
}

fn contains(b: &Bounds, p: [f64; 2]) -> bool {
    meet(b, &(p, p))
}

fn area(b: &Bounds) -> f64 {
    (b.1[0] - b.0[0]) * (b.1[1] - b.0[1])
}

/// The orphans of site `v` provable from `leaves`: one per cut-off component with an
/// exactly verified point, leaving out the components that touch a box of `fence` (the
/// cells around a window whose refinement `leaves` does not include). The area counts
/// cells where `v` is the only candidate fully and shared cells by half (an estimate).
pub(crate) fn orphans_of(probe: &Probe<'_>, v: usize, leaves: &[Leaf], fence: &[Bounds]) -> Vec<Orphan> {
    let diagram = probe.work;
    let mine: Vec<&Leaf> = leaves.iter().filter(|l| l.kept.contains(&v)).collect();
    let boxes: Vec<Bounds> = mine.iter().map(|l| (l.lo, l.hi)).collect();
    let comp = components(&boxes);
    let site = diagram.sites()[v];
    let home: Vec<usize> = (0..boxes.len())
        .filter(|&i| contains(&boxes[i], site))
        .map(|i| comp[i])
        .collect();
    let mut roots: Vec<usize> = comp.clone();
    roots.sort_unstable();
    roots.dedup();
    let mut out = Vec::new();
    for root in roots.into_iter().filter(|r| !home.contains(r)) {
        let members: Vec<usize> = (0..boxes.len()).filter(|&i| comp[i] == root).collect();
        if members.iter().any(|&i| fence.iter().any(|f| meet(&boxes[i], f))) {
            continue;
        }
        let estimate: f64 = members
            .iter()
            .map(|&i| {
                if mine[i].kept.len() == 1 {
                    area(&boxes[i])
                } else {
                    0.5 * area(&boxes[i])
                }
            })
            .sum();
        // a point of R_v in the piece: try sole-candidate cells first
        let mut order = members.clone();
        order.sort_by_key(|&i| mine[i].kept.len());
        let point = order.iter().find_map(|&i| {
            let c = [
                0.5 * boxes[i].0[0] + 0.5 * boxes[i].1[0],
                0.5 * boxes[i].0[1] + 0.5 * boxes[i].1[1],
            ];
            // the snapped point may leave the box only by rounding, and stays in the
            // component's closed cells only if it stays in the box: require both
            probe
                .point(c)
                .filter(|&q| contains(&boxes[i], q) && diagram.nearest_unchecked(q).contains(&v))
        });
        if let Some(point) = point {
            let point = probe.scale.to_input(point);
            assert!(
                probe.input.nearest_unchecked(point).contains(&v),
                "an orphan point failed exact re-verification on the input diagram: this is a bug in orphanfree"
            );
            out.push(Orphan {
                site: v,
                point,
                area: probe.scale.area_to_input(estimate),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touching_boxes_join_and_separated_ones_do_not() {
        let boxes = vec![
            ([0.0, 0.0], [1.0, 1.0]),
            ([1.0, 1.0], [2.0, 2.0]), // touches the first at a corner
            ([3.0, 0.0], [4.0, 1.0]),
            ([2.0, 2.0 + 1e-12], [3.0, 3.0]), // just above the second
        ];
        let c = components(&boxes);
        assert_eq!(c[0], c[1]);
        assert_ne!(c[0], c[2]);
        assert_ne!(c[1], c[3]);
    }
}
