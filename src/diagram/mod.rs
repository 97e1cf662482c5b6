//! Sites, a metric field and a distance kind: the anisotropic Voronoi diagram, queried
//! exactly.
//!
//! This file holds the public type ([`Diagram`], [`Distance`], [`Domain`]), its
//! validation and its public queries. What stands behind them is in the submodules:
//! `index` (the grid of the sites and the caches built on first use: the sites as the
//! filters read them, the neighborhoods, where each site lies on the mesh), `nearest`
//! (the nearest-site search and the buffers it reuses) and `view` (how distances are
//! compared at one point).

use crate::error::{check_finite, InputError};
use crate::index::compact;
use crate::metric::{check_mesh_range, MetricField, RefLambda, TensorAt, TensorRef};
use crate::predicates::{distance_sign, radius_sign};
use crate::site_grid::SiteGrid;
use crate::Sign;
use std::cmp::Ordering;

mod index;
mod nearest;
mod view;

use index::Index;
pub(crate) use nearest::NearScratch;
pub(crate) use view::{distance_enclosure, View};

/// How the distance from a site to a point is measured (squared, site first).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Distance {
    /// Labelle/Shewchuk: `d_v(p) = (p - v)^T Q_v (p - v)`, the metric at the site.
    LabelleShewchuk,
    /// Du/Wang: `d_v(p) = (p - v)^T Q_p (p - v)`, the metric at the point.
    DuWang,
}

/// An axis-aligned box `[min, max]`, closed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    min: [f64; 2],
    max: [f64; 2],
}

impl Domain {
    /// Validates a box: finite, `min < max` in both coordinates.
    pub fn new(min: [f64; 2], max: [f64; 2]) -> Result<Domain, InputError> {
        check_finite(|| "domain".into(), &[min[0], min[1], max[0], max[1]])?;
        for (k, name) in ["x", "y"].iter().enumerate() {
            if min[k] >= max[k] {
                return Err(InputError::BadDomain {
                    reason: format!(
                        "empty or inverted in {name}: min {:?} >= max {:?}; write [[xmin, ymin], [xmax, ymax]]",
                        min[k], max[k]
                    ),
                });
            }
        }
        Ok(Domain { min, max })
    }

    /// The unit square.
    pub fn unit() -> Domain {
        Domain {
            min: [0.0, 0.0],
            max: [1.0, 1.0],
        }
    }

    /// Lower corner.
    pub fn min(&self) -> [f64; 2] {
        self.min
    }

    /// Upper corner.
    pub fn max(&self) -> [f64; 2] {
        self.max
    }

    /// Exact closed containment (f64 comparisons are exact).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        (0..2).all(|k| self.min[k] <= p[k] && p[k] <= self.max[k])
    }
}

/// An anisotropic Voronoi diagram: `R_v = { p : d_v(p) <= d_w(p) for all w }`, closed,
/// so points with tied nearest sites belong to every tied site.
///
/// ```
/// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
/// let diagram = Diagram::new(
///     Distance::LabelleShewchuk,
///     Domain::unit(),
///     vec![[0.25, 0.5], [0.75, 0.5]],
///     MetricField::Uniform(Tensor::new(1.0, 0.0, 4.0)?),
/// )?;
/// assert_eq!(diagram.nearest_sites([0.1, 0.9])?, vec![0]);
/// // the bisector x = 0.5 is a tie: both sites own it
/// assert_eq!(diagram.nearest_sites([0.5, 0.2])?, vec![0, 1]);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Diagram {
    distance: Distance,
    domain: Domain,
    sites: Vec<[f64; 2]>,
    metric: MetricField,
    /// Labelle/Shewchuk: the tensor of each site. Empty for Du/Wang.
    site_tensors: Vec<TensorAt>,
    /// Rigorous bounds over every tensor the field takes (so over the site tensors too).
    field_lambda: (f64, f64),
    /// Per tensor reference, a rigorous lower bound of `lambda_min` (Du/Wang views).
    ref_lambda: RefLambda,
    /// The grid of the sites, and what the queries and the walk build on first use.
    index: Index,
}

