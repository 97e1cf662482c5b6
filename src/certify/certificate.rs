//! The whole-domain certificate of star-shapedness (`docs/certificate.md`).
//!
//! # What is proved
//!
//! For distances that are continuous in the point (Labelle/Shewchuk with any metric,
//! Du/Wang with a uniform or piecewise-linear metric) on a convex domain: if at every point `p` of
//! `R_v ∩ R_w` (`v != w`) the derivative of `g_vw = d_w - d_v` along the ray from `v` is
//! strictly negative, `∇g_vw(p)·(p - v) < 0`, then `R_v` is star-shaped from `v`, hence
//! connected: it has no orphan. (Along a ray from `v` let `F = min_w g_vw`, with
//! `F(0) > 0`. If the ray left `R_v` and came back, `F` would vanish at the first return
//! point `s` with some tied `w`. The criterion makes every tied `g_vw` positive just before
//! `s`, so `F > 0` just before `s`: a contradiction.)
//!
//! # How
//!
//! The domain is covered by a grid of about one cell per site, and each cell is refined
//! adaptively into quarters. For a cell `C`, centred-form enclosures of every `d_s` over
//! `C` ([`super::centered`]) give the *candidates*: the sites whose lower bound does not
//! exceed the smallest upper bound. No other site is nearest anywhere in `C`. A cell with
//! one candidate is done. Otherwise every candidate pair `(v, w)` must satisfy one of two
//! conditions on all of `C`:
//!
//! - `g_vw` has no zero, so the bisector misses `C`;
//! - both radial derivatives are strictly negative, for `v` and for `w`.
//!
//! If neither holds the cell is split. At the depth limit the cell's centre and corners
//! are walked exactly ([`super::walk`]) looking for a witness. If none is found, the cell
//! is reported as undecided.
//!
//! The enclosures are rigorous (outward rounding), so a `Certified` verdict is a proof for
//! the exact `f64` input. The cells also give an upper bound on the cover radius: every
//! point of `C` is within `min_s hi(d_s, C)` of some site.

use super::budget::{Budget, Exhausted};
use super::centered::Centered;
use super::jumps::check_boundaries;
use super::linear::{self, LinearModel, LocalMetric};
use super::orphans::{orphans_of, Leaf, Orphan};
use super::probe::Probe;
use super::witness::Witness;
use crate::arith::{Interval, Scalar};
use crate::diagram::{Diagram, Distance};
use crate::error::InputError;
use crate::metric::{MetricField, ScaledTensor};
use crate::scaling::Scale;
use rayon::prelude::*;
use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// What the certificate proved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every region is star-shaped from its site (hence connected: no orphans).
    Certified,
    /// At least one region is proven disconnected.
    Orphans,
    /// A segment witness proves some region is not star-shaped; no disconnection was
    /// proven.
    NotStarShaped,
    /// Neither a proof nor a witness within the depth limit.
    Undecided,
}

impl Verdict {
    /// The name used in JSON output.
    pub fn as_str(&self) -> &'static str {
        match self {
            Verdict::Certified => "certified",
            Verdict::Orphans => "orphans",
            Verdict::NotStarShaped => "not_star_shaped",
            Verdict::Undecided => "undecided",
        }
    }
}

/// Counters of a certificate run.
#[derive(Clone, Debug, PartialEq)]
pub struct CertifyStats {
    /// Cells examined (every level of the refinement).
    pub cells: u64,
    /// Leaf cells (the final cover of the domain).
    pub leaves: u64,
    /// `cells / sites`.
    pub cells_per_site: f64,
    /// A rigorous upper bound of the cover radius `max_p min_v D(v, p)`, `D = sqrt(d)`.
    pub eps_upper: f64,
    /// The deepest refinement level reached (root cells are level 0).
    pub deepest: u32,
    /// The depth limit used.
    pub max_depth: u32,
    /// Which limit of the budget stopped the run, if one did. The verdict is then
    /// `Undecided` (every cell not examined is listed as undecided) unless a witness was
    /// found, and orphans are not searched for.
    pub exhausted: Option<Exhausted>,
}

/// The outcome of [`certify`].
#[derive(Clone, Debug, PartialEq)]
pub struct Certificate {
    /// The verdict.
    pub verdict: Verdict,
    /// Verified segment witnesses, at most one per (site, competitor) pair, sorted.
    pub witnesses: Vec<Witness>,
    /// Proven orphans.
    pub orphans: Vec<Orphan>,
    /// Bounding boxes `[[x0, y0], [x1, y1]]` of the undecided cells.
    pub undecided: Vec<[[f64; 2]; 2]>,
    /// Counters.
    pub stats: CertifyStats,
}

/// A progress callback, `progress(done, total)` in root cells.
type Progress<'a> = Arc<dyn Fn(usize, usize) + Send + Sync + 'a>;

