//! Bounded differential evolution (DE) and a bounded compass-search polish.
//!
//! The identification of the damper parameters is a small (a handful of
//! dimensions), bounded, non-convex problem whose objective, a simulated
//! swing, is expensive and may fail (the simulation can diverge). This module
//! minimises such an objective with the differential evolution of Storn and
//! Price (1997), following `scipy.optimize.differential_evolution` closely
//! (same defaults, same initialisation, bound repair and stopping rule, so its
//! documented behaviour is a reference), and then refines the best point with
//! a bounded compass search ([`polish`]).
//!
//! # Why hand-written
//!
//! The differential-evolution crates on crates.io are unmaintained, or they do
//! not offer what the driver needs all at once: bounds, a seed that makes the
//! run bit-for-bit reproducible, and *synchronous whole-generation*
//! evaluation, so that the caller can simulate one generation's candidates in
//! parallel without the result depending on how it schedules them. The
//! algorithm itself is short, so it is written here and tested on the usual
//! benchmark functions (see the tests at the bottom).
//!
//! # The algorithm ([`minimize`])
//!
//! All work is done in the unit hypercube `[0, 1]^d`; a point is scaled to the
//! bounds (`lower + u * (upper - lower)`) only when it is handed to the
//! objective. This makes the mutation scale and the polish step sizes
//! independent of the units of each parameter, as in scipy.
//!
//! 1. **Initialisation.** `NP` points by Latin hypercube sampling: each axis
//!    is cut into `NP` equal strata, every stratum holds exactly one point, at
//!    a uniform random position inside it, and the strata are paired across
//!    axes by independent random permutations. This covers the box more
//!    evenly than plain uniform sampling (scipy's default `init='latinhypercube'`).
//!    The whole population is evaluated in one batch.
//! 2. **Each generation** (scipy's `updating='deferred'`):
//!    * the mutation factor `F` is drawn once, uniformly from
//!      [`DeConfig::mutation`] ("dithering"), which speeds convergence
//!      noticeably compared with a fixed `F`;
//!    * for every member `i` a mutant is built from the *current* population:
//!      `best + F * (x_r1 - x_r2)` ([`Strategy::Best1Bin`]) or
//!      `x_r0 + F * (x_r1 - x_r2)` ([`Strategy::Rand1Bin`]), where the `r`s
//!      are distinct random members other than `i`;
//!    * binomial crossover: each component of the trial comes from the mutant
//!      with probability [`DeConfig::crossover`], otherwise from member `i`;
//!      one randomly chosen component always comes from the mutant, so the
//!      trial differs from its parent;
//!    * **bounds:** a trial component that falls outside `[0, 1]` is replaced
//!      by a uniform random value in `[0, 1]` (scipy's approach, not
//!      reflection or clipping, which would pile points up on the faces of the
//!      box);
//!    * all `NP` trials are evaluated in one batch, then each trial replaces
//!      its parent if its value is lower than or equal to the parent's
//!      (accepting ties lets the population drift across plateaus).
//! 3. **Stopping.** After [`DeConfig::generations`] generations, or earlier,
//!    when a tolerance is set, as soon as every value in the population is
//!    finite and `std(values) <= atol + tol * |mean(values)|` with `atol = 0`
//!    (scipy's rule; `std` is the population standard deviation).
//!
//! A `NaN` returned by the objective (a failed simulation, say) is treated as
//! `+inf`: the candidate loses every comparison with a finite value and can
//! never become the best point once any finite value has been seen.
//!
//! # Determinism
//!
//! All random numbers come from one `ChaCha8Rng` seeded with
//! [`DeConfig::seed`], and they are drawn only while building a generation,
//! never while it is being evaluated. The objective sees whole generations
//! and its results are used only by index, so the same bounds, configuration
//! and seed give bit-identical results however the caller evaluates a batch
//! (sequentially, on a thread pool, in any order), provided each value itself
//! is reproducible. (A new major version of `rand` may change the streams.)

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

/// The smallest population accepted: one target plus enough distinct members
/// for the difference vectors, with room to spare (scipy needs five for its
/// `*2bin` strategies; `Rand1Bin` needs four).
pub const MIN_POPULATION: usize = 5;

/// Population members per dimension in [`DeConfig::for_dim`]: scipy's default
/// `popsize=15`, a generous population that spends evaluations on robustness
/// against local minima.
pub const POPULATION_PER_DIM: usize = 15;

/// Default generation cap: scipy's default `maxiter=1000`.
pub const DEFAULT_GENERATIONS: usize = 1000;

/// Default dither range for the mutation factor `F`: scipy's default
/// `mutation=(0.5, 1)`. Larger `F` widens the search, smaller `F` speeds
/// convergence; drawing it per generation gets some of both.
pub const DEFAULT_MUTATION: (f64, f64) = (0.5, 1.0);

/// Default crossover probability `CR`: scipy's default `recombination=0.7`.
/// A high value lets correlated parameters move together.
pub const DEFAULT_CROSSOVER: f64 = 0.7;

/// Default relative tolerance of the stopping rule: scipy's default `tol=0.01`.
pub const DEFAULT_TOLERANCE: f64 = 0.01;

/// The initial step of [`polish`], as a fraction of each parameter's range.
pub const POLISH_INITIAL_STEP: f64 = 0.1;

