//! The interval model of the metric that the certificate's enclosures use, and what
//! every cell test reads ([`Enclosures`]).

use super::cell::Cell;
use super::linear::{LinearModel, Local};
use crate::arith::{Interval, Scalar};
use crate::diagram::{Diagram, Distance};
use crate::metric::{MetricField, ScaledTensor, TensorSource};

/// The interval tensors the enclosures use.
pub(crate) enum Model {
    /// One tensor per site (Labelle/Shewchuk).
    PerSite(Vec<[Interval; 3]>),
    /// One tensor for every site and point (uniform Du/Wang).
    Shared([Interval; 3]),
    /// The metric at the point, piecewise linear (Du/Wang): the radial criterion is
    /// checked in every cell.
    Linear(LinearModel),
    /// The metric at the point, piecewise constant (Du/Wang), as a linear model with
    /// constant elements: inside elements nothing is to prove, and [`super::jumps`]
    /// checks the element boundaries.
    Constant(LinearModel),
}

impl Model {
    /// The interval tensor of site `s` (models with one tensor per site, or one shared).
    pub fn tensor(&self, s: usize) -> &[Interval; 3] {
        match self {
            Model::PerSite(ts) => &ts[s],
            Model::Shared(t) => t,
            Model::Linear(_) | Model::Constant(_) => {
                unreachable!("mesh models have no tensor per site: this is a bug in orphanfree")
            }
        }
    }
}

/// A rigorous lower bound of the smallest eigenvalue of the positive definite tensors
/// `[a, b, c]` enclosed by `t`: `lambda_min = det / lambda_max >= det / trace`, computed
/// as `(a / trace) c - (b / trace) b` so that it does not overflow for huge entries, and
/// rounded outwards (0 when the enclosure does not bound it away from 0). Unlike
/// `metric::lambda_min_lower` (one input tensor, exact determinant, which saturates at
/// `f64::MAX` for entries near `1e300`) it takes the model's interval tensors, which
/// may be interpolated.
pub(super) fn enclosed_lambda_min_lower(t: &[Interval; 3]) -> f64 {
    let trace = t[0].add(&t[2]);
    // a NaN end fails the comparison too
    if trace.lo().is_nan() || trace.lo() <= 0.0 {
        return 0.0;
    }
    let bound = t[0]
        .div_positive(&trace)
        .mul(&t[2])
        .sub(&t[1].div_positive(&trace).mul(&t[1]));
    bound.lo().max(0.0)
}

/// `n / den` as intervals.
fn divided(t: ScaledTensor<Interval>) -> [Interval; 3] {
    match t.den {
        None => t.n,
        Some(d) => t.n.map(|x| x.div_positive(&d)),
    }
}

/// The interval model of the metric that the enclosures use.
fn model(diagram: &Diagram) -> Model {
    match (diagram.distance(), diagram.metric()) {
        (Distance::LabelleShewchuk, _) => Model::PerSite(
            (0..diagram.sites().len())
                .map(|s| divided(diagram.site_tensor(s).source.lift::<Interval>()))
                .collect(),
        ),
        (Distance::DuWang, MetricField::Uniform(t)) => Model::Shared(t.lift()),
        (Distance::DuWang, MetricField::PiecewiseLinear(f)) => {
            Model::Linear(LinearModel::new(f, diagram.domain().min(), diagram.domain().max()))
        }
        (Distance::DuWang, MetricField::PiecewiseConstant(f)) => {
            Model::Constant(LinearModel::constant(f, diagram.domain().min(), diagram.domain().max()))
        }
        (Distance::DuWang, MetricField::PerSite(_)) => {
            unreachable!("per-site metrics are rejected for Du/Wang: this is a bug in orphanfree")
        }
    }
}

/// Which sites share one tensor (for the shortcut of the pair test, `Enclosures::pair`).
#[derive(Clone, Copy, Debug)]
pub(crate) enum TensorClass {
    /// A plain input tensor, numbered by its value: equal numbers, identical tensors.
    Plain(u32),
    /// An interpolated tensor, never treated as shared.
    Interpolated,
}

impl TensorClass {
    /// Whether both sites are known to have the same tensor.
    pub fn same(self, other: TensorClass) -> bool {
        matches!((self, other), (TensorClass::Plain(a), TensorClass::Plain(b)) if a == b)
    }
}

/// Equal classes mean identical plain tensors (Labelle/Shewchuk site tensors, or the one
/// tensor of a uniform Du/Wang metric); interpolated tensors get classes of their own.
fn tensor_classes(diagram: &Diagram) -> Vec<TensorClass> {
    let n = diagram.sites().len();
    if diagram.distance() == Distance::DuWang {
        return vec![TensorClass::Plain(0); n];
    }
    let mut seen: std::collections::HashMap<[u64; 3], u32> = std::collections::HashMap::new();
    (0..n)
        .map(|s| match &diagram.site_tensor(s).source {
            TensorSource::Plain(t) => {
                let key = t.entries().map(|x| (x + 0.0).to_bits());
                let next = seen.len() as u32;
                TensorClass::Plain(*seen.entry(key).or_insert(next))
            }
            TensorSource::Interpolated { .. } => TensorClass::Interpolated,
        })
        .collect()
}

/// The diagram worked on and its enclosures: what the candidate, pair and cover tests
/// of every cell read.
pub(crate) struct Enclosures<'a> {
    /// The diagram worked on (the input rescaled, see [`super::probe::Probe`]).
    pub diagram: &'a Diagram,
    /// The interval tensors.
    pub model: Model,
    /// A rigorous lower bound of `lambda_min` over every tensor the distances use.
    pub lambda_lo: f64,
    /// Per site, a rigorous lower bound of `lambda_min` of the tensor its distance uses
    /// (Labelle/Shewchuk: the site's own, at least `lambda_lo`); empty under Du/Wang,
    /// where every distance at a point uses the point's tensor.
    pub site_lambda_lo: Vec<f64>,
    /// Sites with the same class have the same (plain, input) tensor.
    pub tensor_class: Vec<TensorClass>,
}

impl<'a> Enclosures<'a> {
    /// The enclosures of `diagram`.
    pub fn new(diagram: &'a Diagram) -> Self {
        let lambda_lo = match diagram.distance() {
            Distance::LabelleShewchuk => diagram.site_lambda_lo(),
            Distance::DuWang => diagram.field_eigenvalue_bounds().0,
        };
        let model = model(diagram);
        let site_lambda_lo = match &model {
            Model::PerSite(ts) => ts.iter().map(|t| enclosed_lambda_min_lower(t).max(lambda_lo)).collect(),
            _ => Vec::new(),
        };
        Enclosures {
            diagram,
            model,
            lambda_lo,
            site_lambda_lo,
            tensor_class: tensor_classes(diagram),
        }
    }

    /// The position of site `s`.
    pub fn site(&self, s: usize) -> [f64; 2] {
        self.diagram.sites()[s]
    }

    /// The metric under each triangle meeting the cell (piecewise-linear models only).
    pub fn local(&self, cell: &Cell) -> Local {
        match &self.model {
            Model::Linear(m) | Model::Constant(m) => m.local(cell.lo, cell.hi, cell.centre().0),
            _ => Local::none(),
        }
    }
}
