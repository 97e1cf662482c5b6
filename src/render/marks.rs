//! What is drawn on top of the regions, in pixel coordinates, shared by the PNG and SVG
//! encoders: metric ellipses (a construction for display only), the certificate's
//! evidence, and the legend's layout.

use super::font;
use super::Raster;
use crate::certify::{Certificate, Verdict};
use crate::{Diagram, MetricField};

/// How many vertices an ellipse's polygon has.
const ELLIPSE_VERTICES: usize = 64;

/// The site's metric tensor `[a, b, c]` in plain `f64`, for drawing only: the per-site
/// tensor, or the first tensor the field takes at the site ([`MetricField::approx_at`]:
/// the uniform tensor, the lowest-index piecewise-constant triangle containing the
/// site, or the piecewise-linear interpolation there).
pub(crate) fn site_tensor(diagram: &Diagram, v: usize) -> Option<[f64; 3]> {
    match diagram.metric() {
        MetricField::PerSite(ts) => Some(ts[v].entries()),
        field => field.approx_at(diagram.sites()[v]),
    }
}

/// The default ellipse scale: 0.35 times the spacing of `n` sites spread evenly in the metric,
/// `r = 0.35 sqrt(A_Q / n)` with the metric area `A_Q = area(domain) * mean_v sqrt(det Q_v)`
/// (the mean over the sites' tensors), so each ellipse covers about 0.38 of an
/// average cell. `None` when no site has a usable tensor.
pub(crate) fn default_radius(diagram: &Diagram, tensors: &[Option<[f64; 3]>]) -> Option<f64> {
    let roots: Vec<f64> = tensors
        .iter()
        .flatten()
        .map(|[a, b, c]| (a * c - b * b).max(0.0).sqrt())
        .collect();
    if roots.is_empty() {
        return None;
    }
    let (lo, hi) = (diagram.domain().min(), diagram.domain().max());
    let area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    let mean = roots.iter().sum::<f64>() / roots.len() as f64;
    let r = 0.35 * (area * mean / diagram.sites().len() as f64).sqrt();
    (r.is_finite() && r > 0.0).then_some(r)
}

/// The polygon (domain coordinates) of `{x : (x - v)^T Q (x - v) = r^2}`: with the
/// Cholesky factor `Q = L L^T`, the points `v + r L^{-T} (cos u, sin u)`. `None` when the
/// factorisation underflows or loses positivity in `f64`.
pub(crate) fn ellipse(centre: [f64; 2], q: [f64; 3], r: f64) -> Option<Vec<[f64; 2]>> {
    let [a, b, c] = q;
    let l11 = a.sqrt();
    let l21 = b / l11;
    let l22 = (c - l21 * l21).sqrt();
    if !(l11 > 0.0 && l22 > 0.0 && l11.is_finite() && l22.is_finite()) {
        return None;
    }
    let points = (0..ELLIPSE_VERTICES)
        .map(|k| {
            let u = std::f64::consts::TAU * k as f64 / ELLIPSE_VERTICES as f64;
            let y = r * u.sin() / l22;
            let x = (r * u.cos() - l21 * y) / l11;
            [centre[0] + x, centre[1] + y]
        })
        .collect();
    Some(points)
}

/// A witness as drawn: the segment from its site to its sample, and the violating point.
#[derive(Clone, Debug)]
pub(crate) struct WitnessMark {
    pub site: usize,
    pub competitor: usize,
    pub from: [f64; 2],
    pub sample: [f64; 2],
    pub violation: [f64; 2],
}

/// The certificate's evidence in domain coordinates, and the raster pieces it explains.
#[derive(Clone, Debug)]
pub(crate) struct Evidence {
    pub verdict: Verdict,
    pub witnesses: Vec<WitnessMark>,
    /// `(site, point)` of each orphan.
    pub orphans: Vec<(usize, [f64; 2])>,
    pub undecided: Vec<[[f64; 2]; 2]>,
    /// One flag per raster pixel: in a piece cut off from its site.
    pub pieces: Vec<bool>,
}

impl Evidence {
    /// Collects the evidence; every site index must already be checked.
    pub fn new(certificate: &Certificate, sites: &[[f64; 2]], raster: &Raster) -> Evidence {
        let witnesses = certificate
            .witnesses
            .iter()
            .map(|w| WitnessMark {
                site: w.site,
                competitor: w.competitor,
                from: sites[w.site],
                sample: w.point,
                violation: w.violating_point(sites[w.site]),
            })
            .collect();
        let mut pieces = vec![false; raster.width() * raster.height()];
        for o in &certificate.orphans {
            if let Some(piece) = raster.cut_off_piece(o.site, o.point, sites[o.site]) {
                for i in piece {
                    pieces[i] = true;
                }
            }
        }
        Evidence {
            verdict: certificate.verdict,
            witnesses,
            orphans: certificate.orphans.iter().map(|o| (o.site, o.point)).collect(),
            undecided: certificate.undecided.clone(),
            pieces,
        }
    }

