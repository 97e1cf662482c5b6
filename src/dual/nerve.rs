//! The nerve of the regions restricted to the closed domain, with evidence for every
//! element and a proof for every absence (`docs/dual.md`, "Computing the dual").
//!
//! It is built on the certificate's leaves (cells with the sites alive in them: every
//! other site proven strictly farther than one of those on the whole cell). A set `S`
//! of two or three sites is an element of the nerve when their regions meet in the
//! domain; it can only happen in a leaf where all of `S` is alive.
//!
//! 1. **Evidence, in every leaf.** For every three alive sites, an approximate common
//!    point (Newton) inside the leaf is proven a Voronoi vertex ([`super::vertex`]); with
//!    two alive sites, exact opposite signs of `g_ab` at two points of the leaf prove an
//!    edge (the leaf is convex, `g_ab` continuous, and every other site strictly farther
//!    there, so the zero between them lies in both regions). A vertex proves its three
//!    edges too.
//! 2. **Absence, where needed.** In a leaf where some alive pair or triple has no
//!    evidence anywhere, the leaf is refined: in each sub-cell the alive sites are
//!    computed again, and the set is absent there as soon as one of its sites is not
//!    alive (proven strictly farther than another site on the whole sub-cell, or never
//!    nearest there); evidence is looked for in each sub-cell too. A sub-cell that
//!    reaches the depth limit, or the leaf's cell allowance, with a set still open is
//!    reported undecided with that set.
//!
//! Each leaf is processed on its own and the results are merged in leaf order, so the
//! nerve, its evidence and its undecided cells are the same for every thread count.

use super::vertex::{
    alive_in, approximate_vertex, clearly_not_nearest, exact_vertex, prove_box, Located, ProvenVertex,
};
use crate::certify::candidates::offset;
use crate::certify::cell::Cell;
use crate::certify::centered::Centered;
use crate::certify::linear::Local;
use crate::certify::model::{Enclosures, Model};
use crate::certify::orphans::Leaf;
use crate::certify::pairs::SiftScratch;
use crate::certify::probe::Probe;
use rayon::prelude::*;
use std::cmp::Ordering;
use std::collections::HashSet;

/// An edge proven by a sign change: `g_ab` has opposite exact signs at `from` and `to`
/// (or is exactly zero at `from`, then `to == from`), in the coordinates of the diagram
/// worked on, both points in a box where `a` and `b` are the only sites alive.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ProvenEdge {
    pub sites: [usize; 2],
    pub from: [f64; 2],
    pub to: [f64; 2],
}

/// A cell where some sets of sites could be neither proven nor excluded.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Open {
    pub lo: [f64; 2],
    pub hi: [f64; 2],
    /// The sets (pairs and triples, sorted) still open there.
    pub sets: Vec<Vec<usize>>,
}

/// What the leaves gave.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Found {
    pub vertices: Vec<ProvenVertex>,
    pub edges: Vec<ProvenEdge>,
    pub open: Vec<Open>,
    /// Cells examined for the absences.
    pub cells: u64,
}

impl Found {
    fn merge(mut self, other: Found) -> Found {
        self.vertices.extend(other.vertices);
        self.edges.extend(other.edges);
        self.open.extend(other.open);
        self.cells += other.cells;
        self
    }
}

/// Limits of the absence refinement.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limits {
    /// How many times a leaf may be split.
    pub depth: u32,
    /// How many cells one leaf may examine.
    pub cells: u64,
}

/// The elements (pairs and triples) known so far, sorted sets.
#[derive(Default)]
pub(crate) struct Known {
    pairs: HashSet<[usize; 2]>,
    triples: HashSet<[usize; 3]>,
}

impl Known {
    fn add_vertex(&mut self, sites: &[usize]) {
        for (i, &a) in sites.iter().enumerate() {
            for (j, &b) in sites.iter().enumerate().skip(i + 1) {
                self.pairs.insert([a, b]);
                for &c in &sites[j + 1..] {
                    self.triples.insert([a, b, c]);
                }
            }
        }
    }

    /// Everything `found` proves.
    pub(crate) fn from_found(found: &Found) -> Known {
        let mut known = Known::default();
        for v in &found.vertices {
            known.add_vertex(&v.sites);
        }
        for e in &found.edges {
            known.pairs.insert(e.sites);
        }
        known
    }

