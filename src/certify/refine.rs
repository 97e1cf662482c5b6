//! The adaptive refinement of one root cell: candidates, pairs, and what becomes of
//! each cell (split, leaf, witness, undecided), within the budget.

use super::budget::{Budget, Exhausted};
use super::candidates::Candidate;
use super::cell::{halve_for, Cell, Halve};
use super::cover::{CoverCell, CONSTANT_COVER_DEPTH};
use super::linear::Local;
use super::model::{Enclosures, Model};
use super::orphans::Leaf;
use super::pairs::{SiftScratch, Tests};
use super::probe::Probe;
use crate::walk::Witness;
use rayon::prelude::*;
use std::collections::HashSet;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// What one root cell contributed (or the boundary checks, for piecewise-constant
/// Du/Wang).
#[derive(Default)]
pub(super) struct Partial {
    /// Cells examined.
    pub cells: u64,
    /// Final cells.
    pub leaves: u64,
    /// The largest upper bound of `min_s d_s` over a final cell.
    pub eps2: f64,
    /// The deepest level reached.
    pub deepest: u32,
    /// Verified witnesses.
    pub witnesses: Vec<Witness>,
    /// Boxes of the undecided cells.
    pub undecided: Vec<[[f64; 2]; 2]>,
    /// Sites of pairs the criterion could not clear at the depth limit.
    pub suspects: Vec<usize>,
    /// Second pass: the leaves whose candidates include a recorded site; first pass,
    /// with [`Run::keep_leaves`]: every leaf.
    pub recorded: Vec<Leaf>,
    /// First pass: the root cell's candidates (see [`Root::candidates`]).
    pub root_candidates: Vec<usize>,
    /// Second pass: the cells kept whole at the depth limit that the pass would have
    /// split, and could still be split, with their candidates. They are not in
    /// `recorded`; a deeper pass refines them alone (see [`Root`]), and when there are
    /// none it would make the same cells.
    pub held: Vec<(Cell, Vec<usize>)>,
    /// Why the refinement of this root cell stopped before it was finished, if it did.
    pub stopped: Option<Stop>,
    /// Final cells with their candidates and cover bound, for the cover refinement
    /// (first pass, with a positive cover depth).
    pub cover: Vec<CoverCell>,
}

impl Partial {
    /// A cell left unexamined because the budget ran out: undecided, and with no bound
    /// on the cover radius.
    pub fn open(&mut self, cell: &Cell) {
        self.undecided.push([cell.lo, cell.hi]);
        self.eps2 = f64::INFINITY;
    }

    /// A root cell that was not examined at all.
    fn unexamined(root: &Cell, why: Stop) -> Partial {
        let mut out = Partial {
            stopped: Some(why),
            ..Partial::default()
        };
        out.open(root);
        out
    }
}

/// A cell refined as a root: a root cell of the domain, or in a deeper second pass a cell
/// the pass before held back ([`Partial::held`]), whose depth it carries on from.
#[derive(Clone)]
pub(super) struct Root {
    /// The cell.
    pub cell: Cell,
    /// Every site that can be nearest somewhere in it, if known (the first pass's root
    /// candidates, or a held cell's): then they are not searched for again, and in the
    /// second pass a root where no recorded site can be nearest is skipped at no cost.
    pub candidates: Option<Vec<usize>>,
}

/// Why the refinement of a root cell stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Stop {
    /// It examined as many cells as it was allowed.
    Cap(u64),
    /// The time limit passed.
    Time,
    /// Speculative work of a wave that the budget cannot pay for: discarded.
    Abandoned,
}

/// How many cells a root cell may examine, and, in a wave, the shared count after
/// which speculative work is abandoned; whether the verdict is already negative.
#[derive(Clone, Copy)]
struct Allowance<'a> {
    cells: u64,
    wave: Option<&'a AtomicU64>,
    /// A root cell of an earlier epoch holds a witness: the verdict is negative whatever
    /// this root cell holds, and only an orphan (the second pass) can change it, so
    /// failing pairs are recorded as suspects without being refined or probed, and
    /// crowded cells (whose pairs are not tested) are not split either.
    settled: bool,
}

