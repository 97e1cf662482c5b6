//! The `certificate` target: [`CertificateFile::check`] on tampered evidence.
//!
//! A fixed pool of small diagrams ([`pool`]: the `walk`/`certify` targets' diagrams from
//! fixed seeds, with every verdict, plus `examples/crossing_ls.json`) is certified once;
//! each certificate is checked against the exact oracle of [`crate::regions`] and must be
//! accepted. An input picks one and tampers with it: a witness's point, site,
//! competitor, `t`, `t_exact` or `per_triangle` changed, witnesses and orphans dropped,
//! copied or made up, orphan points moved, undecided boxes dropped or added (inverted
//! too), the verdict, `exhausted`, the unchecked statistics or the site count changed.
//! The tampered certificate goes through its JSON (written, the site count edited in
//! the text, read back identical) to `CertificateFile::check`.
//!
//! A tampering may leave the evidence true (a witness moved by an ulp often still
//! holds), so nothing is assumed: the oracle decides every changed item exactly, and
//! the check must accept exactly when every item holds, the verdict agrees with the
//! evidence and the site count is the diagram's. When it refuses, the item its error
//! names must be one the oracle finds false.
//!
//! What the check documents it cannot verify (that a `certified` diagram has no
//! orphans, that an orphan point is cut off, that an undecided cell was undecided, the
//! statistics) is taken as it stands here too.

use crate::diagram::DiagramSpec;
use crate::num::ulps;
use crate::regions::{orphan_holds, witness_holds};
use arbitrary::{Arbitrary, Unstructured};
use orphanfree::certify::{
    certify, Certificate, CertificateError, CertifyOptions, Exhausted, Orphan, TriangleCompetitor, Verdict, Witness,
};
use orphanfree::io::certificate::{format_certificate, parse_certificate};
use orphanfree::Diagram;
use rug::Rational;
use std::fmt;
use std::sync::OnceLock;

/// At most this many tamperings are applied.
pub const MAX_TAMPERINGS: usize = 4;

/// One diagram of the pool and its certificate.
pub struct Entry {
    /// Where it comes from.
    pub name: String,
    /// The diagram.
    pub diagram: Diagram,
    /// Its certificate, as `certify` returned it.
    pub certificate: Certificate,
}

/// The pool's sources: a seed of [`crate::pseudo_random_bytes`] for a [`DiagramSpec`]
/// (512 bytes), certified at depth 5, with an optional cell budget (which exhausts).
/// Chosen to cover every verdict, both distances and every metric kind, witnesses with
/// `t_exact`, orphans, and exhausted budgets; few undecided boxes, so that an input stays
/// cheap.
pub const POOL_SEEDS: [(u64, Option<u64>); 23] = [
    (7, None),
    (28, None),
    (10, None),
    (4, None),
    (5, None),
    (13, None),
    (18, None),
    (30, None),
    (41, None),
    (23, None),
    (186, None),
    (99, None),
    (31, None),
    (96, None),
    (25, None),
    (39, None),
    (228, None),
    (285, None),
    (218, None),
    (267, None),
    (5, Some(30)),
    (39, Some(10)),
    // undecided at depth 5 (four boxes), a third undecided entry since the certificate
    // started to decide two of the earlier ones
    (69, None),
];

fn certified(name: String, diagram: Diagram, options: &CertifyOptions) -> Entry {
    let certificate = certify(&diagram, options);
    Entry {
        name,
        diagram,
        certificate,
    }
}

