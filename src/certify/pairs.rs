//! Candidate pairs in a cell: one site dominated, or the radial criterion on the
//! bisector (`docs/certificate.md`, sections 2 to 4).

use super::candidates::{offset, Candidate};
use super::centered::Centered;
use super::linear::{self, Local};
use super::model::{Enclosures, Model};
use crate::arith::{round_down, round_up, Exact, Interval, Scalar};
use crate::metric::ScaledTensor;
use std::collections::{HashMap, HashSet};

/// A candidate pair that neither site dominates, and the gap form the radial test reads:
/// `g_vw` over the cell (under the union of the triangles meeting it for mesh models,
/// none when no triangle meets the cell).
struct Open {
    /// The positions of `v` and `w` in the cell's candidate list.
    pair: (usize, usize),
    /// Where the pair's gap form lies in the arena of [`Enclosures::sift`].
    forms: std::ops::Range<usize>,
}

/// Buffers of [`Enclosures::sift`], reused from cell to cell.
#[derive(Default)]
pub(crate) struct SiftScratch {
    dominated: Vec<bool>,
    open: Vec<Open>,
    forms: Vec<Centered>,
    /// The tensor differences `Q_w - Q_v` of near-coincident pairs `(v, w)`, enclosed
    /// from their exact values (computed once per pair and thread).
    pub(crate) differences: HashMap<(usize, usize), [Interval; 3]>,
}

/// A pair of sites is near-coincident for a box when their separation is below
/// `2^-NEAR_COINCIDENT` times the box's distance from them: then the difference of the
/// two distance forms cancels almost every bit (`docs/certificate.md`, section 3,
/// "Near-coincident sites") and the gap is enclosed directly instead. The constant only
/// chooses between two sound enclosures.
const NEAR_COINCIDENT: i32 = 24;

/// Which of a cell's candidate pairs [`Enclosures::sift`] tests.
#[derive(Clone, Copy)]
pub(crate) enum Tests<'a> {
    /// Every pair, for domination and then the radial criterion.
    All,
    /// Only pairs with a site in the set (the orphan search, which needs to know only
    /// where those sites can be nearest): the sites returned are every candidate not
    /// proven strictly farther than another one by such a pair, which still includes
    /// every site nearest somewhere in the box, and the failing pair is one with a site
    /// in the set.
    Focus(&'a HashSet<usize>),
    /// Every pair for domination, and no criterion: no pair is reported failing.
    DominationOnly,
}

/// What the domination test says about a candidate pair.
enum Dominance {
    /// This site is strictly farther than the other on the whole cell.
    Dominated(usize),
    /// Neither site could be proven farther on the whole cell.
    Open,
}

/// The radial criterion for the pair `(v, w)` on the box `c ± h`, given `g_vw` as a
/// centred form, `a = c - w` and `b = c - v`: on the bisector (`g_vw = 0`) the
/// derivative along the ray from `v`, `∇g_vw·(p - v)`, is negative, and the one along
/// the ray from `w`, `∇g_vw·(p - w)`, is positive (`g_wv = -g_vw` decreases along it).
/// Only bisector points matter, since `R_v ∩ R_w` lies on it, which
/// [`Centered::range_where_zero`] exploits.
fn radial_criterion(g: &Centered, a: &[Interval; 2], b: &[Interval; 2], h: [f64; 2]) -> bool {
    g.radial(b).range_where_zero(g, h).is_negative() && g.radial(a).range_where_zero(g, h).is_positive()
}

/// The radial criterion for Labelle/Shewchuk from its closed form on the bisector
/// (`docs/certificate.md`, section 3). With the site tensors `Q_v`, `Q_w` and `f = v - w`,
/// exactly `∇g_vw·(p - v) = 2 g_vw - 2 (p - w)^T Q_w f` and
/// `∇g_vw·(p - w) = 2 g_vw - 2 (p - v)^T Q_v f`, so on the bisector the criterion reads
/// `(p - w)^T Q_w f > 0` and `(p - v)^T Q_v f < 0`: two affine functions. Each is tried on
/// the whole box `c ± h` first, then on the bisector ([`Centered::range_where_zero`]).
/// `a = c - w`, `b = c - v`; `false` claims nothing.
fn ls_radial_closed_form(
    g: &Centered,
    qv: &[Interval; 3],
    qw: &[Interval; 3],
    a: &[Interval; 2],
    b: &[Interval; 2],
    f: &[Interval; 2],
    h: [f64; 2],
) -> bool {
    let qwf = linear::apply(qw, f);
    let for_v = Centered::affine(linear::dot(a, &qwf), qwf);
    if !(for_v.range(h).is_positive() || for_v.range_where_zero(g, h).is_positive()) {
        return false;
    }
    let qvf = linear::apply(qv, f);
    let for_w = Centered::affine(linear::dot(b, &qvf), qvf);
    for_w.range(h).is_negative() || for_w.range_where_zero(g, h).is_negative()
}