/// Options of [`certify`], built from [`CertifyOptions::default`] with one method per
/// setting. The lifetime is that of the [progress callback](CertifyOptions::progress),
/// if any.
#[derive(Clone)]
pub struct CertifyOptions<'a> {
    max_depth: u32,
    cover_depth: u32,
    max_cells: Option<u64>,
    time_limit: Option<Duration>,
    progress: Option<Progress<'a>>,
}

impl Default for CertifyOptions<'_> {
    /// Depth limit 10 (a root cell may be refined into 4^10, about a million, pieces);
    /// no extra refinement for the cover bound; a budget of
    /// [`CertifyOptions::DEFAULT_CELLS_PER_SITE`] cells per site plus
    /// [`CertifyOptions::DEFAULT_CELLS_BASE`]; no time limit; no progress callback.
    fn default() -> Self {
        CertifyOptions {
            max_depth: 10,
            cover_depth: 0,
            max_cells: None,
            time_limit: None,
            progress: None,
        }
    }
}

impl std::fmt::Debug for CertifyOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CertifyOptions")
            .field("max_depth", &self.max_depth)
            .field("cover_depth", &self.cover_depth)
            .field("max_cells", &self.max_cells)
            .field("time_limit", &self.time_limit)
            .field("progress", &self.progress.as_ref().map(|_| "Fn(done, total)"))
            .finish()
    }
}

impl PartialEq for CertifyOptions<'_> {
    /// Equal limits; the progress callback, which does not affect the result, is not
    /// compared.
    fn eq(&self, other: &Self) -> bool {
        (self.max_depth, self.cover_depth, self.max_cells, self.time_limit)
            == (other.max_depth, other.cover_depth, other.max_cells, other.time_limit)
    }
}

impl<'a> CertifyOptions<'a> {
    /// How many times a root cell may be split in four (default 10).
    pub fn max_depth(mut self, depth: u32) -> Self {
        self.max_depth = depth;
        self
    }

    /// How many extra times a final cell may be split in four only to tighten the cover
    /// radius bound `eps_upper` (default 0). The result is the bound that splitting every
    /// final cell that many times would give, but only the cells that hold the maximum
    /// are split (branch and bound), so each level costs little; it typically halves the
    /// bound's excess.
    pub fn cover_depth(mut self, depth: u32) -> Self {
        self.cover_depth = depth;
        self
    }

    /// Cells per site in the default cell budget. Certificates of orphan-free diagrams
    /// typically examine 20 to 100 cells per site; the budget is a safety net against
    /// inputs that would refine whole areas to the depth limit.
    pub const DEFAULT_CELLS_PER_SITE: u64 = 1000;

    /// The fixed part of the default cell budget.
    pub const DEFAULT_CELLS_BASE: u64 = 1_000_000;

    /// The most cells the run may examine (both passes together; default
    /// `DEFAULT_CELLS_PER_SITE * sites + DEFAULT_CELLS_BASE`; `u64::MAX` for no limit).
    /// When it is reached, every cell not yet examined is reported undecided and
    /// [`CertifyStats::exhausted`] says so.
    pub fn max_cells(mut self, cells: u64) -> Self {
        self.max_cells = Some(cells);
        self
    }

    /// The longest the run may take (default: no limit), with the same effect as the
    /// cell limit when it is reached. Checked before each cell, so a run overshoots it
    /// by at most one cell's work per thread.
    pub fn time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// Calls `progress(done, total)` as root cells finish (default: no callback): `total`
    /// is the number of root cells, and `done` counts up to it (the second pass, which
    /// looks for orphans, does not report). It is called from worker threads, in no
    /// particular order of `done`, and does not affect the result.
    ///
    /// ```
    /// use orphanfree::{certify, CertifyOptions, Diagram, Distance, Domain, MetricField, Tensor};
    /// use std::sync::atomic::{AtomicUsize, Ordering};
    /// let d = Diagram::new(Distance::DuWang, Domain::unit(), vec![[0.25, 0.5], [0.75, 0.5]], MetricField::Uniform(Tensor::new(1.0, 0.0, 1.0)?))?;
    /// let finished = AtomicUsize::new(0);
    /// let options = CertifyOptions::default().progress(|_done, _total| {
    ///     finished.fetch_add(1, Ordering::Relaxed);
    /// });
    /// certify(&d, &options)?;
    /// assert!(finished.load(Ordering::Relaxed) > 0);
    /// # Ok::<(), orphanfree::InputError>(())
    /// ```
    pub fn progress(mut self, progress: impl Fn(usize, usize) + Send + Sync + 'a) -> Self {
        self.progress = Some(Arc::new(progress));
        self
    }

    /// The cell budget for a diagram of `sites` sites.
    fn cells_for(&self, sites: usize) -> u64 {
        self.max_cells.unwrap_or_else(|| {
            (sites as u64)
                .saturating_mul(Self::DEFAULT_CELLS_PER_SITE)
                .saturating_add(Self::DEFAULT_CELLS_BASE)
        })
    }
}

