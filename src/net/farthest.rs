//! The farthest-point engine behind [`super::NetBuilder`].
//!
//! State: candidates stored in grid order (`SiteGrid::order`), each with its current
//! value `min_v d_v(c)` over the sites so far (squared, plain `f64`: it only chooses
//! the next site) and the site attaining it (its *owner*). The values are the leaves of
//! a max segment tree (`tree.rs`): the farthest candidate is its argmax (lowest grid
//! position on ties), and the candidates one insertion changes lie in a few
//! contiguous rows of grid cells, whose ancestors are refreshed together. (A lazy
//! max-heap, the first version, spent 60% of the time popping stale entries.)
//!
//! An insertion of site `v` can lower `c`'s value only if `d_v(c) < value(c) <= M`,
//! `M` the current maximum. Since `d_v(c) >= lambda_lo |c - v|^2` (`lambda_lo` of the
//! new site's tensor under Labelle/Shewchuk, the field's global bound under Du/Wang,
//! both rigorous), only candidates in the box of half-width `sqrt(M / lambda_lo)`
//! (rounded up) around `v` are visited. Rigour of the final `eps` does not depend on
//! this pruning: `eps` is computed from the owners, and `min_v D(v, c) <= D(owner, c)`
//! whoever the owner is.
//!
//! Fixed sites (seeds) are placed at once, or, for a boundary-conforming net, when
//! first needed (`pending.rs`, which says why the greedy choices are the same). The
//! sites are kept in placement order; [`Farthest::net_order`] gives the net's order:
//! the fixed sites in their given order, then the greedy ones as they were picked.

use super::check::{packing, Packing, SiteTensors};
use super::pending::Pending;
use super::tree::MaxTree;
use super::{sqrt_up, NetError};
use crate::diagram::distance_enclosure;
use crate::index::compact;
use crate::metric::{approx_entries, MetricField, RefLambda, TensorAt, TensorRef};
use crate::site_grid::{box_around, pruning_radius, SiteGrid};
use crate::{Distance, Domain};
use std::ops::Range;

/// When the greedy construction stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopAt {
    /// After this many sites (seeds included), extended past exact ties (see the
    /// builder, `NetBuilder`).
    Count(usize),
    /// Once the rigorous cover bound over the candidates is at most this radius (a
    /// distance `D`, not squared).
    Eps(f64),
}

/// The tensors at each candidate (Du/Wang with a mesh field): a candidate on a
/// piecewise-constant element boundary has several, and its distance is the smallest.
pub(crate) struct PerCandidate {
    pub offsets: Vec<u32>,
    pub refs: Vec<TensorRef>,
    pub approx: Vec<[f64; 3]>,
}

impl PerCandidate {
    /// Locates every candidate (in order) and records its tensors.
    pub fn new(metric: &MetricField, pos: &[[f64; 2]]) -> PerCandidate {
        let mut out = PerCandidate {
            offsets: Vec::with_capacity(pos.len() + 1),
            refs: Vec::with_capacity(pos.len()),
            approx: Vec::with_capacity(pos.len()),
        };
        out.offsets.push(0);
        for &p in pos {
            let refs = metric.refs_at(p);
            assert!(
                !refs.is_empty(),
                "candidate outside the mesh: this is a bug in orphanfree"
            );
            for r in refs {
                out.refs.push(r);
                out.approx.push(approx_entries(&metric.source_at(r, p)));
            }
            out.offsets.push(out.refs.len() as u32);
        }
        out
    }

    /// The range of candidate `c`'s tensors in `refs` and `approx`.
    pub fn range(&self, c: usize) -> Range<usize> {
        self.offsets[c] as usize..self.offsets[c + 1] as usize
    }
}

/// How distances from a new site to the candidates are estimated.
enum Measure {
    /// One tensor per site (Labelle/Shewchuk, or Du/Wang with a uniform field).
    PerSite,
    /// The tensors at each candidate (Du/Wang with a mesh field).
    PerCandidate(PerCandidate),
}

