//! Candidate pairs in a cell: one site dominated, or the radial criterion on the
//! bisector (`docs/certificate.md`, sections 2 to 4).

use super::candidates::{offset, Candidate};
use super::centered::Centered;
use super::linear::{self, LocalMetric};
use super::model::{Enclosures, Model};
use crate::arith::Interval;

/// What a candidate pair does in a cell.
pub(super) enum Pair {
    /// This site is strictly farther than the other on the whole cell.
    Dominated(usize),
    /// The bisector may meet the cell, but both radial derivatives are negative there.
    Safe,
    /// Neither could be proven.
    Fails,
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
    /// [`Enclosures::pair`] for a piecewise-linear Du/Wang metric: every triangle meeting the
    /// cell must agree.
    fn pair_linear(
        &self,
        v: usize,
        w: usize,
        c: [f64; 2],
        h: [f64; 2],
        local: &[LocalMetric],
        continuous: bool,
    ) -> Pair {
        let (a, b) = (offset(c, self.site(w)), offset(c, self.site(v)));
        let f = offset(self.site(v), self.site(w));
        let forms: Vec<Centered> = local.iter().map(|l| linear::gap_form(l, &a, &b, &f)).collect();
        let gaps: Vec<Interval> = forms.iter().map(|g| g.range(h)).collect();
        if !gaps.is_empty() && gaps.iter().all(Interval::is_positive) {
            return Pair::Dominated(w);
        }
        if !gaps.is_empty() && gaps.iter().all(Interval::is_negative) {
            return Pair::Dominated(v);
        }
        if !continuous {
            // inside constant-tensor elements rays never re-enter a region; the element
            // boundaries are checked separately
            return Pair::Safe;
        }
        // radial criterion on the bisector, under every triangle meeting the cell:
        // ∇g_vw·(p - v) < 0 for v and ∇g_vw·(p - w) > 0 for w
        let safe = !forms.is_empty() && forms.iter().all(|g| radial_criterion(g, &a, &b, h));
        if safe {
            Pair::Safe
        } else {
            Pair::Fails
        }
    }

    /// What the pair `(v, w)` does inside the box `c ± h`.
    fn pair(&self, v: &Candidate, w: &Candidate, c: [f64; 2], h: [f64; 2], local: &[LocalMetric]) -> Pair {
        // disjoint distance enclosures settle the pair without a gap form: d_v <= hi_v <
        // lo_w <= d_w on the whole cell
        if v.range.hi() < w.range.lo() {
            return Pair::Dominated(w.site);
        }
        if w.range.hi() < v.range.lo() {
            return Pair::Dominated(v.site);
        }
        let (dv, dw) = match (&v.form, &w.form) {
            (Some(dv), Some(dw)) => (dv, dw),
            _ => {
                let continuous = match self.model {
                    Model::Linear(_) => true,
                    Model::Constant(_) => false,
                    _ => unreachable!("per-site and shared models keep centred forms: this is a bug in orphanfree"),
                };
                return self.pair_linear(v.site, w.site, c, h, local, continuous);
            }
        };
        let (v, w) = (v.site, w.site);
        let (a, b) = (offset(c, self.site(w)), offset(c, self.site(v)));
        let g = dw.sub(dv).range(h);
        if g.is_positive() {
            return Pair::Dominated(w);
        }
        if g.is_negative() {
            return Pair::Dominated(v);
        }
        if self.tensor_class[v].same(self.tensor_class[w]) {
            // one tensor Q for both: g_vw = 2 (p - v)^T Q f + f^T Q f with f = v - w, so on
            // the bisector the half radial derivative (p - v)^T Q f is -f^T Q f / 2 < 0,
            // and likewise for w: the criterion holds identically
            return Pair::Safe;
        }
        let safe = radial_criterion(&dw.sub(dv), &a, &b, h);
        if safe {
            Pair::Safe
        } else {
            Pair::Fails
        }
    }

    /// Drops candidates proven strictly farther than another candidate on the whole box,
    /// and returns the first remaining pair that the criterion cannot clear.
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
        for i in 0..kept.len() {
            for j in i + 1..kept.len() {
                if dominated[i] {
                    break;
                }
                if dominated[j] {
                    continue;
                }
                match self.pair(&kept[i], &kept[j], c, h, local) {
                    Pair::Dominated(s) => dominated[if s == kept[i].site { i } else { j }] = true,
                    Pair::Safe => {}
                    Pair::Fails => open.push((i, j)),
                }
            }
        }
        let failing = open
            .into_iter()
            .find(|&(i, j)| !dominated[i] && !dominated[j])
            .map(|(i, j)| (kept[i].site, kept[j].site));
        let alive = kept
            .into_iter()
            .zip(dominated)
            .filter(|(_, d)| !d)
            .map(|(s, _)| s.site)
            .collect();
        (alive, failing)
    }
}
