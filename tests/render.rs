//! Pictures: the decoded PNG's colours agree with the exact nearest-site predicate, ties
//! are drawn as boundary, the certificate's evidence appears where it should, and the
//! SVG is well-formed XML with one circle per site.

mod common;
mod xml;

use orphanfree::certify::{certify, Certificate, CertifyOptions, Verdict};
use orphanfree::io::read_input;
use orphanfree::render::{palette, Picture, RenderError, RenderOptions, Rgb};
use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};

/// A decoded RGB image.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn at(&self, col: usize, row: usize) -> Rgb {
        let i = 3 * (row * self.width + col);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

fn decode(png_bytes: &[u8]) -> Image {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut rgb = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut rgb).expect("one frame");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    rgb.truncate(info.buffer_size());
    Image {
        width: info.width as usize,
        height: info.height as usize,
        rgb,
    }
}

fn crossing() -> Diagram {
    read_input(common::example("crossing_ls.json")).unwrap().diagram
}

/// The colour the picture must have at pixel `(col, row)` of the raster, derived from
/// `nearest_sites` alone: boundary on a tie or where the right or lower neighbour's
/// nearest set differs, else the site's fill.
fn expected_colour(d: &Diagram, p: &Picture, col: usize, row: usize) -> Rgb {
    let r = p.raster();
    let here = d.nearest_sites(r.pixel_centre(col, row)).unwrap();
    let differs = |c: usize, w: usize| d.nearest_sites(r.pixel_centre(c, w)).unwrap() != here;
    if here.len() > 1
        || (col + 1 < r.width() && differs(col + 1, row))
        || (row + 1 < r.height() && differs(col, row + 1))
    {
        palette::BOUNDARY
    } else {
        p.site_colour(here[0])
    }
}

/// Whether a raster pixel is within `reach` pixels of a site (covered by its dot).
fn near_site(d: &Diagram, p: &Picture, col: usize, row: usize, reach: f64) -> bool {
    d.sites().iter().any(|&s| {
        let [x, y] = p.raster().to_pixel(s);
        (x - col as f64 - 0.5).hypot(y - row as f64 - 0.5) <= reach
    })
}

/// Every `step`-th pixel away from the site dots has the colour that `nearest_sites`
/// gives; returns how many pixels were compared and how many of them were boundary.
fn check_regions(d: &Diagram, options: &RenderOptions, step: usize) -> (usize, usize) {
    let picture = Picture::new(d, options).unwrap();
    let image = decode(&picture.to_png());
    let (w, h) = picture.size_px();
    assert_eq!((image.width, image.height), (w, h));
    let r = picture.raster();
    let (mut compared, mut boundary) = (0, 0);
    for row in (0..r.height()).step_by(step) {
        for col in (0..r.width()).step_by(step) {
            if near_site(d, &picture, col, row, 4.0) {
                continue;
            }
            let want = expected_colour(d, &picture, col, row);
            assert_eq!(image.at(col, row), want, "pixel ({col}, {row})");
            compared += 1;
            boundary += usize::from(want == palette::BOUNDARY);
        }
    }
    (compared, boundary)
}

#[test]
fn crossing_png_pixels_have_the_colour_of_the_exact_nearest_site() {
    let d = crossing();
    let (compared, boundary) = check_regions(&d, &RenderOptions::default().size_px(240), 3);
    assert!(compared > 6000, "{compared}");
    assert!(boundary > 0);
}

#[test]
fn uniform_png_pixels_have_the_colour_of_the_exact_nearest_site() {
    let d = read_input(common::example("uniform.json")).unwrap().diagram;
    let (compared, boundary) = check_regions(&d, &RenderOptions::default().size_px(150).legend(false), 1);
    assert!(compared > 20000, "{compared}");
    assert!(boundary > 100, "{boundary}");
}

