//! Pictures of a diagram: each region in its own colour, decided exactly per pixel,
//! with sites, optional site numbers and metric ellipses, a certificate's evidence and
//! the dual triangulation on top; as PNG or SVG.
//!
//! # What is drawn
//!
//! - **Regions.** The raster ([`Raster`]) labels each pixel centre with its nearest
//!   sites through the exact predicate [`Diagram::nearest_sites`]. A pixel takes its
//!   site's fill ([`Palette`]: sites whose labels meet get different fills). A pixel
//!   whose centre is an exact tie, or whose label differs from the pixel to its right or
//!   below it, is drawn in [`palette::BOUNDARY`]: a one-pixel dark line.
//! - **Sites** as dots ([`palette::SITE`]), and with [`RenderOptions::labels`] their
//!   numbers, dark on a white halo, placed by the rule of [`RenderOptions::labels`].
//! - **Metric ellipses** (optional): at each site `v` the curve
//!   `{x : (x - v)^T Q_v (x - v) = r^2}`, `Q_v` the metric at the site: the unit metric
//!   ball scaled by `r`, one `r` for every site, stated in the legend (default: see
//!   [`RenderOptions::ellipse_radius`]). Ellipses are float constructions, for display.
//! - **Evidence** of a [`Certificate`] ([`Picture::with_certificate`]): undecided cells
//!   outlined in [`palette::UNDECIDED`]; witness segments from site to sample in
//!   [`palette::WITNESS`] with a square at the sample and a diamond at the violating
//!   point `site + t (sample - site)` in [`palette::VIOLATION`]; orphan points as a red
//!   ring with a red dot ([`palette::ORPHAN`]), each linked to its site by a line in the
//!   site's fill cased in [`palette::BOUNDARY`]; and the raster piece of the orphan's
//!   site connected to the orphan point but not to the site (when the raster resolves
//!   it: [`Raster::cut_off_piece`]) drawn in the site's fill, with a band of that fill
//!   along its outline and red hatching further in, so the piece reads as its site's.
//! - **The dual** ([`Picture::with_dual`]): its edges as thin segments between the
//!   sites ([`palette::DUAL`]), the triangles, edges and vertices its embedding evidence
//!   names in [`palette::DUAL_WARNING`], its undecided cells outlined in
//!   [`palette::DUAL_UNDECIDED`], its verdict in the legend.
//! - **A legend** (optional, on by default) in a white panel below the raster, in both
//!   formats: the PNG writes its text with the 8 x 8 bitmap font of `font8x8`, the SVG as
//!   `<text>`. The first lines state the certificate's and the dual's verdicts and counts.
//!
//! The raster occupies the image's top `raster().height()` rows, so pixel `(col, row)`
//! of the image is pixel `(col, row)` of the raster; the legend panel follows.
//!
//! # Cost
//!
//! [`Picture::new`] does one exact nearest-site query per pixel, in parallel; the
//! drawing and encoding are linear in the pixels and marks.
//!
//! ```
//! use orphanfree::render::{palette, Picture, RenderOptions};
//! use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
//! let d = Diagram::new(
//!     Distance::LabelleShewchuk,
//!     Domain::unit(),
//!     vec![[0.25, 0.5], [0.75, 0.5]],
//!     MetricField::Uniform(Tensor::identity()),
//! )?;
//! let picture = Picture::new(&d, &RenderOptions::default().size_px(101).ellipses(true))?;
//! let png: Vec<u8> = picture.to_png();
//! assert_eq!(&png[1..4], b"PNG");
//! let svg: String = picture.to_svg();
//! assert_eq!(svg.matches("<circle class=\"site\"").count(), 2);
//! // the middle column's centres lie on the bisector x = 0.5: exact ties
//! assert!(picture.raster().is_tied(50, 10));
//! assert_ne!(picture.site_colour(0), picture.site_colour(1));
//! assert_ne!(picture.site_colour(0), palette::BOUNDARY);
//! # Ok::<(), orphanfree::render::RenderError>(())
//! ```