/// Errors from [`minimize`] and [`polish`]; each message names the offending
/// input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeError {
    /// The bounds are empty, not finite, or have `lower >= upper`.
    #[error("bad bounds: {0}")]
    BadBounds(String),
    /// A configuration value (population, mutation, crossover, tolerance,
    /// polish step) is out of range.
    #[error("bad configuration: {0}")]
    BadConfig(String),
    /// The start point given to [`polish`] has the wrong length, is not finite
    /// or lies outside the bounds.
    #[error("bad start point: {0}")]
    BadStart(String),
    /// The objective returned a different number of values than it was given
    /// candidates.
    #[error("the objective returned {got} values for {expected} candidates")]
    EvaluationCount {
        /// Number of candidates passed to the objective.
        expected: usize,
        /// Number of values it returned.
        got: usize,
    },
}

/// Box bounds: one `(lower, upper)` pair per dimension.
///
/// Valid bounds are non-empty, finite and have `lower < upper` in every
/// dimension; [`minimize`] and [`polish`] check this.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds(pub Vec<(f64, f64)>);

impl Bounds {
    /// Validated constructor.
    pub fn new(limits: Vec<(f64, f64)>) -> Result<Self, DeError> {
        let bounds = Self(limits);
        bounds.validate()?;
        Ok(bounds)
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.0.len()
    }

    /// Checks that the bounds are non-empty, finite and have `lower < upper`.
    pub fn validate(&self) -> Result<(), DeError> {
        if self.0.is_empty() {
            return Err(DeError::BadBounds(
                "the bounds are empty (no dimensions)".into(),
            ));
        }
        for (j, &(lower, upper)) in self.0.iter().enumerate() {
            if !lower.is_finite() || !upper.is_finite() {
                return Err(DeError::BadBounds(format!(
                    "dimension {j}: bounds ({lower}, {upper}) are not finite"
                )));
            }
            if lower >= upper {
                return Err(DeError::BadBounds(format!(
                    "dimension {j}: lower bound {lower} is not below upper bound {upper}"
                )));
            }
        }
        Ok(())
    }

    /// Whether `x` has one component per dimension and each lies within its
    /// bounds (inclusive).
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.0.len()
            && x.iter()
                .zip(&self.0)
                .all(|(&v, &(lower, upper))| lower <= v && v <= upper)
    }

    /// Maps a point of the unit hypercube into the box. The result is clamped
    /// so that rounding can never put it outside the bounds.
    fn scale(&self, u: &[f64]) -> Vec<f64> {
        debug_assert!(
            u.iter().all(|v| (0.0..=1.0).contains(v)),
            "unrepaired unit point {u:?}"
        );
        u.iter()
            .zip(&self.0)
            .map(|(&v, &(lower, upper))| (lower + v * (upper - lower)).clamp(lower, upper))
            .collect()
    }

    /// Maps a point of the box into the unit hypercube.
    fn unscale(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(&self.0)
            .map(|(&v, &(lower, upper))| ((v - lower) / (upper - lower)).clamp(0.0, 1.0))
            .collect()
    }
}

/// How the mutant vector is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strategy {
    /// `best + F * (x_r1 - x_r2)` with binomial crossover: scipy's default,
    /// fast on smooth and moderately multimodal problems.
    #[default]
    Best1Bin,
    /// `x_r0 + F * (x_r1 - x_r2)` with binomial crossover: slower, but keeps
    /// more diversity on strongly multimodal problems.
    Rand1Bin,
}

/// Settings of [`minimize`]. Start from [`DeConfig::for_dim`], which gives
/// scipy's defaults, and override fields as needed.
#[derive(Debug, Clone, PartialEq)]
pub struct DeConfig {
    /// Population size `NP`, at least [`MIN_POPULATION`].
    pub population: usize,
    /// Maximum number of generations after the initial population.
    pub generations: usize,
    /// Range `(low, high)` from which the mutation factor `F` is drawn once
    /// per generation; `0 < low <= high <= 2`. Equal ends give a fixed `F`.
    pub mutation: (f64, f64),
    /// Crossover probability `CR` in `[0, 1]`.
    pub crossover: f64,
    /// Mutation strategy.
    pub strategy: Strategy,
    /// Seed of the `ChaCha8Rng` that drives everything random.
    pub seed: u64,
    /// Relative tolerance `tol` of the stopping rule
    /// `std(values) <= tol * |mean(values)|`; `None` runs every generation.
    ///
    /// The rule is relative to the mean value: an objective whose minimum is
    /// far from zero (a large constant offset) stops early and coarsely, one
    /// whose minimum is zero runs until the population has collapsed. Use
    /// [`polish`] or a smaller `tol` when the point must be precise.
    pub tolerance: Option<f64>,
}