#[test]
fn neighbouring_regions_have_different_fills() {
    let d = read_input(common::example("uniform.json")).unwrap().diagram;
    let picture = Picture::new(&d, &RenderOptions::default().size_px(200)).unwrap();
    let pairs = picture.raster().adjacent_pairs();
    assert!(pairs.len() >= d.sites().len());
    for (a, b) in pairs {
        assert_ne!(picture.site_colour(a), picture.site_colour(b), "sites {a} and {b}");
    }
}

/// Two sites under the identity metric; with an odd width the middle column's centres
/// have `x = 0.5` exactly, on the bisector.
fn tie_diagram() -> Diagram {
    Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.25, 0.5], [0.75, 0.5]],
        MetricField::Uniform(Tensor::identity()),
    )
    .unwrap()
}

#[test]
fn exact_ties_on_pixel_centres_are_boundary() {
    let d = tie_diagram();
    let picture = Picture::new(&d, &RenderOptions::default().size_px(101).legend(false)).unwrap();
    let r = picture.raster();
    assert_eq!((r.width(), r.height()), (101, 101));
    assert_eq!(r.tie_count(), 101);
    let image = decode(&picture.to_png());
    for row in 0..101 {
        assert_eq!(r.pixel_centre(50, row)[0], 0.5);
        assert_eq!(d.nearest_sites(r.pixel_centre(50, row)).unwrap(), vec![0, 1]);
        assert_eq!(r.nearest(50, row), &[0, 1]);
        assert_eq!(image.at(50, row), palette::BOUNDARY, "tie at row {row}");
        // the column left of the tie differs from its right neighbour: boundary too
        assert_eq!(image.at(49, row), palette::BOUNDARY);
        if row.abs_diff(50) > 3 {
            assert_eq!(image.at(48, row), picture.site_colour(0));
            assert_eq!(image.at(51, row), picture.site_colour(1));
        }
    }
}

fn certificate(d: &Diagram) -> Certificate {
    certify(d, &CertifyOptions::default().max_depth(8))
}

#[test]
fn crossing_certificate_evidence_is_drawn() {
    let d = crossing();
    let c = certificate(&d);
    assert_eq!(c.verdict, Verdict::Orphans);
    assert!(!c.witnesses.is_empty() && !c.orphans.is_empty());
    let picture = Picture::new(&d, &RenderOptions::default().size_px(300))
        .unwrap()
        .with_certificate(&c)
        .unwrap();
    let image = decode(&picture.to_png());
    let r = picture.raster();
    let pixel = |p: [f64; 2]| r.pixel_of(p).expect("inside the domain");
    let violations: Vec<[f64; 2]> = c
        .witnesses
        .iter()
        .map(|w| w.violating_point(d.sites()[w.site]))
        .collect();
    for v in &violations {
        let (col, row) = pixel(*v);
        assert_eq!(image.at(col, row), palette::VIOLATION);
    }
    let far_from = |q: [f64; 2], points: &[[f64; 2]], reach: f64| {
        let [x, y] = r.to_pixel(q);
        points.iter().all(|&p| {
            let [a, b] = r.to_pixel(p);
            (a - x).hypot(b - y) > reach
        })
    };
    let orphan_points: Vec<[f64; 2]> = c.orphans.iter().map(|o| o.point).collect();
    let mut segment_pixels = 0;
    for w in &c.witnesses {
        let s = d.sites()[w.site];
        for k in 1..20 {
            let t = k as f64 / 20.0;
            let q = [s[0] + t * (w.point[0] - s[0]), s[1] + t * (w.point[1] - s[1])];
            if far_from(q, d.sites(), 4.0)
                && far_from(q, &[w.point], 5.0)
                && far_from(q, &violations, 6.0)
                && far_from(q, &orphan_points, 9.0)
            {
                let (col, row) = pixel(q);
                assert_eq!(image.at(col, row), palette::WITNESS, "witness segment at t = {t}");
                segment_pixels += 1;
            }
        }
    }
    assert!(segment_pixels > 0);
    for o in &c.orphans {
        let (col, row) = pixel(o.point);
        if far_from(o.point, &violations, 6.0) {
            assert_eq!(image.at(col, row), palette::ORPHAN, "orphan point");
        }
        // the ring, 6 pixels to the right of the point
        let [x, y] = r.to_pixel(o.point);
        let ring = [x + 6.0, y];
        let ring_pixel = (ring[0] as usize, ring[1] as usize);
        if ring_pixel.0 < r.width() {
            assert_eq!(image.at(ring_pixel.0, ring_pixel.1), palette::ORPHAN, "orphan ring");
        }
        // the cut-off piece is resolved at this size, and outlined in red
        let piece = r
            .cut_off_piece(o.site, o.point, d.sites()[o.site])
            .expect("a piece the raster resolves");
        for &i in &piece {
            assert!(r.nearest(i % r.width(), i / r.width()).contains(&o.site));
        }
        let red = piece
            .iter()
            .filter(|&&i| image.at(i % r.width(), i / r.width()) == palette::ORPHAN)
            .count();
        assert!(red > 0 && red < piece.len(), "{red} of {}", piece.len());
    }
}

