//! Metric fields: `Metric` and its four kinds, and Medit files.

use crate::arrays;
use crate::errors;
use orphanfree::io::medit::{read_metric, sol_at_points, write_mesh, write_sol, MeditMesh, MeditSol, SolLocation};
use orphanfree::{Mesh, MetricField, PiecewiseConstant as Pc, PiecewiseLinear as Pl, Tensor};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// A metric field over the plane: a symmetric positive definite tensor ``[a, b, c]``
/// (the matrix ``[[a, b], [b, c]]``) at every point. Build one of its kinds:
/// :class:`Uniform`, :class:`PerSite`, :class:`PiecewiseConstant`,
/// :class:`PiecewiseLinear`, or read one with :func:`read_medit`. Immutable.
#[pyclass(subclass, frozen, module = "orphanfree")]
pub struct Metric {
    pub field: Arc<MetricField>,
}

/// The tensors of `obj`, an array-like of shape `(rows, 3)`, validated (positive
/// definite, decided exactly), each named as the JSON reader names it.
fn tensors(obj: &Bound<'_, PyAny>, owner: &str, rows: &str) -> PyResult<Vec<Tensor>> {
    let entries = arrays::rows::<3>(obj, "tensors", rows)?;
    entries
        .iter()
        .enumerate()
        .map(|(i, &[a, b, c])| Tensor::named(a, b, c, || format!("tensors[{i}] ({owner} {i})")).map_err(errors::input))
        .collect()
}

impl Metric {
    fn new(field: MetricField) -> Metric {
        Metric { field: Arc::new(field) }
    }

    /// The metric as an object of its kind.
    pub fn object(py: Python<'_>, field: MetricField) -> PyResult<Py<PyAny>> {
        Metric::object_of(py, Arc::new(field))
    }

    /// The metric, shared, as an object of its kind.
    pub fn object_of(py: Python<'_>, field: Arc<MetricField>) -> PyResult<Py<PyAny>> {
        let kind = kind_name(&field);
        let base = PyClassInitializer::from(Metric { field });
        Ok(match kind {
            "uniform" => Py::new(py, base.add_subclass(Uniform))?.into_any(),
            "per_site" => Py::new(py, base.add_subclass(PerSite))?.into_any(),
            "piecewise_constant" => Py::new(py, base.add_subclass(PiecewiseConstant))?.into_any(),
            _ => Py::new(py, base.add_subclass(PiecewiseLinear))?.into_any(),
        })
    }

    /// The mesh's bounding box, for mesh fields.
    pub fn bounding_box(&self) -> Option<([f64; 2], [f64; 2])> {
        let mesh = self.field.mesh()?;
        let v = mesh.vertices();
        let mut lo = v[0];
        let mut hi = v[0];
        for p in v {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        Some((lo, hi))
    }
}

/// The kind's name.
fn kind_name(field: &MetricField) -> &'static str {
    match field {
        MetricField::Uniform(_) => "uniform",
        MetricField::PerSite(_) => "per_site",
        MetricField::PiecewiseConstant(_) => "piecewise_constant",
        MetricField::PiecewiseLinear(_) => "piecewise_linear",
    }
}

#[pymethods]
impl Metric {
    /// ``"uniform"``, ``"per_site"``, ``"piecewise_constant"`` or ``"piecewise_linear"``
    /// (the JSON input's ``metric.type``).
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(&self.field)
    }

    /// The tensors as given, ``(K, 3)`` float64 ``[a, b, c]``: one for a uniform field,
    /// one per site, per triangle or per vertex.
    #[getter]
    fn tensors<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let list: Vec<[f64; 3]> = match &*self.field {
            MetricField::Uniform(t) => vec![t.entries()],
            MetricField::PerSite(ts) => ts.iter().map(Tensor::entries).collect(),
            MetricField::PiecewiseConstant(f) => f.tensors().iter().map(Tensor::entries).collect(),
            MetricField::PiecewiseLinear(f) => f.tensors().iter().map(Tensor::entries).collect(),
        };
        arrays::from_rows(py, list)
    }

    /// The mesh's vertices, ``(V, 2)`` float64, or ``None`` for a field without a mesh.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray2<f64>>> {
        self.field.mesh().map(|m| arrays::from_rows(py, m.vertices().to_vec()))
    }

    /// The mesh's triangles, ``(T, 3)`` int64 vertex indices, each counter-clockwise (a
    /// triangle given clockwise is listed reoriented), or ``None`` without a mesh.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray2<i64>>> {
        self.field.mesh().map(|m| {
            let t: Vec<[usize; 3]> = (0..m.num_triangles()).map(|k| m.triangle(k)).collect();
            arrays::from_index_rows::<3, i64>(py, &t)
        })
    }

    /// The metric at each point, ``(M, 3)`` float64, as ``orphanfree net --medit``
    /// writes it: a piecewise-linear value rounded once per entry to the nearest
    /// float64, a piecewise-constant one from the lowest-numbered triangle whose closure
    /// holds the point. Not for a per-site field (``ValueError``), nor for points
    /// outside the mesh.
    fn tensors_at<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let points = arrays::rows::<2>(points, "points", "M")?;
        let field = self.field.clone();
        let sol = py.detach(|| sol_at_points(&field, &points)).map_err(errors::value)?;
        Ok(arrays::from_rows(
            py,
            sol.tensors().iter().map(Tensor::entries).collect(),
        ))
    }

    fn __repr__(&self) -> String {
        match &*self.field {
            MetricField::Uniform(t) => format!("Uniform({:?})", t.entries()),
            MetricField::PerSite(ts) => format!("PerSite(<{} tensors>)", ts.len()),
            MetricField::PiecewiseConstant(f) => format!(
                "PiecewiseConstant(<{} vertices, {} triangles>)",
                f.mesh().vertices().len(),
                f.mesh().num_triangles()
            ),
            MetricField::PiecewiseLinear(f) => format!(
                "PiecewiseLinear(<{} vertices, {} triangles>)",
                f.mesh().vertices().len(),
                f.mesh().num_triangles()
            ),
        }
    }
}

