//! Pictures: `render`.

use crate::certificate::Certificate;
use crate::diagram::Diagram;
use crate::dual::Dual;
use crate::errors;
use orphanfree::dual::DualOptions;
use orphanfree::render::{Picture, RenderOptions, MAX_SIDE_PX};
use orphanfree::CertifyOptions;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// `path`'s extension in lower case.
fn extension(path: &Path) -> Option<String> {
    Some(path.extension()?.to_str()?.to_ascii_lowercase())
}

/// What a `vtk` file holds, by its extension (as `render --vtk`).
#[derive(Clone, Copy, PartialEq, Eq)]
enum VtkFile {
    /// `.vti`: the raster of owner labels as ImageData.
    Raster,
    /// `.vtu`: the sites and the evidence as an UnstructuredGrid.
    Evidence,
}

/// `vtk`'s files: `None`, one path, or a sequence of paths, each ending in `.vti` or
/// `.vtu`.
fn vtk_files(vtk: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(PathBuf, VtkFile)>> {
    let Some(vtk) = vtk else {
        return Ok(Vec::new());
    };
    let paths: Vec<PathBuf> = match vtk.extract::<PathBuf>() {
        Ok(one) => vec![one],
        Err(_) => vtk
            .try_iter()
            .map_err(|_| errors::type_error("vtk: expected a path or a sequence of paths"))?
            .map(|item| item?.extract::<PathBuf>())
            .collect::<PyResult<_>>()?,
    };
    paths
        .into_iter()
        .map(|path| match extension(&path).as_deref() {
            Some("vti") => Ok((path, VtkFile::Raster)),
            Some("vtu") => Ok((path, VtkFile::Evidence)),
            _ => Err(errors::value(format!(
                "{}: vtk writes .vti (the raster of owner labels, ImageData) or .vtu (the sites and the evidence, UnstructuredGrid); give a name ending in one of them",
                path.display()
            ))),
        })
        .collect()
}

/// The dual to draw: `dual=True` computes it, a :class:`Dual` is drawn as it is.
enum DualArg<'py> {
    None,
    Compute,
    Given(Bound<'py, Dual>),
}

fn dual_arg<'py>(dual: Option<&Bound<'py, PyAny>>) -> PyResult<DualArg<'py>> {
    let Some(dual) = dual else {
        return Ok(DualArg::None);
    };
    if let Ok(given) = dual.cast::<Dual>() {
        return Ok(DualArg::Given(given.clone()));
    }
    match dual.extract::<bool>() {
        Ok(true) => Ok(DualArg::Compute),
        Ok(false) => Ok(DualArg::None),
        Err(_) => Err(errors::type_error("dual: expected True, False or a Dual")),
    }
}

