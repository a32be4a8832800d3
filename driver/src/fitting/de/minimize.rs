//! [`minimize`]: the differential evolution itself (see the parent module's
//! documentation for the algorithm).

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{evaluate_batch, index_of_min, Bounds, DeConfig, DeError, DeResult, Strategy};

/// Minimises an objective over `bounds` by differential evolution (see the
/// module documentation for the algorithm).
///
/// `evaluate` gets a whole generation of candidates at once (so the caller can
/// evaluate them in parallel) and must return one value per candidate, in
/// order; a `NaN` value counts as `+inf`. `progress(generation, best_value)`
/// is called after each generation, with generations numbered from 1.
///
/// The run costs `population * (1 + generations run)` evaluations, reported
/// exactly in [`DeResult::evaluations`].
pub fn minimize(
    bounds: &Bounds,
    config: &DeConfig,
    mut evaluate: impl FnMut(&[Vec<f64>]) -> Vec<f64>,
    mut progress: impl FnMut(usize, f64),
) -> Result<DeResult, DeError> {
    bounds.validate()?;
    config.validate()?;
    let np = config.population;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);

    let mut unit = latin_hypercube(np, bounds.dim(), &mut rng);
    let mut points: Vec<Vec<f64>> = unit.iter().map(|u| bounds.scale(u)).collect();
    let mut values = evaluate_batch(&mut evaluate, &points)?;
    let mut evaluations = np;
    let mut best = index_of_min(&values);
    let mut generations = 0;
    let mut converged = false;

    for generation in 1..=config.generations {
        let (low, high) = config.mutation;
        let f = low + (high - low) * rng.random::<f64>();
        let trials: Vec<Vec<f64>> = (0..np)
            .map(|i| make_trial(i, best, &unit, f, config, &mut rng))
            .collect();
        let trial_points: Vec<Vec<f64>> = trials.iter().map(|u| bounds.scale(u)).collect();
        let trial_values = evaluate_batch(&mut evaluate, &trial_points)?;
        evaluations += np;

        let candidates = trials.into_iter().zip(trial_points).zip(trial_values);
        for (i, ((trial, point), value)) in candidates.enumerate() {
            if value <= values[i] {
                unit[i] = trial;
                points[i] = point;
                values[i] = value;
            }
        }
        best = index_of_min(&values);
        generations = generation;
        progress(generation, values[best]);

        if let Some(tol) = config.tolerance {
            if population_converged(&values, tol) {
                converged = true;
                break;
            }
        }
    }

    Ok(DeResult {
        best: points.swap_remove(best),
        best_value: values[best],
        evaluations,
        generations,
        converged,
    })
}

/// Latin hypercube sample of `np` points in `[0, 1]^dim`.
fn latin_hypercube(np: usize, dim: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let mut population = vec![vec![0.0; dim]; np];
    let mut strata: Vec<usize> = (0..np).collect();
    let width = 1.0 / np as f64;
    for j in 0..dim {
        strata.shuffle(rng);
        for (member, &stratum) in population.iter_mut().zip(&strata) {
            member[j] = (stratum as f64 + rng.random::<f64>()) * width;
        }
    }
    population
}

/// Builds the trial vector for member `target` (mutation, binomial crossover
/// and bound repair), in unit coordinates.
pub(super) fn make_trial(
    target: usize,
    best: usize,
    population: &[Vec<f64>],
    f: f64,
    config: &DeConfig,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    let mut picks = [0; 3];
    let needed = match config.strategy {
        Strategy::Best1Bin => 2,
        Strategy::Rand1Bin => 3,
    };
    pick_distinct(rng, population.len(), target, &mut picks[..needed]);
    let (base, r1, r2) = match config.strategy {
        Strategy::Best1Bin => (best, picks[0], picks[1]),
        Strategy::Rand1Bin => (picks[0], picks[1], picks[2]),
    };
    let (base, r1, r2) = (&population[base], &population[r1], &population[r2]);

    let mut trial = population[target].clone();
    let forced = rng.random_range(0..trial.len());
    for (j, component) in trial.iter_mut().enumerate() {
        // Draw for every component, forced or not, so the stream of random
        // numbers does not depend on which component is forced.
        let crossed = rng.random::<f64>() < config.crossover;
        if crossed || j == forced {
            *component = base[j] + f * (r1[j] - r2[j]);
        }
    }
    for component in &mut trial {
        if !(0.0..=1.0).contains(component) {
            *component = rng.random::<f64>();
        }
    }
    trial
}

/// Fills `out` with distinct indices in `0..n`, all different from `exclude`.
/// Needs `n > out.len()`, which [`MIN_POPULATION`] guarantees.
fn pick_distinct(rng: &mut ChaCha8Rng, n: usize, exclude: usize, out: &mut [usize]) {
    for k in 0..out.len() {
        out[k] = loop {
            let candidate = rng.random_range(0..n);
            if candidate != exclude && !out[..k].contains(&candidate) {
                break candidate;
            }
        };
    }
}

/// scipy's stopping rule with `atol = 0`: all values finite and
/// `std(values) <= tol * |mean(values)|`.
pub(super) fn population_converged(values: &[f64], tol: f64) -> bool {
    if !values.iter().all(|v| v.is_finite()) {
        return false;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let variance = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    variance.sqrt() <= tol * mean.abs()
}
