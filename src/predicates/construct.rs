//! Exact constructions shared by the predicates and the walk's witnesses: values in
//! rational arithmetic, never decisions (the predicates decide with them, the walk
//! reports them). Re-exported in [`crate::internals`] for the fuzz crate's oracle.

use super::forms::{dw_along, Quadratic};
use super::{AlongTensor, ParamSource};
use crate::arith::Exact;
use crate::metric::lift2;

/// The exact Du/Wang quadratic on an element (for exact witness construction).
pub fn dw_quadratic_exact(v: [f64; 2], q: [f64; 2], w: [f64; 2], tensor: &AlongTensor) -> Quadratic<Exact> {
    let [n0, n1] = tensor.source.lift::<Exact>();
    dw_along(
        &lift2(v),
        &lift2(q),
        &lift2(w),
        &n0,
        (!tensor.is_constant()).then_some(&n1),
    )
}

/// The exact value of a symbolic parameter.
pub fn param_exact(v: [f64; 2], q: [f64; 2], s: &ParamSource) -> rug::Rational {
    let p = s.eval::<Exact>(&lift2(v), &lift2(q));
    p.num.0 / p.den.0
}