mod bitmap;
mod canvas;
mod dual;
mod evidence;
mod font;
mod labels;
mod legend;
mod marks;
pub mod palette;
mod raster;
mod svg;
mod svg_overlay;

pub use palette::{Palette, Rgb};
pub use raster::{Raster, MAX_SIDE_PX};
#[cfg(feature = "io")]
pub(crate) use svg::base64;

use crate::certify::Certificate;
use crate::{Diagram, InputError};
use dual::DualMarks;
use evidence::Evidence;
use labels::Label;
use legend::{Content, Legend};
use std::fmt;

/// Options of a [`Picture`].
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    size_px: usize,
    ellipses: bool,
    ellipse_radius: Option<f64>,
    labels: bool,
    legend: bool,
}

impl Default for RenderOptions {
    /// 800 pixels on the longer side, no ellipses, the default ellipse scale, no site
    /// numbers, a legend.
    fn default() -> Self {
        RenderOptions {
            size_px: 800,
            ellipses: false,
            ellipse_radius: None,
            labels: false,
            legend: true,
        }
    }
}

impl RenderOptions {
    /// The raster's longer side in pixels; the shorter side follows the domain's aspect
    /// ratio, rounded, at least 1. Both must be at most [`MAX_SIDE_PX`].
    pub fn size_px(mut self, size_px: usize) -> Self {
        self.size_px = size_px;
        self
    }

    /// Whether to draw the metric ellipse at each site.
    pub fn ellipses(mut self, ellipses: bool) -> Self {
        self.ellipses = ellipses;
        self
    }

    /// The scale `r` of the ellipses `(x - v)^T Q_v (x - v) = r^2` (the unit metric ball
    /// times `r`), in metric length units; the legend states it. Default: the smaller
    /// of `0.35 sqrt(A_Q / n)` for `n` sites, with the metric area
    /// `A_Q = area(domain) * mean_v sqrt(det Q_v)` (about a third of the spacing of sites
    /// spread evenly in the metric, so neighbouring ellipses rarely overlap), and the
    /// largest scale at which every ellipse's bounding box spans at most a quarter of
    /// the domain's width and of its height.
    pub fn ellipse_radius(mut self, r: f64) -> Self {
        self.ellipse_radius = Some(r);
        self
    }

    /// Whether to write each site's number (its index, as every text output names it)
    /// beside its dot, dark on a white halo (default off). Sites are taken in index
    /// order; a number goes to the first of four places beside the dot (upper right,
    /// lower right, upper left, lower left) where it stays inside the raster and covers
    /// no other site's dot and no number placed before. The font starts at the marks'
    /// scale (1 below 750 pixels, one more per 500) and is tried smaller down to 8 pixels
    /// high where no place is free; a number that fits nowhere is left out, and the
    /// legend says how many were drawn.
    pub fn labels(mut self, labels: bool) -> Self {
        self.labels = labels;
        self
    }

    /// Whether to add the legend panel below the raster (default on).
    pub fn legend(mut self, legend: bool) -> Self {
        self.legend = legend;
        self
    }

    /// Width and height of the raster for a domain of the given extent.
    fn raster_size(&self, extent: [f64; 2]) -> Result<(usize, usize), RenderError> {
        let n = self.size_px;
        let bad = RenderError::Size { width: n, height: n };
        if n == 0 || n > MAX_SIDE_PX {
            return Err(bad);
        }
        let short = |long: f64, short: f64| ((n as f64 * short / long).round() as usize).clamp(1, n);
        Ok(if extent[0] >= extent[1] {
            (n, short(extent[0], extent[1]))
        } else {
            (short(extent[1], extent[0]), n)
        })
    }
}

