//! A uniform grid of site indices (compressed rows), used only for pruning: it never
//! decides anything, it only proposes candidates, and every exclusion it makes is
//! backed by a rigorous distance bound in the caller.

/// Sites bucketed in a uniform grid over a box.
#[derive(Clone, Debug)]
pub struct SiteGrid {
    min: [f64; 2],
    cell: [f64; 2],
    dims: [usize; 2],
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl SiteGrid {
    /// Buckets `points` (all inside `[min, max]`) in about `points.len() / 2` cells.
    pub fn new(min: [f64; 2], max: [f64; 2], points: &[[f64; 2]]) -> Self {
        let w = (max[0] - min[0]).max(f64::MIN_POSITIVE);
        let h = (max[1] - min[1]).max(f64::MIN_POSITIVE);
        let target = (points.len() as f64 / 2.0).max(1.0);
        // square-ish cells: nx / ny ~ w / h
        let ratio = (w / h).clamp(1e-6, 1e6);
        let nx = ((target * ratio).sqrt().round() as usize).clamp(1, 4096);
        let ny = ((target / nx as f64).round() as usize).clamp(1, 4096);
        let dims = [nx, ny];
        let cell = [w / nx as f64, h / ny as f64];
        let mut grid = SiteGrid {
            min,
            cell,
            dims,
            offsets: vec![0; nx * ny + 1],
            items: vec![0; points.len()],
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
            grid.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    fn cell_of(&self, p: [f64; 2]) -> [usize; 2] {
        [self.cell_of_coord(0, p[0]), self.cell_of_coord(1, p[1])]
    }

    fn cell_id(&self, c: [usize; 2]) -> usize {
        c[1] * self.dims[0] + c[0]
    }

    fn cell_items(&self, c: [usize; 2]) -> &[u32] {
        let id = self.cell_id(c);
        &self.items[self.offsets[id] as usize..self.offsets[id + 1] as usize]
    }

    /// Calls `f` for every point in cells that meet the box `[lo, hi]` (a superset of
    /// the points inside it). No margin is needed: points are bucketed with the same
    /// cell function, which is monotone in each coordinate (a rounded subtraction, a
    /// division by a positive constant, `floor` and clamping all are), so a point `p`
    /// with `lo <= p <= hi` has `cell(lo) <= cell(p) <= cell(hi)`.
    pub fn for_each_in_box(&self, lo: [f64; 2], hi: [f64; 2], mut f: impl FnMut(usize)) {
        let mut a = [0usize; 2];
        let mut b = [0usize; 2];
        for k in 0..2 {
            a[k] = self.cell_of_coord(k, lo[k]);
            b[k] = self.cell_of_coord(k, hi[k]);
        }
        for y in a[1]..=b[1] {
            for x in a[0]..=b[0] {
                for &i in self.cell_items([x, y]) {
                    f(i as usize);
                }
            }
        }
    }

    /// The cell index of coordinate `v` along axis `k`: `floor((v - min) / cell)`
    /// clamped to the grid (NaN to 0). For `x >= 0` the cast truncates, which is
    /// `floor`; the saturating cast and the clamp keep it monotone in `v`.
    #[inline]
    fn cell_of_coord(&self, k: usize, v: f64) -> usize {
        let x = (v - self.min[k]) / self.cell[k];
        if x.is_nan() || x < 0.0 {
            0
        } else {
            (x as usize).min(self.dims[k] - 1)
        }
    }

    /// Calls `f` for the points of the rings of cells at Chebyshev distance `ring`
    /// around the cell of `p`; returns `false` once the ring lies wholly outside the grid.
    pub fn for_each_in_ring(&self, p: [f64; 2], ring: usize, mut f: impl FnMut(usize)) -> bool {
        let c = self.cell_of(p);
        let r = ring as isize;
        let (cx, cy) = (c[0] as isize, c[1] as isize);
        let (nx, ny) = (self.dims[0] as isize, self.dims[1] as isize);
        if cx - r < 0 && cy - r < 0 && cx + r >= nx && cy + r >= ny && ring > 0 {
            return false;
        }
        for y in (cy - r)..=(cy + r) {
            if y < 0 || y >= ny {
                continue;
            }
            let full_row = y == cy - r || y == cy + r;
            let mut x = cx - r;
            while x <= cx + r {
                if x >= 0 && x < nx {
                    for &i in self.cell_items([x as usize, y as usize]) {
                        f(i as usize);
                    }
                }
                x += if full_row || r == 0 { 1 } else { 2 * r };
            }
        }
        true
    }
}

impl SiteGrid {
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
            let lo = self.cell_of_coord(k, p[k] - radius);
            let hi = self.cell_of_coord(k, p[k] + radius);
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

    #[test]
    fn box_queries_find_points_on_the_box_edges() {
        let pts: Vec<[f64; 2]> = (0..900)
            .map(|i| [(i % 30) as f64 / 29.0, (i / 30) as f64 / 29.0])
            .collect();
        let g = SiteGrid::new([0.0, 0.0], [1.0, 1.0], &pts);
        for (lo, hi) in [([0.2, 0.3], [0.5, 0.9]), ([1.0 / 29.0, 0.0], [2.0 / 29.0, 1.0 / 29.0])] {
            let mut found = Vec::new();
            g.for_each_in_box(lo, hi, |i| found.push(i));
            for (i, p) in pts.iter().enumerate() {
                if (0..2).all(|k| lo[k] <= p[k] && p[k] <= hi[k]) {
                    assert!(found.contains(&i), "{p:?} in [{lo:?}, {hi:?}]");
                }
            }
        }
    }
}
