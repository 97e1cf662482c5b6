//! Centred forms: rigorous enclosures of quadratics in the point `p` over a box.
//!
//! Every quantity the certificate bounds is a quadratic in `p` (for Labelle/Shewchuk and
//! for a uniform Du/Wang metric). Written around the box centre `c`, with `p = c + δ`,
//! a quadratic is exactly `k0 + k1·δ + δ^T K2 δ`; enclosing it term by term over
//! `|δx| <= hx`, `|δy| <= hy` loses only second-order terms, unlike a naive interval
//! evaluation of `(p - v)^T Q (p - v)`, whose overestimate is first-order in the box size.

use crate::arith::{step_down, step_down_finite, step_up, step_up_finite, Interval, Scalar};

/// `f(c + δ) = k0 + k1·δ + δ^T K2 δ`, with `K2 = [[k2[0], k2[1]], [k2[1], k2[2]]]` and
/// every coefficient an interval enclosing the exact one.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Centered {
    k0: Interval,
    k1: [Interval; 2],
    k2: [Interval; 3],
}

impl Centered {
    /// `k0 + k1·δ + δ^T K2 δ` from its coefficients.
    pub fn new(k0: Interval, k1: [Interval; 2], k2: [Interval; 3]) -> Centered {
        Centered { k0, k1, k2 }
    }

    /// The affine form `k0 + k1·δ`.
    pub fn affine(k0: Interval, k1: [Interval; 2]) -> Centered {
        let zero = Interval::from_f64(0.0);
        Centered { k0, k1, k2: [zero; 3] }
    }

    /// `(b + δ)^T Q (b + δ) = b^T Q b + 2 (Q b)·δ + δ^T Q δ`, with
    /// `b^T Q b = q0 b_x^2 + 2 q1 b_x b_y + q2 b_y^2` (squares enclosed as squares, and
    /// doublings exact, so every coefficient is at least as tight as the product form's).
    pub fn quadratic(q: &[Interval; 3], b: &[Interval; 2]) -> Centered {
        let (bxx, byy, bxy) = (b[0].square(), b[1].square(), b[0].mul(&b[1]));
        let s = [b[0].double(), b[1].double()];
        Centered {
            k0: q[0].mul(&bxx).add(&q[1].mul(&bxy).double()).add(&q[2].mul(&byy)),
            k1: [
                q[0].mul(&s[0]).add(&q[1].mul(&s[1])),
                q[1].mul(&s[0]).add(&q[2].mul(&s[1])),
            ],
            k2: *q,
        }
    }

    /// `self + rhs`.
    pub fn add(&self, rhs: &Centered) -> Centered {
        Centered {
            k0: self.k0.add(&rhs.k0),
            k1: [self.k1[0].add(&rhs.k1[0]), self.k1[1].add(&rhs.k1[1])],
            k2: [
                self.k2[0].add(&rhs.k2[0]),
                self.k2[1].add(&rhs.k2[1]),
                self.k2[2].add(&rhs.k2[2]),
            ],
        }
    }

    /// The same quadratic written around the centre moved by `shift` (`c' = c + shift`):
    /// exactly `k0' = k0 + k1·s + s^T K2 s`, `k1' = k1 + 2 K2 s`, `K2' = K2`, enclosed.
    pub fn recentred(&self, shift: &[Interval; 2]) -> Centered {
        let k2s = [
            self.k2[0].mul(&shift[0]).add(&self.k2[1].mul(&shift[1])),
            self.k2[1].mul(&shift[0]).add(&self.k2[2].mul(&shift[1])),
        ];
        let k1s = self.k1[0].mul(&shift[0]).add(&self.k1[1].mul(&shift[1]));
        let sks = k2s[0].mul(&shift[0]).add(&k2s[1].mul(&shift[1]));
        Centered {
            k0: self.k0.add(&k1s).add(&sks),
            k1: [self.k1[0].add(&k2s[0].double()), self.k1[1].add(&k2s[1].double())],
            k2: self.k2,
        }
    }

    /// `s * self` for an `f64` factor (each coefficient's interval scaled outward).
    pub fn scale(&self, s: f64) -> Centered {
        Centered {
            k0: self.k0.scale(s),
            k1: self.k1.map(|k| k.scale(s)),
            k2: self.k2.map(|k| k.scale(s)),
        }
    }

