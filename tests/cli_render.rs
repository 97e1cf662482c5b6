//! `orphanfree render` and `certify --vtk`, end to end: the CLI's PNG is the library's
//! `Picture` byte for byte (so its colours are the exact per-pixel labels), a certificate
//! read back from `certify --json` draws the same picture as `--certify`, a certificate
//! that does not hold for the diagram is refused naming the item and nothing is written,
//! the format follows the extension, `--labels`, `--ellipse-scale` and `--dual` draw what
//! the library draws, and `--vtk` writes a `.vti` raster of owner labels and a `.vtu` of
//! the evidence.

mod common;

use common::{example, run, s, temp_dir};
use orphanfree::certify::{certify, Certificate, CertifyOptions};
use orphanfree::dual::{dual, DualOptions, DualVerdict};
use orphanfree::io::read_input;
use orphanfree::render::{Picture, RenderOptions, Rgb};
use orphanfree::Diagram;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Small enough for the debug binary, large enough for every mark.
const SIZE: usize = 120;

fn crossing() -> (PathBuf, Diagram) {
    let path = example("crossing_ls.json");
    let diagram = read_input(&path).unwrap().diagram;
    (path, diagram)
}

/// The certificate `render --certify` runs: `certify`'s defaults.
fn default_certificate(d: &Diagram) -> Certificate {
    certify(d, &CertifyOptions::default().max_depth(10).cover_depth(2))
}

/// Decoded 8-bit RGB: width, height, pixels.
fn decode(bytes: &[u8]) -> (usize, usize, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    rgb.truncate(info.buffer_size());
    (info.width as usize, info.height as usize, rgb)
}

/// Runs `render` with `args`, expecting exit 0; returns the picture's bytes.
fn render(input: &Path, out: &Path, extra: &[&str]) -> Vec<u8> {
    let mut args = vec!["render", s(input), "-o", s(out)];
    args.extend_from_slice(extra);
    let r = run(&args);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    assert!(
        r.stdout.starts_with(&format!("wrote {}", out.display())),
        "{}",
        r.stdout
    );
    std::fs::read(out).unwrap()
}

#[test]
fn the_png_is_the_librarys_picture_with_the_exact_colours() {
    let (input, d) = crossing();
    let out = temp_dir().join("crossing.png");
    let size = SIZE.to_string();
    let png = render(&input, &out, &["--certify", "--size", &size]);

    let picture = Picture::new(&d, &RenderOptions::default().size_px(SIZE))
        .unwrap()
        .with_certificate(&default_certificate(&d))
        .unwrap();
    assert!(png == picture.to_png(), "the CLI's PNG differs from Picture::to_png");

    let (width, height, rgb) = decode(&png);
    assert_eq!(width, SIZE, "the unit square's longer side is --size");
    assert_eq!((width, height), picture.size_px());
    assert!(height > SIZE, "the legend adds rows below the raster");
    // top left: far from both sites, the segments and the orphan; inside a region
    let (col, row) = (5, 5);
    let raster = picture.raster();
    assert!(!raster.is_boundary(col, row));
    let owner = raster.owner(col, row);
    assert_eq!(d.nearest_sites(raster.pixel_centre(col, row)).unwrap(), vec![owner]);
    let i = 3 * (row * width + col);
    let at: Rgb = [rgb[i], rgb[i + 1], rgb[i + 2]];
    assert_eq!(at, picture.site_colour(owner));

    // --no-legend leaves the raster alone, --ellipses changes the picture
    let bare = decode(&render(&input, &out, &["--size", &size, "--no-legend"]));
    assert_eq!((bare.0, bare.1), (SIZE, SIZE));
    let plain = render(&input, &out, &["--size", &size]);
    let ellipses = render(&input, &out, &["--size", &size, "--ellipses"]);
    let expected = Picture::new(&d, &RenderOptions::default().size_px(SIZE).ellipses(true)).unwrap();
    assert!(ellipses == expected.to_png() && ellipses != plain);
}

#[test]
fn the_svg_follows_the_extension() {
    let (input, d) = crossing();
    let out = temp_dir().join("crossing.SVG");
    let svg = render(&input, &out, &["--certify", "--size", "60"]);
    let picture = Picture::new(&d, &RenderOptions::default().size_px(60))
        .unwrap()
        .with_certificate(&default_certificate(&d))
        .unwrap();
    assert_eq!(String::from_utf8(svg).unwrap(), picture.to_svg());
}

