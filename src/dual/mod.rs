//! The dual of a diagram: the nerve of its regions restricted to the closed domain, with
//! evidence for every element and a proof for every absence, and whether it is an
//! embedded triangulation (`docs/dual.md`).
//!
//! An edge `{a, b}` belongs to the dual when `R_a ∩ R_b` meets the domain, a triangle
//! `{a, b, c}` when three regions meet there. Each is proven: a Voronoi vertex by a box
//! holding a common zero of `(g_ab, g_ac)` on which every other site is strictly
//! farther (or, for sites sharing one plain tensor, by its exact rational position), an
//! edge by a sign change of `g_ab` where only `a` and `b` can be nearest. Every pair or
//! triple of sites that can be nearest together in some cell of the certificate's
//! subdivision, and is not proven, is proven absent there by refinement, or reported
//! undecided with its cell.

pub mod embed;
mod nerve;
mod vertex;

use crate::arith::Sign;
use crate::certify::certificate::{certify_work, on_work_diagram, to_input};
use crate::certify::model::Enclosures;
use crate::certify::{Certificate, CertifyOptions};
use crate::predicates::orientation;
use crate::{Diagram, InputError};
use nerve::{Known, Limits};
use rug::Rational;
use std::time::Instant;
use vertex::Located;

/// Options of [`dual`]: the certificate's (the dual is built on its subdivision), and the
/// limits of the refinement that proves absences.
#[derive(Clone, Debug)]
pub struct DualOptions<'a> {
    certify: CertifyOptions<'a>,
    extra_depth: u32,
    cells_per_leaf: u64,
}

impl Default for DualOptions<'_> {
    /// The certificate's defaults, 24 extra levels and 1024 cells per leaf for the
    /// absences.
    fn default() -> Self {
        DualOptions {
            certify: CertifyOptions::default(),
            extra_depth: 24,
            cells_per_leaf: 1024,
        }
    }
}

impl<'a> DualOptions<'a> {
    /// The options of the certificate run the dual is built on.
    pub fn certify(mut self, options: CertifyOptions<'a>) -> Self {
        self.certify = options;
        self
    }

    /// How many times a certificate leaf may be split to prove absences (default 24).
    pub fn extra_depth(mut self, depth: u32) -> Self {
        self.extra_depth = depth;
        self
    }

    /// How many cells one certificate leaf may examine to prove absences (default 1024).
    /// Per leaf, so the result is the same for every thread count.
    pub fn cells_per_leaf(mut self, cells: u64) -> Self {
        self.cells_per_leaf = cells;
        self
    }
}

/// A proven Voronoi vertex of the dual: its sites (sorted) and where it is, in the
/// input's coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct VoronoiVertex {
    /// The sites nearest there (three; more at a degenerate vertex).
    pub sites: Vec<usize>,
    /// A closed box holding the vertex, every other site strictly farther on it (for a
    /// box proof), or the `f64` box around the exact point.
    pub bounds: [[f64; 2]; 2],
    /// The exact vertex, when the sites share one plain tensor.
    pub exact: Option<[Rational; 2]>,
}

/// A degenerate vertex: four or more regions meeting at one exact point. The dual
/// triangulates the polygon of its sites by the rule of [`DegenerateVertex::triangles`].
#[derive(Clone, Debug, PartialEq)]
pub struct DegenerateVertex {
    /// The sites, counter-clockwise around the vertex, starting at the lowest index.
    pub sites: Vec<usize>,
    /// The exact vertex.
    pub point: [Rational; 2],
    /// The fan from the first (lowest-index) site: `[s0, s_i, s_i+1]`. The sites lie on
    /// one ellipse of their shared tensor around the point, so the polygon is convex and
    /// the fan triangulates it.
    pub triangles: Vec<[usize; 3]>,
}

