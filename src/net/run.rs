//! What every net build shares, plain or boundary-conforming: the farthest-point engine
//! set up from the builder, and the [`Net`] assembled from the engine once it has run.

use super::farthest::Farthest;
use super::{Net, NetBuilder, NetError};

/// The engine over `candidates` for the builder's distance, domain, metric and progress
/// callback, with no site placed yet.
pub(super) fn engine<'a>(builder: &NetBuilder<'a>, candidates: &[[f64; 2]]) -> Farthest<'a> {
    Farthest::new(builder.distance, builder.domain, builder.metric, candidates).with_progress(builder.progress.clone())
}

/// Runs `engine` to the builder's stop rule and site limit, the packing checked over
/// every pair not both among the first `exempt` sites, and returns the net in the
/// engine's order: `candidates` counts the candidates, no boundary sites are recorded.
pub(super) fn finish(
    builder: &NetBuilder<'_>,
    engine: &mut Farthest<'_>,
    candidates: usize,
    exempt: usize,
) -> Result<Net, NetError> {
    let (eps, packing) = engine.run(builder.stop, builder.max_sites, exempt)?;
    let (sites, history) = engine.net_order();
    Ok(Net {
        count: sites.len(),
        sites,
        eps,
        history,
        seeds: builder.seeds.len(),
        candidates,
        packing,
        boundary: None,
    })
}
