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

use super::check::{packing, Packing, SiteTensors};
use super::tree::MaxTree;
use super::{sqrt_up, NetError, StopAt};
use crate::diagram::distance_enclosure;
use crate::metric::{approx_entries, MetricField, RefLambda, TensorAt, TensorRef};
use crate::site_grid::{box_around, pruning_radius, SiteGrid};
use crate::{Distance, Domain};
use std::ops::Range;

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

    fn range(&self, c: usize) -> Range<usize> {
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

/// The greedy state. Sites are kept in insertion order.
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
    pub sites: Vec<[f64; 2]>,
    /// Per site: the reference of its tensor (Labelle/Shewchuk and uniform Du/Wang).
    site_ref: Vec<TensorRef>,
    /// Per site: the squared value at which it was picked; infinite for seeds.
    picked: Vec<f64>,
    /// The approximate cover radius over the candidates after each insertion.
    pub history: Vec<f64>,
}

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
            picked: Vec::new(),
            history: Vec::new(),
        }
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

    /// Inserts a site at `p` (a seed, or the farthest candidate picked at squared
    /// value `picked`) and lowers the values it improves.
    pub fn insert(&mut self, p: [f64; 2], picked: f64) {
        let m = self.current_max();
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
        let k = self.sites.len() as u32;
        self.sites.push(p);
        self.site_ref.push(r);
        self.picked.push(picked);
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
        let max = self.current_max();
        self.history.push(max.sqrt());
    }

    /// Inserts the farthest candidate; `false` when every candidate is covered at
    /// distance 0 (all are sites), so nothing was inserted.
    pub fn insert_farthest(&mut self) -> bool {
        let m = self.current_max();
        if m <= 0.0 {
            return false;
        }
        let c = self.value.argmax();
        self.insert(self.pos[c], m);
        true
    }

    /// Whether the approximate rule is met.
    fn reached(&self, stop: StopAt) -> bool {
        match stop {
            StopAt::Count(n) => self.sites.len() >= n,
            StopAt::Eps(e) => self.current_max() <= e * e,
        }
    }

    /// The last greedy site was picked at exactly the value that is now the maximum:
    /// an exact tie of farthest-point values, under which the packing cannot be strict.
    fn in_tie(&self) -> bool {
        let last = self.picked.last().copied().unwrap_or(f64::INFINITY);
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

    /// The exact packing verdict of the current sites at `eps`.
    pub fn packing(&self, eps: f64) -> Packing {
        let tensors = SiteTensors::new(self.metric, &self.sites);
        packing(
            self.distance,
            &self.sites,
            &tensors,
            self.domain.min(),
            self.domain.max(),
            eps,
        )
    }

    /// [`Farthest::insert_farthest`], refused once there are `max_sites` sites.
    fn grow(&mut self, max_sites: usize) -> Result<bool, NetError> {
        if self.current_max() <= 0.0 {
            Ok(false)
        } else if self.sites.len() >= max_sites {
            Err(NetError::TooManySites {
                limit: max_sites,
                estimate: None,
                radius: Some(self.current_max().sqrt()),
            })
        } else {
            Ok(self.insert_farthest())
        }
    }

    /// Runs the greedy rule to `stop`, then extends it as needed (see
    /// [`super::NetBuilder::build`]) and returns the rigorous `eps` with the exact
    /// packing verdict. Never holds more than `max_sites` sites: a rule that needs more
    /// is refused ([`NetError::TooManySites`]). When the rigorous `eps` overflows
    /// (`+inf`), no insertion can lower it to a finite value: `StopAt::Eps` is refused
    /// ([`NetError::Unbounded`]) and a count is returned with the packing decided at
    /// `+inf` (violated for two or more sites).
    pub fn run(&mut self, stop: StopAt, seeds: usize, max_sites: usize) -> Result<(f64, Packing), NetError> {
        loop {
            while !self.reached(stop) && self.grow(max_sites)? {}
            while self.in_tie() && self.grow(max_sites)? {}
            let eps = self.rigorous_eps();
            if eps == f64::INFINITY {
                return match stop {
                    StopAt::Eps(_) => Err(NetError::Unbounded),
                    StopAt::Count(_) => Ok((eps, self.packing(eps))),
                };
            }
            if let StopAt::Eps(e) = stop {
                if eps > e && self.grow(max_sites)? {
                    continue;
                }
            }
            let verdict = self.packing(eps);
            match verdict {
                Packing::Violated { j, .. } if j >= seeds && self.grow(max_sites)? => continue,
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
