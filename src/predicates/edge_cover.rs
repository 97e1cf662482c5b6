//! Closure semantics along an edge between piecewise-constant Du/Wang elements.
//!
//! A point in the relative interior of a mesh edge lies in the closures of the adjacent
//! elements only, and belongs to `R_v` when `v` is nearest under *either* tensor. For a
//! piece `[lo, hi]` of the segment `[v, q]` running along such an edge, [`edge_cover`]
//! decides exactly whether `[lo, hi] ⊆ G_1 ∪ G_2 ∪ ...`, where `G_T` is the set of
//! parameters at which `v` is nearest under the tensor of element `T`. On a
//! constant-tensor element every `g_vw` is affine in `t`, so each `G_T` is a closed
//! interval with rational ends. This is a rare, degenerate configuration: it is decided
//! in exact arithmetic only.

use super::{dw_quadratic_exact, param_exact, AlongTensor, ParamSource};
use rug::Rational;
use std::cmp::Ordering;

/// Whether a piece of `[v, q]` along an edge stays in the closed region of `v`.
#[derive(Clone, Debug, PartialEq)]
pub enum EdgeCover {
    /// At every parameter of the piece `v` is nearest under some adjacent tensor (ties
    /// count: regions are closed).
    Covered,
    /// At this exact parameter, strictly inside the piece, some competitor is strictly
    /// closer than `v` under every adjacent tensor.
    Leaves(Rational),
}

/// Decides a piece `[lo, hi]` (`lo < hi`) of `[v, q]` lying along an edge whose adjacent
/// elements have the constant tensors `tensors` (each [`AlongTensor`] must be
/// constant): [`EdgeCover::Covered`] when, at every parameter, `v` is at least as close
/// as every site of `competitors` under at least one of the tensors.
pub fn edge_cover(
    v: [f64; 2],
    q: [f64; 2],
    competitors: &[[f64; 2]],
    tensors: &[AlongTensor],
    lo: &ParamSource,
    hi: &ParamSource,
) -> EdgeCover {
    let (lo, hi) = (param_exact(v, q, lo), param_exact(v, q, hi));
    let mut good: Vec<(Rational, Rational)> = tensors
        .iter()
        .filter_map(|t| nearest_interval(v, q, competitors, t, &lo, &hi))
        .collect();
    match uncovered(&lo, &hi, &mut good) {
        None => EdgeCover::Covered,
        Some(t) => EdgeCover::Leaves(t),
    }
}

/// `G_T ∩ [lo, hi]` as a closed interval, `None` when empty: where `v` is at least as
/// close as every competitor under the constant tensor `tensor`.
fn nearest_interval(
    v: [f64; 2],
    q: [f64; 2],
    competitors: &[[f64; 2]],
    tensor: &AlongTensor,
    lo: &Rational,
    hi: &Rational,
) -> Option<(Rational, Rational)> {
    assert!(
        tensor.is_constant(),
        "edge pieces lie between constant-tensor elements: this is a bug in orphanfree"
    );
    let (mut a, mut b) = (lo.clone(), hi.clone());
    for &w in competitors {
        // h(t) = c + b t on a constant-tensor element
        let h = dw_quadratic_exact(v, q, w, tensor);
        let (slope, c) = (h.b.0, h.c.0);
        match slope.cmp0() {
            Ordering::Equal => {
                if c < 0 {
                    return None;
                }
            }
            Ordering::Greater => {
                let root = (-c) / slope;
                if root > a {
                    a = root;
                }
            }
            Ordering::Less => {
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