/// The greedy state. Sites are kept in placement order.
pub(crate) struct Farthest<'a> {
    metric: &'a MetricField,
    distance: Distance,
    domain: Domain,
    grid: SiteGrid,
    pos: Vec<[f64; 2]>,
    /// The values, as leaves of a max tree.
    value: MaxTree,
    owner: Vec<u32>,
    measure: Measure,
    dw_lambda: f64,
    ref_lambda: RefLambda,
    /// The sites, in placement order.
    sites: Vec<[f64; 2]>,
    /// Per site: the reference of its tensor (Labelle/Shewchuk and uniform Du/Wang).
    site_ref: Vec<TensorRef>,
    /// Per site: its index among the fixed sites, or [`GREEDY`].
    slot: Vec<u32>,
    /// How many fixed sites there are, placed or pending.
    fixed: usize,
    /// The fixed sites not placed yet.
    pending: Pending,
    /// Whether the history of deferred fixed sites is recorded (see
    /// [`Farthest::settle`]); `true` when none was deferred.
    fixed_recorded: bool,
    /// The squared value at which the last greedy site was picked (infinite before
    /// the first).
    last_pick: f64,
    /// The approximate cover radius over the candidates after each site of the net's
    /// order that is followed by a known value (see [`Farthest::net_order`]).
    history: Vec<f64>,
    /// Told the number of sites every [`PROGRESS_EVERY`] insertions.
    progress: Option<super::Progress>,
}

/// Sites between two progress reports.
const PROGRESS_EVERY: usize = 4096;

/// The slot of a site the greedy rule picked.
const GREEDY: u32 = u32::MAX;

impl<'a> Farthest<'a> {
    /// Sets up the engine over validated candidates (finite, in the domain, covered by
    /// the mesh, and usable as sites).
    pub fn new(distance: Distance, domain: Domain, metric: &'a MetricField, candidates: &[[f64; 2]]) -> Self {
        let grid = SiteGrid::new(domain.min(), domain.max(), candidates);
        let pos: Vec<[f64; 2]> = grid.order().iter().map(|&i| candidates[i as usize]).collect();
        let measure = match (distance, metric) {
            (Distance::DuWang, MetricField::PiecewiseConstant(_) | MetricField::PiecewiseLinear(_)) => {
                Measure::PerCandidate(PerCandidate::new(metric, &pos))
            }
            _ => Measure::PerSite,
        };
        let n = pos.len();
        Farthest {
            metric,
            distance,
            domain,
            grid,
            pos,
            value: MaxTree::new(n, f64::INFINITY),
            owner: vec![0; n],
            measure,
            dw_lambda: metric.eigenvalue_bounds().0,
            ref_lambda: RefLambda::new(metric),
            sites: Vec::new(),
            site_ref: Vec::new(),
            slot: Vec::new(),
            fixed: 0,
            pending: Pending::none(),
            fixed_recorded: true,
            last_pick: f64::INFINITY,
            history: Vec::new(),
            progress: None,
        }
    }

    /// Reports the number of sites to `progress` as the net grows.
    pub fn with_progress(mut self, progress: Option<super::Progress>) -> Self {
        self.progress = progress;
        self
    }

    /// Places fixed sites now, in order (seeds), each followed by its history entry.
    pub fn place_fixed(&mut self, sites: &[[f64; 2]]) {
        for &p in sites {
            self.place(p, compact(self.fixed));
            self.fixed += 1;
            self.record();
        }
    }

    /// Fixes sites to be placed when first needed (`pending.rs`), after those placed so
    /// far; once every other setting is done, and only once.
    pub fn defer_fixed(&mut self, sites: &[[f64; 2]]) {
        assert!(
            self.pending.left() == 0 && !self.sites.is_empty(),
            "deferred sites need placed ones and come once: this is a bug in orphanfree"
        );
        let measures: Vec<(f64, [f64; 3])> = sites
            .iter()
            .map(|&p| {
                let (_, lambda, q) = self.measure_of(p);
                (lambda, q)
            })
            .collect();
        self.pending = Pending::new(
            sites.to_vec(),
            measures.iter().map(|m| m.1).collect(),
            measures.iter().map(|m| m.0).collect(),
            self.domain.min(),
            self.domain.max(),
        );
        self.fixed += sites.len();
        self.fixed_recorded = sites.is_empty();
    }

