//! The walk and the certificate: `walk`, `WalkResult`, `certify`, `Certificate`, and
//! their evidence as columns of NumPy arrays (`Witnesses`, `Orphans`).

use crate::arrays;
use crate::diagram::Diagram;
use crate::errors;
use numpy::{PyArray1, PyArray2, PyArray3};
use orphanfree::certify::{check_certificate, CertificateError, Exhausted, Verdict};
use orphanfree::io::certificate::{format_certificate, parse_certificate};
use orphanfree::io::{write_walk_json, Reader};
use orphanfree::{CertifyOptions, WalkReport, Witness};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Segment witnesses as columns: each row ``k`` proves that the segment from site
/// ``site[k]`` to ``point[k]`` leaves the closed region of that site. ``point[k]`` is
/// owned by ``site[k]``; at ``p = site + t[k] (point[k] - site)``, under every tensor
/// that applies at ``p``, site ``competitor[k]`` is strictly closer than ``site[k]``
/// (except under the triangles listed in ``per_triangle[k]``, where the site listed
/// with the triangle is). ``t[k]`` is exact; in the rare case where no float64 works,
/// ``t_exact[k]`` is the exact rational ``"num/den"`` that was verified and ``t[k]``
/// its nearest float64. Each row re-checks exactly (:meth:`Certificate.check`).
///
/// Indexing gives a dict per witness; ``len()`` is the count.
#[pyclass(frozen, module = "orphanfree")]
pub struct Witnesses {
    /// The violating samples' indices, for a walk's violations.
    samples: Option<Vec<usize>>,
    rows: Vec<Witness>,
}

impl Witnesses {
    /// A certificate's witnesses.
    pub fn of_certificate(rows: Vec<Witness>) -> Witnesses {
        Witnesses { samples: None, rows }
    }

    /// A walk's violations.
    pub fn of_walk(report: &WalkReport) -> Witnesses {
        Witnesses {
            samples: Some(report.violations.iter().map(|v| v.sample).collect()),
            rows: report.violations.iter().map(|v| v.witness.clone()).collect(),
        }
    }
}

fn rational_text(r: &rug::Rational) -> String {
    format!("{}/{}", r.numer(), r.denom())
}

#[pymethods]
impl Witnesses {
    /// For a walk: the index of each violating sample in the samples walked, ``(K,)``
    /// int64; ``None`` for a certificate's witnesses.
    #[getter]
    fn sample<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        self.samples
            .as_ref()
            .map(|s| arrays::from_vec(py, s.iter().map(|&i| i as i64).collect()))
    }

    /// The site whose region the segment leaves, ``(K,)`` int64.
    #[getter]
    fn site<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        arrays::from_vec(py, self.rows.iter().map(|w| w.site as i64).collect())
    }

    /// The sample the segment goes to, ``(K, 2)`` float64.
    #[getter]
    fn point<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::from_rows(py, self.rows.iter().map(|w| w.point).collect())
    }

    /// The parameter of the violating point on the segment, ``(K,)`` float64.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arrays::from_vec(py, self.rows.iter().map(|w| w.t).collect())
    }

    /// A site strictly closer at the violating point, ``(K,)`` int64.
    #[getter]
    fn competitor<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        arrays::from_vec(py, self.rows.iter().map(|w| w.competitor as i64).collect())
    }

    /// The exact parameter ``"num/den"`` where no float64 works, else ``None``; a list
    /// of ``K``.
    #[getter]
    fn t_exact(&self) -> Vec<Option<String>> {
        self.rows
            .iter()
            .map(|w| w.t_exact.as_ref().map(rational_text))
            .collect()
    }

    /// Per witness, the ``(triangle, competitor)`` pairs for the triangles whose tensor
    /// ``competitor[k]`` is not strictly closer under (piecewise-constant Du/Wang edges
    /// and vertices only; usually empty); a list of ``K`` lists.
    #[getter]
    fn per_triangle(&self) -> Vec<Vec<(usize, usize)>> {
        self.rows
            .iter()
            .map(|w| w.per_triangle.iter().map(|c| (c.triangle, c.competitor)).collect())
            .collect()
    }

    fn __len__(&self) -> usize {
        self.rows.len()
    }

    /// Witness ``k`` as a dict with the keys of the JSON output.
    fn __getitem__<'py>(&self, py: Python<'py>, k: isize) -> PyResult<Bound<'py, PyDict>> {
        let n = self.rows.len() as isize;
        let i = if k < 0 { k + n } else { k };
        if !(0..n).contains(&i) {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "witness {k}: there are {n}"
            )));
        }
        let w = &self.rows[i as usize];
        let d = PyDict::new(py);
        if let Some(s) = &self.samples {
            d.set_item("sample", s[i as usize])?;
        }
        d.set_item("site", w.site)?;
        d.set_item("point", (w.point[0], w.point[1]))?;
        d.set_item("t", w.t)?;
        d.set_item("competitor", w.competitor)?;
        if let Some(r) = &w.t_exact {
            d.set_item("t_exact", rational_text(r))?;
        }
        if !w.per_triangle.is_empty() {
            let pairs: Vec<(usize, usize)> = w.per_triangle.iter().map(|c| (c.triangle, c.competitor)).collect();
            d.set_item("per_triangle", pairs)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("Witnesses(<{}>)", self.rows.len())
    }
}

