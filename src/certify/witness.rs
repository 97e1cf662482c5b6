//! Witnesses: exact, re-checkable proofs that a region is not star-shaped from its site.

use rug::Rational;

/// A proof that the segment from site `site` to `point` leaves the closed region of
/// `site`: `point` is owned by `site` (it is among its nearest sites), and
/// `p = site + t (point - site)` is strictly closer to `competitor` than to `site`
/// (under every tensor that applies at `p`).
///
/// `t` is an `f64` and the claim holds for that exact value, so anyone can re-check it
/// with exact rational arithmetic. In the rare case where the segment leaves the region
/// only on an interval too short to contain an `f64`, `t_exact` holds the exact rational
/// parameter that was verified and `t` its nearest `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct Witness {
    /// The site `v` whose region the segment leaves.
    pub site: usize,
    /// The sample `q`, owned by `v`.
    pub point: [f64; 2],
    /// The parameter of the violating point on `[v, q]`.
    pub t: f64,
    /// The exact parameter when no `f64` works (see above).
    pub t_exact: Option<Rational>,
    /// A site strictly closer than `v` at the violating point.
    pub competitor: usize,
}

impl Witness {
    /// The violating point `v + t (q - v)`, rounded to `f64` (for display only: the
    /// witness is about the exact point).
    pub fn violating_point(&self, site_position: [f64; 2]) -> [f64; 2] {
        let [vx, vy] = site_position;
        [vx + self.t * (self.point[0] - vx), vy + self.t * (self.point[1] - vy)]
    }
}