    /// How many sites the net has so far, pending fixed sites included.
    fn count(&self) -> usize {
        self.sites.len() + self.pending.left()
    }

    /// Places the start site, the candidate at `p`, as if picked first.
    pub fn place_start(&mut self, p: [f64; 2]) {
        self.place(p, GREEDY);
        self.record();
    }

    /// The current maximum of the approximate values (infinite before the first site,
    /// 0 when every candidate is a site).
    pub fn current_max(&self) -> f64 {
        if self.sites.is_empty() {
            f64::INFINITY
        } else {
            self.value.max()
        }
    }

    /// How distances from a site at `p` are estimated: its tensor's reference (the
    /// uniform one when measured at the candidates), the rigorous `lambda_lo` that
    /// prunes its box, and its approximate entries (per-site measure only).
    fn measure_of(&self, p: [f64; 2]) -> (TensorRef, f64, [f64; 3]) {
        // the site's own tensor matters only when distances are measured per site
        let r = match self.measure {
            Measure::PerSite => self.metric.refs_at(p).first().copied().unwrap_or(TensorRef::Uniform),
            Measure::PerCandidate(_) => TensorRef::Uniform,
        };
        let lambda = match self.measure {
            Measure::PerSite if self.distance == Distance::LabelleShewchuk => self.ref_lambda.get(r),
            _ => self.dw_lambda,
        };
        let q = match self.measure {
            Measure::PerSite => approx_entries(&self.metric.source_at(r, p)),
            Measure::PerCandidate(_) => [0.0; 3],
        };
        (r, lambda, q)
    }