/// Proven orphans as columns: ``point[k]`` lies in the closed region of ``site[k]``
/// (verified exactly) and no path inside that region joins it to the site. ``area[k]``
/// is an estimate of the cut-off piece's area. Indexing gives a dict per orphan.
#[pyclass(frozen, module = "orphanfree")]
pub struct Orphans {
    rows: Vec<orphanfree::certify::Orphan>,
}

#[pymethods]
impl Orphans {
    /// ``(K,)`` int64.
    #[getter]
    fn site<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        arrays::from_vec(py, self.rows.iter().map(|o| o.site as i64).collect())
    }

    /// ``(K, 2)`` float64.
    #[getter]
    fn point<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::from_rows(py, self.rows.iter().map(|o| o.point).collect())
    }

    /// ``(K,)`` float64 (an estimate).
    #[getter]
    fn area<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arrays::from_vec(py, self.rows.iter().map(|o| o.area).collect())
    }

    fn __len__(&self) -> usize {
        self.rows.len()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, k: isize) -> PyResult<Bound<'py, PyDict>> {
        let n = self.rows.len() as isize;
        let i = if k < 0 { k + n } else { k };
        if !(0..n).contains(&i) {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "orphan {k}: there are {n}"
            )));
        }
        let o = &self.rows[i as usize];
        let d = PyDict::new(py);
        d.set_item("site", o.site)?;
        d.set_item("point", (o.point[0], o.point[1]))?;
        d.set_item("area", o.area)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("Orphans(<{}>)", self.rows.len())
    }
}

/// The whole-domain certificate of a diagram (:func:`certify`), or one read back from
/// its JSON (:meth:`from_json`, :meth:`read`).
///
/// ``verdict`` is what it proves:
///
/// - ``"certified"``: every region is star-shaped from its site, so no region has an
///   orphan (a proof for the exact input);
/// - ``"orphans"``: some region is disconnected (``orphans``);
/// - ``"not_star_shaped"``: a segment witness shows a region is not star-shaped
///   (``witnesses``); the region may still be connected;
/// - ``"undecided"``: no proof and no witness within the depth limit or the budget
///   (``undecided`` lists the boxes).
///
/// A certificate read from JSON is not yet checked: :meth:`check` re-verifies its
/// evidence against a diagram exactly.
#[pyclass(frozen, module = "orphanfree")]
pub struct Certificate {
    pub inner: orphanfree::Certificate,
    /// The site count of the diagram it was made for.
    pub sites: usize,
    /// Seconds the run took.
    pub seconds: f64,
}

impl Certificate {
    /// The check of [`Certificate::check`] as a library error.
    pub fn checked(&self, diagram: &orphanfree::Diagram) -> Result<(), CertificateError> {
        let sites = diagram.sites().len();
        if self.sites != sites {
            return Err(CertificateError::SiteCount {
                certificate: self.sites,
                diagram: sites,
            });
        }
        check_certificate(diagram, &self.inner)
    }
}

