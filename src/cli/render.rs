//! `orphanfree render SOURCE -o OUT.png|OUT.svg [--certificate CERT.json | --certify]
//! [--size PX] [--ellipses] [--no-legend] [--vtk OUT.vtu]`.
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
//! refused when any item fails; nothing is written then. `--vtk OUT.vtu` also writes the picture's
//! raster, the sites and the evidence for ParaView ([`orphanfree::io::vtk`]).
//!
//! Exit status: 0 written (whatever the verdict); 2 bad input or usage: an unknown
//! extension, a file that cannot be read or written, a certificate that is not the JSON
//! of `certify --json` or does not hold for the diagram (the item named), a size out of
//! range.

use super::io_failure;
use super::source::Source;
use crate::Failure;
use clap::Args;
use orphanfree::certify::Certificate;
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
    /// The picture's longer side in pixels (the raster's; a legend adds rows below).
    #[arg(long, value_name = "PX", default_value_t = 800, value_parser = size_px)]
    pub size: usize,
    /// Draw each site's metric ellipse.
    #[arg(long)]
    pub ellipses: bool,
    /// Leave out the legend panel below the picture.
    #[arg(long)]
    pub no_legend: bool,
    /// Also write the raster (owner labels), the sites and the evidence as a VTK .vtu
    /// file for ParaView.
    #[arg(long, value_name = "OUT.vtu")]
    pub vtk: Option<PathBuf>,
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

/// Refuses a `--vtk` name that does not end in `.vtu`.
pub fn check_vtu_name(path: &Path) -> Result<(), Failure> {
    if extension(path).as_deref() == Some("vtu") {
        Ok(())
    } else {
        Err(Failure(format!(
            "{}: --vtk writes an XML UnstructuredGrid; give a name ending in .vtu",
            path.display()
        )))
    }
}

/// Runs `render`.
pub fn run(args: &RenderArgs, reader: &Reader) -> Result<ExitCode, Failure> {
    let format = format_of(&args.output)?;
    if let Some(path) = &args.vtk {
        check_vtu_name(path)?;
    }
    let diagram = args.source.diagram(reader)?;
    let certificate = evidence(args, &diagram, reader)?;
    let options = RenderOptions::default()
        .size_px(args.size)
        .ellipses(args.ellipses)
        .legend(!args.no_legend);
    let mut picture = Picture::new(&diagram, &options).map_err(|e| args.source.named(&e))?;
    if let Some(c) = &certificate {
        picture = picture.with_certificate(c).map_err(|e| args.source.named(&e))?;
    }
    let bytes = match format {
        Format::Png => picture.to_png(),
        Format::Svg => picture.to_svg().into_bytes(),
    };
    std::fs::write(&args.output, bytes)
        .map_err(|e| Failure(format!("{}: cannot write the file: {e}", args.output.display())))?;
    if let Some(path) = &args.vtk {
        write_vtk(path, &diagram, picture.raster(), certificate.as_ref())?;
    }
    let (width, height) = picture.size_px();
    let verdict = certificate
        .as_ref()
        .map(|c| format!(", certificate: {}", c.verdict.as_str()))
        .unwrap_or_default();
    super::print_text(&format!(
        "wrote {}: {width} x {height} pixels{verdict}\n",
        args.output.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// The certificate to draw: read and re-verified, run, or none.
fn evidence(args: &RenderArgs, diagram: &Diagram, reader: &Reader) -> Result<Option<Certificate>, Failure> {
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
        let certificate =
            super::certify_quietly(diagram, super::certify::DEFAULT_MAX_DEPTH).map_err(|e| args.source.named(&e))?;
        return Ok(Some(certificate));
    }
    Ok(None)
}

/// Writes the `.vtu` of `raster`, the sites and the evidence.
pub fn write_vtk(
    path: &Path,
    diagram: &Diagram,
    raster: &Raster,
    certificate: Option<&Certificate>,
) -> Result<(), Failure> {
    orphanfree::io::write_vtu(path, diagram, raster, certificate).map_err(|e| Failure(format!("--vtk: {e}")))
}

/// The raster `render --size size_px` would draw for `diagram` (longer side `size_px`,
/// the domain's aspect ratio), for `certify --vtk`.
pub fn raster_for(diagram: &Diagram, size_px: usize) -> Result<Raster, Failure> {
    let options = RenderOptions::default().size_px(size_px).legend(false);
    let picture = Picture::new(diagram, &options).map_err(|e| Failure(format!("--vtk: {e}")))?;
    Ok(picture.raster().clone())
}
