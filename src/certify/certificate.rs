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
//! are walked exactly ([`crate::walk`](mod@crate::walk)) looking for a witness. If none is found, the cell
//! is reported as undecided.
//!
//! The enclosures are rigorous (outward rounding), so a `Certified` verdict is a proof for
//! the exact `f64` input. The cells also give an upper bound on the cover radius: every
//! point of `C` is within `min_s hi(d_s, C)` of some site.
//!
//! # Files
//!
//! This file runs the passes and assembles the verdict. The parts: `options.rs`
//! ([`CertifyOptions`]), `cell.rs` (cells and the root grid), `model.rs` (the interval
//! metric and the tensor classes), `candidates.rs` (a cell's candidates), `pairs.rs`
//! (candidate pairs), `cover.rs` (the cover bound) and `refine.rs` (the refinement of
//! one root cell, within the budget).

use super::budget::{Budget, Exhausted};
use super::cell::root_cells;
use super::cover::CoverCell;
use super::jumps::check_boundaries;
use super::model::Enclosures;
use super::options::CertifyOptions;
use super::orphans::{meet, orphans_of, Bounds, Leaf, Orphan};
use super::probe::Probe;
use super::refine::{Partial, Root, Run};
use crate::diagram::{Diagram, Distance};
use crate::metric::MetricField;
use crate::scaling::Scale;
use crate::walk::Witness;
use std::collections::HashSet;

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
/// let c = certify(&d, &CertifyOptions::default());
/// assert_eq!(c.verdict, Verdict::Certified);
/// assert!(c.stats.eps_upper > 0.0);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn certify(diagram: &Diagram, options: &CertifyOptions<'_>) -> Certificate {
    on_work_diagram(diagram, |probe| {
        let scale = probe.scale;
        let enc = Enclosures::new(probe.work);
        let (certificate, _) = certify_work(probe, &enc, options, false);
        to_input(certificate, scale)
    })
}