#[test]
fn undecided_cells_are_outlined() {
    let d = tie_diagram();
    let mut c = certificate(&d);
    assert_eq!(c.verdict, Verdict::Certified);
    c.undecided.push([[0.1, 0.1], [0.3, 0.2]]);
    let picture = Picture::new(&d, &RenderOptions::default().size_px(200))
        .unwrap()
        .with_certificate(&c)
        .unwrap();
    let image = decode(&picture.to_png());
    let r = picture.raster();
    // the box's lower edge y = 0.1 runs along pixel row boundary 180, its left edge
    // x = 0.1 along column boundary 20
    let (col, row) = r.pixel_of([0.2, 0.1]).unwrap();
    assert_eq!(image.at(col, row), palette::UNDECIDED);
    let (col, row) = r.pixel_of([0.1, 0.15]).unwrap();
    assert_eq!(image.at(col, row), palette::UNDECIDED);
    let (col, row) = r.pixel_of([0.2, 0.15]).unwrap();
    assert_eq!(image.at(col, row), picture.site_colour(0), "the inside is not filled");
}

#[test]
fn legend_panel_follows_the_raster() {
    let d = crossing();
    let with = Picture::new(&d, &RenderOptions::default().size_px(200)).unwrap();
    let without = Picture::new(&d, &RenderOptions::default().size_px(200).legend(false)).unwrap();
    assert_eq!(without.size_px(), (200, 200));
    let (w, h) = with.size_px();
    assert!(w == 200 && h > 200);
    let image = decode(&with.to_png());
    let panel: Vec<Rgb> = (200..h)
        .flat_map(|row| (0..w).map(move |col| (col, row)))
        .map(|(c, r)| image.at(c, r))
        .collect();
    assert!(panel.contains(&palette::LEGEND_TEXT));
    assert!(panel.contains(&palette::LEGEND_BACKGROUND));
}

