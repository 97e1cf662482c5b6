//! Small diagrams in the unit square (shared by the `walk` and `certify` targets):
//! 2 to 8 sites, often on a lattice, a few ulps apart or at midpoints; every metric kind
//! on a fixed 2 x 2 grid mesh; samples that hit sites, bisectors and mesh edges.

use crate::num::{pow2, ulps, ShapeSpec, TensorRange};
use crate::{lit2, lit_points, lit_tensor};
use arbitrary::Arbitrary;
use orphanfree::{Diagram, Distance, Domain, Mesh, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor};
use std::fmt;

/// The tensors of a diagram: diagonal entries in `[2^-4, 2^5)`, times `2^e` with `|e| <= 30`.
pub const RANGE: TensorRange = TensorRange {
    shape_exp: 4,
    scale_exp: 30,
};

/// The same 2 x 2 grid mesh of the unit square as `grid_mesh(2)` in
/// `tests/common/build.rs`: 9 vertices, 8 triangles.
pub fn grid_mesh_2x2() -> Mesh {
    let k = 2;
    let mut vertices = Vec::new();
    for j in 0..=k {
        for i in 0..=k {
            vertices.push([i as f64 / k as f64, j as f64 / k as f64]);
        }
    }
    let id = |i: usize, j: usize| j * (k + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..k {
        for i in 0..k {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(vertices, triangles).expect("the 2 x 2 grid mesh is valid")
}

/// The distance kind.
#[derive(Arbitrary, Clone, Copy, Debug, PartialEq)]
pub enum DistanceSpec {
    /// Labelle/Shewchuk.
    Ls,
    /// Du/Wang.
    Dw,
}

/// The metric kind (tensors come from [`DiagramSpec::tensors`]).
#[derive(Arbitrary, Clone, Copy, Debug, PartialEq)]
pub enum MetricSpec {
    /// `tensors[0]` everywhere.
    Uniform,
    /// `tensors[i]` at site `i` (Labelle/Shewchuk only; Du/Wang is rejected and skipped).
    PerSite,
    /// `tensors[t]` on triangle `t` of the grid mesh.
    PiecewiseConstant,
    /// `tensors[i]` at vertex `i` of the grid mesh.
    PiecewiseLinear,
}

/// How a site or a sample is placed in the unit square.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum PlaceSpec {
    /// `(i, j) / 16`, `i, j` modulo 17 (ties with mesh lines and with each other).
    Lattice(u8, u8),
    /// `(x, y) / 2^32`.
    Unit(u32, u32),
    /// An earlier point (site or sample) moved `dx`, `dy` ulps, clamped to the square.
    Near {
        /// Which earlier point.
        of: u8,
        /// Ulps in x.
        dx: i8,
        /// Ulps in y.
        dy: i8,
    },
    /// The midpoint of two sites (on their bisector under a shared tensor, when exact).
    Midpoint(u8, u8),
    /// On a mesh edge line: `x = 1/2`, `y = 1/2`, or a diagonal `x - y in {-1/2, 0, 1/2}`,
    /// at position `s / 2^32` along it.
    OnEdge {
        /// Which line.
        line: u8,
        /// Where on it.
        s: u32,
    },
}

impl PlaceSpec {
    /// The point, given the sites placed so far and earlier points (sites then samples).
    fn place(self, sites: &[[f64; 2]], earlier: &[[f64; 2]]) -> [f64; 2] {
        let pick = |list: &[[f64; 2]], k: u8| {
            if list.is_empty() {
                [0.5, 0.5]
            } else {
                list[k as usize % list.len()]
            }
        };
        let unit = |x: f64| x.clamp(0.0, 1.0);
        match self {
            PlaceSpec::Lattice(i, j) => [(i % 17) as f64 / 16.0, (j % 17) as f64 / 16.0],
            PlaceSpec::Unit(x, y) => [x as f64 * pow2(-32), y as f64 * pow2(-32)],
            PlaceSpec::Near { of, dx, dy } => {
                let o = pick(earlier, of);
                [unit(ulps(o[0], dx as i32)), unit(ulps(o[1], dy as i32))]
            }
            PlaceSpec::Midpoint(a, b) => {
                let (a, b) = (pick(sites, a), pick(sites, b));
                [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
            }
            PlaceSpec::OnEdge { line, s } => {
                // s / 2^33 in [0, 1/2): exact sums with 1/2
                let h = s as f64 * pow2(-33);
                match line % 5 {
                    0 => [0.5, 2.0 * h],
                    1 => [2.0 * h, 0.5],
                    2 => [2.0 * h, 2.0 * h],
                    3 => [h + 0.5, h],
                    _ => [h, h + 0.5],
                }
            }
        }
    }
}

/// A small diagram.
#[derive(Arbitrary, Clone, Debug)]
pub struct DiagramSpec {
    /// The distance kind.
    pub distance: DistanceSpec,
    /// The metric kind.
    pub metric: MetricSpec,
    /// `2 + count % 7` sites are used.
    pub count: u8,
    /// The site specifications (duplicates are dropped).
    pub sites: [PlaceSpec; 8],
    /// Tensors by site, triangle or vertex, as the metric needs.
    pub tensors: [ShapeSpec; 9],
}

/// A resolved diagram: its parts as plain values (what the `Debug` output prints) and
/// the validated [`Diagram`].
#[derive(Clone, Debug)]
pub struct Resolved {
    /// The distance kind.
    pub distance: Distance,
    /// The metric kind.
    pub metric: MetricSpec,
    /// The sites.
    pub sites: Vec<[f64; 2]>,
    /// The tensors the metric uses.
    pub tensors: Vec<Tensor>,
    /// The diagram.
    pub diagram: Diagram,
}

/// Why a specification was skipped.
#[derive(Clone, Debug)]
pub enum Skipped {
    /// A tensor is not positive definite.
    Tensor(usize, [f64; 3]),
    /// `Diagram::new` rejected the input (a per-site metric with Du/Wang, an LS site on
    /// a tensor jump, a coordinate out of the mesh range, ...).
    Diagram {
        /// The sites.
        sites: Vec<[f64; 2]>,
        /// The error.
        error: String,
    },
}

impl DiagramSpec {
    /// The sites, duplicates dropped.
    pub fn sites(&self) -> Vec<[f64; 2]> {
        let n = 2 + self.count as usize % 7;
        let mut sites: Vec<[f64; 2]> = Vec::new();
        for spec in &self.sites[..n] {
            let s = spec.place(&sites, &sites);
            let key = |p: &[f64; 2]| ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits());
            if !sites.iter().any(|t| key(t) == key(&s)) {
                sites.push(s);
            }
        }
        sites
    }

    /// Builds the diagram.
    pub fn resolve(&self) -> Result<Resolved, Skipped> {
        let sites = self.sites();
        let needed = match self.metric {
            MetricSpec::Uniform => 1,
            MetricSpec::PerSite => sites.len(),
            MetricSpec::PiecewiseConstant => 8,
            MetricSpec::PiecewiseLinear => 9,
        };
        let mut tensors = Vec::new();
        for (k, spec) in self.tensors[..needed].iter().enumerate() {
            tensors.push(spec.tensor(RANGE).ok_or(Skipped::Tensor(k, spec.entries(RANGE)))?);
        }
        let metric = build_metric(self.metric, &tensors);
        let distance = match self.distance {
            DistanceSpec::Ls => Distance::LabelleShewchuk,
            DistanceSpec::Dw => Distance::DuWang,
        };
        match Diagram::new(distance, Domain::unit(), sites.clone(), metric) {
            Ok(diagram) => Ok(Resolved {
                distance,
                metric: self.metric,
                sites,
                tensors,
                diagram,
            }),
            Err(e) => Err(Skipped::Diagram {
                sites,
                error: e.to_string(),
            }),
        }
    }
}

/// The metric field of a kind with these tensors (by site, triangle or vertex of the grid mesh).
pub(crate) fn build_metric(kind: MetricSpec, tensors: &[Tensor]) -> MetricField {
    let mesh = grid_mesh_2x2;
    let bug = "the tensor count matches the grid mesh";
    match kind {
        MetricSpec::Uniform => MetricField::Uniform(tensors[0]),
        MetricSpec::PerSite => MetricField::PerSite(tensors.to_vec()),
        MetricSpec::PiecewiseConstant => {
            MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh(), tensors.to_vec()).expect(bug))
        }
        MetricSpec::PiecewiseLinear => {
            MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh(), tensors.to_vec()).expect(bug))
        }
    }
}

