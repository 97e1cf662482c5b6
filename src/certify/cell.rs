//! The certificate's cells: closed boxes of the domain, refined into quarters, or for the
//! mesh models into halves across the side the metric makes longer.

use crate::diagram::Diagram;
use crate::metric::approx_entries;
use crate::Distance;

/// A closed box `[lo, hi]` at a refinement level (root cells are level 0).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cell {
    /// The lower corner.
    pub lo: [f64; 2],
    /// The upper corner.
    pub hi: [f64; 2],
    /// How many times a root cell was split to get this one.
    pub depth: u32,
}

impl Cell {
    /// An `f64` centre and half-widths rounded up so that the box `c ± h` contains the cell.
    pub fn centre(&self) -> ([f64; 2], [f64; 2]) {
        let c = [0.5 * self.lo[0] + 0.5 * self.hi[0], 0.5 * self.lo[1] + 0.5 * self.hi[1]];
        let h = [0, 1].map(|k| (c[k] - self.lo[k]).max(self.hi[k] - c[k]).next_up());
        (c, h)
    }

    /// Whether `f64` can split the cell into four smaller ones (its centre lies strictly
    /// inside in both coordinates). Refinement goes no deeper than this, whatever the
    /// depth limit.
    pub fn splittable(&self) -> bool {
        self.halvable() == [true, true]
    }

    /// Per side, whether `f64` can halve it: the centre lies strictly inside in that
    /// coordinate.
    fn halvable(&self) -> [bool; 2] {
        let (c, _) = self.centre();
        [0, 1].map(|k| self.lo[k] < c[k] && c[k] < self.hi[k])
    }

    /// Which of its sides `f64` can halve (the centre lies strictly inside in that
    /// coordinate), as `halve` asks, or `None` when it can halve none of them. A side
    /// asked for that cannot be halved is left whole, and when neither asked for can be,
    /// the other one is halved.
    pub fn plan(&self, halve: Halve) -> Option<Halve> {
        let can = self.halvable();
        let wants = match halve {
            Halve::Both => [true, true],
            Halve::X => [true, false],
            Halve::Y => [false, true],
        };
        let pick = |sides: [bool; 2]| match sides {
            [true, true] => Some(Halve::Both),
            [true, false] => Some(Halve::X),
            [false, true] => Some(Halve::Y),
            [false, false] => None,
        };
        pick([0, 1].map(|k| wants[k] && can[k])).or_else(|| pick(can))
    }

    /// The halves or quarters of the cell that `halve` asks for, in [`Cell::split`]'s
    /// order (they cover the cell exactly: they share the `f64` split lines). Each is
    /// one level deeper. The caller checks with [`Cell::plan`] that the split lines lie
    /// strictly inside.
    pub fn split_by(&self, halve: Halve) -> impl Iterator<Item = Cell> {
        let (c, _) = self.centre();
        let d = self.depth + 1;
        let (cells, n) = match halve {
            Halve::Both => (self.split(), 4),
            Halve::X => {
                let left = Cell {
                    lo: self.lo,
                    hi: [c[0], self.hi[1]],
                    depth: d,
                };
                let right = Cell {
                    lo: [c[0], self.lo[1]],
                    hi: self.hi,
                    depth: d,
                };
                ([left, right, left, right], 2)
            }
            Halve::Y => {
                let below = Cell {
                    lo: self.lo,
                    hi: [self.hi[0], c[1]],
                    depth: d,
                };
                let above = Cell {
                    lo: [self.lo[0], c[1]],
                    hi: self.hi,
                    depth: d,
                };
                ([below, above, below, above], 2)
            }
        };
        cells.into_iter().take(n)
    }

