//! `orphanfree render SOURCE -o OUT.png|OUT.svg [--certificate CERT.json | --certify]
//! [--dual] [--size PX] [--ellipses [--ellipse-scale S]] [--labels] [--no-legend]
//! [--vtk OUT.vti|OUT.vtu]...`.
//!
//! SOURCE is `INPUT.json` or `--mesh M --sol S --distance ls|dw --sites F [--domain B]`
//! ([`super::source::Source`]). The picture is [`orphanfree::render::Picture`]'s, byte
//! for byte: the CLI adds only the reading, the checks and the writing.
//!
//! The format follows the extension of `-o` (`.png` or `.svg`, any case). Evidence comes
//! from `--certificate CERT.json` (what `certify --json` prints), or from `--certify`,
//! which runs the certificate with `certify`'s defaults. A read certificate is
//! re-verified against the diagram first
//! ([`orphanfree::io::certificate::CertificateFile::check`]: the site count, every
//! witness exactly, every orphan point's owner, the verdict against its evidence) and
//! refused when any item fails; nothing is written then. `--dual` computes the dual
//! triangulation ([`orphanfree::dual::dual`], on a certificate with `certify`'s
//! defaults) and draws it; with `--certify` too, the evidence drawn is that of the
//! certificate the dual was built on, so the certificate runs once. Each `--vtk` writes
//! one file for ParaView, its extension picking the content ([`orphanfree::io::vti`],
//! [`orphanfree::io::vtk`]): `.vti` the picture's raster of owner labels, `.vtu` the
//! sites and the evidence.
//!
//! Exit status: 0 written (whatever the verdict); 2 bad input or usage: an unknown
//! extension, a file that cannot be read or written, a certificate that is not the JSON
//! of `certify --json` or does not hold for the diagram (the item named), a size or an
//! ellipse scale out of range.

use super::io_failure;
use super::source::Source;
use super::Failure;
use clap::Args;
use orphanfree::certify::{Certificate, CertifyOptions};
use orphanfree::dual::{dual, Dual, DualOptions};
use orphanfree::io::Reader;
use orphanfree::render::{Picture, Raster, RenderOptions, MAX_SIDE_PX};
use orphanfree::Diagram;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `render`.
#[derive(Args)]
pub struct RenderArgs {
    /// The diagram: INPUT.json, or --mesh, --sol, --distance, --sites [--domain].
    #[command(flatten)]
    pub source: Source,
    /// Write the picture here; the extension decides the format: .png or .svg.
    #[arg(short = 'o', long = "output", value_name = "OUT.png|OUT.svg")]
    pub output: PathBuf,
    /// Draw this certificate's evidence (the JSON of `certify --json`), after
    /// re-verifying every witness and orphan point against the diagram.
    #[arg(long, value_name = "CERT.json", conflicts_with = "certify")]
    pub certificate: Option<PathBuf>,
    /// Run the certificate (with `certify`'s default options) and draw its evidence.
    #[arg(long)]
    pub certify: bool,
    /// Compute the dual triangulation (on a certificate with `certify`'s default
    /// options) and draw it: its edges as dark green segments between the sites, the
    /// triangles, edges and vertices its embedding evidence names (flat, inverted,
    /// non-manifold, crossing) in magenta, its undecided cells outlined in teal, and its
    /// verdict (embedded, not embedded, undecided) in the legend. With --certify, the
    /// evidence drawn is that of the certificate the dual was built on.
    #[arg(long)]
    pub dual: bool,
    /// The picture's longer side in pixels (the raster's; a legend adds rows below).
    #[arg(long, value_name = "PX", default_value_t = 800, value_parser = size_px)]
    pub size: usize,
    /// Draw each site's metric ellipse: the unit ball of the metric at the site, times
    /// one scale for all sites, stated in the legend.
    #[arg(long)]
    pub ellipses: bool,
    /// The ellipses' scale S (positive): each ellipse is {x : (x - v)^T Q_v (x - v) = S^2}.
    /// Default: the smaller of 0.35 times the spacing of the sites spread evenly in the
    /// metric and the largest scale at which every ellipse's bounding box spans at most
    /// a quarter of the domain's width and of its height.
    #[arg(long, value_name = "S", requires = "ellipses", value_parser = positive)]
    pub ellipse_scale: Option<f64>,
    /// Write each site's number (its index, as in every text output) beside its dot,
    /// dark on a white halo. Sites in index order: a number goes to the first of four
    /// places (upper right, lower right, upper left, lower left) where it stays inside
    /// the picture and covers no other site's dot and no number placed before; it is
    /// tried smaller (down to 8 pixels high) before it is left out where sites are too
    /// dense, and the legend says how many were drawn.
    #[arg(long)]
    pub labels: bool,
    /// Leave out the legend panel below the picture.
    #[arg(long)]
    pub no_legend: bool,
    /// Also write a VTK file for ParaView; the extension picks the content: .vti the
    /// picture's raster as ImageData with the cell fields owner (the nearest site,
    /// decided exactly) and tied; .vtu the sites and the evidence (orphans, witness
    /// segments, undecided cells) as an UnstructuredGrid. Repeat for both.
    #[arg(long, value_name = "OUT.vti|OUT.vtu")]
    pub vtk: Vec<PathBuf>,
}

/// A positive, finite number.
fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("{text:?}: expected a positive number")),
    }
}

/// A raster side: 1 to [`MAX_SIDE_PX`].
pub fn size_px(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if (1..=MAX_SIDE_PX).contains(&n) => Ok(n),
        _ => Err(format!("{text:?}: expected a number of pixels from 1 to {MAX_SIDE_PX}")),
    }
}

/// The picture formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