#[test]
fn svg_is_xml_with_one_circle_per_site_and_the_evidence() {
    use base64::Engine;
    let d = crossing();
    let c = certificate(&d);
    let picture = Picture::new(&d, &RenderOptions::default().size_px(120).ellipses(true))
        .unwrap()
        .with_certificate(&c)
        .unwrap();
    let svg = picture.to_svg();
    let all = xml::elements(&svg);
    assert_eq!(all[0].name, "svg");
    let of = |name: &str, class: &str| -> Vec<&xml::Element> {
        all.iter()
            .filter(|e| e.name == name && e.attr("class") == Some(class))
            .collect()
    };
    let sites = of("circle", "site");
    assert_eq!(sites.len(), d.sites().len());
    let circles = all.iter().filter(|e| e.name == "circle").count();
    assert_eq!(circles, d.sites().len() + 1, "the sites and the legend's symbol");
    for (v, a) in sites.iter().enumerate() {
        assert_eq!(a.attr("data-site"), Some(v.to_string().as_str()));
        let [x, y] = picture.raster().to_pixel(d.sites()[v]);
        let cx: f64 = a.attr("cx").unwrap().parse().unwrap();
        let cy: f64 = a.attr("cy").unwrap().parse().unwrap();
        assert!((cx - x).abs() < 0.01 && (cy - y).abs() < 0.01);
    }
    assert_eq!(of("line", "witness").len(), c.witnesses.len());
    assert_eq!(of("path", "violation").len(), c.witnesses.len());
    assert_eq!(of("path", "orphan").len(), c.orphans.len());
    assert_eq!(of("path", "ellipse").len(), d.sites().len());
    for (w, a) in c.witnesses.iter().zip(of("line", "witness")) {
        assert_eq!(a.attr("data-site"), Some(w.site.to_string().as_str()));
        assert_eq!(a.attr("data-competitor"), Some(w.competitor.to_string().as_str()));
    }
    // the legend's lines, wrapped to the picture's width
    let legend: Vec<&str> = all
        .iter()
        .filter(|e| e.name == "text")
        .flat_map(|e| e.text.split_whitespace())
        .collect();
    assert!(
        legend.join(" ").starts_with("certificate: orphans, 1 orphan"),
        "{legend:?}"
    );
    // the embedded regions image decodes to the raster's size
    let image = of("image", "regions");
    assert_eq!(image.len(), 1);
    let href = image[0].attr("xlink:href").unwrap();
    let data = href.strip_prefix("data:image/png;base64,").unwrap();
    let bytes = base64::engine::general_purpose::STANDARD.decode(data).unwrap();
    let regions = decode(&bytes);
    assert_eq!((regions.width, regions.height), (120, 120));
    let (col, row) = (5, 5);
    assert_eq!(regions.at(col, row), expected_colour(&d, &picture, col, row));
}

#[test]
fn bad_options_and_foreign_certificates_are_rejected() {
    let d = tie_diagram();
    for size in [0, orphanfree::render::MAX_SIDE_PX + 1] {
        let e = Picture::new(&d, &RenderOptions::default().size_px(size)).unwrap_err();
        assert!(matches!(e, RenderError::Size { .. }), "{e}");
    }
    for radius in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = Picture::new(&d, &RenderOptions::default().ellipses(true).ellipse_radius(radius)).unwrap_err();
        assert!(matches!(e, RenderError::EllipseRadius { .. }), "{e}");
    }
    let mut c = certificate(&crossing());
    c.witnesses[0].competitor = 7;
    let picture = Picture::new(&d, &RenderOptions::default().size_px(20)).unwrap();
    let e = picture.with_certificate(&c).unwrap_err();
    assert!(e.to_string().contains("site 7"), "{e}");
}

#[test]
fn aspect_ratio_follows_the_domain() {
    let d = Diagram::new(
        Distance::DuWang,
        Domain::new([0.0, 0.0], [2.0, 1.0]).unwrap(),
        vec![[0.5, 0.5], [1.5, 0.5]],
        MetricField::Uniform(Tensor::new(1.0, 0.0, 4.0).unwrap()),
    )
    .unwrap();
    let p = Picture::new(&d, &RenderOptions::default().size_px(101).legend(false)).unwrap();
    assert_eq!(p.size_px(), (101, 51));
    assert_eq!(p.raster().pixel_centre(50, 25), [1.0, 0.5]);
    assert_eq!(p.raster().nearest(50, 25), &[0, 1]);
}