impl Diagram {
    /// Validates and builds a diagram. Rejects, naming the item: no sites, non-finite
    /// or duplicate sites, sites outside the domain, a per-site metric with the wrong
    /// count or with Du/Wang, a mesh that does not cover the domain, coordinates outside
    /// the exact range of mesh point location, and (Labelle/Shewchuk) a site on the
    /// boundary between piecewise-constant triangles with different tensors.
    pub fn new(
        distance: Distance,
        domain: Domain,
        sites: Vec<[f64; 2]>,
        metric: MetricField,
    ) -> Result<Diagram, InputError> {
        if sites.is_empty() {
            return Err(InputError::NoSites);
        }
        crate::index::within_limit(sites.len()).map_err(|count| InputError::TooManySites { count })?;
        for (i, s) in sites.iter().enumerate() {
            check_finite(|| format!("site {i}"), s)?;
            if !domain.contains(*s) {
                return Err(InputError::OutsideDomain {
                    item: format!("site {i}"),
                    point: *s,
                });
            }
        }
        check_distinct(&sites)?;
        check_covers(&domain, &metric)?;
        if metric.mesh().is_some() {
            for (i, s) in sites.iter().enumerate() {
                check_mesh_range(|| format!("site {i}"), *s)?;
            }
        }
        let site_tensors = match (distance, &metric) {
            (Distance::DuWang, MetricField::PerSite(_)) => return Err(InputError::PerSiteWithDuWang),
            (Distance::DuWang, _) => Vec::new(),
            (Distance::LabelleShewchuk, _) => ls_site_tensors(&sites, &metric)?,
        };
        let field_lambda = metric.eigenvalue_bounds();
        let ref_lambda = RefLambda::new(&metric);
        let index = Index::new(SiteGrid::new(domain.min, domain.max, &sites));
        Ok(Diagram {
            distance,
            domain,
            sites,
            metric,
            site_tensors,
            field_lambda,
            ref_lambda,
            index,
        })
    }

    /// The distance kind.
    pub fn distance(&self) -> Distance {
        self.distance
    }

    /// The domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The sites, in input order.
    pub fn sites(&self) -> &[[f64; 2]] {
        &self.sites
    }

    /// The metric field.
    pub fn metric(&self) -> &MetricField {
        &self.metric
    }

    /// Rigorous bounds on the eigenvalues of every tensor of the field.
    pub fn field_eigenvalue_bounds(&self) -> (f64, f64) {
        self.field_lambda
    }

    /// A rigorous lower bound of `lambda_min` over the Labelle/Shewchuk site tensors.
    pub(crate) fn site_lambda_lo(&self) -> f64 {
        self.field_lambda.0
    }

    /// The Labelle/Shewchuk tensor of site `v`.
    pub(crate) fn site_tensor(&self, v: usize) -> &TensorAt {
        &self.site_tensors[v]
    }

    /// Checks that a query point is usable: finite, in the domain and, for mesh fields,
    /// in the exact point-location range.
    pub fn check_point(&self, item: impl Fn() -> String, p: [f64; 2]) -> Result<(), InputError> {
        check_query_point(&self.domain, &self.metric, item, p)
    }

    /// Compares the squared distance `d_v(p)` with a squared radius `r2` exactly:
    /// `Less` when `d_v(p) < r2`. Where several tensors apply (a boundary between
    /// piecewise-constant Du/Wang elements), `d_v(p)` is the smallest of them, matching
    /// the closure semantics of regions.
    ///
    /// ```
    /// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
    /// use std::cmp::Ordering;
    /// let d = Diagram::new(Distance::DuWang, Domain::unit(), vec![[0.0, 0.0]], MetricField::Uniform(Tensor::new(4.0, 0.0, 1.0)?))?;
    /// // d = 4 * 0.5^2 = 1 exactly
    /// assert_eq!(d.compare_distance(0, [0.5, 0.0], 1.0)?, Ordering::Equal);
    /// assert_eq!(d.compare_distance(0, [0.0, 0.5], 1.0)?, Ordering::Less);
    /// # Ok::<(), orphanfree::InputError>(())
    /// ```
    pub fn compare_distance(&self, v: usize, p: [f64; 2], r2: f64) -> Result<Ordering, InputError> {
        self.compare_with(v, p, r2, "squared radius", distance_sign)
    }