/// Draws ``diagram`` to ``path`` as ``orphanfree render`` does, PNG or SVG by the
/// extension: each region in its own colour, decided exactly per pixel centre (ties
/// and label changes drawn as a dark boundary), the sites, optionally their numbers and
/// the metric ellipses, a legend, a certificate's evidence (orphan pieces in their
/// site's colour, hatched and linked to it, witness segments, undecided cells) and the
/// dual triangulation on top.
///
/// - ``certificate``: a :class:`Certificate` to draw; it is first re-verified against
///   the diagram (:meth:`Certificate.check`: ``ValueError`` and nothing written when it
///   does not hold);
/// - ``certify=True``: run :func:`certify` (its defaults) and draw its evidence; with a
///   dual, the evidence drawn is that of the certificate the dual was built on;
/// - ``dual``: ``True`` computes :func:`dual` (its defaults) and draws it, a
///   :class:`Dual` computed for this ``diagram`` (the same object) is drawn as it is:
///   its edges, the triangles, edges
///   and vertices its embedding evidence names, its undecided cells, its verdict in the
///   legend;
/// - ``size``: the picture's longer side in pixels (1 to 16384); ``ellipses``: draw each
///   site's metric ellipse, at ``ellipse_scale`` (positive: each ellipse is
///   ``(x - v)^T Q_v (x - v) = ellipse_scale^2``; default: the command line's, about a
///   third of the sites' spacing, stated in the legend); ``labels``: write each site's
///   number beside its dot where it fits; ``legend``: the panel below;
/// - ``vtk``: a path or a sequence of paths, each also written for ParaView by its
///   extension: ``.vti`` the picture's raster of owner labels (ImageData, cell fields
///   ``owner`` and ``tied``), ``.vtu`` the sites and the evidence (UnstructuredGrid).
///
/// Returns the image's ``(width, height)`` in pixels.
#[pyfunction]
#[pyo3(signature = (diagram, path, certificate = None, *, certify = false, dual = None, size = 800, ellipses = false, ellipse_scale = None, labels = false, legend = true, vtk = None))]
#[allow(clippy::too_many_arguments)]
pub fn render(
    py: Python<'_>,
    diagram: &Bound<'_, Diagram>,
    path: PathBuf,
    certificate: Option<&Bound<'_, Certificate>>,
    certify: bool,
    dual: Option<&Bound<'_, PyAny>>,
    size: usize,
    ellipses: bool,
    ellipse_scale: Option<f64>,
    labels: bool,
    legend: bool,
    vtk: Option<&Bound<'_, PyAny>>,
) -> PyResult<(usize, usize)> {
    let svg = match extension(&path).as_deref() {
        Some("png") => false,
        Some("svg") => true,
        _ => {
            return Err(errors::value(format!(
                "{}: unknown picture format; give a name ending in .png or .svg",
                path.display()
            )))
        }
    };
    let vtk = vtk_files(vtk)?;
    let dual = dual_arg(dual)?;
    if certificate.is_some() && certify {
        return Err(errors::value("give a certificate or certify=True, not both"));
    }
    if !(1..=MAX_SIDE_PX).contains(&size) {
        return Err(errors::value(format!(
            "size: {size}: expected 1 to {MAX_SIDE_PX} pixels"
        )));
    }
    if let Some(s) = ellipse_scale {
        if !(s.is_finite() && s > 0.0) {
            return Err(errors::value(format!(
                "ellipse_scale: {s:?}: expected a positive number"
            )));
        }
        if !ellipses {
            return Err(errors::value("ellipse_scale: draws nothing without ellipses=True"));
        }
    }
    if let DualArg::Given(du) = &dual {
        if !du.get().diagram.bind(py).is(diagram) {
            return Err(errors::value(
                "dual: this Dual was computed for another Diagram; give the diagram it was computed for",
            ));
        }
    }
    let d = &diagram.get().inner;
    let given = certificate.map(|c| c.get());
    let given_dual = match &dual {
        DualArg::Given(du) => Some(du.get()),
        _ => None,
    };
    let compute_dual = matches!(dual, DualArg::Compute);
    let run = py.detach(|| {
        let computed = if compute_dual {
            Some(orphanfree::dual::dual(d, &DualOptions::default()).map_err(errors::input)?)
        } else {
            None
        };
        let drawn_dual = computed.as_ref().or(given_dual.map(|du| &du.inner));
        let owned;
        let evidence = match given {
            Some(c) => {
                c.checked(d).map_err(|e| {
                    errors::value(format!(
                        "the certificate does not hold for this diagram: {e}; nothing was drawn"
                    ))
                })?;
                Some(&c.inner)
            }
            None if certify => match drawn_dual {
                Some(du) => Some(&du.certificate),
                None => {
                    owned = orphanfree::certify(d, &CertifyOptions::default());
                    Some(&owned)
                }
            },
            None => None,
        };
        let mut options = RenderOptions::default()
            .size_px(size)
            .ellipses(ellipses)
            .labels(labels)
            .legend(legend);
        if let Some(s) = ellipse_scale {
            options = options.ellipse_radius(s);
        }
        let mut picture = Picture::new(d, &options).map_err(errors::value)?;
        if let Some(c) = evidence {
            picture = picture.with_certificate(c).map_err(errors::value)?;
        }
        if let Some(du) = drawn_dual {
            picture = picture.with_dual(du).map_err(errors::value)?;
        }
        let bytes = if svg {
            picture.to_svg().into_bytes()
        } else {
            picture.to_png()
        };
        std::fs::write(&path, bytes)
            .map_err(|e| errors::os(&e, format!("{}: cannot write the file: {e}", path.display())))?;
        for (file, kind) in &vtk {
            match kind {
                VtkFile::Raster => orphanfree::io::write_vti(file, picture.raster()),
                VtkFile::Evidence => orphanfree::io::write_vtu(file, d, evidence),
            }
            .map_err(errors::io)?;
        }
        Ok::<_, PyErr>(picture.size_px())
    })?;
    Ok(run)
}