/// Times the 10,000-site, 1000 x 1000 case (run with `--release -- --ignored`).
#[test]
#[ignore = "timing; run in release"]
fn timing_10000_sites_1000_px() {
    let domain = Domain::unit();
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        domain,
        orphanfree::jittered_grid(&domain, 100, 7),
        MetricField::Uniform(Tensor::new(3.0, 1.0, 1.0).unwrap()),
    )
    .unwrap();
    let start = std::time::Instant::now();
    let picture = Picture::new(&d, &RenderOptions::default().size_px(1000).ellipses(true)).unwrap();
    let labelled = start.elapsed();
    let png = picture.to_png();
    let encoded = start.elapsed();
    let svg = picture.to_svg();
    let total = start.elapsed();
    eprintln!(
        "10000 sites, 1000 x 1000: labels {labelled:?}, + PNG {:?} ({} bytes), + SVG {:?} ({} bytes)",
        encoded - labelled,
        png.len(),
        total - encoded,
        svg.len()
    );
}

/// The crossing pair's picture at 300 pixels with its certificate, decoded.
fn crossing_with_evidence() -> (Diagram, Certificate, Picture, Image) {
    let d = crossing();
    let c = certificate(&d);
    let picture = Picture::new(&d, &RenderOptions::default().size_px(300).legend(false))
        .unwrap()
        .with_certificate(&c)
        .unwrap();
    let image = decode(&picture.to_png());
    (d, c, picture, image)
}

/// Whether the pixel centre of `(col, row)` lies within `reach` pixels of `q`.
fn near(p: &Picture, col: usize, row: usize, q: [f64; 2], reach: f64) -> bool {
    let [x, y] = p.raster().to_pixel(q);
    (x - col as f64 - 0.5).hypot(y - row as f64 - 0.5) <= reach
}

