//! The certificate's JSON, both ways: [`format_certificate`] writes what
//! `orphanfree certify --json` prints, [`parse_certificate`] reads it back into a
//! [`Certificate`], and [`CertificateFile::check`] re-verifies what a read certificate
//! claims against a diagram ([`check_certificate`], in `certify`) before anything is
//! drawn from it.
//!
//! The format (one object, keys in this order; unknown keys are rejected):
//!
//! ```text
//! {"verdict": "certified" | "orphans" | "not_star_shaped" | "undecided",
//!  "witnesses": [{"site": v, "point": [x, y], "t": t, "competitor": w,
//!                 "t_exact": "num/den"  (only when no f64 parameter works),
//!                 "per_triangle": [{"triangle": k, "competitor": s}, ...]
//!                                       (only when not empty)}, ...],
//!  "orphans": [{"site": v, "point": [x, y], "area": a}, ...],
//!  "undecided": [[[x0, y0], [x1, y1]], ...],
//!  "stats": {"sites": n, "cells": c, "cells_per_site": r, "leaves": l,
//!            "eps_upper": e | null, "deepest": d, "max_depth": m,
//!            "exhausted": null | "cells" | "time", "seconds": s}}
//! ```
//!
//! `eps_upper` is `null` when the rigorous bound overflowed `f64`; it reads back as
//! `f64::INFINITY`. `stats.sites` and `stats.seconds` are not part of [`Certificate`]:
//! they are kept beside it in a [`CertificateFile`], whose [`CertificateFile::check`]
//! compares the site count with the diagram's before [`check_certificate`]. Every number
//! is written in shortest round-trip form, so a certificate reads back bit for bit.
//!
//! # What the check proves, and what it does not
//!
//! Each witness is re-verified exactly ([`verify_witness`](crate::certify::verify_witness)),
//! and each orphan point is checked to lie in its site's closed region
//! ([`Diagram::nearest_sites`]). The verdict
//! must agree with the evidence (`orphans` exactly when there are orphans, a witness
//! for `not_star_shaped`, nothing at all for `certified`). What cannot be re-checked
//! without running the certificate again is taken from the file as it stands: that a
//! `certified` diagram has no orphans, that an orphan point is cut off from its site,
//! and that an undecided cell was undecided.
//!
//! ```
//! use orphanfree::certify::{certify, check_certificate, CertifyOptions, Verdict};
//! use orphanfree::io::certificate::{format_certificate, parse_certificate};
//! use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
//! let d = Diagram::new(
//!     Distance::LabelleShewchuk,
//!     Domain::unit(),
//!     vec![[0.45, 0.5], [0.55, 0.5]],
//!     MetricField::PerSite(vec![Tensor::new(1.0, 0.0, 50.0)?, Tensor::new(50.0, 0.0, 1.0)?]),
//! )?;
//! let c = certify(&d, &CertifyOptions::default().max_depth(8));
//! let text = format_certificate(&c, 0.25);
//! let file = parse_certificate(&text)?;
//! assert_eq!((&file.certificate, file.sites, file.seconds), (&c, 2, 0.25));
//! file.check(&d)?;
//! // a certificate that does not hold is refused, naming the item
//! let mut tampered = file.certificate;
//! tampered.witnesses[0].t = 0.0;
//! let e = check_certificate(&d, &tampered).unwrap_err();
//! assert!(e.to_string().starts_with("witness 0 "));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::json::from_json;
use super::IoError;
use crate::certify::{
    check_certificate, Certificate, CertificateError, CertifyStats, Exhausted, Orphan, TriangleCompetitor, Verdict,
    Witness,
};
use crate::Diagram;
use rug::Rational;
use serde::ser::SerializeStruct;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::path::Path;

