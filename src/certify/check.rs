//! Re-verifying a certificate against a diagram: [`check_certificate`] checks every
//! piece of evidence a [`Certificate`] lists (each witness exactly, each orphan point's
//! owner exactly) and that its verdict is the one the evidence implies
//! ([`Certificate::contradiction`]). Pure verification: no refinement is run, so a
//! certificate read from a file (`orphanfree::io::certificate`) is checked in the time
//! of its evidence.
//!
//! What cannot be re-checked without running the certificate again is taken as it
//! stands: that a `certified` diagram has no orphans, that an orphan point is cut off
//! from its site, and that an undecided cell was undecided.

use super::{verify_witness, Certificate, Verdict};
use crate::{Diagram, InputError};
use std::fmt;

/// Why a certificate does not hold for a diagram ([`check_certificate`]). Each variant
/// names the item.
#[derive(Clone, Debug, PartialEq)]
pub enum CertificateError {
    /// The certificate was made for a diagram with another number of sites.
    SiteCount {
        /// `stats.sites` of the certificate.
        certificate: usize,
        /// The diagram's.
        diagram: usize,
    },
    /// A witness or orphan names a site the diagram lacks.
    SiteIndex {
        /// `"witness 2"`, `"orphan 0"`.
        item: String,
        /// The index named.
        site: usize,
        /// How many sites the diagram has.
        sites: usize,
    },
    /// Witness `index` does not verify exactly ([`verify_witness`]): its sample is not
    /// owned by its site, `t` is outside `[0, 1]`, or the competitor is not strictly
    /// closer at the point it names.
    Witness {
        /// The witness's position in the list, from 0.
        index: usize,
        /// Its site.
        site: usize,
        /// Its competitor.
        competitor: usize,
    },
    /// Orphan `index`'s point is not in its site's closed region.
    OrphanNotOwned {
        /// The orphan's position in the list, from 0.
        index: usize,
        /// Its site.
        site: usize,
        /// The nearest sites of its point, decided exactly.
        nearest: Vec<usize>,
    },
    /// Orphan `index`'s point was rejected by the diagram (outside the domain).
    OrphanPoint {
        /// The orphan's position in the list, from 0.
        index: usize,
        /// The diagram's reason.
        error: InputError,
    },
    /// Undecided cell `index` is not a box `[[x0, y0], [x1, y1]]` with `x0 <= x1` and
    /// `y0 <= y1`.
    UndecidedBox {
        /// The cell's position in the list, from 0.
        index: usize,
    },
    /// The verdict contradicts the evidence listed with it.
    Verdict {
        /// The verdict.
        verdict: Verdict,
        /// What contradicts it.
        reason: &'static str,
    },
}

impl fmt::Display for CertificateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CertificateError::SiteCount { certificate, diagram } => write!(
                f,
                "stats.sites: the certificate is for {certificate} sites, but the diagram has {diagram}"
            ),
            CertificateError::SiteIndex { item, site, sites } => {
                write!(f, "{item} names site {site}, but the diagram has {sites} sites")
            }
            CertificateError::Witness {
                index,
                site,
                competitor,
            } => write!(
                f,
                "witness {index} (site {site}, competitor {competitor}) does not verify exactly for this diagram"
            ),
            CertificateError::OrphanNotOwned { index, site, nearest } => write!(
                f,
                "orphan {index}: its point is not in the region of site {site} (its nearest sites are {nearest:?})"
            ),
            CertificateError::OrphanPoint { index, error } => write!(f, "orphan {index}: {error}"),
            CertificateError::UndecidedBox { index } => write!(
                f,
                "undecided cell {index} is not a box [[x0, y0], [x1, y1]] with x0 <= x1 and y0 <= y1"
            ),
            CertificateError::Verdict { verdict, reason } => {
                write!(f, "verdict {:?} contradicts the evidence: {reason}", verdict.as_str())
            }
        }
    }
}

