//! What a diagram builds for its queries and the walk: the grid of its sites, the
//! Labelle/Shewchuk sites as the filters read them, the site neighborhoods and, on a mesh
//! field, where each site lies; all but the grid built on first use.

use super::{Diagram, Distance};
use crate::arith::Approx;
use crate::metric::{lift2, site_entries, MetricField};
use crate::neighborhood::{Neighborhood, Neighborhoods};
use crate::predicates::LsFastSite;
use crate::site_grid::SiteGrid;
use std::sync::OnceLock;

/// A diagram's index: the grid of its sites, built with the diagram (every query reads
/// it), and the caches that the queries and the walk build on first use. A clone keeps
/// what was built, except the neighborhoods ([`Neighborhoods`] starts empty).
#[derive(Clone, Debug)]
pub(super) struct Index {
    /// The sites' bucketing grid ([`SiteGrid`]).
    pub(super) grid: SiteGrid,
    /// Labelle/Shewchuk: each site tensor's entries as filter inputs
    /// ([`site_entries`]) and the sites as the semi-static filter reads them, formed on
    /// first use (only the walk and the nearest-site query read them, so building a
    /// diagram for the certificate or the net does not pay for them).
    pub(super) ls_sites: OnceLock<LsSites>,
    /// The site neighborhoods, each built on first use ([`crate::neighborhood`]).
    pub(super) hoods: OnceLock<Neighborhoods>,
    /// Du/Wang on a mesh field: per site, the triangle whose interior holds it (and,
    /// piecewise-linear, its tensor there), each formed on first use by the walk (the
    /// list too, so a diagram that is never walked does not hold it).
    pub(super) site_cells: OnceLock<Vec<OnceLock<SiteCell>>>,
}

impl Index {
    /// The index of a diagram with this grid, nothing else built yet.
    pub(super) fn new(grid: SiteGrid) -> Index {
        Index {
            grid,
            ls_sites: OnceLock::new(),
            hoods: OnceLock::new(),
            site_cells: OnceLock::new(),
        }
    }
}

/// The Labelle/Shewchuk sites as the walk's filters read them.
#[derive(Clone, Debug)]
pub(crate) struct LsSites {
    /// Each site tensor's entries as filter inputs ([`site_entries`]).
    pub(crate) entries: Vec<[Approx; 3]>,
    /// Each site for the semi-static filter.
    pub(crate) fast: Vec<LsFastSite>,
    /// The same in the order of the grid's positions ([`SiteGrid::order`]), so that a
    /// ring of cells reads them contiguously.
    pub(crate) by_position: Vec<LsFastSite>,
    /// Per site, a lower bound of its tensor's smallest eigenvalue.
    pub(crate) lambdas: Vec<f64>,
}

/// Du/Wang on a mesh field: where a site lies on the mesh.
#[derive(Clone, Debug)]
pub(crate) struct SiteCell {
    /// The triangle whose interior holds the site; `None` for a site on an edge or a
    /// vertex of the mesh.
    pub(crate) triangle: Option<usize>,
    /// Piecewise-linear, with a triangle: the filter's values of the tensor at the site,
    /// `N / den` the interpolation on that triangle (the only tensor there;
    /// [`crate::metric::interpolate`], `den = 2 area` of the triangle).
    pub(crate) tensor: Option<crate::metric::ScaledTensor<Approx>>,
}

impl Diagram {
    pub(crate) fn grid(&self) -> &SiteGrid {
        &self.index.grid
    }

    pub(crate) fn ls_sites(&self) -> &LsSites {
        self.index.ls_sites.get_or_init(|| {
            let entries: Vec<[Approx; 3]> = self.site_tensors.iter().map(site_entries).collect();
            let in_range = self.in_fast_range();
            let fast: Vec<LsFastSite> = entries
                .iter()
                .zip(&self.sites)
                .map(|(e, &p)| LsFastSite::new(p, e, in_range))
                .collect();
            let by_position = self.index.grid.order().iter().map(|&s| fast[s as usize]).collect();
            let lambdas = entries.iter().map(crate::neighborhood::lambda_lower).collect();
            LsSites {
                entries,
                fast,
                by_position,
                lambdas,
            }
        })
    }

    /// Labelle/Shewchuk: the entries of site `v`'s tensor as filter inputs.
    pub(crate) fn site_entries(&self, v: usize) -> &[Approx; 3] {
        &self.ls_sites().entries[v]
    }

    /// The neighborhood of site `b` (see [`crate::neighborhood`]), built on first use:
    /// Labelle/Shewchuk always, Du/Wang on mesh fields for sites whose ball fits in one
    /// triangle.
    pub(crate) fn neighborhood(&self, b: usize) -> Option<&Neighborhood> {
        let hoods = self.index.hoods.get_or_init(|| Neighborhoods::new(self.sites.len()));
        hoods.get(b, || match self.distance {
            Distance::LabelleShewchuk => {
                let ls = self.ls_sites();
                let inputs = crate::neighborhood::LsInputs {
                    sites: &self.sites,
                    entries: &ls.entries,
                    fast: &ls.fast,
                    lambdas: &ls.lambdas,
                    grid: &self.index.grid,
                    lambda_lo: self.field_lambda.0,
                };
                crate::neighborhood::build_ls(&inputs, b)
            }
            Distance::DuWang => {
                let inputs = crate::neighborhood::DwInputs {
                    sites: &self.sites,
                    grid: &self.index.grid,
                    metric: &self.metric,
                    ref_lambda: &self.ref_lambda,
                    in_range: self.in_fast_range(),
                };
                crate::neighborhood::build_dw(&inputs, b)
            }
        })
    }

    /// Whether the domain lies within the semi-static filter's range.
    pub(super) fn in_fast_range(&self) -> bool {
        [self.domain.min, self.domain.max]
            .iter()
            .flatten()
            .all(|x| x.abs() <= crate::predicates::MAX_FAST)
    }

    /// How many neighborhoods have been built.
    #[cfg(test)]
    pub(crate) fn neighborhoods_built(&self) -> usize {
        self.index.hoods.get().map_or(0, Neighborhoods::built)
    }

    /// Labelle/Shewchuk: every site as the semi-static filter reads it.
    pub(crate) fn ls_fast_sites(&self) -> &[LsFastSite] {
        &self.ls_sites().fast
    }

    /// A mesh field: where site `v` lies ([`SiteCell`]), located exactly on first use
    /// (starting at `*hint`, see [`crate::Mesh::locate_with_hint`]).
    pub(crate) fn site_cell(&self, v: usize, hint: &mut crate::metric::LocateHint) -> &SiteCell {
        let cells = self
            .index
            .site_cells
            .get_or_init(|| self.sites.iter().map(|_| OnceLock::new()).collect());
        cells[v].get_or_init(|| {
            let mesh = self
                .metric
                .mesh()
                .expect("site cells are asked for mesh fields only: this is a bug in orphanfree");
            let p = self.sites[v];
            let crate::metric::Location::Triangle(t) = mesh.locate_with_hint(p, hint) else {
                return SiteCell {
                    triangle: None,
                    tensor: None,
                };
            };
            let tensor = match &self.metric {
                MetricField::PiecewiseLinear(f) => Some(f.at::<Approx>(t, &lift2(p))),
                _ => None,
            };
            SiteCell {
                triangle: Some(t),
                tensor,
            }
        })
    }
}