/// Distance in pixels from the pixel centre of `(col, row)` to the segment `a b`
/// (domain points).
fn to_segment(p: &Picture, col: usize, row: usize, a: [f64; 2], b: [f64; 2]) -> f64 {
    let ([ax, ay], [bx, by]) = (p.raster().to_pixel(a), p.raster().to_pixel(b));
    let (px, py) = (col as f64 + 0.5, row as f64 + 0.5);
    let (dx, dy) = (bx - ax, by - ay);
    let t = (((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (px - ax - t * dx).hypot(py - ay - t * dy)
}

#[test]
fn an_orphan_piece_is_outlined_in_its_sites_colour_and_linked_to_its_site() {
    let (d, c, picture, image) = crossing_with_evidence();
    let r = picture.raster();
    let (w, h) = (r.width(), r.height());
    for o in &c.orphans {
        let colour = picture.site_colour(o.site);
        let site = d.sites()[o.site];
        let piece = r.cut_off_piece(o.site, o.point, site).expect("resolved at 300 px");
        let mut inside = vec![false; w * h];
        for &i in &piece {
            inside[i] = true;
        }
        // away from the marks drawn on top, every outline pixel that is not a region
        // boundary has the site's fill: no red on the outline
        let clear = |col: usize, row: usize| {
            !near(&picture, col, row, o.point, 9.0)
                && d.sites().iter().all(|&s| !near(&picture, col, row, s, 4.0))
                && to_segment(&picture, col, row, o.point, site) > 3.0
                && c.witnesses.iter().all(|wt| {
                    to_segment(&picture, col, row, wt.point, d.sites()[wt.site]) > 3.0
                        && !near(&picture, col, row, wt.point, 4.0)
                        && !near(&picture, col, row, wt.violating_point(d.sites()[wt.site]), 6.0)
                })
        };
        let (mut outline, mut red) = (0, 0);
        for &i in &piece {
            let (col, row) = (i % w, i / w);
            let edge = col == 0
                || row == 0
                || col + 1 == w
                || row + 1 == h
                || !inside[i - 1]
                || !inside[i + 1]
                || !inside[i - w]
                || !inside[i + w];
            let at = image.at(col, row);
            red += usize::from(at == palette::ORPHAN);
            if edge && clear(col, row) && !r.is_boundary(col, row) {
                assert_eq!(at, colour, "outline pixel ({col}, {row})");
                outline += 1;
            }
        }
        assert!(outline > 100, "{outline}");
        // still hatched in red, but mostly the site's colour
        assert!(red > 0 && 4 * red < piece.len(), "{red} of {}", piece.len());
        let fill = piece.iter().filter(|&&i| image.at(i % w, i / w) == colour).count();
        assert!(2 * fill > piece.len(), "{fill} of {}", piece.len());
        // the link: the site's colour along the segment from the orphan point to the site
        let mut linked = 0;
        for k in 3..18 {
            let t = k as f64 / 20.0;
            let q = [
                o.point[0] + t * (site[0] - o.point[0]),
                o.point[1] + t * (site[1] - o.point[1]),
            ];
            let (col, row) = r.pixel_of(q).unwrap();
            let crosses_witness = c
                .witnesses
                .iter()
                .any(|wt| to_segment(&picture, col, row, wt.point, d.sites()[wt.site]) < 4.0);
            if !crosses_witness {
                assert_eq!(image.at(col, row), colour, "link at t = {t}");
                linked += 1;
            }
        }
        assert!(linked > 5, "{linked}");
    }
}

#[test]
fn labels_draw_a_number_beside_each_site() {
    let d = read_input(common::example("uniform.json")).unwrap().diagram;
    let options = RenderOptions::default().size_px(400).legend(false);
    let plain = decode(&Picture::new(&d, &options).unwrap().to_png());
    assert!(!plain.rgb.chunks(3).any(|c| c == palette::LABEL_HALO));
    let picture = Picture::new(&d, &options.clone().labels(true)).unwrap();
    let n = d.sites().len();
    assert_eq!(picture.labelled_sites(), (0..n).collect::<Vec<_>>());
    let image = decode(&picture.to_png());
    for (v, &s) in d.sites().iter().enumerate() {
        let [x, y] = picture.raster().to_pixel(s);
        let digits = v.to_string().len() as f64;
        let (mut text, mut halo) = (0, 0);
        for row in 0..image.height {
            for col in 0..image.width {
                let (dx, dy) = (col as f64 + 0.5 - x, row as f64 + 0.5 - y);
                let beside = dx.abs() <= 8.0 * digits + 6.0 && dy.abs() <= 14.0 && dx.hypot(dy) > 3.0;
                if beside {
                    text += usize::from(image.at(col, row) == palette::LABEL);
                    halo += usize::from(image.at(col, row) == palette::LABEL_HALO);
                }
            }
        }
        assert!(text >= 6 && halo >= 10, "site {v}: {text} text and {halo} halo pixels");
    }
    let svg = picture.to_svg();
    assert_eq!(svg.matches("<text class=\"label\"").count(), n);
    let with_legend = Picture::new(&d, &RenderOptions::default().size_px(400).labels(true)).unwrap();
    assert!(with_legend.to_svg().contains(">site number<"));
}

#[test]
fn labels_are_left_out_where_sites_are_too_dense_and_the_legend_says_so() {
    let domain = Domain::unit();
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        domain,
        orphanfree::jittered_grid(&domain, 20, 3),
        MetricField::Uniform(Tensor::identity()),
    )
    .unwrap();
    let picture = Picture::new(&d, &RenderOptions::default().size_px(300).labels(true)).unwrap();
    let drawn = picture.labelled_sites();
    assert!(!drawn.is_empty() && drawn.len() < d.sites().len(), "{}", drawn.len());
    let svg = picture.to_svg();
    assert!(
        svg.contains(&format!("site number ({} of {} drawn", drawn.len(), d.sites().len())),
        "the legend counts the drawn numbers"
    );
}

/// The pixel coordinates of every vertex of the SVG's ellipses.
fn ellipse_vertices(svg: &str) -> Vec<[f64; 2]> {
    let all = xml::elements(svg);
    all.iter()
        .filter(|e| e.name == "path" && e.attr("class") == Some("ellipse"))
        .flat_map(|e| {
            let d = e
                .attr("d")
                .unwrap()
                .trim_start_matches('M')
                .trim_end_matches('Z')
                .to_string();
            d.split('L')
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    [x.parse().unwrap(), y.parse().unwrap()]
                })
                .collect::<Vec<[f64; 2]>>()
        })
        .collect()
}