impl Enclosures<'_> {
    /// Whether one site of the pair `(v, w)` is strictly farther than the other on the
    /// whole box `c ± h`; otherwise pushes the pair's gap form onto `forms` (under the
    /// union of the triangles for mesh models; the radial test rebuilds the triangles'
    /// forms when it needs them).
    #[allow(clippy::too_many_arguments)]
    fn dominance(
        &self,
        v: &Candidate,
        w: &Candidate,
        c: [f64; 2],
        h: [f64; 2],
        local: &Local,
        forms: &mut Vec<Centered>,
        differences: &mut HashMap<(usize, usize), [Interval; 3]>,
    ) -> Dominance {
        // disjoint distance enclosures settle the pair without a gap form: d_v <= hi_v <
        // lo_w <= d_w on the whole cell
        if v.range.hi() < w.range.lo() {
            return Dominance::Dominated(w.site);
        }
        if w.range.hi() < v.range.lo() {
            return Dominance::Dominated(v.site);
        }
        if let (Some(dv), Some(dw)) = (&v.form, &w.form) {
            let g = match self.near_coincident_gap(v.site, w.site, c, h, differences) {
                Some(g) => g,
                None => dw.sub(dv),
            };
            let range = g.range(h);
            if range.is_positive() {
                return Dominance::Dominated(w.site);
            }
            if range.is_negative() {
                return Dominance::Dominated(v.site);
            }
            forms.push(g);
            return Dominance::Open;
        }
        self.dominance_linear(v.site, w.site, c, h, local, forms)
    }

    /// `g_vw = d_w - d_v` over the box `c ± h` as centred forms, one per piece of the
    /// metric there: for models with one tensor per site or one shared, one form valid
    /// on the whole box (the near-coincident form of [`Enclosures::near_coincident_gap`]
    /// where it applies); for mesh models, one per triangle of `local`, in its order,
    /// each equal to `g_vw` on the part of the box in its closed triangle (under the
    /// triangle's affine field), so at every point of the box some form gives `g_vw`.
    /// Empty when no triangle meets the box.
    pub fn gap_pieces(
        &self,
        v: usize,
        w: usize,
        c: [f64; 2],
        h: [f64; 2],
        local: &Local,
        differences: &mut HashMap<(usize, usize), [Interval; 3]>,
    ) -> Vec<Centered> {
        let (a, b) = (offset(c, self.site(w)), offset(c, self.site(v)));
        match &self.model {
            Model::PerSite(_) | Model::Shared(_) => {
                let g = self.near_coincident_gap(v, w, c, h, differences).unwrap_or_else(|| {
                    Centered::quadratic(self.model.tensor(w), &a).sub(&Centered::quadratic(self.model.tensor(v), &b))
                });
                vec![g]
            }
            Model::Linear(_) | Model::Constant(_) => {
                let f = offset(self.site(v), self.site(w));
                local
                    .triangles
                    .iter()
                    .map(|l| linear::gap_form(l, &a, &b, &f))
                    .collect()
            }
        }
    }

    /// For a near-coincident pair (see [`NEAR_COINCIDENT`]) of a model with one tensor
    /// per site, `g_vw` over the box `c ± h` written around `v`, with `b = c - v`,
    /// `f = v - w` and `D = Q_w - Q_v`:
    ///
    /// `g_vw(c + δ) = (b + δ)^T D (b + δ) + 2 f^T Q_w (b + δ) + f^T Q_w f`,
    ///
    /// exact algebra, in which every term is formed from the small quantities `f` and
    /// `D` themselves rather than as the difference of two nearly equal distances.
    /// `D` is enclosed from its exact value (the sites' tensors may be interpolated, and
    /// their difference is then far below their rounding). `None` for other pairs.
    pub(crate) fn near_coincident_gap(
        &self,
        v: usize,
        w: usize,
        c: [f64; 2],
        h: [f64; 2],
        differences: &mut HashMap<(usize, usize), [Interval; 3]>,
    ) -> Option<Centered> {
        let Model::PerSite(tensors) = &self.model else {
            return None;
        };
        let (pv, pw) = (self.site(v), self.site(w));
        let separation = (pv[0] - pw[0]).abs().max((pv[1] - pw[1]).abs());
        let reach = (c[0] - pv[0]).abs().max((c[1] - pv[1]).abs()) + h[0].max(h[1]);
        // NaN or infinite extents compare false: the ordinary forms are used
        let near = separation < reach * 2f64.powi(-NEAR_COINCIDENT);
        if !near {
            return None;
        }
        let d = *differences.entry((v, w)).or_insert_with(|| self.exact_difference(v, w));
        let (b, f) = (offset(c, pv), offset(pv, pw));
        let qwf = linear::apply(&tensors[w], &f);
        let quadratic = Centered::quadratic(&d, &b);
        let affine = Centered::affine(
            linear::dot(&qwf, &b).double().add(&linear::dot(&qwf, &f)),
            [qwf[0].double(), qwf[1].double()],
        );
        Some(quadratic.add(&affine))
    }

    /// `Q_w - Q_v` for the sites' own tensors, enclosed from the exact rationals.
    fn exact_difference(&self, v: usize, w: usize) -> [Interval; 3] {
        let exact = |s: usize| -> [rug::Rational; 3] {
            let ScaledTensor { n, den } = self.diagram.site_tensor(s).source.lift::<Exact>();
            n.map(|x| match &den {
                Some(d) => x.0 / &d.0,
                None => x.0,
            })
        };
        let (qv, qw) = (exact(v), exact(w));
        [0, 1, 2].map(|k| {
            let diff = rug::Rational::from(&qw[k] - &qv[k]);
            Interval::new(round_down(&diff), round_up(&diff))
        })
    }

    /// [`Enclosures::dominance`] for the piecewise-linear and piecewise-constant models:
    /// one site must be farther under every triangle meeting the cell. With `f = v - w`,
    /// `g_vw = f^T Q(p) (2p - v - w)`, and `Q(p)` lies in the union of the triangles'
    /// enclosures over the cell for every `p` of it, so one affine form with that union
    /// is tried first, then the gap form under the union; then the triangles one by one,
    /// stopping at the first that leaves the sign open.
    fn dominance_linear(
        &self,
        v: usize,
        w: usize,
        c: [f64; 2],
        h: [f64; 2],
        local: &Local,
        forms: &mut Vec<Centered>,
    ) -> Dominance {
        let Some(union) = &local.union else {
            return Dominance::Open;
        };
        let (a, b) = (offset(c, self.site(w)), offset(c, self.site(v)));
        let f = offset(self.site(v), self.site(w));
        let m0 = [a[0].add(&b[0]), a[1].add(&b[1])];
        let qf = linear::apply(&union.q, &f);
        let g = Centered::affine(linear::dot(&qf, &m0), [qf[0].double(), qf[1].double()]).range(h);
        if g.is_positive() {
            return Dominance::Dominated(w);
        }
        if g.is_negative() {
            return Dominance::Dominated(v);
        }
        // the gap form under the union keeps the triangles' common structure (it encloses
        // each triangle's form coefficient by coefficient); the radial test reuses it
        let union_gap = linear::gap_form(union, &a, &b, &f);
        let g = union_gap.range(h);
        if g.is_positive() {
            return Dominance::Dominated(w);
        }
        if g.is_negative() {
            return Dominance::Dominated(v);
        }
        let (mut positive, mut negative) = (true, true);
        for l in &local.triangles {
            let g = linear::gap_form(l, &a, &b, &f).range(h);
            positive &= g.is_positive();
            negative &= g.is_negative();
            if !positive && !negative {
                forms.push(union_gap);
                return Dominance::Open;
            }
        }
        if positive {
            Dominance::Dominated(w)
        } else {
            Dominance::Dominated(v)
        }
    }

    /// Whether the radial criterion holds for the pair `(v, w)` on the box `c ± h`, given
    /// its gap form (models with one tensor per site, or one shared) or the metric over
    /// the cell (piecewise linear).
    fn radial_holds(&self, v: usize, w: usize, c: [f64; 2], h: [f64; 2], gaps: &[Centered], local: &Local) -> bool {
        match self.model {
            Model::Constant(_) => {
                // inside constant-tensor elements rays never re-enter a region; the
                // element boundaries are checked separately
                return true;
            }
            Model::PerSite(_) | Model::Shared(_) if self.tensor_class[v].same(self.tensor_class[w]) => {
                // one tensor Q for both: g_vw = 2 (p - v)^T Q f + f^T Q f with f = v - w, so
                // on the bisector the half radial derivative (p - v)^T Q f is -f^T Q f / 2
                // < 0, and likewise for w: the criterion holds identically
                return true;
            }
            _ => {}
        }
        let (a, b) = (offset(c, self.site(w)), offset(c, self.site(v)));
        let f = || offset(self.site(v), self.site(w));
        match &self.model {
            Model::PerSite(ts) => {
                // the closed form first, then the general combination
                let [g] = gaps else {
                    unreachable!("one gap form per pair with site tensors: this is a bug in orphanfree")
                };
                ls_radial_closed_form(g, &ts[v], &ts[w], &a, &b, &f(), h) || radial_criterion(g, &a, &b, h)
            }
            Model::Shared(_) => gaps.iter().all(|g| radial_criterion(g, &a, &b, h)),
            Model::Linear(_) => {
                // under every triangle meeting the cell: first under their union, whose
                // gap form encloses each triangle's coefficient by coefficient, so its
                // combinations do too (for the same multiple of the gap)
                let f = f();
                let [union_gap] = gaps else {
                    // no triangle meets the cell: nothing is known there
                    return false;
                };
                radial_criterion(union_gap, &a, &b, h)
                    || local
                        .triangles
                        .iter()
                        .all(|l| radial_criterion(&linear::gap_form(l, &a, &b, &f), &a, &b, h))
            }
            Model::Constant(_) => unreachable!("handled above: this is a bug in orphanfree"),
        }
    }

    /// Drops candidates proven strictly farther than another candidate on the whole box,
    /// and returns the first remaining pair that the criterion cannot clear.
    ///
    /// Domination is settled for every pair first and the radial criterion is then
    /// checked only for pairs of sites that survive it, in the same order, up to the
    /// first pair that fails: a pair with a dominated site needs no test (that site is
    /// nearest nowhere in the box), and one failing pair is enough to split the cell.
    ///
    /// [`Tests`] says which pairs are tested and whether the criterion is.
    pub fn sift(
        &self,
        kept: Vec<Candidate>,
        c: [f64; 2],
        h: [f64; 2],
        local: &Local,
        scratch: &mut SiftScratch,
        tests: Tests<'_>,
    ) -> (Vec<usize>, Option<(usize, usize)>) {
        let (criterion, focus) = match tests {
            Tests::All => (true, None),
            Tests::Focus(f) => (true, Some(f)),
            Tests::DominationOnly => (false, None),
        };
        // `kept` comes sorted by upper bound, so strong sites dominate weak ones early and
        // a dominated site's remaining pairs are skipped: it is nearest nowhere in the box
        let SiftScratch {
            dominated,
            open,
            forms,
            differences,
        } = scratch;
        dominated.clear();
        dominated.resize(kept.len(), false);
        open.clear();
        forms.clear();
        let focused = |i: usize| focus.is_none_or(|f| f.contains(&kept[i].site));
        for i in 0..kept.len() {
            let i_focused = focused(i);
            for j in i + 1..kept.len() {
                if dominated[i] {
                    break;
                }
                if dominated[j] || !(i_focused || focused(j)) {
                    continue;
                }
                let start = forms.len();
                match self.dominance(&kept[i], &kept[j], c, h, local, forms, differences) {
                    Dominance::Dominated(s) => dominated[if s == kept[i].site { i } else { j }] = true,
                    Dominance::Open => open.push(Open {
                        pair: (i, j),
                        forms: start..forms.len(),
                    }),
                }
            }
        }
        let failing = open
            .iter()
            .filter(|_| criterion)
            .filter(|o| !dominated[o.pair.0] && !dominated[o.pair.1])
            .map(|o| (kept[o.pair.0].site, kept[o.pair.1].site, o.forms.clone()))
            .find(|(v, w, range)| !self.radial_holds(*v, *w, c, h, &forms[range.clone()], local))
            .map(|(v, w, _)| (v, w));
        let alive = kept
            .iter()
            .zip(dominated.iter())
            .filter(|(_, d)| !**d)
            .map(|(s, _)| s.site)
            .collect();
        (alive, failing)
    }
}