    /// `self - rhs`.
    pub fn sub(&self, rhs: &Centered) -> Centered {
        Centered {
            k0: self.k0.sub(&rhs.k0),
            k1: [self.k1[0].sub(&rhs.k1[0]), self.k1[1].sub(&rhs.k1[1])],
            k2: [
                self.k2[0].sub(&rhs.k2[0]),
                self.k2[1].sub(&rhs.k2[1]),
                self.k2[2].sub(&rhs.k2[2]),
            ],
        }
    }

    /// The derivative of `f` along the ray from a point `s`, `∇f(p)·(p - s)`, as a
    /// centred form, where `u = c - s`. With `∇f(c + δ) = k1 + 2 K2 δ` and
    /// `p - s = u + δ` it is exactly `k1·u + (k1 + 2 K2 u)·δ + 2 δ^T K2 δ`.
    pub fn radial(&self, u: &[Interval; 2]) -> Centered {
        let k2u = [
            self.k2[0].mul(&u[0]).add(&self.k2[1].mul(&u[1])),
            self.k2[1].mul(&u[0]).add(&self.k2[2].mul(&u[1])),
        ];
        Centered {
            k0: self.k1[0].mul(&u[0]).add(&self.k1[1].mul(&u[1])),
            k1: [self.k1[0].add(&k2u[0].double()), self.k1[1].add(&k2u[1].double())],
            k2: self.k2.map(|k| k.double()),
        }
    }

    /// Encloses `self` over the part of the box `c ± h` where `gap` vanishes (and
    /// beyond: the enclosure holds on the whole box for `self - alpha gap`).
    ///
    /// Where `gap = 0`, `self` equals `self - alpha gap` for every `alpha`, so enclosing
    /// the latter over the box encloses `self` on the zero set of `gap` whatever `alpha`
    /// is: the choice affects tightness only, never soundness. `alpha` is taken so the
    /// combination's gradient at the centre is orthogonal to `gap`'s (its variation
    /// across the zero set cancels to first order). For the radial derivative of a Du/Wang
    /// gap under one constant tensor the combination with `alpha = 1` is the constant
    /// `-f^T Q f`, so a cell of any size is cleared at once.
    pub fn range_where_zero(&self, gap: &Centered, h: [f64; 2]) -> Interval {
        let d = [self.k1[0].mid(), self.k1[1].mid()];
        let g = [gap.k1[0].mid(), gap.k1[1].mid()];
        let gg = g[0] * g[0] + g[1] * g[1];
        let alpha = (d[0] * g[0] + d[1] * g[1]) / gg;
        let alpha = if alpha.is_finite() { alpha } else { 0.0 };
        let scaled = |x: &Interval, y: &Interval| x.sub(&y.scale(alpha));
        Centered {
            k0: scaled(&self.k0, &gap.k0),
            k1: [scaled(&self.k1[0], &gap.k1[0]), scaled(&self.k1[1], &gap.k1[1])],
            k2: [
                scaled(&self.k2[0], &gap.k2[0]),
                scaled(&self.k2[1], &gap.k2[1]),
                scaled(&self.k2[2], &gap.k2[2]),
            ],
        }
        .range(h)
    }

    /// Encloses `self` over the part of the box `c ± h` where both `g1` and `g2` vanish
    /// (and beyond), as [`Centered::range_where_zero`] does for one gap: the enclosure of
    /// `self - alpha g1 - beta g2` over the box, with `alpha`, `beta` chosen so that the
    /// combination's gradient at the centre vanishes (when the gaps' gradients there are
    /// independent; otherwise the one-gap combination with `g1`). Any choice is sound.
    pub fn range_where_both_zero(&self, g1: &Centered, g2: &Centered, h: [f64; 2]) -> Interval {
        let d = [self.k1[0].mid(), self.k1[1].mid()];
        let (a, b) = ([g1.k1[0].mid(), g1.k1[1].mid()], [g2.k1[0].mid(), g2.k1[1].mid()]);
        let det = a[0] * b[1] - a[1] * b[0];
        let alpha = (d[0] * b[1] - d[1] * b[0]) / det;
        let beta = (a[0] * d[1] - a[1] * d[0]) / det;
        if !(alpha.is_finite() && beta.is_finite()) {
            return self.range_where_zero(g1, h);
        }
        self.sub(&g1.scale(alpha)).sub(&g2.scale(beta)).range(h)
    }