/// The interval tensors the enclosures use.
enum Model {
    /// One tensor per site (Labelle/Shewchuk).
    PerSite(Vec<[Interval; 3]>),
    /// One tensor for every site and point (uniform Du/Wang).
    Shared([Interval; 3]),
    /// The metric at the point, piecewise linear (Du/Wang): the radial criterion is
    /// checked in every cell.
    Linear(LinearModel),
    /// The metric at the point, piecewise constant (Du/Wang), as a linear model with
    /// constant elements: inside elements nothing is to prove, and [`super::jumps`]
    /// checks the element boundaries.
    Constant(LinearModel),
}

impl Model {
    fn tensor(&self, s: usize) -> &[Interval; 3] {
        match self {
            Model::PerSite(ts) => &ts[s],
            Model::Shared(t) => t,
            Model::Linear(_) | Model::Constant(_) => {
                unreachable!("mesh models have no tensor per site: this is a bug in orphanfree")
            }
        }
    }
}

/// Refinement depth used only for the cover bound of piecewise-constant Du/Wang fields.
const COVER_DEPTH: u32 = 5;

/// `n / den` as intervals.
fn divided(t: ScaledTensor<Interval>) -> [Interval; 3] {
    match t.den {
        None => t.n,
        Some(d) => t.n.map(|x| x.div_positive(&d)),
    }
}

#[derive(Clone, Copy, Debug)]
struct Cell {
    lo: [f64; 2],
    hi: [f64; 2],
    depth: u32,
}

impl Cell {
    /// An `f64` centre and half-widths rounded up so that the box `c ± h` contains the cell.
    fn centre(&self) -> ([f64; 2], [f64; 2]) {
        let c = [0.5 * self.lo[0] + 0.5 * self.hi[0], 0.5 * self.lo[1] + 0.5 * self.hi[1]];
        let h = [0, 1].map(|k| (c[k] - self.lo[k]).max(self.hi[k] - c[k]).next_up());
        (c, h)
    }

    /// The four quarters (they cover the cell exactly: they share the f64 split lines).
    fn split(&self) -> [Cell; 4] {
        let (c, _) = self.centre();
        let d = self.depth + 1;
        [
            Cell {
                lo: self.lo,
                hi: c,
                depth: d,
            },
            Cell {
                lo: [c[0], self.lo[1]],
                hi: [self.hi[0], c[1]],
                depth: d,
            },
            Cell {
                lo: [self.lo[0], c[1]],
                hi: [c[0], self.hi[1]],
                depth: d,
            },
            Cell {
                lo: c,
                hi: self.hi,
                depth: d,
            },
        ]
    }

    fn points(&self) -> [[f64; 2]; 5] {
        let (c, _) = self.centre();
        [c, self.lo, self.hi, [self.lo[0], self.hi[1]], [self.hi[0], self.lo[1]]]
    }
}

/// What one root cell contributed.
#[derive(Default)]
struct Partial {
    cells: u64,
    leaves: u64,
    eps2: f64,
    deepest: u32,
    witnesses: Vec<Witness>,
    undecided: Vec<[[f64; 2]; 2]>,
    /// Sites of pairs the criterion could not clear at the depth limit.
    suspects: Vec<usize>,
    /// Leaves whose candidates include a recorded site (second pass only).
    recorded: Vec<Leaf>,
    /// The budget ran out before this root cell was finished.
    stopped: bool,
    /// Final cells with their candidates and cover bound, for the cover refinement
    /// (first pass, with a positive cover depth).
    cover: Vec<CoverCell>,
}

/// A final cell for the cover bound's refinement: an upper bound of `min_s d_s` on it,
/// its candidates, and how many times it was split for the cover alone.
struct CoverCell {
    bound: f64,
    cell: Cell,
    kept: std::sync::Arc<[usize]>,
    extra: u32,
}

impl Partial {
    /// A cell left unexamined because the budget ran out: undecided, and with no bound
    /// on the cover radius.
    fn open(&mut self, cell: &Cell) {
        self.undecided.push([cell.lo, cell.hi]);
        self.eps2 = f64::INFINITY;
    }
}

/// A site that can be nearest in a cell, with `d_s` over the cell as a centred form
/// when the model has one tensor per site (`None` for piecewise-linear models).
struct Candidate {
    site: usize,
    form: Option<Centered>,
    /// Encloses `d_s` over the cell.
    range: Interval,
}

/// What happens to a cell after its candidates are sifted.
enum Step {
    /// Refine it into quarters.
    Split,
    /// Keep it as a final cell.
    Leaf,
}

/// What a candidate pair does in a cell.
enum Pair {
    /// This site is strictly farther than the other on the whole cell.
    Dominated(usize),
    /// The bisector may meet the cell, but both radial derivatives are negative there.
    Safe,
    /// Neither could be proven.
    Fails,
}

