//! Greedy asymmetric eps-nets (`net`, `Net`) and the paper's theorems (`theorem`).

use crate::arrays;
use crate::certificate::Certificate;
use crate::diagram::{distance_name, distance_of, domain_of, domain_tuple, Diagram};
use crate::errors;
use crate::metric::{field_of, sol_path};
use numpy::{PyArray1, PyArray2};
use orphanfree::certify::Verdict;
use orphanfree::io::medit::{sol_at_points, write_mesh, write_sol, MeditMesh};
use orphanfree::io::{format_input, InputParts, NetBoundary, NetInfo};
use orphanfree::net::{Boundary, Candidates, Judge, Judged, NetBuilder, Packing, SearchError, StopAt, TheoremCheck};
use orphanfree::{CertifyOptions, Distance, Domain, InputError, MetricField};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// The largest count, site limit and candidate count, as the command line's.
const MAX_SITES: usize = 1 << 24;

/// The certificate the command line runs for a net (`certify_quietly`: the library's
/// defaults but for `max_depth`).
fn certify_quietly(d: &orphanfree::Diagram, max_depth: u32) -> (orphanfree::Certificate, f64) {
    let start = Instant::now();
    let c = orphanfree::certify(d, &CertifyOptions::default().max_depth(max_depth));
    (c, start.elapsed().as_secs_f64())
}

/// `until_certified`'s judge: the certificate.
struct Certifier<'a> {
    distance: Distance,
    domain: Domain,
    metric: &'a MetricField,
    max_depth: u32,
}

impl Judge for Certifier<'_> {
    type Evidence = (orphanfree::Certificate, f64);
    type Error = InputError;

    fn judge(&mut self, net: &orphanfree::net::Net) -> Result<Judged<Self::Evidence>, InputError> {
        let d = orphanfree::Diagram::new(self.distance, self.domain, net.sites.clone(), self.metric.clone())?;
        let (c, seconds) = certify_quietly(&d, self.max_depth);
        Ok(Judged {
            accepted: c.verdict == Verdict::Certified,
            verdict: c.verdict.as_str(),
            evidence: (c, seconds),
        })
    }
}

/// A greedy asymmetric eps-net (:func:`net`): the sites in insertion order (boundary
/// sites first, then the seeds, then the greedy sites), with the rigorous cover bound
/// over the candidate points and the exact packing verdict at that bound.
#[pyclass(frozen, module = "orphanfree")]
pub struct Net {
    net: orphanfree::net::Net,
    distance: Distance,
    domain: Domain,
    field: Arc<MetricField>,
    metric: Py<PyAny>,
    certificate: Option<Py<Certificate>>,
    eps_bound: Option<f64>,
    certify_runs: usize,
}

