//! The options of [`certify`](fn@super::certify): limits, the budget and the progress callback.

use std::sync::Arc;
use std::time::Duration;

/// A progress callback, `progress(done, total)` in root cells.
type Progress<'a> = Arc<dyn Fn(usize, usize) + Send + Sync + 'a>;

/// Options of [`certify`](fn@super::certify), built from [`CertifyOptions::default`] with one method per
/// setting. The lifetime is that of the [progress callback](CertifyOptions::progress),
/// if any.
#[derive(Clone)]
pub struct CertifyOptions<'a> {
    pub(super) max_depth: u32,
    pub(super) cover_depth: u32,
    max_cells: Option<u64>,
    pub(super) time_limit: Option<Duration>,
    pub(super) orphan_search: bool,
    orphan_cells: Option<u64>,
    progress: Option<Progress<'a>>,
}

impl Default for CertifyOptions<'_> {
    /// Depth limit [`CertifyOptions::DEFAULT_MAX_DEPTH`] (a root cell may be refined into
    /// 4^10, about a million, pieces); [`CertifyOptions::DEFAULT_COVER_DEPTH`] extra levels
    /// for the cover bound; a budget of
    /// [`CertifyOptions::DEFAULT_CELLS_PER_SITE`] cells per site plus
    /// [`CertifyOptions::DEFAULT_CELLS_BASE`]; no time limit; the orphan search on; no
    /// progress callback.
    fn default() -> Self {
        CertifyOptions {
            max_depth: Self::DEFAULT_MAX_DEPTH,
            cover_depth: Self::DEFAULT_COVER_DEPTH,
            max_cells: None,
            time_limit: None,
            orphan_search: true,
            orphan_cells: None,
            progress: None,
        }
    }
}

impl std::fmt::Debug for CertifyOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CertifyOptions")
            .field("max_depth", &self.max_depth)
            .field("cover_depth", &self.cover_depth)
            .field("max_cells", &self.max_cells)
            .field("time_limit", &self.time_limit)
            .field("orphan_search", &self.orphan_search)
            .field("orphan_cells", &self.orphan_cells)
            .field("progress", &self.progress.as_ref().map(|_| "Fn(done, total)"))
            .finish()
    }
}

impl PartialEq for CertifyOptions<'_> {
    /// Equal limits; the progress callback, which does not affect the result, is not
    /// compared.
    fn eq(&self, other: &Self) -> bool {
        (
            self.max_depth,
            self.cover_depth,
            self.max_cells,
            self.time_limit,
            self.orphan_search,
            self.orphan_cells,
        ) == (
            other.max_depth,
            other.cover_depth,
            other.max_cells,
            other.time_limit,
            other.orphan_search,
            other.orphan_cells,
        )
    }
}

impl<'a> CertifyOptions<'a> {
    /// The default [`CertifyOptions::max_depth`], also the command line's `--max-depth`.
    pub const DEFAULT_MAX_DEPTH: u32 = 10;

    /// The largest useful [`CertifyOptions::max_depth`], also the command line's bound:
    /// a cell is split only while `f64` can split it (its centre strictly inside), and
    /// from the widest finite domain (2^1025) to the spacing of subnormals (2^-1074)
    /// that takes at most 2,099 splits; refinement that deep is bounded by the cell
    /// budget and the time limit, not by the depth.
    pub const MAX_DEPTH: u32 = 2100;

    /// The default [`CertifyOptions::cover_depth`], also the command line's
    /// `--cover-depth`: six levels typically halve the bound's excess over the depth-0
    /// bound, for about a third more time on a certified net (0.44 s to 0.63 s for a
    /// 20,000-site net of a piecewise-linear metric); the verdict does not depend on it.
    pub const DEFAULT_COVER_DEPTH: u32 = 6;

    /// How many times a root cell may be split (default 10): in four, or for the mesh
    /// models in two where the metric makes one side of a cell much longer than the
    /// other.
    pub fn max_depth(mut self, depth: u32) -> Self {
        self.max_depth = depth;
        self
    }

    /// How many extra times a final cell may be split in four only to tighten the cover
    /// radius bound `eps_upper` (default 6; 0 for none, when only the verdict matters).
    /// The result is the bound that splitting every
    /// final cell that many times would give, but only the cells that hold the maximum
    /// are split (branch and bound), so each level costs little; it typically halves the
    /// bound's excess. Only a verdict without witnesses (certified or undecided) is
    /// refined so: a negative one keeps the first pass's bound, still rigorous, since a
    /// cover radius serves nets whose regions are star-shaped, and under a metric that
    /// changes quickly the refinement can cost several times the first pass.
    pub fn cover_depth(mut self, depth: u32) -> Self {
        self.cover_depth = depth;
        self
    }

    /// Cells per site in the default cell budget. Certificates of orphan-free diagrams
    /// typically examine 20 to 100 cells per site; the budget is a safety net against
    /// inputs that would refine whole areas to the depth limit.
    pub const DEFAULT_CELLS_PER_SITE: u64 = 1000;

    /// The fixed part of the default cell budget.
    pub const DEFAULT_CELLS_BASE: u64 = 1_000_000;

    /// The most cells the run may examine (both passes together; default
    /// `DEFAULT_CELLS_PER_SITE * sites + DEFAULT_CELLS_BASE`; `u64::MAX` for no limit).
    /// When it is reached, every cell not yet examined is reported undecided and
    /// [`CertifyStats::exhausted`](super::CertifyStats::exhausted) says so.
    pub fn max_cells(mut self, cells: u64) -> Self {
        self.max_cells = Some(cells);
        self
    }