/// The stats dict of a certificate.
fn stats<'py>(py: Python<'py>, c: &Certificate) -> PyResult<Bound<'py, PyDict>> {
    let s = &c.inner.stats;
    let d = PyDict::new(py);
    d.set_item("sites", c.sites)?;
    d.set_item("cells", s.cells)?;
    d.set_item("cells_per_site", s.cells_per_site)?;
    d.set_item("leaves", s.leaves)?;
    d.set_item("eps_upper", s.eps_upper)?;
    d.set_item("deepest", s.deepest)?;
    d.set_item("max_depth", s.max_depth)?;
    d.set_item(
        "exhausted",
        s.exhausted.map(|e| match e {
            Exhausted::Cells => "cells",
            Exhausted::Time => "time",
        }),
    )?;
    d.set_item("seconds", c.seconds)?;
    Ok(d)
}

#[pymethods]
impl Certificate {
    /// ``"certified"``, ``"orphans"``, ``"not_star_shaped"`` or ``"undecided"``.
    #[getter]
    fn verdict(&self) -> &'static str {
        self.inner.verdict.as_str()
    }

    /// The verified segment witnesses, at most one per (site, competitor) pair.
    #[getter]
    fn witnesses(&self) -> Witnesses {
        Witnesses::of_certificate(self.inner.witnesses.clone())
    }

    /// The proven orphans.
    #[getter]
    fn orphans(&self) -> Orphans {
        Orphans {
            rows: self.inner.orphans.clone(),
        }
    }

    /// The boxes of the undecided cells, ``(U, 2, 2)`` float64 ``[[x0, y0], [x1, y1]]``.
    #[getter]
    fn undecided<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        arrays::from_boxes(py, &self.inner.undecided)
    }

    /// The counters: ``sites``, ``cells``, ``cells_per_site``, ``leaves``,
    /// ``eps_upper`` (a rigorous upper bound of the cover radius ``max_p min_v D(v, p)``
    /// over the domain; ``inf`` when the budget ran out or it overflows), ``deepest``,
    /// ``max_depth``, ``exhausted`` (``None``, ``"cells"`` or ``"time"``), ``seconds``.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        stats(py, self)
    }

    /// ``stats["eps_upper"]``.
    #[getter]
    fn eps_upper(&self) -> f64 {
        self.inner.stats.eps_upper
    }

    /// Whether the verdict is ``"certified"``.
    fn __bool__(&self) -> bool {
        self.inner.verdict == Verdict::Certified
    }

    /// The certificate as one line of JSON, exactly what ``orphanfree certify --json``
    /// prints (without the newline).
    fn to_json(&self) -> String {
        format_certificate(&self.inner, self.seconds)
    }

    /// A certificate from its JSON (what :meth:`to_json` and ``orphanfree certify
    /// --json`` write). Not checked against any diagram: see :meth:`check`.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Certificate> {
        let file = parse_certificate(text).map_err(errors::io)?;
        Ok(Certificate {
            inner: file.certificate,
            sites: file.sites,
            seconds: file.seconds,
        })
    }

    /// A certificate from a JSON file (see :meth:`from_json`).
    #[staticmethod]
    fn read(py: Python<'_>, path: PathBuf) -> PyResult<Certificate> {
        let file = py.detach(|| Reader::new().certificate(&path)).map_err(errors::io)?;
        Ok(Certificate {
            inner: file.certificate,
            sites: file.sites,
            seconds: file.seconds,
        })
    }

    /// Re-verifies the certificate's evidence against ``diagram``, exactly: the site
    /// count, every witness, the owner of every orphan point, the undecided boxes and
    /// the verdict against its evidence. Raises ``ValueError`` naming the first item
    /// that fails. What a certificate cannot show without running it again is taken on
    /// trust: a ``"certified"`` verdict, and that an orphan point is cut off from its
    /// site.
    fn check(&self, py: Python<'_>, diagram: &Bound<'_, Diagram>) -> PyResult<()> {
        let d = &diagram.get().inner;
        py.detach(|| self.checked(d))
            .map_err(|e| errors::value(format!("the certificate does not hold for this diagram: {e}")))
    }

    fn __repr__(&self) -> String {
        format!(
            "Certificate(verdict={:?}, witnesses={}, orphans={}, undecided={}, eps_upper={:?})",
            self.inner.verdict.as_str(),
            self.inner.witnesses.len(),
            self.inner.orphans.len(),
            self.inner.undecided.len(),
            self.inner.stats.eps_upper
        )
    }
}