    fn has(&self, set: &[usize]) -> bool {
        match *set {
            [a, b] => self.pairs.contains(&[a, b]),
            [a, b, c] => self.triples.contains(&[a, b, c]),
            _ => unreachable!("pairs and triples only: this is a bug in orphanfree"),
        }
    }

    /// The pairs and triples of `alive` (sorted) not known.
    fn unknown_in(&self, alive: &[usize]) -> Vec<Vec<usize>> {
        let mut out = Vec::new();
        for (i, &a) in alive.iter().enumerate() {
            for (j, &b) in alive.iter().enumerate().skip(i + 1) {
                if !self.has(&[a, b]) {
                    out.push(vec![a, b]);
                }
                for &c in &alive[j + 1..] {
                    if !self.has(&[a, b, c]) {
                        out.push(vec![a, b, c]);
                    }
                }
            }
        }
        out
    }
}

/// Whether the closed box holds `p`.
fn holds(cell: &Cell, p: [f64; 2]) -> bool {
    (0..2).all(|k| cell.lo[k] <= p[k] && p[k] <= cell.hi[k])
}

/// The evidence one cell gives for the sets `wanted` accepts, with `alive` its alive
/// sites (sorted).
fn evidence_in(
    enc: &Enclosures<'_>,
    probe: &Probe<'_>,
    cell: &Cell,
    alive: &[usize],
    wanted: &dyn Fn(&[usize]) -> bool,
    scratch: &mut SiftScratch,
) -> Found {
    let mut found = Found::default();
    let local = (alive.len() >= 3).then(|| enc.local(cell));
    if alive.len() >= 3 {
        for (i, &a) in alive.iter().enumerate() {
            for (j, &b) in alive.iter().enumerate().skip(i + 1) {
                for &c in &alive[j + 1..] {
                    let t = [a, b, c];
                    if !wanted(&t) || found.vertices.iter().any(|v| t.iter().all(|s| v.sites.contains(s))) {
                        continue;
                    }
                    if let Some(v) = vertex_in(enc, cell, local.as_ref(), t, alive, scratch) {
                        found.vertices.push(v);
                    }
                }
            }
        }
    }
    if let [a, b] = *alive {
        if wanted(&[a, b]) {
            found.edges.extend(edge_in(enc, probe, cell, [a, b]));
        }
    }
    found
}

/// A proven vertex of `t` whose approximate position (Newton from the cell's centre)
/// lies in the closed cell.
fn vertex_in(
    enc: &Enclosures<'_>,
    cell: &Cell,
    local: Option<&Local>,
    t: [usize; 3],
    alive: &[usize],
    scratch: &mut SiftScratch,
) -> Option<ProvenVertex> {
    let centre = cell.centre().0;
    let keep = |y: [f64; 2]| holds(cell, y) && !clearly_not_nearest(enc, t, y, alive, local, centre);
    let y = approximate_vertex(enc, t, cell, local, &keep)?;
    // the sites alive in the cell hold every site that can be nearest in it, and a
    // proof box inside the cell needs no others; a box reaching out of it takes its
    // candidates from the site grid
    let inside = |r: f64| holds(cell, [y[0] - r, y[1] - r]) && holds(cell, [y[0] + r, y[1] + r]);
    let reach = (cell.hi[0] - cell.lo[0]).max(cell.hi[1] - cell.lo[1]);
    let candidates = inside(reach * 2f64.powi(-10)).then_some(alive);
    if let Some(bounds) = prove_box(enc, t, y, candidates, scratch) {
        return Some(ProvenVertex {
            sites: t.to_vec(),
            located: Located::Box(bounds),
        });
    }
    exact_vertex(enc, t)
}