struct Run<'a> {
    /// The diagram worked on: the input rescaled by `probe.scale`.
    diagram: &'a Diagram,
    /// Finds witnesses and reports them in the input's coordinates.
    probe: Probe<'a>,
    model: Model,
    lambda_lo: f64,
    max_depth: u32,
    cover_depth: u32,
    /// Sites with the same class have the same (plain, input) tensor.
    tensor_class: Vec<TensorClass>,
    /// Second pass: record the leaves of these sites.
    record: Option<&'a HashSet<usize>>,
    /// Cells and time left.
    budget: Budget,
}

fn offset(c: [f64; 2], s: [f64; 2]) -> [Interval; 2] {
    [
        Interval::from_f64(c[0]).sub(&Interval::from_f64(s[0])),
        Interval::from_f64(c[1]).sub(&Interval::from_f64(s[1])),
    ]
}

impl Run<'_> {
    fn site(&self, s: usize) -> [f64; 2] {
        self.diagram.sites()[s]
    }

    /// Whether a cleared cell is still split, only to tighten the cover bound (for the
    /// piecewise-constant Du/Wang model, whose cells are otherwise never refined).
    fn refine_for_cover(&self, cell: &Cell, kept: &[usize]) -> bool {
        matches!(self.model, Model::Constant(_)) && kept.len() > 1 && cell.depth < self.max_depth.min(COVER_DEPTH)
    }

    /// The metric under each triangle meeting the cell (piecewise-linear models only).
    fn local(&self, cell: &Cell, c: [f64; 2], h: [f64; 2]) -> Vec<LocalMetric> {
        match &self.model {
            Model::Linear(m) | Model::Constant(m) => m.local(cell.lo, cell.hi, c, h),
            _ => Vec::new(),
        }
    }

    /// Encloses `d_s` over the box `c ± h`.
    fn distance_range(&self, s: usize, c: [f64; 2], h: [f64; 2], local: &[LocalMetric]) -> Interval {
        self.candidate(s, c, h, local).1
    }

    /// A candidate of the box `c ± h` with the enclosure of its distance, and (for the
    /// models with one tensor per site) `d_s` as a centred form, which the pair tests
    /// reuse.
    fn candidate(&self, s: usize, c: [f64; 2], h: [f64; 2], local: &[LocalMetric]) -> (Candidate, Interval) {
        let b = offset(c, self.site(s));
        match &self.model {
            Model::Linear(_) | Model::Constant(_) => {
                // every point of the cell lies in a triangle meeting it, whose tensor
                // enclosure covers the metric there: the union of those encloses the
                // metric on the whole cell, and one centred form uses it
                let q = local
                    .iter()
                    .map(|l| l.q)
                    .reduce(|x, y| [0, 1, 2].map(|k| x[k].union(&y[k])));
                let range = q.map_or(Interval::ENTIRE, |q| Centered::quadratic(&q, &b).range(h));
                (
                    Candidate {
                        site: s,
                        form: None,
                        range,
                    },
                    range,
                )
            }
            _ => {
                let form = Centered::quadratic(self.model.tensor(s), &b);
                let range = form.range(h);
                (
                    Candidate {
                        site: s,
                        form: Some(form),
                        range,
                    },
                    range,
                )
            }
        }
    }

    /// [`Run::pair`] for a piecewise-linear Du/Wang metric: every triangle meeting the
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

    /// Every site that can be nearest somewhere in `cell`.
    fn root_candidates(&self, cell: &Cell) -> Vec<usize> {
        let (c, h) = cell.centre();
        let local = self.local(cell, c, h);
        crate::site_grid::sites_near_box(
            self.diagram.grid(),
            self.diagram.sites().len(),
            cell.lo,
            cell.hi,
            c,
            self.lambda_lo,
            |s| self.distance_range(s, c, h, &local).hi(),
        )
    }

    fn witness_in(&self, cell: &Cell, pair: (usize, usize)) -> Option<Witness> {
        cell.points()
            .into_iter()
            .find_map(|q| self.probe.witness(pair.0, q).or_else(|| self.probe.witness(pair.1, q)))
    }

    fn root(&self, root: Cell) -> Partial {
        let mut out = Partial::default();
        let candidates = self.root_candidates(&root);
        if self.record.is_some_and(|r| !candidates.iter().any(|s| r.contains(s))) {
            // second pass: only roots where a recorded site can be nearest matter
            return out;
        }
        // pairs of this root cell with a witness already: their cells are not refined
        // further (first pass only; the set is per root cell, so the result does not
        // depend on the order in which threads finish)
        let mut explained: HashSet<(usize, usize)> = HashSet::new();
        let mut stack = vec![(root, candidates)];
        while let Some((cell, cands)) = stack.pop() {
            if !self.budget.charge() {
                out.stopped = true;
                out.open(&cell);
                for (rest, _) in stack.drain(..) {
                    out.open(&rest);
                }
                break;
            }
            out.cells += 1;
            out.deepest = out.deepest.max(cell.depth);
            let (c, h) = cell.centre();
            let local = self.local(&cell, c, h);
            let (kept, u) = self.cell_candidates(&cands, &cell, &local);
            let (kept, failing) = self.sift(kept, c, h, &local);
            match self.step(&cell, &kept, failing, &mut explained, &mut out) {
                Step::Split => {
                    for child in cell.split() {
                        stack.push((child, kept.clone()));
                    }
                }
                Step::Leaf => self.leaf(&cell, kept, u, &mut out),
            }
        }
        out
    }

    /// The candidates of the box `c ± h` among `cands`, sorted by upper bound, and the
    /// smallest upper bound of `min_s d_s` over the box.
    fn cell_candidates(&self, cands: &[usize], cell: &Cell, local: &[LocalMetric]) -> (Vec<Candidate>, f64) {
        let (c, h) = cell.centre();
        // a first upper bound from the candidate nearest the centre (Euclidean; any
        // candidate gives a valid bound), then a cheap lower bound prunes before the
        // centred forms are built: d_s >= lambda_lo |p - s|^2 on the whole cell
        let euclid = |s: usize| {
            let p = self.site(s);
            (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1])
        };
        let u0 = cands
            .iter()
            .copied()
            .min_by(|&a, &b| euclid(a).total_cmp(&euclid(b)))
            .map_or(f64::INFINITY, |s| self.distance_range(s, c, h, local).hi());
        let ranges: Vec<(Candidate, Interval)> = cands
            .iter()
            .filter(|&&s| self.lower_bound(s, cell) <= u0 || u0.is_nan())
            .map(|&s| self.candidate(s, c, h, local))
            .collect();
        let u = ranges.iter().map(|(_, r)| r.hi()).fold(u0, f64::min);
        let mut by_bound: Vec<(f64, Candidate)> = ranges
            .into_iter()
            .filter(|(_, r)| r.lo() <= u)
            .map(|(s, r)| (r.hi(), s))
            .collect();
        by_bound.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.site.cmp(&b.1.site)));
        (by_bound.into_iter().map(|(_, s)| s).collect(), u)
    }

    /// A rigorous lower bound of `d_s` on the cell: `lambda_lo` times the squared
    /// Euclidean distance from the site to the box, every step rounded down (0 when no
    /// positive `lambda_lo` is known).
    fn lower_bound(&self, s: usize, cell: &Cell) -> f64 {
        if self.lambda_lo.is_nan() || self.lambda_lo <= 0.0 {
            return 0.0;
        }
        let p = self.site(s);
        // a rounded difference is within half an ulp of the exact one, so one step down
        // bounds it from below (an overflowed +inf steps down to f64::MAX, still below)
        let gap = |k: usize| {
            let below = (cell.lo[k] - p[k]).next_down();
            let above = (p[k] - cell.hi[k]).next_down();
            below.max(above).max(0.0)
        };
        let (gx, gy) = (gap(0), gap(1));
        let e2 = ((gx * gx).next_down() + (gy * gy).next_down()).next_down();
        (self.lambda_lo * e2.max(0.0)).next_down().max(0.0)
    }

    /// Whether a cell is split or becomes a leaf, recording witnesses, suspects and
    /// undecided cells on the way.
    fn step(
        &self,
        cell: &Cell,
        kept: &[usize],
        failing: Option<(usize, usize)>,
        explained: &mut HashSet<(usize, usize)>,
        out: &mut Partial,
    ) -> Step {
        if let Some(record) = self.record {
            // second pass: refine only where a recorded site competes, as deep as the
            // first pass could, so its pieces are separated as finely as possible
            let competes = kept.len() > 1 && kept.iter().any(|s| record.contains(s));
            let refine = competes && (failing.is_some() || self.refine_for_cover(cell, kept));
            return if refine && cell.depth < self.max_depth {
                Step::Split
            } else {
                Step::Leaf
            };
        }
        let Some(pair) = failing else {
            // piecewise-constant Du/Wang: nothing to prove inside cells, but shared
            // cells are refined a little to tighten the cover-radius bound
            return if self.refine_for_cover(cell, kept) {
                Step::Split
            } else {
                Step::Leaf
            };
        };
        if explained.contains(&pair) {
            // the region is already proven not star-shaped here: refining this pair
            // further would prove nothing new
            out.suspects.extend([pair.0, pair.1]);
            return Step::Leaf;
        }
        if cell.depth >= self.max_depth {
            out.suspects.extend([pair.0, pair.1]);
            match self.witness_in(cell, pair) {
                Some(w) => {
                    explained.insert(pair);
                    out.witnesses.push(w);
                }
                None => out.undecided.push([cell.lo, cell.hi]),
            }
            return Step::Leaf;
        }
        // probe the centre at every level: a region that is not star-shaped is usually
        // refuted long before the depth limit
        let (c, _) = cell.centre();
        match self.probe.witness(pair.0, c).or_else(|| self.probe.witness(pair.1, c)) {
            Some(w) => {
                out.suspects.extend([pair.0, pair.1]);
                explained.insert(pair);
                out.witnesses.push(w);
                Step::Leaf
            }
            None => Step::Split,
        }
    }

    /// Records a final cell: the cover bound, and its candidates in the second pass.
    fn leaf(&self, cell: &Cell, kept: Vec<usize>, u: f64, out: &mut Partial) {
        out.leaves += 1;
        out.eps2 = out.eps2.max(u);
        if self.record.is_none() && self.cover_depth > 0 {
            out.cover.push(CoverCell {
                bound: u,
                cell: *cell,
                kept: kept.iter().copied().collect(),
                extra: 0,
            });
        }
        if let Some(record) = self.record {
            if kept.iter().any(|s| record.contains(s)) {
                out.recorded.push(Leaf {
                    lo: cell.lo,
                    hi: cell.hi,
                    kept,
                });
            }
        }
    }

    /// An upper bound of `min_s d_s` over `cell` (every site that can be nearest in the
    /// cell is in `kept`, and any one of them bounds the minimum).
    fn cover_bound(&self, cell: &Cell, kept: &[usize]) -> f64 {
        let (c, h) = cell.centre();
        let local = self.local(cell, c, h);
        kept.iter()
            .map(|&s| self.distance_range(s, c, h, &local).hi())
            .fold(f64::INFINITY, f64::min)
    }

    /// The largest upper bound of `min_s d_s` over the final cells, each refined up to
    /// `cover_depth` more times, by branch and bound: the cell with the largest bound is
    /// split (its quarters' bounds capped by its own, so bounds never grow) until the
    /// largest belongs to a cell split `cover_depth` times. Every other cell's bound is
    /// at most that one, and so is every bound its refinement would give: the result is
    /// the maximum over the fully refined cells, for the work of refining only the top.
    fn refine_cover(&self, cells: Vec<CoverCell>) -> f64 {
        use std::collections::BinaryHeap;
        // bounds are non-negative or +inf, whose bit patterns order like their values
        let key = |c: &CoverCell| c.bound.max(0.0).to_bits();
        let mut heap: BinaryHeap<(u64, usize)> = BinaryHeap::new();
        let mut store: Vec<CoverCell> = Vec::with_capacity(cells.len());
        for c in cells {
            heap.push((key(&c), store.len()));
            store.push(c);
        }
        while let Some((_, i)) = heap.pop() {
            let top = &store[i];
            if top.extra >= self.cover_depth || !top.bound.is_finite() {
                return top.bound;
            }
            let (kept, extra, bound) = (top.kept.clone(), top.extra + 1, top.bound);
            for cell in top.cell.split() {
                let child = CoverCell {
                    bound: self.cover_bound(&cell, &kept).min(bound),
                    cell,
                    kept: kept.clone(),
                    extra,
                };
                heap.push((key(&child), store.len()));
                store.push(child);
            }
        }
        0.0
    }

    /// Drops candidates proven strictly farther than another candidate on the whole box,
    /// and returns the first remaining pair that the criterion cannot clear.
    fn sift(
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

/// The radial criterion for the pair `(v, w)` on the box `c ± h`, given `g_vw` as a
/// centred form, `a = c - w` and `b = c - v`: on the bisector (`g_vw = 0`) the
/// derivative along the ray from `v`, `∇g_vw·(p - v)`, is negative, and the one along
/// the ray from `w`, `∇g_vw·(p - w)`, is positive (`g_wv = -g_vw` decreases along it).
/// Only bisector points matter, since `R_v ∩ R_w` lies on it, which
/// [`Centered::range_where_zero`] exploits.
fn radial_criterion(g: &Centered, a: &[Interval; 2], b: &[Interval; 2], h: [f64; 2]) -> bool {
    g.radial(b).range_where_zero(g, h).is_negative() && g.radial(a).range_where_zero(g, h).is_positive()
}

/// Which sites share one tensor (for the shortcut of [`Run::pair`]).
#[derive(Clone, Copy, Debug)]
enum TensorClass {
    /// A plain input tensor, numbered by its value: equal numbers, identical tensors.
    Plain(u32),
    /// An interpolated tensor, never treated as shared.
    Interpolated,
}

impl TensorClass {
    /// Whether both sites are known to have the same tensor.
    fn same(self, other: TensorClass) -> bool {
        matches!((self, other), (TensorClass::Plain(a), TensorClass::Plain(b)) if a == b)
    }
}

/// Equal classes mean identical plain tensors (Labelle/Shewchuk site tensors, or the one
/// tensor of a uniform Du/Wang metric); interpolated tensors get classes of their own.
fn tensor_classes(diagram: &Diagram) -> Vec<TensorClass> {
    let n = diagram.sites().len();
    if diagram.distance() == Distance::DuWang {
        return vec![TensorClass::Plain(0); n];
    }
    let mut seen: std::collections::HashMap<[u64; 3], u32> = std::collections::HashMap::new();
    (0..n)
        .map(|s| match &diagram.site_tensor(s).source {
            crate::metric::TensorSource::Plain(t) => {
                let key = t.entries().map(|x| (x + 0.0).to_bits());
                let next = seen.len() as u32;
                TensorClass::Plain(*seen.entry(key).or_insert(next))
            }
            crate::metric::TensorSource::Interpolated { .. } => TensorClass::Interpolated,
        })
        .collect()
}

/// The root grid: about one cell per site, shaped like the domain.
fn root_cells(diagram: &Diagram) -> Vec<Cell> {
    let (lo, hi) = (diagram.domain().min(), diagram.domain().max());
    let n = diagram.sites().len().max(1) as f64;
    let ratio = ((hi[0] - lo[0]) / (hi[1] - lo[1])).clamp(1e-6, 1e6);
    let nx = ((n * ratio).sqrt().round() as usize).clamp(1, 1 << 12);
    let ny = ((n / nx as f64).round() as usize).clamp(1, 1 << 12);
    let line = |k: usize, i: usize, m: usize| {
        if i == m {
            hi[k]
        } else {
            lo[k] + (hi[k] - lo[k]) * (i as f64 / m as f64)
        }
    };
    let mut cells = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            cells.push(Cell {
                lo: [line(0, i, nx), line(1, j, ny)],
                hi: [line(0, i + 1, nx), line(1, j + 1, ny)],
                depth: 0,
            });
        }
    }
    cells
}