impl Resolved {
    /// `let diagram = Diagram::new(...).unwrap();` as Rust.
    pub fn rust(&self) -> String {
        let tensors: Vec<String> = self.tensors.iter().map(lit_tensor).collect();
        let list = format!("vec![\n        {},\n    ]", tensors.join(",\n        "));
        let metric = match self.metric {
            MetricSpec::Uniform => format!("MetricField::Uniform({})", tensors[0]),
            MetricSpec::PerSite => format!("MetricField::PerSite({list})"),
            MetricSpec::PiecewiseConstant => {
                format!("MetricField::PiecewiseConstant(PiecewiseConstant::new(grid_mesh(2), {list}).unwrap())")
            }
            MetricSpec::PiecewiseLinear => {
                format!("MetricField::PiecewiseLinear(PiecewiseLinear::new(grid_mesh(2), {list}).unwrap())")
            }
        };
        let sites: Vec<String> = self.sites.iter().map(|&p| lit2(p)).collect();
        format!(
            "// grid_mesh(2) as in tests/diagram.rs (orphanfree_fuzz::diagram::grid_mesh_2x2)\n\
             let diagram = Diagram::new(\n    Distance::{:?},\n    Domain::unit(),\n    vec![{}],\n    {metric},\n)\n.unwrap();",
            self.distance,
            sites.join(", ")
        )
    }
}

