//! The dual triangulation with proofs (`dual`, `Dual`), the mesher (`mesh`,
//! `MeshResult`), and writing a triangulation of the sites (Medit, VTK, JSON, meshio).

use crate::arrays;
use crate::certificate::{options, Certificate};
use crate::diagram::{distance_of, domain_of, Diagram};
use crate::errors;
use crate::metric::{field_of, sol_path};
use numpy::PyArray2;
use orphanfree::dual::{DualOptions, DualVerdict};
use orphanfree::io::dual::evidence_flags;
use orphanfree::io::medit::{sol_at_points, write_mesh, write_sol, MeditMesh};
use orphanfree::io::vtk_mesh::TriangleVtu;
use orphanfree::mesher::{MeshError, MeshOptions};
use orphanfree::quality::QualityReport;
use orphanfree::{CertifyOptions, Domain, MetricField, Tensor};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::{Path, PathBuf};

/// The metric at the sites as tensors (rounded once per entry where interpolated).
fn tensors_at(metric: &MetricField, sites: &[[f64; 2]]) -> PyResult<Vec<Tensor>> {
    let sol = sol_at_points(metric, sites).map_err(|e| errors::value(format!("the metric at the sites: {e}")))?;
    Ok(sol.tensors())
}

/// What is written: the sites, the counter-clockwise triangles, the boundary cycles,
/// whether they cover the domain, and one flag per triangle.
struct Triangulation<'a> {
    sites: &'a [[f64; 2]],
    triangles: &'a [[usize; 3]],
    boundary: &'a [Vec<usize>],
    covers_domain: bool,
    flags: Vec<i64>,
}

/// Writes `t` as `orphanfree dual -o` does, by the extension of `path`: `.mesh` /
/// `.meshb` (with the `.sol` / `.solb` beside it), `.vtu`, or `.json` (`json()`).
fn write_triangulation(
    py: Python<'_>,
    path: &Path,
    t: &Triangulation<'_>,
    metric: &MetricField,
    domain: &Domain,
    json: &dyn Fn() -> String,
) -> PyResult<()> {
    let fail = |e: &dyn std::fmt::Display| errors::value(format!("{}: {e}", path.display()));
    let ending = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ending.as_deref() {
        Some("json") => std::fs::write(path, format!("{}\n", json()))
            .map_err(|e| errors::os(&e, format!("{}: cannot write the file: {e}", path.display()))),
        Some("vtu") => {
            let tensors = tensors_at(metric, t.sites)?;
            py.detach(|| {
                TriangleVtu::new(t.sites, t.triangles)
                    .point_tensors("metric", &tensors)
                    .cell_ints("flag", &t.flags)
                    .write(path)
            })
            .map_err(errors::io)
        }
        Some("mesh" | "meshb") => {
            let covered = t.covers_domain.then_some(domain);
            let mesh = MeditMesh::of_triangulation(t.sites.to_vec(), t.triangles.to_vec(), t.boundary, covered)
                .map_err(|e| fail(&e))?;
            let sol = sol_at_points(metric, t.sites).map_err(|e| fail(&e))?;
            py.detach(|| write_mesh(path, &mesh).and_then(|()| write_sol(sol_path(path), &sol)))
                .map_err(errors::io)
        }
        _ => Err(errors::value(format!(
            "{}: expected a name ending in .mesh, .meshb, .vtu or .json",
            path.display()
        ))),
    }
}

/// A `meshio.Mesh` of the sites (with `z = 0` appended for `dim` 3) and triangles, with
/// the point field `metric` (`(N, 3)`, the metric at the sites) and the cell field
/// `flag`.
fn meshio_mesh<'py>(
    py: Python<'py>,
    sites: &[[f64; 2]],
    triangles: &[[usize; 3]],
    metric: &MetricField,
    flags: Vec<i64>,
    dim: usize,
) -> PyResult<Bound<'py, PyAny>> {
    if dim != 2 && dim != 3 {
        return Err(errors::value(format!("dim: {dim}: expected 2 or 3")));
    }
    let meshio = py.import("meshio").map_err(|e| {
        pyo3::exceptions::PyImportError::new_err(format!(
            "to_meshio() needs meshio (pip install meshio): {}",
            e.value(py)
        ))
    })?;
    let points = if dim == 2 {
        arrays::from_rows(py, sites.to_vec()).into_any()
    } else {
        arrays::from_rows(py, sites.iter().map(|&[x, y]| [x, y, 0.0]).collect()).into_any()
    };
    let cells = PyList::new(py, [("triangle", arrays::from_index_rows::<3, i32>(py, triangles))])?;
    let tensors: Vec<[f64; 3]> = tensors_at(metric, sites)?.iter().map(Tensor::entries).collect();
    let point_data = PyDict::new(py);
    point_data.set_item("metric", arrays::from_rows(py, tensors))?;
    let cell_data = PyDict::new(py);
    cell_data.set_item("flag", PyList::new(py, [arrays::from_vec(py, flags)])?)?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("point_data", point_data)?;
    kwargs.set_item("cell_data", cell_data)?;
    meshio.getattr("Mesh")?.call((points, cells), Some(&kwargs))
}