    /// The four quarters (they cover the cell exactly: they share the f64 split lines).
    pub fn split(&self) -> [Cell; 4] {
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

    /// The centre and the four corners: where witnesses are looked for.
    pub fn points(&self) -> [[f64; 2]; 5] {
        let (c, _) = self.centre();
        [c, self.lo, self.hi, [self.lo[0], self.hi[1]], [self.hi[0], self.lo[1]]]
    }
}

/// Which sides of a cell a split halves: both (quarters), or only the one that is longer
/// in the metric over the cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Halve {
    /// Both sides: four quarters.
    Both,
    /// The `x` side only: a left and a right half.
    X,
    /// The `y` side only: a lower and an upper half.
    Y,
}

/// A side of a cell is halved alone when its length in the metric is more than this many
/// times the other's ([`halve_for`]).
const LONGER_SIDE: f64 = 2.0;

/// The split that keeps a cell about as wide as long in the metric `q` over it (an
/// enclosure of the tensors there): the side whose metric length `h_k sqrt(q_kk)` is
/// more than [`LONGER_SIDE`] times the other's is halved alone, and otherwise both are.
/// Under a metric stretched along an axis (a boundary layer: sizes 100 times finer
/// across than along), quarters would make cells that hold a hundred sites' regions
/// across before they are narrow enough along the fine direction; halves along it
/// alone follow the regions' shape. It only chooses cells, never what is decided:
/// every split covers its cell exactly.
pub(crate) fn halve_for(h: [f64; 2], q: [f64; 2]) -> Halve {
    let length = [0, 1].map(|k| h[k] * q[k].sqrt());
    if length[0] > LONGER_SIDE * length[1] {
        Halve::X
    } else if length[1] > LONGER_SIDE * length[0] {
        Halve::Y
    } else {
        // comparable, or not comparable (NaN, from a negative or NaN entry, or infinity
        // on both sides)
        Halve::Both
    }
}

/// At most this many sites in a root cell: a grid cell holding more is split in four
/// (the refinement's split lines) until none does, so that dense parts of a graded site
/// set get small root cells and the refinement starts where the regions are, not `k`
/// levels above them with `k^2` candidate pairs per cell. Four keeps uniform nets on the
/// plain grid and lets a near-coincident pair sit in one root. The layout is a choice
/// of cells, never a decision.
const ROOT_SITES: usize = 4;

/// A root cell holding a site whose region is estimated more than `2^TINY_REGION` times
/// narrower than the cell ([`Layout::radius_outside`]) is split too, down to that ratio: the
/// depth limit then counts levels below the region's own scale, not the domain's, so a
/// region `2^-1000` of the domain wide is refined like any other. Eight levels above
/// the region keep the refinement's usual start for regions of ordinary sizes (an
/// adapted mesh of anisotropy `10^4` has regions about `2^7` narrower than its root
/// cells).
const TINY_REGION: i32 = 8;

/// The root cells: a grid of about one cell per site, shaped like the domain, whose
/// cells holding more than [`ROOT_SITES`] sites, or a site with a tiny region
/// ([`TINY_REGION`]), are split in quarters (recursively, while `f64` can split them)
/// into root cells of their own, in grid order and each cell's quarters in
/// [`Cell::split`]'s order.
pub(crate) fn root_cells(diagram: &Diagram) -> Vec<Cell> {
    let (lo, hi) = (diagram.domain().min(), diagram.domain().max());
    let sites = diagram.sites();
    let n = sites.len().max(1) as f64;
    // square-ish root cells; the clamp only bounds the counts for a degenerate domain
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
    // the sites of each grid cell, by a rounded bucket index: a site placed in a
    // neighbouring cell only changes where the grid is split, never what is decided
    let mut buckets: Vec<Vec<usize>> = vec![Vec::new(); nx * ny];
    let index = |x: f64, k: usize, m: usize| -> usize {
        let t = ((x - lo[k]) / (hi[k] - lo[k]) * m as f64).floor();
        if t.is_nan() || t < 0.0 {
            0
        } else {
            (t as usize).min(m - 1)
        }
    };
    let bucket_of: Vec<(usize, usize)> = sites.iter().map(|p| (index(p[0], 0, nx), index(p[1], 1, ny))).collect();
    for (v, &(i, j)) in bucket_of.iter().enumerate() {
        buckets[j * nx + i].push(v);
    }
    // the site tensors in plain f64, once (Labelle/Shewchuk only: see region_radius)
    let entries: Vec<[f64; 3]> = match diagram.distance() {
        Distance::LabelleShewchuk => (0..sites.len())
            .map(|v| approx_entries(&diagram.site_tensor(v).source))
            .collect(),
        Distance::DuWang => Vec::new(),
    };
    let layout = Layout {
        diagram,
        entries: &entries,
        buckets: &buckets,
        bucket_of: &bucket_of,
        nx,
        ny,
    };
    let mut cells = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let cell = Cell {
                lo: [line(0, i, nx), line(1, j, ny)],
                hi: [line(0, i + 1, nx), line(1, j + 1, ny)],
                depth: 0,
            };
            layout.split(cell, &buckets[j * nx + i], &mut cells);
        }
    }
    cells
}

