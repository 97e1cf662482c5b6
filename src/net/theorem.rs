//! The paper's thresholds, computed as certified roots of the proofs' bounds, and
//! whether Theorem 1 (Du/Wang) or Theorem 2 (Labelle/Shewchuk) applies to a diagram.
//!
//! How the thresholds are computed is documented on [`threshold`], and what the
//! theorems need on [`TheoremCheck`].

use super::check::{check_packing, Packing};
use super::sigma::{sigma_lower, sigma_upper, SigmaSamples};
use crate::arith::{round_up, Exact, Scalar};
use crate::error::InputError;
use crate::{Diagram, Distance};
use rug::Rational;
use std::sync::OnceLock;

/// `f_DW(x) = 1 / (2 (1 + x)^2) - (2 x^2 + 4 x)`, exactly.
fn dw_margin(x: &Rational) -> Rational {
    let one_plus = Rational::from(x + 1u32);
    let beta = Rational::from(1u32) / (Rational::from(&one_plus * &one_plus) * 2u32);
    let alpha = Rational::from(x * x) * 2u32 + Rational::from(x * 4u32);
    beta - alpha
}

/// `g^2 + 2 g` and `k` for the Labelle/Shewchuk bounds, exactly (`x < 1`).
fn ls_parts(x: &Rational) -> (Rational, Rational) {
    let k = Rational::from(x + 1u32) / Rational::from(1u32 - x);
    let g = x * Rational::from(&k + 1u32);
    let g2 = Rational::from(&g * &g) + Rational::from(&g * 2u32);
    (g2, k)
}

/// `f_LS(x) = (1 / k^2 - g^2 - 2 g) / 2 - g^2 - 2 g`, exactly.
fn ls_margin(x: &Rational) -> Rational {
    let (g2, k) = ls_parts(x);
    let inv_k2 = Rational::from(1u32) / Rational::from(&k * &k);
    (inv_k2 - &g2) / 2u32 - g2
}