/// Certifies (or refutes) star-shapedness of every region over the whole domain.
///
/// Every combination of distance and metric is supported. The radial criterion covers
/// the continuous ones (Labelle/Shewchuk with every metric, Du/Wang with a uniform or
/// piecewise-linear metric). Du/Wang with a piecewise-constant metric is decided on the
/// element boundaries (module `certify::jumps`, private; see its docs in the source).
/// [`CertifyOptions::progress`] reports progress. Cost: about O(1) cells per site when the regions are comfortably star-shaped; cells
/// are processed in parallel (rayon).
///
/// ```
/// use orphanfree::certify::{certify, CertifyOptions, Verdict};
/// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
/// let sites = vec![[0.2, 0.3], [0.7, 0.6], [0.4, 0.8]];
/// let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), sites, MetricField::Uniform(Tensor::new(2.0, 0.5, 1.0)?))?;
/// let c = certify(&d, &CertifyOptions::default())?;
/// assert_eq!(c.verdict, Verdict::Certified);
/// assert!(c.stats.eps_upper > 0.0);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn certify(diagram: &Diagram, options: &CertifyOptions<'_>) -> Result<Certificate, InputError> {
    // work on an exact power-of-two rescaling whose magnitudes are near 1, so that the
    // floating-point stages keep their precision at every scale (module `scaling`)
    let scale = Scale::normalizing(diagram);
    let rescaled;
    let work = if scale.is_identity() {
        diagram
    } else {
        rescaled = scale
            .apply(diagram)
            .expect("an exact power-of-two rescaling is a valid diagram: this is a bug in orphanfree");
        &rescaled
    };
    let probe = Probe {
        work,
        input: diagram,
        scale,
    };
    let mut certificate = certify_work(probe, options);
    certificate.undecided = certificate
        .undecided
        .into_iter()
        .map(|b| scale.box_to_input(b))
        .collect();
    certificate.stats.eps_upper = scale.distance_to_input_up(certificate.stats.eps_upper);
    Ok(certificate)
}