/// Why a picture could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum RenderError {
    /// A raster side is 0 or above [`MAX_SIDE_PX`].
    Size {
        /// Requested width.
        width: usize,
        /// Requested height.
        height: usize,
    },
    /// A pixel centre was rejected by the diagram (see [`Raster::new`]).
    Input(InputError),
    /// The certificate does not belong to the diagram: it names a site that does not
    /// exist.
    Certificate {
        /// Which item, and the index.
        reason: String,
    },
    /// The ellipse scale is not a positive finite number.
    EllipseRadius {
        /// The value given.
        radius: f64,
    },
    /// The dual does not belong to the diagram: it names a site the diagram lacks, or
    /// its evidence a triangle the dual lacks.
    Dual {
        /// Which item, and the index.
        reason: String,
    },
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Size { width, height } => write!(
                f,
                "picture size {width} x {height}: each side must be between 1 and {MAX_SIDE_PX} pixels"
            ),
            RenderError::Input(e) => write!(f, "{e}"),
            RenderError::Certificate { reason } => write!(f, "certificate: {reason}; was it made for this diagram?"),
            RenderError::EllipseRadius { radius } => {
                write!(f, "ellipse scale {radius:?}: must be positive and finite")
            }
            RenderError::Dual { reason } => write!(f, "dual: {reason}; was it made for this diagram?"),
        }
    }
}

impl std::error::Error for RenderError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RenderError::Input(e) => Some(e),
            _ => None,
        }
    }
}

impl From<InputError> for RenderError {
    fn from(e: InputError) -> Self {
        RenderError::Input(e)
    }
}

/// A rendered diagram, ready to encode as PNG ([`Picture::to_png`]) or SVG
/// ([`Picture::to_svg`]). See the [module docs](self) for what is drawn.
#[derive(Clone, Debug)]
pub struct Picture {
    raster: Raster,
    palette: Palette,
    sites: Vec<[f64; 2]>,
    /// `(site, polygon)` of each ellipse, in domain coordinates (empty unless requested).
    ellipses: Vec<(usize, Vec<[f64; 2]>)>,
    /// The ellipses' scale, when they are drawn.
    ellipse_radius: Option<f64>,
    /// The site numbers placed (empty unless requested).
    labels: Vec<Label>,
    show_labels: bool,
    legend: bool,
    evidence: Option<Evidence>,
    dual: Option<DualMarks>,
}

impl Picture {
    /// Labels the raster (the expensive step: one exact query per pixel, in parallel)
    /// and colours it.
    ///
    /// Errors: [`RenderError::Size`] for a size of 0 or above [`MAX_SIDE_PX`],
    /// [`RenderError::EllipseRadius`] for a non-positive or non-finite scale, and what
    /// [`Raster::new`] returns.
    pub fn new(diagram: &Diagram, options: &RenderOptions) -> Result<Picture, RenderError> {
        if let Some(r) = options.ellipse_radius {
            if !(r.is_finite() && r > 0.0) {
                return Err(RenderError::EllipseRadius { radius: r });
            }
        }
        let (lo, hi) = (diagram.domain().min(), diagram.domain().max());
        let (width, height) = options.raster_size([hi[0] - lo[0], hi[1] - lo[1]])?;
        let raster = Raster::new(diagram, width, height)?;
        let palette = Palette::new(&raster, diagram.sites().len());
        let sites = diagram.sites().to_vec();
        let (mut ellipses, mut ellipse_radius) = (Vec::new(), None);
        if options.ellipses {
            let tensors: Vec<Option<[f64; 3]>> = (0..sites.len()).map(|v| marks::site_tensor(diagram, v)).collect();
            ellipse_radius = options
                .ellipse_radius
                .or_else(|| marks::default_radius(diagram, &tensors));
            if let Some(r) = ellipse_radius {
                ellipses = (0..sites.len())
                    .filter_map(|v| Some((v, marks::ellipse(sites[v], tensors[v]?, r)?)))
                    .collect();
            }
        }
        let mut picture = Picture {
            raster,
            palette,
            sites,
            ellipses,
            ellipse_radius,
            labels: Vec::new(),
            show_labels: options.labels,
            legend: options.legend,
            evidence: None,
            dual: None,
        };
        if options.labels {
            let dots: Vec<[f64; 2]> = picture.sites.iter().map(|&s| picture.raster.to_pixel(s)).collect();
            let (w, h) = (picture.raster.width(), picture.raster.height());
            picture.labels = labels::place(&dots, picture.dot_radius(), w, h, picture.unit() as i64);
        }
        Ok(picture)
    }