    /// The longest the run may take (default: no limit), with the same effect as the
    /// cell limit when it is reached. Checked before each cell, so a run overshoots it
    /// by at most one cell's work per thread.
    pub fn time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// Whether a negative verdict is followed by the search for orphans (default
    /// `true`). The first pass proves a region not star-shaped with a witness; the
    /// search then refines around the regions concerned to prove some of them
    /// disconnected, which turns the verdict into [`Verdict::Orphans`](super::Verdict::Orphans).
    /// Without it a negative verdict is always
    /// [`Verdict::NotStarShaped`](super::Verdict::NotStarShaped), at about the cost of a
    /// positive one: what a pipeline that only needs to know whether to refine its
    /// vertex set wants. The other verdicts do not depend on it.
    ///
    /// ```
    /// use orphanfree::{certify, CertifyOptions, Diagram, Distance, Domain, MetricField, Tensor, Verdict};
    /// // two sites with crossing anisotropy under Labelle/Shewchuk: a region is cut in two
    /// let t = |a, c| Tensor::new(a, 0.0, c);
    /// let metric = MetricField::PerSite(vec![t(1.0, 100.0)?, t(100.0, 1.0)?]);
    /// let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), vec![[0.45, 0.5], [0.55, 0.5]], metric)?;
    /// assert_eq!(certify(&d, &CertifyOptions::default()).verdict, Verdict::Orphans);
    /// let quick = certify(&d, &CertifyOptions::default().orphan_search(false));
    /// assert_eq!(quick.verdict, Verdict::NotStarShaped);
    /// assert!(quick.orphans.is_empty() && !quick.witnesses.is_empty());
    /// # Ok::<(), orphanfree::InputError>(())
    /// ```
    pub fn orphan_search(mut self, search: bool) -> Self {
        self.orphan_search = search;
        self
    }

    /// The orphan search's default allowance per cell of the first pass.
    pub const DEFAULT_ORPHAN_CELLS_PER_CELL: u64 = 2;

    /// The fixed part of the orphan search's default allowance.
    pub const DEFAULT_ORPHAN_CELLS_BASE: u64 = 25_000;

    /// The most cells the orphan search may examine (default:
    /// [`DEFAULT_ORPHAN_CELLS_PER_CELL`](Self::DEFAULT_ORPHAN_CELLS_PER_CELL) times the
    /// first pass's cells plus
    /// [`DEFAULT_ORPHAN_CELLS_BASE`](Self::DEFAULT_ORPHAN_CELLS_BASE), and never more
    /// than the cell budget leaves). Proving a region disconnected means refining all
    /// of it finely enough to separate its pieces, which under a metric that changes
    /// quickly can take hundreds of cells a site; the default keeps a negative answer
    /// within about three times the first pass's cells (plus a fixed part, so that small
    /// diagrams get a full search). A search cut short by it proves nothing, and the
    /// verdict stays [`Verdict::NotStarShaped`](super::Verdict::NotStarShaped); the
    /// cell budget is not reported exhausted, since nothing is left unproven. `u64::MAX`
    /// for no limit but the budget's.
    pub fn orphan_cells(mut self, cells: u64) -> Self {
        self.orphan_cells = Some(cells);
        self
    }

    /// The orphan search's allowance after a first pass of `first_pass` cells.
    pub(super) fn orphan_cells_for(&self, first_pass: u64) -> u64 {
        self.orphan_cells.unwrap_or_else(|| {
            first_pass
                .saturating_mul(Self::DEFAULT_ORPHAN_CELLS_PER_CELL)
                .saturating_add(Self::DEFAULT_ORPHAN_CELLS_BASE)
        })
    }

    /// Calls `progress(done, total)` as root cells finish (default: no callback): `total`
    /// is the number of root cells, and `done` counts up to it (the second pass, which
    /// looks for orphans, does not report). It is called from worker threads, in no
    /// particular order of `done`, and does not affect the result.
    ///
    /// ```
    /// use orphanfree::{certify, CertifyOptions, Diagram, Distance, Domain, MetricField, Tensor};
    /// use std::sync::atomic::{AtomicUsize, Ordering};
    /// let d = Diagram::new(Distance::DuWang, Domain::unit(), vec![[0.25, 0.5], [0.75, 0.5]], MetricField::Uniform(Tensor::new(1.0, 0.0, 1.0)?))?;
    /// let finished = AtomicUsize::new(0);
    /// let options = CertifyOptions::default().progress(|_done, _total| {
    ///     finished.fetch_add(1, Ordering::Relaxed);
    /// });
    /// certify(&d, &options);
    /// assert!(finished.load(Ordering::Relaxed) > 0);
    /// # Ok::<(), orphanfree::InputError>(())
    /// ```
    pub fn progress(mut self, progress: impl Fn(usize, usize) + Send + Sync + 'a) -> Self {
        self.progress = Some(Arc::new(progress));
        self
    }

    /// Reports `(done, total)` to the callback, if there is one.
    pub(super) fn report(&self, done: usize, total: usize) {
        if let Some(p) = &self.progress {
            p(done, total)
        }
    }

    /// The cell budget for a diagram of `sites` sites.
    pub(super) fn cells_for(&self, sites: usize) -> u64 {
        self.max_cells.unwrap_or_else(|| {
            (sites as u64)
                .saturating_mul(Self::DEFAULT_CELLS_PER_SITE)
                .saturating_add(Self::DEFAULT_CELLS_BASE)
        })
    }
}