/// An edge of `pair` in the cell, from exact signs of `g` at its corners and centre,
/// when `pair` are the only sites alive in it and `g` is continuous there (always, but
/// with a piecewise-constant metric only in a cell that meets a single triangle). The
/// points are snapped to exact images of input points and must stay in the cell.
fn edge_in(enc: &Enclosures<'_>, probe: &Probe<'_>, cell: &Cell, pair: [usize; 2]) -> Option<ProvenEdge> {
    let d = probe.work;
    if matches!(enc.model, Model::Constant(_)) {
        // the tensor jumps across element edges: only a cell that meets a single
        // (closed) triangle has one tensor at each of its points, and g continuous
        if enc.local(cell).triangles.len() != 1 {
            return None;
        }
    }
    let points: Vec<[f64; 2]> = cell
        .points()
        .into_iter()
        .map(|p| probe.scale.snap(p))
        .filter(|&p| holds(cell, p) && d.check_point(String::new, p).is_ok())
        .collect();
    let sign = |p: [f64; 2]| {
        d.compare(p, pair[0], pair[1])
            .expect("checked points and sites: this is a bug in orphanfree")
    };
    let signs: Vec<Ordering> = points.iter().map(|&p| sign(p)).collect();
    if let Some(k) = signs.iter().position(|&s| s == Ordering::Equal) {
        return Some(ProvenEdge {
            sites: pair,
            from: points[k],
            to: points[k],
        });
    }
    let less = signs.iter().position(|&s| s == Ordering::Less)?;
    let greater = signs.iter().position(|&s| s == Ordering::Greater)?;
    Some(ProvenEdge {
        sites: pair,
        from: points[less],
        to: points[greater],
    })
}

/// Step 1 on every leaf (in parallel, merged in leaf order).
pub(crate) fn evidence(enc: &Enclosures<'_>, probe: &Probe<'_>, leaves: &[Leaf]) -> Found {
    leaves
        .par_iter()
        .map_init(SiftScratch::default, |scratch, leaf| {
            let cell = Cell {
                lo: leaf.lo,
                hi: leaf.hi,
                depth: 0,
            };
            let mut alive = leaf.kept.clone();
            alive.sort_unstable();
            evidence_in(enc, probe, &cell, &alive, &|_| true, scratch)
        })
        .reduce(Found::default, Found::merge)
}

/// Sets (pairs or triples of `alive`, sorted) proven to have no common point in the
/// cell: some other alive site `x` is strictly nearer than the set's first site on the
/// part of the cell where the set's sites are equidistant. For a pair `{a, b}` that is
/// `g_ax < 0` where `g_ab = 0`, for a triple `{a, b, c}` where `g_ab = g_ac = 0`
/// (enclosed as a combination with the gaps, [`Centered::range_where_zero`]), under
/// every piece of the metric in the cell. A triple with an excluded pair is excluded.
struct Exclusions<'e, 'a> {
    enc: &'e Enclosures<'a>,
    centre: [f64; 2],
    h: [f64; 2],
    local: Local,
    /// The gap pieces formed so far in this cell, by pair (a few: searched in order).
    memo: std::cell::RefCell<Vec<((usize, usize), Pieces)>>,
    /// The distance forms `d_s` over the cell formed so far (models with a tensor per
    /// site or one shared).
    distances: std::cell::RefCell<Vec<(usize, Centered)>>,
}

/// A gap's pieces: one form, or one per triangle.
#[derive(Clone)]
enum Pieces {
    One([Centered; 1]),
    Many(std::rc::Rc<[Centered]>),
}

impl std::ops::Deref for Pieces {
    type Target = [Centered];
    fn deref(&self) -> &[Centered] {
        match self {
            Pieces::One(p) => p,
            Pieces::Many(p) => p,
        }
    }
}

impl Exclusions<'_, '_> {
    fn gaps(&self, a: usize, b: usize, scratch: &mut SiftScratch) -> Pieces {
        if let Some((_, g)) = self.memo.borrow().iter().find(|(k, _)| *k == (a, b)) {
            return g.clone();
        }
        let g = match self.site_form(a).zip(self.site_form(b)) {
            // one tensor per site: the difference of the two distance forms, unless
            // the pair is near-coincident (then its own form)
            Some((da, db)) => Pieces::One([self
                .enc
                .near_coincident_gap(a, b, self.centre, self.h, &mut scratch.differences)
                .unwrap_or_else(|| db.sub(&da))]),
            None => Pieces::Many(
                self.enc
                    .gap_pieces(a, b, self.centre, self.h, &self.local, &mut scratch.differences)
                    .into(),
            ),
        };
        self.memo.borrow_mut().push(((a, b), g.clone()));
        g
    }

    /// `d_s` over the cell as a centred form, for models with one tensor per site or one
    /// shared (`None` for mesh models).
    fn site_form(&self, s: usize) -> Option<Centered> {
        if !matches!(self.enc.model, Model::PerSite(_) | Model::Shared(_)) {
            return None;
        }
        if let Some((_, f)) = self.distances.borrow().iter().find(|(k, _)| *k == s) {
            return Some(*f);
        }
        let f = Centered::quadratic(self.enc.model.tensor(s), &offset(self.centre, self.enc.site(s)));
        self.distances.borrow_mut().push((s, f));
        Some(f)
    }

