//! The VTK writers, read back with an independent reader (quick-xml for the XML, the
//! `base64` crate for the binary arrays, decoded here by hand): the `.vti` raster's
//! owner labels agree with `nearest_sites` at the pixel centres, and the `.vtu`'s sites
//! and evidence match the diagram and the certificate.

mod common;
mod xml;

use base64::Engine;
use orphanfree::certify::{certify, Certificate, CertifyOptions, Verdict};
use orphanfree::io::{read_input, vti_bytes, vtu_bytes, write_vti, write_vtu};
use orphanfree::render::Raster;
use orphanfree::{Diagram, Distance, Domain, InputError, MetricField, Tensor};
use std::collections::HashMap;

/// VTK cell types.
const VTK_VERTEX: i64 = 1;
const VTK_LINE: i64 = 3;
const VTK_QUAD: i64 = 9;

/// An unstructured grid as read back.
struct Vtu {
    points: Vec<[f64; 3]>,
    connectivity: Vec<i64>,
    offsets: Vec<i64>,
    types: Vec<i64>,
    point_ints: HashMap<String, Vec<i64>>,
    point_floats: HashMap<String, (usize, Vec<f64>)>,
    cell_ints: HashMap<String, Vec<i64>>,
    cell_floats: HashMap<String, Vec<f64>>,
}

impl Vtu {
    fn cells(&self) -> usize {
        self.types.len()
    }

    fn vertices(&self, k: usize) -> &[i64] {
        let start = if k == 0 { 0 } else { self.offsets[k - 1] as usize };
        &self.connectivity[start..self.offsets[k] as usize]
    }

    fn cell_int(&self, name: &str) -> &[i64] {
        self.cell_ints.get(name).unwrap_or_else(|| panic!("cell field {name}"))
    }

    fn cell_point(&self, k: usize) -> [f64; 2] {
        let p = &self.cell_floats["point"];
        [p[3 * k], p[3 * k + 1]]
    }
}

enum Values {
    Int(Vec<i64>),
    Float(Vec<f64>),
}

/// Decodes one `DataArray`: `binary` is base64 of a little-endian `UInt64` byte count
/// followed by the values; `ascii` is whitespace-separated numbers.
fn decode_array(e: &xml::Element) -> Values {
    let ty = e.attr("type").expect("a type");
    let width = match ty {
        "Int64" | "UInt64" | "Float64" => 8,
        "Int32" | "UInt32" | "Float32" => 4,
        "UInt8" | "Int8" => 1,
        other => panic!("unexpected type {other}"),
    };
    let float = ty.starts_with("Float");
    match e.attr("format") {
        Some("ascii") => {
            let words = e.text.split_whitespace();
            if float {
                Values::Float(words.map(|w| w.parse().unwrap()).collect())
            } else {
                Values::Int(words.map(|w| w.parse().unwrap()).collect())
            }
        }
        Some("binary") => {
            assert_eq!(e.text.trim().len() % 4, 0);
            let bytes = base64::engine::general_purpose::STANDARD
                .decode(e.text.trim())
                .expect("base64");
            let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
            let data = &bytes[8..8 + n];
            assert_eq!(n % width, 0);
            let words = data.chunks(width);
            match (ty, width) {
                ("Float64", _) => Values::Float(words.map(|w| f64::from_le_bytes(w.try_into().unwrap())).collect()),
                ("Float32", _) => Values::Float(
                    words
                        .map(|w| f32::from_le_bytes(w.try_into().unwrap()) as f64)
                        .collect(),
                ),
                ("Int64", _) => Values::Int(words.map(|w| i64::from_le_bytes(w.try_into().unwrap())).collect()),
                ("UInt64", _) => Values::Int(
                    words
                        .map(|w| u64::from_le_bytes(w.try_into().unwrap()) as i64)
                        .collect(),
                ),
                ("Int32", _) => Values::Int(
                    words
                        .map(|w| i32::from_le_bytes(w.try_into().unwrap()) as i64)
                        .collect(),
                ),
                ("UInt32", _) => Values::Int(
                    words
                        .map(|w| u32::from_le_bytes(w.try_into().unwrap()) as i64)
                        .collect(),
                ),
                (_, 1) => Values::Int(words.map(|w| w[0] as i64).collect()),
                _ => unreachable!(),
            }
        }
        other => panic!("unexpected format {other:?}"),
    }
}

