//! A uniform grid of points stored cell by cell, for range queries in the net code.
//!
//! It never decides anything; it only has to return a superset of the points in a
//! query box, which it does without slack: the cell of a coordinate is
//! `clamp(floor(fl((x - min) / cell)))`, a composition of monotone functions (rounded
//! subtraction and division by a positive constant are monotone), so `lo <= x <= hi`
//! implies `cell(lo) <= cell(x) <= cell(hi)`. Points and query boxes use the same
//! function, so rounding can never move a point outside the cells of a box that
//! contains it.

use std::ops::Range;

/// Point indices bucketed in `dims[0] x dims[1]` cells, rows of cells contiguous.
#[derive(Clone, Debug)]
pub(crate) struct CellGrid {
    min: [f64; 2],
    cell: [f64; 2],
    dims: [usize; 2],
    /// `offsets[id]..offsets[id + 1]` is the range of cell `id` in `order`.
    offsets: Vec<u32>,
    /// Point indices sorted by cell (stable: input order within a cell).
    order: Vec<u32>,
}

impl CellGrid {
    /// Buckets `points` (inside `[min, max]`; points outside land in border cells) in
    /// about `points.len() / per_cell` square-ish cells.
    pub fn new(min: [f64; 2], max: [f64; 2], points: &[[f64; 2]], per_cell: f64) -> CellGrid {
        let w = (max[0] - min[0]).max(f64::MIN_POSITIVE);
        let h = (max[1] - min[1]).max(f64::MIN_POSITIVE);
        let target = (points.len() as f64 / per_cell).max(1.0);
        let ratio = (w / h).clamp(1e-6, 1e6);
        let nx = ((target * ratio).sqrt().round() as usize).clamp(1, 8192);
        let ny = ((target / nx as f64).round() as usize).clamp(1, 8192);
        let mut grid = CellGrid {
            min,
            cell: [w / nx as f64, h / ny as f64],
            dims: [nx, ny],
            offsets: vec![0; nx * ny + 1],
            order: vec![0; points.len()],
        };
        let ids: Vec<usize> = points.iter().map(|&p| grid.cell_id(p)).collect();
        for &c in &ids {
            grid.offsets[c + 1] += 1;
        }
        for c in 0..nx * ny {
            grid.offsets[c + 1] += grid.offsets[c];
        }
        let mut fill = grid.offsets.clone();
        for (i, &c) in ids.iter().enumerate() {
            grid.order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    /// The point indices in cell order: position `k` of the grid holds point `order()[k]`.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    fn coord_cell(&self, k: usize, x: f64) -> usize {
        let c = ((x - self.min[k]) / self.cell[k]).floor();
        if c.is_nan() || c < 0.0 {
            0
        } else if c >= self.dims[k] as f64 {
            self.dims[k] - 1
        } else {
            c as usize
        }
    }

    fn cell_id(&self, p: [f64; 2]) -> usize {
        self.coord_cell(1, p[1]) * self.dims[0] + self.coord_cell(0, p[0])
    }

    /// Calls `f` with ranges of grid positions (indices into [`CellGrid::order`]) that
    /// together hold every point `p` with `lo <= p <= hi` (and possibly more): one
    /// contiguous range per row of cells.
    pub fn for_each_range(&self, lo: [f64; 2], hi: [f64; 2], mut f: impl FnMut(Range<usize>)) {
        let (x0, x1) = (self.coord_cell(0, lo[0]), self.coord_cell(0, hi[0]));
        let (y0, y1) = (self.coord_cell(1, lo[1]), self.coord_cell(1, hi[1]));
        for y in y0..=y1 {
            let a = self.offsets[y * self.dims[0] + x0] as usize;
            let b = self.offsets[y * self.dims[0] + x1 + 1] as usize;
            if a < b {
                f(a..b);
            }
        }
    }
}

/// The box `[p - r, p + r]` with its ends rounded outward, so it contains the exact
/// box (`r = inf` gives the whole plane).
pub(crate) fn box_around(p: [f64; 2], r: f64) -> ([f64; 2], [f64; 2]) {
    (
        [(p[0] - r).next_down(), (p[1] - r).next_down()],
        [(p[0] + r).next_up(), (p[1] + r).next_up()],
    )
}

// the one pruning radius of the crate, with its proof, lives beside the site grid
pub(crate) use crate::site_grid::pruning_radius;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_queries_return_every_point_inside() {
        let pts: Vec<[f64; 2]> = (0..400)
            .map(|i| [(i % 20) as f64 / 19.0, (i / 20) as f64 / 19.0])
            .collect();
        let g = CellGrid::new([0.0, 0.0], [1.0, 1.0], &pts, 2.0);
        let (lo, hi) = ([0.2, 0.3], [0.5, 0.9]);
        let mut found = Vec::new();
        g.for_each_range(lo, hi, |r| found.extend(r.map(|k| g.order()[k] as usize)));
        for (i, p) in pts.iter().enumerate() {
            if lo[0] <= p[0] && p[0] <= hi[0] && lo[1] <= p[1] && p[1] <= hi[1] {
                assert!(found.contains(&i), "point {i} {p:?} missed");
            }
        }
        assert!(found.len() < pts.len());
    }
}