    /// Whether `set` is proven absent from the cell.
    fn excluded(&self, set: &[usize], alive: &[usize], scratch: &mut SiftScratch) -> bool {
        let a = set[0];
        let first = self.gaps(a, set[1], scratch);
        if first.is_empty() {
            return false;
        }
        let second = (set.len() == 3).then(|| self.gaps(a, set[2], scratch));
        let mut others: Vec<Pieces> = Vec::new();
        for &x in alive.iter().filter(|x| !set.contains(x)) {
            let to_x = self.gaps(a, x, scratch);
            let nearer = to_x.iter().enumerate().all(|(i, gx)| {
                let range = match &second {
                    None => gx.range_where_zero(&first[i], self.h),
                    Some(second) => gx.range_where_both_zero(&first[i], &second[i], self.h),
                };
                range.is_negative()
            });
            if nearer {
                return true;
            }
            others.push(to_x);
        }
        if second.is_some() {
            return false;
        }
        // a pair's bisector shared out between two nearer sites: where g_ab = 0, a
        // nonnegative combination of g_ax and g_ay is negative, so one of x, y is
        // strictly nearer than a (and b) there
        others.iter().enumerate().any(|(k, to_x)| {
            others[k + 1..].iter().any(|to_y| {
                (0..first.len()).all(|i| {
                    to_x[i]
                        .range_of_mix_where_zero(&to_y[i], &first[i], self.h)
                        .is_negative()
                })
            })
        })
    }
}

/// Step 2 on one leaf: every pair and triple of its alive sites that `known` lacks is
/// proven present or absent in the leaf, or in each cell of a refinement of it (see
/// the module docs); what stays open at the limits is reported.
fn absences_in(
    enc: &Enclosures<'_>,
    probe: &Probe<'_>,
    leaf: &Leaf,
    known: &Known,
    limits: Limits,
    scratch: &mut SiftScratch,
) -> Found {
    let mut alive = leaf.kept.clone();
    alive.sort_unstable();
    // the sets to decide: a sub-cell's alive sites are among the leaf's
    let unknown = known.unknown_in(&alive);
    if unknown.is_empty() {
        return Found::default();
    }
    let root = Cell {
        lo: leaf.lo,
        hi: leaf.hi,
        depth: 0,
    };
    let (mut out, open_cells) = refine_leaf(enc, probe, root, alive, &unknown, limits, scratch);
    // one report per leaf: the box around its open cells and every set open in one
    out.open.extend(merge_open(&open_cells));
    out
}

/// The refinement of one leaf, the cell `root` with `alive` its alive sites (sorted),
/// deciding the sets `unknown` (see the module docs). Returns the evidence found in
/// sub-cells and the cells examined, and the cells left open with their open sets.
fn refine_leaf(
    enc: &Enclosures<'_>,
    probe: &Probe<'_>,
    root: Cell,
    alive: Vec<usize>,
    unknown: &[Vec<usize>],
    limits: Limits,
    scratch: &mut SiftScratch,
) -> (Found, Vec<Open>) {
    let mut out = Found::default();
    // sets proven present inside this leaf's refinement (step 1 already looked in the
    // leaf itself)
    let mut local_known = Known::default();
    let mut open_cells: Vec<Open> = Vec::new();
    let mut stack: Vec<(Cell, Vec<usize>)> = vec![(root, alive)];
    while let Some((cell, parent)) = stack.pop() {
        if out.cells >= limits.cells {
            // the allowance is spent: what is left of the leaf stays open
            open_cells.push(Open {
                lo: cell.lo,
                hi: cell.hi,
                sets: open_sets(unknown, &parent, &local_known),
            });
            continue;
        }
        out.cells += 1;
        let alive = if cell.depth == 0 {
            parent
        } else {
            alive_in(enc, &cell, &parent, None, scratch)
        };
        let mut open = open_sets(unknown, &alive, &local_known);
        if open.is_empty() {
            continue;
        }
        drop_excluded(enc, &cell, &alive, &mut open, scratch);
        if open.is_empty() {
            continue;
        }
        if cell.depth > 0 {
            let found = sub_cell_evidence(enc, probe, &cell, &alive, &mut open, &mut local_known, scratch);
            out.vertices.extend(found.vertices);
            out.edges.extend(found.edges);
            if open.is_empty() {
                continue;
            }
        }
        if cell.depth < limits.depth && cell.splittable() {
            stack.extend(cell.split().into_iter().rev().map(|c| (c, alive.clone())));
        } else {
            open_cells.push(Open {
                lo: cell.lo,
                hi: cell.hi,
                sets: open,
            });
        }
    }
    (out, open_cells)
}

