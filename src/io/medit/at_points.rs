//! The metric at given points as a solution at vertices, `m11 m12 m22` rounded to the
//! nearest `f64`: what `orphanfree net --medit` writes next to the sites, so that a net
//! feeds back into a mesher.

use super::error::{MeditError, MeditProblem};
use super::keywords::SolLocation;
use super::model::{nearest, MeditSol};
use crate::arith::Exact;
use crate::metric::{check_mesh_range, TensorSource};
use crate::{MetricField, Tensor};
use rug::Rational;

/// The tensor of `field` at each of `points`, as a [`SolLocation::Vertices`] solution of
/// type 3 (vertex `i + 1` of the file is `points[i]`).
///
/// - [`MetricField::Uniform`]: the tensor, exactly.
/// - [`MetricField::PiecewiseConstant`]: the tensor of the triangle whose closure
///   contains the point; on an edge or vertex shared by several triangles, the one with
///   the **lowest triangle index** (0-based, file order), exactly.
/// - [`MetricField::PiecewiseLinear`]: the interpolated tensor, a rational computed
///   exactly (on a shared edge or vertex every adjacent triangle gives the same value;
///   the lowest index is used), with **each entry rounded once to the nearest `f64`**
///   (ties to an even significand). A mesh vertex gets its own tensor exactly.
/// - [`MetricField::PerSite`]: refused ([`MeditProblem::Unsupported`]): it has no value
///   away from its sites.
///
/// Errors, naming the point as `vertex i + 1` (1-based, as in the written file): a point
/// outside the mesh or outside the range of exact point location
/// ([`MeditProblem::Unsupported`]), and a rounded tensor that is not positive definite
/// ([`MeditProblem::NotPositiveDefinite`]). The exact interpolation is positive definite
/// (a convex combination of positive definite tensors), so the rounded one can fail only
/// for a nearly singular tensor, whose determinant is lost in the rounding.
///
/// Cost: one exact point location per point, and for a piecewise-linear field one
/// rational interpolation (a few dozen products of `f64`-sized rationals).
///
/// ```
/// use orphanfree::io::medit::{sol_at_points, SolValues};
/// use orphanfree::{Mesh, MetricField, PiecewiseLinear, Tensor};
/// let mesh = Mesh::grid([0.0, 0.0], [1.0, 1.0], 1, 1)?;
/// let tensors = vec![Tensor::new(1.0, 0.0, 1.0)?; 4];
/// let field = MetricField::PiecewiseLinear(PiecewiseLinear::new(mesh, tensors)?);
/// let sol = sol_at_points(&field, &[[0.25, 0.5], [1.0, 1.0]])?;
/// assert_eq!(sol.tensor(0).entries(), [1.0, 0.0, 1.0]);
/// assert!(matches!(sol.values(), SolValues::Tensors(t) if t.len() == 2));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn sol_at_points(field: &MetricField, points: &[[f64; 2]]) -> Result<MeditSol, MeditError> {
    let fail = |problem| MeditError::new(None, Some(SolLocation::Vertices.keyword()), problem);
    let tensors = points
        .iter()
        .enumerate()
        .map(|(i, &p)| tensor_at(field, p, i).map_err(fail))
        .collect::<Result<_, _>>()?;
    Ok(MeditSol::from_tensors(SolLocation::Vertices, tensors))
}