/// The pool, built on first use (a second or two). Every certificate is checked here:
/// the oracle finds all its evidence true and `CertificateFile::check` accepts it.
pub fn pool() -> &'static [Entry] {
    static POOL: OnceLock<Vec<Entry>> = OnceLock::new();
    POOL.get_or_init(|| {
        let mut entries = Vec::new();
        for (seed, cells) in POOL_SEEDS {
            let data = crate::pseudo_random_bytes(seed, 512);
            let spec = DiagramSpec::arbitrary(&mut Unstructured::new(&data)).expect("512 bytes make a spec");
            let r = spec.resolve().expect("the pool's seeds make valid diagrams");
            let mut options = CertifyOptions::default().max_depth(5);
            if let Some(cells) = cells {
                options = options.max_cells(cells);
            }
            entries.push(certified(
                format!("seed {seed}, max_cells {cells:?}"),
                r.diagram,
                &options,
            ));
        }
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/crossing_ls.json");
        let input = orphanfree::io::read_input(path).expect("the shipped example reads");
        entries.push(certified(
            "examples/crossing_ls.json".into(),
            input.diagram,
            &CertifyOptions::default(),
        ));
        for e in &entries {
            let c = &e.certificate;
            assert!(
                c.witnesses.iter().all(|w| witness_holds(&e.diagram, w)),
                "{}: a witness fails the oracle",
                e.name
            );
            assert!(
                c.orphans.iter().all(|o| orphan_holds(&e.diagram, o)),
                "{}: an orphan fails the oracle",
                e.name
            );
            assert_eq!(verdict_fault(c), None, "{}", e.name);
            let file = parse_certificate(&format_certificate(c, 0.25)).expect("a certificate's JSON reads");
            assert_eq!(&file.certificate, c);
            assert_eq!(file.check(&e.diagram), Ok(()), "{}: the untampered certificate", e.name);
        }
        entries
    })
}

/// Where a moved point goes.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum PointTo {
    /// The point moved by ulps.
    Ulps(i8, i8),
    /// A site.
    Site(u8),
    /// A witness's point.
    Witness(u8),
    /// An orphan's point.
    Orphan(u8),
    /// `min + (i, j) / 16 (max - min)` in the domain (`i, j` modulo 17).
    Lattice(u8, u8),
    /// `s + k / 8 (point - s)` for a site `s`.
    Towards(u8, u8),
    /// Just beyond the domain's right side.
    Beyond,
}

/// A new `t`.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum TTo {
    /// Moved by ulps.
    Nudge(i8),
    /// `k / 16` (`k` modulo 17).
    Sixteenths(u8),
    /// The largest `f64` below 0.
    BelowZero,
    /// The smallest above 1.
    AboveOne,
}

/// One tampering. Items are picked modulo their count; a site index modulo the site
/// count plus one (so that it can be out of range).
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Tamper {
    /// Move witness `w`'s point.
    WitnessPoint(u8, PointTo),
    /// Change witness `w`'s site.
    WitnessSite(u8, u8),
    /// Change witness `w`'s competitor.
    WitnessCompetitor(u8, u8),
    /// Change witness `w`'s `t`.
    WitnessT(u8, TTo),
    /// Set witness `w`'s `t_exact` to `num / (den + 1)`, or remove it.
    WitnessExact(u8, Option<(i16, u16)>),
    /// Add `{triangle, competitor}` to witness `w`'s `per_triangle`.
    PerTriangleAdd(u8, u8, u8),
    /// Remove witness `w`'s last `per_triangle` entry.
    PerTriangleDrop(u8),
    /// Remove witness `w`.
    DropWitness(u8),
    /// List witness `w` twice.
    CopyWitness(u8),
    /// A new witness.
    AddWitness {
        /// Its site.
        site: u8,
        /// Its point (moved from the site).
        at: PointTo,
        /// Its `t` (moved from 1/2).
        t: TTo,
        /// Its competitor.
        competitor: u8,
    },
    /// Move orphan `o`'s point.
    OrphanPoint(u8, PointTo),
    /// Change orphan `o`'s site.
    OrphanSite(u8, u8),
    /// Remove orphan `o`.
    DropOrphan(u8),
    /// A new orphan of a site at a point (moved from the site).
    AddOrphan(u8, PointTo),
    /// Remove undecided box `k`.
    DropUndecided(u8),
    /// A new undecided box between two points (moved from the domain's centre; inverted
    /// when the first is above or right of the second).
    AddUndecided(PointTo, PointTo),
    /// Another verdict (`k % 4`).
    SetVerdict(u8),
    /// Another `exhausted` (`k % 3`: none, cells, time).
    SetExhausted(u8),
    /// The site count of the file moved by `k`.
    Sites(i8),
    /// A statistic the check does not verify (`k % 5`: leaves, deepest, eps_upper 0 or
    /// unbounded, max_depth).
    Stats(u8),
}