/// The sets of `unknown` that are still open in a cell: those whose sites are all in
/// `alive` (the cell's alive sites, sorted) and that `known` lacks.
fn open_sets(unknown: &[Vec<usize>], alive: &[usize], known: &Known) -> Vec<Vec<usize>> {
    unknown
        .iter()
        .filter(|s| s.iter().all(|x| alive.binary_search(x).is_ok()) && !known.has(s))
        .cloned()
        .collect()
}

/// Removes from `open` (pairs and triples of `alive`, the cell's alive sites) the sets
/// proven absent from `cell`, leaving the rest sorted by size (pairs first).
fn drop_excluded(
    enc: &Enclosures<'_>,
    cell: &Cell,
    alive: &[usize],
    open: &mut Vec<Vec<usize>>,
    scratch: &mut SiftScratch,
) {
    let (centre, h) = cell.centre();
    let exclusions = Exclusions {
        enc,
        centre,
        h,
        local: enc.local(cell),
        memo: Default::default(),
        distances: Default::default(),
    };
    let mut excluded_pairs: HashSet<[usize; 2]> = HashSet::new();
    // pairs first: a triple with an excluded pair needs no test of its own (the sets
    // are sorted, so are their pairs)
    open.sort_by_key(|s| s.len());
    open.retain(|set| {
        let pair_gone = match **set {
            [a, b, c] => [[a, b], [a, c], [b, c]].iter().any(|p| excluded_pairs.contains(p)),
            _ => false,
        };
        let gone = pair_gone || exclusions.excluded(set, alive, scratch);
        if let ([a, b], true) = (set.as_slice(), gone) {
            excluded_pairs.insert([*a, *b]);
        }
        !gone
    });
}

/// The evidence a sub-cell of the refinement gives for the sets in `open` (with `alive`
/// its alive sites): what it proves is added to `local_known`, and the sets now known
/// are removed from `open`. Returns the vertices and edges found.
fn sub_cell_evidence(
    enc: &Enclosures<'_>,
    probe: &Probe<'_>,
    cell: &Cell,
    alive: &[usize],
    open: &mut Vec<Vec<usize>>,
    local_known: &mut Known,
    scratch: &mut SiftScratch,
) -> Found {
    // evidence_in asks about every triple of `alive`: look the sets up sorted
    let mut sorted: Vec<&[usize]> = open.iter().map(Vec::as_slice).collect();
    sorted.sort_unstable();
    let wanted = |s: &[usize]| sorted.binary_search(&s).is_ok();
    let found = evidence_in(enc, probe, cell, alive, &wanted, scratch);
    for v in &found.vertices {
        local_known.add_vertex(&v.sites);
    }
    for e in &found.edges {
        local_known.pairs.insert(e.sites);
    }
    open.retain(|s| !local_known.has(s));
    found
}

/// One open region for a leaf: the box around its `open_cells` and every set open in one
/// of them (sorted, each once); `None` when no cell stayed open.
fn merge_open(open_cells: &[Open]) -> Option<Open> {
    let first = open_cells.first()?;
    let (mut lo, mut hi) = (first.lo, first.hi);
    let mut sets: Vec<Vec<usize>> = Vec::new();
    for o in open_cells {
        for k in 0..2 {
            lo[k] = lo[k].min(o.lo[k]);
            hi[k] = hi[k].max(o.hi[k]);
        }
        sets.extend(o.sets.iter().cloned());
    }
    sets.sort();
    sets.dedup();
    Some(Open { lo, hi, sets })
}

/// Step 2 on every leaf (in parallel, merged in leaf order).
pub(crate) fn absences(
    enc: &Enclosures<'_>,
    probe: &Probe<'_>,
    leaves: &[Leaf],
    known: &Known,
    limits: Limits,
) -> Found {
    leaves
        .par_iter()
        .map_init(SiftScratch::default, |scratch, leaf| {
            absences_in(enc, probe, leaf, known, limits, scratch)
        })
        .reduce(Found::default, Found::merge)
}