#[pymethods]
impl Net {
    /// The sites, ``(N, 2)`` float64.
    #[getter]
    fn sites<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::from_rows(py, self.net.sites.clone())
    }

    /// The number of sites.
    #[getter]
    fn count(&self) -> usize {
        self.net.count
    }

    /// A rigorous upper bound of ``max over candidates c of min_v D(v, c)`` (``inf``
    /// when it overflows float64). A cover radius over the candidates only: the
    /// whole-domain bound is :attr:`eps_bound`.
    #[getter]
    fn eps(&self) -> f64 {
        self.net.eps
    }

    /// The certificate's rigorous cover bound over the whole domain, with ``bound=True``
    /// or ``until_certified=True``; else ``None``.
    #[getter]
    fn eps_bound(&self) -> Option<f64> {
        self.eps_bound
    }

    /// The certificate of the net's diagram, with ``bound=True`` or
    /// ``until_certified=True``; else ``None``.
    #[getter]
    fn certificate(&self, py: Python<'_>) -> Option<Py<Certificate>> {
        self.certificate.as_ref().map(|c| c.clone_ref(py))
    }

    /// How many certificates ``until_certified=True`` ran (else 0 or 1).
    #[getter]
    fn certify_runs(&self) -> usize {
        self.certify_runs
    }

    /// Whether the asymmetric packing holds at :attr:`eps` (decided exactly): every pair
    /// has ``D(v, w) > eps`` or ``D(w, v) > eps``.
    #[getter]
    fn packing_holds(&self) -> bool {
        self.net.packing.holds()
    }

    /// The lexicographically smallest pair ``(i, j)`` violating the packing, or ``None``.
    #[getter]
    fn packing_violation(&self) -> Option<(usize, usize)> {
        match self.net.packing {
            Packing::Holds => None,
            Packing::Violated { i, j } => Some((i, j)),
        }
    }

    /// How many of the first sites are boundary sites (``boundary=``; else 0): the
    /// corners ``(xmin, ymin)``, ``(xmax, ymin)``, ``(xmax, ymax)``, ``(xmin, ymax)``,
    /// then each side's sites counter-clockwise.
    #[getter]
    fn boundary_sites(&self) -> usize {
        self.net.boundary.map_or(0, |b| b.count)
    }

    /// The side ratio of a boundary-conforming net, else ``None``.
    #[getter]
    fn side_ratio(&self) -> Option<f64> {
        self.net.boundary.map(|b| b.side_ratio)
    }

    /// How many candidate points the net was chosen from.
    #[getter]
    fn candidates(&self) -> usize {
        self.net.candidates
    }

    /// The approximate cover radius after each insertion, ``(N,)`` float64 (estimates,
    /// for plots).
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arrays::from_vec(py, self.net.history.clone())
    }

    /// ``"ls"`` or ``"dw"``.
    #[getter]
    fn distance(&self) -> &'static str {
        distance_name(self.distance)
    }

    /// ``((xmin, ymin), (xmax, ymax))``.
    #[getter]
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        domain_tuple(&self.domain)
    }

    /// The metric the net was built for.
    #[getter]
    fn metric(&self, py: Python<'_>) -> Py<PyAny> {
        self.metric.clone_ref(py)
    }

    /// The net's :class:`Diagram`.
    fn diagram(&self, py: Python<'_>) -> PyResult<Diagram> {
        Diagram::build(
            py,
            self.distance,
            self.domain,
            self.net.sites.clone(),
            (*self.field).clone(),
            Some(self.metric.clone_ref(py)),
        )
    }

    /// The net as the complete ``INPUT.json`` that ``orphanfree net`` writes: the
    /// distance, domain and metric, the net as ``sites`` and ``"net": {"eps",
    /// "eps_bound", "count", "boundary"}``.
    fn to_json(&self) -> PyResult<String> {
        let parts = InputParts {
            distance: self.distance,
            domain: self.domain,
            sites: Some(self.net.sites.clone()),
            metric: (*self.field).clone(),
            net: Some(NetInfo {
                eps: self.net.eps,
                eps_bound: self.eps_bound,
                count: self.net.count,
                boundary: self.net.boundary.map(|b| NetBoundary {
                    sites: b.count,
                    side_ratio: b.side_ratio,
                }),
            }),
        };
        format_input(&parts).map_err(errors::input)
    }

    /// Writes the net for a mesher as ``orphanfree net --medit`` does: ``mesh`` holds the
    /// sites as ``Vertices`` (reference 1 for boundary sites, 0 for the others; no
    /// triangles), ``sol`` the metric at them (``SolAtVertices``, type 3). Binary for
    /// ``.meshb``; ``sol`` defaults to ``mesh`` with the ending ``.sol`` (``.solb``).
    #[pyo3(signature = (mesh, sol = None))]
    fn write_medit(&self, py: Python<'_>, mesh: PathBuf, sol: Option<PathBuf>) -> PyResult<()> {
        let sol = sol.unwrap_or_else(|| sol_path(&mesh));
        let boundary = self.boundary_sites();
        let refs = (0..self.net.sites.len()).map(|i| i64::from(i < boundary)).collect();
        let medit =
            MeditMesh::with_references(self.net.sites.clone(), refs, Vec::new(), Vec::new()).map_err(errors::value)?;
        let values = sol_at_points(&self.field, &self.net.sites).map_err(errors::value)?;
        py.detach(|| write_mesh(&mesh, &medit).and_then(|()| write_sol(&sol, &values)))
            .map_err(errors::io)
    }

    fn __len__(&self) -> usize {
        self.net.count
    }

    fn __repr__(&self) -> String {
        format!(
            "Net(count={}, eps={:?}, eps_bound={}, boundary_sites={}, packing_holds={})",
            self.net.count,
            self.net.eps,
            errors::py_opt(self.eps_bound),
            self.boundary_sites(),
            errors::py_bool(self.net.packing.holds())
        )
    }
}