/// The dual of a diagram (:func:`dual`): the nerve of its regions restricted to the
/// closed domain (an edge where two regions meet, a triangle where three do), every
/// element proven and every absence proven, and whether it is an embedded
/// triangulation.
///
/// ``verdict``:
///
/// - ``"embedded"``: every element decided, and the complex is embedded (a surface
///   with counter-clockwise triangles and simple, correctly nested boundary cycles);
///   ``disk`` and ``covers_domain`` say more;
/// - ``"not_embedded"``: ``evidence`` holds exact evidence;
/// - ``"undecided"``: some cells stayed undecided (``undecided``), no such evidence.
#[pyclass(frozen, module = "orphanfree")]
pub struct Dual {
    pub(crate) inner: orphanfree::dual::Dual,
    /// The diagram it was computed for.
    pub(crate) diagram: Py<Diagram>,
}

impl Dual {
    fn json_value(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        let n = self.diagram.get().inner.sites().len();
        let text = orphanfree::io::dual::format_dual(&self.inner, n);
        let parsed = py.import("json")?.call_method1("loads", (text,))?;
        Ok(parsed.get_item(key)?.unbind())
    }

    fn triangulation(&self) -> Triangulation<'_> {
        Triangulation {
            sites: self.diagram.get().inner.sites(),
            triangles: &self.inner.triangles,
            boundary: &self.inner.boundary,
            covers_domain: self.inner.covers_domain,
            flags: evidence_flags(&self.inner),
        }
    }
}

