//! A uniform grid of point indices (compressed rows), used only for pruning: it never
//! decides anything, it only proposes candidates, and every exclusion it makes is
//! backed by a rigorous distance bound in the caller. The diagram buckets its sites in
//! it, the net code its candidates and sites.
//!
//! # Why no query needs a margin
//!
//! The cell of a coordinate is `clamp(floor(fl((x - min) / cell)))`, a composition of
//! monotone functions (a rounded subtraction, a division by a positive constant,
//! `floor` and clamping all are), so `lo <= x <= hi` implies
//! `cell(lo) <= cell(x) <= cell(hi)`. Points and query boxes go through the same
//! function, so rounding can never move a point outside the cells of a box that
//! contains it: every query returns a superset of the points in its box.

use crate::index::compact;
use std::ops::Range;

/// Point indices bucketed in `dims[0] x dims[1]` cells over a box, rows of cells
/// contiguous.
#[derive(Clone, Debug)]
pub struct SiteGrid {
    min: [f64; 2],
    cell: [f64; 2],
    dims: [usize; 2],
    /// `offsets[id]..offsets[id + 1]` is the range of cell `id` in `order`.
    offsets: Vec<u32>,
    /// Point indices sorted by cell (stable: input order within a cell).
    order: Vec<u32>,
}

/// The most cells along one axis.
const MAX_CELLS_PER_AXIS: usize = 8192;