/// The raw input of the `certificate` target.
#[derive(Arbitrary, Clone)]
pub struct CertificateInput {
    /// Which pool entry (modulo the pool's size).
    pub entry: u8,
    /// The tamperings (the first [`MAX_TAMPERINGS`]).
    pub tamperings: Vec<Tamper>,
}

fn pick(n: usize, k: u8) -> Option<usize> {
    (n > 0).then(|| k as usize % n)
}

/// The point `to` makes of `base` in `d`, with the certificate `c` (so far).
fn point(to: PointTo, base: [f64; 2], d: &Diagram, c: &Certificate) -> [f64; 2] {
    let sites = d.sites();
    let (lo, hi) = (d.domain().min(), d.domain().max());
    match to {
        PointTo::Ulps(dx, dy) => [ulps(base[0], dx as i32), ulps(base[1], dy as i32)],
        PointTo::Site(s) => sites[s as usize % sites.len()],
        PointTo::Witness(w) => pick(c.witnesses.len(), w).map_or(base, |w| c.witnesses[w].point),
        PointTo::Orphan(o) => pick(c.orphans.len(), o).map_or(base, |o| c.orphans[o].point),
        PointTo::Lattice(i, j) => {
            let f = |k: usize, n: u8| lo[k] + (hi[k] - lo[k]) * ((n % 17) as f64 / 16.0);
            [f(0, i), f(1, j)]
        }
        PointTo::Towards(s, k) => {
            let s = sites[s as usize % sites.len()];
            let t = (k % 9) as f64 / 8.0;
            [s[0] + t * (base[0] - s[0]), s[1] + t * (base[1] - s[1])]
        }
        PointTo::Beyond => [hi[0].next_up(), base[1]],
    }
}

fn t_value(to: TTo, t: f64) -> f64 {
    match to {
        TTo::Nudge(k) => ulps(t, k as i32),
        TTo::Sixteenths(k) => (k % 17) as f64 / 16.0,
        TTo::BelowZero => -f64::from_bits(1),
        TTo::AboveOne => 1f64.next_up(),
    }
}