fn read_vtu(bytes: &[u8]) -> Vtu {
    let text = std::str::from_utf8(bytes).expect("utf-8");
    let all = xml::elements(text);
    let root = &all[0];
    assert_eq!(root.name, "VTKFile");
    assert_eq!(root.attr("type"), Some("UnstructuredGrid"));
    assert_eq!(root.attr("byte_order"), Some("LittleEndian"));
    let header = root.attr("header_type").unwrap_or("UInt32");
    assert_eq!(header, "UInt64", "the decoder reads 8-byte headers");
    let piece = all.iter().find(|e| e.name == "Piece").expect("a Piece");
    let n_points: usize = piece.attr("NumberOfPoints").unwrap().parse().unwrap();
    let n_cells: usize = piece.attr("NumberOfCells").unwrap().parse().unwrap();
    let mut vtu = Vtu {
        points: Vec::new(),
        connectivity: Vec::new(),
        offsets: Vec::new(),
        types: Vec::new(),
        point_ints: HashMap::new(),
        point_floats: HashMap::new(),
        cell_ints: HashMap::new(),
        cell_floats: HashMap::new(),
    };
    for e in all.iter().filter(|e| e.name == "DataArray") {
        let section = all[e.parent.expect("inside a section")].name.as_str();
        let name = e.attr("Name").unwrap_or("").to_string();
        let values = decode_array(e);
        match (section, name.as_str(), values) {
            ("Points", _, Values::Float(v)) => {
                assert_eq!(e.attr("NumberOfComponents"), Some("3"));
                vtu.points = v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
            }
            ("Cells", "connectivity", Values::Int(v)) => vtu.connectivity = v,
            ("Cells", "offsets", Values::Int(v)) => vtu.offsets = v,
            ("Cells", "types", Values::Int(v)) => vtu.types = v,
            ("PointData", _, Values::Int(v)) => {
                assert_eq!(v.len(), n_points, "point field {name}");
                vtu.point_ints.insert(name, v);
            }
            ("PointData", _, Values::Float(v)) => {
                let comps: usize = e.attr("NumberOfComponents").unwrap_or("1").parse().unwrap();
                assert_eq!(v.len(), n_points * comps, "point field {name}");
                vtu.point_floats.insert(name, (comps, v));
            }
            ("CellData", _, Values::Int(v)) => {
                assert_eq!(v.len(), n_cells, "cell field {name}");
                vtu.cell_ints.insert(name, v);
            }
            ("CellData", _, Values::Float(v)) => {
                let comps: usize = e.attr("NumberOfComponents").unwrap_or("1").parse().unwrap();
                assert_eq!(v.len(), n_cells * comps, "cell field {name}");
                vtu.cell_floats.insert(name, v);
            }
            (section, name, _) => panic!("unexpected array {name} in {section}"),
        }
    }
    assert_eq!(vtu.points.len(), n_points);
    assert_eq!(vtu.types.len(), n_cells);
    assert_eq!(vtu.offsets.len(), n_cells);
    vtu
}

fn certificate(d: &Diagram) -> Certificate {
    certify(d, &CertifyOptions::default().max_depth(8))
}

/// An image as read back from a `.vti`: its extent, origin, spacing and cell fields.
struct Vti {
    extent: [i64; 6],
    origin: [f64; 3],
    spacing: [f64; 3],
    cell_ints: HashMap<String, (String, Vec<i64>)>,
}

fn numbers<T: std::str::FromStr>(text: &str) -> Vec<T>
where
    T::Err: std::fmt::Debug,
{
    text.split_whitespace().map(|w| w.parse().unwrap()).collect()
}