impl SiteGrid {
    /// Buckets `points` (inside `[min, max]`; points outside land in border cells) in
    /// about `points.len() / 2` square-ish cells.
    pub fn new(min: [f64; 2], max: [f64; 2], points: &[[f64; 2]]) -> Self {
        let w = (max[0] - min[0]).max(f64::MIN_POSITIVE);
        let h = (max[1] - min[1]).max(f64::MIN_POSITIVE);
        let target = (points.len() as f64 / 2.0).max(1.0);
        // square-ish cells: nx / ny ~ w / h (the clamp only bounds the cell counts of a
        // degenerate domain; the layout never decides anything, see the module docs)
        let ratio = (w / h).clamp(1e-6, 1e6);
        let nx = ((target * ratio).sqrt().round() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let ny = ((target / nx as f64).round() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let mut grid = SiteGrid {
            min,
            cell: [w / nx as f64, h / ny as f64],
            dims: [nx, ny],
            offsets: vec![0; nx * ny + 1],
            order: vec![0; points.len()],
        };
        let ids: Vec<usize> = points.iter().map(|&p| grid.cell_id(grid.cell_of(p))).collect();
        for &c in &ids {
            grid.offsets[c + 1] += 1;
        }
        for c in 0..nx * ny {
            grid.offsets[c + 1] += grid.offsets[c];
        }
        let mut fill = grid.offsets.clone();
        for (i, &c) in ids.iter().enumerate() {
            grid.order[fill[c] as usize] = compact(i);
            fill[c] += 1;
        }
        grid
    }

    /// The point indices in cell order: position `k` of the grid holds point `order()[k]`.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// The cell of coordinate `v` along axis `k` (see the module docs): for `x >= 0`
    /// the saturating cast truncates, which is `floor`, without a call to `floor`.
    #[inline]
    fn coord_cell(&self, k: usize, v: f64) -> usize {
        let x = (v - self.min[k]) / self.cell[k];
        if x.is_nan() || x < 0.0 {
            0
        } else {
            (x as usize).min(self.dims[k] - 1)
        }
    }

    fn cell_of(&self, p: [f64; 2]) -> [usize; 2] {
        [self.coord_cell(0, p[0]), self.coord_cell(1, p[1])]
    }

    fn cell_id(&self, c: [usize; 2]) -> usize {
        c[1] * self.dims[0] + c[0]
    }

    /// Calls `f` with ranges of grid positions (indices into [`SiteGrid::order`]) that
    /// together hold every point `p` with `lo <= p <= hi` (and possibly more): one
    /// contiguous range per row of cells, rows in increasing order.
    pub fn for_each_range(&self, lo: [f64; 2], hi: [f64; 2], mut f: impl FnMut(Range<usize>)) {
        let (a, b) = (self.cell_of(lo), self.cell_of(hi));
        for y in a[1]..=b[1] {
            let start = self.offsets[self.cell_id([a[0], y])] as usize;
            let end = self.offsets[self.cell_id([b[0], y]) + 1] as usize;
            if start < end {
                f(start..end);
            }
        }
    }

    /// The points in the cell of `p`.
    pub fn cell_points(&self, p: [f64; 2]) -> &[u32] {
        let id = self.cell_id(self.cell_of(p));
        &self.order[self.offsets[id] as usize..self.offsets[id + 1] as usize]
    }

    /// Calls `f` for every point in cells that meet the box `[lo, hi]` (a superset of
    /// the points inside it), row by row of cells.
    pub fn for_each_in_box(&self, lo: [f64; 2], hi: [f64; 2], mut f: impl FnMut(usize)) {
        self.for_each_range(lo, hi, |range| {
            for &i in &self.order[range] {
                f(i as usize);
            }
        });
    }

    /// Calls `f` for the points of the rings of cells at Chebyshev distance `ring`
    /// around the cell of `p`; returns `false` once the ring lies wholly outside the grid.
    pub fn for_each_in_ring(&self, p: [f64; 2], ring: usize, mut f: impl FnMut(usize)) -> bool {
        self.for_each_range_in_ring(p, ring, |range| {
            for &i in &self.order[range] {
                f(i as usize);
            }
        })
    }

    /// [`SiteGrid::for_each_in_ring`] by ranges of grid positions (indices into
    /// [`SiteGrid::order`]): one range for each of the ring's top and bottom rows of
    /// cells, and one per cell on its sides.
    pub fn for_each_range_in_ring(&self, p: [f64; 2], ring: usize, mut f: impl FnMut(Range<usize>)) -> bool {
        let c = self.cell_of(p);
        let r = ring as isize;
        let (cx, cy) = (c[0] as isize, c[1] as isize);
        let (nx, ny) = (self.dims[0] as isize, self.dims[1] as isize);
        if cx - r < 0 && cy - r < 0 && cx + r >= nx && cy + r >= ny && ring > 0 {
            return false;
        }
        let (x0, x1) = ((cx - r).max(0), (cx + r).min(nx - 1));
        let mut cells = |y: isize, a: isize, b: isize| {
            let start = self.offsets[self.cell_id([a as usize, y as usize])] as usize;
            let end = self.offsets[self.cell_id([b as usize, y as usize]) + 1] as usize;
            if start < end {
                f(start..end);
            }
        };
        for y in (cy - r).max(0)..=(cy + r).min(ny - 1) {
            if y == cy - r || y == cy + r {
                cells(y, x0, x1);
            } else {
                for x in [cx - r, cx + r] {
                    if x >= 0 && x < nx {
                        cells(y, x, x);
                    }
                }
            }
        }
        true
    }

    /// Whether the rings `0..=ring` around the cell of `p` hold every point within
    /// `radius` of `p` in each coordinate: the cells of the box `[p - R, p + R]`
    /// (computed in `f64`, which needs no margin: see [`pruning_radius`]) lie within
    /// Chebyshev distance `ring` of the cell of `p`, and the cell function is monotone
    /// (see [`SiteGrid::for_each_in_box`]). Grid edges count as covered, since the
    /// outermost cells hold every point beyond them. `false` for an infinite radius.
    pub fn rings_cover(&self, p: [f64; 2], ring: usize, radius: f64) -> bool {
        if !radius.is_finite() {
            return false;
        }
        let c = self.cell_of(p);
        (0..2).all(|k| {
            let lo = self.coord_cell(k, p[k] - radius);
            let hi = self.coord_cell(k, p[k] + radius);
            c[k] - lo <= ring && hi - c[k] <= ring
        })
    }
}

/// The pruning radius: `R >= sqrt(u / lambda_lo)`, every step rounded up (`f64::sqrt`
/// and the division are correctly rounded, so one step up each is enough). A point `x`
/// with `lambda_lo |x - c|^2 <= u` lies within `R` of `c`, so when `lambda_lo` bounds the
/// smallest eigenvalue of every tensor from below and `u` bounds some site's distance
/// from above, every site farther than `R` is strictly farther in the metric. Infinite
/// (no pruning) when `lambda_lo` is not positive or `u` is not finite.
///
/// A box `[c - R, c + R]` computed in `f64` needs no margin either: when `c - R` rounds
/// up to `y`, no `f64` lies in `[c - R, y)` (`y` is the nearest one), so every `f64`
/// coordinate at least `c - R` is at least `y`.
pub(crate) fn pruning_radius(u: f64, lambda_lo: f64) -> f64 {
    if lambda_lo > 0.0 && u.is_finite() && u >= 0.0 {
        (u / lambda_lo).next_up().sqrt().next_up()
    } else {
        f64::INFINITY
    }
}

/// The box `[p - r, p + r]` with its ends one more step outward (`r = inf` gives the
/// whole plane). By the argument on [`pruning_radius`] the box computed in `f64`
/// already suffices; the net code keeps the extra step, which only ever adds cells.
pub(crate) fn box_around(p: [f64; 2], r: f64) -> ([f64; 2], [f64; 2]) {
    (
        [(p[0] - r).next_down(), (p[1] - r).next_down()],
        [(p[0] + r).next_up(), (p[1] + r).next_up()],
    )
}

/// Every site that can be nearest somewhere in the box `[lo, hi]` (a superset, sorted):
/// the sites of the first nonempty ring of grid cells around the centre `c` bound the
/// nearest distance over the box from above (`upper(s)` bounds `d_s` there), and every
/// site farther than the [`pruning_radius`] of the best bound from the box is strictly
/// farther than that site on the whole box. All sites when no bound prunes.
pub(crate) fn sites_near_box(
    grid: &SiteGrid,
    sites: usize,
    lo: [f64; 2],
    hi: [f64; 2],
    c: [f64; 2],
    lambda_lo: f64,
    upper: impl Fn(usize) -> f64,
) -> Vec<usize> {
    let mut near = Vec::new();
    let mut ring = 0;
    while near.is_empty() && grid.for_each_in_ring(c, ring, |s| near.push(s)) {
        ring += 1;
    }
    let Some((u, first)) = near.iter().map(|&s| (upper(s), s)).min_by(|a, b| a.0.total_cmp(&b.0)) else {
        return (0..sites).collect();
    };
    let r = pruning_radius(u, lambda_lo);
    if !r.is_finite() {
        return (0..sites).collect();
    }
    let mut out = Vec::new();
    grid.for_each_in_box([lo[0] - r, lo[1] - r], [hi[0] + r, hi[1] + r], |s| out.push(s));
    if !out.contains(&first) {
        out.push(first);
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pruning_radius_is_rounded_up() {
        use rug::Rational;
        for (u, l) in [(2.0, 3.0), (1e-300, 7.0), (0.1, 1e-5), (5.0, 5.0)] {
            let r = pruning_radius(u, l);
            let exact = Rational::from_f64(r).unwrap().square() * Rational::from_f64(l).unwrap();
            assert!(exact >= Rational::from_f64(u).unwrap(), "{u} {l} {r}");
        }
        assert_eq!(pruning_radius(1.0, 0.0), f64::INFINITY);
        assert_eq!(pruning_radius(f64::INFINITY, 1.0), f64::INFINITY);
    }

    /// Rings `0..=k` hold exactly the points whose cell is within Chebyshev distance
    /// `k` of the query's cell, each once, and the ranges give the same points as the
    /// ring.
    #[test]
    fn rings_hold_the_cells_at_each_chebyshev_distance() {
        let pts: Vec<[f64; 2]> = (0..500)
            .map(|i| [((i * 37) % 101) as f64 / 100.0, ((i * 53) % 97) as f64 / 96.0])
            .collect();
        let g = SiteGrid::new([0.0, 0.0], [1.0, 1.0], &pts);
        for p in [[0.5, 0.5], [0.0, 0.0], [1.0, 0.3], [0.02, 0.97]] {
            let c = g.cell_of(p);
            for ring in 0..6 {
                let mut got = Vec::new();
                let inside = g.for_each_in_ring(p, ring, |i| got.push(i));
                let mut by_range = Vec::new();
                g.for_each_range_in_ring(p, ring, |r| by_range.extend(r.map(|k| g.order()[k] as usize)));
                assert_eq!(got, by_range);
                got.sort_unstable();
                let mut want: Vec<usize> = (0..pts.len())
                    .filter(|&i| {
                        let d = g.cell_of(pts[i]);
                        c[0].abs_diff(d[0]).max(c[1].abs_diff(d[1])) == ring
                    })
                    .collect();
                want.sort_unstable();
                assert_eq!(got, want, "{p:?} ring {ring}");
                assert!(inside || want.is_empty());
            }
        }
    }

    #[test]
    fn box_and_range_queries_find_every_point_inside_and_on_the_edges() {
        let pts: Vec<[f64; 2]> = (0..900)
            .map(|i| [(i % 30) as f64 / 29.0, (i / 30) as f64 / 29.0])
            .collect();
        let g = SiteGrid::new([0.0, 0.0], [1.0, 1.0], &pts);
        for (lo, hi) in [([0.2, 0.3], [0.5, 0.9]), ([1.0 / 29.0, 0.0], [2.0 / 29.0, 1.0 / 29.0])] {
            let mut in_box = Vec::new();
            g.for_each_in_box(lo, hi, |i| in_box.push(i));
            let mut in_ranges = Vec::new();
            g.for_each_range(lo, hi, |r| in_ranges.extend(r.map(|k| g.order()[k] as usize)));
            assert_eq!(in_box, in_ranges);
            assert!(in_box.len() < pts.len());
            for (i, p) in pts.iter().enumerate() {
                if (0..2).all(|k| lo[k] <= p[k] && p[k] <= hi[k]) {
                    assert!(in_box.contains(&i), "{p:?} in [{lo:?}, {hi:?}]");
                }
            }
        }
    }
}