/// The most root cells refined together in one parallel wave. The report does not
/// depend on how the waves fall (see [`Run::all`]); the size trades the parallel slack
/// at the end of a wave against the speculative work abandoned when the budget runs out.
const WAVE: usize = 256;

/// The first epoch's size in roots; each next epoch is twice the one before, up to
/// [`WAVE`] (see [`Run::all`]).
const FIRST_WAVE: usize = 4;

/// Where the epochs of `total` roots start (epoch `k` is roots `[starts[k], starts[k +
/// 1])`): [`FIRST_WAVE`] roots, twice as many, and so on up to [`WAVE`].
fn epoch_starts(total: usize) -> Vec<usize> {
    let mut starts = vec![0usize];
    while *starts.last().expect("starts at 0") < total {
        let k = starts.len() - 1;
        starts.push(starts[k] + (FIRST_WAVE << k.min(16)).min(WAVE));
    }
    starts
}

/// A cell of a mesh model with more candidates than this is split without testing their
/// pairs (above the depth limit): the pair tests cost `k^2` times the triangles meeting
/// the cell, and
/// so many candidates mean the enclosures are too wide to settle most pairs anyway (on
/// highly anisotropic graded meshes, near shocks and boundary layers). The constant only
/// chooses where to spend work, never what is decided.
const CROWDED: usize = 16;

/// ... and whose pair tests would cost more than this many (candidates squared times
/// triangles): a cell of a net on a coarse mesh, with 20 to 60 candidates under one or
/// two triangles, is still sifted, which usually settles it.
const CROWDED_WORK: usize = 4096;

/// What happens to a cell after its candidates are sifted.
enum Step {
    /// Refine it into quarters.
    Split,
    /// Keep it as a final cell.
    Leaf,
    /// Second pass: keep it for a deeper pass, which would split it.
    Hold,
}

/// A pass of the certificate over the root cells.
pub(super) struct Run<'a> {
    /// The diagram worked on (`probe.work`: the input rescaled by `probe.scale`) and its
    /// enclosures.
    pub enc: &'a Enclosures<'a>,
    /// Finds witnesses and reports them in the input's coordinates.
    pub probe: Probe<'a>,
    /// How many times a root cell may be split.
    pub max_depth: u32,
    /// Extra splits of final cells for the cover bound.
    pub cover_depth: u32,
    /// Second pass: record the leaves of these sites.
    pub record: Option<HashSet<usize>>,
    /// First pass: record every leaf (for the dual, which is built on them).
    pub keep_leaves: bool,
    /// Cells and time left.
    pub budget: Budget,
}

