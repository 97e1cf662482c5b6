//! The static filter for the distance comparison at a point, the hottest predicate: the
//! cascade's first stage, [`Stage::Static`](crate::internals::Stage::Static).
//!
//! # Derivation
//!
//! [`forms::gap_per_site`] with plain tensors (and [`forms::gap_shared`]) computes
//! `g = D_w - D_v`, `D = a x^2 + 2 b x y + c y^2`, `x = p_x - s_x`, `y = p_y - s_y`, in the
//! order `((a (x x) + 2 (b (x y))) + c (y y))`. In floating point each difference is
//! `x (1 + d)`; each term then carries at most 4 rounding factors `(1 + d)`, `|d| <= u`
//! (`u = 2^-53`), the two sums inside `D` add 2 and the final difference 1: every
//! monomial carries at most 7 factors, so without underflow
//!
//! ```text
//! |g_computed - g| <= gamma_7 (P_w + P_v),   P = a x^2 + 2 |b x y| + c y^2   (exact x, y).
//! ```
//!
//! Since `2 |b x y| <= |b| (x^2 + y^2)`, `P <= M (x^2 + y^2)` with `M >= max(a, c) + |b|`
//! ([`static_magnitude`], rounded up). The computed `s = x^2 + y^2` satisfies
//! `x^2 + y^2 <= s (1 - u)^-4`, and the bound's own two roundings cost `(1 - u)^-2` more;
//! `gamma_7 (1 - u)^-6 <= 7u (1 + 14u) < 8u (1 - u)`, so `8u (M_w s_w + M_v s_v)`, computed
//! in floating point, bounds the rounding error.
//!
//! Underflow: a product that underflows errs by at most `2^-1075`, and is afterwards
//! multiplied by at most a tensor entry (at most [`MAX_STATIC_ENTRY`] `= 2^240` in
//! magnitude) and by 2; the at most 6 such products and the bound's own underflows
//! contribute less than `2^-830`, which the absolute term [`ABSOLUTE_SLACK`] `= 2^-820`
//! covers. Overflow produces an infinite bound or a NaN value, and both fail the test.

use super::forms;
use crate::arith::{Sign, UNIT_ROUNDOFF};
use crate::metric::{ScaledTensor, Tensor};

pub use crate::metric::{static_magnitude, MAX_STATIC_ENTRY};

/// The relative coefficient `8u = 2^-50`.
pub const RELATIVE_COEFFICIENT: f64 = 8.0 * UNIT_ROUNDOFF;

/// The absolute term covering underflow, `2^-820`.
pub const ABSOLUTE_SLACK: f64 = f64::from_bits((1023 - 820) << 52);

#[inline(always)]
fn norm2(p: [f64; 2], s: [f64; 2]) -> f64 {
    let (x, y) = (p[0] - s[0], p[1] - s[1]);
    x * x + y * y
}

#[inline(always)]
fn certain(g: f64, bound: f64) -> Option<Sign> {
    if g > bound {
        Some(Sign::Positive)
    } else if g < -bound {
        Some(Sign::Negative)
    } else {
        None
    }
}

/// The sign of `g_vw(p)` with plain per-site tensors, if the static bound certifies it.
/// `mv`, `mw` are the tensors' [`static_magnitude`]s.
#[inline(always)]
pub fn gap_per_site(p: [f64; 2], v: [f64; 2], tv: &Tensor, mv: f64, w: [f64; 2], tw: &Tensor, mw: f64) -> Option<Sign> {
    let g: f64 = forms::gap_per_site(&p, &v, &ScaledTensor::plain(tv), &w, &ScaledTensor::plain(tw));
    let bound = RELATIVE_COEFFICIENT * (mw * norm2(p, w) + mv * norm2(p, v)) + ABSOLUTE_SLACK;
    certain(g, bound)
}

/// The sign of `g_vw(p)` with one plain tensor of [`static_magnitude`] `m` for both.
#[inline(always)]
pub fn gap_shared(p: [f64; 2], v: [f64; 2], w: [f64; 2], t: &Tensor, m: f64) -> Option<Sign> {
    let g: f64 = forms::gap_shared(&p, &v, &w, &ScaledTensor::plain(t));
    let bound = RELATIVE_COEFFICIENT * (m * (norm2(p, w) + norm2(p, v))) + ABSOLUTE_SLACK;
    certain(g, bound)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_match_their_derivation() {
        assert_eq!(MAX_STATIC_ENTRY, 2f64.powi(240));
        assert_eq!(RELATIVE_COEFFICIENT, 2f64.powi(-50));
        assert_eq!(ABSOLUTE_SLACK, 2f64.powi(-820));
        // gamma_7 (1 - u)^-6 < 8u (1 - u)
        let u = UNIT_ROUNDOFF;
        let gamma7 = 7.0 * u / (1.0 - 7.0 * u);
        assert!(gamma7 / (1.0 - u).powi(6) < RELATIVE_COEFFICIENT * (1.0 - u));
        // underflow: 6 products, each off by 2^-1075, times (2 * 2^240 + 1), plus the
        // bound's own (2 * 2^240 * 2^-1075 each)
        let underflow =
            6.0 * 2f64.powi(-1075) * (2.0 * MAX_STATIC_ENTRY + 1.0) + 8.0 * MAX_STATIC_ENTRY * 2f64.powi(-1075);
        assert!(underflow < 2f64.powi(-830) && 2f64.powi(-830) < ABSOLUTE_SLACK);
    }

    #[test]
    fn huge_entries_opt_out() {
        assert!(static_magnitude(&Tensor::new(1e80, 0.0, 1.0).unwrap()).is_none());
        assert_eq!(
            static_magnitude(&Tensor::new(4.0, -1.0, 2.0).unwrap()),
            Some(5f64.next_up())
        );
    }
}