/// Applies one tampering to the certificate and the file's site count.
pub fn tamper(t: Tamper, d: &Diagram, c: &mut Certificate, sites: &mut usize) {
    let n = d.sites().len();
    let index = |k: u8| k as usize % (n + 1);
    let (nw, no, nu) = (c.witnesses.len(), c.orphans.len(), c.undecided.len());
    let centre = [0, 1].map(|k| (d.domain().min()[k] + d.domain().max()[k]) / 2.0);
    match t {
        Tamper::WitnessPoint(w, to) => {
            if let Some(w) = pick(nw, w) {
                c.witnesses[w].point = point(to, c.witnesses[w].point, d, c);
            }
        }
        Tamper::WitnessSite(w, s) => {
            if let Some(w) = pick(nw, w) {
                c.witnesses[w].site = index(s);
            }
        }
        Tamper::WitnessCompetitor(w, s) => {
            if let Some(w) = pick(nw, w) {
                c.witnesses[w].competitor = index(s);
            }
        }
        Tamper::WitnessT(w, to) => {
            if let Some(w) = pick(nw, w) {
                c.witnesses[w].t = t_value(to, c.witnesses[w].t);
            }
        }
        Tamper::WitnessExact(w, r) => {
            if let Some(w) = pick(nw, w) {
                c.witnesses[w].t_exact = r.map(|(num, den)| Rational::from((num, den as u32 + 1)));
            }
        }
        Tamper::PerTriangleAdd(w, triangle, competitor) => {
            if let Some(w) = pick(nw, w) {
                let triangles = d.metric().mesh().map_or(1, |m| m.num_triangles());
                c.witnesses[w].per_triangle.push(TriangleCompetitor {
                    triangle: triangle as usize % (triangles + 1),
                    competitor: index(competitor),
                });
            }
        }
        Tamper::PerTriangleDrop(w) => {
            if let Some(w) = pick(nw, w) {
                c.witnesses[w].per_triangle.pop();
            }
        }
        Tamper::DropWitness(w) => {
            if let Some(w) = pick(nw, w) {
                c.witnesses.remove(w);
            }
        }
        Tamper::CopyWitness(w) => {
            if let Some(w) = pick(nw, w) {
                let copy = c.witnesses[w].clone();
                c.witnesses.push(copy);
            }
        }
        Tamper::AddWitness {
            site,
            at,
            t,
            competitor,
        } => {
            let site = index(site);
            let q = point(at, d.sites()[site.min(n - 1)], d, c);
            c.witnesses
                .push(Witness::new(site, q, t_value(t, 0.5), index(competitor)));
        }
        Tamper::OrphanPoint(o, to) => {
            if let Some(o) = pick(no, o) {
                c.orphans[o].point = point(to, c.orphans[o].point, d, c);
            }
        }
        Tamper::OrphanSite(o, s) => {
            if let Some(o) = pick(no, o) {
                c.orphans[o].site = index(s);
            }
        }
        Tamper::DropOrphan(o) => {
            if let Some(o) = pick(no, o) {
                c.orphans.remove(o);
            }
        }
        Tamper::AddOrphan(site, at) => {
            let site = index(site);
            let p = point(at, d.sites()[site.min(n - 1)], d, c);
            c.orphans.push(Orphan {
                site,
                point: p,
                area: 0.125,
            });
        }
        Tamper::DropUndecided(k) => {
            if let Some(k) = pick(nu, k) {
                c.undecided.remove(k);
            }
        }
        Tamper::AddUndecided(a, b) => {
            let (a, b) = (point(a, centre, d, c), point(b, centre, d, c));
            c.undecided.push([a, b]);
        }
        Tamper::SetVerdict(k) => {
            c.verdict = [
                Verdict::Certified,
                Verdict::Orphans,
                Verdict::NotStarShaped,
                Verdict::Undecided,
            ][k as usize % 4];
        }
        Tamper::SetExhausted(k) => {
            c.stats.exhausted = [None, Some(Exhausted::Cells), Some(Exhausted::Time)][k as usize % 3]
        }
        Tamper::Sites(k) => *sites = sites.saturating_add_signed(k as isize),
        Tamper::Stats(k) => match k % 5 {
            0 => c.stats.leaves += 1,
            1 => c.stats.deepest = 0,
            2 => c.stats.eps_upper = 0.0,
            3 => c.stats.eps_upper = f64::INFINITY,
            _ => c.stats.max_depth += 1,
        },
    }
}

/// What contradicts the verdict, by the rule of the README's certificate table and
/// `orphanfree::io::certificate` (written here from them, not from
/// `Certificate::contradiction`): `orphans` exactly when orphans are listed;
/// `not_star_shaped` needs a witness; `certified` and `undecided` list no witness;
/// `certified` lists no undecided cell and did not exhaust its budget; `undecided`
/// lists an undecided cell.
pub fn verdict_fault(c: &Certificate) -> Option<&'static str> {
    let (w, o, u) = (!c.witnesses.is_empty(), !c.orphans.is_empty(), !c.undecided.is_empty());
    if (c.verdict == Verdict::Orphans) != o {
        return Some("orphans exactly with the orphans verdict");
    }
    match c.verdict {
        Verdict::NotStarShaped if !w => Some("not_star_shaped without a witness"),
        Verdict::Certified if w || u || c.stats.exhausted.is_some() => Some("certified with evidence against it"),
        Verdict::Undecided if w || !u => Some("undecided with a witness or without an undecided cell"),
        _ => None,
    }
}

/// The oracle's view of a tampered certificate: which items are false.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Faults {
    /// The file's site count is not the diagram's.
    pub sites: bool,
    /// The witnesses that do not hold.
    pub witnesses: Vec<usize>,
    /// The orphans whose point is not in their site's region.
    pub orphans: Vec<usize>,
    /// The undecided boxes that are not boxes (`min > max` in a coordinate).
    pub boxes: Vec<usize>,
    /// What contradicts the verdict.
    pub verdict: Option<&'static str>,
}

impl Faults {
    /// Whether everything holds.
    pub fn none(&self) -> bool {
        *self == Faults::default()
    }
}

