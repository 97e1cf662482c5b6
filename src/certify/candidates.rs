//! Candidates: the sites that can be nearest somewhere in a cell, from rigorous
//! enclosures of every `d_s` over it (`docs/certificate.md`, section 3). Every other site
//! is proven strictly farther than some candidate on the whole cell.

use super::cell::Cell;
use super::centered::Centered;
use super::linear::Local;
use super::model::{enclosed_lambda_min_lower, Enclosures, Model};
use crate::arith::{step_down, Interval};

/// A site that can be nearest in a cell, with `d_s` over the cell as a centred form
/// when the model has one tensor per site (`None` for piecewise-linear models).
pub(crate) struct Candidate {
    /// The site.
    pub site: usize,
    /// `d_s` over the cell as a centred form, if the model has one tensor per site.
    pub form: Option<Centered>,
    /// Encloses `d_s` over the cell.
    pub range: Interval,
}

/// `c - s` as intervals.
pub(crate) fn offset(c: [f64; 2], s: [f64; 2]) -> [Interval; 2] {
    [Interval::difference(c[0], s[0]), Interval::difference(c[1], s[1])]
}

impl Enclosures<'_> {
    /// Encloses `d_s` over the box `c ± h`.
    pub fn distance_range(&self, s: usize, c: [f64; 2], h: [f64; 2], local: &Local) -> Interval {
        self.candidate(s, c, h, local).1
    }

    /// A candidate of the box `c ± h` with the enclosure of its distance, and (for the
    /// models with one tensor per site) `d_s` as a centred form, which the pair tests
    /// reuse.
    pub fn candidate(&self, s: usize, c: [f64; 2], h: [f64; 2], local: &Local) -> (Candidate, Interval) {
        let b = offset(c, self.site(s));
        match &self.model {
            Model::Linear(_) | Model::Constant(_) => {
                // every point of the cell lies in a triangle meeting it, whose tensor
                // enclosure covers the metric there: the union of those encloses the
                // metric on the whole cell, and one centred form uses it
                let range = local
                    .union
                    .as_ref()
                    .map_or(Interval::ENTIRE, |u| Centered::quadratic(&u.q, &b).range(h));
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

    /// Every site that can be nearest somewhere in `cell`, given the metric over it.
    pub fn root_candidates(&self, cell: &Cell, local: &Local) -> Vec<usize> {
        let (c, h) = cell.centre();
        crate::site_grid::sites_near_box(
            self.diagram.grid(),
            self.diagram.sites().len(),
            cell.lo,
            cell.hi,
            c,
            self.lambda_lo,
            |s| self.distance_range(s, c, h, local).hi(),
        )
    }

    /// The candidates of the box `c ± h` among `cands`, sorted by upper bound, and the
    /// smallest upper bound of `min_s d_s` over the box.
    pub fn cell_candidates(&self, cands: &[usize], cell: &Cell, local: &Local) -> (Vec<Candidate>, f64) {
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
        // under Du/Wang every distance at a point of the cell uses a tensor the union of
        // the triangles meeting it encloses, whose eigenvalue bound is the field's near
        // a fine region's cells, not its coarsest
        let cell_lambda_lo = local
            .union
            .as_ref()
            .map_or(self.lambda_lo, |u| enclosed_lambda_min_lower(&u.q).max(self.lambda_lo));
        let mut kept: Vec<Candidate> = Vec::with_capacity(cands.len());
        let mut lower: Vec<f64> = Vec::with_capacity(cands.len());
        for &s in cands {
            let l = self.lower_bound(s, cell, cell_lambda_lo);
            if l <= u0 || u0.is_nan() {
                kept.push(self.candidate(s, c, h, local).0);
                lower.push(l);
            }
        }
        let u = kept.iter().map(|k| k.range.hi()).fold(u0, f64::min);
        // both lower bounds are rigorous: the centred form's is loose on a cell next to
        // its site, the Euclidean one where the tensor is far from round
        let mut below = lower.iter().map(|&l| l <= u);
        kept.retain(|k| below.next().unwrap_or(true) && k.range.lo() <= u);
        // sites are distinct, so the order is total and an unstable sort is deterministic
        kept.sort_unstable_by(|a, b| a.range.hi().total_cmp(&b.range.hi()).then(a.site.cmp(&b.site)));
        (kept, u)
    }

    /// A rigorous lower bound of `d_s` on the cell: a lower bound of `lambda_min` of the
    /// tensor `d_s` uses there (the site's own under Labelle/Shewchuk, `cell_lambda_lo`
    /// under Du/Wang) times the squared Euclidean distance from the site to the box,
    /// every step rounded down (0 when no positive bound is known).
    fn lower_bound(&self, s: usize, cell: &Cell, cell_lambda_lo: f64) -> f64 {
        let lambda_lo = self.site_lambda_lo.get(s).copied().unwrap_or(cell_lambda_lo);
        if lambda_lo.is_nan() || lambda_lo <= 0.0 {
            return 0.0;
        }
        let p = self.site(s);
        // a rounded difference is within half an ulp of the exact one, so one step down
        // bounds it from below (an overflowed +inf steps down to f64::MAX, still below)
        let gap = |k: usize| {
            let below = step_down(cell.lo[k] - p[k]);
            let above = step_down(p[k] - cell.hi[k]);
            below.max(above).max(0.0)
        };
        // lambda_lo g^2 as (lambda_lo g) g: a huge eigenvalue bound times a tiny gap
        // does not underflow on the way
        let part = |g: f64| step_down(step_down(lambda_lo * g).max(0.0) * g).max(0.0);
        step_down(part(gap(0)) + part(gap(1))).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::super::cell::Cell;
    use super::super::model::Enclosures;
    use crate::metric::{Mesh, MetricField, PiecewiseLinear};
    use crate::test_support::Lcg;
    use crate::{Diagram, Distance, Domain, Tensor};
    use std::collections::HashSet;

    /// A Du/Wang diagram whose metric grows from 1 at `x = 0` to `10^4` at `x = 1`
    /// (sizes 100 times finer on the right), with sites spaced accordingly.
    fn graded_du_wang() -> Diagram {
        let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 4, 4).unwrap();
        let tensors = mesh
            .vertices()
            .iter()
            .map(|p| {
                let a = 10f64.powf(4.0 * p[0]);
                Tensor::new(a, 0.1 * a, 2.0 * a).unwrap()
            })
            .collect();
        let metric = MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors).unwrap());
        let mut rng = Lcg(7);
        let sites = (0..600)
            .map(|_| {
                // denser on the right
                let x = 1.0 - rng.next_unit().powi(3);
                [x, rng.next_unit()]
            })
            .collect();
        Diagram::new(Distance::DuWang, Domain::unit(), sites, metric).unwrap()
    }

    /// The cell's eigenvalue bound prunes candidates before their enclosures are built;
    /// no site that is exactly nearest at a point of the cell may be pruned. Checked on
    /// random cells of many sizes, at 16 points each with the exact nearest-site query,
    /// on a field whose coarsest eigenvalue is `10^4` times below its finest (so the
    /// field-wide bound, which was used before, is far looser than the cell's).
    #[test]
    fn the_cells_eigenvalue_bound_keeps_every_nearest_site() {
        let d = graded_du_wang();
        let enc = Enclosures::new(&d);
        let mut rng = Lcg(11);
        let (mut cells, mut tighter) = (0, 0);
        for _ in 0..300 {
            let side = 2f64.powi(-(2 + (rng.next_unit() * 8.0) as i32));
            let lo = [rng.next_unit() * (1.0 - side), rng.next_unit() * (1.0 - side)];
            let cell = Cell {
                lo,
                hi: [lo[0] + side, lo[1] + side],
                depth: 0,
            };
            let local = enc.local(&cell);
            let all: Vec<usize> = (0..d.sites().len()).collect();
            let (kept, _) = enc.cell_candidates(&all, &cell, &local);
            let kept: HashSet<usize> = kept.iter().map(|k| k.site).collect();
            let owners: HashSet<usize> = (0..16)
                .flat_map(|k| {
                    let t = [0.05 + 0.3 * (k % 4) as f64, 0.05 + 0.3 * (k / 4) as f64];
                    d.nearest_unchecked([lo[0] + side * t[0], lo[1] + side * t[1]])
                })
                .collect();
            assert!(
                owners.is_subset(&kept),
                "{owners:?} not all kept in {kept:?} at {lo:?} + {side}"
            );
            let cell_bound = super::enclosed_lambda_min_lower(&local.union.as_ref().unwrap().q);
            cells += 1;
            tighter += usize::from(cell_bound > 100.0 * enc.lambda_lo);
        }
        // the check bites where the cell's bound is far above the field's
        assert!(tighter > cells / 3, "{tighter} of {cells} cells");
    }
}