#[cfg(test)]
mod tests {
    use rug::Rational;

    /// `a^T Q b` in exact rationals, `Q = [[q0, q1], [q1, q2]]`.
    fn form(q: &[Rational; 3], a: &[Rational; 2], b: &[Rational; 2]) -> Rational {
        Rational::from(&q[0] * &a[0]) * &b[0]
            + Rational::from(&q[1] * &a[0]) * &b[1]
            + Rational::from(&q[1] * &a[1]) * &b[0]
            + Rational::from(&q[2] * &a[1]) * &b[1]
    }

    fn minus(a: &[Rational; 2], b: &[Rational; 2]) -> [Rational; 2] {
        [Rational::from(&a[0] - &b[0]), Rational::from(&a[1] - &b[1])]
    }

    /// The closed form behind `ls_radial_closed_form`, in exact arithmetic: with
    /// `g = d_w - d_v`, `∇g·(p - v) = 2 g - 2 (p - w)^T Q_w f` and
    /// `∇g·(p - w) = 2 g - 2 (p - v)^T Q_v f`, `f = v - w`.
    #[test]
    fn the_labelle_shewchuk_radial_derivatives_have_the_closed_form() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            Rational::from((state >> 40) as i64 - (1 << 23)) / Rational::from(1u32 << 20)
        };
        for _ in 0..200 {
            let (v, w, p) = ([next(), next()], [next(), next()], [next(), next()]);
            let qv = [next().abs() + 1u32, next(), next().abs() + 100u32];
            let qw = [next().abs() + 100u32, next(), next().abs() + 1u32];
            let (pv, pw, f) = (minus(&p, &v), minus(&p, &w), minus(&v, &w));
            let g = form(&qw, &pw, &pw) - form(&qv, &pv, &pv);
            // ∇g = 2 Q_w (p - w) - 2 Q_v (p - v), so ∇g·u = 2 u^T Q_w (p - w) - 2 u^T Q_v (p - v)
            let radial = |u: &[Rational; 2]| (form(&qw, u, &pw) - form(&qv, u, &pv)) * 2u32;
            let two_g = Rational::from(&g * 2u32);
            assert_eq!(radial(&pv), &two_g - form(&qw, &pw, &f) * 2u32);
            assert_eq!(radial(&pw), two_g - form(&qv, &pv, &f) * 2u32);
        }
    }

    /// A sift focused on one site tests only that site's pairs: it still keeps every site
    /// that is nearest somewhere in the box (checked at sample points with the exact
    /// nearest-site query), and any pair it reports failing has the focused site in it.
    #[test]
    fn a_focused_sift_keeps_every_nearest_site_and_fails_only_on_its_pairs() {
        use super::super::cell::Cell;
        use super::SiftScratch;
        use std::collections::HashSet;
        let d = crate::test_support::turning_du_wang(8);
        let enc = super::Enclosures::new(&d);
        let mut scratch = SiftScratch::default();
        let (mut focused_sifts, mut failures) = (0, 0);
        for i in 0..64 {
            let lo = [(i % 8) as f64 / 8.0, (i / 8) as f64 / 8.0];
            let cell = Cell {
                lo,
                hi: [lo[0] + 0.125, lo[1] + 0.125],
                depth: 0,
            };
            let (c, h) = cell.centre();
            let local = enc.local(&cell);
            let cands = enc.root_candidates(&cell, &local);
            let owners: HashSet<usize> = (0..25)
                .flat_map(|k| {
                    let q = [
                        lo[0] + 0.125 * (0.1 + 0.2 * (k % 5) as f64),
                        lo[1] + 0.125 * (0.1 + 0.2 * (k / 5) as f64),
                    ];
                    d.nearest_unchecked(q)
                })
                .collect();
            for &v in cands.iter().take(4) {
                let focus = HashSet::from([v]);
                let kept = enc.cell_candidates(&cands, &cell, &local).0;
                let (alive, failing) = enc.sift(kept, c, h, &local, &mut scratch, super::Tests::Focus(&focus));
                assert!(
                    owners.iter().all(|s| alive.contains(s)),
                    "{owners:?} not all in {alive:?}"
                );
                if let Some((a, b)) = failing {
                    assert!(a == v || b == v, "({a}, {b}) failing in a sift focused on {v}");
                    failures += 1;
                }
                focused_sifts += 1;
            }
        }
        // the boxes are large against these regions: many pairs fail, so the check bites
        assert!(
            focused_sifts > 100 && failures > 20,
            "{focused_sifts} sifts, {failures} failing"
        );
    }
}