/// A witness in JSON, both ways. A certificate lists it as `{"site", "point", "t",
/// "competitor", "t_exact", "per_triangle"}`; `walk --json` lists a violation as the
/// witness with its sample first, `{"sample", "point", "site", "competitor", "t",
/// "t_exact", "per_triangle"}` (each format's key order is its own). `t_exact` is
/// `"num/den"`, present only when no `f64` parameter works; `per_triangle` is
/// `[{"triangle", "competitor"}, ...]` ([`Witness::per_triangle`]), present only when
/// not empty. A certificate's witness has no `sample`: reading one is refused.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WitnessJson {
    /// The violating sample of a walk (`None` in a certificate).
    #[serde(skip)]
    sample: Option<usize>,
    site: usize,
    point: [f64; 2],
    t: f64,
    competitor: usize,
    #[serde(default, deserialize_with = "read_rational")]
    t_exact: Option<Rational>,
    #[serde(default)]
    per_triangle: Vec<TriangleCompetitorJson>,
}

/// One entry of a witness's `per_triangle`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TriangleCompetitorJson {
    triangle: usize,
    competitor: usize,
}

impl WitnessJson {
    /// The JSON of `w`, as a certificate lists it (`sample: None`) or as a walk lists
    /// the violation of `sample`.
    pub(super) fn new(w: &Witness, sample: Option<usize>) -> WitnessJson {
        WitnessJson {
            sample,
            site: w.site,
            point: w.point,
            t: w.t,
            competitor: w.competitor,
            t_exact: w.t_exact.clone(),
            per_triangle: w
                .per_triangle
                .iter()
                .map(|c| TriangleCompetitorJson {
                    triangle: c.triangle,
                    competitor: c.competitor,
                })
                .collect(),
        }
    }

    fn into_witness(self) -> Witness {
        Witness {
            site: self.site,
            point: self.point,
            t: self.t,
            t_exact: self.t_exact,
            competitor: self.competitor,
            per_triangle: self
                .per_triangle
                .into_iter()
                .map(|c| TriangleCompetitor {
                    triangle: c.triangle,
                    competitor: c.competitor,
                })
                .collect(),
        }
    }
}

