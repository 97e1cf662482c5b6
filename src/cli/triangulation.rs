//! Writing a triangulation of the sites (`dual -o`, `mesh -o`): the format follows the
//! extension of OUT.
//!
//! - `OUT.mesh` / `OUT.meshb`: a Medit mesh (ASCII or binary) of the sites as
//!   `Vertices`, the triangles as `Triangles`, and the boundary as `Edges`: when the
//!   triangulation covers the domain box exactly, with references 1 to 4 by side
//!   (1 bottom `y = ymin`, 2 right, 3 top, 4 left) and the box's corners as `Corners`;
//!   otherwise its boundary cycles with reference 0. Beside it `OUT.sol` / `OUT.solb`
//!   holds the metric at the vertices (`SolAtVertices`, type 3, `m11 m12 m22`, as
//!   `net --medit` writes it).
//! - `OUT.vtu`: a VTK unstructured grid of the triangles with the metric at the vertices
//!   (point field `metric`) and the cell field `flag` (1 where evidence names the
//!   triangle, else 0).
//! - `OUT.json`: the same JSON object as `--json` prints.

use super::Failure;
use orphanfree::io::medit::{sol_at_points, write_mesh, write_sol, MeditMesh};
use orphanfree::io::vtk_mesh::TriangleVtu;
use orphanfree::{Domain, MetricField, Tensor};
use std::path::{Path, PathBuf};

/// What is written: the sites, the counter-clockwise triangles, the boundary cycles,
/// whether the triangles cover the domain, and one flag per triangle.
pub struct Triangulation<'a> {
    pub sites: &'a [[f64; 2]],
    pub triangles: &'a [[usize; 3]],
    pub boundary: &'a [Vec<usize>],
    pub covers_domain: bool,
    pub flags: Vec<i64>,
}

/// The output formats, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Medit,
    Vtu,
    Json,
}

/// The format of `path`, or a usage error naming the option.
pub fn format_of(path: &Path, option: &str) -> Result<Format, Failure> {
    let ending = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ending.as_deref() {
        Some("mesh" | "meshb") => Ok(Format::Medit),
        Some("vtu") => Ok(Format::Vtu),
        Some("json") => Ok(Format::Json),
        _ => Err(Failure(format!(
            "{option} {}: expected a name ending in .mesh, .meshb, .vtu or .json",
            path.display()
        ))),
    }
}

/// The solution file beside a Medit mesh: `OUT.sol` for `OUT.mesh`, `OUT.solb` for
/// `OUT.meshb`.
pub fn sol_path(mesh: &Path) -> PathBuf {
    let binary = mesh
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("meshb"));
    mesh.with_extension(if binary { "solb" } else { "sol" })
}

/// The metric at each site (rounded once per entry where interpolated), for the
/// solution and VTK files; an error names the site.
fn tensors_at(metric: &MetricField, sites: &[[f64; 2]]) -> Result<Vec<Tensor>, Failure> {
    let sol = sol_at_points(metric, sites).map_err(|e| Failure(format!("the metric at the sites: {e}")))?;
    Ok((0..sites.len()).map(|i| sol.tensor(i)).collect())
}

/// Writes `t` to `path` in the format its extension names (`json` gives the JSON text
/// to write for `.json`).
pub fn write(
    path: &Path,
    t: &Triangulation<'_>,
    metric: &MetricField,
    domain: &Domain,
    json: &dyn Fn() -> String,
) -> Result<(), Failure> {
    let fail = |e: &dyn std::fmt::Display| Failure(format!("{}: {e}", path.display()));
    match format_of(path, "-o")? {
        Format::Json => std::fs::write(path, format!("{}\n", json())).map_err(|e| fail(&e)),
        Format::Vtu => {
            let tensors = tensors_at(metric, t.sites)?;
            TriangleVtu::new(t.sites, t.triangles)
                .point_tensors("metric", &tensors)
                .cell_ints("flag", &t.flags)
                .write(path)
                .map_err(|e| Failure(e.to_string()))
        }
        Format::Medit => {
            let covered = t.covers_domain.then_some(domain);
            let mesh = MeditMesh::of_triangulation(t.sites.to_vec(), t.triangles.to_vec(), t.boundary, covered)
                .map_err(|e| fail(&e))?;
            let sol = sol_at_points(metric, t.sites).map_err(|e| fail(&e))?;
            write_mesh(path, &mesh).map_err(|e| Failure(e.to_string()))?;
            write_sol(sol_path(path), &sol).map_err(|e| Failure(e.to_string()))
        }
    }
}