    /// The estimate of `d_v(c)` for a site at `p` with entries `q` (per-site measure)
    /// and the candidate at position `c`: what the relaxation compares.
    #[inline(always)]
    fn estimate(&self, p: [f64; 2], q: &[f64; 3], c: usize) -> f64 {
        let (dx, dy) = (self.pos[c][0] - p[0], self.pos[c][1] - p[1]);
        match &self.measure {
            Measure::PerSite => quad_f64(q, dx, dy),
            Measure::PerCandidate(pc) => pc
                .range(c)
                .map(|t| quad_f64(&pc.approx[t], dx, dy))
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// Places a site at `p` with `slot` (its fixed index, or [`GREEDY`]) and lowers the
    /// values it improves.
    fn place(&mut self, p: [f64; 2], slot: u32) {
        let m = self.current_max();
        let (r, lambda, q) = self.measure_of(p);
        let k = compact(self.sites.len());
        self.sites.push(p);
        self.site_ref.push(r);
        self.slot.push(slot);
        let (lo, hi) = box_around(p, pruning_radius(m, lambda));
        let (pos, value, owner) = (&self.pos, &mut self.value, &mut self.owner);
        self.grid.for_each_range(lo, hi, |range| {
            let changed = match &self.measure {
                Measure::PerSite => relax(range, value.leaves_mut(), owner, k, |c| {
                    quad_f64(&q, pos[c][0] - p[0], pos[c][1] - p[1])
                }),
                Measure::PerCandidate(pc) => relax(range, value.leaves_mut(), owner, k, |c| {
                    let (dx, dy) = (pos[c][0] - p[0], pos[c][1] - p[1]);
                    pc.range(c)
                        .map(|t| quad_f64(&pc.approx[t], dx, dy))
                        .fold(f64::INFINITY, f64::min)
                }),
            };
            value.refresh(changed);
        });
    }

    /// Appends the current approximate cover radius to the history.
    fn record(&mut self) {
        let max = self.current_max();
        self.history.push(max.sqrt());
    }

    /// Places pending fixed sites until none would lower the value of the current
    /// argmax (`pending.rs`): then the current maximum is the one with every fixed
    /// site placed. The first time, records the history of the fixed sites: `+inf`
    /// (not estimated: they were placed out of order) for all but the last, whose entry
    /// is that maximum.
    fn settle(&mut self) {
        if self.pending.left() == 0 {
            return;
        }
        loop {
            let m = self.current_max();
            if m <= 0.0 {
                break;
            }
            let c = self.value.argmax();
            let pending = &self.pending;
            let found = pending.improving(self.pos[c], m, |v| self.estimate(pending.pos(v), &pending.q[v], c));
            match found {
                Some(v) => self.place_pending(v),
                None => break,
            }
        }
        if !self.fixed_recorded {
            self.fixed_recorded = true;
            self.history = vec![f64::INFINITY; self.fixed - 1];
            self.record();
        }
    }

    /// Places pending site `v`.
    fn place_pending(&mut self, v: usize) {
        let slot = compact(self.fixed - self.pending.total() + v);
        self.pending.mark_placed(v);
        self.place(self.pending.pos(v), slot);
    }

    /// Places every pending fixed site.
    fn flush(&mut self) {
        self.settle();
        for v in self.pending.unplaced() {
            self.place_pending(v);
        }
    }

    /// Inserts the farthest candidate; `false` when every candidate is covered at
    /// distance 0 (all are sites), so nothing was inserted.
    pub fn insert_farthest(&mut self) -> bool {
        self.settle();
        let m = self.current_max();
        if m <= 0.0 {
            return false;
        }
        let c = self.value.argmax();
        self.place(self.pos[c], GREEDY);
        self.last_pick = m;
        self.settle();
        self.record();
        true
    }

    /// Whether the approximate rule is met.
    fn reached(&mut self, stop: StopAt) -> bool {
        self.settle();
        match stop {
            StopAt::Count(n) => self.count() >= n,
            StopAt::Eps(e) => self.current_max() <= e * e,
        }
    }

    /// The last greedy site was picked at exactly the value that is now the maximum:
    /// an exact tie of farthest-point values, under which the packing cannot be strict.
    fn in_tie(&mut self) -> bool {
        self.settle();
        let last = self.last_pick;
        let m = self.current_max();
        last.is_finite() && m > 0.0 && m == last
    }

    /// A rigorous upper bound of `max_c min_v D(v, c)` over the candidates.
    pub fn rigorous_eps(&self) -> f64 {
        let site_tensors: Vec<TensorAt> = match self.measure {
            Measure::PerSite => (0..self.sites.len())
                .map(|s| TensorAt::new(self.metric.source_at(self.site_ref[s], self.sites[s])))
                .collect(),
            Measure::PerCandidate(_) => Vec::new(),
        };
        let mut eps = 0.0f64;
        for c in 0..self.pos.len() {
            let s = self.owner[c] as usize;
            let (p, v) = (self.pos[c], self.sites[s]);
            let upper = match &self.measure {
                Measure::PerSite => distance_enclosure(&site_tensors[s], p, v).1,
                Measure::PerCandidate(pc) => pc
                    .range(c)
                    .map(|t| distance_enclosure(&TensorAt::new(self.metric.source_at(pc.refs[t], p)), p, v).1)
                    .fold(f64::INFINITY, f64::min),
            };
            eps = eps.max(sqrt_up(upper));
        }
        eps
    }

    /// The sites in the net's order: the fixed sites by their index, then the greedy
    /// ones as they were picked.
    fn ordered(&self) -> Vec<[f64; 2]> {
        let mut out = vec![[0.0; 2]; self.fixed];
        for (k, &slot) in self.slot.iter().enumerate() {
            if slot != GREEDY {
                out[slot as usize] = self.sites[k];
            }
        }
        out.extend(
            self.slot
                .iter()
                .zip(&self.sites)
                .filter(|(&slot, _)| slot == GREEDY)
                .map(|(_, &p)| p),
        );
        out
    }

    /// The net: its sites in the net's order (every fixed site placed) and the history
    /// of approximate cover radii, one entry per site (`history[k]` with the first
    /// `k + 1` sites; for deferred fixed sites `+inf`, not estimated, up to the last of
    /// them).
    pub fn net_order(&mut self) -> (Vec<[f64; 2]>, Vec<f64>) {
        self.flush();
        (self.ordered(), std::mem::take(&mut self.history))
    }

    /// The exact packing verdict of the sites (in the net's order) at `eps`, over every
    /// pair not both among the first `exempt`.
    fn packing(&self, eps: f64, exempt: usize) -> Packing {
        let sites = self.ordered();
        let tensors = SiteTensors::new(self.metric, &sites);
        packing(
            self.distance,
            &sites,
            &tensors,
            self.domain.min(),
            self.domain.max(),
            eps,
            exempt,
        )
    }

    /// [`Farthest::insert_farthest`], refused once there are `max_sites` sites.
    fn grow(&mut self, max_sites: usize) -> Result<bool, NetError> {
        self.settle();
        if self.current_max() <= 0.0 {
            Ok(false)
        } else if self.count() >= max_sites {
            Err(NetError::TooManySites {
                limit: max_sites,
                estimate: None,
                radius: Some(self.current_max().sqrt()),
            })
        } else {
            let grew = self.insert_farthest();
            if let Some(p) = &self.progress {
                if self.count() % PROGRESS_EVERY == 0 {
                    p.0(self.count());
                }
            }
            Ok(grew)
        }
    }

    /// Runs the greedy rule to `stop`, then extends it as needed (see
    /// [`super::NetBuilder::build`]) and returns the rigorous `eps` with the exact
    /// packing verdict over every pair not both among the first `exempt` sites of the
    /// net's order (a pair among the fixed sites is reported, a pair with a greedy site
    /// extends the net). Every pending fixed site is placed before `eps` is computed.
    /// Never holds more than `max_sites` sites: a rule that needs more is refused
    /// ([`NetError::TooManySites`]). When the rigorous `eps` overflows (`+inf`), no
    /// insertion can lower it to a finite value: `StopAt::Eps` is refused
    /// ([`NetError::Unbounded`]) and a count is returned with the packing decided at
    /// `+inf` (violated for two or more sites not both exempt).
    pub fn run(&mut self, stop: StopAt, max_sites: usize, exempt: usize) -> Result<(f64, Packing), NetError> {
        loop {
            while !self.reached(stop) && self.grow(max_sites)? {}
            while self.in_tie() && self.grow(max_sites)? {}
            self.flush();
            let eps = self.rigorous_eps();
            if eps == f64::INFINITY {
                return match stop {
                    StopAt::Eps(_) => Err(NetError::Unbounded),
                    StopAt::Count(_) => Ok((eps, self.packing(eps, exempt))),
                };
            }
            if let StopAt::Eps(e) = stop {
                if eps > e && self.grow(max_sites)? {
                    continue;
                }
            }
            let verdict = self.packing(eps, exempt);
            match verdict {
                Packing::Violated { j, .. } if j >= self.fixed && self.grow(max_sites)? => continue,
                _ => return Ok((eps, verdict)),
            }
        }
    }
}

/// Lowers the values of the candidates in `range` that the new site `k` improves;
/// returns the subrange that changed (empty if none).
#[inline(always)]
fn relax(range: Range<usize>, value: &mut [f64], owner: &mut [u32], k: u32, d: impl Fn(usize) -> f64) -> Range<usize> {
    let (mut first, mut last) = (usize::MAX, 0);
    for c in range {
        let x = d(c);
        if x < value[c] {
            value[c] = x;
            owner[c] = k;
            first = first.min(c);
            last = c;
        }
    }
    if first == usize::MAX {
        0..0
    } else {
        first..last + 1
    }
}

/// `n0 dx^2 + 2 n1 dx dy + n2 dy^2` in plain `f64` (an estimate).
#[inline(always)]
fn quad_f64(q: &[f64; 3], dx: f64, dy: f64) -> f64 {
    q[0] * dx * dx + 2.0 * q[1] * dx * dy + q[2] * dy * dy
}