    /// Adds a certificate's evidence (replacing any added before).
    ///
    /// Errors: [`RenderError::Certificate`] when a witness or orphan names a site index
    /// the diagram lacks. Points outside the domain are drawn as far as they are visible;
    /// the cut-off pieces are searched only for orphan points inside it.
    ///
    /// ```
    /// use orphanfree::certify::{certify, CertifyOptions, Verdict};
    /// use orphanfree::render::{palette, Picture, RenderOptions};
    /// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
    /// // the crossing-anisotropy pair diag(1, 50) / diag(50, 1): site 0's region has an orphan
    /// let d = Diagram::new(
    ///     Distance::LabelleShewchuk,
    ///     Domain::unit(),
    ///     vec![[0.45, 0.5], [0.55, 0.5]],
    ///     MetricField::PerSite(vec![Tensor::new(1.0, 0.0, 50.0)?, Tensor::new(50.0, 0.0, 1.0)?]),
    /// )?;
    /// let c = certify(&d, &CertifyOptions::default().max_depth(8));
    /// assert_eq!(c.verdict, Verdict::Orphans);
    /// let picture = Picture::new(&d, &RenderOptions::default().size_px(200))?.with_certificate(&c)?;
    /// let svg = picture.to_svg();
    /// assert_eq!(svg.matches("<path class=\"orphan\"").count(), c.orphans.len());
    /// assert_eq!(svg.matches("<line class=\"witness\"").count(), c.witnesses.len());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_certificate(mut self, certificate: &Certificate) -> Result<Picture, RenderError> {
        let n = self.sites.len();
        let check = |what: &str, k: usize, v: usize| {
            if v < n {
                Ok(())
            } else {
                Err(RenderError::Certificate {
                    reason: format!("{what} {k} names site {v}, but the diagram has {n} sites"),
                })
            }
        };
        for (k, w) in certificate.witnesses.iter().enumerate() {
            check("witness", k, w.site)?;
            check("witness", k, w.competitor)?;
        }
        for (k, o) in certificate.orphans.iter().enumerate() {
            check("orphan", k, o.site)?;
        }
        self.evidence = Some(Evidence::new(certificate, &self.sites, &self.raster));
        Ok(self)
    }

    /// The labelled raster.
    pub fn raster(&self) -> &Raster {
        &self.raster
    }

    /// The sites' fills.
    pub fn palette(&self) -> &Palette {
        &self.palette
    }

    /// The fill of site `v`'s region (see [`Palette::colour`]).
    pub fn site_colour(&self, v: usize) -> Rgb {
        self.palette.colour(v)
    }

    /// The image's width and height in pixels: the raster's, plus the legend panel's
    /// height when there is a legend.
    pub fn size_px(&self) -> (usize, usize) {
        let legend = self.legend_layout().map_or(0, |l| l.height);
        (self.raster.width(), self.raster.height() + legend)
    }

    /// The scale `r` of the ellipses drawn (the unit metric ball times `r`), `None`
    /// when none are drawn.
    pub fn ellipse_radius(&self) -> Option<f64> {
        self.ellipse_radius
    }

    /// The sites whose numbers are drawn, in index order (empty without
    /// [`RenderOptions::labels`]).
    pub fn labelled_sites(&self) -> Vec<usize> {
        self.labels.iter().map(|l| l.site).collect()
    }

    /// The size of the site dots and marks: 1 up to 749 pixels, then one more per 500.
    fn unit(&self) -> f64 {
        (self.raster.width().max(self.raster.height()) as f64 / 500.0)
            .round()
            .max(1.0)
    }

    /// The radius of a site's dot, in pixels.
    fn dot_radius(&self) -> f64 {
        1.6 * self.unit()
    }

    fn legend_layout(&self) -> Option<Legend> {
        self.legend.then(|| {
            let content = Content {
                ellipse_radius: self.ellipse_radius,
                labels: self.show_labels.then_some((self.labels.len(), self.sites.len())),
                evidence: self.evidence.as_ref(),
                dual: self.dual.as_ref(),
            };
            Legend::new(self.raster.width(), self.unit() as i64, &content)
        })
    }
}
