//! Writing a [`Picture`] as SVG: the regions as an embedded PNG `<image>` (pixel-exact
//! labels cannot be vectorised without deciding on float curves), the marks as vector
//! elements, the legend and the site numbers as `<text>`. The dual, the orphan links
//! and the site numbers are in `svg_overlay.rs`.

use super::evidence::WitnessMark;
use super::legend::{Legend, Symbol};
use super::palette::{self, Rgb};
use super::Picture;
use std::fmt::Write;

impl Picture {
    /// The picture as an SVG document in pixel units (the same size as the PNG).
    ///
    /// Structure: one `<image class="regions">` holding the regions as a base64 PNG
    /// (fills, boundaries and ties, the cut-off pieces in their site's fill with red
    /// hatching inside a band along the outline; drawn with
    /// `image-rendering: pixelated`), then groups of vector marks, each element with a
    /// `class` and the site indices it concerns as `data-*` attributes:
    /// `<path class="ellipse" data-site>` (the group `<g class="ellipses" data-scale>`
    /// holds the scale), the dual's `<path class="dual-warning" data-triangle>`,
    /// `<line class="dual-edge" data-sites="a b">`,
    /// `<line class="dual-warning-edge" data-sites>`, `<path class="dual-warning-vertex"
    /// data-site>`, `<rect class="dual-undecided">` (the undecided cells at least 2 pixels
    /// wide and high) and one `<path class="dual-undecided-pixels">` (the pixels of the
    /// smaller ones), `<rect class="undecided">`,
    /// `<line class="orphan-link" data-site>` (a cased line: casing, then the core in the
    /// site's fill, `class="orphan-link-core"`),
    /// `<line class="witness" data-site data-competitor>` with `<rect class="sample">`
    /// and `<path class="violation">`, one `<circle class="site" data-site>` per site in
    /// index order (the only circles apart from the legend's `class="legend-site"`),
    /// `<path class="orphan" data-site>`, `<text class="label" data-site>` per drawn
    /// site number, and a `<g class="legend">` below the raster.
    pub fn to_svg(&self) -> String {
        let (w, h) = self.size_px();
        let mut out = String::new();
        let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
        );
        let _ = writeln!(out, "<title>orphanfree: anisotropic Voronoi diagram</title>");
        let (rw, rh) = (self.raster.width(), self.raster.height());
        let _ = writeln!(
            out,
            r#"<image class="regions" x="0" y="0" width="{rw}" height="{rh}" preserveAspectRatio="none" style="image-rendering:pixelated" xlink:href="data:image/png;base64,{}"/>"#,
            base64(&self.regions_canvas().to_png())
        );
        self.svg_marks(&mut out);
        if let Some(legend) = self.legend_layout() {
            self.svg_legend(&mut out, &legend);
        }
        out.push_str("</svg>\n");
        out
    }

    /// The vector marks over the regions, in drawing order.
    fn svg_marks(&self, out: &mut String) {
        let evidence = self.evidence.as_ref();
        self.svg_ellipses(out);
        self.svg_dual(out);
        self.svg_undecided(out, evidence.map_or(&[][..], |e| &e.undecided));
        self.svg_orphan_links(out, evidence.map_or(&[][..], |e| &e.orphans));
        let witnesses = evidence.map_or(&[][..], |e| &e.witnesses);
        self.svg_witnesses(out, witnesses);
        self.svg_sites(out);
        self.svg_orphans(out, evidence.map_or(&[][..], |e| &e.orphans));
        self.svg_violations(out, witnesses);
        self.svg_labels(out);
    }

    pub(crate) fn px(&self, p: [f64; 2]) -> [f64; 2] {
        self.raster.to_pixel(p)
    }

    fn svg_ellipses(&self, out: &mut String) {
        if self.ellipses.is_empty() {
            return;
        }
        let _ = writeln!(
            out,
            r#"<g class="ellipses" data-scale="{:?}" fill="none" stroke="{}" stroke-width="{}">"#,
            self.ellipse_radius.unwrap_or(f64::NAN),
            hex(palette::ELLIPSE),
            self.unit()
        );
        for (v, e) in &self.ellipses {
            let d: Vec<String> = e.iter().map(|&p| point(self.px(p))).collect();
            let _ = writeln!(out, r#"<path class="ellipse" data-site="{v}" d="M{}Z"/>"#, d.join("L"));
        }
        out.push_str("</g>\n");
    }

    fn svg_undecided(&self, out: &mut String, undecided: &[[[f64; 2]; 2]]) {
        if undecided.is_empty() {
            return;
        }
        outline_group(out, "undecided", palette::UNDECIDED, &self.unit().to_string());
        for b in undecided {
            let ([x0, y0], [x1, y1]) = (self.px(b[0]), self.px(b[1]));
            let _ = writeln!(
                out,
                r#"<rect class="undecided" x="{}" y="{}" width="{}" height="{}"/>"#,
                num(x0.min(x1)),
                num(y0.min(y1)),
                num((x1 - x0).abs()),
                num((y1 - y0).abs())
            );
        }
        out.push_str("</g>\n");
    }

    /// Each witness's segment from its site to its sample, with a square at the sample.
    fn svg_witnesses(&self, out: &mut String, witnesses: &[WitnessMark]) {
        if witnesses.is_empty() {
            return;
        }
        let u = self.unit();
        let _ = writeln!(out, r#"<g class="witnesses" stroke-width="{}">"#, num(1.2 * u));
        for w in witnesses {
            let ([x0, y0], [x1, y1]) = (self.px(w.from), self.px(w.sample));
            let _ = writeln!(
                out,
                r#"<line class="witness" data-site="{}" data-competitor="{}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}"/>"#,
                w.site,
                w.competitor,
                num(x0),
                num(y0),
                num(x1),
                num(y1),
                hex(palette::WITNESS)
            );
            let s = 2.5 * u;
            let _ = writeln!(
                out,
                r#"<rect class="sample" x="{}" y="{}" width="{}" height="{}" fill="{}"/>"#,
                num(x1 - s),
                num(y1 - s),
                num(2.0 * s),
                num(2.0 * s),
                hex(palette::WITNESS)
            );
        }
        out.push_str("</g>\n");
    }

    fn svg_sites(&self, out: &mut String) {
        let _ = writeln!(out, r#"<g class="sites" fill="{}">"#, hex(palette::SITE));
        for (v, &s) in self.sites.iter().enumerate() {
            let [x, y] = self.px(s);
            let _ = writeln!(
                out,
                r#"<circle class="site" data-site="{v}" cx="{}" cy="{}" r="{}"/>"#,
                num(x),
                num(y),
                num(1.6 * self.unit())
            );
        }
        out.push_str("</g>\n");
    }

    fn svg_orphans(&self, out: &mut String, orphans: &[(usize, [f64; 2])]) {
        if orphans.is_empty() {
            return;
        }
        let u = self.unit();
        outline_group(out, "orphans", palette::ORPHAN, &num(1.5 * u));
        for &(v, p) in orphans {
            let _ = writeln!(
                out,
                r#"<path class="orphan" data-site="{v}" d="{}"/>"#,
                ring(self.px(p), 6.0 * u)
            );
            let _ = writeln!(
                out,
                r#"<path class="orphan-point" d="{}" fill="{}"/>"#,
                ring(self.px(p), 1.0 * u),
                hex(palette::ORPHAN)
            );
        }
        out.push_str("</g>\n");
    }

    /// A diamond at each witness's violating point.
    fn svg_violations(&self, out: &mut String, witnesses: &[WitnessMark]) {
        if witnesses.is_empty() {
            return;
        }
        let _ = writeln!(out, r#"<g class="violations" fill="{}">"#, hex(palette::VIOLATION));
        for w in witnesses {
            let _ = writeln!(
                out,
                r#"<path class="violation" data-site="{}" data-competitor="{}" d="{}"/>"#,
                w.site,
                w.competitor,
                diamond(self.px(w.violation), 4.0 * self.unit())
            );
        }
        out.push_str("</g>\n");
    }

    fn svg_legend(&self, out: &mut String, legend: &Legend) {
        let (w, _) = self.size_px();
        let s = legend.scale as f64;
        let b = (Legend::BOX * legend.scale) as f64;
        let _ = writeln!(
            out,
            r#"<g class="legend" transform="translate(0,{})" font-family="monospace" font-size="{}">"#,
            self.raster.height(),
            num(10.0 * s)
        );
        let _ = writeln!(
            out,
            r#"<rect x="0" y="0" width="{w}" height="{}" fill="{}"/>"#,
            legend.height,
            hex(palette::LEGEND_BACKGROUND)
        );
        for e in &legend.entries {
            let symbol = legend_symbol(e.symbol, [e.x as f64, e.y as f64], b, s);
            let (tx, ty) = legend.text_origin(e);
            let _ = writeln!(
                out,
                r#"{symbol}<text x="{tx}" y="{}" fill="{}">{}</text>"#,
                ty as f64 + 7.0 * s,
                hex(palette::LEGEND_TEXT),
                escape(&e.text)
            );
        }
        out.push_str("</g>\n");
    }
}

/// Opens a group of unfilled marks of `class`, stroked in `colour` at `width`.
pub(crate) fn outline_group(out: &mut String, class: &str, colour: Rgb, width: &str) {
    let _ = writeln!(
        out,
        r#"<g class="{class}" fill="none" stroke="{}" stroke-width="{width}">"#,
        hex(colour)
    );
}

/// A legend entry's symbol in the box of side `b` at `[x, y]`, for line width `s`.
fn legend_symbol(symbol: Symbol, [x, y]: [f64; 2], b: f64, s: f64) -> String {
    let c = [x + b / 2.0, y + b / 2.0];
    match symbol {
        Symbol::Text => String::new(),
        Symbol::Regions => regions_symbol([x, y], b),
        Symbol::Boundary => format!(
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{s}"/>"#,
            num(c[0]),
            num(y),
            num(c[0]),
            num(y + b),
            hex(palette::BOUNDARY)
        ),
        Symbol::Label => label_symbol([x, y], b, s),
        Symbol::OrphanLink => orphan_link_symbol([x, c[1]], b, s),
        Symbol::DualEdge => format!(
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{s}"/>"#,
            num(x),
            num(y + b),
            num(x + b),
            num(y),
            hex(palette::DUAL)
        ),
        Symbol::DualEvidence => dual_evidence_symbol([x, y], b, s),
        Symbol::DualUndecided => cell_symbol([x, y], b, s, palette::DUAL_UNDECIDED),
        Symbol::Site => format!(
            r#"<circle class="legend-site" cx="{}" cy="{}" r="{}" fill="{}"/>"#,
            num(c[0]),
            num(c[1]),
            num(1.6 * s),
            hex(palette::SITE)
        ),
        Symbol::Ellipse => format!(
            r#"<ellipse cx="{}" cy="{}" rx="{}" ry="{}" fill="none" stroke="{}" stroke-width="{s}"/>"#,
            num(c[0]),
            num(c[1]),
            num(0.45 * b),
            num(0.25 * b),
            hex(palette::ELLIPSE)
        ),
        Symbol::OrphanPiece => orphan_piece_symbol([x, y], b, s),
        Symbol::OrphanPoint => orphan_point_symbol(c, b, s),
        Symbol::Witness => witness_symbol([x, c[1]], b, s),
        Symbol::Violation => format!(
            r#"<path d="{}" fill="{}"/>"#,
            diamond(c, 0.45 * b),
            hex(palette::VIOLATION)
        ),
        Symbol::Undecided => cell_symbol([x, y], b, s, palette::UNDECIDED),
    }
}

/// A site number on two region fills in the box of side `b` at `[x, y]`, for line
/// width `s`.
fn label_symbol([x, y]: [f64; 2], b: f64, s: f64) -> String {
    format!(
        r#"{}<text x="{}" y="{}" font-size="{}" font-weight="bold" fill="{}" stroke="{}" stroke-width="{}" paint-order="stroke">7</text>"#,
        regions_symbol([x, y], b),
        num(x + s),
        num(y + 7.0 * s),
        num(10.0 * s),
        hex(palette::LABEL),
        hex(palette::LABEL_HALO),
        num(2.0 * s)
    )
}

/// A cased orphan link across the box of side `b` from `[x, cy]` (its left end, at the
/// box's mid-height), for line width `s`.
fn orphan_link_symbol([x, cy]: [f64; 2], b: f64, s: f64) -> String {
    format!(
        r#"<line x1="{x0}" y1="{cy}" x2="{x1}" y2="{cy}" stroke="{}" stroke-width="{}"/><line x1="{x0}" y1="{cy}" x2="{x1}" y2="{cy}" stroke="{}" stroke-width="{}"/>"#,
        hex(palette::BOUNDARY),
        num(4.0 * s),
        hex(palette::fill(0)),
        num(2.0 * s),
        x0 = num(x),
        x1 = num(x + b),
        cy = num(cy)
    )
}

/// A translucent dual warning triangle filling the box of side `b` at `[x, y]`, for
/// line width `s`.
fn dual_evidence_symbol([x, y]: [f64; 2], b: f64, s: f64) -> String {
    format!(
        r#"<path d="M{}L{}L{}Z" fill="{w}" fill-opacity="0.35" stroke="{w}" stroke-width="{s}"/>"#,
        point([x, y + b]),
        point([x + b, y + b]),
        point([x + b / 2.0, y]),
        w = hex(palette::DUAL_WARNING)
    )
}

/// An orphan point (a ring around a dot) centred at `c` in a box of side `b`, for line
/// width `s`.
fn orphan_point_symbol(c: [f64; 2], b: f64, s: f64) -> String {
    format!(
        r#"<path d="{}" fill="none" stroke="{o}" stroke-width="{}"/><path d="{}" fill="{o}"/>"#,
        ring(c, 0.4 * b),
        num(1.5 * s),
        ring(c, 1.5 * s),
        o = hex(palette::ORPHAN)
    )
}

/// An undecided cell: the outline of the box of side `b` at `[x, y]` (inset by half a
/// pixel), stroked in `colour` at line width `s`.
fn cell_symbol([x, y]: [f64; 2], b: f64, s: f64, colour: Rgb) -> String {
    format!(
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{}" stroke-width="{s}"/>"#,
        num(x + 0.5),
        num(y + 0.5),
        num(b - 1.0),
        num(b - 1.0),
        hex(colour)
    )
}

/// Two region fills side by side in the box of side `b` at `[x, y]`.
fn regions_symbol([x, y]: [f64; 2], b: f64) -> String {
    format!(
        r#"<rect x="{}" y="{}" width="{}" height="{b}" fill="{}"/><rect x="{}" y="{}" width="{}" height="{b}" fill="{}"/>"#,
        num(x),
        num(y),
        num(b / 2.0),
        hex(palette::fill(0)),
        num(x + b / 2.0),
        num(y),
        num(b / 2.0),
        hex(palette::fill(1))
    )
}

/// A region fill with a red hatching line inside, outlined, in the box of side `b` at
/// `[x, y]`, for line width `s`.
fn orphan_piece_symbol([x, y]: [f64; 2], b: f64, s: f64) -> String {
    format!(
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{}" stroke="{}" stroke-width="{s}"/><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{o}" stroke-width="{s}"/>"#,
        num(x + 0.5),
        num(y + 0.5),
        num(b - 1.0),
        num(b - 1.0),
        hex(palette::fill(0)),
        hex(palette::BOUNDARY),
        num(x + 2.0 * s),
        num(y + b - 2.0 * s),
        num(x + b - 2.0 * s),
        num(y + 2.0 * s),
        o = hex(palette::ORPHAN)
    )
}

/// A witness segment across the box of side `b` from `[x, cy]` (its left end, at the
/// box's mid-height), ending in a sample square, for line width `s`.
fn witness_symbol([x, cy]: [f64; 2], b: f64, s: f64) -> String {
    format!(
        r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{c}" stroke-width="{}"/><rect x="{}" y="{}" width="{}" height="{}" fill="{c}"/>"#,
        num(x),
        num(cy),
        num(x + b),
        num(cy),
        num(1.2 * s),
        num(x + b - 4.0 * s),
        num(cy - 2.0 * s),
        num(4.0 * s),
        num(4.0 * s),
        c = hex(palette::WITNESS)
    )
}

/// A coordinate with two decimals, trailing zeros dropped.
pub(crate) fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

pub(crate) fn point(p: [f64; 2]) -> String {
    format!("{},{}", num(p[0]), num(p[1]))
}

/// A circle as a path of two arcs (so that circles in the document are only sites).
pub(crate) fn ring(c: [f64; 2], r: f64) -> String {
    format!(
        "M{},{}a{r2},{r2} 0 1,0 {d},0a{r2},{r2} 0 1,0 -{d},0Z",
        num(c[0] - r),
        num(c[1]),
        r2 = num(r),
        d = num(2.0 * r)
    )
}

fn diamond(c: [f64; 2], r: f64) -> String {
    format!(
        "M{}L{}L{}L{}Z",
        point([c[0], c[1] - r]),
        point([c[0] + r, c[1]]),
        point([c[0], c[1] + r]),
        point([c[0] - r, c[1]])
    )
}

pub(crate) fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// XML text escaping.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Standard base64 (RFC 4648, with padding).
pub(crate) fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_rfc4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected);
        }
    }

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(1.234), "1.23");
    }
}