/// What the root layout needs: the sites and the grid's buckets.
struct Layout<'a> {
    diagram: &'a Diagram,
    /// Each site's tensor in plain `f64` (Labelle/Shewchuk; empty under Du/Wang).
    entries: &'a [[f64; 3]],
    /// The sites of each grid cell.
    buckets: &'a [Vec<usize>],
    /// Each site's grid cell `(i, j)`.
    bucket_of: &'a [(usize, usize)],
    nx: usize,
    ny: usize,
}

impl Layout<'_> {
    /// Whether a cell holding `sites` is too coarse for a tiny region ([`TINY_REGION`]).
    fn tiny(&self, cell: &Cell, sites: &[usize]) -> bool {
        let side = (cell.hi[0] - cell.lo[0]).min(cell.hi[1] - cell.lo[1]);
        sites.iter().any(|&v| {
            let r = self.radius_outside(cell, v);
            r > 0.0 && crate::scaling::mul_pow2(r, TINY_REGION) < side
        })
    }

    /// [`region_radius`] of site `v` against the competitors of its 3 x 3 grid cells
    /// that lie outside `cell`: sites in the cell itself are refined together, whatever
    /// their regions among themselves (near-coincident sites have tiny regions at their
    /// own scale but reach as far as the sites around them allow), and the root cell
    /// should be about the size of what they share.
    fn radius_outside(&self, cell: &Cell, v: usize) -> f64 {
        let (i, j) = self.bucket_of[v];
        let points = self.diagram.sites();
        let outside = |w: &usize| {
            let p = points[*w];
            !(0..2).all(|k| cell.lo[k] <= p[k] && p[k] <= cell.hi[k])
        };
        let near = (j.saturating_sub(1)..(j + 2).min(self.ny))
            .flat_map(|jj| (i.saturating_sub(1)..(i + 2).min(self.nx)).map(move |ii| jj * self.nx + ii))
            .flat_map(|b| self.buckets[b].iter().copied())
            .filter(outside);
        region_radius(points, self.entries, v, near)
    }

    /// Pushes `cell` as a root cell, or its quarters' root cells when it is too coarse
    /// for its `sites` and `f64` splits it (its centre strictly inside). Quarters of a
    /// dense cell start at depth 0; quarters split off around a tiny region keep counting
    /// levels (they are where the refinement would have been anyway) unless they hold
    /// sites, so that only the cells around the tiny region, and around other sites, get
    /// the full depth.
    fn split(&self, mut cell: Cell, sites: &[usize], out: &mut Vec<Cell>) {
        let dense = sites.len() > ROOT_SITES;
        if !cell.splittable() || !(dense || self.tiny(&cell, sites)) {
            if !sites.is_empty() {
                cell.depth = 0;
            }
            out.push(cell);
            return;
        }
        let points = self.diagram.sites();
        for mut quarter in cell.split() {
            if dense {
                quarter.depth = 0;
            }
            let inside: Vec<usize> = sites
                .iter()
                .copied()
                .filter(|&v| {
                    // half-open quarters, closed on the cell's own upper sides
                    let p = points[v];
                    (0..2).all(|k| quarter.lo[k] <= p[k] && (p[k] < quarter.hi[k] || quarter.hi[k] == cell.hi[k]))
                })
                .collect();
            self.split(quarter, &inside, out);
        }
    }
}