/// An edge proven by a sign change alone (one that belongs to no proven vertex).
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeProof {
    /// The two sites.
    pub sites: [usize; 2],
    /// Two exact points (input coordinates) where `g_ab` has opposite signs, or the
    /// same point twice where it is zero; the segment between them lies in a box where
    /// no other site can be nearest.
    pub segment: [[f64; 2]; 2],
}

/// A cell where some sets of sites could be neither proven nor excluded.
#[derive(Clone, Debug, PartialEq)]
pub struct UndecidedCell {
    /// The closed box, in the input's coordinates (rounded outward).
    pub bounds: [[f64; 2]; 2],
    /// The pairs and triples of sites still open there.
    pub sets: Vec<Vec<usize>>,
}

/// Counters of a dual run.
#[derive(Clone, Debug, PartialEq)]
pub struct DualStats {
    /// Leaves of the certificate's subdivision.
    pub leaves: usize,
    /// Cells examined to prove absences.
    pub absence_cells: u64,
    /// Proven vertices (degenerate ones included).
    pub vertices: usize,
    /// Seconds spent (certificate included).
    pub seconds: f64,
}

/// What the dual's embedding check proved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DualVerdict {
    /// Every element is decided, and the complex is embedded (`docs/dual.md`).
    Embedded,
    /// The complex is not embedded: [`Dual::evidence`] holds exact evidence. With
    /// undecided cells, only evidence that no missing element can undo counts (a flat or
    /// folded pair of proven triangles, an edge in three proven triangles, a
    /// non-orientable walk of proven triangles).
    NotEmbedded,
    /// Some cells stayed undecided and no such evidence was found.
    Undecided,
}

impl DualVerdict {
    /// The name used in JSON output.
    pub fn as_str(&self) -> &'static str {
        match self {
            DualVerdict::Embedded => "embedded",
            DualVerdict::NotEmbedded => "not_embedded",
            DualVerdict::Undecided => "undecided",
        }
    }
}

/// The dual of a diagram (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Dual {
    /// The verdict.
    pub verdict: DualVerdict,
    /// Whether the complex is an embedded disk (connected, one boundary cycle).
    pub disk: bool,
    /// Whether it is embedded and its union is exactly the closed domain box.
    pub covers_domain: bool,
    /// The evidence against the embedding (empty when embedded); triangles are named
    /// by their index in [`Dual::triangles`].
    pub evidence: Vec<embed::EmbeddingEvidence>,
    /// The boundary cycles of an embedded complex (counter-clockwise outer ones first).
    pub boundary: Vec<Vec<usize>>,
    /// The triangles, each counter-clockwise where the sites are not collinear: one per
    /// proven non-degenerate vertex, and the fans of the degenerate ones.
    pub triangles: Vec<[usize; 3]>,
    /// Every edge of the complex (sorted pairs, sorted): the triangles' edges and the
    /// edges proven alone. A degenerate polygon's diagonals that its fan does not use
    /// are not edges of the complex.
    pub edges: Vec<[usize; 2]>,
    /// The proven vertices.
    pub vertices: Vec<VoronoiVertex>,
    /// The degenerate vertices and their fans.
    pub degenerate: Vec<DegenerateVertex>,
    /// Edges proven by a sign change that belong to no proven vertex.
    pub edge_proofs: Vec<EdgeProof>,
    /// Cells where a pair or triple stayed open.
    pub undecided: Vec<UndecidedCell>,
    /// The certificate of the run the dual is built on.
    pub certificate: Certificate,
    /// Counters.
    pub stats: DualStats,
}

/// Whether an item of evidence proves the complex not embedded whatever elements are
/// missing from it (it concerns proven triangles only, locally).
fn definitive(e: &embed::EmbeddingEvidence) -> bool {
    use embed::EmbeddingEvidence::*;
    match e {
        CoincidentPoints { .. } | Flat { .. } | NonManifoldEdge { .. } | NonOrientable { .. } => true,
        Inverted { fold, .. } => fold.is_some(),
        LoneEdge { .. } | NonManifoldVertex { .. } | CrossingEdges { .. } | BadNesting { .. } => false,
    }
}

