//! Candidate pairs in a cell: one site dominated, or the radial criterion on the
//! bisector (`docs/certificate.md`, sections 2 to 4).

use super::candidates::{offset, Candidate};
use super::centered::Centered;
use super::linear::{self, LocalMetric};
use super::model::{Enclosures, Model};
use crate::arith::Interval;

/// What the domination test left of a candidate pair: the gap forms the radial test
/// reads, `g_vw` over the cell (one per triangle meeting it for piecewise-linear models).
struct Open {
    /// The positions of `v` and `w` in the cell's candidate list.
    pair: (usize, usize),
    /// Where the pair's gap forms start in the arena of [`Enclosures::sift`].
    forms: std::ops::Range<usize>,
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

impl Enclosures<'_> {
    /// Whether one site of the pair `(v, w)` is strictly farther than the other on the
    /// whole box `c ± h`; otherwise pushes the pair's gap forms onto `forms`.
    fn dominance(
        &self,
        v: &Candidate,
        w: &Candidate,
        c: [f64; 2],
        h: [f64; 2],
        local: &[LocalMetric],
        forms: &mut Vec<Centered>,
    ) -> Dominance {
        // disjoint distance enclosures settle the pair without a gap form: d_v <= hi_v <
        // lo_w <= d_w on the whole cell
        if v.range.hi() < w.range.lo() {
            return Dominance::Dominated(w.site);
        }
        if w.range.hi() < v.range.lo() {
            return Dominance::Dominated(v.site);
        }
        let start = forms.len();
        match (&v.form, &w.form) {
            (Some(dv), Some(dw)) => forms.push(dw.sub(dv)),
            _ => {
                let (a, b) = (offset(c, self.site(w.site)), offset(c, self.site(v.site)));
                let f = offset(self.site(v.site), self.site(w.site));
                forms.extend(local.iter().map(|l| linear::gap_form(l, &a, &b, &f)));
            }
        }
        let gaps = &forms[start..];
        if !gaps.is_empty() && gaps.iter().all(|g| g.range(h).is_positive()) {
            forms.truncate(start);
            return Dominance::Dominated(w.site);
        }
        if !gaps.is_empty() && gaps.iter().all(|g| g.range(h).is_negative()) {
            forms.truncate(start);
            return Dominance::Dominated(v.site);
        }
        Dominance::Open
    }

    /// Whether the radial criterion holds for the pair `(v, w)` on the box `c ± h`, given
    /// its gap forms (one per triangle meeting the cell for piecewise-linear models).
    fn radial_holds(&self, v: usize, w: usize, c: [f64; 2], h: [f64; 2], gaps: &[Centered]) -> bool {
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
        // under every triangle meeting the cell (piecewise linear), or under the one pair
        // of site tensors: ∇g_vw·(p - v) < 0 for v and ∇g_vw·(p - w) > 0 for w
        let (a, b) = (offset(c, self.site(w)), offset(c, self.site(v)));
        !gaps.is_empty() && gaps.iter().all(|g| radial_criterion(g, &a, &b, h))
    }

    /// Drops candidates proven strictly farther than another candidate on the whole box,
    /// and returns the first remaining pair that the criterion cannot clear.
    ///
    /// Domination is settled for every pair first and the radial criterion is then
    /// checked only for pairs of sites that survive it, in the same order, up to the
    /// first pair that fails: a pair with a dominated site needs no test (that site is
    /// nearest nowhere in the box), and one failing pair is enough to split the cell.
    pub fn sift(
        &self,
        kept: Vec<Candidate>,
        c: [f64; 2],
        h: [f64; 2],
        local: &[LocalMetric],
    ) -> (Vec<usize>, Option<(usize, usize)>) {
        // `kept` comes sorted by upper bound, so strong sites dominate weak ones early and
        // a dominated site's remaining pairs are skipped: it is nearest nowhere in the box
        let mut dominated = vec![false; kept.len()];
        let mut open = Vec::new();
        let mut forms = Vec::new();
        for i in 0..kept.len() {
            for j in i + 1..kept.len() {
                if dominated[i] {
                    break;
                }
                if dominated[j] {
                    continue;
                }
                let start = forms.len();
                match self.dominance(&kept[i], &kept[j], c, h, local, &mut forms) {
                    Dominance::Dominated(s) => dominated[if s == kept[i].site { i } else { j }] = true,
                    Dominance::Open => open.push(Open {
                        pair: (i, j),
                        forms: start..forms.len(),
                    }),
                }
            }
        }
        let failing = open
            .into_iter()
            .filter(|o| !dominated[o.pair.0] && !dominated[o.pair.1])
            .map(|o| (kept[o.pair.0].site, kept[o.pair.1].site, o.forms))
            .find(|(v, w, range)| !self.radial_holds(*v, *w, c, h, &forms[range.clone()]))
            .map(|(v, w, _)| (v, w));
        let alive = kept
            .into_iter()
            .zip(dominated)
            .filter(|(_, d)| !d)
            .map(|(s, _)| s.site)
            .collect();
        (alive, failing)
    }
}