/// The boundary mode of `boundary=`: `False`, `True` (side ratio 0.5) or a side ratio.
fn boundary_of(boundary: &Bound<'_, PyAny>) -> PyResult<Option<Boundary>> {
    if let Ok(b) = boundary.extract::<bool>() {
        return Ok(b.then(Boundary::default));
    }
    let r: f64 = boundary
        .extract()
        .map_err(|_| errors::value("boundary: expected True, False or a side ratio (a number > 0)"))?;
    if !(r.is_finite() && r > 0.0) {
        return Err(errors::value(format!(
            "boundary: side ratio {r:?} is not a finite ratio > 0"
        )));
    }
    Ok(Some(Boundary { side_ratio: r }))
}

/// Builds a greedy asymmetric eps-net of ``metric`` over the domain (farthest point,
/// site first), as ``orphanfree net``: give exactly one stop rule, ``count`` (sites,
/// seeds included; more only past exact ties), ``eps`` (the cover radius over the
/// candidates, a distance) or ``until_certified=True`` (grow the net until
/// :func:`certify` proves its diagram orphan-free, then bisect to the smallest
/// certified count of that sequence: not a proven minimum).
///
/// - ``distance``, ``domain``: as for :class:`Diagram`;
/// - ``seeds``: ``(S, 2)`` sites the net starts from;
/// - ``boundary``: ``True`` or a side ratio ``R`` (default 0.5 with ``True``) starts the
///   net with the domain's corners and a net of each side whose gaps are at most
///   ``R * eps`` both ways, for meshers (:attr:`Net.boundary_sites` says how many);
/// - ``bound=True``: also run the certificate for the whole-domain bound
///   :attr:`Net.eps_bound`;
/// - ``candidates``: at least this many candidate points (default about 10 per site);
///   ``seed``: the candidate grid's jitter; ``max_count``: the site limit;
///   ``max_depth``: the certificate's depth limit.
///
/// The same arguments give the same net as the command line, site for site. Raises
/// ``ValueError`` for bad input and ``RuntimeError`` when the stop rule needs more than
/// ``max_count`` sites or ``until_certified`` finds no certified net.
#[pyfunction]
#[pyo3(signature = (metric, count = None, eps = None, *, distance = "ls", domain = None, seeds = None, boundary = None, until_certified = false, bound = false, candidates = None, seed = 1, max_count = 1_000_000, max_depth = 10))]
#[allow(clippy::too_many_arguments)]
pub fn net(
    py: Python<'_>,
    metric: &Bound<'_, PyAny>,
    count: Option<usize>,
    eps: Option<f64>,
    distance: &str,
    domain: Option<&Bound<'_, PyAny>>,
    seeds: Option<&Bound<'_, PyAny>>,
    boundary: Option<&Bound<'_, PyAny>>,
    until_certified: bool,
    bound: bool,
    candidates: Option<usize>,
    seed: u64,
    max_count: usize,
    max_depth: u32,
) -> PyResult<Net> {
    let field = field_of(metric)?;
    let distance = distance_of(distance)?;
    let domain = domain_of(domain, &field)?;
    let seeds = match seeds {
        Some(s) => arrays::rows::<2>(s, "seeds", "S")?,
        None => Vec::new(),
    };
    let boundary = match boundary {
        Some(b) => boundary_of(b)?,
        None => None,
    };
    let rules = usize::from(count.is_some()) + usize::from(eps.is_some()) + usize::from(until_certified);
    if rules != 1 {
        return Err(errors::value(
            "give exactly one stop rule: count=N, eps=E or until_certified=True",
        ));
    }
    if !(1..=MAX_SITES).contains(&max_count) {
        return Err(errors::value(format!(
            "max_count: {max_count}: expected 1 to {MAX_SITES}"
        )));
    }
    if let Some(n) = count {
        if n == 0 || n > max_count {
            return Err(errors::value(format!(
                "count: {n}: expected 1 to the site limit max_count = {max_count}"
            )));
        }
    }
    if let Some(e) = eps {
        if !(e.is_finite() && e >= 0.0) {
            return Err(errors::value(format!("eps: {e:?} is not a finite radius >= 0")));
        }
    }
    if let Some(k) = candidates {
        if !(1..=MAX_SITES).contains(&k) {
            return Err(errors::value(format!("candidates: {k}: expected 1 to {MAX_SITES}")));
        }
    }
    if max_depth > orphanfree::certify::CertifyOptions::MAX_DEPTH {
        return Err(errors::value(format!(
            "max_depth: {max_depth}: expected 0 to {}",
            orphanfree::certify::CertifyOptions::MAX_DEPTH
        )));
    }
    if until_certified && seeds.len() > max_count {
        return Err(errors::value(format!(
            "max_count: {max_count} is less than the {} seeds",
            seeds.len()
        )));
    }
    let outcome = py.detach(|| {
        if !seeds.is_empty() {
            // the seeds as a diagram: errors name "site i", as the command line's do
            orphanfree::Diagram::new(distance, domain, seeds.clone(), (*field).clone()).map_err(SearchError::Judge)?;
        }
        let mut builder = NetBuilder::new(distance, domain, &field)
            .jitter_seed(seed)
            .seeds(seeds.clone())
            .max_sites(max_count);
        if let Some(b) = boundary {
            builder = builder.boundary(b);
        }
        if until_certified {
            let mut judge = Certifier {
                distance,
                domain,
                metric: &field,
                max_depth,
            };
            let found = builder.smallest_accepted(candidates, &mut judge)?;
            Ok((found.net, Some(found.evidence), found.judged))
        } else {
            let stop = match (count, eps) {
                (Some(n), _) => StopAt::Count(n),
                (None, Some(e)) => StopAt::Eps(e),
                (None, None) => unreachable!("one stop rule was checked"),
            };
            let candidates = candidates.map_or(Candidates::Auto, Candidates::Count);
            let net = builder.candidates(candidates).stop(stop).build()?;
            if bound {
                let d = orphanfree::Diagram::new(distance, domain, net.sites.clone(), (*field).clone())
                    .map_err(SearchError::Judge)?;
                let c = certify_quietly(&d, max_depth);
                Ok((net, Some(c), 1))
            } else {
                Ok((net, None, 0))
            }
        }
    });
    let (net, certificate, certify_runs) = outcome.map_err(|e: SearchError<InputError>| match e {
        SearchError::Net(e) => errors::net(e),
        SearchError::Judge(e) => errors::input(e),
        other @ (SearchError::CandidatesExhausted { .. } | SearchError::LimitReached { .. }) => {
            PyRuntimeError::new_err(other.to_string())
        }
    })?;
    let sites = net.sites.len();
    let certificate = match certificate {
        Some((inner, seconds)) => Some(Py::new(py, Certificate { inner, sites, seconds })?),
        None => None,
    };
    let eps_bound = certificate.as_ref().map(|c| c.get().inner.stats.eps_upper);
    Ok(Net {
        net,
        distance,
        domain,
        field,
        metric: metric.clone().unbind(),
        certificate,
        eps_bound,
        certify_runs,
    })
}