impl DeConfig {
    /// scipy's defaults for a problem of `dim` dimensions:
    /// `NP = 15 * dim` (at least [`MIN_POPULATION`]), [`DEFAULT_GENERATIONS`],
    /// [`DEFAULT_MUTATION`], [`DEFAULT_CROSSOVER`], [`Strategy::Best1Bin`],
    /// seed 0 and tolerance [`DEFAULT_TOLERANCE`].
    pub fn for_dim(dim: usize) -> Self {
        Self {
            population: (POPULATION_PER_DIM * dim).max(MIN_POPULATION),
            generations: DEFAULT_GENERATIONS,
            mutation: DEFAULT_MUTATION,
            crossover: DEFAULT_CROSSOVER,
            strategy: Strategy::default(),
            seed: 0,
            tolerance: Some(DEFAULT_TOLERANCE),
        }
    }

    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), DeError> {
        if self.population < MIN_POPULATION {
            return Err(DeError::BadConfig(format!(
                "population {} is below the minimum of {MIN_POPULATION}",
                self.population
            )));
        }
        let (low, high) = self.mutation;
        // Written so that NaN fails too.
        if !(low > 0.0 && low <= high && high <= 2.0) {
            return Err(DeError::BadConfig(format!(
                "mutation range ({low}, {high}) must satisfy 0 < low <= high <= 2"
            )));
        }
        if !(0.0..=1.0).contains(&self.crossover) {
            return Err(DeError::BadConfig(format!(
                "crossover {} must lie in [0, 1]",
                self.crossover
            )));
        }
        if let Some(tol) = self.tolerance {
            if !(tol.is_finite() && tol >= 0.0) {
                return Err(DeError::BadConfig(format!(
                    "tolerance {tol} must be finite and non-negative"
                )));
            }
        }
        Ok(())
    }
}

/// Outcome of [`minimize`] or [`polish`].
#[derive(Debug, Clone, PartialEq)]
pub struct DeResult {
    /// Best point found, in the caller's coordinates (within the bounds).
    pub best: Vec<f64>,
    /// Objective value at `best` (`+inf` if no finite value was ever seen).
    pub best_value: f64,
    /// Number of candidates evaluated (for [`polish`], not counting the start
    /// point, whose value the caller supplied).
    pub evaluations: usize,
    /// Generations run (for [`polish`], poll rounds).
    pub generations: usize,
    /// [`minimize`]: the tolerance rule stopped the run (always `false`
    /// without a tolerance). [`polish`]: the step shrank below `min_step`
    /// rather than the budget running out.
    pub converged: bool,
}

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

/// Refines `start` (whose objective value is `start_value`) by a bounded
/// compass (pattern) search.
///
/// Each poll round evaluates, in one `evaluate` call (so it parallelises), the
/// up to `2 * dim` compass points `x ± step * range_j * e_j` and, after a
/// successful round, one *pattern* point (below). Every moved coordinate is
/// clamped to its bounds, and a point that the clamp leaves at `x` is skipped,
/// so no candidate ever leaves the box. If the best point of the round is
/// strictly better than `x`, the search moves there and keeps the step;
/// otherwise the step is halved and the pattern forgotten. The step starts at
/// [`POLISH_INITIAL_STEP`] (10% of each range) and the search ends when it
/// falls below `min_step` (a fraction of each range, in `(0, 1]`) or when
/// `max_evaluations` candidates have been evaluated; the last round is cut
/// short, if need be, to stay within the budget (the pattern point goes
/// first). As in [`minimize`], `NaN` counts as `+inf`.
///
/// The pattern point is `x + d + d'`, where `d` is the move just made and `d'`
/// the one before it (if that round also succeeded), in the spirit of Hooke
/// and Jeeves. Two alternating axis moves along a diagonal valley add up to a
/// diagonal step, and a pattern move that succeeds grows the next one, so the
/// search accelerates along narrow curved valleys where plain compass search
/// crawls: on 2-D Rosenbrock from 0.22 away it gets within 1e-8 of the minimum
/// in about 1,400 evaluations, where plain compass search was still 2e-3 away
/// after 20,000. It costs one extra evaluation per round.
///
/// Compass search needs no gradient and no line search, which suits a
/// simulated objective whose derivatives are unavailable or unreliable, and it
/// never returns a point worse than `start`.
pub fn polish(
    bounds: &Bounds,
    start: &[f64],
    start_value: f64,
    min_step: f64,
    max_evaluations: usize,
    mut evaluate: impl FnMut(&[Vec<f64>]) -> Vec<f64>,
) -> Result<DeResult, DeError> {
    bounds.validate()?;
    if start.len() != bounds.dim() {
        return Err(DeError::BadStart(format!(
            "start has {} components for {} dimensions",
            start.len(),
            bounds.dim()
        )));
    }
    if let Some(j) = start
        .iter()
        .zip(&bounds.0)
        .position(|(&v, &(lower, upper))| !(lower <= v && v <= upper))
    {
        return Err(DeError::BadStart(format!(
            "component {j} ({}) is not within its bounds {:?}",
            start[j], bounds.0[j]
        )));
    }
    if !(min_step > 0.0 && min_step <= 1.0) {
        return Err(DeError::BadConfig(format!(
            "polish min_step {min_step} must lie in (0, 1]"
        )));
    }

    let mut unit = bounds.unscale(start);
    let mut best = start.to_vec();
    let mut best_value = finite_or_inf(start_value);
    let mut step = POLISH_INITIAL_STEP;
    // Displacements (unit coordinates) of the last successful round and of
    // the pattern point to try next.
    let mut last_move: Option<Vec<f64>> = None;
    let mut pattern: Option<Vec<f64>> = None;
    let mut evaluations = 0;
    let mut rounds = 0;
    let mut converged = false;

    loop {
        if step < min_step {
            converged = true;
            break;
        }
        let remaining = max_evaluations - evaluations;
        if remaining == 0 {
            break;
        }
        let mut polls = Vec::with_capacity(2 * unit.len() + 1);
        if let Some(shift) = &pattern {
            let poll = add_clamped(&unit, shift);
            if poll != unit {
                polls.push(poll);
            }
        }
        for j in 0..unit.len() {
            for delta in [step, -step] {
                let moved = (unit[j] + delta).clamp(0.0, 1.0);
                if moved != unit[j] {
                    let mut poll = unit.clone();
                    poll[j] = moved;
                    polls.push(poll);
                }
            }
        }
        polls.truncate(remaining);
        if polls.is_empty() {
            // The step is below the resolution of the coordinates.
            step *= 0.5;
            continue;
        }
        let mut points: Vec<Vec<f64>> = polls.iter().map(|u| bounds.scale(u)).collect();
        let values = evaluate_batch(&mut evaluate, &points)?;
        evaluations += points.len();
        rounds += 1;

        let k = index_of_min(&values);
        if values[k] < best_value {
            let moved = polls.swap_remove(k);
            let shift: Vec<f64> = moved.iter().zip(&unit).map(|(a, b)| a - b).collect();
            pattern = Some(match &last_move {
                Some(previous) => shift.iter().zip(previous).map(|(a, b)| a + b).collect(),
                None => shift.clone(),
            });
            last_move = Some(shift);
            unit = moved;
            best = points.swap_remove(k);
            best_value = values[k];
        } else {
            step *= 0.5;
            last_move = None;
            pattern = None;
        }
    }

    Ok(DeResult {
        best,
        best_value,
        evaluations,
        generations: rounds,
        converged,
    })
}