/// Decides every item of `c` for `d`: an item equal to one of the untampered
/// certificate `original` is known to hold (the pool checked it), every other one is
/// decided by the oracle.
pub fn faults(d: &Diagram, original: &Certificate, c: &Certificate, sites: usize) -> Faults {
    Faults {
        sites: sites != d.sites().len(),
        witnesses: (0..c.witnesses.len())
            .filter(|&k| {
                let w = &c.witnesses[k];
                !original.witnesses.contains(w) && !witness_holds(d, w)
            })
            .collect(),
        orphans: (0..c.orphans.len())
            .filter(|&k| {
                let o = &c.orphans[k];
                !original.orphans.contains(o) && !orphan_holds(d, o)
            })
            .collect(),
        boxes: (0..c.undecided.len())
            .filter(|&k| {
                let [lo, hi] = c.undecided[k];
                !(lo[0] <= hi[0] && lo[1] <= hi[1])
            })
            .collect(),
        verdict: verdict_fault(c),
    }
}

/// Whether the item a check error names is one the oracle finds false.
fn names_a_fault(e: &CertificateError, f: &Faults) -> bool {
    match e {
        CertificateError::SiteCount { .. } => f.sites,
        CertificateError::SiteIndex { item, .. } => {
            let index = |prefix: &str| item.strip_prefix(prefix).and_then(|k| k.parse::<usize>().ok());
            match (index("witness "), index("orphan ")) {
                (Some(k), _) => f.witnesses.contains(&k),
                (_, Some(k)) => f.orphans.contains(&k),
                _ => false,
            }
        }
        CertificateError::Witness { index, .. } => f.witnesses.contains(index),
        CertificateError::OrphanNotOwned { index, .. } | CertificateError::OrphanPoint { index, .. } => {
            f.orphans.contains(index)
        }
        CertificateError::UndecidedBox { index } => f.boxes.contains(index),
        CertificateError::Verdict { .. } => f.verdict.is_some(),
    }
}

/// The JSON of `c` with `sites` as its site count.
fn json(c: &Certificate, sites: usize) -> String {
    let text = format_certificate(c, 0.25);
    let key = "\"stats\":{\"sites\":";
    let at = text.find(key).expect("the certificate's JSON has stats.sites") + key.len();
    let end = at + text[at..].find(',').expect("more stats follow");
    format!("{}{sites}{}", &text[..at], &text[end..])
}

/// The fuzz target's body. Returns whether the tampered certificate was accepted.
pub fn check(input: &CertificateInput) -> bool {
    let pool = pool();
    let entry = &pool[input.entry as usize % pool.len()];
    check_tampered(entry, &input.tamperings[..input.tamperings.len().min(MAX_TAMPERINGS)])
}

/// Tampers with `entry`'s certificate, sends it through its JSON to
/// `CertificateFile::check`, and compares the answer with the oracle's. Returns whether
/// the check accepted it.
pub fn check_tampered(entry: &Entry, tamperings: &[Tamper]) -> bool {
    let d = &entry.diagram;
    let mut c = entry.certificate.clone();
    let mut sites = d.sites().len();
    for &t in tamperings {
        tamper(t, d, &mut c, &mut sites);
    }
    let file = parse_certificate(&json(&c, sites)).expect("a tampered certificate's JSON still reads");
    assert_eq!(file.certificate, c, "the certificate reads back as written");
    assert_eq!(file.sites, sites);
    let want = faults(d, &entry.certificate, &c, sites);
    match file.check(d) {
        Ok(()) => {
            assert!(
                want.none(),
                "{}: the check accepted a certificate whose evidence is false: {want:?}",
                entry.name
            );
            true
        }
        Err(e) => {
            assert!(!want.none(), "{}: the check refused true evidence: {e}", entry.name);
            assert!(
                names_a_fault(&e, &want),
                "{}: the check names {e:?}, the oracle finds {want:?}",
                entry.name
            );
            assert!(!e.to_string().is_empty());
            false
        }
    }
}

/// Prints the pool entry and the tamperings, and the call that replays them (the
/// `Debug` output of [`Tamper`] is its Rust constructor once the variants are imported,
/// as the printed `use` line does).
impl fmt::Debug for CertificateInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pool = pool();
        let k = self.entry as usize % pool.len();
        writeln!(
            f,
            "// orphanfree certificate fuzz case: pool entry {k} ({})",
            pool[k].name
        )?;
        writeln!(
            f,
            "use orphanfree_fuzz::certificate::{{check_tampered, pool, PointTo::*, Tamper::*, TTo::*}};"
        )?;
        let t = &self.tamperings[..self.tamperings.len().min(MAX_TAMPERINGS)];
        writeln!(f, "check_tampered(&pool()[{k}], &{t:?});")
    }
}