#[pymethods]
impl Dual {
    /// ``"embedded"``, ``"not_embedded"`` or ``"undecided"``.
    #[getter]
    fn verdict(&self) -> &'static str {
        self.inner.verdict.as_str()
    }

    /// The triangles, ``(T, 3)`` int32 site indices, each counter-clockwise: one per
    /// proven Voronoi vertex, and the fans of the degenerate ones.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        arrays::from_index_rows::<3, i32>(py, &self.inner.triangles)
    }

    /// Every edge of the complex, ``(E, 2)`` int32 sorted pairs, sorted.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        arrays::from_index_rows::<2, i32>(py, &self.inner.edges)
    }

    /// The sites: the triangulation's vertices, ``(N, 2)`` float64 (read-only).
    #[getter]
    fn sites(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(self.diagram.bind(py).getattr("sites")?.unbind())
    }

    /// The diagram.
    #[getter]
    fn diagram(&self, py: Python<'_>) -> Py<Diagram> {
        self.diagram.clone_ref(py)
    }

    /// Whether the complex is an embedded disk (connected, one boundary cycle).
    #[getter]
    fn disk(&self) -> bool {
        self.inner.disk
    }

    /// Whether it is embedded and its union is exactly the closed domain box.
    #[getter]
    fn covers_domain(&self) -> bool {
        self.inner.covers_domain
    }

    /// The boundary cycles of an embedded complex as int32 arrays of site indices
    /// (counter-clockwise outer ones first, then clockwise holes); empty otherwise.
    #[getter]
    fn boundary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(
            py,
            self.inner
                .boundary
                .iter()
                .map(|c| arrays::from_vec(py, c.iter().map(|&v| v as i32).collect())),
        )
    }

    /// The evidence against the embedding, as ``orphanfree dual --json`` lists it: a
    /// list of dicts with ``"kind"`` (``"flat"``, ``"inverted"``,
    /// ``"non_manifold_edge"``, ``"non_manifold_vertex"``, ``"non_orientable"``,
    /// ``"lone_edge"``, ``"crossing_edges"``, ``"bad_nesting"``,
    /// ``"coincident_points"``) and its items, triangles named by their sites.
    #[getter]
    fn evidence(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.json_value(py, "evidence")
    }

    /// The proven Voronoi vertices: dicts with ``"sites"``, ``"box"`` (a closed box
    /// holding the vertex on which every other site is strictly farther) and, for an
    /// exact vertex, ``"exact"`` (two ``"num/den"`` rationals).
    #[getter]
    fn vertices(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.json_value(py, "vertices")
    }

    /// The degenerate vertices (four or more regions at one exact point) and their fans.
    #[getter]
    fn degenerate(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.json_value(py, "degenerate")
    }

    /// The edges proven by a sign change that belong to no proven vertex: dicts with
    /// ``"sites"`` and ``"segment"``.
    #[getter]
    fn edge_proofs(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.json_value(py, "edges")
    }

    /// The cells where a pair or triple of sites stayed open: dicts with ``"box"`` and
    /// ``"sets"``.
    #[getter]
    fn undecided(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.json_value(py, "undecided")
    }

    /// The certificate of the run the dual is built on.
    #[getter]
    fn certificate(&self) -> Certificate {
        Certificate {
            inner: self.inner.certificate.clone(),
            sites: self.diagram.get().inner.sites().len(),
            seconds: self.inner.stats.seconds,
        }
    }

    /// The counters of ``orphanfree dual --json``: ``sites``, ``triangles``, ``edges``,
    /// ``vertices``, ``degenerate``, ``leaves``, ``absence_cells``, ``seconds``.
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.json_value(py, "stats")
    }

    /// Whether the verdict is ``"embedded"``.
    fn __bool__(&self) -> bool {
        self.inner.verdict == DualVerdict::Embedded
    }

    /// The dual as one line of JSON, as ``orphanfree dual --json`` prints it.
    fn to_json(&self) -> String {
        orphanfree::io::dual::format_dual(&self.inner, self.diagram.get().inner.sites().len())
    }

    /// The triangulation as a ``meshio.Mesh``: the sites as points (``(N, 2)``, or
    /// ``(N, 3)`` with ``z = 0`` for ``dim=3``, which VTK writers and pyvista want), the
    /// triangles as one ``"triangle"`` block, the metric at the sites as the point field
    /// ``"metric"`` ``(N, 3)`` ``[a, b, c]`` (rounded once per entry where interpolated)
    /// and the cell field ``"flag"`` (1 where evidence names the triangle). Needs meshio.
    #[pyo3(signature = (dim = 2))]
    fn to_meshio<'py>(&self, py: Python<'py>, dim: usize) -> PyResult<Bound<'py, PyAny>> {
        let d = &self.diagram.get().inner;
        meshio_mesh(
            py,
            d.sites(),
            &self.inner.triangles,
            d.metric(),
            evidence_flags(&self.inner),
            dim,
        )
    }

    /// Writes the triangulation as ``orphanfree dual -o`` does, by the extension:
    /// ``.mesh`` / ``.meshb`` (Medit, with the metric at the vertices in the ``.sol`` /
    /// ``.solb`` beside it, and the boundary as ``Edges``: references 1 to 4 by side of
    /// the box when the triangulation covers it), ``.vtu`` (VTK) or ``.json``.
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let d = &self.diagram.get().inner;
        write_triangulation(py, &path, &self.triangulation(), d.metric(), d.domain(), &|| {
            self.to_json()
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Dual(verdict={:?}, triangles={}, disk={}, covers_domain={}, certificate={:?})",
            self.inner.verdict.as_str(),
            self.inner.triangles.len(),
            errors::py_bool(self.inner.disk),
            errors::py_bool(self.inner.covers_domain),
            self.inner.certificate.verdict.as_str()
        )
    }
}