#[test]
fn the_default_ellipse_scale_keeps_the_ellipses_of_pc_jump_dw_inside_the_domain() {
    let d = read_input(common::example("pc_jump_dw.json")).unwrap().diagram;
    let picture = Picture::new(&d, &RenderOptions::default().size_px(200).ellipses(true)).unwrap();
    let r = picture.ellipse_radius().expect("a scale");
    let svg = picture.to_svg();
    let vertices = ellipse_vertices(&svg);
    assert_eq!(vertices.len(), 64 * d.sites().len());
    for [x, y] in vertices {
        assert!(
            (0.0..=200.0).contains(&x) && (0.0..=200.0).contains(&y),
            "({x}, {y}) at scale {r}"
        );
    }
    // the legend states the scale
    assert_eq!(r, 0.125, "a quarter of the domain for the identity's unit ball");
    assert!(
        svg.contains(">metric ellipse: unit metric ball × 0.125<"),
        "the legend states the scale"
    );
    // an explicit scale is used as given
    let given = Picture::new(
        &d,
        &RenderOptions::default().size_px(200).ellipses(true).ellipse_radius(0.3),
    )
    .unwrap();
    assert_eq!(given.ellipse_radius(), Some(0.3));
    assert!(given.to_svg().contains("unit metric ball × 0.3<"));
}

#[test]
fn the_dual_of_a_uniform_metric_is_drawn_along_its_edges() {
    use orphanfree::dual::{dual, DualOptions, DualVerdict};
    let d = read_input(common::example("uniform.json")).unwrap().diagram;
    let du = dual(&d, &DualOptions::default()).unwrap();
    assert_eq!(du.verdict, DualVerdict::Embedded);
    let picture = Picture::new(&d, &RenderOptions::default().size_px(300))
        .unwrap()
        .with_dual(&du)
        .unwrap();
    let image = decode(&picture.to_png());
    let r = picture.raster();
    assert!(du.edges.len() > d.sites().len());
    for &[a, b] in &du.edges {
        let (p, q) = (d.sites()[a], d.sites()[b]);
        let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
        let (col, row) = r.pixel_of(mid).unwrap();
        if d.sites().iter().all(|&s| !near(&picture, col, row, s, 4.0)) {
            assert_eq!(image.at(col, row), palette::DUAL, "edge {a}-{b}");
        }
    }
    let svg = picture.to_svg();
    assert_eq!(svg.matches("<line class=\"dual-edge\"").count(), du.edges.len());
    assert!(svg.contains(&format!(">dual: embedded, {} triangles", du.triangles.len())));
}

#[test]
fn the_dual_of_the_crossing_pair_is_not_called_embedded_and_its_evidence_is_marked() {
    use orphanfree::dual::embed::EmbeddingEvidence;
    use orphanfree::dual::{dual, DualOptions, DualVerdict};
    let d = crossing();
    let du = dual(&d, &DualOptions::default()).unwrap();
    assert_ne!(du.verdict, DualVerdict::Embedded);
    let picture = Picture::new(&d, &RenderOptions::default().size_px(200))
        .unwrap()
        .with_dual(&du)
        .unwrap();
    let svg = picture.to_svg();
    let all = xml::elements(&svg);
    let line = all
        .iter()
        .find(|e| e.name == "text" && e.text.starts_with("dual: "))
        .expect("the dual's verdict in the legend");
    assert!(!line.text.starts_with("dual: embedded"), "{}", line.text);
    if du
        .evidence
        .iter()
        .any(|e| matches!(e, EmbeddingEvidence::LoneEdge { .. }))
    {
        let image = decode(&picture.to_png());
        let (col, row) = picture.raster().pixel_of([0.5, 0.5]).unwrap();
        assert_eq!(image.at(col, row), palette::DUAL_WARNING, "the lone edge");
    }
}