/// `certify --json` on `input`, written to a file.
fn certificate_file(input: &Path) -> (PathBuf, Value) {
    let r = run(&["certify", "--json", s(input)]);
    assert_eq!(r.code, 1, "the crossing pair has an orphan: {}", r.stderr);
    let path = temp_dir().join("cert.json");
    std::fs::write(&path, &r.stdout).unwrap();
    (path, serde_json::from_str(&r.stdout).unwrap())
}

#[test]
fn a_certificate_read_back_draws_the_same_picture_as_certify() {
    let (input, _) = crossing();
    let (cert, json) = certificate_file(&input);
    assert_eq!(json["witnesses"].as_array().unwrap().len(), 1);
    assert_eq!(json["orphans"].as_array().unwrap().len(), 1);
    let dir = temp_dir();
    let size = SIZE.to_string();
    let read = render(
        &input,
        &dir.join("read.png"),
        &["--certificate", s(&cert), "--size", &size],
    );
    let ran = render(&input, &dir.join("ran.png"), &["--certify", "--size", &size]);
    assert!(read == ran, "--certificate and --certify draw different pictures");
    let none = render(&input, &dir.join("none.png"), &["--size", &size]);
    assert!(none != ran, "the evidence is drawn");
}

/// Renders `input` with the certificate `json`; expects exit 2 with `expected` in the
/// message and no picture.
fn refused(input: &Path, json: &Value, expected: &str) {
    let dir = temp_dir();
    let cert = dir.join("tampered.json");
    std::fs::write(&cert, json.to_string()).unwrap();
    let out = dir.join("out.png");
    let r = run(&[
        "render",
        s(input),
        "--certificate",
        s(&cert),
        "-o",
        s(&out),
        "--size",
        "40",
    ]);
    assert_eq!(r.code, 2, "{json}: {}", r.stderr);
    assert!(
        r.stderr.starts_with("error: ") && r.stderr.contains(expected),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains(s(&cert)), "names the file: {}", r.stderr);
    assert!(!out.exists(), "nothing is drawn from a certificate that does not hold");
}

#[test]
fn a_certificate_that_does_not_hold_is_refused_naming_the_item() {
    let (input, _) = crossing();
    let (_, json) = certificate_file(&input);

    // at t = 0 the point is the site itself: the competitor is not closer there
    let mut t = json.clone();
    t["witnesses"][0]["t"] = Value::from(0.0);
    refused(&input, &t, "witness 0 (site 0, competitor 1) does not verify");

    let mut far = json.clone();
    far["witnesses"][0]["competitor"] = Value::from(5);
    refused(&input, &far, "witness 0 names site 5, but the diagram has 2 sites");

    // (0.5, 0.9) lies in site 1's region
    let mut orphan = json.clone();
    orphan["orphans"][0]["point"] = serde_json::json!([0.5, 0.9]);
    refused(&input, &orphan, "orphan 0: its point is not in the region of site 0");

    let mut sites = json.clone();
    sites["stats"]["sites"] = Value::from(3);
    refused(&input, &sites, "the certificate is for 3 sites, but the diagram has 2");

    let mut verdict = json.clone();
    verdict["verdict"] = Value::from("certified");
    refused(&input, &verdict, "verdict \"certified\" contradicts the evidence");

    let mut exact = json.clone();
    exact["witnesses"][0]["t_exact"] = Value::from("1/0");
    refused(&input, &exact, "expected \"num/den\"");

    let mut unknown = json;
    unknown["stats"]["extra"] = Value::from(1);
    refused(&input, &unknown, "unknown field `extra`");
}

#[test]
fn bad_names_and_sizes_exit_2_naming_them() {
    let (input, _) = crossing();
    let dir = temp_dir();
    let jpg = dir.join("out.jpg");
    let r = run(&["render", s(&input), "-o", s(&jpg)]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains(s(&jpg)) && r.stderr.contains(".png or .svg"),
        "{}",
        r.stderr
    );
    assert!(!jpg.exists());

    let png = dir.join("out.png");
    let vtk = dir.join("out.vtk");
    let r = run(&["render", s(&input), "-o", s(&png), "--vtk", s(&vtk)]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains(s(&vtk)) && r.stderr.contains(".vtu"), "{}", r.stderr);
    let r = run(&["certify", s(&input), "--vtk", s(&vtk)]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains(s(&vtk)), "{}", r.stderr);

    for size in ["0", "16385", "x"] {
        let r = run(&["render", s(&input), "-o", s(&png), "--size", size]);
        assert_eq!(r.code, 2, "--size {size}");
        assert!(r.stderr.contains("--size"), "{}", r.stderr);
    }
    let r = run(&[
        "render",
        s(&input),
        "-o",
        s(&png),
        "--certify",
        "--certificate",
        s(&input),
    ]);
    assert_eq!(r.code, 2, "--certify and --certificate exclude each other");
    let missing = dir.join("missing.json");
    let r = run(&["render", s(&input), "-o", s(&png), "--certificate", s(&missing)]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains(s(&missing)), "{}", r.stderr);
    assert!(!png.exists());
}

