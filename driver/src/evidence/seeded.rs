//! Multi-start searches: one differential evolution per seed, its best point
//! polished by the bounded pattern search, with a progress bar per seed. The
//! Spencer damper's asymptote and the phase law's gains are fitted this way;
//! the spread of the seeds' optima is what shows an optimum to be one.

use crate::context::Context;
use crate::fitting::de::{minimize, polish, Bounds, DeConfig, DeResult};
use crate::DriverError;

/// One seed's search.
pub struct SeededSearch {
    /// The seed of the evolution.
    pub seed: u64,
    /// The evolution's result.
    pub found: DeResult,
    /// The polish of its best point (never worse than `found`).
    pub polished: DeResult,
}

/// What to search and how.
pub struct SearchPlan<'a> {
    /// Names the progress bars ("phase law": "phase law, seed 3").
    pub what: &'a str,
    /// The search box.
    pub bounds: &'a Bounds,
    /// The evolution's settings; each search takes one of `seeds`.
    pub de: &'a DeConfig,
    /// One search per seed, in this order.
    pub seeds: &'a [u64],
    /// The polish's smallest step (a fraction of each range) and its most
    /// evaluations.
    pub polish: (f64, usize),
    /// Swings simulated per candidate (the bars count swings).
    pub swings_per_candidate: usize,
}

/// Runs `plan`'s searches of `evaluate` (one value per candidate, lower is
/// better; `NaN` counts as `+inf`).
pub fn seeded_searches(
    context: &Context,
    plan: &SearchPlan,
    evaluate: impl Fn(&[Vec<f64>]) -> Vec<f64>,
) -> Result<Vec<SeededSearch>, DriverError> {
    let usage = |e: crate::fitting::de::DeError| DriverError::Usage(e.to_string());
    let mut searches = Vec::with_capacity(plan.seeds.len());
    for &seed in plan.seeds {
        let config = DeConfig {
            seed,
            ..plan.de.clone()
        };
        let bar = context.progress(
            ((config.generations + 1) * config.population * plan.swings_per_candidate) as u64,
            &format!("{}, seed {seed}", plan.what),
        );
        let counted = |candidates: &[Vec<f64>]| {
            bar.inc((candidates.len() * plan.swings_per_candidate) as u64);
            evaluate(candidates)
        };
        let found = minimize(plan.bounds, &config, counted, |_, best| {
            bar.set_message(format!("best {best:.4e}"))
        })
        .map_err(usage)?;
        let (min_step, evaluations) = plan.polish;
        let polished = polish(
            plan.bounds,
            &found.best,
            found.best_value,
            min_step,
            evaluations,
            counted,
        )
        .map_err(usage)?;
        bar.finish_and_clear();
        searches.push(SeededSearch {
            seed,
            found,
            polished,
        });
    }
    Ok(searches)
}