    /// Encloses `lambda self + (1 - lambda) other - alpha gap` over the box `c ± h` for
    /// some `lambda` in `[0, 1]` and `alpha` (returned with the enclosure), chosen so the
    /// gradient at the centre vanishes when that `lambda` lies in `[0, 1]` (else the
    /// nearer end, with the one-gap `alpha`). Where `gap = 0`, a negative enclosure
    /// proves `lambda self + mu other < 0` (`mu` the rounded `1 - lambda`; both
    /// coefficients are nonnegative and not both zero), so one of the two is negative:
    /// the proof that a bisector is covered by two sites' regions together.
    pub fn range_of_mix_where_zero(&self, other: &Centered, gap: &Centered, h: [f64; 2]) -> Interval {
        let m = |c: &Centered| [c.k1[0].mid(), c.k1[1].mid()];
        let (u, w, g) = (m(self), m(other), m(gap));
        // lambda (u - w) - alpha g = -w
        let d = [u[0] - w[0], u[1] - w[1]];
        let det = -d[0] * g[1] + d[1] * g[0];
        let lambda = (-w[0] * -g[1] - -w[1] * -g[0]) / det;
        let lambda = if lambda.is_finite() {
            lambda.clamp(0.0, 1.0)
        } else {
            0.5
        };
        let mix = self.scale(lambda).add(&other.scale(1.0 - lambda));
        mix.range_where_zero(gap, h)
    }

    /// Encloses `{f(c + δ) : |δx| <= h[0], |δy| <= h[1]}` for `h >= 0`.
    ///
    /// Term by term: `k1·δ` and the mixed term `2 k2[1] δx δy` lie in `±spread` with
    /// `spread = |k1x| hx + |k1y| hy + 2 |k2[1]| hx hy` (`|k|` the larger end's magnitude),
    /// and `k2[0] δx^2` in `[min(lo, 0) hx^2, max(hi, 0) hx^2]` since `δx^2` is in
    /// `[0, hx^2]` (likewise in `y`). Each product and sum of these non-negative (or
    /// non-positive) quantities is stepped one ulp up (down), which keeps every bound on
    /// its side of the exact value; NaN (from `0 * inf`) widens the result to the whole
    /// line.
    pub fn range(&self, h: [f64; 2]) -> Interval {
        // the same steps without the guards for infinite values: an infinite value in a
        // step up (of a value >= 0) or down (of a value <= 0) turns into NaN there, and
        // then the general version below decides; otherwise every step is the same, bit
        // for bit
        let (up, down) = (step_up_finite, step_down_finite);
        let mag = |k: &Interval| {
            let (a, b) = (k.lo().abs(), k.hi().abs());
            if a > b {
                a
            } else {
                b
            }
        };
        let (hx, hy) = (h[0], h[1]);
        let (hx2, hy2, hxy) = (up(hx * hx), up(hy * hy), up(hx * hy));
        let linear = up(up(mag(&self.k1[0]) * hx) + up(mag(&self.k1[1]) * hy));
        let spread = up(linear + up(2.0 * up(mag(&self.k2[1]) * hxy)));
        let [xx, _, yy] = self.k2;
        let below = |x: f64| if x < 0.0 { x } else { 0.0 };
        let above = |x: f64| if x > 0.0 { x } else { 0.0 };
        let square_lo = down(down(below(xx.lo()) * hx2) + down(below(yy.lo()) * hy2));
        let square_hi = up(up(above(xx.hi()) * hx2) + up(above(yy.hi()) * hy2));
        let (lo, hi) = (down(square_lo - spread), up(square_hi + spread));
        if lo.is_nan() || hi.is_nan() {
            return self.range_general(h);
        }
        self.k0.add(&Interval::new(lo, hi))
    }