/// A max segment tree over values `>= 0` stored in its leaves: the maximum and the
/// lowest index attaining it in O(log n), and a contiguous range of changed leaves
/// refreshed in `O(len + log n)`. It replaces a lazy max-heap: no stale entries, and
/// the ranges touched by one insertion share their ancestors.
#[derive(Clone, Debug)]
pub(crate) struct MaxTree {
    size: usize,
    node: Vec<f64>,
}

impl MaxTree {
    /// `n` leaves, all equal to `value`.
    pub fn new(n: usize, value: f64) -> MaxTree {
        let size = n.next_power_of_two().max(1);
        let mut node = vec![f64::NEG_INFINITY; 2 * size];
        node[size..size + n].fill(value);
        let mut tree = MaxTree { size, node };
        tree.refresh(0..size);
        tree
    }

    /// The leaves (index `c` is value `c`; padding leaves are `-inf`).
    pub fn leaves_mut(&mut self) -> &mut [f64] {
        &mut self.node[self.size..]
    }

    /// Leaf `c`.
    #[cfg(test)]
    pub fn leaf(&self, c: usize) -> f64 {
        self.node[self.size + c]
    }

    /// Recomputes the ancestors of the leaves in `range` (after they changed).
    pub fn refresh(&mut self, range: Range<usize>) {
        if range.is_empty() {
            return;
        }
        let (mut lo, mut hi) = ((self.size + range.start) >> 1, (self.size + range.end - 1) >> 1);
        while lo >= 1 {
            for i in lo..=hi {
                self.node[i] = self.node[2 * i].max(self.node[2 * i + 1]);
            }
            (lo, hi) = (lo >> 1, hi >> 1);
        }
    }

    /// The largest leaf.
    pub fn max(&self) -> f64 {
        self.node[1]
    }

    /// The lowest index of a largest leaf.
    pub fn argmax(&self) -> usize {
        let mut i = 1;
        while i < self.size {
            i = if self.node[2 * i] >= self.node[2 * i + 1] {
                2 * i
            } else {
                2 * i + 1
            };
        }
        i - self.size
    }
}

#[cfg(test)]
mod tree_tests {
    use super::MaxTree;

    #[test]
    fn max_and_argmax_follow_range_updates() {
        let mut t = MaxTree::new(5, 1.0);
        assert_eq!((t.max(), t.argmax()), (1.0, 0));
        t.leaves_mut()[0] = 0.5;
        t.leaves_mut()[1] = 0.25;
        t.refresh(0..2);
        assert_eq!((t.max(), t.argmax()), (1.0, 2));
        t.leaves_mut()[2..5].fill(0.1);
        t.refresh(2..5);
        assert_eq!((t.max(), t.argmax(), t.leaf(1)), (0.5, 0, 0.25));
    }
}