    /// Compares the distance `D(v, p) = sqrt(d_v(p))` with a radius `r >= 0` exactly
    /// (`d_v(p)` against `r^2`, the square formed without rounding). Same closure
    /// semantics as [`Diagram::compare_distance`].
    pub fn compare_radius(&self, v: usize, p: [f64; 2], r: f64) -> Result<Ordering, InputError> {
        self.compare_with(v, p, r, "radius", radius_sign)
    }

    /// [`Diagram::compare_distance`] and [`Diagram::compare_radius`]: the smallest of
    /// `sign(p, v, tensor, x)` over the tensors that apply at `p`, after checking the
    /// point, the number (named `what` in the error) and the site index.
    fn compare_with(
        &self,
        v: usize,
        p: [f64; 2],
        x: f64,
        what: &str,
        sign: fn([f64; 2], [f64; 2], &TensorAt, f64) -> Sign,
    ) -> Result<Ordering, InputError> {
        self.check_point(|| "query point".into(), p)?;
        check_finite(|| what.into(), &[x])?;
        let site = self.site_index(v)?;
        Ok(self
            .views_at(p)
            .iter()
            .map(|view| sign(p, site, self.view_tensor(view, v), x).as_ordering())
            .min()
            .expect("at least one view: this is a bug in orphanfree"))
    }

    /// A rigorous enclosure `(lo, hi)` of the squared distance `d_v(p)` (the smallest
    /// over the tensors that apply at `p`, as in [`Diagram::compare_distance`]).
    pub fn distance_bounds(&self, v: usize, p: [f64; 2]) -> Result<(f64, f64), InputError> {
        self.check_point(|| "query point".into(), p)?;
        self.site_index(v)?;
        let mut out = (f64::INFINITY, f64::INFINITY);
        for view in self.views_at(p) {
            let (lo, hi) = self.distance_bounds_in(&view, p, v);
            out = (out.0.min(lo), out.1.min(hi));
        }
        Ok(out)
    }

    fn site_index(&self, v: usize) -> Result<[f64; 2], InputError> {
        self.sites.get(v).copied().ok_or(InputError::NoSuchSite {
            index: v,
            count: self.sites.len(),
        })
    }

    /// Rigorous bounds `(lo, hi)` on the eigenvalues of every tensor that mesh
    /// triangle `t` takes (its closure included), or of the uniform tensor for
    /// `t = None`. Not for per-site fields.
    pub(crate) fn triangle_eigenvalue_bounds(&self, t: Option<usize>) -> (f64, f64) {
        self.ref_lambda
            .bounds(t.map_or(TensorRef::Uniform, |t| TensorRef::Triangle(compact(t))))
    }

    /// Every nearest site of `p` (all exactly tied sites), in increasing index order.
    ///
    /// Errors when `p` is unusable (see [`Diagram::check_point`]). On a boundary between
    /// piecewise-constant Du/Wang elements, every adjacent element's tensor applies and
    /// the result is the union of their nearest sets (closure semantics). Cost: a grid
    /// search pruned with rigorous eigenvalue bounds, then exact comparisons among the
    /// surviving candidates; about O(1) comparisons for well-spread sites.
    pub fn nearest_sites(&self, p: [f64; 2]) -> Result<Vec<usize>, InputError> {
        self.check_point(|| "query point".into(), p)?;
        Ok(self.nearest_unchecked(p))
    }

    /// [`Diagram::nearest_sites`] by brute force over every site: the test oracle.
    pub fn nearest_sites_brute(&self, p: [f64; 2]) -> Result<Vec<usize>, InputError> {
        self.check_point(|| "query point".into(), p)?;
        let mut out = Vec::new();
        for view in self.views_at(p) {
            out.extend(self.argmin(&view, p, 0..self.sites.len()));
        }
        out.sort_unstable();
        out.dedup();
        Ok(out)
    }

