//! The SVG of the dual, of the links from orphan points to their sites, and of the site
//! numbers (see [`Picture::to_svg`] for the elements).

use super::dual::DualMarks;
use super::palette;
use super::svg::{hex, num, outline_group, point, ring};
use super::Picture;
use std::fmt::Write;

impl Picture {
    /// The dual: named triangles (translucent fill, outlined), edges, named edges and
    /// vertices, undecided cells.
    pub(crate) fn svg_dual(&self, out: &mut String) {
        let Some(dual) = &self.dual else {
            return;
        };
        let u = self.unit();
        let px = |v: usize| self.px(self.sites[v]);
        let warning = hex(palette::DUAL_WARNING);
        let _ = writeln!(out, r#"<g class="dual">"#);
        for &(k, t) in &dual.bad_triangles {
            let [a, b, c] = t.map(|v| point(px(v)));
            let _ = writeln!(
                out,
                r#"<path class="dual-warning" data-triangle="{k}" data-sites="{} {} {}" d="M{a}L{b}L{c}Z" fill="{warning}" fill-opacity="0.35" stroke="{warning}" stroke-width="{}"/>"#,
                t[0],
                t[1],
                t[2],
                num(2.0 * u)
            );
        }
        let edge = |out: &mut String, class: &str, [a, b]: [usize; 2], colour: &str, width: f64| {
            let ([x1, y1], [x2, y2]) = (px(a), px(b));
            let _ = writeln!(
                out,
                r#"<line class="{class}" data-sites="{a} {b}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="{}"/>"#,
                num(x1),
                num(y1),
                num(x2),
                num(y2),
                num(width)
            );
        };
        for &e in &dual.edges {
            edge(out, "dual-edge", e, &hex(palette::DUAL), u);
        }
        for &e in &dual.bad_edges {
            edge(out, "dual-warning-edge", e, &warning, 3.0 * u);
        }
        for &v in &dual.bad_vertices {
            let _ = writeln!(
                out,
                r#"<path class="dual-warning-vertex" data-site="{v}" d="{}" fill="none" stroke="{warning}" stroke-width="{}"/>"#,
                ring(px(v), 5.0 * u),
                num(2.0 * u)
            );
        }
        out.push_str("</g>\n");
        self.svg_dual_undecided(out, dual, u);
    }

    /// The dual's undecided cells, outlined at line width `u`: a rectangle per cell at
    /// least 2 pixels wide and high, then one path of the pixels of the smaller ones.
    fn svg_dual_undecided(&self, out: &mut String, dual: &DualMarks, u: f64) {
        if dual.undecided.is_empty() {
            return;
        }
        let (boxes, pixels) = dual.undecided_marks(&self.raster);
        outline_group(out, "dual-undecided", palette::DUAL_UNDECIDED, &num(u));
        for [p, q] in boxes {
            let _ = writeln!(
                out,
                r#"<rect class="dual-undecided" x="{}" y="{}" width="{}" height="{}"/>"#,
                num(p[0].min(q[0])),
                num(p[1].min(q[1])),
                num((q[0] - p[0]).abs()),
                num((q[1] - p[1]).abs())
            );
        }
        out.push_str("</g>\n");
        if !pixels.is_empty() {
            let d: String = pixels.iter().map(|(c, r)| format!("M{c},{r}h1v1h-1z")).collect();
            let _ = writeln!(
                out,
                r#"<path class="dual-undecided-pixels" d="{d}" fill="{}"/>"#,
                hex(palette::DUAL_UNDECIDED)
            );
        }
    }

    /// A cased line from each orphan point to its site: the casing, then the core in
    /// the site's fill.
    pub(crate) fn svg_orphan_links(&self, out: &mut String, orphans: &[(usize, [f64; 2])]) {
        if orphans.is_empty() {
            return;
        }
        let u = self.unit();
        let _ = writeln!(out, r#"<g class="orphan-links">"#);
        for &(v, p) in orphans {
            let ([x1, y1], [x2, y2]) = (self.px(p), self.px(self.sites[v]));
            for (class, colour, width) in [
                ("orphan-link", palette::BOUNDARY, 4.0 * u),
                ("orphan-link-core", self.palette.colour(v), 2.0 * u),
            ] {
                let _ = writeln!(
                    out,
                    r#"<line class="{class}" data-site="{v}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{}"/>"#,
                    num(x1),
                    num(y1),
                    num(x2),
                    num(y2),
                    hex(colour),
                    num(width)
                );
            }
        }
        out.push_str("</g>\n");
    }

    /// The site numbers, dark on a white halo (the stroke, painted first), in the boxes
    /// the PNG uses.
    pub(crate) fn svg_labels(&self, out: &mut String) {
        if self.labels.is_empty() {
            return;
        }
        let _ = writeln!(
            out,
            r#"<g class="labels" font-family="monospace" font-weight="bold" fill="{}" stroke="{}" paint-order="stroke" stroke-linejoin="round">"#,
            hex(palette::LABEL),
            hex(palette::LABEL_HALO)
        );
        for l in &self.labels {
            let s = l.scale as f64;
            let _ = writeln!(
                out,
                r#"<text class="label" data-site="{}" x="{}" y="{}" font-size="{}" stroke-width="{}">{}</text>"#,
                l.site,
                l.x,
                num(l.y as f64 + 7.0 * s),
                num(10.0 * s),
                num(2.0 * s),
                l.text
            );
        }
        out.push_str("</g>\n");
    }
}