#[cfg(test)]
mod tests {
    use super::PointTo::*;
    use super::TTo::*;
    use super::Tamper::*;
    use super::*;

    fn entry(name: &str) -> &'static Entry {
        pool().iter().find(|e| e.name == name).unwrap()
    }

    #[test]
    fn the_pool_has_every_verdict_and_exact_parameters() {
        let count = |v: Verdict| pool().iter().filter(|e| e.certificate.verdict == v).count();
        for v in [
            Verdict::Certified,
            Verdict::Orphans,
            Verdict::NotStarShaped,
            Verdict::Undecided,
        ] {
            assert!(count(v) >= 3, "{v:?}: {}", count(v));
        }
        let all = || pool().iter().map(|e| &e.certificate);
        assert!(all().any(|c| c.stats.exhausted.is_some()));
        assert!(all().any(|c| c.witnesses.iter().any(|w| w.t_exact.is_some())));
        assert!(all().map(|c| c.orphans.len()).sum::<usize>() >= 10);
    }

    #[test]
    fn known_tamperings() {
        let crossing = entry("examples/crossing_ls.json");
        assert_eq!(crossing.certificate.verdict, Verdict::Orphans);
        let site0 = crossing.certificate.witnesses[0].site as u8;
        let cases: Vec<(&Entry, Vec<Tamper>, bool)> = vec![
            (crossing, vec![], true),
            (crossing, vec![Stats(2), Stats(3), Stats(0)], true),
            (crossing, vec![WitnessPoint(0, Ulps(0, 0))], true),
            (crossing, vec![CopyWitness(0)], true),
            (crossing, vec![WitnessT(0, AboveOne)], false),
            (crossing, vec![WitnessT(0, Sixteenths(0))], false),
            // the sample at the site: the segment is one point, owned by the site
            (crossing, vec![WitnessPoint(0, Site(site0))], false),
            (crossing, vec![WitnessCompetitor(0, site0)], false),
            (crossing, vec![WitnessSite(0, 2)], false),
            (crossing, vec![PerTriangleAdd(0, 0, 1)], false),
            (crossing, vec![Sites(1)], false),
            (crossing, vec![Sites(1), Sites(-1)], true),
            (crossing, vec![DropOrphan(0), DropOrphan(0), DropOrphan(0)], false),
            (crossing, vec![SetVerdict(2)], false),
            (crossing, vec![SetVerdict(1), SetExhausted(1)], true),
            (crossing, vec![OrphanPoint(0, Beyond)], false),
            (crossing, vec![AddUndecided(Lattice(1, 1), Lattice(2, 2))], true),
            (crossing, vec![AddUndecided(Lattice(2, 1), Lattice(1, 2))], false),
        ];
        for (k, (e, t, want)) in cases.iter().enumerate() {
            assert_eq!(check_tampered(e, t), *want, "case {k}: {t:?}");
        }
    }

    #[test]
    fn a_nudged_witness_is_decided_not_assumed() {
        // over the pool, a witness's point moved by one ulp or its t moved by one ulp:
        // some stay true and are accepted, some do not; the oracle decides each
        let (mut kept, mut broken) = (0, 0);
        for e in pool() {
            for w in 0..e.certificate.witnesses.len() as u8 {
                for t in [
                    WitnessPoint(w, Ulps(1, 0)),
                    WitnessPoint(w, Ulps(0, -1)),
                    WitnessT(w, Nudge(1)),
                    WitnessT(w, Nudge(-1)),
                ] {
                    if check_tampered(e, &[t]) {
                        kept += 1;
                    } else {
                        broken += 1;
                    }
                }
            }
        }
        println!("one-ulp nudges of the pool's witnesses: {kept} still hold, {broken} do not");
        assert!(kept > 20 && broken > 0, "kept {kept}, broken {broken}");
    }
}