/// The interval model of the metric that the enclosures use.
fn model(diagram: &Diagram) -> Model {
    match (diagram.distance(), diagram.metric()) {
        (Distance::LabelleShewchuk, _) => Model::PerSite(
            (0..diagram.sites().len())
                .map(|s| divided(diagram.site_tensor(s).source.lift::<Interval>()))
                .collect(),
        ),
        (Distance::DuWang, MetricField::Uniform(t)) => Model::Shared(t.lift()),
        (Distance::DuWang, MetricField::PiecewiseLinear(f)) => {
            Model::Linear(LinearModel::new(f, diagram.domain().min(), diagram.domain().max()))
        }
        (Distance::DuWang, MetricField::PiecewiseConstant(f)) => {
            Model::Constant(LinearModel::constant(f, diagram.domain().min(), diagram.domain().max()))
        }
        (Distance::DuWang, MetricField::PerSite(_)) => {
            unreachable!("per-site metrics are rejected for Du/Wang: this is a bug in orphanfree")
        }
    }
}

/// [`certify`] on `probe.work`; witnesses and orphans come out in the input's
/// coordinates, undecided boxes and the cover bound in the work diagram's.
fn certify_work(probe: Probe<'_>, options: &CertifyOptions<'_>) -> Certificate {
    let diagram = probe.work;
    let lambda_lo = match diagram.distance() {
        Distance::LabelleShewchuk => diagram.site_lambda_lo(),
        Distance::DuWang => diagram.field_eigenvalue_bounds().0,
    };
    let mut run = Run {
        diagram,
        probe,
        model: model(diagram),
        lambda_lo,
        max_depth: options.max_depth,
        cover_depth: options.cover_depth,
        tensor_class: tensor_classes(diagram),
        record: None,
        budget: Budget::new(options.cells_for(diagram.sites().len()), options.time_limit),
    };
    let roots = root_cells(diagram);
    let progress = |done: usize, total: usize| {
        if let Some(p) = &options.progress {
            p(done, total)
        }
    };
    let mut partials = run.all(&roots, &progress);
    if let MetricField::PiecewiseConstant(f) = diagram.metric() {
        if diagram.distance() == Distance::DuWang {
            let jumps = check_boundaries(&run.probe, f, lambda_lo);
            partials.push(Partial {
                witnesses: jumps.witnesses,
                undecided: jumps.undecided,
                suspects: jumps.suspects,
                ..Partial::default()
            });
        }
    }
    let suspects: HashSet<usize> = partials.iter().flat_map(|p| p.suspects.iter().copied()).collect();
    let cover: Vec<CoverCell> = partials.iter_mut().flat_map(|p| std::mem::take(&mut p.cover)).collect();
    let mut certificate = assemble(partials, diagram.sites().len(), options.max_depth);
    if run.cover_depth > 0 && run.budget.exhausted().is_none() && !cover.is_empty() {
        certificate.stats.eps_upper = run.refine_cover(cover).sqrt().next_up();
    }
    if !suspects.is_empty() && run.budget.exhausted().is_none() {
        // second pass: keep the leaves of the suspect sites and look for cut-off pieces
        run.record = Some(&suspects);
        let partials = run.all(&roots, &|_, _| {});
        certificate.stats.cells += partials.iter().map(|p| p.cells).sum::<u64>();
        // a second pass cut short lacks cells, and components of what it has could be
        // joined by the missing ones: it proves nothing
        let complete = partials.iter().all(|p| !p.stopped);
        let leaves: Vec<Leaf> = partials.into_iter().flat_map(|p| p.recorded).collect();
        let mut sorted: Vec<usize> = suspects.iter().copied().collect();
        sorted.sort_unstable();
        if complete {
            certificate.orphans = sorted
                .into_iter()
                .flat_map(|v| orphans_of(&run.probe, v, &leaves))
                .collect();
        }
        if !certificate.orphans.is_empty() {
            certificate.verdict = Verdict::Orphans;
        }
    }
    certificate.stats.cells_per_site = certificate.stats.cells as f64 / diagram.sites().len().max(1) as f64;
    certificate.stats.exhausted = run.budget.exhausted();
    certificate
}