fn read_vti(bytes: &[u8]) -> Vti {
    let text = std::str::from_utf8(bytes).expect("utf-8");
    let all = xml::elements(text);
    let root = &all[0];
    assert_eq!(root.name, "VTKFile");
    assert_eq!(root.attr("type"), Some("ImageData"));
    assert_eq!(root.attr("byte_order"), Some("LittleEndian"));
    assert_eq!(root.attr("header_type"), Some("UInt64"));
    let image = all.iter().find(|e| e.name == "ImageData").expect("an ImageData");
    let piece = all.iter().find(|e| e.name == "Piece").expect("a Piece");
    assert_eq!(piece.attr("Extent"), image.attr("WholeExtent"));
    let extent: Vec<i64> = numbers(image.attr("WholeExtent").unwrap());
    let origin: Vec<f64> = numbers(image.attr("Origin").unwrap());
    let spacing: Vec<f64> = numbers(image.attr("Spacing").unwrap());
    let cells = ((extent[1] - extent[0]) * (extent[3] - extent[2])) as usize;
    let mut cell_ints = HashMap::new();
    for e in all.iter().filter(|e| e.name == "DataArray") {
        assert_eq!(all[e.parent.unwrap()].name, "CellData");
        let Values::Int(v) = decode_array(e) else {
            panic!("integer cell fields only")
        };
        assert_eq!(v.len(), cells);
        cell_ints.insert(
            e.attr("Name").unwrap().to_string(),
            (e.attr("type").unwrap().to_string(), v),
        );
    }
    Vti {
        extent: extent.try_into().unwrap(),
        origin: origin.try_into().unwrap(),
        spacing: spacing.try_into().unwrap(),
        cell_ints,
    }
}

/// Every cell of the image has the owner and tie flag that `nearest_sites` gives at the
/// pixel centre, cells numbered with x fastest and y upwards; the cell's box (from the
/// origin and spacing) holds the pixel centre. Returns the number of ties.
fn check_image(d: &Diagram, raster: &Raster, vti: &Vti) -> usize {
    let (w, h) = (raster.width(), raster.height());
    assert_eq!(vti.extent, [0, w as i64, 0, h as i64, 0, 0]);
    let lo = d.domain().min();
    assert_eq!(vti.origin, [lo[0], lo[1], 0.0]);
    let (owner, tied) = (&vti.cell_ints["owner"], &vti.cell_ints["tied"]);
    assert_eq!((owner.0.as_str(), tied.0.as_str()), ("Int32", "UInt8"));
    let mut ties = 0;
    for j in 0..h {
        for i in 0..w {
            let k = j * w + i;
            let centre = raster.pixel_centre(i, h - 1 - j);
            for (c, index) in [(0, i), (1, j)] {
                let x0 = vti.origin[c] + vti.spacing[c] * index as f64;
                let x1 = vti.origin[c] + vti.spacing[c] * (index + 1) as f64;
                let slack = 1e-12 * vti.spacing[c];
                assert!(x0 - slack <= centre[c] && centre[c] <= x1 + slack, "cell {k}");
            }
            let nearest = d.nearest_sites(centre).unwrap();
            assert_eq!(owner.1[k], nearest[0] as i64, "cell {k}");
            assert_eq!(tied.1[k], i64::from(nearest.len() > 1), "cell {k}");
            ties += usize::from(nearest.len() > 1);
        }
    }
    ties
}

fn check_sites(d: &Diagram, vtu: &Vtu) {
    let (kind, site) = (vtu.cell_int("kind"), vtu.cell_int("site"));
    for (v, s) in d.sites().iter().enumerate() {
        assert_eq!((kind[v], vtu.types[v], site[v]), (1, VTK_VERTEX, v as i64));
        let p = vtu.vertices(v)[0] as usize;
        assert_eq!(vtu.points[p], [s[0], s[1], 0.0]);
        assert_eq!(vtu.point_ints["site"][p], v as i64);
        assert_eq!(vtu.cell_point(v), *s);
    }
}