/// The counter-clockwise order of `t` by exact orientation (as given when collinear).
fn counter_clockwise(sites: &[[f64; 2]], t: [usize; 3]) -> [usize; 3] {
    match orientation(sites[t[0]], sites[t[1]], sites[t[2]]) {
        Sign::Negative => [t[0], t[2], t[1]],
        _ => t,
    }
}

/// The sites of a degenerate vertex counter-clockwise around `p`, starting at the
/// lowest index (exact angular order: half-plane, then cross product).
fn around(sites: &[[f64; 2]], members: &[usize], p: &[Rational; 2]) -> Vec<usize> {
    let offset = |s: usize| {
        let q = sites[s];
        [
            Rational::from_f64(q[0]).expect("finite") - &p[0],
            Rational::from_f64(q[1]).expect("finite") - &p[1],
        ]
    };
    let upper = |u: &[Rational; 2]| u[1] > 0 || (u[1] == 0 && u[0] > 0);
    let mut order: Vec<(usize, [Rational; 2])> = members.iter().map(|&s| (s, offset(s))).collect();
    // the upper half-plane (angles in [0, pi)) first, then counter-clockwise: u before
    // v when v is a counter-clockwise turn from u
    order.sort_by(|(_, u), (_, v)| {
        upper(v).cmp(&upper(u)).then_with(|| {
            let cross = Rational::from(&u[0] * &v[1]) - Rational::from(&u[1] * &v[0]);
            cross.cmp0().reverse()
        })
    });
    let mut out: Vec<usize> = order.into_iter().map(|(s, _)| s).collect();
    let first = out
        .iter()
        .enumerate()
        .min_by_key(|(_, &s)| s)
        .map(|(k, _)| k)
        .expect("a degenerate vertex has sites: this is a bug in orphanfree");
    out.rotate_left(first);
    out
}

/// Computes the dual of `diagram` (see the module docs): runs the certificate with
/// `options.certify`, keeps its leaves, proves the nerve's elements in them and their
/// absences, assembles the triangles and checks the embedding exactly.
///
/// ```
/// use orphanfree::dual::{dual, DualOptions, DualVerdict};
/// use orphanfree::{Diagram, Distance, Domain, MetricField, Tensor};
/// // five sites under a uniform anisotropic metric
/// let sites = vec![[0.2, 0.2], [0.8, 0.25], [0.75, 0.8], [0.25, 0.7], [0.5, 0.45]];
/// let metric = MetricField::Uniform(Tensor::new(2.0, 0.5, 1.0)?);
/// let d = Diagram::new(Distance::DuWang, Domain::unit(), sites, metric)?;
/// let du = dual(&d, &DualOptions::default())?;
/// assert_eq!(du.verdict, DualVerdict::Embedded);
/// // every triangle comes with a proven Voronoi vertex, counter-clockwise
/// assert_eq!(du.vertices.len(), du.triangles.len());
/// // a disk around the middle site, not covering the box (no site at its corners)
/// assert!(du.disk && !du.covers_domain);
/// assert_eq!(du.triangles.len(), 3);
/// # Ok::<(), orphanfree::InputError>(())
/// ```
pub fn dual(diagram: &Diagram, options: &DualOptions<'_>) -> Result<Dual, InputError> {
    let start = Instant::now();
    Ok(on_work_diagram(diagram, |probe| {
        let scale = probe.scale;
        let enc = Enclosures::new(probe.work);
        let (certificate, leaves) = certify_work(probe, &enc, &options.certify, true);
        let certificate = to_input(certificate, scale);
        let mut found = nerve::evidence(&enc, &probe, &leaves);
        let known = Known::from_found(&found);
        let limits = Limits {
            depth: options.extra_depth,
            cells: options.cells_per_leaf,
        };
        let more = nerve::absences(&enc, &probe, &leaves, &known, limits);
        let absence_cells = more.cells;
        found.vertices.extend(more.vertices);
        found.edges.extend(more.edges);
        found.open.extend(more.open);
        assemble(diagram, scale, found, certificate, leaves.len(), absence_cells, start)
    }))
}

