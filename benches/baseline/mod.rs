//! The floating-point raster a practitioner writes instead of a certificate: label each
//! pixel centre by its nearest site in plain `f64`, then count the 4-connected
//! components of each label. A label with more than one component looks like an orphan.
//! Nothing here is rigorous (rounding decides near-ties, and features thinner than a
//! pixel are missed); it is the baseline the certificate's cost is measured against.

use orphanfree::metric::Location;
use orphanfree::{Diagram, Distance, MetricField, Tensor};
use rayon::prelude::*;

/// What the raster saw.
pub struct Raster {
    /// Labels (sites) with more than one component.
    pub split_labels: usize,
}

/// Sites bucketed in a uniform grid of about one site per cell.
struct Buckets {
    min: [f64; 2],
    cell: [f64; 2],
    dims: [usize; 2],
    cells: Vec<Vec<u32>>,
}

impl Buckets {
    fn new(d: &Diagram) -> Buckets {
        let (min, max) = (d.domain().min(), d.domain().max());
        let k = (d.sites().len() as f64).sqrt().ceil().max(1.0) as usize;
        let dims = [k, k];
        let cell = [(max[0] - min[0]) / k as f64, (max[1] - min[1]) / k as f64];
        let mut cells = vec![Vec::new(); k * k];
        for (i, s) in d.sites().iter().enumerate() {
            let [x, y] = Buckets::index(min, cell, dims, *s);
            cells[y * k + x].push(i as u32);
        }
        Buckets { min, cell, dims, cells }
    }

    fn index(min: [f64; 2], cell: [f64; 2], dims: [usize; 2], p: [f64; 2]) -> [usize; 2] {
        [0, 1].map(|k| (((p[k] - min[k]) / cell[k]).max(0.0) as usize).min(dims[k] - 1))
    }

    /// The nearest site to `p` under `dist`, searching rings of cells until the ring's
    /// Euclidean distance, times `sqrt(lambda_lo)`, exceeds the best distance found.
    fn nearest(&self, p: [f64; 2], lambda_lo: f64, dist: impl Fn(usize) -> f64) -> usize {
        let [cx, cy] = Buckets::index(self.min, self.cell, self.dims, p);
        let (mut best, mut arg) = (f64::INFINITY, 0);
        let side = self.cell[0].min(self.cell[1]);
        for ring in 0..self.dims[0].max(self.dims[1]) {
            let reach = (ring as f64 - 1.0).max(0.0) * side;
            if lambda_lo * reach * reach > best {
                break;
            }
            let (x0, x1) = (cx.saturating_sub(ring), (cx + ring).min(self.dims[0] - 1));
            let (y0, y1) = (cy.saturating_sub(ring), (cy + ring).min(self.dims[1] - 1));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if x.abs_diff(cx) != ring && y.abs_diff(cy) != ring {
                        continue;
                    }
                    for &s in &self.cells[y * self.dims[0] + x] {
                        let v = dist(s as usize);
                        if v < best {
                            best = v;
                            arg = s as usize;
                        }
                    }
                }
            }
        }
        arg
    }
}

fn quad(t: [f64; 3], e: [f64; 2]) -> f64 {
    t[0] * e[0] * e[0] + 2.0 * t[1] * e[0] * e[1] + t[2] * e[1] * e[1]
}

/// The metric at `p` in plain `f64` (Du/Wang).
fn tensor_at(metric: &MetricField, p: [f64; 2]) -> [f64; 3] {
    let first = |l: Location| l.triangles().first().copied().unwrap_or(0);
    match metric {
        MetricField::Uniform(t) => t.entries(),
        MetricField::PiecewiseConstant(f) => f.tensor(first(f.mesh().locate(p))).entries(),
        MetricField::PiecewiseLinear(f) => {
            let s = f.at::<f64>(first(f.mesh().locate(p)), &p);
            let den = s.den.unwrap_or(1.0);
            s.n.map(|x| x / den)
        }
        MetricField::PerSite(_) => unreachable!("per-site metrics are Labelle/Shewchuk only"),
    }
}

/// Labels a `side x side` raster of pixel centres and counts components per label.
pub fn raster(d: &Diagram, side: usize) -> Raster {
    let buckets = Buckets::new(d);
    let (min, max) = (d.domain().min(), d.domain().max());
    let sites = d.sites();
    let site_tensors: Vec<[f64; 3]> = match d.metric() {
        MetricField::PerSite(ts) => ts.iter().map(Tensor::entries).collect(),
        m => sites.iter().map(|&s| tensor_at(m, s)).collect(),
    };
    let lambda_lo = d.metric().eigenvalue_bounds().0;
    let labels: Vec<u32> = (0..side)
        .into_par_iter()
        .flat_map_iter(|j| {
            let buckets = &buckets;
            let site_tensors = &site_tensors;
            (0..side).map(move |i| {
                let p = [
                    min[0] + (max[0] - min[0]) * (i as f64 + 0.5) / side as f64,
                    min[1] + (max[1] - min[1]) * (j as f64 + 0.5) / side as f64,
                ];
                let shared = match d.distance() {
                    Distance::DuWang => Some(tensor_at(d.metric(), p)),
                    Distance::LabelleShewchuk => None,
                };
                buckets.nearest(p, lambda_lo, |s| {
                    let e = [p[0] - sites[s][0], p[1] - sites[s][1]];
                    quad(shared.unwrap_or(site_tensors[s]), e)
                }) as u32
            })
        })
        .collect();
    Raster {
        split_labels: split_labels(&labels, side, sites.len()),
    }
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        parent[i as usize] = parent[parent[i as usize] as usize];
        i = parent[i as usize];
    }
    i
}

/// Labels whose pixels form more than one 4-connected component (union-find).
fn split_labels(labels: &[u32], side: usize, sites: usize) -> usize {
    let mut parent: Vec<u32> = (0..labels.len() as u32).collect();
    for j in 0..side {
        for i in 0..side {
            let k = j * side + i;
            for n in [(i + 1 < side).then_some(k + 1), (j + 1 < side).then_some(k + side)]
                .into_iter()
                .flatten()
            {
                if labels[n] == labels[k] {
                    let (a, b) = (find(&mut parent, k as u32), find(&mut parent, n as u32));
                    parent[a as usize] = b;
                }
            }
        }
    }
    let mut roots: Vec<Vec<u32>> = vec![Vec::new(); sites];
    for k in 0..labels.len() {
        let r = find(&mut parent, k as u32);
        let list = &mut roots[labels[k] as usize];
        if !list.contains(&r) {
            list.push(r);
        }
    }
    roots.iter().filter(|r| r.len() > 1).count()
}