/// Runs `f` on an exact power-of-two rescaling of `diagram` whose magnitudes are near 1
/// (module `scaling`), so that the floating-point stages keep their precision at every
/// scale: `probe.work` is the rescaled diagram (or `diagram` itself when no rescaling is
/// needed), `probe.input` the diagram given.
pub(crate) fn on_work_diagram<R>(diagram: &Diagram, f: impl FnOnce(Probe<'_>) -> R) -> R {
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
    f(Probe {
        work,
        input: diagram,
        scale,
    })
}

/// A certificate of the work diagram in the input's coordinates (witnesses and orphans
/// already are).
pub(crate) fn to_input(mut certificate: Certificate, scale: Scale) -> Certificate {
    certificate.undecided = certificate
        .undecided
        .into_iter()
        .map(|b| scale.box_to_input(b))
        .collect();
    certificate.stats.eps_upper = scale.distance_to_input_up(certificate.stats.eps_upper);
    certificate
}

/// [`certify`] on `probe.work` with its enclosures `enc`; witnesses and orphans come out in the input's
/// coordinates, undecided boxes and the cover bound in the work diagram's. With
/// `keep_leaves`, also every leaf of the first pass, in the work diagram's coordinates,
/// in root order and each root's refinement order (the same for every thread count).
pub(crate) fn certify_work<'a>(
    probe: Probe<'a>,
    enc: &'a Enclosures<'a>,
    options: &CertifyOptions<'_>,
    keep_leaves: bool,
) -> (Certificate, Vec<Leaf>) {
    let diagram = probe.work;
    let mut run = Run {
        enc,
        probe,
        max_depth: options.max_depth,
        cover_depth: options.cover_depth,
        record: None,
        keep_leaves,
        budget: Budget::new(options.cells_for(diagram.sites().len()), options.time_limit),
    };
    let mut roots: Vec<Root> = root_cells(diagram)
        .into_iter()
        .map(|cell| Root { cell, candidates: None })
        .collect();
    let mut partials = run.all(&roots, &|done, total| options.report(done, total));
    for (root, p) in roots.iter_mut().zip(partials.iter_mut()) {
        // a root left unexamined (the budget) has none recorded: it is not skipped
        root.candidates = Some(std::mem::take(&mut p.root_candidates)).filter(|c| !c.is_empty());
    }
    let leaves: Vec<Leaf> = partials
        .iter_mut()
        .flat_map(|p| std::mem::take(&mut p.recorded))
        .collect();
    run.keep_leaves = false;
    if let MetricField::PiecewiseConstant(f) = diagram.metric() {
        if diagram.distance() == Distance::DuWang {
            let jumps = check_boundaries(&run.probe, f, run.enc.lambda_lo);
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
    // the cover bound is tightened for the nets it serves, whose regions are proven
    // star-shaped; a negative verdict keeps the first pass's bound, still rigorous
    let negative = !certificate.witnesses.is_empty();
    if run.cover_depth > 0 && !negative && run.budget.exhausted().is_none() && !cover.is_empty() {
        certificate.stats.eps_upper = run.enc.refine_cover(cover, run.cover_depth).sqrt().next_up();
    }
    if options.orphan_search && !suspects.is_empty() && run.budget.exhausted().is_none() {
        // the search has an allowance of its own within what the budget leaves
        let allowance = options.orphan_cells_for(certificate.stats.cells);
        run.within(allowance, |run| find_orphans(run, &roots, &suspects, &mut certificate));
    }
    certificate.stats.cells_per_site = certificate.stats.cells as f64 / diagram.sites().len().max(1) as f64;
    certificate.stats.exhausted = run.budget.exhausted();
    (certificate, leaves)
}

/// The depths the second pass tries, shallow first: an orphan proven at a shallow depth
/// settles the verdict, and the deeper passes run only while none is. A pass goes
/// [`ORPHAN_DEPTH_STEP`] levels deeper than the one before, or a quarter deeper once that
/// is more: where the work per level is constant (regions far smaller than the domain,
/// refined along a single path) the passes then cost a bounded multiple of the last
/// one, not a multiple of the depth, and where it doubles per level (along bisectors) a
/// quarter deeper is what the last pass already paid for.
const ORPHAN_DEPTH_STEP: u32 = 5;

/// The depth of the second pass after one to `depth` ([`ORPHAN_DEPTH_STEP`]).
fn next_orphan_depth(depth: u32, max_depth: u32) -> u32 {
    depth.saturating_add(ORPHAN_DEPTH_STEP.max(depth / 4)).min(max_depth)
}

/// The second pass: keeps the leaves of the suspect sites and looks for cut-off pieces
/// of their regions; proven orphans change the verdict to `Orphans`.
///
/// The witnesses' windows come first ([`search_windows`]); when none proves an orphan,
/// the suspects fall into two groups: first the sites of the witnesses (each one's site
/// and competitor), whose regions are already proven not star-shaped, then the others.
/// At each depth ([`next_orphan_depth`], up to the first pass's depth limit) the groups
/// are searched in that order, and the search stops at the first group and depth where
/// some orphan is proven: the verdict is then settled, and the orphans listed are those
/// of that group that depth separates. A deeper pass refines only the cells the pass
/// before held back at its depth limit, and keeps the rest of its cells; a group with
/// none is done. So a negative answer found on a few sites costs a few sites'
/// refinement, not one of every suspect, and each depth pays only for its new cells.
fn find_orphans(run: &mut Run<'_>, roots: &[Root], suspects: &HashSet<usize>, certificate: &mut Certificate) {
    if search_windows(run, roots, certificate) {
        return;
    }
    let witnessed: HashSet<usize> = certificate
        .witnesses
        .iter()
        .flat_map(|w| [w.site, w.competitor])
        .filter(|s| suspects.contains(s))
        .collect();
    let others: HashSet<usize> = suspects.difference(&witnessed).copied().collect();
    let mut groups: Vec<Group> = [witnessed, others]
        .into_iter()
        .filter(|g| !g.is_empty())
        .map(|sites| Group {
            sites,
            leaves: Vec::new(),
            roots: roots.to_vec(),
            fence: Vec::new(),
        })
        .collect();
    let max_depth = run.max_depth;
    let mut depth = max_depth.min(ORPHAN_DEPTH_STEP);
    while !groups.is_empty() {
        let mut deeper = Vec::new();
        for mut group in groups {
            run.max_depth = depth;
            let searched = group.search(run, certificate);
            run.max_depth = max_depth;
            match searched {
                Search::Found(orphans) => {
                    certificate.orphans = orphans;
                    certificate.verdict = Verdict::Orphans;
                    return;
                }
                Search::Deeper => deeper.push(group),
                Search::Done => {}
                // a pass cut short by the budget: the budget is spent, nothing more is searched
                Search::CutShort => return,
            }
        }
        if depth >= max_depth {
            return;
        }
        groups = deeper;
        depth = next_orphan_depth(depth, max_depth);
    }
}

/// The most witnesses whose windows are searched ([`windows`]).
const WINDOWS: usize = 8;

/// The windows may examine this many times the first pass's cells, out of the orphan
/// search's allowance ([`search_windows`]).
const WINDOW_CELLS_PER_CELL: u64 = 2;

/// Before the groups: each witness's site searched alone in a window around the
/// witness's point ([`windows`]), at the first depth, within [`WINDOW_CELLS_PER_CELL`]
/// times the first pass's cells taken from the search's allowance (windows that miss
/// the pieces cost at most that). Returns whether an orphan was proven; the verdict is
/// then `Orphans`, with the orphans of the first window that separates one.
fn search_windows(run: &mut Run<'_>, roots: &[Root], certificate: &mut Certificate) -> bool {
    let allowance = certificate.stats.cells.saturating_mul(WINDOW_CELLS_PER_CELL);
    let max_depth = run.max_depth;
    run.max_depth = max_depth.min(ORPHAN_DEPTH_STEP);
    let found = run.within(allowance, |run| {
        for mut window in windows(&run.probe, roots, &certificate.witnesses) {
            match window.search(run, certificate) {
                Search::Found(orphans) => return Some(orphans),
                // the windows' allowance is spent
                Search::CutShort => return None,
                Search::Deeper | Search::Done => {}
            }
        }
        None
    });
    run.max_depth = max_depth;
    match found {
        Some(orphans) => {
            certificate.orphans = orphans;
            certificate.verdict = Verdict::Orphans;
            true
        }
        None => false,
    }
}

/// One group per witness (the first [`WINDOWS`], one per site and window): its site `v`
/// alone, searched in a window of root cells around the witness's point `q` (see
/// [`window`]: for the square centred at `q` that reaches `v`), fenced by the roots
/// outside the window that touch it.
///
/// The witness's point lies in `R_v` past a point that is not, and is often in a
/// cut-off piece: the window separates such a piece at the cost of a few root cells,
/// where the whole group's search refines every searched region.
fn windows(probe: &Probe<'_>, roots: &[Root], witnesses: &[Witness]) -> Vec<Group> {
    let sites = probe.work.sites();
    // per witness: its site around its point, in a box that reaches the site
    let boxes: Vec<(usize, Bounds)> = witnesses
        .iter()
        .take(WINDOWS)
        .filter_map(|w| {
            let q = probe.scale.to_work(probe.work, w.point)?;
            let v = sites[w.site];
            let r = (0..2).map(|k| (q[k] - v[k]).abs()).fold(0.0, f64::max);
            Some((w.site, ([q[0] - r, q[1] - r], [q[0] + r, q[1] + r])))
        })
        .collect();
    let bounds: Vec<Bounds> = roots.iter().map(|r| (r.cell.lo, r.cell.hi)).collect();
    let mut seen: Vec<(usize, Vec<usize>)> = Vec::new();
    let mut out: Vec<Group> = Vec::new();
    for (v, b) in boxes {
        let Some((inside, fence)) = window(&bounds, b) else {
            continue;
        };
        if seen.iter().any(|(s, w)| *s == v && *w == inside) {
            continue;
        }
        out.push(Group {
            sites: HashSet::from([v]),
            leaves: Vec::new(),
            roots: inside.iter().map(|&i| roots[i].clone()).collect(),
            fence,
        });
        seen.push((v, inside));
    }
    out
}

/// The window around the box `q` of the root cells `bounds` (which tile the domain): the
/// roots meeting `q` and every root touching their box, in order, and the boxes of the
/// roots outside it that touch one inside (`None` when no root meets `q`).
fn window(bounds: &[Bounds], q: Bounds) -> Option<(Vec<usize>, Vec<Bounds>)> {
    let around = |b: &[&Bounds]| {
        let (mut lo, mut hi) = *b[0];
        for r in b {
            for k in 0..2 {
                lo[k] = lo[k].min(r.0[k]);
                hi[k] = hi[k].max(r.1[k]);
            }
        }
        (lo, hi)
    };
    let holding: Vec<&Bounds> = bounds.iter().filter(|b| meet(b, &q)).collect();
    if holding.is_empty() {
        return None;
    }
    let core = around(&holding);
    let inside: Vec<usize> = (0..bounds.len()).filter(|&i| meet(&bounds[i], &core)).collect();
    let all = around(&inside.iter().map(|&i| &bounds[i]).collect::<Vec<_>>());
    let fence = (0..bounds.len())
        .filter(|&i| meet(&bounds[i], &all) && inside.binary_search(&i).is_err())
        .filter(|&i| inside.iter().any(|&j| meet(&bounds[i], &bounds[j])))
        .map(|i| bounds[i])
        .collect();
    Some((inside, fence))
}

/// Sites searched for orphans together, and what the passes so far made of them.
struct Group {
    /// The sites.
    sites: HashSet<usize>,
    /// The final leaves so far where a site of the group is a candidate.
    leaves: Vec<Leaf>,
    /// What the next pass refines: the root cells (all of them, or a window's), then the
    /// cells held back.
    roots: Vec<Root>,
    /// For a window ([`windows`]): the root cells outside it that touch it. A piece that
    /// touches none of them is a component of the whole cover (every cell touching it
    /// lies in a root of the window), one that does could go on outside: it is not
    /// taken as cut off.
    fence: Vec<Bounds>,
}

/// What one pass of the orphan search over one group found.
enum Search {
    /// Proven orphans.
    Found(Vec<Orphan>),
    /// None, and a deeper pass could find some.
    Deeper,
    /// None, and no cell was held back by the depth limit: a deeper pass would make the
    /// same cells.
    Done,
    /// The budget cut the pass short: its cells do not cover the domain, and components
    /// of what it has could be joined by the missing ones, so it proves nothing.
    CutShort,
}

impl Group {
    /// One pass at `run.max_depth` over what is left to refine, keeping the leaves of
    /// the group's sites (`run.record`); counts its cells in `certificate`.
    fn search(&mut self, run: &mut Run<'_>, certificate: &mut Certificate) -> Search {
        run.record = Some(std::mem::take(&mut self.sites));
        let partials = run.all(&self.roots, &|_, _| {});
        self.sites = run.record.take().expect("set above");
        certificate.stats.cells += partials.iter().map(|p| p.cells).sum::<u64>();
        if partials.iter().any(|p| p.stopped.is_some()) {
            return Search::CutShort;
        }
        let mut held = Vec::new();
        for p in partials {
            self.leaves.extend(p.recorded);
            held.extend(p.held);
        }
        // the held cells count as final at this depth (with candidates a superset of the
        // sites that can be nearest in them, which can only join pieces); they leave the
        // list again afterwards, for the next pass refines them
        let kept_leaves = self.leaves.len();
        self.leaves.extend(held.iter().map(|(cell, kept)| Leaf {
            lo: cell.lo,
            hi: cell.hi,
            kept: kept.clone(),
        }));
        let mut sorted: Vec<usize> = self.sites.iter().copied().collect();
        sorted.sort_unstable();
        let orphans: Vec<Orphan> = sorted
            .iter()
            .flat_map(|&v| orphans_of(&run.probe, v, &self.leaves, &self.fence))
            .collect();
        self.leaves.truncate(kept_leaves);
        self.roots = held
            .into_iter()
            .map(|(cell, kept)| Root {
                cell,
                candidates: Some(kept),
            })
            .collect();
        if !orphans.is_empty() {
            Search::Found(orphans)
        } else if self.roots.is_empty() {
            Search::Done
        } else {
            Search::Deeper
        }
    }
}

/// The certificate of the first pass from what each root cell (and the boundary
/// checks) contributed: counters, witnesses (one per pair), undecided cells, verdict.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::turning_du_wang;

    /// Final and held cells of a group, comparable as a set.
    fn cells_of(group: &Group) -> Vec<([u64; 4], Vec<usize>)> {
        let key = |lo: [f64; 2], hi: [f64; 2]| [lo[0], lo[1], hi[0], hi[1]].map(f64::to_bits);
        let sorted = |k: &[usize]| {
            let mut k = k.to_vec();
            k.sort_unstable();
            k
        };
        let mut out: Vec<([u64; 4], Vec<usize>)> = group
            .leaves
            .iter()
            .map(|l| (key(l.lo, l.hi), sorted(&l.kept)))
            .chain(group.roots.iter().map(|r| {
                (
                    key(r.cell.lo, r.cell.hi),
                    sorted(r.candidates.as_deref().expect("held cells keep their candidates")),
                )
            }))
            .collect();
        out.sort();
        out
    }

    /// The first pass over the root cells of `probe.work` at `depth`: the run, the roots
    /// with their candidates, the suspects and the certificate.
    fn first_pass<'a>(
        enc: &'a Enclosures<'a>,
        probe: Probe<'a>,
        depth: u32,
    ) -> (Run<'a>, Vec<Root>, HashSet<usize>, Certificate) {
        let run = Run {
            enc,
            probe,
            max_depth: depth,
            cover_depth: 0,
            record: None,
            keep_leaves: false,
            budget: Budget::new(u64::MAX / 2, None),
        };
        let mut roots: Vec<Root> = root_cells(probe.work)
            .into_iter()
            .map(|cell| Root { cell, candidates: None })
            .collect();
        let mut partials = run.all(&roots, &|_, _| {});
        for (root, p) in roots.iter_mut().zip(partials.iter_mut()) {
            root.candidates = Some(std::mem::take(&mut p.root_candidates));
        }
        let suspects: HashSet<usize> = partials.iter().flat_map(|p| p.suspects.iter().copied()).collect();
        let certificate = assemble(partials, probe.work.sites().len(), depth);
        (run, roots, suspects, certificate)
    }

    #[test]
    fn a_window_is_the_roots_around_its_box_and_its_fence_the_ring_outside() {
        // a 5 x 5 grid of unit roots
        let bounds: Vec<Bounds> = (0..25)
            .map(|i| {
                let (x, y) = ((i % 5) as f64, (i / 5) as f64);
                ([x, y], [x + 1.0, y + 1.0])
            })
            .collect();
        let at = |x: f64, y: f64| ([x, y], [x, y]);
        // inside the middle root: it and its 8 neighbours, fenced by the 16 around them
        let (inside, fence) = window(&bounds, at(2.5, 2.5)).unwrap();
        assert_eq!(inside, vec![6, 7, 8, 11, 12, 13, 16, 17, 18]);
        assert_eq!(fence.len(), 16);
        assert!(fence.iter().all(|f| !inside.iter().any(|&i| bounds[i] == *f)));
        // on a corner of four roots: those and the 12 touching them, 4 x 4; the fence is
        // what the grid has of the ring around them (5 + 4 = 9 roots)
        let (inside, fence) = window(&bounds, at(2.0, 2.0)).unwrap();
        assert_eq!(inside.len(), 16);
        assert_eq!(fence.len(), 9);
        // a box reaching over several roots takes every root meeting it first
        let (inside, _) = window(&bounds, ([0.5, 0.5], [1.5, 0.5])).unwrap();
        assert_eq!(inside, vec![0, 1, 2, 5, 6, 7]);
        // in the domain's corner: no fence beyond the domain
        let (inside, fence) = window(&bounds, at(0.5, 0.5)).unwrap();
        assert_eq!(inside, vec![0, 1, 5, 6]);
        assert_eq!(fence.len(), 5);
        assert!(window(&bounds, at(7.0, 7.0)).is_none());
    }

    /// What a window proves, the whole domain's cover proves: the cells a window makes
    /// for a site are those the whole-domain search of that site alone makes in the
    /// window's roots (a root's refinement depends on its candidates and the searched
    /// sites only), so a piece the window takes as cut off must be a piece of the whole
    /// cover that does not hold the site. Checked on the windows the search uses and on
    /// tighter ones (the roots around the witness's point alone, which often leave the
    /// site outside): without the fence those claim pieces that go on outside them.
    #[test]
    #[cfg(feature = "io")]
    fn a_windows_orphans_are_cut_off_in_the_whole_domains_cover() {
        use crate::test_support::{fields, mesher_vertices};
        // the mesher's shock under both distances (its regions along the shock are thin
        // and long, and tight windows cut them) and a small turning field
        let diagrams = [
            mesher_vertices("shock", fields::shock, Distance::LabelleShewchuk),
            mesher_vertices("shock", fields::shock, Distance::DuWang),
            turning_du_wang(6),
        ];
        let (mut proven, mut unfenced_false) = (0, 0);
        for d in &diagrams {
            on_work_diagram(d, |probe| {
                let enc = Enclosures::new(probe.work);
                let (mut run, roots, _, mut certificate) = first_pass(&enc, probe, 30);
                // the search's first depth
                run.max_depth = ORPHAN_DEPTH_STEP;
                let mut windows = windows(&probe, &roots, &certificate.witnesses);
                assert!(!windows.is_empty(), "no window: the test compares nothing");
                let bounds: Vec<Bounds> = roots.iter().map(|r| (r.cell.lo, r.cell.hi)).collect();
                for w in &certificate.witnesses {
                    let q = probe.scale.to_work(probe.work, w.point).expect("a work point");
                    let (inside, fence) = window(&bounds, (q, q)).expect("a root holds q");
                    windows.push(Group {
                        sites: HashSet::from([w.site]),
                        leaves: Vec::new(),
                        roots: inside.iter().map(|&i| roots[i].clone()).collect(),
                        fence,
                    });
                }
                for mut window in windows {
                    let v = *window.sites.iter().next().expect("one site");
                    let fence = window.fence.clone();
                    window.search(&mut run, &mut certificate);
                    let mut whole = Group {
                        sites: window.sites.clone(),
                        leaves: Vec::new(),
                        roots: roots.clone(),
                        fence: Vec::new(),
                    };
                    whole.search(&mut run, &mut certificate);
                    // the whole cover's components of v's cells, and the one holding v
                    let boxes: Vec<Bounds> = whole
                        .leaves
                        .iter()
                        .filter(|l| l.kept.contains(&v))
                        .map(|l| (l.lo, l.hi))
                        .collect();
                    let comp = super::super::orphans::components(&boxes);
                    let site = probe.work.sites()[v];
                    let home: HashSet<usize> = (0..boxes.len())
                        .filter(|&i| meet(&boxes[i], &(site, site)))
                        .map(|i| comp[i])
                        .collect();
                    let cut_off = |o: &Orphan| {
                        let p = probe.scale.to_work(probe.work, o.point).expect("a work point");
                        let holding: Vec<usize> = (0..boxes.len()).filter(|&i| meet(&boxes[i], &(p, p))).collect();
                        !holding.is_empty() && holding.iter().all(|&i| !home.contains(&comp[i]))
                    };
                    for o in orphans_of(&run.probe, v, &window.leaves, &fence) {
                        assert!(cut_off(&o), "window of site {v}: {o:?} is not cut off");
                        proven += 1;
                    }
                    let unfenced = orphans_of(&run.probe, v, &window.leaves, &[]);
                    unfenced_false += unfenced.iter().filter(|o| !cut_off(o)).count();
                }
            });
        }
        assert!(proven > 0, "no window proved an orphan: the test compares nothing");
        assert!(unfenced_false > 0, "the fence kept out nothing here");
    }

    /// A deeper orphan pass refines only the cells the one before held back, and must end
    /// with exactly the cells one pass from the root cells to that depth makes.
    #[test]
    fn a_deeper_orphan_pass_makes_the_cells_of_one_pass_from_the_roots() {
        let d = turning_du_wang(6);
        on_work_diagram(&d, |probe| {
            let enc = Enclosures::new(probe.work);
            let (mut run, roots, suspects, mut certificate) = first_pass(&enc, probe, 10);
            assert!(suspects.len() > 3, "{suspects:?}");
            let group = || Group {
                sites: suspects.clone(),
                leaves: Vec::new(),
                roots: roots.clone(),
                fence: Vec::new(),
            };
            let (mut stepwise, mut direct) = (group(), group());
            let mut last = 0;
            for depth in [3, 6, 8] {
                run.max_depth = depth;
                let before = certificate.stats.cells;
                stepwise.search(&mut run, &mut certificate);
                last = certificate.stats.cells - before;
                let held = stepwise.roots.len();
                assert!(
                    held > 0,
                    "depth {depth}: nothing held back, the test would compare nothing"
                );
            }
            let before = certificate.stats.cells;
            direct.search(&mut run, &mut certificate);
            assert_eq!(cells_of(&stepwise), cells_of(&direct));
            // and the last pass paid only for its new cells
            assert!(last < certificate.stats.cells - before);
        });
    }
}