    /// Whether pixel `i` of a piece is drawn red: on the piece's outline or on one of
    /// the hatching diagonals `col + row = 0 mod spacing`.
    pub fn piece_marked(&self, raster: &Raster, i: usize, spacing: usize) -> bool {
        if !self.pieces[i] {
            return false;
        }
        let (w, h) = (raster.width(), raster.height());
        let (c, r) = (i % w, i / w);
        let outline = c == 0
            || r == 0
            || c + 1 == w
            || r + 1 == h
            || !self.pieces[i - 1]
            || !self.pieces[i + 1]
            || !self.pieces[i - w]
            || !self.pieces[i + w];
        outline || (c + r) % spacing == 0
    }
}

/// What a legend entry shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Symbol {
    /// No symbol: a line of text (the verdict).
    Text,
    Regions,
    Boundary,
    Site,
    Ellipse,
    OrphanPiece,
    OrphanPoint,
    Witness,
    Violation,
    Undecided,
}

/// A legend entry placed in the legend panel (pixel coordinates relative to the panel's
/// top-left corner; `x, y` is the symbol box's top-left, the text follows it).
#[derive(Clone, Debug)]
pub(crate) struct Placed {
    pub symbol: Symbol,
    pub text: String,
    pub x: i64,
    pub y: i64,
}

/// The legend panel below the raster: entries flowed left to right, wrapping at the
/// raster's width (text that does not fit is clipped).
#[derive(Clone, Debug)]
pub(crate) struct Legend {
    pub scale: i64,
    pub height: usize,
    pub entries: Vec<Placed>,
}

impl Legend {
    /// The symbol box's side, in units of `scale`.
    pub const BOX: i64 = 9;
    /// Gap between symbol and text, and text height.
    const GAP: i64 = 3;
    const LINE: i64 = 12;
    const PAD: i64 = 4;

    /// Lays out the entries that apply.
    pub fn new(width: usize, scale: i64, ellipses: bool, evidence: Option<&Evidence>) -> Legend {
        let mut items: Vec<(Symbol, String)> = Vec::new();
        if let Some(e) = evidence {
            let s = |n: usize| if n == 1 { "" } else { "s" };
            let (w, o, u) = (e.witnesses.len(), e.orphans.len(), e.undecided.len());
            items.push((
                Symbol::Text,
                format!(
                    "certificate: {}, {o} orphan{}, {w} witness{}, {u} undecided cell{}",
                    e.verdict.as_str(),
                    s(o),
                    if w == 1 { "" } else { "es" },
                    s(u)
                ),
            ));
        }
        items.push((Symbol::Regions, "region of a site".into()));
        items.push((Symbol::Boundary, "boundary or exact tie".into()));
        items.push((Symbol::Site, "site".into()));
        if ellipses {
            items.push((Symbol::Ellipse, "metric ellipse".into()));
        }
        if let Some(e) = evidence {
            if !e.orphans.is_empty() {
                items.push((Symbol::OrphanPiece, "cut-off piece".into()));
                items.push((Symbol::OrphanPoint, "orphan point".into()));
            }
            if !e.witnesses.is_empty() {
                items.push((Symbol::Witness, "witness site to sample".into()));
                items.push((Symbol::Violation, "violating point".into()));
            }
            if !e.undecided.is_empty() {
                items.push((Symbol::Undecided, "undecided cell".into()));
            }
        }
        let (pad, line) = (Self::PAD * scale, Self::LINE * scale);
        let (mut x, mut y) = (pad, pad);
        let mut entries = Vec::new();
        for (symbol, text) in items {
            let w = Self::entry_width(symbol, &text, scale);
            let full_row = symbol == Symbol::Text;
            if x > pad && (full_row || x + w > width as i64) {
                x = pad;
                y += line;
            }
            entries.push(Placed { symbol, text, x, y });
            x += w + 3 * Self::GAP * scale;
            if full_row {
                x = width as i64;
            }
        }
        Legend {
            scale,
            height: (y + line + pad) as usize,
            entries,
        }
    }

    fn entry_width(symbol: Symbol, text: &str, scale: i64) -> i64 {
        let text = (text.chars().count() * font::ADVANCE) as i64 * scale;
        match symbol {
            Symbol::Text => text,
            _ => (Self::BOX + Self::GAP) * scale + text,
        }
    }

    /// Where the text of an entry starts (left, top), relative to the panel.
    pub fn text_origin(&self, e: &Placed) -> (i64, i64) {
        let s = self.scale;
        let top = e.y + (Self::BOX - font::HEIGHT as i64) / 2 * s;
        match e.symbol {
            Symbol::Text => (e.x, top),
            _ => (e.x + (Self::BOX + Self::GAP) * s, top),
        }
    }
}
