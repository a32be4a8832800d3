//! Identification: the damper parameters that make the knee follow normal
//! gait, by bounded differential evolution on the objective of Eq. (6).

use std::time::Instant;

use swingknee_model::ForceConvention;

use crate::case::{DamperKind, DamperParams};
use crate::de::{self, Bounds, DeConfig};
use crate::runner::Runner;
use crate::study::{Scored, Study};
use crate::DriverError;

/// How to fit one damper.
#[derive(Debug, Clone)]
pub struct FitOptions {
    /// Which damper.
    pub kind: DamperKind,
    /// Bounds of its three parameters (SI).
    pub bounds: [(f64, f64); 3],
    /// Force convention.
    pub convention: ForceConvention,
    /// Differential evolution settings (seed included).
    pub de: DeConfig,
    /// Whether to polish the best point with a bounded pattern search.
    pub polish: bool,
}

/// A fitted damper.
#[derive(Debug, Clone)]
pub struct Fit {
    /// The options it was fitted with.
    pub options: FitOptions,
    /// The best swing found.
    pub best: Scored,
    /// Swings simulated.
    pub evaluations: usize,
    /// DE generations run.
    pub generations: usize,
    /// Wall time, s.
    pub seconds: f64,
    /// Parameters within 0.1 % of the range from a bound, by name.
    pub on_bounds: Vec<&'static str>,
}

/// Objective of a failed swing: worse than any real one.
const FAILED: f64 = f64::INFINITY;

/// Fits one damper; `progress(evaluations, best objective)` after each batch.
pub fn fit(
    study: &Study,
    runner: &dyn Runner,
    options: &FitOptions,
    mut progress: impl FnMut(usize, f64),
) -> Result<Fit, DriverError> {
    let started = Instant::now();
    let bounds = Bounds(options.bounds.to_vec());
    let evaluations = std::cell::Cell::new(0usize);
    let evaluate = |candidates: &[Vec<f64>]| -> Vec<f64> {
        let cases = candidates
            .iter()
            .map(|p| {
                let damper = DamperParams::new(options.kind, [p[0], p[1], p[2]]);
                study.case(damper, options.convention)
            })
            .collect();
        evaluations.set(evaluations.get() + candidates.len());
        study
            .score(runner, cases)
            .into_iter()
            .map(|r| r.map_or(FAILED, |s| s.metrics.objective))
            .collect()
    };
    let usage = |e: de::DeError| DriverError::Usage(e.to_string());
    let mut result = de::minimize(&bounds, &options.de, &evaluate, |_, best| {
        progress(evaluations.get(), best)
    })
    .map_err(usage)?;
    if options.polish {
        let polished = de::polish(
            &bounds,
            &result.best,
            result.best_value,
            1e-6,
            2000,
            &evaluate,
        )
        .map_err(usage)?;
        if polished.best_value < result.best_value {
            result.best = polished.best;
            result.best_value = polished.best_value;
        }
        progress(evaluations.get(), result.best_value);
    }
    let evaluations = evaluations.get();
    let damper = DamperParams::new(
        options.kind,
        [result.best[0], result.best[1], result.best[2]],
    );
    let best = study
        .score(runner, vec![study.case(damper, options.convention)])
        .pop()
        .expect("one case gives one result")?;
    progress(evaluations, best.metrics.objective);
    let on_bounds = options
        .kind
        .parameter_names()
        .iter()
        .zip(options.bounds.iter().zip(&result.best))
        .filter(|(_, ((lo, hi), v))| {
            let margin = 1e-3 * (hi - lo);
            **v - lo < margin || hi - **v < margin
        })
        .map(|(name, _)| *name)
        .collect();
    Ok(Fit {
        options: options.clone(),
        best,
        evaluations: evaluations + 1,
        generations: result.generations,
        seconds: started.elapsed().as_secs_f64(),
        on_bounds,
    })
}