/// The tensor of `field` at `p`, point `i`: the first tensor that applies there
/// ([`MetricField::refs_at`]), an input tensor exactly or an interpolation rounded once
/// per entry.
fn tensor_at(field: &MetricField, p: [f64; 2], i: usize) -> Result<Tensor, MeditProblem> {
    let vertex = || format!("vertex {} (site {i})", i + 1);
    let unsupported = |what| MeditProblem::Unsupported { what };
    if let MetricField::PerSite(_) = field {
        return Err(unsupported(
            "a per-site metric has no tensor away from its sites; nothing to write".into(),
        ));
    }
    if field.mesh().is_some() {
        check_mesh_range(vertex, p).map_err(|e| unsupported(e.to_string()))?;
    }
    let Some(&r) = field.refs_at(p).first() else {
        return Err(unsupported(format!(
            "{} at ({:?}, {:?}) lies outside the mesh: the metric has no value there",
            vertex(),
            p[0],
            p[1]
        )));
    };
    match field.source_at(r, p) {
        TensorSource::Plain(t) => Ok(t),
        interpolated => {
            let q = interpolated.lift::<Exact>();
            let den = q.den.map_or_else(|| Rational::from(1), |d| d.0);
            let [a, b, c] = q.n.map(|n| nearest(&Rational::from(&n.0 / &den)));
            Tensor::new(a, b, c).map_err(|_| MeditProblem::NotPositiveDefinite {
                item: format!("tensor at {} (rounded to the nearest f64)", vertex()),
                entries: [a, b, c],
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Mesh, PiecewiseConstant, PiecewiseLinear};

    fn square() -> Mesh {
        // triangles 0 = (0,0),(1,0),(1,1) and 1 = (0,0),(1,1),(0,1): the diagonal is shared
        Mesh::new(
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap()
    }

    fn t(a: f64, b: f64, c: f64) -> Tensor {
        Tensor::new(a, b, c).unwrap()
    }

    #[test]
    fn piecewise_constant_takes_the_lowest_triangle_on_a_boundary() {
        let field = MetricField::PiecewiseConstant(
            PiecewiseConstant::new(square(), vec![t(1.0, 0.0, 1.0), t(4.0, 0.0, 4.0)]).unwrap(),
        );
        let sol = sol_at_points(&field, &[[0.5, 0.5], [0.25, 0.75], [0.0, 0.0]]).unwrap();
        assert_eq!(sol.tensor(0), t(1.0, 0.0, 1.0)); // on the diagonal: triangle 0
        assert_eq!(sol.tensor(1), t(4.0, 0.0, 4.0)); // inside triangle 1
        assert_eq!(sol.tensor(2), t(1.0, 0.0, 1.0)); // a shared vertex: triangle 0
    }

    #[test]
    fn piecewise_linear_rounds_the_exact_value_once() {
        let corners = vec![t(1.0, 0.0, 1.0), t(2.0, 0.0, 1.0), t(3.0, 0.0, 1.0), t(1.0, 0.0, 2.0)];
        let field = MetricField::PiecewiseLinear(PiecewiseLinear::new(square(), corners.clone()).unwrap());
        let third = 1.0 / 3.0;
        let sol = sol_at_points(&field, &[[1.0, 0.0], [third, 0.0], [0.5, 0.5]]).unwrap();
        assert_eq!(sol.tensor(0), corners[1]);
        // m11 = 1 + x for the f64 x nearest 1/3: exactly 1 + x, rounded once
        let exact = Rational::from(1) + Rational::from_f64(third).unwrap();
        assert_eq!(sol.tensor(1).entries()[0], nearest(&exact));
        assert_eq!(sol.tensor(2), t(2.0, 0.0, 1.0));
    }

    #[test]
    fn a_nearly_singular_tensor_that_rounds_to_singular_is_refused_by_vertex() {
        // with e = 2^-52, the midpoint of (1, 1+e, 1+3e) and (1, 1+2e, 1+5e) is exactly
        // (1, 1+1.5e, 1+4e), det = e - 2.25 e^2 > 0; m12 rounds (to even) to 1+2e, and
        // then det = -4 e^2 < 0
        let e = f64::EPSILON;
        let one = t(1.0, 0.0, 1.0);
        let corners = vec![
            t(1.0, 1.0 + e, 1.0 + 3.0 * e),
            t(1.0, 1.0 + 2.0 * e, 1.0 + 5.0 * e),
            one,
            one,
        ];
        let field = MetricField::PiecewiseLinear(PiecewiseLinear::new(square(), corners).unwrap());
        let error = sol_at_points(&field, &[[0.0, 0.0], [1.0, 0.0], [0.5, 0.0]]).unwrap_err();
        match &error.problem {
            MeditProblem::NotPositiveDefinite { item, entries } => {
                assert!(item.contains("vertex 3 (site 2)"), "{error}");
                assert_eq!(*entries, [1.0, 1.0 + 2.0 * e, 1.0 + 4.0 * e]);
            }
            other => panic!("{other:?}"),
        }
        let outside = sol_at_points(&field, &[[2.0, 0.5]]).unwrap_err();
        assert!(outside.to_string().contains("vertex 1 (site 0)"), "{outside}");
        assert!(sol_at_points(&MetricField::PerSite(vec![]), &[[0.0, 0.0]]).is_err());
    }
}
