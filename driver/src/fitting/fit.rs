//! Identification: the damper parameters that make the knee follow normal
//! gait, by bounded differential evolution on the objective of Eq. (6).

use std::time::Instant;

use swingknee_model::ForceConvention;

use crate::fitting::de::{self, Bounds, DeConfig};
use crate::simulation::case::{DamperKind, DamperParams};
use crate::simulation::runner::Runner;
use crate::simulation::study::{Scored, Study};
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

/// The objective of `options` over a batch of parameter vectors: R of each
/// simulated swing (`FAILED` where the swing fails), counting evaluations.
fn objective<'a>(
    study: &'a Study,
    runner: &'a dyn Runner,
    options: &'a FitOptions,
    evaluations: &'a std::cell::Cell<usize>,
) -> impl Fn(&[Vec<f64>]) -> Vec<f64> + 'a {
    move |candidates: &[Vec<f64>]| -> Vec<f64> {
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
    }
}

/// Largest number of swings of one polish.
const POLISH_EVALUATIONS: usize = 2000;

/// Smallest pattern-search step of a polish, as a fraction of each range.
const POLISH_MIN_STEP: f64 = 1e-6;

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
    let evaluate = objective(study, runner, options, &evaluations);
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
            POLISH_MIN_STEP,
            POLISH_EVALUATIONS,
            &evaluate,
        )
        .map_err(usage)?;
        if polished.best_value < result.best_value {
            result.best = polished.best;
            result.best_value = polished.best_value;
        }
        progress(evaluations.get(), result.best_value);
    }
    let best = finish(study, runner, options, &result.best)?;
    progress(evaluations.get(), best.metrics.objective);
    Ok(Fit {
        on_bounds: on_bounds(options, &result.best),
        options: options.clone(),
        best,
        evaluations: evaluations.get() + 1,
        generations: result.generations,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// `fit` polished from its best point by the bounded pattern search (the
/// same as fitting with `polish`, without repeating the evolution): the
/// returned fit has `options.polish` set, its own evaluations and time.
pub fn polish(study: &Study, runner: &dyn Runner, fit: &Fit) -> Result<Fit, DriverError> {
    let started = Instant::now();
    let options = FitOptions {
        polish: true,
        ..fit.options.clone()
    };
    let bounds = Bounds(options.bounds.to_vec());
    let evaluations = std::cell::Cell::new(0usize);
    let start = fit.best.case.damper.values().to_vec();
    let polished = de::polish(
        &bounds,
        &start,
        fit.best.metrics.objective,
        POLISH_MIN_STEP,
        POLISH_EVALUATIONS,
        objective(study, runner, &options, &evaluations),
    )
    .map_err(|e| DriverError::Usage(e.to_string()))?;
    let point = if polished.best_value < fit.best.metrics.objective {
        polished.best
    } else {
        start
    };
    let best = finish(study, runner, &options, &point)?;
    Ok(Fit {
        on_bounds: on_bounds(&options, &point),
        options,
        best,
        evaluations: evaluations.get() + 1,
        generations: polished.generations,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The swing at `point`, simulated once more to keep its trajectory.
fn finish(
    study: &Study,
    runner: &dyn Runner,
    options: &FitOptions,
    point: &[f64],
) -> Result<Scored, DriverError> {
    let damper = DamperParams::new(options.kind, [point[0], point[1], point[2]]);
    study
        .score(runner, vec![study.case(damper, options.convention)])
        .pop()
        .expect("one case gives one result")
}

/// The names of the parameters of `point` within 0.1 % of the range from a
/// bound of `options`.
fn on_bounds(options: &FitOptions, point: &[f64]) -> Vec<&'static str> {
    options
        .kind
        .parameter_names()
        .iter()
        .zip(options.bounds.iter().zip(point))
        .filter(|(_, ((lo, hi), v))| {
            let margin = 1e-3 * (hi - lo);
            **v - lo < margin || hi - **v < margin
        })
        .map(|(name, _)| *name)
        .collect()
}

#[cfg(test)]
mod tests;