/// The dual from what the leaves gave: one vertex per site set (the first found, in
/// leaf order), triangles counter-clockwise, degenerate fans, edges, undecided cells in
/// the input's coordinates.
fn assemble(
    diagram: &Diagram,
    scale: crate::scaling::Scale,
    found: nerve::Found,
    certificate: Certificate,
    leaves: usize,
    absence_cells: u64,
    start: Instant,
) -> Dual {
    let sites = diagram.sites();
    let (vertices, degenerate, triangles) = vertices_and_triangles(sites, scale, found.vertices);
    let edge_proofs = lone_edge_proofs(scale, found.edges, &vertices);
    let mut edges = triangle_edges(&triangles);
    edges.extend(edge_proofs.iter().map(|e| e.sites));
    edges.sort_unstable();
    edges.dedup();
    let undecided: Vec<UndecidedCell> = found
        .open
        .into_iter()
        .map(|o| UndecidedCell {
            bounds: scale.box_to_input([o.lo, o.hi]),
            sets: o.sets,
        })
        .collect();
    let lone: Vec<[usize; 2]> = edge_proofs.iter().map(|e| e.sites).collect();
    let embedding = embed::check_embedding(sites, &triangles, &lone, diagram.domain())
        .expect("the dual's triangles and edges are distinct valid sets: this is a bug in orphanfree");
    let (verdict, evidence) = verdict_and_evidence(embedding.verdict, embedding.evidence, undecided.is_empty());
    let embedded = verdict == DualVerdict::Embedded;
    let triangles = embedding.triangles;
    Dual {
        verdict,
        disk: embedded && embedding.disk,
        covers_domain: embedded && embedding.covers_domain,
        evidence,
        boundary: if embedded { embedding.boundary } else { Vec::new() },
        stats: DualStats {
            leaves,
            absence_cells,
            vertices: vertices.len(),
            seconds: start.elapsed().as_secs_f64(),
        },
        triangles,
        edges,
        vertices,
        degenerate,
        edge_proofs,
        undecided,
        certificate,
    }
}

/// The proven vertices `found` (in leaf order) of a diagram with sites `sites`, one per
/// site set (the first found), in the input's coordinates. Returns `(vertices,
/// degenerate, triangles)`: the vertices, the degenerate ones with their fans, and the
/// triangles counter-clockwise in the vertices' order (one for a vertex of three sites,
/// the fan of a degenerate one).
fn vertices_and_triangles(
    sites: &[[f64; 2]],
    scale: crate::scaling::Scale,
    found: Vec<vertex::ProvenVertex>,
) -> (Vec<VoronoiVertex>, Vec<DegenerateVertex>, Vec<[usize; 3]>) {
    let mut seen = std::collections::HashSet::new();
    let mut vertices = Vec::new();
    let mut degenerate = Vec::new();
    let mut triangles = Vec::new();
    for v in found {
        if !seen.insert(v.sites.clone()) {
            continue;
        }
        let (bounds, exact) = input_location(scale, v.located);
        if v.sites.len() == 3 {
            triangles.push(counter_clockwise(sites, [v.sites[0], v.sites[1], v.sites[2]]));
        } else {
            let point = exact
                .clone()
                .expect("only exact vertices have four sites: this is a bug in orphanfree");
            let fan = degenerate_fan(sites, &v.sites, point);
            triangles.extend(fan.triangles.iter().map(|&t| counter_clockwise(sites, t)));
            degenerate.push(fan);
        }
        vertices.push(VoronoiVertex {
            sites: v.sites,
            bounds,
            exact,
        });
    }
    (vertices, degenerate, triangles)
}