impl Serialize for WitnessJson {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_struct("WitnessJson", 7)?;
        match self.sample {
            Some(sample) => {
                m.serialize_field("sample", &sample)?;
                m.serialize_field("point", &self.point)?;
                m.serialize_field("site", &self.site)?;
                m.serialize_field("competitor", &self.competitor)?;
                m.serialize_field("t", &self.t)?;
            }
            None => {
                m.serialize_field("site", &self.site)?;
                m.serialize_field("point", &self.point)?;
                m.serialize_field("t", &self.t)?;
                m.serialize_field("competitor", &self.competitor)?;
            }
        }
        if let Some(r) = &self.t_exact {
            m.serialize_field("t_exact", &format!("{}/{}", r.numer(), r.denom()))?;
        }
        if !self.per_triangle.is_empty() {
            m.serialize_field("per_triangle", &self.per_triangle)?;
        }
        m.end()
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OrphanJson {
    site: usize,
    point: [f64; 2],
    area: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum VerdictName {
    Certified,
    Orphans,
    NotStarShaped,
    Undecided,
}

#[derive(Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum ExhaustedName {
    Cells,
    Time,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StatsJson {
    sites: usize,
    cells: u64,
    cells_per_site: f64,
    leaves: u64,
    /// `null` (written for `f64::INFINITY`) when the bound overflowed.
    #[serde(deserialize_with = "bound_or_null")]
    eps_upper: f64,
    deepest: u32,
    max_depth: u32,
    /// `"cells"` or `"time"` when the budget stopped the run, `null` otherwise.
    exhausted: Option<ExhaustedName>,
    seconds: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CertificateJson {
    verdict: VerdictName,
    witnesses: Vec<WitnessJson>,
    orphans: Vec<OrphanJson>,
    undecided: Vec<[[f64; 2]; 2]>,
    stats: StatsJson,
}

/// `"num/den"`: two decimal integers, the denominator positive.
fn read_rational<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Rational>, D::Error> {
    let text = String::deserialize(d)?;
    let bad = || serde::de::Error::custom(format!("t_exact {text:?}: expected \"num/den\", two decimal integers"));
    let (num, den) = text.split_once('/').ok_or_else(bad)?;
    let digits = |s: &str, signed: bool| {
        let s = if signed { s.strip_prefix('-').unwrap_or(s) } else { s };
        !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
    };
    if !digits(num, true) || !digits(den, false) || den.bytes().all(|b| b == b'0') {
        return Err(bad());
    }
    let parsed = Rational::parse(&text).map_err(|_| bad())?;
    Ok(Some(Rational::from(parsed)))
}

/// An upper bound: a number, or `null` for an unbounded one (`f64::INFINITY`).
fn bound_or_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Option::<f64>::deserialize(d).map(|x| x.unwrap_or(f64::INFINITY))
}

/// The certificate as one line of JSON (no newline), with the run's `seconds`.
pub fn format_certificate(c: &Certificate, seconds: f64) -> String {
    let json = CertificateJson {
        verdict: match c.verdict {
            Verdict::Certified => VerdictName::Certified,
            Verdict::Orphans => VerdictName::Orphans,
            Verdict::NotStarShaped => VerdictName::NotStarShaped,
            Verdict::Undecided => VerdictName::Undecided,
        },
        witnesses: c.witnesses.iter().map(|w| WitnessJson::new(w, None)).collect(),
        orphans: c
            .orphans
            .iter()
            .map(|o| OrphanJson {
                site: o.site,
                point: o.point,
                area: o.area,
            })
            .collect(),
        undecided: c.undecided.clone(),
        stats: StatsJson {
            sites: (c.stats.cells as f64 / c.stats.cells_per_site).round() as usize,
            cells: c.stats.cells,
            cells_per_site: c.stats.cells_per_site,
            leaves: c.stats.leaves,
            eps_upper: c.stats.eps_upper,
            deepest: c.stats.deepest,
            max_depth: c.stats.max_depth,
            exhausted: c.stats.exhausted.map(|e| match e {
                Exhausted::Cells => ExhaustedName::Cells,
                Exhausted::Time => ExhaustedName::Time,
            }),
            seconds,
        },
    };
    serde_json::to_string(&json).expect("plain structs serialize: this is a bug in orphanfree")
}

/// A certificate as read from its JSON, with the two numbers of `stats` that
/// [`Certificate`] does not hold.
#[derive(Clone, Debug, PartialEq)]
pub struct CertificateFile {
    /// The certificate, not yet checked against any diagram.
    pub certificate: Certificate,
    /// `stats.sites`: the number of sites of the diagram it was made for.
    pub sites: usize,
    /// `stats.seconds`: how long the run took.
    pub seconds: f64,
}

impl CertificateFile {
    /// Refuses a certificate made for a diagram with another number of sites
    /// ([`CertificateError::SiteCount`]), then re-verifies its evidence
    /// ([`check_certificate`]).
    pub fn check(&self, diagram: &Diagram) -> Result<(), CertificateError> {
        let sites = diagram.sites().len();
        if self.sites != sites {
            return Err(CertificateError::SiteCount {
                certificate: self.sites,
                diagram: sites,
            });
        }
        check_certificate(diagram, &self.certificate)
    }
}

/// Reads what [`format_certificate`] writes.
///
/// Errors: [`IoError::Json`] with serde_json's line and column for text that is not
/// JSON, a missing or unknown key, a wrong type, an unknown verdict or `exhausted`
/// value, or a `t_exact` that is not `"num/den"`. Nothing is checked against a diagram
/// here: that is [`check_certificate`].
pub fn parse_certificate(text: &str) -> Result<CertificateFile, IoError> {
    parse_certificate_from(text, None)
}

pub(super) fn parse_certificate_from(text: &str, path: Option<&Path>) -> Result<CertificateFile, IoError> {
    let file: CertificateJson = from_json(
        text,
        path,
        r#"a certificate object {"verdict": ..., "witnesses": ..., ...} as `orphanfree certify --json` prints"#,
    )?;
    Ok(file.into_certificate())
}

impl CertificateJson {
    fn into_certificate(self) -> CertificateFile {
        let s = self.stats;
        let certificate = Certificate {
            verdict: match self.verdict {
                VerdictName::Certified => Verdict::Certified,
                VerdictName::Orphans => Verdict::Orphans,
                VerdictName::NotStarShaped => Verdict::NotStarShaped,
                VerdictName::Undecided => Verdict::Undecided,
            },
            witnesses: self.witnesses.into_iter().map(WitnessJson::into_witness).collect(),
            orphans: self
                .orphans
                .into_iter()
                .map(|o| Orphan {
                    site: o.site,
                    point: o.point,
                    area: o.area,
                })
                .collect(),
            undecided: self.undecided,
            stats: CertifyStats {
                cells: s.cells,
                leaves: s.leaves,
                cells_per_site: s.cells_per_site,
                eps_upper: s.eps_upper,
                deepest: s.deepest,
                max_depth: s.max_depth,
                exhausted: s.exhausted.map(|e| match e {
                    ExhaustedName::Cells => Exhausted::Cells,
                    ExhaustedName::Time => Exhausted::Time,
                }),
            },
        };
        CertificateFile {
            certificate,
            sites: s.sites,
            seconds: s.seconds,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"{"verdict":"certified","witnesses":[],"orphans":[],"undecided":[],"stats":{"sites":2,"cells":8,"cells_per_site":4.0,"leaves":4,"eps_upper":null,"deepest":1,"max_depth":10,"exhausted":null,"seconds":0.5}}"#;

    #[test]
    fn a_minimal_certificate_round_trips_with_an_unbounded_cover() {
        let file = parse_certificate(MINIMAL).unwrap();
        assert_eq!(file.certificate.verdict, Verdict::Certified);
        assert_eq!(file.certificate.stats.eps_upper, f64::INFINITY);
        assert_eq!((file.sites, file.seconds), (2, 0.5));
        assert_eq!(format_certificate(&file.certificate, file.seconds), MINIMAL);
    }

    #[test]
    fn exact_parameters_read_as_num_over_den_only() {
        let with = |t_exact: &str| {
            MINIMAL.replace(
                r#""witnesses":[]"#,
                &format!(r#""witnesses":[{{"site":0,"point":[0.5,0.5],"t":0.5,"competitor":1,"t_exact":{t_exact}}}]"#),
            )
        };
        let c = parse_certificate(&with(r#""-3/4""#)).unwrap().certificate;
        assert_eq!(c.witnesses[0].t_exact, Some(Rational::from((-3, 4))));
        for bad in [
            r#""3""#,
            r#""3/0""#,
            r#""3/-4""#,
            r#""a/b""#,
            r#""1/2/3""#,
            r#"" 1/2""#,
            "0.5",
        ] {
            let e = parse_certificate(&with(bad)).unwrap_err().to_string();
            assert!(e.contains("line 1 column"), "{bad}: {e}");
        }
    }

    #[test]
    fn shape_errors_name_line_and_column() {
        let text = MINIMAL
            .replace("certified", "proven")
            .replace(",\"stats\"", ",\n\"stats\"");
        let e = parse_certificate(&text).unwrap_err().to_string();
        assert!(
            e.contains("unknown variant `proven`") && e.contains("line 1 column"),
            "{e}"
        );
        let e = parse_certificate(&MINIMAL.replace("\"leaves\"", "\n\"leafs\""))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown field `leafs`") && e.contains("line 2 column"),
            "{e}"
        );
        let e = parse_certificate("[]").unwrap_err().to_string();
        assert!(e.contains("certificate object"), "{e}");
    }

    #[test]
    fn the_verdict_must_match_the_evidence() {
        let mut c = parse_certificate(MINIMAL).unwrap().certificate;
        assert_eq!(c.contradiction(), None);
        c.undecided.push([[0.0, 0.0], [0.5, 0.5]]);
        assert_eq!(c.contradiction(), Some("undecided cells are listed"));
        c.verdict = Verdict::Undecided;
        assert_eq!(c.contradiction(), None);
        c.verdict = Verdict::Orphans;
        assert_eq!(c.contradiction(), Some("no orphan is listed"));
    }
}