// The signatures of `certify`, `dual`, `net` and `theorem` write the library's
// defaults as literals (`max_depth = 10`, `cover_depth = 6`), so that Python shows
// them; this stops the build if the library's, which the command line takes, change.
const _: () = assert!(CertifyOptions::DEFAULT_MAX_DEPTH == 10 && CertifyOptions::DEFAULT_COVER_DEPTH == 6);

/// The certificate's options, checked as the command line checks them.
pub fn options(
    max_depth: u32,
    cover_depth: u32,
    max_cells: Option<u64>,
    time_limit: Option<f64>,
) -> PyResult<CertifyOptions<'static>> {
    if max_depth > orphanfree::certify::CertifyOptions::MAX_DEPTH {
        return Err(errors::value(format!(
            "max_depth: {max_depth}: expected 0 to {}",
            orphanfree::certify::CertifyOptions::MAX_DEPTH
        )));
    }
    if cover_depth > 8 {
        return Err(errors::value(format!("cover_depth: {cover_depth}: expected 0 to 8")));
    }
    let mut o = CertifyOptions::default().max_depth(max_depth).cover_depth(cover_depth);
    if let Some(n) = max_cells {
        o = o.max_cells(n);
    }
    if let Some(t) = time_limit {
        let t = Duration::try_from_secs_f64(t)
            .map_err(|_| errors::value(format!("time_limit: {t:?}: seconds must be finite and >= 0")))?;
        o = o.time_limit(t);
    }
    Ok(o)
}

/// Certifies (or refutes) that every region of ``diagram`` is star-shaped from its site,
/// over the whole domain, with exact predicates and rigorous interval enclosures:
/// ``orphanfree certify``. Returns a :class:`Certificate`.
///
/// - ``max_depth``: how many times a root cell may be split, in four or in two across a metric's fine direction (0 to 2100; a cell is split only while f64 can split it);
/// - ``cover_depth``: extra refinement, only to tighten ``stats["eps_upper"]`` (0 to 8);
/// - ``max_cells``: the most cells to examine (default 1000 per site plus a million);
/// - ``time_limit``: the most seconds to spend (default none; the run cannot be
///   interrupted with Ctrl-C, so use it for an interactive bound);
/// - ``orphan_search``: after a witness, look for orphans (default ``True``); with
///   ``False`` a negative verdict is always ``"not_star_shaped"``, at about the cost of a
///   positive one;
/// - ``orphan_cells``: the most cells the orphan search may examine (default twice the
///   first pass's plus 25,000; a search cut short leaves ``"not_star_shaped"``).
///
/// When a limit is reached the cells not examined are undecided, witnesses found so far
/// stand, and ``stats["exhausted"]`` says which limit. Runs on every core with the GIL
/// released.
#[pyfunction]
#[pyo3(signature = (diagram, *, max_depth = 10, cover_depth = 6, max_cells = None, time_limit = None, orphan_search = true, orphan_cells = None))]
// a Python keyword per option, as the command line has a flag per option
#[allow(clippy::too_many_arguments)]
pub fn certify(
    py: Python<'_>,
    diagram: &Bound<'_, Diagram>,
    max_depth: u32,
    cover_depth: u32,
    max_cells: Option<u64>,
    time_limit: Option<f64>,
    orphan_search: bool,
    orphan_cells: Option<u64>,
) -> PyResult<Certificate> {
    let mut options = options(max_depth, cover_depth, max_cells, time_limit)?.orphan_search(orphan_search);
    if let Some(n) = orphan_cells {
        options = options.orphan_cells(n);
    }
    let d = &diagram.get().inner;
    let (result, seconds) = py.detach(|| {
        let start = Instant::now();
        let c = orphanfree::certify(d, &options);
        (c, start.elapsed().as_secs_f64())
    });
    Ok(Certificate {
        inner: result,
        sites: d.sites().len(),
        seconds,
    })
}