/// An estimate of how far site `v`'s region reaches at least, under Labelle/Shewchuk
/// (`entries`: the site tensors): `sqrt(min_w d_w(v) / tr M_v)` over the competitors `w`
/// in `near` (a competitor's distance at `v` bounds how far `v`'s distance may grow
/// before `w` takes over, and `tr M_v` bounds `v`'s largest eigenvalue). In plain `f64`
/// with the offsets normalised, so that it neither overflows nor underflows on
/// coordinates near the ends of the range; 0 (no estimate) when it is not a positive
/// finite number, and under Du/Wang (no `entries`), where every distance at a point uses
/// the point's tensor, so that regions are tiny only around near-coincident sites,
/// which [`ROOT_SITES`] keeps together. It chooses root cells only.
fn region_radius(sites: &[[f64; 2]], entries: &[[f64; 3]], v: usize, near: impl Iterator<Item = usize>) -> f64 {
    let Some(own) = entries.get(v) else {
        return 0.0;
    };
    let trace = own[0] + own[2];
    let p = sites[v];
    let mut best = f64::INFINITY;
    for w in near.filter(|&w| w != v) {
        let q = sites[w];
        let [a, b, c] = entries[w];
        let d = [p[0] - q[0], p[1] - q[1]];
        let scale = d[0].abs().max(d[1].abs());
        let u = d.map(|x| x / scale);
        // d_w(v) = scale^2 (u^T M u), so the radius is scale sqrt(u^T M u / tr)
        let form = a * u[0] * u[0] + 2.0 * b * u[0] * u[1] + c * u[1] * u[1];
        let r = scale * (form.sqrt() / trace.sqrt());
        if r < best {
            best = r;
        }
    }
    if best.is_finite() && best > 0.0 {
        best
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Domain, MetricField, Tensor};

    fn per_site(sites: Vec<[f64; 2]>, tensors: Vec<Tensor>, half: f64) -> Diagram {
        let domain = Domain::new([-half, -half], [half, half]).unwrap();
        Diagram::new(Distance::LabelleShewchuk, domain, sites, MetricField::PerSite(tensors)).unwrap()
    }

    /// A side is halved alone when it is more than twice as long as the other in the
    /// metric; halves and quarters tile the cell exactly, one level deeper; a side `f64`
    /// cannot halve is left whole.
    #[test]
    fn cells_are_halved_along_the_side_the_metric_makes_longer() {
        // a boundary layer: 100 times finer across (y) than along (x)
        assert_eq!(halve_for([0.5, 0.5], [1.0, 1e4]), Halve::Y);
        assert_eq!(halve_for([0.5, 0.5], [1e4, 1.0]), Halve::X);
        assert_eq!(halve_for([0.5, 0.5], [1.0, 3.0]), Halve::Both);
        // a cell 60 times longer than wide in x under that layer's metric is nearly
        // square in it
        assert_eq!(halve_for([0.5, 0.008], [1.0, 1e4]), Halve::Both);
        assert_eq!(halve_for([0.5, 0.001], [1.0, 1e4]), Halve::X);
        // nothing comparable: quarters
        assert_eq!(halve_for([0.5, 0.5], [f64::NAN, 1.0]), Halve::Both);
        assert_eq!(halve_for([f64::INFINITY, f64::INFINITY], [1.0, 1.0]), Halve::Both);
        let cell = Cell {
            lo: [0.0, 1.0],
            hi: [3.0, 2.0],
            depth: 4,
        };
        for halve in [Halve::Both, Halve::X, Halve::Y] {
            assert_eq!(cell.plan(halve), Some(halve));
            let parts: Vec<Cell> = cell.split_by(halve).collect();
            assert_eq!(parts.len(), if halve == Halve::Both { 4 } else { 2 });
            assert!(parts.iter().all(|p| p.depth == 5));
            let area: f64 = parts.iter().map(|p| (p.hi[0] - p.lo[0]) * (p.hi[1] - p.lo[1])).sum();
            assert_eq!(area, 3.0);
            // every part inside the cell, and no two overlapping in more than a side
            for (i, p) in parts.iter().enumerate() {
                assert!((0..2).all(|k| cell.lo[k] <= p.lo[k] && p.hi[k] <= cell.hi[k]));
                for q in &parts[i + 1..] {
                    let overlap = (0..2).map(|k| (p.hi[k].min(q.hi[k]) - p.lo[k].max(q.lo[k])).max(0.0));
                    assert_eq!(overlap.product::<f64>(), 0.0);
                }
            }
        }
        // y one ulp wide: only x can be halved, whatever is asked
        let thin = Cell {
            lo: [0.0, 1.0],
            hi: [1.0, 1.0f64.next_up()],
            depth: 0,
        };
        assert_eq!(thin.plan(Halve::Y), Some(Halve::X));
        assert_eq!(thin.plan(Halve::Both), Some(Halve::X));
        let point = Cell {
            lo: [1.0, 1.0],
            hi: [1.0f64.next_up(), 1.0f64.next_up()],
            depth: 0,
        };
        assert_eq!(point.plan(Halve::Both), None);
    }

    #[test]
    fn root_cells_shrink_around_a_tiny_region_and_only_there() {
        let t = |a: f64, c: f64| Tensor::new(a, 0.0, c).unwrap();
        let far = vec![[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]];
        // ordinary regions: the plain grid of about one cell per site
        let plain = per_site(far.clone(), vec![t(1.0, 1.0); 4], 1.7);
        assert_eq!(root_cells(&plain).len(), 4);
        // a site whose tensor is 2^60 times larger: its region is about 2^-30 as wide
        let mut sites = far;
        sites.push([0.3, 0.2]);
        let mut tensors = vec![t(1.0, 1.0); 4];
        tensors.push(t(2f64.powi(60), 2f64.powi(60)));
        let tiny = per_site(sites, tensors, 1.7);
        let roots = root_cells(&tiny);
        let side = |c: &Cell| (c.hi[0] - c.lo[0]).min(c.hi[1] - c.lo[1]);
        let around = roots
            .iter()
            .filter(|c| (0..2).all(|k| c.lo[k] <= [0.3, 0.2][k] && [0.3, 0.2][k] <= c.hi[k]))
            .map(side)
            .fold(f64::INFINITY, f64::min);
        // about 2^-30 times TINY_REGION's 2^8 (not the domain's 3.4 / 2)
        assert!(around < 2f64.powi(-20) && around > 2f64.powi(-26), "{around:e}");
        // the roots still tile the domain: their areas add up (each split is exact)
        let area: f64 = roots.iter().map(|c| (c.hi[0] - c.lo[0]) * (c.hi[1] - c.lo[1])).sum();
        assert!((area - 3.4 * 3.4).abs() < 1e-9, "{area}");
        // the cells split off around it keep counting levels, the one holding the site
        // starts again at 0
        assert!(roots.iter().any(|c| c.depth > 15));
        assert!(roots
            .iter()
            .filter(|c| (0..2).all(|k| c.lo[k] <= [0.3, 0.2][k] && [0.3, 0.2][k] <= c.hi[k]))
            .all(|c| c.depth == 0));
    }
}