#[test]
fn crossing_vtu_reads_back_with_the_sites_and_the_evidence() {
    let d = read_input(common::example("crossing_ls.json")).unwrap().diagram;
    let mut c = certificate(&d);
    assert_eq!(c.verdict, Verdict::Orphans);
    c.undecided.push([[0.1, 0.2], [0.3, 0.25]]);
    let vtu = read_vtu(&vtu_bytes(&d, Some(&c)).unwrap());
    let n = d.sites().len();
    assert_eq!(vtu.cells(), n + c.orphans.len() + c.witnesses.len() + c.undecided.len());
    assert!(!vtu.cell_ints.contains_key("owner"), "the raster is in the .vti");
    check_sites(&d, &vtu);
    let kind = vtu.cell_int("kind");
    let count = |k: i64| kind.iter().filter(|&&x| x == k).count();
    assert_eq!(count(2), c.orphans.len());
    assert_eq!(count(3), c.witnesses.len());
    assert_eq!(count(4), c.undecided.len());
    let (site, competitor) = (vtu.cell_int("site"), vtu.cell_int("competitor"));
    let orphans: Vec<usize> = (0..vtu.cells()).filter(|&k| kind[k] == 2).collect();
    for (o, &k) in c.orphans.iter().zip(&orphans) {
        assert_eq!((vtu.types[k], site[k]), (VTK_VERTEX, o.site as i64));
        let p = vtu.vertices(k)[0] as usize;
        assert_eq!(vtu.points[p], [o.point[0], o.point[1], 0.0]);
        assert_eq!(vtu.point_ints["site"][p], o.site as i64);
        assert!(d.nearest_sites(o.point).unwrap().contains(&o.site));
    }
    let witnesses: Vec<usize> = (0..vtu.cells()).filter(|&k| kind[k] == 3).collect();
    for (w, &k) in c.witnesses.iter().zip(&witnesses) {
        assert_eq!(vtu.types[k], VTK_LINE);
        assert_eq!((site[k], competitor[k]), (w.site as i64, w.competitor as i64));
        let ends: Vec<[f64; 3]> = vtu.vertices(k).iter().map(|&i| vtu.points[i as usize]).collect();
        let s = d.sites()[w.site];
        assert_eq!(ends, vec![[s[0], s[1], 0.0], [w.point[0], w.point[1], 0.0]]);
        assert_eq!(vtu.cell_point(k), w.violating_point(s));
    }
    let k = (0..vtu.cells()).find(|&k| kind[k] == 4).unwrap();
    assert_eq!(vtu.types[k], VTK_QUAD);
    let corners: Vec<[f64; 3]> = vtu.vertices(k).iter().map(|&i| vtu.points[i as usize]).collect();
    assert_eq!(
        corners,
        vec![[0.1, 0.2, 0.0], [0.3, 0.2, 0.0], [0.3, 0.25, 0.0], [0.1, 0.25, 0.0]]
    );
}

#[test]
fn the_vti_round_trips_with_the_exact_owners_and_is_small() {
    for (name, w, h) in [("uniform.json", 80, 80), ("crossing_ls.json", 61, 47)] {
        let d = read_input(common::example(name)).unwrap().diagram;
        let raster = Raster::new(&d, w, h).unwrap();
        let vti = read_vti(&vti_bytes(&raster));
        check_image(&d, &raster, &vti);
    }
    // 300 x 300: the former .vtu of one quad per pixel took 16,467,809 bytes
    let d = read_input(common::example("crossing_ls.json")).unwrap().diagram;
    let raster = Raster::new(&d, 300, 300).unwrap();
    let bytes = vti_bytes(&raster);
    assert!(bytes.len() < 700_000, "{} bytes", bytes.len());
    let vti = read_vti(&bytes);
    assert_eq!(check_image(&d, &raster, &vti), raster.tie_count());
}

#[test]
fn uniform_vtu_holds_the_sites() {
    let d = read_input(common::example("uniform.json")).unwrap().diagram;
    let vtu = read_vtu(&vtu_bytes(&d, None).unwrap());
    assert_eq!(vtu.cells(), d.sites().len());
    check_sites(&d, &vtu);
    assert!(vtu.cell_int("competitor").iter().all(|&x| x == -1));
}

#[test]
fn exact_ties_have_the_smallest_owner_and_the_tied_flag() {
    let d = Diagram::new(
        Distance::LabelleShewchuk,
        Domain::unit(),
        vec![[0.75, 0.5], [0.25, 0.5]],
        MetricField::Uniform(Tensor::identity()),
    )
    .unwrap();
    let raster = Raster::new(&d, 7, 4).unwrap();
    let vti = read_vti(&vti_bytes(&raster));
    assert_eq!(check_image(&d, &raster, &vti), 4);
    let (owner, tied) = (&vti.cell_ints["owner"].1, &vti.cell_ints["tied"].1);
    for row in 0..4 {
        let k = row * 7 + 3;
        assert_eq!((owner[k], tied[k]), (0, 1));
        assert_eq!((owner[k - 1], tied[k - 1]), (1, 0));
        assert_eq!((owner[k + 1], tied[k + 1]), (0, 0));
    }
}