/// The format named by `path`'s extension.
fn format_of(path: &Path) -> Result<Format, Failure> {
    match extension(path).as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => Err(Failure(format!(
            "{}: unknown picture format; -o needs a name ending in .png or .svg",
            path.display()
        ))),
    }
}

/// `path`'s extension in lower case.
fn extension(path: &Path) -> Option<String> {
    Some(path.extension()?.to_str()?.to_ascii_lowercase())
}

/// What a `--vtk` file holds, by its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VtkFile {
    /// `.vti`: the raster of owner labels as ImageData.
    Raster,
    /// `.vtu`: the sites and the evidence as an UnstructuredGrid.
    Evidence,
}

/// The content of each `--vtk` name, or an error naming one that ends in neither `.vti`
/// nor `.vtu`.
pub fn vtk_files(paths: &[PathBuf]) -> Result<Vec<(PathBuf, VtkFile)>, Failure> {
    paths
        .iter()
        .map(|path| match extension(path).as_deref() {
            Some("vti") => Ok((path.clone(), VtkFile::Raster)),
            Some("vtu") => Ok((path.clone(), VtkFile::Evidence)),
            _ => Err(Failure(format!(
                "{}: --vtk writes .vti (the raster of owner labels, ImageData) or .vtu (the sites and the evidence, UnstructuredGrid); give a name ending in one of them",
                path.display()
            ))),
        })
        .collect()
}

/// Writes each `--vtk` file: the raster (made by `raster` when first needed) or the
/// sites and the evidence.
pub fn write_vtk(
    files: &[(PathBuf, VtkFile)],
    diagram: &Diagram,
    raster: impl FnOnce() -> Result<Raster, Failure>,
    certificate: Option<&Certificate>,
) -> Result<(), Failure> {
    let mut raster = Some(raster);
    let mut made: Option<Raster> = None;
    for (path, kind) in files {
        match kind {
            VtkFile::Raster => {
                if made.is_none() {
                    let make = raster
                        .take()
                        .expect("the raster is made once: this is a bug in orphanfree");
                    made = Some(make()?);
                }
                let r = made.as_ref().expect("made above: this is a bug in orphanfree");
                orphanfree::io::write_vti(path, r).map_err(|e| Failure(format!("--vtk: {e}")))?;
            }
            VtkFile::Evidence => {
                orphanfree::io::write_vtu(path, diagram, certificate).map_err(|e| Failure(format!("--vtk: {e}")))?
            }
        }
    }
    Ok(())
}

/// Runs `render`.
pub fn run(args: &RenderArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    let format = format_of(&args.output)?;
    let vtk = vtk_files(&args.vtk)?;
    let diagram = args.source.diagram(reader)?;
    let dual = if args.dual {
        Some(dual(&diagram, &DualOptions::default()).map_err(|e| args.source.named(&e))?)
    } else {
        None
    };
    let certificate = evidence(args, &diagram, reader, dual.as_ref())?;
    let mut options = RenderOptions::default()
        .size_px(args.size)
        .ellipses(args.ellipses)
        .labels(args.labels)
        .legend(!args.no_legend);
    if let Some(s) = args.ellipse_scale {
        options = options.ellipse_radius(s);
    }
    let mut picture = Picture::new(&diagram, &options).map_err(|e| args.source.named(&e))?;
    if let Some(c) = &certificate {
        picture = picture.with_certificate(c).map_err(|e| args.source.named(&e))?;
    }
    if let Some(d) = &dual {
        picture = picture.with_dual(d).map_err(|e| args.source.named(&e))?;
    }
    let bytes = match format {
        Format::Png => picture.to_png(),
        Format::Svg => picture.to_svg().into_bytes(),
    };
    std::fs::write(&args.output, bytes)
        .map_err(|e| Failure(format!("{}: cannot write the file: {e}", args.output.display())))?;
    write_vtk(&vtk, &diagram, || Ok(picture.raster().clone()), certificate.as_ref())?;
    let (width, height) = picture.size_px();
    let verdict = certificate
        .as_ref()
        .map(|c| format!(", certificate: {}", c.verdict.as_str()))
        .unwrap_or_default();
    let dual_verdict = dual
        .as_ref()
        .map(|d| format!(", dual: {}", d.verdict.as_str()))
        .unwrap_or_default();
    super::print_text(&format!(
        "wrote {}: {width} x {height} pixels{verdict}{dual_verdict}\n",
        args.output.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// The certificate to draw: read and re-verified, run, or none.
fn evidence(
    args: &RenderArgs,
    diagram: &Diagram,
    reader: &Reader,
    dual: Option<&Dual>,
) -> Result<Option<Certificate>, Failure> {
    if let Some(path) = &args.certificate {
        let file = reader.certificate(path).map_err(|e| io_failure(path, e))?;
        file.check(diagram).map_err(|e| {
            Failure(format!(
                "{}: {e}; was it made for {}? Nothing was drawn",
                path.display(),
                args.source.label()
            ))
        })?;
        return Ok(Some(file.certificate));
    }
    if args.certify {
        if let Some(d) = dual {
            return Ok(Some(d.certificate.clone()));
        }
        let certificate = super::certify_quietly(diagram, CertifyOptions::DEFAULT_MAX_DEPTH);
        return Ok(Some(certificate));
    }
    Ok(None)
}

/// The raster `render --size size_px` would draw for `diagram` (longer side `size_px`,
/// the domain's aspect ratio), for `certify --vtk`.
pub fn raster_for(diagram: &Diagram, size_px: usize) -> Result<Raster, Failure> {
    let options = RenderOptions::default().size_px(size_px).legend(false);
    let picture = Picture::new(diagram, &options).map_err(|e| Failure(format!("--vtk: {e}")))?;
    Ok(picture.raster().clone())
}