/// The same tensor everywhere: ``Uniform([a, b, c])``.
#[pyclass(extends = Metric, frozen, module = "orphanfree")]
pub struct Uniform;

#[pymethods]
impl Uniform {
    #[new]
    fn new(tensor: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let [a, b, c] = arrays::fixed::<3>(tensor, "tensor")?;
        let t = Tensor::named(a, b, c, || "tensor".into()).map_err(errors::input)?;
        Ok(PyClassInitializer::from(Metric::new(MetricField::Uniform(t))).add_subclass(Uniform))
    }
}

/// One tensor per site, ``PerSite(tensors)`` with ``tensors`` of shape ``(N, 3)``, in
/// the diagram's site order. Labelle/Shewchuk only (``distance="ls"``).
#[pyclass(extends = Metric, frozen, module = "orphanfree")]
pub struct PerSite;

#[pymethods]
impl PerSite {
    #[new]
    fn new(tensors: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let t = self::tensors(tensors, "site", "N")?;
        Ok(PyClassInitializer::from(Metric::new(MetricField::PerSite(t))).add_subclass(PerSite))
    }
}

/// One tensor per triangle of a mesh: ``PiecewiseConstant(vertices, triangles,
/// tensors)`` with shapes ``(V, 2)``, ``(T, 3)`` (0-based vertex indices, either
/// orientation) and ``(T, 3)``. The mesh must tile a convex region containing the
/// domain. On an edge or vertex shared by several triangles every adjacent tensor
/// applies (closed regions).
#[pyclass(extends = Metric, frozen, module = "orphanfree")]
pub struct PiecewiseConstant;

#[pymethods]
impl PiecewiseConstant {
    #[new]
    fn new(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
        tensors: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let tensors = self::tensors(tensors, "triangle", "T")?;
        let field = mesh_field(py, vertices, triangles, |m| {
            Pc::new(m, tensors).map(MetricField::PiecewiseConstant)
        })?;
        Ok(PyClassInitializer::from(Metric::new(field)).add_subclass(PiecewiseConstant))
    }
}

/// One tensor per vertex of a mesh, interpolated linearly (component-wise, barycentric)
/// on each triangle: ``PiecewiseLinear(vertices, triangles, tensors)`` with shapes
/// ``(V, 2)``, ``(T, 3)`` and ``(V, 3)``.
#[pyclass(extends = Metric, frozen, module = "orphanfree")]
pub struct PiecewiseLinear;

#[pymethods]
impl PiecewiseLinear {
    #[new]
    fn new(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
        tensors: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let tensors = self::tensors(tensors, "vertex", "V")?;
        let field = mesh_field(py, vertices, triangles, |m| {
            Pl::new(m, tensors).map(MetricField::PiecewiseLinear)
        })?;
        Ok(PyClassInitializer::from(Metric::new(field)).add_subclass(PiecewiseLinear))
    }
}

/// A mesh field from Python arrays: the mesh of ``vertices`` ``(V, 2)`` and
/// ``triangles`` ``(T, 3)``, then ``build`` on it, both with the interpreter released;
/// errors become Python exceptions naming the item.
fn mesh_field(
    py: Python<'_>,
    vertices: &Bound<'_, PyAny>,
    triangles: &Bound<'_, PyAny>,
    build: impl FnOnce(Mesh) -> Result<MetricField, orphanfree::InputError> + Send,
) -> PyResult<MetricField> {
    let v = arrays::rows::<2>(vertices, "vertices", "V")?;
    let tri = arrays::index_rows::<3>(triangles, "triangles", "T")?;
    py.detach(|| Mesh::new(v, tri).and_then(build)).map_err(errors::input)
}