/// `u + shift`, clamped to the unit hypercube.
fn add_clamped(u: &[f64], shift: &[f64]) -> Vec<f64> {
    u.iter()
        .zip(shift)
        .map(|(a, b)| (a + b).clamp(0.0, 1.0))
        .collect()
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
fn make_trial(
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

/// Calls the objective on a batch, checks the count and maps `NaN` to `+inf`.
fn evaluate_batch(
    evaluate: &mut impl FnMut(&[Vec<f64>]) -> Vec<f64>,
    points: &[Vec<f64>],
) -> Result<Vec<f64>, DeError> {
    let mut values = evaluate(points);
    if values.len() != points.len() {
        return Err(DeError::EvaluationCount {
            expected: points.len(),
            got: values.len(),
        });
    }
    for value in &mut values {
        *value = finite_or_inf(*value);
    }
    Ok(values)
}

/// `NaN` becomes `+inf`; everything else is kept (including `±inf`).
fn finite_or_inf(value: f64) -> f64 {
    if value.is_nan() {
        f64::INFINITY
    } else {
        value
    }
}

/// Index of the first smallest value (`values` holds no `NaN`).
fn index_of_min(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, &value) in values.iter().enumerate() {
        if value < values[best] {
            best = i;
        }
    }
    best
}

/// scipy's stopping rule with `atol = 0`: all values finite and
/// `std(values) <= tol * |mean(values)|`.
fn population_converged(values: &[f64], tol: f64) -> bool {
    if !values.iter().all(|v| v.is_finite()) {
        return false;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let variance = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    variance.sqrt() <= tol * mean.abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// Evaluates a batch with a point-wise function.
    fn batch(f: impl Fn(&[f64]) -> f64) -> impl FnMut(&[Vec<f64>]) -> Vec<f64> {
        move |xs: &[Vec<f64>]| xs.iter().map(|x| f(x)).collect()
    }

    /// Like [`batch`], but asserts that every candidate lies within `bounds`
    /// and counts the candidates.
    fn checked<'a>(
        bounds: &'a Bounds,
        count: &'a Cell<usize>,
        f: impl Fn(&[f64]) -> f64 + 'a,
    ) -> impl FnMut(&[Vec<f64>]) -> Vec<f64> + 'a {
        move |xs: &[Vec<f64>]| {
            count.set(count.get() + xs.len());
            xs.iter()
                .map(|x| {
                    assert!(bounds.contains(x), "{x:?} is outside {:?}", bounds.0);
                    f(x)
                })
                .collect()
        }
    }

    fn distance(a: &[f64], b: &[f64]) -> f64 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    }

    fn sphere(x: &[f64], centre: &[f64]) -> f64 {
        x.iter().zip(centre).map(|(a, c)| (a - c) * (a - c)).sum()
    }

    fn rosenbrock(x: &[f64]) -> f64 {
        x.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum()
    }

    fn rastrigin(x: &[f64]) -> f64 {
        10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos())
                .sum::<f64>()
    }

    const CENTRE: [f64; 3] = [1.5, -2.0, 0.25];

    #[test]
    fn shifted_sphere_3d() {
        let bounds = Bounds(vec![(-5.0, 5.0); 3]);
        let config = DeConfig::for_dim(3);
        let count = Cell::new(0);
        let f = checked(&bounds, &count, |x| sphere(x, &CENTRE));
        let r = minimize(&bounds, &config, f, |_, _| {}).unwrap();
        let err = distance(&r.best, &CENTRE);
        eprintln!(
            "sphere 3-D: {} evaluations, {} generations, converged {}, value {:e}, error {err:e}",
            r.evaluations, r.generations, r.converged, r.best_value
        );
        assert!(err < 1e-6, "{r:?}");
        assert!(r.best_value < 1e-12, "{r:?}");
        assert_eq!(r.evaluations, count.get());
        assert_eq!(r.evaluations, 45 * (1 + r.generations));
    }

    #[test]
    fn rosenbrock_2d_and_3d() {
        for dim in [2, 3] {
            let bounds = Bounds(vec![(-2.0, 2.0); dim]);
            let minimum = vec![1.0; dim];
            let count = Cell::new(0);

            // Differential evolution alone, scipy's defaults.
            let config = DeConfig::for_dim(dim);
            let r = minimize(
                &bounds,
                &config,
                checked(&bounds, &count, rosenbrock),
                |_, _| {},
            )
            .unwrap();
            let err = distance(&r.best, &minimum);
            eprintln!(
                "rosenbrock {dim}-D, DE: {} evaluations, {} generations, converged {}, value {:e}, error {err:e}",
                r.evaluations, r.generations, r.converged, r.best_value
            );
            assert!(err < 1e-4, "{r:?}");

            // A short DE run (10 generations) finished by the polish.
            let short = DeConfig {
                generations: 10,
                ..config
            };
            let coarse = minimize(
                &bounds,
                &short,
                checked(&bounds, &count, rosenbrock),
                |_, _| {},
            )
            .unwrap();
            let coarse_err = distance(&coarse.best, &minimum);
            assert!(
                coarse_err > 1e-2,
                "the short run is already too good: {coarse:?}"
            );
            let p = polish(
                &bounds,
                &coarse.best,
                coarse.best_value,
                1e-9,
                20_000,
                checked(&bounds, &count, rosenbrock),
            )
            .unwrap();
            let err = distance(&p.best, &minimum);
            eprintln!(
                "rosenbrock {dim}-D, 10 generations ({} evaluations, error {coarse_err:.2e}) + polish: {} evaluations, {} rounds, converged {}, value {:e}, error {err:e}",
                coarse.evaluations, p.evaluations, p.generations, p.converged, p.best_value
            );
            assert!(err < 1e-4, "{p:?}");
            assert!(p.converged, "{p:?}");
        }
    }

    #[test]
    fn polish_alone_on_rosenbrock_from_the_classic_start() {
        let bounds = Bounds(vec![(-2.0, 2.0); 2]);
        let start = [-1.2, 1.0];
        let count = Cell::new(0);
        let f = checked(&bounds, &count, rosenbrock);
        let p = polish(&bounds, &start, rosenbrock(&start), 1e-9, 20_000, f).unwrap();
        let err = distance(&p.best, &[1.0, 1.0]);
        eprintln!(
            "polish, rosenbrock 2-D from (-1.2, 1): {} evaluations, {} rounds, value {:e}, error {err:e}",
            p.evaluations, p.generations, p.best_value
        );
        assert!(err < 1e-4, "{p:?}");
        assert_eq!(p.evaluations, count.get());
    }

    #[test]
    fn rastrigin_3d_five_seeds() {
        let bounds = Bounds(vec![(-5.12, 5.12); 3]);
        for seed in 0..5 {
            let config = DeConfig {
                seed,
                ..DeConfig::for_dim(3)
            };
            let count = Cell::new(0);
            let r = minimize(
                &bounds,
                &config,
                checked(&bounds, &count, rastrigin),
                |_, _| {},
            )
            .unwrap();
            let err = distance(&r.best, &[0.0; 3]);
            eprintln!(
                "rastrigin 3-D, seed {seed}: {} evaluations, {} generations, converged {}, value {:e}, error {err:e}",
                r.evaluations, r.generations, r.converged, r.best_value
            );
            assert!(r.best_value < 1e-6, "seed {seed}: {r:?}");
            assert!(err < 1e-6, "seed {seed}: {r:?}");
            assert!(r.evaluations <= 10_000, "seed {seed}: {r:?}");
        }
    }

    #[test]
    fn rand1bin_finds_rastrigin_minimum() {
        let bounds = Bounds(vec![(-5.12, 5.12); 3]);
        let config = DeConfig {
            strategy: Strategy::Rand1Bin,
            ..DeConfig::for_dim(3)
        };
        let count = Cell::new(0);
        let r = minimize(
            &bounds,
            &config,
            checked(&bounds, &count, rastrigin),
            |_, _| {},
        )
        .unwrap();
        eprintln!(
            "rastrigin 3-D, Rand1Bin: {} evaluations, {} generations, value {:e}",
            r.evaluations, r.generations, r.best_value
        );
        assert!(distance(&r.best, &[0.0; 3]) < 1e-6, "{r:?}");
    }

    /// Runs DE on a non-dyadic sphere and records every candidate it sees.
    fn recorded_run(
        seed: u64,
        evaluate_batch: impl Fn(&[Vec<f64>]) -> Vec<f64>,
    ) -> (DeResult, Vec<Vec<f64>>) {
        let bounds = Bounds(vec![(-3.0, 4.0), (0.1, 0.7), (-10.0, -1.0)]);
        let config = DeConfig {
            seed,
            generations: 40,
            strategy: Strategy::Rand1Bin,
            ..DeConfig::for_dim(3)
        };
        let mut seen = Vec::new();
        let r = minimize(
            &bounds,
            &config,
            |xs: &[Vec<f64>]| {
                seen.extend_from_slice(xs);
                evaluate_batch(xs)
            },
            |_, _| {},
        )
        .unwrap();
        (r, seen)
    }

    fn point_bits(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    fn bits(xs: &[Vec<f64>]) -> Vec<Vec<u64>> {
        xs.iter().map(|x| point_bits(x)).collect()
    }

    #[test]
    fn deterministic_for_a_seed_however_a_batch_is_evaluated() {
        let centre = [0.1, 0.3, -std::f64::consts::E];
        let f = move |x: &[f64]| sphere(x, &centre);
        let sequential = |xs: &[Vec<f64>]| xs.iter().map(|x| f(x)).collect::<Vec<_>>();
        // Back to front.
        let reversed = |xs: &[Vec<f64>]| {
            let mut values: Vec<f64> = xs.iter().rev().map(|x| f(x)).collect();
            values.reverse();
            values
        };
        // On three threads.
        let threaded = |xs: &[Vec<f64>]| {
            let chunk = xs.len().div_ceil(3);
            std::thread::scope(|scope| {
                let handles: Vec<_> = xs
                    .chunks(chunk)
                    .map(|part| scope.spawn(move || part.iter().map(|x| f(x)).collect::<Vec<_>>()))
                    .collect();
                handles
                    .into_iter()
                    .flat_map(|h| h.join().unwrap())
                    .collect()
            })
        };

        let (a, seen_a) = recorded_run(7, sequential);
        for (name, (b, seen_b)) in [
            ("same", recorded_run(7, sequential)),
            ("reversed", recorded_run(7, reversed)),
            ("threaded", recorded_run(7, threaded)),
        ] {
            assert_eq!(bits(&seen_a), bits(&seen_b), "{name}: candidates differ");
            assert_eq!(point_bits(&a.best), point_bits(&b.best), "{name}");
            assert_eq!(a.best_value.to_bits(), b.best_value.to_bits(), "{name}");
            assert_eq!(a, b, "{name}");
        }

        let (c, seen_c) = recorded_run(8, sequential);
        assert_eq!(seen_a.len(), seen_c.len());
        assert_ne!(
            bits(&seen_a[..1]),
            bits(&seen_c[..1]),
            "first candidates equal"
        );
        assert_ne!(point_bits(&a.best), point_bits(&c.best), "bests equal");
        assert_ne!(a.best_value, c.best_value);
    }

    #[test]
    fn candidates_stay_within_bounds_when_the_minimum_is_outside() {
        // The unconstrained minimum (7, -9, 0.3) lies outside the box, so most
        // mutants leave it and are repaired; the constrained one is the
        // corner-edge point (2, -3, 0.3).
        let bounds = Bounds(vec![(-1.0, 2.0), (-3.0, 1.0), (0.0, 0.5)]);
        let centre = [7.0, -9.0, 0.3];
        let expected = [2.0, -3.0, 0.3];
        for strategy in [Strategy::Best1Bin, Strategy::Rand1Bin] {
            let count = Cell::new(0);
            let config = DeConfig {
                strategy,
                generations: 300,
                // The minimum value, 61, is far from 0, so the relative
                // tolerance would stop the run long before 1e-6.
                tolerance: None,
                ..DeConfig::for_dim(3)
            };
            let f = checked(&bounds, &count, |x| sphere(x, &centre));
            let r = minimize(&bounds, &config, f, |_, _| {}).unwrap();
            assert!(bounds.contains(&r.best));
            assert!(distance(&r.best, &expected) < 1e-6, "{strategy:?}: {r:?}");
            assert_eq!(r.evaluations, count.get());
        }

        // The polish, started near the corner, clamps its polls to the box.
        let count = Cell::new(0);
        let start = [1.95, -2.9, 0.45];
        let f = checked(&bounds, &count, |x| sphere(x, &centre));
        let p = polish(&bounds, &start, sphere(&start, &centre), 1e-9, 10_000, f).unwrap();
        assert!(bounds.contains(&p.best));
        assert!(distance(&p.best, &expected) < 1e-6, "{p:?}");
        assert_eq!(p.evaluations, count.get());
        assert!(p.converged);
    }

    #[test]
    fn out_of_range_components_are_redrawn_uniformly() {
        // Every member at the upper face except two whose difference points
        // further out: with F = 1 every mutated component of Best1Bin lands
        // at 1.5 and must be redrawn.
        let mut population = vec![vec![1.0; 2]; 6];
        population[1] = vec![0.5; 2];
        population[2] = vec![0.0; 2];
        let config = DeConfig {
            crossover: 1.0,
            ..DeConfig::for_dim(2)
        };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut redrawn = Vec::new();
        for _ in 0..2000 {
            let trial = make_trial(0, 0, &population, 1.0, &config, &mut rng);
            assert!(trial.iter().all(|v| (0.0..=1.0).contains(v)), "{trial:?}");
            redrawn.extend(
                trial
                    .into_iter()
                    .filter(|&v| v != 1.0 && v != 0.5 && v != 0.0),
            );
        }
        // Mutants are 1 + (x_r1 - x_r2) with x in {0, 0.5, 1}: 1.5 and 2 lie
        // outside and are redrawn, not clipped to 1 or reflected.
        assert!(redrawn.len() > 500, "{}", redrawn.len());
        let mean = redrawn.iter().sum::<f64>() / redrawn.len() as f64;
        assert!((mean - 0.5).abs() < 0.05, "mean of redrawn values {mean}");
    }

    fn bad_config(config: &DeConfig) -> String {
        let bounds = Bounds(vec![(0.0, 1.0); 2]);
        let never = |_: &[Vec<f64>]| -> Vec<f64> { panic!("evaluated despite bad input") };
        match minimize(&bounds, config, never, |_, _| {}) {
            Err(e @ DeError::BadConfig(_)) => e.to_string(),
            other => panic!("expected BadConfig, got {other:?}"),
        }
    }

    fn bad_bounds(limits: Vec<(f64, f64)>) -> String {
        let never = |_: &[Vec<f64>]| -> Vec<f64> { panic!("evaluated despite bad input") };
        let bounds = Bounds(limits);
        let de = minimize(&bounds, &DeConfig::for_dim(2), never, |_, _| {});
        let polished = polish(&bounds, &[0.0, 0.0], 0.0, 1e-6, 100, never);
        assert_eq!(de.as_ref().err(), polished.as_ref().err());
        assert_eq!(
            Bounds::new(bounds.0.clone()).err(),
            de.as_ref().err().cloned()
        );
        match de {
            Err(e @ DeError::BadBounds(_)) => e.to_string(),
            other => panic!("expected BadBounds, got {other:?}"),
        }
    }

    #[test]
    fn bad_input_is_rejected_with_a_message_naming_the_problem() {
        assert!(bad_bounds(vec![]).contains("empty"));
        let msg = bad_bounds(vec![(0.0, 1.0), (3.0, 3.0)]);
        assert!(
            msg.contains("dimension 1") && msg.contains("not below"),
            "{msg}"
        );
        let msg = bad_bounds(vec![(0.0, 1.0), (4.0, -1.0)]);
        assert!(
            msg.contains("dimension 1") && msg.contains("not below"),
            "{msg}"
        );
        let msg = bad_bounds(vec![(f64::NAN, 1.0), (0.0, 1.0)]);
        assert!(msg.contains("dimension 0") && msg.contains("NaN"), "{msg}");
        let msg = bad_bounds(vec![(0.0, 1.0), (0.0, f64::INFINITY)]);
        assert!(
            msg.contains("dimension 1") && msg.contains("not finite"),
            "{msg}"
        );

        let base = DeConfig::for_dim(2);
        let msg = bad_config(&DeConfig {
            population: 4,
            ..base.clone()
        });
        assert!(
            msg.contains("population 4") && msg.contains("minimum of 5"),
            "{msg}"
        );
        for mutation in [(0.0, 1.0), (0.9, 0.5), (0.5, 2.5), (f64::NAN, 1.0)] {
            let msg = bad_config(&DeConfig {
                mutation,
                ..base.clone()
            });
            assert!(msg.contains("mutation"), "{msg}");
        }
        for crossover in [-0.1, 1.5, f64::NAN] {
            let msg = bad_config(&DeConfig {
                crossover,
                ..base.clone()
            });
            assert!(msg.contains("crossover"), "{msg}");
        }
        for tol in [-1.0, f64::NAN, f64::INFINITY] {
            let msg = bad_config(&DeConfig {
                tolerance: Some(tol),
                ..base.clone()
            });
            assert!(msg.contains("tolerance"), "{msg}");
        }
        // The smallest valid population is accepted.
        let five = DeConfig {
            population: 5,
            generations: 3,
            ..base
        };
        assert!(five.validate().is_ok());
        assert_eq!(DeConfig::for_dim(0).population, 5);
        assert_eq!(DeConfig::for_dim(4).population, 60);

        let bounds = Bounds(vec![(0.0, 1.0); 2]);
        let never = |_: &[Vec<f64>]| -> Vec<f64> { panic!("evaluated despite bad input") };
        let err = polish(&bounds, &[0.5], 0.0, 1e-6, 100, never).unwrap_err();
        assert!(matches!(err, DeError::BadStart(_)) && err.to_string().contains("1 components"));
        let err = polish(&bounds, &[0.5, 1.5], 0.0, 1e-6, 100, never).unwrap_err();
        assert!(matches!(err, DeError::BadStart(_)) && err.to_string().contains("component 1"));
        let err = polish(&bounds, &[0.5, f64::NAN], 0.0, 1e-6, 100, never).unwrap_err();
        assert!(matches!(err, DeError::BadStart(_)) && err.to_string().contains("component 1"));
        for min_step in [0.0, -1.0, 2.0, f64::NAN] {
            let err = polish(&bounds, &[0.5, 0.5], 0.0, min_step, 100, never).unwrap_err();
            assert!(err.to_string().contains("min_step"), "{err}");
        }

        // An objective that returns the wrong number of values.
        let short = |xs: &[Vec<f64>]| vec![0.0; xs.len() - 1];
        let err = minimize(&bounds, &five, short, |_, _| {}).unwrap_err();
        assert_eq!(
            err,
            DeError::EvaluationCount {
                expected: 5,
                got: 4
            }
        );
        let err = polish(&bounds, &[0.5, 0.5], 0.0, 1e-6, 100, short).unwrap_err();
        assert_eq!(
            err,
            DeError::EvaluationCount {
                expected: 4,
                got: 3
            }
        );
    }

    #[test]
    fn nan_values_count_as_infinity() {
        // NaN on the left 60% of the box (a simulation that fails there); the
        // minimum (1.5, -2, 0.25) lies in the valid part, near the edge.
        let bounds = Bounds(vec![(-5.0, 5.0); 3]);
        let f = |x: &[f64]| {
            if x[0] < 1.0 {
                f64::NAN
            } else {
                sphere(x, &CENTRE)
            }
        };
        let mut reported = Vec::new();
        let config = DeConfig::for_dim(3);
        let r = minimize(&bounds, &config, batch(f), |g, v| reported.push((g, v))).unwrap();
        assert!(distance(&r.best, &CENTRE) < 1e-6, "{r:?}");
        assert!(r.best_value.is_finite());
        assert_eq!(reported.len(), r.generations);
        for (i, &(generation, value)) in reported.iter().enumerate() {
            assert_eq!(generation, i + 1);
            assert!(!value.is_nan());
        }
        assert!(reported.windows(2).all(|w| w[1].1 <= w[0].1));

        // A start whose value is NaN is improved on by any finite value.
        let p = polish(&bounds, &[0.0, 0.0, 0.0], f64::NAN, 1e-9, 10_000, batch(f)).unwrap();
        assert!(distance(&p.best, &CENTRE) < 1e-6, "{p:?}");

        // Everything NaN: no panic, the value is +inf, the count still exact.
        let all_nan = DeConfig {
            generations: 5,
            ..DeConfig::for_dim(3)
        };
        let r = minimize(&bounds, &all_nan, batch(|_| f64::NAN), |_, v| {
            assert_eq!(v, f64::INFINITY)
        })
        .unwrap();
        assert_eq!(r.best_value, f64::INFINITY);
        assert!(bounds.contains(&r.best));
        assert_eq!(r.evaluations, 45 * 6);
        assert!(!r.converged);
    }

    #[test]
    fn evaluations_progress_and_tolerance() {
        let bounds = Bounds(vec![(-5.0, 5.0); 3]);
        // The minimum value is 1, so the relative tolerance can be met.
        let f = |x: &[f64]| 1.0 + sphere(x, &CENTRE);

        // Without a tolerance every generation runs.
        let fixed = DeConfig {
            generations: 7,
            tolerance: None,
            ..DeConfig::for_dim(3)
        };
        let count = Cell::new(0);
        let calls = Cell::new(0);
        let mut reported = Vec::new();
        let r = minimize(
            &bounds,
            &fixed,
            |xs: &[Vec<f64>]| {
                calls.set(calls.get() + 1);
                assert_eq!(xs.len(), 45, "one whole generation per call");
                checked(&bounds, &count, f)(xs)
            },
            |g, v| reported.push((g, v)),
        )
        .unwrap();
        assert_eq!((r.generations, r.converged), (7, false));
        assert_eq!(r.evaluations, 45 * 8);
        assert_eq!(count.get(), 45 * 8);
        assert_eq!(calls.get(), 8);
        assert_eq!(
            reported.iter().map(|p| p.0).collect::<Vec<_>>(),
            (1..=7).collect::<Vec<_>>()
        );
        assert_eq!(reported.last().unwrap().1, r.best_value);

        // scipy's default tol = 0.01 stops the run early.
        let count = Cell::new(0);
        let config = DeConfig::for_dim(3);
        let r = minimize(&bounds, &config, checked(&bounds, &count, f), |_, _| {}).unwrap();
        eprintln!(
            "1 + sphere, tol 0.01: {} evaluations, {} generations, value {:e}",
            r.evaluations, r.generations, r.best_value
        );
        assert!(r.converged);
        assert!(r.generations < config.generations);
        assert_eq!(r.evaluations, count.get());
        assert_eq!(r.evaluations, 45 * (r.generations + 1));
        assert!(r.best_value < 1.0 + 1e-3, "{r:?}");
    }

    #[test]
    fn polish_respects_its_budget_and_never_gets_worse() {
        let bounds = Bounds(vec![(-5.0, 5.0); 3]);
        let f = |x: &[f64]| sphere(x, &CENTRE);

        // A budget that ends in the middle of a round is met exactly.
        for budget in [0, 1, 7, 20] {
            let count = Cell::new(0);
            let start = [0.0, 0.0, 0.0];
            let p = polish(
                &bounds,
                &start,
                f(&start),
                1e-9,
                budget,
                checked(&bounds, &count, f),
            )
            .unwrap();
            assert_eq!(p.evaluations, budget);
            assert_eq!(count.get(), budget);
            assert!(!p.converged);
            assert!(p.best_value <= f(&start));
        }

        // Started at the minimum, the polish returns the start unchanged.
        let count = Cell::new(0);
        let p = polish(
            &bounds,
            &CENTRE,
            0.0,
            1e-3,
            1000,
            checked(&bounds, &count, f),
        )
        .unwrap();
        assert_eq!(p.best, CENTRE.to_vec());
        assert_eq!(p.best_value, 0.0);
        assert!(p.converged);
        // 0.1 halved to below 1e-3 takes 7 failed rounds of 6 polls.
        assert_eq!(p.evaluations, 7 * 6);
    }
}