    /// Compares the distances of sites `v` and `w` at `p`: `Less` when `v` is strictly
    /// closer, `Equal` on an exact tie, `Greater` when `w` is strictly closer. For a
    /// point on a boundary between piecewise-constant Du/Wang elements with different
    /// tensors the answer may differ per element: this returns the comparison under the
    /// first (lowest-index) element containing `p`.
    ///
    /// Errors when `p` is unusable (see [`Diagram::check_point`]), and with
    /// [`InputError::NoSuchSite`] naming `v` or `w` when it is not a site index.
    ///
    /// ```
    /// use orphanfree::{Diagram, Distance, Domain, InputError, MetricField, Tensor};
    /// use std::cmp::Ordering;
    /// let d = Diagram::new(Distance::DuWang, Domain::unit(), vec![[0.25, 0.5], [0.75, 0.5]], MetricField::Uniform(Tensor::new(1.0, 0.0, 1.0)?))?;
    /// assert_eq!(d.compare([0.5, 0.9], 0, 1)?, Ordering::Equal);
    /// assert_eq!(d.compare([0.5, 0.5], 0, 2), Err(InputError::NoSuchSite { index: 2, count: 2 }));
    /// # Ok::<(), orphanfree::InputError>(())
    /// ```
    pub fn compare(&self, p: [f64; 2], v: usize, w: usize) -> Result<Ordering, InputError> {
        self.check_point(|| "query point".into(), p)?;
        self.site_index(v)?;
        self.site_index(w)?;
        let view = &self.views_at(p)[0];
        Ok(self.gap_in_view(view, p, v, w).flip().as_ordering())
    }
}

/// Checks that `p` is usable as a query point of a field over `domain`: finite, in the
/// domain and, for mesh fields, in the exact point-location range.
pub(crate) fn check_query_point(
    domain: &Domain,
    metric: &MetricField,
    item: impl Fn() -> String,
    p: [f64; 2],
) -> Result<(), InputError> {
    check_finite(&item, &p)?;
    if !domain.contains(p) {
        return Err(InputError::OutsideDomain { item: item(), point: p });
    }
    if metric.mesh().is_some() {
        check_mesh_range(&item, p)?;
    }
    Ok(())
}

/// Checks that a mesh field covers the domain, whose corners must lie in the exact
/// range of mesh point location (nothing to check for a mesh-free field).
pub(crate) fn check_covers(domain: &Domain, metric: &MetricField) -> Result<(), InputError> {
    let Some(mesh) = metric.mesh() else {
        return Ok(());
    };
    for (k, c) in [domain.min, domain.max].iter().enumerate() {
        check_mesh_range(|| format!("domain corner {k}"), *c)?;
    }
    if !mesh.covers_box(domain.min, domain.max) {
        return Err(InputError::BadMesh(crate::error::MeshError::DomainNotCovered));
    }
    Ok(())
}

/// Checks that no two sites coincide (`-0.0` and `0.0` are the same coordinate),
/// naming the lowest-index pair of equal sites.
pub(crate) fn check_distinct(sites: &[[f64; 2]]) -> Result<(), InputError> {
    let mut order: Vec<usize> = (0..sites.len()).collect();
    let key = |i: usize| ((sites[i][0] + 0.0).to_bits(), (sites[i][1] + 0.0).to_bits());
    order.sort_by_key(|&i| (key(i), i));
    for pair in order.windows(2) {
        if key(pair[0]) == key(pair[1]) {
            return Err(InputError::DuplicateSite {
                first: pair[0].min(pair[1]),
                second: pair[0].max(pair[1]),
            });
        }
    }
    Ok(())
}

fn ls_site_tensors(sites: &[[f64; 2]], metric: &MetricField) -> Result<Vec<TensorAt>, InputError> {
    if let MetricField::PerSite(ts) = metric {
        if ts.len() != sites.len() {
            return Err(InputError::TensorCount {
                attached_to: "sites",
                expected: sites.len(),
                found: ts.len(),
            });
        }
    }
    sites
        .iter()
        .enumerate()
        .map(|(i, &s)| metric.site_source(i, s).map(TensorAt::new))
        .collect()
}