impl std::error::Error for CertificateError {}

/// Re-verifies a certificate's evidence against `diagram` (the witnesses exactly, each
/// orphan point in its site's closed region, the verdict the one the evidence implies): the witnesses in order, then the orphans, then
/// the undecided boxes and the verdict; the first failure is returned.
///
/// Cost: one exact witness verification per witness and one nearest-site query per
/// orphan.
pub fn check_certificate(diagram: &Diagram, c: &Certificate) -> Result<(), CertificateError> {
    let sites = diagram.sites().len();
    let in_range = |item: &dyn Fn() -> String, site: usize| {
        if site < sites {
            Ok(())
        } else {
            Err(CertificateError::SiteIndex {
                item: item(),
                site,
                sites,
            })
        }
    };
    for (index, w) in c.witnesses.iter().enumerate() {
        let item = || format!("witness {index}");
        in_range(&item, w.site)?;
        in_range(&item, w.competitor)?;
        if verify_witness(diagram, w).is_err() {
            return Err(CertificateError::Witness {
                index,
                site: w.site,
                competitor: w.competitor,
            });
        }
    }
    for (index, o) in c.orphans.iter().enumerate() {
        in_range(&|| format!("orphan {index}"), o.site)?;
        let nearest = diagram
            .nearest_sites(o.point)
            .map_err(|error| CertificateError::OrphanPoint { index, error })?;
        if !nearest.contains(&o.site) {
            return Err(CertificateError::OrphanNotOwned {
                index,
                site: o.site,
                nearest,
            });
        }
    }
    for (index, [lo, hi]) in c.undecided.iter().enumerate() {
        if !(lo[0] <= hi[0] && lo[1] <= hi[1]) {
            return Err(CertificateError::UndecidedBox { index });
        }
    }
    match c.contradiction() {
        Some(reason) => Err(CertificateError::Verdict {
            verdict: c.verdict,
            reason,
        }),
        None => Ok(()),
    }
}

impl Certificate {
    /// What in the evidence contradicts the verdict, if anything: the verdict is
    /// `orphans` exactly when orphans are listed, `not_star_shaped` needs a witness,
    /// `certified` and `undecided` have none, `certified` lists no undecided cell and
    /// did not exhaust its budget, `undecided` lists one. Every certificate
    /// [`certify`](super::certify) returns has none.
    ///
    /// ```
    /// use orphanfree::certify::{certify, CertifyOptions, Verdict};
    /// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
    /// let d = Diagram::new(
    ///     Distance::LabelleShewchuk,
    ///     Domain::unit(),
    ///     vec![[0.25, 0.5], [0.75, 0.5]],
    ///     MetricField::Uniform(Tensor::identity()),
    /// )?;
    /// let mut c = certify(&d, &CertifyOptions::default());
    /// assert_eq!((c.verdict, c.contradiction()), (Verdict::Certified, None));
    /// c.verdict = Verdict::NotStarShaped;
    /// assert_eq!(c.contradiction(), Some("no witness is listed"));
    /// # Ok::<(), orphanfree::InputError>(())
    /// ```
    pub fn contradiction(&self) -> Option<&'static str> {
        let c = self;
        match c.verdict {
            Verdict::Orphans if c.orphans.is_empty() => Some("no orphan is listed"),
            _ if c.verdict != Verdict::Orphans && !c.orphans.is_empty() => Some("orphans are listed"),
            Verdict::NotStarShaped if c.witnesses.is_empty() => Some("no witness is listed"),
            Verdict::Certified | Verdict::Undecided if !c.witnesses.is_empty() => Some("a witness is listed"),
            Verdict::Certified if !c.undecided.is_empty() => Some("undecided cells are listed"),
            Verdict::Certified if c.stats.exhausted.is_some() => Some("the budget was exhausted"),
            Verdict::Undecided if c.undecided.is_empty() => Some("no undecided cell is listed"),
            _ => None,
        }
    }
}