#[test]
fn triangles_named_by_dual_evidence_are_hatched_and_foreign_duals_are_rejected() {
    use orphanfree::dual::embed::EmbeddingEvidence;
    use orphanfree::dual::{dual, DualOptions, DualVerdict};
    let d = read_input(common::example("uniform.json")).unwrap().diagram;
    let mut du = dual(&d, &DualOptions::default()).unwrap();
    // pretend triangle 0 were inverted
    du.verdict = DualVerdict::NotEmbedded;
    du.evidence = vec![EmbeddingEvidence::Inverted {
        triangle: 0,
        fold: None,
    }];
    let picture = Picture::new(&d, &RenderOptions::default().size_px(300))
        .unwrap()
        .with_dual(&du)
        .unwrap();
    let image = decode(&picture.to_png());
    let r = picture.raster();
    let t = du.triangles[0].map(|v| d.sites()[v]);
    let centroid = [(t[0][0] + t[1][0] + t[2][0]) / 3.0, (t[0][1] + t[1][1] + t[2][1]) / 3.0];
    let (cc, cr) = r.pixel_of(centroid).unwrap();
    let warned = (cr.saturating_sub(4)..cr + 5)
        .flat_map(|row| (cc.saturating_sub(4)..cc + 5).map(move |col| (col, row)))
        .filter(|&(col, row)| image.at(col, row) == palette::DUAL_WARNING)
        .count();
    assert!(warned > 0, "hatching around the centroid");
    let svg = picture.to_svg();
    assert_eq!(
        svg.matches("<path class=\"dual-warning\" data-triangle=\"0\"").count(),
        1
    );
    assert!(svg.contains(">dual: not embedded, "));

    du.evidence = vec![EmbeddingEvidence::Flat { triangle: 10_000 }];
    let e = Picture::new(&d, &RenderOptions::default().size_px(20))
        .unwrap()
        .with_dual(&du)
        .unwrap_err();
    assert!(
        matches!(e, RenderError::Dual { .. }) && e.to_string().contains("triangle 10000"),
        "{e}"
    );
    du.evidence.clear();
    du.edges.push([0, 99]);
    let e = Picture::new(&d, &RenderOptions::default().size_px(20))
        .unwrap()
        .with_dual(&du)
        .unwrap_err();
    assert!(e.to_string().contains("site 99"), "{e}");
}

#[test]
fn thousands_of_tiny_undecided_dual_cells_become_a_few_pixels() {
    use orphanfree::dual::{dual, DualOptions};
    let d = read_input(common::example("pc_jump_dw.json")).unwrap().diagram;
    let mut du = dual(&d, &DualOptions::default().extra_depth(14)).unwrap();
    // the tie along the jump at x = 0.5 leaves undecided cells; a deeper or less lucky
    // run leaves thousands of tiny ones there, as these
    let sets = du
        .undecided
        .first()
        .expect("an undecided cell at the jump")
        .sets
        .clone();
    let side = 1.0 / 8192.0;
    for k in 0..6000 {
        let y = k as f64 / 6000.0;
        du.undecided.push(orphanfree::dual::UndecidedCell {
            bounds: [[0.5 - side, y], [0.5 + side, y + side]],
            sets: sets.clone(),
        });
    }
    let picture = Picture::new(&d, &RenderOptions::default().size_px(200).legend(false))
        .unwrap()
        .with_dual(&du)
        .unwrap();
    let svg = picture.to_svg();
    let rects = svg.matches("<rect class=\"dual-undecided\"").count();
    assert!(rects < 100, "{rects} outlined cells");
    assert_eq!(svg.matches("<path class=\"dual-undecided-pixels\"").count(), 1);
    assert!(svg.len() < 200_000, "{} bytes", svg.len());
    let image = decode(&picture.to_png());
    let teal = image.rgb.chunks(3).filter(|c| *c == palette::DUAL_UNDECIDED).count();
    assert!(teal > 50 && teal < 200 * 200 / 4, "{teal} pixels");
}