/// Computes the dual of ``diagram`` with proofs, as ``orphanfree dual``: the
/// certificate runs first (``max_depth``, ``max_cells``, ``time_limit`` as for
/// :func:`certify`), then every Voronoi vertex is proven (a box holding it on which
/// every other site is strictly farther, or its exact position), every absent pair or
/// triple is proven absent (``extra_depth`` more levels and ``cells_per_leaf`` cells per
/// certificate leaf at most), and the complex is checked exactly. Returns a
/// :class:`Dual`. Runs on every core with the GIL released.
#[pyfunction]
#[pyo3(signature = (diagram, *, max_depth = 10, max_cells = None, time_limit = None, extra_depth = 24, cells_per_leaf = 1024))]
pub fn dual(
    py: Python<'_>,
    diagram: &Bound<'_, Diagram>,
    max_depth: u32,
    max_cells: Option<u64>,
    time_limit: Option<f64>,
    extra_depth: u32,
    cells_per_leaf: u64,
) -> PyResult<Dual> {
    // the command line's dual runs the certificate with certify's default cover depth
    let certify = options(max_depth, CertifyOptions::DEFAULT_COVER_DEPTH, max_cells, time_limit)?;
    let options = DualOptions::default()
        .certify(certify)
        .extra_depth(extra_depth)
        .cells_per_leaf(cells_per_leaf);
    let d = &diagram.get().inner;
    let inner = py
        .detach(|| orphanfree::dual::dual(d, &options))
        .map_err(errors::input)?;
    Ok(Dual {
        inner,
        diagram: diagram.clone().unbind(),
    })
}

/// The numbers of a quality report as a dict (``QualityReport::numbers``).
fn quality_dict<'py>(py: Python<'py>, q: &QualityReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in q.numbers() {
        d.set_item(name, value)?;
    }
    Ok(d)
}

/// A proven anisotropic mesh (:func:`mesh`): the sites, the triangles (the dual of the
/// sites' diagram), its proofs and its quality.
#[pyclass(frozen, module = "orphanfree")]
pub struct MeshResult {
    result: orphanfree::mesher::MeshResult,
    dual: Py<Dual>,
}

#[pymethods]
impl MeshResult {
    /// The mesh's vertices (the sites), ``(N, 2)`` float64.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::from_rows(py, self.result.sites.clone())
    }

    /// The triangles, ``(T, 3)`` int32, counter-clockwise.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        arrays::from_index_rows::<3, i32>(py, &self.result.triangles)
    }

    /// Whether the mesh is proven: the certificate ``"certified"``, the dual
    /// ``"embedded"`` and covering the domain exactly.
    #[getter]
    fn proven(&self) -> bool {
        self.result.proven
    }

    /// ``"proven"`` or ``"not_proven"``.
    #[getter]
    fn verdict(&self) -> &'static str {
        if self.result.proven {
            "proven"
        } else {
            "not_proven"
        }
    }

    /// The :class:`Dual` of the last proof round (with its certificate and evidence).
    #[getter]
    fn dual(&self, py: Python<'_>) -> Py<Dual> {
        self.dual.clone_ref(py)
    }

    /// The quality in this project's semantics (the field's metric along every edge and
    /// over every element), as named numbers: ``edges``, ``length_mean``, ...,
    /// ``quality_mean``, ``quality_worst``, ... (``QualityReport::numbers``).
    #[getter]
    fn quality<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        quality_dict(py, &self.result.quality)
    }

    /// The quality in MMG's semantics (the metric at the vertices, MMG2D's formulas).
    #[getter]
    fn quality_mmg<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        quality_dict(py, &self.result.quality_mmg)
    }

    /// The quality summaries as MMG2D prints them, this project's then MMG's, under the
    /// headings of ``orphanfree mesh``'s summary.
    #[getter]
    fn quality_text(&self) -> String {
        format!(
            "quality (the field's metric along each edge and over each element):\n{}\
             quality (MMG's semantics: the metric at the vertices):\n{}",
            self.result.quality, self.result.quality_mmg
        )
    }

    /// Every proof round: dicts with ``sites``, ``certificate``, ``dual``,
    /// ``covers_domain``, ``added``, ``seconds``.
    #[getter]
    fn rounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for r in &self.result.rounds {
            let d = PyDict::new(py);
            d.set_item("sites", r.sites)?;
            d.set_item("certificate", r.certificate.as_str())?;
            d.set_item("dual", r.dual.as_str())?;
            d.set_item("covers_domain", r.covers_domain)?;
            d.set_item("added", r.added)?;
            d.set_item("seconds", r.seconds)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// Seconds spent building and shaping the sites.
    #[getter]
    fn shaping_seconds(&self) -> f64 {
        self.result.shaping_seconds
    }

    /// Seconds in all.
    #[getter]
    fn seconds(&self) -> f64 {
        self.result.seconds
    }

    fn __bool__(&self) -> bool {
        self.result.proven
    }

    /// The mesh as a ``meshio.Mesh`` (see :meth:`Dual.to_meshio`).
    #[pyo3(signature = (dim = 2))]
    fn to_meshio<'py>(&self, py: Python<'py>, dim: usize) -> PyResult<Bound<'py, PyAny>> {
        self.dual.get().to_meshio(py, dim)
    }

    /// The result as one line of JSON, as ``orphanfree mesh --json`` prints it: the
    /// verdicts, the counts, both qualities, the rounds and the seconds.
    fn to_json(&self) -> String {
        orphanfree::io::format_mesh_result(&self.result)
    }

    /// Writes the mesh as ``orphanfree mesh -o`` does, by the extension: ``.mesh`` /
    /// ``.meshb`` (Medit, with the metric at the vertices in the ``.sol`` / ``.solb``
    /// beside it, and the box's sides as edge references 1 to 4), ``.vtu`` (VTK) or
    /// ``.json`` (:meth:`to_json`).
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let d = &self.dual.get().diagram.get().inner;
        let t = Triangulation {
            sites: &self.result.sites,
            triangles: &self.result.triangles,
            boundary: &self.result.dual.boundary,
            covers_domain: self.result.dual.covers_domain,
            flags: evidence_flags(&self.result.dual),
        };
        write_triangulation(py, &path, &t, d.metric(), d.domain(), &|| self.to_json())
    }

    fn __repr__(&self) -> String {
        format!(
            "MeshResult(proven={}, points={}, triangles={}, quality_mean={:?}, rounds={})",
            errors::py_bool(self.result.proven),
            self.result.sites.len(),
            self.result.triangles.len(),
            self.result.quality.quality.mean,
            self.result.rounds.len()
        )
    }
}