/// The field of a Metric object.
pub fn field_of(metric: &Bound<'_, PyAny>) -> PyResult<Arc<MetricField>> {
    let m = metric.cast::<Metric>().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "metric: expected an orphanfree.Metric (Uniform, PerSite, PiecewiseConstant, PiecewiseLinear), got {}",
            metric
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_else(|_| "?".into())
        ))
    })?;
    Ok(m.get().field.clone())
}

/// Reads a metric from a Medit mesh and solution, ASCII (``.mesh``, ``.sol``) or binary
/// (``.meshb``, ``.solb``), as MMG, refine, Omega_h, tucanos and BAMG write them, or a
/// planar ``Dimension 3`` pair as gmsh and meshio write them.
///
/// ``SolAtVertices`` gives a :class:`PiecewiseLinear` field, ``SolAtTriangles`` a
/// :class:`PiecewiseConstant` one; a type-3 value is ``m11 m12 m22`` (``[a, b, c]``), a
/// type-1 size ``h`` is the tensor ``h^-2 I``. Errors name the file, the line or byte
/// offset and the keyword (``ValueError``; ``OSError`` when a file cannot be read).
#[pyfunction]
pub fn read_medit(py: Python<'_>, mesh: PathBuf, sol: PathBuf) -> PyResult<Py<PyAny>> {
    let (_, field) = py.detach(|| read_metric(&mesh, &sol)).map_err(errors::io)?;
    Metric::object(py, field)
}

/// The solution file beside a Medit mesh: ``.sol`` for ``.mesh``, ``.solb`` for
/// ``.meshb``.
pub fn sol_path(mesh: &std::path::Path) -> PathBuf {
    let binary = mesh
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("meshb"));
    mesh.with_extension(if binary { "solb" } else { "sol" })
}

/// Writes a Medit mesh and solution (binary when the name ends in ``.meshb`` /
/// ``.solb``, else ASCII; every number exactly, so files read back bit-identical).
///
/// - Without ``points``: ``metric`` must have a mesh; its vertices and triangles are
///   written to ``mesh`` and its tensors to ``sol`` (``SolAtVertices`` for a
///   piecewise-linear field, ``SolAtTriangles`` for a piecewise-constant one), so
///   ``read_medit(mesh, sol)`` gives the same field back.
/// - With ``points`` (``(N, 2)``) and optionally ``triangles`` (``(T, 3)``): those are
///   written as the mesh, and the metric at the points as ``SolAtVertices`` (see
///   :meth:`Metric.tensors_at`), as ``orphanfree net --medit`` does for a net.
///
/// ``sol`` defaults to ``mesh`` with the ending ``.sol`` (``.solb`` for ``.meshb``).
#[pyfunction]
#[pyo3(signature = (mesh, metric, sol = None, *, points = None, triangles = None))]
pub fn write_medit(
    py: Python<'_>,
    mesh: PathBuf,
    metric: &Bound<'_, PyAny>,
    sol: Option<PathBuf>,
    points: Option<&Bound<'_, PyAny>>,
    triangles: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let field = field_of(metric)?;
    let sol = sol.unwrap_or_else(|| sol_path(&mesh));
    let (medit, values) = match points {
        Some(points) => {
            let points = arrays::rows::<2>(points, "points", "N")?;
            let triangles = match triangles {
                Some(t) => arrays::index_rows::<3>(t, "triangles", "T")?,
                None => Vec::new(),
            };
            let values = sol_at_points(&field, &points).map_err(errors::value)?;
            (MeditMesh::new(points, triangles).map_err(errors::value)?, values)
        }
        None => {
            if triangles.is_some() {
                return Err(errors::value("triangles: given without points"));
            }
            let Some(m) = field.mesh() else {
                return Err(errors::value(format!(
                    "metric: a {} field has no mesh to write; give points= to write the metric at them",
                    kind_name(&field)
                )));
            };
            let values = match &*field {
                MetricField::PiecewiseLinear(f) => MeditSol::from_tensors(SolLocation::Vertices, f.tensors().to_vec()),
                MetricField::PiecewiseConstant(f) => {
                    MeditSol::from_tensors(SolLocation::Triangles, f.tensors().to_vec())
                }
                _ => unreachable!("only mesh fields have a mesh"),
            };
            (MeditMesh::from_mesh(m), values)
        }
    };
    py.detach(|| write_mesh(&mesh, &medit).and_then(|()| write_sol(&sol, &values)))
        .map_err(errors::io)
}
