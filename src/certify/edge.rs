//! Segments running along an edge between piecewise-constant Du/Wang elements.
//!
//! A point in the relative interior of such an edge lies in the closures of the two
//! adjacent elements only, and belongs to `R_v` when `v` is nearest under *either*
//! tensor (closure semantics). Per-element checks would be too strict there, so this
//! module decides `[lo, hi] ⊆ G_1 ∪ G_2` exactly, where `G_T` is the set of parameters at
//! which `v` is nearest under the tensor of `T`. On a piecewise-constant element every
//! `g_vw` is affine in `t`, so each `G_T` is a closed interval with rational ends.
//! This is a rare, degenerate configuration: it is decided in exact arithmetic only.

use super::witness::{candidates, verify_witness, Witness};
use crate::arith::Sign;
use crate::diagram::Diagram;
use crate::metric::MetricField;
use crate::predicates::{
    dw_quadratic_exact, dw_sign_at, param_exact, AlongSource, AlongTensor, ParamSource, ParamValue,
};
use rug::Rational;

/// A piece of `[v, q]` lying along an edge of `triangle`.
pub(crate) struct EdgePiece {
    pub triangle: usize,
    pub lo: ParamSource,
    pub hi: ParamSource,
}

/// `G_T ∩ [lo, hi]` as a closed interval, `None` when empty.
fn good_interval(
    diagram: &Diagram,
    v: usize,
    q: [f64; 2],
    competitors: &[usize],
    tensor: &AlongTensor,
    lo: &Rational,
    hi: &Rational,
) -> Option<(Rational, Rational)> {
    let vp = diagram.sites()[v];
    let (mut a, mut b) = (lo.clone(), hi.clone());
    for &w in competitors {
        // h(t) = c + b t on a constant-tensor element
        let h = dw_quadratic_exact(vp, q, diagram.sites()[w], tensor);
        let (slope, c) = (h.b.0, h.c.0);
        match slope.cmp0() {
            std::cmp::Ordering::Equal => {
                if c < 0 {
                    return None;
                }
            }
            std::cmp::Ordering::Greater => {
                let root = (-c) / slope;
                if root > a {
                    a = root;
                }
            }
            std::cmp::Ordering::Less => {
                let root = (-c) / slope;
                if root < b {
                    b = root;
                }
            }
        }
        if a > b {
            return None;
        }
    }
    Some((a, b))
}

/// A parameter strictly inside `(lo, hi)` covered by none of `good`, if any.
fn uncovered(lo: &Rational, hi: &Rational, good: &mut [(Rational, Rational)]) -> Option<Rational> {
    good.sort();
    let mut reach = lo.clone();
    let mut reach_covered = false;
    for (a, b) in good.iter() {
        if *a > reach || (*a == reach && !reach_covered && *a > *lo) {
            // gap (reach, a); when reach == lo and lo is uncovered, (lo, a) too
            if *a > reach {
                return Some(Rational::from(&reach + a) / 2u32);
            }
        }
        if *b > reach || !reach_covered {
            if *b >= reach {
                reach = b.clone();
            }
            reach_covered = true;
        }
    }
    (reach < *hi).then(|| Rational::from(&reach + hi) / 2u32)
}

/// Decides the edge pieces of `[v, q]` with closure semantics; a verified witness if
/// the segment leaves `R_v` on one of them.
pub(crate) fn edge_pieces_leave(
    diagram: &Diagram,
    v: usize,
    q: [f64; 2],
    competitors: &[usize],
    pieces: &[EdgePiece],
) -> Option<Witness> {
    let MetricField::PiecewiseConstant(field) = diagram.metric() else {
        return None;
    };
    let vp = diagram.sites()[v];
    let mut groups: Vec<(Rational, Rational, Vec<usize>)> = Vec::new();
    for p in pieces {
        let (lo, hi) = (param_exact(vp, q, &p.lo), param_exact(vp, q, &p.hi));
        match groups.iter_mut().find(|g| g.0 == lo && g.1 == hi) {
            Some(g) => g.2.push(p.triangle),
            None => groups.push((lo, hi, vec![p.triangle])),
        }
    }
    for (lo, hi, triangles) in groups {
        let tensors: Vec<AlongTensor> = triangles
            .iter()
            .map(|&t| AlongTensor::new(AlongSource::Constant(*field.tensor(t))))
            .collect();
        let mut good: Vec<(Rational, Rational)> = tensors
            .iter()
            .filter_map(|t| good_interval(diagram, v, q, competitors, t, &lo, &hi))
            .collect();
        let Some(gap) = uncovered(&lo, &hi, &mut good) else {
            continue;
        };
        let gap_value = ParamValue::Rational(gap.clone());
        let competitor = *competitors
            .iter()
            .find(|&&w| dw_sign_at(vp, q, diagram.sites()[w], &tensors[0], &gap_value) == Sign::Negative)
            .expect("an uncovered parameter has a closer site: this is a bug in orphanfree");
        let mut witness = Witness {
            site: v,
            point: q,
            t: gap.to_f64(),
            t_exact: None,
            competitor,
        };
        for t in candidates(gap.to_f64(), gap.to_f64()) {
            witness.t = t;
            if verify_witness(diagram, &witness) {
                return Some(witness);
            }
        }
        witness.t = gap.to_f64();
        witness.t_exact = Some(gap);
        return Some(witness);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i32, d: u32) -> Rational {
        Rational::from((n, d))
    }

    #[test]
    fn union_of_touching_intervals_covers() {
        let mut good = vec![(r(0, 1), r(1, 2)), (r(1, 2), r(1, 1))];
        assert_eq!(uncovered(&r(0, 1), &r(1, 1), &mut good), None);
    }

    #[test]
    fn gap_between_intervals_is_found_inside_it() {
        let mut good = vec![(r(0, 1), r(1, 4)), (r(3, 4), r(1, 1))];
        let g = uncovered(&r(0, 1), &r(1, 1), &mut good).unwrap();
        assert!(g > r(1, 4) && g < r(3, 4));
    }

    #[test]
    fn uncovered_ends_are_found() {
        let mut good = vec![(r(1, 4), r(3, 4))];
        let g = uncovered(&r(0, 1), &r(1, 1), &mut good).unwrap();
        assert!(g < r(1, 4) || g > r(3, 4));
        let mut none: Vec<(Rational, Rational)> = vec![];
        let g = uncovered(&r(0, 1), &r(1, 1), &mut none).unwrap();
        assert!(g > r(0, 1) && g < r(1, 1));
    }
}
