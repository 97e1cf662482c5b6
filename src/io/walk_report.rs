//! The walk's JSON: [`write_walk_json`] writes what `orphanfree walk --json` prints.
//!
//! The format (one object on one line, keys in this order):
//!
//! ```text
//! {"verdict": "no_violation" | "violated",
//!  "samples": n,
//!  "violations": [{"sample": i, "point": [x, y], "site": v, "competitor": w, "t": t,
//!                  "t_exact": "num/den"  (only when no f64 parameter works)}, ...]}
//! ```
//!
//! Each violation is the witness of sample `i` (the same fields a certificate lists for
//! a witness, in the walk's order), every number in shortest round-trip form.
//!
//! ```
//! use orphanfree::io::write_walk_json;
//! use orphanfree::{jittered_grid, walk, Diagram, Distance, Domain, MetricField, Tensor};
//! let d = Diagram::new(
//!     Distance::LabelleShewchuk,
//!     Domain::unit(),
//!     vec![[0.25, 0.5], [0.75, 0.5]],
//!     MetricField::Uniform(Tensor::new(1.0, 0.0, 4.0)?),
//! )?;
//! let report = walk(&d, &jittered_grid(d.domain(), 4, 1), |_| {})?;
//! let mut out = Vec::new();
//! write_walk_json(&mut out, &report)?;
//! assert_eq!(out, b"{\"verdict\":\"no_violation\",\"samples\":16,\"violations\":[]}\n");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::certificate::WitnessJson;
use crate::WalkReport;
use serde::Serialize;
use std::io::Write;

/// Writes `report` as one line of JSON and a newline, element by element (the
/// violations are not formatted all at once), then flushes `out`.
pub fn write_walk_json(mut out: impl Write, report: &WalkReport) -> std::io::Result<()> {
    let verdict = if report.no_violation() {
        "no_violation"
    } else {
        "violated"
    };
    out.write_all(b"{\"verdict\":")?;
    json_value(&mut out, &verdict)?;
    out.write_all(b",\"samples\":")?;
    json_value(&mut out, &report.samples)?;
    out.write_all(b",\"violations\":[")?;
    for (k, v) in report.violations.iter().enumerate() {
        if k > 0 {
            out.write_all(b",")?;
        }
        json_value(&mut out, &WitnessJson::new(&v.witness, Some(v.sample)))?;
    }
    out.write_all(b"]}\n")?;
    out.flush()
}

/// Writes `value` as compact JSON, as serde_json writes it inside a larger value.
fn json_value<T: Serialize>(out: &mut impl Write, value: &T) -> std::io::Result<()> {
    serde_json::to_writer(out, value).map_err(std::io::Error::from)
}