/// The largest `f64` `t` in `[lo, hi)` with `f(t) > 0`, for `f` decreasing with
/// `f(lo) > 0 >= f(hi)` (both checked exactly; panics otherwise, a bug).
fn certified_root(f: impl Fn(&Rational) -> Rational, mut lo: f64, mut hi: f64) -> f64 {
    let positive = |x: f64| f(&Exact::from_f64(x).0).cmp0() == std::cmp::Ordering::Greater;
    assert!(
        positive(lo) && !positive(hi),
        "threshold bracket: this is a bug in orphanfree"
    );
    loop {
        let mid = lo + (hi - lo) / 2.0;
        if mid <= lo || mid >= hi {
            return lo;
        }
        if positive(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// The Du/Wang threshold of Theorem 1: the largest `f64` below the root 0.0986841... of
/// `1 / (2 (1 + x)^2) - 2 x^2 - 4 x` (see [`threshold`]). Computed once.
///
/// ```
/// let t = orphanfree::net::dw_threshold();
/// assert!(t > 0.09868 && t < 0.0986842);
/// ```
pub fn dw_threshold() -> f64 {
    static T: OnceLock<f64> = OnceLock::new();
    *T.get_or_init(|| certified_root(dw_margin, 0.0, 0.5))
}

/// The Labelle/Shewchuk threshold of Theorem 2: the largest `f64` below the root
/// 0.0584566... of `(1/k^2 - g^2 - 2g)/2 - g^2 - 2g`, `k = (1+x)/(1-x)`, `g = x(1+k)`.
///
/// ```
/// let t = orphanfree::net::ls_threshold();
/// assert!(t > 0.0584 && t < 0.0584567);
/// ```
pub fn ls_threshold() -> f64 {
    static T: OnceLock<f64> = OnceLock::new();
    *T.get_or_init(|| certified_root(ls_margin, 0.0, 0.5))
}

/// The threshold of the theorem for a distance kind.
///
/// With `x = eps * sigma`, each proof ends with `beta - alpha > 0` for a lower bound of
/// `beta` and an upper bound of `alpha` (Canas and Gortler, "Orphan-Free Anisotropic
/// Voronoi Diagrams"; two slips of the printed proofs are corrected here):
///
/// - Du/Wang (Lemmas 4 and 5): `f_DW(x) = 1 / (2 (1 + x)^2) - (2 x^2 + 4 x)`. The printed
///   proof omits the parentheses around `2 x^2 + 4 x`; as printed the expression has no
///   root in `(0, 0.5)`.
/// - Labelle/Shewchuk (Lemmas 6 and 7): with `k = (1 + x) / (1 - x)` and
///   `g = x (1 + k)`, `f_LS(x) = (1 / k^2 - g^2 - 2 g) / 2 - g^2 - 2 g`. The printed
///   `beta` lemma has `k^2` where its derivation (`eps^2 / k^2 <= ...`) gives `1 / k^2`;
///   with `k^2` the root would be about 0.1010.
///
/// Both are strictly decreasing on `[0, 1)` (`f_DW' = -1/(1+x)^3 - 4x - 4 < 0`; in
/// `f_LS`, `1/k^2` decreases and `g` increases with `x`) and positive at 0. The
/// threshold returned is the largest `f64` `t` with `f(t) > 0`, found by bisection over
/// `f64` values with every sign decided in exact rational arithmetic: `f(t) > 0` and
/// `f(next_up(t)) <= 0` are both verified exactly. By monotonicity every
/// `x <= t` has `f(x) > 0`, so `eps * sigma <= t` makes the proof's final inequality
/// strict, and `t` is a rigorous lower bound of the root.
pub fn threshold(distance: Distance) -> f64 {
    match distance {
        Distance::DuWang => dw_threshold(),
        Distance::LabelleShewchuk => ls_threshold(),
    }
}

/// Whether Theorem 1 (Du/Wang) or Theorem 2 (Labelle/Shewchuk) proves a diagram
/// orphan-free (indeed every region star-shaped from its site).
///
/// # What the theorems need
///
/// Read from the statements and proofs (paper, sections 3 and 4):
///
/// 1. A continuous metric `Q` (so sigma is finite; a piecewise-constant field with a
///    jump has sigma = infinity). [`super::sigma_upper`] returns `None` for fields
///    without a finite bound.
/// 2. The sites form an asymmetric eps-net over the **whole domain** with one `eps`:
///    the cover `min_v D(v, p) <= eps` for every point `p` of the domain, and the
///    packing at that same `eps`. [`TheoremCheck`] decides the packing exactly; the
///    cover is the caller's claim: `eps` must be a rigorous upper bound of the
///    whole-domain cover radius (from the certificate), not a sampled one.
/// 3. sigma is the maximum variation over the domain, and the proofs move along
///    segments between domain points, so the domain must be convex (an axis-aligned
///    box here) and compact.
/// 4. `eps * sigma <= threshold` with both factors upper bounds: the condition is
///    monotone, so over-estimates are safe.
///
/// Nothing else (no dimension, no bound on the number of sites) is assumed. What the
/// proofs show is stronger than orphan-freedom: every region is star-shaped from its
/// site.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TheoremCheck {
    /// The distance kind (which theorem).
    pub distance: Distance,
    /// The `eps` the caller vouches for as a whole-domain cover bound (`+inf` when
    /// that bound overflowed).
    pub eps: f64,
    /// The packing half of the net property at `eps`, decided exactly (the cover half
    /// is the caller's claim about `eps`).
    pub is_net: bool,
    /// The exact packing verdict (the violating pair when `is_net` is false).
    pub packing: Packing,
    /// A sampled lower estimate of sigma (context only; never used to decide).
    pub sigma_lower: f64,
    /// A rigorous upper bound of sigma, if the metric has one.
    pub sigma_upper: Option<f64>,
    /// `eps * sigma_upper`, rounded up.
    pub product: Option<f64>,
    /// The theorem's threshold ([`threshold`]).
    pub threshold: f64,
    /// `is_net`, `sigma_upper` known and `eps * sigma_upper <= threshold` (decided
    /// exactly on the product of the two `f64` values).
    pub theorem_applies: bool,
}

impl TheoremCheck {
    /// Checks the theorem for `diagram`, given `eps` (a rigorous upper bound of the
    /// whole-domain cover radius, supplied by the caller) and bounds on sigma. An
    /// infinite `eps` (a cover bound that overflowed: no finite bound) is a result, not
    /// an error: the theorem does not apply, `product` is infinite when sigma has a
    /// bound, and the packing is decided at `+inf` ([`check_packing`]). Errors on a NaN
    /// `eps`. Cost: one exact packing check.
    ///
    /// ```
    /// use orphanfree::net::{Candidates, NetBuilder, StopAt, TheoremCheck};
    /// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
    /// let metric = MetricField::Uniform(Tensor::identity());
    /// let net = NetBuilder::new(Distance::LabelleShewchuk, Domain::unit(), &metric)
    ///     .candidates(Candidates::PerAxis(40)).stop(StopAt::Count(30)).build()?;
    /// let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), net.sites.clone(), metric)?;
    /// // pretend the certificate bounded the whole-domain cover radius by net.eps
    /// let check = TheoremCheck::new(&d, net.eps, 0.0, Some(0.0))?;
    /// assert!(check.is_net && check.theorem_applies);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(diagram: &Diagram, eps: f64, sigma_lower: f64, sigma_upper: Option<f64>) -> Result<Self, InputError> {
        if eps.is_nan() {
            return Err(InputError::NonFinite { item: "eps".into() });
        }
        let packing = check_packing(diagram, eps)?;
        let threshold = threshold(diagram.distance());
        let exact_product = sigma_upper
            .filter(|s| s.is_finite() && eps.is_finite())
            .map(|s| Rational::from(&Exact::from_f64(eps).0 * &Exact::from_f64(s).0));
        let product = match (&exact_product, sigma_upper) {
            (Some(p), _) => Some(round_up(p)),
            (None, Some(_)) => Some(f64::INFINITY),
            (None, None) => None,
        };
        let small = exact_product.is_some_and(|p| p <= Exact::from_f64(threshold).0);
        Ok(TheoremCheck {
            distance: diagram.distance(),
            eps,
            is_net: packing.holds(),
            packing,
            sigma_lower,
            sigma_upper,
            product,
            threshold,
            theorem_applies: packing.holds() && small,
        })
    }

    /// [`TheoremCheck::new`] with sigma computed here: [`sigma_lower`] with the
    /// default samples (0 when sigma is undefined) and [`sigma_upper`].
    pub fn compute(diagram: &Diagram, eps: f64) -> Result<Self, InputError> {
        let metric = diagram.metric();
        let lower = sigma_lower(metric, diagram.domain(), &SigmaSamples::default()).unwrap_or(0.0);
        TheoremCheck::new(diagram, eps, lower, sigma_upper(metric))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_are_certified_brackets() {
        for (f, t) in [
            (dw_margin as fn(&Rational) -> Rational, dw_threshold()),
            (ls_margin, ls_threshold()),
        ] {
            assert!(f(&Exact::from_f64(t).0) > 0);
            assert!(f(&Exact::from_f64(t.next_up()).0) <= 0);
        }
    }

    /// With `k^2` in place of `1 / k^2` (as printed in the paper's beta lemma) the LS
    /// root would be about 0.1010, not 0.0584.
    #[test]
    fn printed_ls_slip_gives_0_1010() {
        let slip = |x: &Rational| {
            let (g2, k) = ls_parts(x);
            (Rational::from(&k * &k) - &g2) / 2u32 - g2
        };
        let root = certified_root(slip, 0.0, 0.5);
        assert!((0.1010..0.1011).contains(&root), "{root}");
    }

    /// As printed, `1 / (2 (1 + x)^2) - 2 x^2 + 4 x` (no parentheses) stays positive on
    /// `(0, 0.5]`: it would prove the DW theorem for every `eps * sigma` up to 0.5.
    #[test]
    fn printed_dw_slip_has_no_root_below_one_half() {
        let printed = |x: &Rational| {
            let one_plus = Rational::from(x + 1u32);
            Rational::from(1u32) / (Rational::from(&one_plus * &one_plus) * 2u32) - Rational::from(x * x) * 2u32
                + Rational::from(x * 4u32)
        };
        for k in 1..=50 {
            assert!(printed(&Rational::from((k, 100))) > 0);
        }
    }
}