/// The text of a written VTK file of `kind` (`ImageData` or `UnstructuredGrid`).
fn vtk(path: &Path, kind: &str) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(&format!("<VTKFile type=\"{kind}\"")), "{}", &text[..80]);
    text
}

#[test]
fn vtk_is_written_by_render_and_certify_by_extension() {
    let (input, _) = crossing();
    let dir = temp_dir();
    let (vti, vtu) = (dir.join("crossing.vti"), dir.join("crossing.VTU"));
    render(
        &input,
        &dir.join("crossing.png"),
        &["--certify", "--size", "20", "--vtk", s(&vti), "--vtk", s(&vtu)],
    );
    let image = vtk(&vti, "ImageData");
    assert!(image.contains(r#"WholeExtent="0 20 0 20 0 0""#) && image.contains(r#"Name="owner""#));
    // 2 sites, 1 orphan point, 1 witness sample; 2 site vertices, 1 orphan, 1 witness
    let evidence = vtk(&vtu, "UnstructuredGrid");
    assert!(evidence.contains(r#"NumberOfPoints="4""#) && evidence.contains(r#"NumberOfCells="4""#));
    assert!(!evidence.contains(r#"Name="owner""#));

    let (vti, vtu) = (dir.join("certify.vti"), dir.join("certify.vtu"));
    let r = run(&["certify", s(&input), "--vtk", s(&vti), "--vtk-size", "10"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(vtk(&vti, "ImageData").contains(r#"WholeExtent="0 10 0 10 0 0""#));
    assert!(!vtu.exists());
    let r = run(&["certify", s(&input), "--vtk", s(&vtu)]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(vtk(&vtu, "UnstructuredGrid").contains(r#"NumberOfCells="4""#));
}

#[test]
fn labels_ellipse_scale_and_dual_draw_the_librarys_picture() {
    let (input, d) = crossing();
    let out = temp_dir().join("options.png");
    let size = SIZE.to_string();
    let png = render(
        &input,
        &out,
        &["--size", &size, "--labels", "--ellipses", "--ellipse-scale", "0.05"],
    );
    let options = RenderOptions::default()
        .size_px(SIZE)
        .labels(true)
        .ellipses(true)
        .ellipse_radius(0.05);
    let expected = Picture::new(&d, &options).unwrap();
    assert_eq!(expected.ellipse_radius(), Some(0.05));
    assert!(png == expected.to_png(), "--labels --ellipse-scale");

    let r = run(&[
        "render",
        s(&input),
        "-o",
        s(&out),
        "--size",
        &size,
        "--dual",
        "--certify",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("certificate: orphans, dual: not_embedded"),
        "{}",
        r.stdout
    );
    let du = dual(
        &d,
        &DualOptions::default().certify(CertifyOptions::default().max_depth(10).cover_depth(6)),
    )
    .unwrap();
    assert_ne!(du.verdict, DualVerdict::Embedded);
    let expected = Picture::new(&d, &RenderOptions::default().size_px(SIZE))
        .unwrap()
        .with_certificate(&du.certificate)
        .unwrap()
        .with_dual(&du)
        .unwrap();
    assert!(std::fs::read(&out).unwrap() == expected.to_png(), "--dual --certify");
}

#[test]
fn bad_ellipse_scales_exit_2() {
    let (input, _) = crossing();
    let out = temp_dir().join("scale.png");
    for scale in ["0", "-1", "inf", "NaN", "x"] {
        let arg = format!("--ellipse-scale={scale}");
        let r = run(&["render", s(&input), "-o", s(&out), "--ellipses", &arg]);
        assert_eq!(r.code, 2, "--ellipse-scale {scale}");
        assert!(r.stderr.contains("--ellipse-scale"), "{}", r.stderr);
    }
    let r = run(&["render", s(&input), "-o", s(&out), "--ellipse-scale", "0.1"]);
    assert_eq!(r.code, 2, "--ellipse-scale needs --ellipses");
    assert!(r.stderr.contains("--ellipses"), "{}", r.stderr);
    assert!(!out.exists());
}
