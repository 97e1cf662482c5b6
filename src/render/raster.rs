//! The raster of owner labels: every pixel centre labelled with its nearest sites by the
//! exact predicate [`Diagram::nearest_sites`]. Everything else in `render` only reads
//! these labels; no colour, line or component is ever decided from a float distance.

use super::RenderError;
use crate::{Diagram, Domain};
use rayon::prelude::*;

/// The labels of a `width x height` raster over the diagram's domain.
///
/// Pixel `(col, row)` covers the `col`-th column from the left and the `row`-th row from
/// the *top* (image order: row 0 touches `y = ymax`). Its label is the set of nearest
/// sites of its centre ([`Raster::pixel_centre`]), decided exactly: one site inside a
/// region, several on an exact tie. The labels are computed in parallel (rayon), one
/// exact nearest-site query per pixel. Methods taking `(col, row)` panic when the pixel
/// lies outside the raster, like slice indexing.
///
/// ```
/// use orphanfree::render::Raster;
/// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
/// let d = Diagram::new(
///     Distance::LabelleShewchuk,
///     Domain::unit(),
///     vec![[0.25, 0.5], [0.75, 0.5]],
///     MetricField::Uniform(Tensor::identity()),
/// )?;
/// // 5 columns: the middle column's centres lie on the bisector x = 0.5
/// let r = Raster::new(&d, 5, 3)?;
/// assert_eq!(r.pixel_centre(2, 0), [0.5, 5.0 / 6.0]);
/// assert_eq!(r.nearest(2, 0), &[0, 1]);
/// assert_eq!(r.nearest(0, 1), &[0]);
/// assert_eq!(r.owner(2, 1), 0); // the smallest index of a tie
/// assert_eq!(r.tie_count(), 3);
/// # Ok::<(), orphanfree::render::RenderError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Raster {
    domain: Domain,
    width: usize,
    height: usize,
    /// The smallest nearest site of each pixel, row-major from the top.
    owner: Vec<usize>,
    /// The pixels with several nearest sites, by increasing pixel index, with all of them.
    ties: Vec<(usize, Vec<usize>)>,
}

/// The largest raster side, in pixels (a 16384 x 16384 raster holds 2^28 labels).
pub const MAX_SIDE_PX: usize = 16384;