/// Whether Theorem 1 (Du/Wang) or Theorem 2 (Labelle/Shewchuk) proves the diagram
/// orphan-free a priori (:func:`theorem`). A number that is not finite is ``None``, as
/// ``null`` in ``orphanfree theorem --json``.
#[pyclass(frozen, module = "orphanfree")]
pub struct Theorem {
    check: TheoremCheck,
    per_site: bool,
}

fn finite(x: Option<f64>) -> Option<f64> {
    x.filter(|x| x.is_finite())
}

#[pymethods]
impl Theorem {
    /// 1 (Du/Wang) or 2 (Labelle/Shewchuk).
    #[getter]
    fn theorem(&self) -> u32 {
        match self.check.distance {
            Distance::DuWang => 1,
            Distance::LabelleShewchuk => 2,
        }
    }

    /// The rigorous whole-domain cover bound used (``None`` when it overflows).
    #[getter]
    fn eps(&self) -> Option<f64> {
        finite(Some(self.check.eps))
    }

    /// Whether the sites are an asymmetric eps-net at ``eps`` (the packing decided
    /// exactly; the cover holds by construction of ``eps``).
    #[getter]
    fn is_net(&self) -> bool {
        self.check.is_net
    }

    /// The pair ``(i, j)`` violating the packing, or ``None``.
    #[getter]
    fn packing_violation(&self) -> Option<(usize, usize)> {
        match self.check.packing {
            Packing::Holds => None,
            Packing::Violated { i, j } => Some((i, j)),
        }
    }