impl Run<'_> {
    /// Runs `phase` on this run with at most `cells` of its budget (a [`Budget::part`],
    /// with the same deadline) and charges what the phase spent ([`Budget::charge`]).
    pub fn within<T>(&mut self, cells: u64, phase: impl FnOnce(&mut Self) -> T) -> T {
        let part = self.budget.part(cells);
        let whole = std::mem::replace(&mut self.budget, part);
        let out = phase(self);
        let part = std::mem::replace(&mut self.budget, whole);
        self.budget.charge(&part, cells);
        out
    }

    /// Whether a cleared cell is still split, only to tighten the cover bound (for the
    /// piecewise-constant Du/Wang model, whose cells are otherwise never refined).
    fn refine_for_cover(&self, cell: &Cell, plan: Option<Halve>, kept: &[usize]) -> bool {
        matches!(self.enc.model, Model::Constant(_))
            && kept.len() > 1
            && cell.depth < self.max_depth.min(CONSTANT_COVER_DEPTH)
            && plan.is_some()
    }

    /// How `cell` (of half-widths `h`) is split, if `f64` can split it: for the mesh
    /// models, along the side that is longer in the metric over it ([`halve_for`]), else
    /// in quarters.
    fn plan(&self, cell: &Cell, h: [f64; 2], local: &Local) -> Option<Halve> {
        let halve = match (&self.enc.model, &local.union) {
            (Model::Linear(_) | Model::Constant(_), Some(u)) => halve_for(h, [u.q[0].hi(), u.q[2].hi()]),
            _ => Halve::Both,
        };
        cell.plan(halve)
    }

    /// A witness for either site of `pair` from the cell's centre or corners.
    fn witness_in(&self, cell: &Cell, pair: (usize, usize)) -> Option<Witness> {
        cell.points()
            .into_iter()
            .find_map(|q| self.probe.witness(pair.0, q).or_else(|| self.probe.witness(pair.1, q)))
    }

    /// Refines one root cell depth first (never inlined, so that profiles show the cost
    /// of the refinement apart from the thread pool's).
    #[inline(never)]
    fn root(&self, root_in: &Root, scratch: &mut SiftScratch, allowance: Allowance<'_>) -> Partial {
        let mut out = Partial::default();
        let Some((candidates, local)) = self.start(root_in) else {
            return out;
        };
        if self.record.is_none() {
            out.root_candidates = candidates.clone();
        }
        // the metric over the root cell serves its first examination
        let mut root_local = Some(local);
        let mut stack = vec![(root_in.cell, candidates)];
        while let Some((cell, cands)) = stack.pop() {
            if let Some(why) = self.stop(&out, allowance) {
                out.stopped = Some(why);
                out.open(&cell);
                for (rest, _) in stack.drain(..) {
                    out.open(&rest);
                }
                break;
            }
            out.cells += 1;
            // cells split off around a tiny region count the levels above it, which the
            // depth limit bounds but which were not refined: the deepest refined level
            out.deepest = out.deepest.max(cell.depth.min(self.max_depth));
            let (c, h) = cell.centre();
            let local = root_local.take().unwrap_or_else(|| self.enc.local(&cell));
            let plan = self.plan(&cell, h, &local);
            let (kept, u) = self.enc.cell_candidates(&cands, &cell, &local);
            if self.none_recorded(kept.iter().map(|k| k.site)) {
                // second pass: no recorded site can be nearest here, so nothing here
                // belongs to the regions searched
                continue;
            }
            let settled = allowance.settled || !out.witnesses.is_empty();
            // at the first pass's depth limit, before the verdict is settled, even a
            // crowded cell's pairs are tested: that is where witnesses are looked for
            let untested = self.record.is_some() || settled || self.may_split(&cell, plan);
            let (kept, step) = if untested && self.crowded(&kept, &local) {
                (
                    kept.iter().map(|k| k.site).collect(),
                    self.crowded_step(&cell, plan, settled),
                )
            } else {
                let tests = self.record.as_ref().map_or(Tests::All, Tests::Focus);
                let (kept, failing) = self.enc.sift(kept, c, h, &local, scratch, tests);
                let step = self.step(&cell, plan, &kept, failing, settled, &mut out);
                (kept, step)
            };
            match step {
                Step::Split => {
                    let halve = plan.expect("only a cell f64 can split is split");
                    stack.extend(cell.split_by(halve).map(|child| (child, kept.clone())));
                }
                Step::Leaf => self.leaf(&cell, kept, u, &mut out),
                Step::Hold => out.held.push((cell, kept)),
            }
        }
        out
    }

    /// A root cell's candidates and the metric over it; `None` in the second pass when
    /// no recorded site can be nearest in it (known from the first pass's candidates
    /// when given, without building anything).
    fn start(&self, root: &Root) -> Option<(Vec<usize>, Local)> {
        if root
            .candidates
            .as_ref()
            .is_some_and(|known| self.none_recorded(known.iter().copied()))
        {
            return None;
        }
        let local = self.enc.local(&root.cell);
        let candidates = match &root.candidates {
            Some(known) => known.clone(),
            None => self.enc.root_candidates(&root.cell, &local),
        };
        (!self.none_recorded(candidates.iter().copied())).then_some((candidates, local))
    }

    /// Second pass: whether none of `sites` is a recorded site (so nothing where only
    /// they can be nearest belongs to the regions searched). Always `false` in the first
    /// pass.
    fn none_recorded(&self, mut sites: impl Iterator<Item = usize>) -> bool {
        self.record.as_ref().is_some_and(|r| !sites.any(|s| r.contains(&s)))
    }

    /// Why the refinement must stop before the next cell, if it must: this root's cells
    /// are spent, the wave's are, or the time is up.
    fn stop(&self, out: &Partial, allowance: Allowance<'_>) -> Option<Stop> {
        if out.cells >= allowance.cells {
            Some(Stop::Cap(allowance.cells))
        } else if allowance
            .wave
            .is_some_and(|used| used.fetch_add(1, Ordering::Relaxed) >= allowance.cells)
        {
            Some(Stop::Abandoned)
        } else if self.budget.out_of_time() {
            Some(Stop::Time)
        } else {
            None
        }
    }

    /// What becomes of a crowded cell ([`Run::crowded`]), whose pairs are not tested.
    ///
    /// Too many candidates for their pairs to be worth testing: the metric's enclosure
    /// over the cell is too wide to separate them, and the quarters will be cheaper
    /// (splitting is always sound). Once the verdict is `settled` negative (first pass),
    /// splitting would only look for more suspects, and the orphan search starts from
    /// the witnessed sites: the cell stays final. At the depth limit of the second pass
    /// it is held for a deeper pass, or, when `f64` cannot split it, kept final. A final
    /// crowded cell keeps all its candidates, a superset of the sites that can be nearest
    /// in it, which can only join pieces of a region, never cut one off.
    fn crowded_step(&self, cell: &Cell, plan: Option<Halve>, settled: bool) -> Step {
        if self.record.is_none() && settled {
            return Step::Leaf;
        }
        if self.may_split(cell, plan) {
            Step::Split
        } else if plan.is_some() {
            Step::Hold
        } else {
            Step::Leaf
        }
    }

    /// Whether a cell may be split: above the depth limit, and while `f64` can split it
    /// (`plan`, [`Run::plan`]).
    fn may_split(&self, cell: &Cell, plan: Option<Halve>) -> bool {
        cell.depth < self.max_depth && plan.is_some()
    }

    /// Whether a cell's candidates are too many for their pair tests ([`CROWDED`],
    /// [`CROWDED_WORK`]): for the mesh models, whose pair tests run once per triangle
    /// meeting the cell.
    fn crowded(&self, kept: &[Candidate], local: &Local) -> bool {
        let (k, t) = (kept.len(), local.triangles.len().max(1));
        k > CROWDED && k * k * t > CROWDED_WORK && matches!(self.enc.model, Model::Linear(_) | Model::Constant(_))
    }

    /// Whether a cell is split or becomes a leaf, recording witnesses, suspects and
    /// undecided cells on the way. `settled`: the verdict is already negative, by a
    /// witness of an earlier epoch ([`Allowance::settled`]) or of this root cell.
    fn step(
        &self,
        cell: &Cell,
        plan: Option<Halve>,
        kept: &[usize],
        failing: Option<(usize, usize)>,
        settled: bool,
        out: &mut Partial,
    ) -> Step {
        if let Some(record) = &self.record {
            return self.second_pass_step(record, cell, plan, kept, failing.is_some());
        }
        let Some(pair) = failing else {
            // piecewise-constant Du/Wang: nothing to prove inside cells, but shared
            // cells are refined a little to tighten the cover-radius bound
            return if self.refine_for_cover(cell, plan, kept) {
                Step::Split
            } else {
                Step::Leaf
            };
        };
        if settled {
            // the verdict is already negative (a witness of an earlier epoch, or of this
            // root cell, which depends on this root alone and not on how threads finish):
            // refining this pair further would prove nothing new
            out.suspects.extend([pair.0, pair.1]);
            return Step::Leaf;
        }
        if !self.may_split(cell, plan) {
            out.suspects.extend([pair.0, pair.1]);
            match self.witness_in(cell, pair) {
                Some(w) => out.witnesses.push(w),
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
                out.witnesses.push(w);
                Step::Leaf
            }
            None => Step::Split,
        }
    }

    /// [`Run::step`] in the second pass: refine only where a recorded site competes, as
    /// deep as the first pass could, so its pieces are separated as finely as possible.
    /// A cell it would have split but for the depth limit is held ([`Partial::held`]).
    fn second_pass_step(
        &self,
        record: &HashSet<usize>,
        cell: &Cell,
        plan: Option<Halve>,
        kept: &[usize],
        failing: bool,
    ) -> Step {
        let competes = kept.len() > 1 && kept.iter().any(|s| record.contains(s));
        let refine = competes && (failing || self.refine_for_cover(cell, plan, kept));
        if refine && self.may_split(cell, plan) {
            Step::Split
        } else if refine && plan.is_some() {
            Step::Hold
        } else {
            Step::Leaf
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
        let keep = match &self.record {
            Some(record) => kept.iter().any(|s| record.contains(s)),
            None => self.keep_leaves,
        };
        if keep {
            out.recorded.push(Leaf {
                lo: cell.lo,
                hi: cell.hi,
                kept,
            });
        }
    }

    /// Processes every root cell, in parallel, spending the cell budget as if they were
    /// refined one after another in their order (module `budget`): root `i` may examine
    /// what roots `0..i` left, so the result is the same for every thread count.
    ///
    /// A wave of [`WAVE`] roots runs in parallel, each allowed what was left when the
    /// wave began; the wave also counts its cells together, and once they exceed that,
    /// the roots still running abandon their work (it could not all be paid for). Then,
    /// in root order, a root is accepted when it finished within what is left now, or
    /// stopped at exactly that allowance. The first root that is not is refined again,
    /// alone, with exactly what is left (its refinement is deterministic, so this is the
    /// sequential run's result), and the next wave starts after it. Roots not reached
    /// when the budget is spent are reported unexamined. A time limit stops roots
    /// wherever they are; the run then reports `Time` and is not reproducible.
    ///
    /// The roots fall into epochs of [`FIRST_WAVE`], twice as many, and so on up to
    /// [`WAVE`] roots, fixed by the roots' order alone; a wave never spans two. Once a
    /// root of an earlier epoch holds a witness, the verdict is negative whatever the
    /// rest holds (only an orphan can still change it, and the second pass looks for
    /// those around every suspect): the roots of later epochs record their failing
    /// pairs as suspects without refining them. Which roots are so settled depends on
    /// the epochs only, never on how the waves fell, so the report is still the same
    /// for every thread count.
    pub fn all(&self, roots: &[Root], progress: &(dyn Fn(usize, usize) + Sync)) -> Vec<Partial> {
        let total = roots.len();
        let done = AtomicUsize::new(0);
        let report = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
        let mut out: Vec<Partial> = Vec::with_capacity(total);
        let mut scratch = SiftScratch::default();
        let starts = epoch_starts(total);
        while out.len() < total {
            let next = out.len();
            let left = self.budget.left();
            if left == 0 || self.budget.out_of_time() {
                let why = if left == 0 { Stop::Cap(0) } else { Stop::Time };
                out.extend(roots[next..].iter().map(|r| Partial::unexamined(&r.cell, why)));
                break;
            }
            // the rest of the epoch of `next`; settled by the epochs before it
            let epoch = starts.partition_point(|&s| s <= next) - 1;
            let settled = out[..starts[epoch]].iter().any(|p| !p.witnesses.is_empty());
            let wave = &roots[next..starts[epoch + 1].min(total)];
            let used = AtomicU64::new(0);
            let allowance = Allowance {
                cells: left,
                wave: Some(&used),
                settled,
            };
            let parts: Vec<Partial> = wave
                .par_iter()
                .map_init(SiftScratch::default, |scratch, root| {
                    self.root(root, scratch, allowance)
                })
                .collect();
            for (cell, part) in wave.iter().zip(parts) {
                let left = self.budget.left();
                let fits = match part.stopped {
                    None => part.cells <= left,
                    Some(Stop::Cap(cap)) => cap == left,
                    Some(Stop::Time) => true,
                    Some(Stop::Abandoned) => false,
                };
                if fits {
                    self.budget.spend(part.cells);
                    out.push(part);
                    report();
                    continue;
                }
                // the sequential run's result for this root: refined with exactly what
                // is left, which ends the wave (what follows was computed with more)
                let part = self.root(
                    cell,
                    &mut scratch,
                    Allowance {
                        cells: left,
                        wave: None,
                        settled,
                    },
                );
                self.budget.spend(part.cells);
                out.push(part);
                report();
                break;
            }
        }
        if out.iter().any(|p| matches!(p.stopped, Some(Stop::Cap(_)))) {
            self.budget.exhaust(Exhausted::Cells);
        }
        out
    }
}
