//! The cover bound: a rigorous upper bound of the cover radius `max_p min_v D(v, p)`
//! from the final cells (`docs/certificate.md`, section 10).

use super::cell::Cell;
use super::model::Enclosures;
use std::sync::Arc;

/// Refinement depth used only for the cover bound of piecewise-constant Du/Wang fields.
pub(crate) const CONSTANT_COVER_DEPTH: u32 = 5;

/// A final cell for the cover bound's refinement: an upper bound of `min_s d_s` on it,
/// its candidates, and how many times it was split for the cover alone.
pub(crate) struct CoverCell {
    /// An upper bound of `min_s d_s` on the cell.
    pub bound: f64,
    /// The cell.
    pub cell: Cell,
    /// Its candidates.
    pub kept: Arc<[usize]>,
    /// How many times it was split for the cover alone.
    pub extra: u32,
}

impl Enclosures<'_> {
    /// An upper bound of `min_s d_s` over `cell` (every site that can be nearest in the
    /// cell is in `kept`, and any one of them bounds the minimum).
    pub fn cover_bound(&self, cell: &Cell, kept: &[usize]) -> f64 {
        let (c, h) = cell.centre();
        let local = self.local(cell);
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
    pub fn refine_cover(&self, cells: Vec<CoverCell>, cover_depth: u32) -> f64 {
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
            if top.extra >= cover_depth || !top.bound.is_finite() || !top.cell.splittable() {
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
}
