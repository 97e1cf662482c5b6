//! Small constructors shared by the tests: tensors, grid meshes, diagrams on the unit
//! square, the known cases of the mathematics that several layers check, and diagrams of
//! every metric kind from a list of tensors.

use orphanfree::{
    Diagram, Distance, Domain, InputError, Mesh, MetricField, PiecewiseConstant, PiecewiseLinear, Tensor,
};

/// A tensor that must be valid.
pub fn t(a: f64, b: f64, c: f64) -> Tensor {
    Tensor::new(a, b, c).unwrap()
}

/// The tensor with eigenvalue `l1` along the axis at angle `theta` and `l2` across it.
pub fn rotated(l1: f64, l2: f64, theta: f64) -> Tensor {
    let (c, s) = (theta.cos(), theta.sin());
    t(l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c)
}

/// The entrywise convex combination `(1 - s) a + s b`, `s` in `[0, 1]` (positive definite
/// with `a` and `b`).
pub fn between(a: &Tensor, b: &Tensor, s: f64) -> Tensor {
    let ([a0, a1, a2], [b0, b1, b2]) = (a.entries(), b.entries());
    t(a0 + s * (b0 - a0), a1 + s * (b1 - a1), a2 + s * (b2 - a2))
}

/// A regular (k+1) x (k+1) vertex grid on the unit square, two triangles per cell.
pub fn grid_mesh(k: usize) -> Mesh {
    Mesh::grid([0.0, 0.0], [1.0, 1.0], k, k).unwrap()
}

/// A valid diagram on the unit square.
pub fn unit_diagram(distance: Distance, sites: Vec<[f64; 2]>, metric: MetricField) -> Diagram {
    Diagram::new(distance, Domain::unit(), sites, metric).unwrap()
}

/// Crossing anisotropy under Labelle/Shewchuk: `diag(1, 50)` at `(0.45, 0.5)` and
/// `diag(50, 1)` at `(0.55, 0.5)`. `g_vw = 50 (x - .55)^2 - (x - .45)^2 - 49 (y - .5)^2`:
/// `R_w` is a band between the branches of a hyperbola, and the part of `R_v` right of
/// the band is cut off from `v`.
pub fn crossing_pair() -> Diagram {
    let metric = MetricField::PerSite(vec![t(1.0, 0.0, 50.0), t(50.0, 0.0, 1.0)]);
    unit_diagram(Distance::LabelleShewchuk, vec![[0.45, 0.5], [0.55, 0.5]], metric)
}

/// Du/Wang, piecewise constant: left of `x = 1/2` isotropic, right of it horizontal
/// offsets cost 400 times more. Sites on the right own thin strips just left of the jump,
/// reached through the cheap vertical direction and cut off from them.
pub fn strong_jump() -> Diagram {
    let vertices = vec![[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 1.0], [1.0, 1.0]];
    let triangles = vec![[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]];
    let mesh = Mesh::new(vertices, triangles).unwrap();
    let tensors = vec![
        t(1.0, 0.0, 1.0),
        t(1.0, 0.0, 1.0),
        t(400.0, 0.0, 1.0),
        t(400.0, 0.0, 1.0),
    ];
    let metric = MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, tensors).unwrap());
    let sites = vec![[0.45, 0.5], [0.75, 0.2], [0.75, 0.8], [0.2, 0.5]];
    unit_diagram(Distance::DuWang, sites, metric)
}

/// The kinds of metric field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Uniform,
    PerSite,
    Constant,
    Linear,
}

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 4] = [Kind::Uniform, Kind::PerSite, Kind::Constant, Kind::Linear];

    /// Whether the kind is valid with the distance (per-site tensors are Labelle/Shewchuk
    /// only).
    pub fn allows(self, distance: Distance) -> bool {
        self != Kind::PerSite || distance == Distance::LabelleShewchuk
    }
}

/// A field of the given kind on `mesh` (ignored for uniform and per-site fields) for
/// `sites` sites, its tensors taken from `tensors` in turn.
pub fn field(kind: Kind, mesh: Mesh, sites: usize, tensors: &[Tensor]) -> Result<MetricField, InputError> {
    let pick = |i: usize| tensors[i % tensors.len()];
    Ok(match kind {
        Kind::Uniform => MetricField::Uniform(pick(0)),
        Kind::PerSite => MetricField::PerSite((0..sites).map(pick).collect()),
        Kind::Constant => {
            let n = mesh.num_triangles();
            MetricField::PiecewiseConstant(PiecewiseConstant::new(mesh, (0..n).map(pick).collect())?)
        }
        Kind::Linear => {
            let n = mesh.vertices().len();
            MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, (0..n).map(pick).collect())?)
        }
    })
}

/// A diagram on the unit square with a field of the given kind on the 2 x 2 grid mesh.
/// Invalid combinations (per-site with Du/Wang, a Labelle/Shewchuk site on a tensor
/// jump) are errors.
pub fn build(kind: Kind, distance: Distance, sites: Vec<[f64; 2]>, tensors: &[Tensor]) -> Result<Diagram, InputError> {
    let metric = field(kind, grid_mesh(2), sites.len(), tensors)?;
    Diagram::new(distance, Domain::unit(), sites, metric)
}