impl Run<'_> {
    /// Processes every root cell in parallel.
    fn all(&self, roots: &[Cell], progress: &(dyn Fn(usize, usize) + Sync)) -> Vec<Partial> {
        let total = roots.len();
        let done = AtomicUsize::new(0);
        roots
            .par_iter()
            .map(|&cell| {
                let p = self.root(cell);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                p
            })
            .collect()
    }
}

fn assemble(partials: Vec<Partial>, sites: usize, max_depth: u32) -> Certificate {
    let mut cells = 0;
    let mut leaves = 0;
    let mut eps2: f64 = 0.0;
    let mut deepest = 0;
    let mut witnesses = Vec::new();
    let mut undecided = Vec::new();
    for p in partials {
        cells += p.cells;
        leaves += p.leaves;
        eps2 = eps2.max(p.eps2);
        deepest = deepest.max(p.deepest);
        witnesses.extend(p.witnesses);
        undecided.extend(p.undecided);
    }
    witnesses.sort_by_key(|w: &Witness| (w.site, w.competitor));
    witnesses.dedup_by_key(|w| (w.site, w.competitor));
    let verdict = if !witnesses.is_empty() {
        Verdict::NotStarShaped
    } else if !undecided.is_empty() {
        Verdict::Undecided
    } else {
        Verdict::Certified
    };
    Certificate {
        verdict,
        witnesses,
        orphans: Vec::new(),
        undecided,
        stats: CertifyStats {
            exhausted: None,
            cells,
            leaves,
            cells_per_site: cells as f64 / sites.max(1) as f64,
            eps_upper: eps2.sqrt().next_up(),
            deepest,
            max_depth,
        },
    }
}