    /// [`Centered::range`] with every step guarded for infinite values.
    #[cold]
    #[inline(never)]
    fn range_general(&self, h: [f64; 2]) -> Interval {
        let (up, down) = (step_up, step_down);
        let mag = |k: &Interval| k.lo().abs().max(k.hi().abs());
        let (hx, hy) = (h[0], h[1]);
        let (hx2, hy2, hxy) = (up(hx * hx), up(hy * hy), up(hx * hy));
        let linear = up(up(mag(&self.k1[0]) * hx) + up(mag(&self.k1[1]) * hy));
        let spread = up(linear + up(2.0 * up(mag(&self.k2[1]) * hxy)));
        let [xx, _, yy] = self.k2;
        let square_lo = down(down(xx.lo().min(0.0) * hx2) + down(yy.lo().min(0.0) * hy2));
        let square_hi = up(up(xx.hi().max(0.0) * hx2) + up(yy.hi().max(0.0) * hy2));
        self.k0
            .add(&Interval::new(down(square_lo - spread), up(square_hi + spread)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64) -> [Interval; 2] {
        [Interval::from_f64(x), Interval::from_f64(y)]
    }

    #[test]
    fn the_fast_range_is_the_general_one_bit_for_bit() {
        let ends = [
            0.0,
            -0.0,
            1e-310,
            -3e-320,
            0.25,
            -1.5,
            1e200,
            -3e300,
            f64::MAX,
            -f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let interval = |i: usize, j: usize| Interval::new(ends[i % ends.len()], ends[j % ends.len()]);
        let mut state = 77u64;
        let mut next = move || (crate::test_support::lcg_next(&mut state) >> 33) as usize;
        for _ in 0..20_000 {
            let mut k = || interval(next(), next());
            let f = Centered::new(k(), [k(), k()], [k(), k(), k()]);
            for h in [[0.5, 0.25], [1e-300, 3.0], [1e160, 1e-160], [f64::MIN_POSITIVE, 1.0]] {
                let (a, b) = (f.range(h), f.range_general(h));
                assert_eq!(
                    (a.lo().to_bits(), a.hi().to_bits()),
                    (b.lo().to_bits(), b.hi().to_bits()),
                    "{f:?} {h:?}"
                );
            }
        }
    }

    #[test]
    fn encloses_sampled_values_of_the_quadratic() {
        let q = [
            Interval::from_f64(3.0),
            Interval::from_f64(-1.0),
            Interval::from_f64(2.0),
        ];
        let (c, v, h) = ([0.3, 0.7], [0.1, -0.2], [0.05, 0.02]);
        let b = pt(c[0] - v[0], c[1] - v[1]);
        let r = Centered::quadratic(&q, &b).range(h);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=10 {
            for j in 0..=10 {
                let p = [c[0] - h[0] + 0.2 * h[0] * i as f64, c[1] - h[1] + 0.2 * h[1] * j as f64];
                let (x, y) = (p[0] - v[0], p[1] - v[1]);
                let f = 3.0 * x * x - 2.0 * x * y + 2.0 * y * y;
                assert!(r.lo() <= f && f <= r.hi(), "{f} not in {r:?}");
                lo = lo.min(f);
                hi = hi.max(f);
            }
        }
        // only second-order overestimation: |K2| (hx + hy)^2 is about 0.01 here
        assert!(r.hi() - r.lo() < (hi - lo) + 0.02, "{r:?} vs sampled [{lo}, {hi}]");
    }
    #[test]
    fn range_encloses_exact_values_at_corners_edges_and_centre() {
        use rug::Rational;
        let r = |x: f64| Rational::from_f64(x).unwrap();
        let mut state = 12345u64;
        let mut next = move || crate::test_support::lcg_unit(&mut state) * 2.0 - 1.0;
        for scale in [1e-200, 1e-3, 1.0, 1e100] {
            for _ in 0..200 {
                let k: Vec<f64> = (0..6).map(|_| next() * scale).collect();
                let f = Centered::new(
                    Interval::from_f64(k[0]),
                    [Interval::from_f64(k[1]), Interval::from_f64(k[2])],
                    [
                        Interval::from_f64(k[3]),
                        Interval::from_f64(k[4]),
                        Interval::from_f64(k[5]),
                    ],
                );
                let h = [next().abs() * 0.3, next().abs() * 0.3];
                let range = f.range(h);
                for sx in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                    for sy in [-1.0, -0.3, 0.0, 1.0] {
                        let (dx, dy) = (r(sx * h[0]), r(sy * h[1]));
                        let exact = r(k[0])
                            + r(k[1]) * dx.clone()
                            + r(k[2]) * dy.clone()
                            + r(k[3]) * dx.clone() * dx.clone()
                            + r(k[4]) * dx.clone() * dy.clone() * 2u32
                            + r(k[5]) * dy.clone() * dy.clone();
                        assert!(r(range.lo()) <= exact && exact <= r(range.hi()), "{range:?}");
                    }
                }
            }
        }
    }
}