/// What :func:`walk` found: ``verdict`` (``"no_violation"`` or ``"violated"``) and the
/// violations, one per violating sample, as :class:`Witnesses` with the ``sample``
/// column.
#[pyclass(frozen, module = "orphanfree")]
pub struct WalkResult {
    report: WalkReport,
}

#[pymethods]
impl WalkResult {
    /// ``"no_violation"`` or ``"violated"``.
    #[getter]
    fn verdict(&self) -> &'static str {
        if self.report.no_violation() {
            "no_violation"
        } else {
            "violated"
        }
    }

    /// How many samples were walked.
    #[getter]
    fn samples(&self) -> usize {
        self.report.samples
    }

    /// How many segments (sample, nearest site) were decided.
    #[getter]
    fn segments(&self) -> u64 {
        self.report.segments
    }

    /// The violations: the witness of each violating sample, in sample order.
    #[getter]
    fn violations(&self) -> Witnesses {
        Witnesses::of_walk(&self.report)
    }

    /// How many signs each stage of the exact cascade decided: ``static_filter``,
    /// ``filter`` (the dynamic float filter) and ``exact`` (rational arithmetic).
    #[getter]
    fn stages<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.report.stages;
        let d = PyDict::new(py);
        d.set_item("static_filter", s.static_filter)?;
        d.set_item("filter", s.filter)?;
        d.set_item("exact", s.exact)?;
        Ok(d)
    }

    /// Whether no violation was found (which proves nothing about other points).
    fn __bool__(&self) -> bool {
        self.report.no_violation()
    }

    /// The report as one line of JSON, exactly what ``orphanfree walk --json`` prints
    /// (without the newline).
    fn to_json(&self) -> PyResult<String> {
        let mut out = Vec::new();
        write_walk_json(&mut out, &self.report).map_err(|e| errors::value(e.to_string()))?;
        let text = String::from_utf8(out).expect("JSON is UTF-8");
        Ok(text.trim_end().to_string())
    }

    fn __repr__(&self) -> String {
        format!(
            "WalkResult(verdict={:?}, samples={}, violations={})",
            self.verdict(),
            self.report.samples,
            self.report.violations.len()
        )
    }
}

/// The segment walk, ``orphanfree walk``: for every sample ``q`` and every nearest site
/// ``v`` of ``q`` (ties included), decides exactly whether the segment ``[v, q]`` stays
/// in the closed region of ``v``. A violation proves the region is not star-shaped.
///
/// ``samples`` is ``(M, 2)`` (in the domain); by default a jittered ``grid`` x ``grid``
/// grid over the domain with jitter ``seed``, the command line's default samples
/// (``grid`` 1 to 4096). Parallel, with the GIL released.
#[pyfunction]
#[pyo3(signature = (diagram, samples = None, *, grid = 64, seed = 1))]
pub fn walk(
    py: Python<'_>,
    diagram: &Bound<'_, Diagram>,
    samples: Option<&Bound<'_, PyAny>>,
    grid: usize,
    seed: u64,
) -> PyResult<WalkResult> {
    let d = &diagram.get().inner;
    let report = match samples {
        Some(samples) => arrays::with_rows::<2, _>(samples, "samples", "M", |s| {
            py.detach(|| orphanfree::walk(d, s, |_| {}))
        })?,
        None => {
            if !(1..=4096).contains(&grid) {
                return Err(errors::value(format!("grid: {grid}: expected 1 to 4096")));
            }
            py.detach(|| {
                let s = orphanfree::jittered_grid_for(d.domain(), d.metric(), grid, seed);
                orphanfree::walk(d, &s, |_| {})
            })
        }
    };
    Ok(WalkResult {
        report: report.map_err(errors::input)?,
    })
}