impl Raster {
    /// Labels every pixel centre of a `width x height` raster over `diagram`'s domain.
    ///
    /// Errors: [`RenderError::Size`] when a side is 0 or above [`MAX_SIDE_PX`];
    /// [`RenderError::Input`] if a pixel centre is rejected by
    /// [`Diagram::check_point`] (it lies in the domain by construction, so this happens
    /// only for a mesh field whose exact range it leaves). Cost: `width * height` exact
    /// nearest-site queries, about O(1) comparisons each for well-spread sites.
    pub fn new(diagram: &Diagram, width: usize, height: usize) -> Result<Raster, RenderError> {
        for side in [width, height] {
            if side == 0 || side > MAX_SIDE_PX {
                return Err(RenderError::Size { width, height });
            }
        }
        let mut raster = Raster {
            domain: *diagram.domain(),
            width,
            height,
            owner: Vec::new(),
            ties: Vec::new(),
        };
        type Row = (Vec<usize>, Vec<(usize, Vec<usize>)>);
        let rows: Vec<Row> = (0..height)
            .into_par_iter()
            .map(|row| {
                let mut owners = Vec::with_capacity(width);
                let mut ties = Vec::new();
                for col in 0..width {
                    let nearest = diagram.nearest_sites(raster.pixel_centre(col, row))?;
                    owners.push(nearest[0]);
                    if nearest.len() > 1 {
                        ties.push((row * width + col, nearest));
                    }
                }
                Ok((owners, ties))
            })
            .collect::<Result<_, crate::InputError>>()?;
        raster.owner.reserve(width * height);
        for (owners, ties) in rows {
            raster.owner.extend(owners);
            raster.ties.extend(ties);
        }
        Ok(raster)
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The domain the raster covers.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The centre of pixel `(col, row)`, the point where its label is decided:
    /// `x = xmin + (xmax - xmin) (2 col + 1) / (2 width)` and, counting rows from the top,
    /// `y = ymin + (ymax - ymin) (2 (height - 1 - row) + 1) / (2 height)`, each rounded
    /// in that order and clamped to the domain. On the unit square with an odd width the
    /// middle column's centres have `x = 0.5` exactly.
    pub fn pixel_centre(&self, col: usize, row: usize) -> [f64; 2] {
        let (lo, hi) = (self.domain.min(), self.domain.max());
        let at = |k: usize, i: usize, n: usize| {
            let v = lo[k] + ((hi[k] - lo[k]) * (2 * i + 1) as f64) / (2 * n) as f64;
            v.clamp(lo[k], hi[k])
        };
        [at(0, col, self.width), at(1, self.height - 1 - row, self.height)]
    }

    /// Continuous pixel coordinates of a domain point (pixel `(c, r)` covers
    /// `[c, c + 1] x [r, r + 1]`), for drawing only.
    pub fn to_pixel(&self, p: [f64; 2]) -> [f64; 2] {
        let (lo, hi) = (self.domain.min(), self.domain.max());
        [
            (p[0] - lo[0]) / (hi[0] - lo[0]) * self.width as f64,
            (hi[1] - p[1]) / (hi[1] - lo[1]) * self.height as f64,
        ]
    }

    /// The pixel whose square contains `p` (edges go to the right and downward pixel,
    /// the domain's far edges to the last one), `None` outside the domain. Drawing only.
    pub fn pixel_of(&self, p: [f64; 2]) -> Option<(usize, usize)> {
        if !self.domain.contains(p) {
            return None;
        }
        let [x, y] = self.to_pixel(p);
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        Some((clamp(x, self.width), clamp(y, self.height)))
    }

    /// The nearest sites of pixel `(col, row)`'s centre, in increasing index order.
    pub fn nearest(&self, col: usize, row: usize) -> &[usize] {
        self.nearest_at(self.index(col, row))
    }

    /// The smallest nearest site of pixel `(col, row)` (its only one unless tied).
    pub fn owner(&self, col: usize, row: usize) -> usize {
        self.owner[self.index(col, row)]
    }

    /// Whether pixel `(col, row)`'s centre is an exact tie between several sites.
    pub fn is_tied(&self, col: usize, row: usize) -> bool {
        self.nearest(col, row).len() > 1
    }

    /// How many pixels are exact ties.
    pub fn tie_count(&self) -> usize {
        self.ties.len()
    }

    /// Whether pixel `(col, row)` is drawn as boundary: its centre is tied, or its label
    /// differs from that of the pixel to its right or below it. Boundaries are therefore
    /// one pixel wide, on the upper-left side of each label change.
    pub fn is_boundary(&self, col: usize, row: usize) -> bool {
        let i = self.index(col, row);
        let here = self.nearest_at(i);
        here.len() > 1
            || (col + 1 < self.width && self.nearest_at(i + 1) != here)
            || (row + 1 < self.height && self.nearest_at(i + self.width) != here)
    }

    /// The pixels (as `row * width + col`) of the piece of `site`'s label that contains
    /// `point` but not `site_position`: the pixels labelled with `site` (alone or tied)
    /// 4-connected to the pixel of `point`. `None` when `point`'s pixel is not labelled
    /// with `site` (the piece is thinner than a pixel) or when the piece reaches the pixel
    /// of `site_position` (the raster is too coarse to show the separation). The labels
    /// are exact; the connectivity is the raster's, an illustration of an orphan that
    /// the certificate proves, not a proof.
    pub fn cut_off_piece(&self, site: usize, point: [f64; 2], site_position: [f64; 2]) -> Option<Vec<usize>> {
        let (c, r) = self.pixel_of(point)?;
        let start = self.index(c, r);
        let home = self.pixel_of(site_position).map(|(c, r)| self.index(c, r));
        if !self.nearest_at(start).contains(&site) {
            return None;
        }
        let mut seen = vec![false; self.width * self.height];
        let mut stack = vec![start];
        let mut piece = Vec::new();
        seen[start] = true;
        while let Some(i) = stack.pop() {
            if Some(i) == home {
                return None;
            }
            piece.push(i);
            let (c, r) = (i % self.width, i / self.width);
            let mut visit = |j: usize| {
                if !seen[j] && self.nearest_at(j).contains(&site) {
                    seen[j] = true;
                    stack.push(j);
                }
            };
            if c > 0 {
                visit(i - 1);
            }
            if c + 1 < self.width {
                visit(i + 1);
            }
            if r > 0 {
                visit(i - self.width);
            }
            if r + 1 < self.height {
                visit(i + self.width);
            }
        }
        piece.sort_unstable();
        Some(piece)
    }

    /// The pairs of distinct sites whose labels meet: in one tied pixel, or in two
    /// 4-neighbouring pixels. Sorted, each pair `(a, b)` with `a < b` once.
    pub fn adjacent_pairs(&self) -> Vec<(usize, usize)> {
        let mut pairs: Vec<(usize, usize)> = (0..self.height)
            .into_par_iter()
            .flat_map_iter(|row| {
                let mut out = Vec::new();
                for col in 0..self.width {
                    let i = self.index(col, row);
                    let here = self.nearest_at(i);
                    let mut link = |other: &[usize]| {
                        for &a in here {
                            for &b in other {
                                if a != b {
                                    out.push((a.min(b), a.max(b)));
                                }
                            }
                        }
                    };
                    link(here);
                    if col + 1 < self.width {
                        link(self.nearest_at(i + 1));
                    }
                    if row + 1 < self.height {
                        link(self.nearest_at(i + self.width));
                    }
                }
                out.sort_unstable();
                out.dedup();
                out
            })
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        pairs
    }

    fn index(&self, col: usize, row: usize) -> usize {
        assert!(
            col < self.width && row < self.height,
            "pixel ({col}, {row}) outside a {} x {} raster",
            self.width,
            self.height
        );
        row * self.width + col
    }

    pub(crate) fn nearest_at(&self, i: usize) -> &[usize] {
        match self.ties.binary_search_by_key(&i, |(j, _)| *j) {
            Ok(k) => &self.ties[k].1,
            Err(_) => std::slice::from_ref(&self.owner[i]),
        }
    }
}