/// Builds a proven anisotropic mesh of the domain for ``metric`` (unit edge length in
/// the metric, MMG's convention): boundary sites about one unit apart, a greedy net of
/// the interior (radius ``net_radius``, default ``1/sqrt(3)``), ``shape_rounds`` rounds
/// (default 6) of MMG-like split, collapse and ``smoothing_steps`` smoothing steps
/// (default 4), then the certificate and the dual with proofs, adding sites at the
/// evidence until certified, embedded and covering the domain (at most ``max_rounds``
/// proofs, default 8). Returns a :class:`MeshResult`; ``proven`` says whether it got
/// there. ``domain`` as for :class:`Diagram`; ``side_spacing`` (default 1) is the target
/// spacing along the sides, in the metric.
#[pyfunction]
#[pyo3(signature = (metric, domain = None, *, distance = "ls", net_radius = None, side_spacing = None, shape_rounds = None, smoothing_steps = None, max_rounds = None))]
#[allow(clippy::too_many_arguments)]
pub fn mesh(
    py: Python<'_>,
    metric: &Bound<'_, PyAny>,
    domain: Option<&Bound<'_, PyAny>>,
    distance: &str,
    net_radius: Option<f64>,
    side_spacing: Option<f64>,
    shape_rounds: Option<usize>,
    smoothing_steps: Option<usize>,
    max_rounds: Option<usize>,
) -> PyResult<MeshResult> {
    let field = field_of(metric)?;
    let distance = distance_of(distance)?;
    let domain = domain_of(domain, &field)?;
    let mut options = MeshOptions::default();
    if let Some(r) = net_radius {
        options = options.net_radius(r);
    }
    if let Some(s) = side_spacing {
        options = options.side_spacing(s);
    }
    if let Some(n) = shape_rounds {
        options = options.shape_rounds(n);
    }
    if let Some(n) = smoothing_steps {
        options = options.smoothing_steps(n);
    }
    if let Some(n) = max_rounds {
        options = options.max_rounds(n);
    }
    let result = py
        .detach(|| orphanfree::mesher::mesh(&field, &domain, distance, &options, &mut |_| {}))
        .map_err(|e| match e {
            MeshError::Net(e) => errors::net(e),
            other => errors::value(other),
        })?;
    let diagram = Diagram::build(
        py,
        distance,
        domain,
        result.sites.clone(),
        (*field).clone(),
        Some(metric.clone().unbind()),
    )?;
    let dual = Py::new(
        py,
        Dual {
            inner: result.dual.clone(),
            diagram: Py::new(py, diagram)?,
        },
    )?;
    Ok(MeshResult { result, dual })
}