/// Writes a diagram spec, its samples and the call `check(&diagram, &samples, uniform)`
/// as Rust, or why it is skipped.
pub fn write_rust(f: &mut fmt::Formatter<'_>, spec: &DiagramSpec, samples: &[[f64; 2]], check: &str) -> fmt::Result {
    match spec.resolve() {
        Ok(r) => {
            writeln!(f, "{}", r.rust())?;
            writeln!(f, "let samples: Vec<[f64; 2]> = {};", lit_points(samples))?;
            let uniform = r.metric == MetricSpec::Uniform;
            writeln!(f, "{check}(&diagram, &samples, {uniform});")
        }
        Err(e) => write!(f, "// skipped: {e:?}\n// spec: {spec:?}"),
    }
}

impl DiagramSpec {
    /// The samples of `specs` (the first `max`), placed like sites, relative to the
    /// sites and earlier samples. With a mesh metric, coordinates below
    /// `orphanfree::metric::MIN_MESH_COORDINATE` in magnitude are rejected by the library
    /// (documented), so they are flushed to 0 as the library flushes its own points.
    pub fn samples(&self, specs: &[PlaceSpec], max: usize) -> Vec<[f64; 2]> {
        let sites = self.sites();
        let mesh = matches!(self.metric, MetricSpec::PiecewiseConstant | MetricSpec::PiecewiseLinear);
        let mut all: Vec<[f64; 2]> = sites.clone();
        for spec in specs.iter().take(max) {
            let p = spec.place(&sites, &all);
            all.push(if mesh {
                orphanfree::metric::flush_to_mesh_range(p)
            } else {
                p
            });
        }
        all.split_off(sites.len())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn mesh_min_is_spades_limit() {
        let mesh_min = orphanfree::metric::MIN_MESH_COORDINATE;
        assert_eq!(mesh_min, 2f64.powi(-142));
        assert!(orphanfree::Diagram::new(
            orphanfree::Distance::DuWang,
            orphanfree::Domain::unit(),
            vec![[mesh_min, 0.5]],
            orphanfree::MetricField::PiecewiseConstant(
                orphanfree::PiecewiseConstant::new(super::grid_mesh_2x2(), vec![orphanfree::Tensor::identity(); 8])
                    .unwrap()
            ),
        )
        .is_ok());
    }
}