#[test]
fn writers_write_the_same_bytes_and_reject_foreign_certificates() {
    let d = read_input(common::example("crossing_ls.json")).unwrap().diagram;
    let raster = Raster::new(&d, 10, 10).unwrap();
    let c = certificate(&d);
    let dir = common::temp_dir();
    let path = dir.join("crossing.vtu");
    write_vtu(&path, &d, Some(&c)).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), vtu_bytes(&d, Some(&c)).unwrap());
    let path = dir.join("crossing.vti");
    write_vti(&path, &raster).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), vti_bytes(&raster));
    let mut foreign = c.clone();
    foreign.witnesses[0].site = 5;
    assert_eq!(
        vtu_bytes(&d, Some(&foreign)).unwrap_err(),
        InputError::NoSuchSite { index: 5, count: 2 }
    );
    let e = write_vtu(dir.join("no-such-dir").join("x.vtu"), &d, None).unwrap_err();
    assert!(e.to_string().contains("cannot write"), "{e}");
    let e = write_vti(dir.join("no-such-dir").join("x.vti"), &raster).unwrap_err();
    assert!(e.to_string().contains("cannot write"), "{e}");
}

/// VTK's triangle.
const VTK_TRIANGLE: i64 = 5;

#[test]
fn a_triangle_mesh_with_fields_reads_back_bit_for_bit() {
    use orphanfree::io::{TriangleVtu, VtuError};
    use orphanfree::quality::measure_mmg;
    let vertices = [
        [0.0, 0.0],
        [1.0, 0.0],
        [0.1, 1.0 / 3.0],
        [1e-300, -2.5],
        [f64::MAX, 0.75],
    ];
    // the last triangle is clockwise
    let triangles = [[0, 1, 2], [0, 3, 1], [1, 4, 2], [2, 4, 0]];
    let metric: Vec<Tensor> = (0..5)
        .map(|i| Tensor::new(1.0 + i as f64, 0.1 * i as f64, 1.0 / 3.0).unwrap())
        .collect();
    let measured = measure_mmg(&metric, &vertices, &triangles).unwrap();
    let inverted: Vec<i64> = measured.inverted.iter().map(|&b| i64::from(b)).collect();
    assert_eq!(inverted, [0, 0, 0, 1]);
    let vtu = TriangleVtu::new(&vertices, &triangles)
        .point_tensors("metric", &metric)
        .cell_reals("quality", &measured.qualities)
        .cell_ints("inverted", &inverted);
    let dir = common::temp_dir();
    let path = dir.join("mesh.vtu");
    vtu.write(&path).unwrap();
    let back = read_vtu(&std::fs::read(&path).unwrap());
    assert_eq!(back.points.len(), 5);
    for (p, v) in back.points.iter().zip(&vertices) {
        assert_eq!(p.map(f64::to_bits), [v[0], v[1], 0.0].map(f64::to_bits));
    }
    assert_eq!(back.types, [VTK_TRIANGLE; 4]);
    for (k, t) in triangles.iter().enumerate() {
        assert_eq!(
            back.vertices(k),
            t.map(|i| i as i64),
            "triangle {k} keeps its corner order"
        );
    }
    let (comps, m) = &back.point_floats["metric"];
    assert_eq!(*comps, 3);
    let entries: Vec<u64> = metric.iter().flat_map(|t| t.entries()).map(f64::to_bits).collect();
    assert_eq!(
        m.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        entries,
        "m11 m12 m22 per vertex"
    );
    let q: Vec<u64> = back.cell_floats["quality"].iter().map(|x| x.to_bits()).collect();
    assert_eq!(q, measured.qualities.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    assert_eq!(back.cell_int("inverted"), inverted);

    // bad meshes and fields are named
    let bad = TriangleVtu::new(&vertices, &triangles)
        .cell_reals("quality", &[1.0])
        .to_bytes();
    assert_eq!(
        bad.unwrap_err(),
        VtuError::FieldLength {
            field: "quality".into(),
            attached_to: "triangles",
            expected: 4,
            found: 1
        }
    );
    let twice = TriangleVtu::new(&vertices, &triangles)
        .cell_reals("q", &measured.qualities)
        .cell_ints("q", &inverted);
    assert_eq!(
        twice.to_bytes().unwrap_err(),
        VtuError::DuplicateName { field: "q".into() }
    );
    let e = TriangleVtu::new(&vertices[..4], &triangles).write(&path).unwrap_err();
    assert_eq!(
        e.to_string(),
        "triangle 2 uses vertex 4, but there are 4 vertices (0-based)"
    );
    let short = TriangleVtu::new(&vertices, &triangles)
        .point_tensors("metric", &metric[..2])
        .to_bytes();
    assert_eq!(
        short.unwrap_err().to_string(),
        "field \"metric\" has 2 values for 5 vertices: expected one per vertex"
    );
}