/// Where a proven vertex is, in the input's coordinates: `(bounds, exact)`, its box
/// (for an exact vertex, the `f64` box around the point) and the exact point when there
/// is one.
fn input_location(scale: crate::scaling::Scale, located: Located) -> ([[f64; 2]; 2], Option<[Rational; 2]>) {
    match located {
        Located::Box(b) => (scale.box_to_input(b), None),
        Located::Exact(p) => {
            let p = scale.rational_to_input(&p);
            let b = [
                [crate::arith::round_down(&p[0]), crate::arith::round_down(&p[1])],
                [crate::arith::round_up(&p[0]), crate::arith::round_up(&p[1])],
            ];
            (b, Some(p))
        }
    }
}

/// The degenerate vertex of `members` (four or more sites, positions in `sites`) at the
/// exact `point`: its sites counter-clockwise around it from the lowest index, and their
/// fan `[s0, s_i, s_i+1]` as it is stored (not reoriented).
fn degenerate_fan(sites: &[[f64; 2]], members: &[usize], point: [Rational; 2]) -> DegenerateVertex {
    let ring = around(sites, members, &point);
    let fan: Vec<[usize; 3]> = (1..ring.len() - 1).map(|i| [ring[0], ring[i], ring[i + 1]]).collect();
    DegenerateVertex {
        sites: ring,
        point,
        triangles: fan,
    }
}

/// Every side of `triangles` as a sorted pair, in triangle order (repeats kept).
fn triangle_edges(triangles: &[[usize; 3]]) -> Vec<[usize; 2]> {
    triangles
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect()
}

/// The edges proven by a sign change (`found`, in leaf order) that belong to no proven
/// vertex of `vertices`, each once (the first proof found), with their segments in the
/// input's coordinates.
fn lone_edge_proofs(
    scale: crate::scaling::Scale,
    found: Vec<nerve::ProvenEdge>,
    vertices: &[VoronoiVertex],
) -> Vec<EdgeProof> {
    // the pairs of the proven vertices' sites (sorted sets, so pairs come sorted)
    let vertex_pairs: std::collections::HashSet<[usize; 2]> = vertices
        .iter()
        .flat_map(|v| {
            let s = &v.sites;
            (0..s.len()).flat_map(move |i| (i + 1..s.len()).map(move |j| [s[i], s[j]]))
        })
        .collect();
    let in_vertex = |e: &[usize; 2]| vertex_pairs.contains(e);
    let mut edge_proofs = Vec::new();
    let mut proven_alone = std::collections::HashSet::new();
    for e in found {
        if in_vertex(&e.sites) || !proven_alone.insert(e.sites) {
            continue;
        }
        edge_proofs.push(EdgeProof {
            sites: e.sites,
            segment: [scale.to_input(e.from), scale.to_input(e.to)],
        });
    }
    edge_proofs
}

/// The dual's verdict and the evidence it reports, from the embedding check's `verdict`
/// and `evidence` and whether every cell was decided (`decided`): with undecided cells,
/// only definitive evidence counts and is kept, and an undecided dual reports none.
fn verdict_and_evidence(
    verdict: embed::EmbeddingVerdict,
    evidence: Vec<embed::EmbeddingEvidence>,
    decided: bool,
) -> (DualVerdict, Vec<embed::EmbeddingEvidence>) {
    let verdict = match (decided, verdict) {
        (true, embed::EmbeddingVerdict::Embedded) => DualVerdict::Embedded,
        (true, embed::EmbeddingVerdict::NotEmbedded) => DualVerdict::NotEmbedded,
        (false, _) if evidence.iter().any(definitive) => DualVerdict::NotEmbedded,
        (false, _) => DualVerdict::Undecided,
    };
    let evidence = match verdict {
        DualVerdict::Undecided => Vec::new(),
        DualVerdict::NotEmbedded if !decided => evidence.into_iter().filter(definitive).collect(),
        _ => evidence,
    };
    (verdict, evidence)
}