    /// A sampled lower estimate of sigma, the metric's maximum variation (context only;
    /// ``None`` when infinite or undefined).
    #[getter]
    fn sigma_lower(&self) -> Option<f64> {
        if self.per_site {
            None
        } else {
            finite(Some(self.check.sigma_lower))
        }
    }

    /// A rigorous upper bound of sigma, or ``None`` (a per-site or jumping
    /// piecewise-constant metric, or an overflow).
    #[getter]
    fn sigma_upper(&self) -> Option<f64> {
        finite(self.check.sigma_upper)
    }

    /// ``eps * sigma_upper``, rounded up, or ``None``.
    #[getter]
    fn product(&self) -> Option<f64> {
        finite(self.check.product)
    }

    /// The theorem's threshold (0.098684 for Du/Wang, 0.058456 for Labelle/Shewchuk).
    #[getter]
    fn threshold(&self) -> f64 {
        self.check.threshold
    }

    /// Whether the theorem applies: a net, and ``eps * sigma_upper <= threshold``
    /// (decided exactly). When it does not, this proves nothing against the diagram.
    #[getter]
    fn applies(&self) -> bool {
        self.check.theorem_applies
    }

    fn __bool__(&self) -> bool {
        self.check.theorem_applies
    }

    fn __repr__(&self) -> String {
        format!(
            "Theorem(theorem={}, applies={}, eps={}, is_net={}, sigma_upper={}, product={}, threshold={:?})",
            self.theorem(),
            errors::py_bool(self.check.theorem_applies),
            errors::py_opt(self.eps()),
            errors::py_bool(self.check.is_net),
            errors::py_opt(self.sigma_upper()),
            errors::py_opt(self.product()),
            self.check.threshold
        )
    }
}

/// Checks whether Theorem 1 (Du/Wang) or 2 (Labelle/Shewchuk) applies to ``diagram``
/// a priori, as ``orphanfree theorem``: ``eps`` is the certificate's rigorous
/// whole-domain cover bound (computed with ``max_depth`` unless given; a given ``eps``
/// must be such a bound), the packing at ``eps`` is decided exactly, and sigma is
/// bounded rigorously. Returns a :class:`Theorem`.
#[pyfunction]
#[pyo3(signature = (diagram, *, eps = None, max_depth = 10))]
pub fn theorem(py: Python<'_>, diagram: &Bound<'_, Diagram>, eps: Option<f64>, max_depth: u32) -> PyResult<Theorem> {
    if max_depth > orphanfree::certify::CertifyOptions::MAX_DEPTH {
        return Err(errors::value(format!(
            "max_depth: {max_depth}: expected 0 to {}",
            orphanfree::certify::CertifyOptions::MAX_DEPTH
        )));
    }
    let d = &diagram.get().inner;
    let check = py
        .detach(|| {
            let eps = match eps {
                Some(e) => e,
                None => certify_quietly(d, max_depth).0.stats.eps_upper,
            };
            TheoremCheck::compute(d, eps)
        })
        .map_err(errors::input)?;
    Ok(Theorem {
        check,
        per_site: matches!(d.metric(), MetricField::PerSite(_)),
    })
}
