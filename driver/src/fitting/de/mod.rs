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

/// Calls the objective on a batch, checks the count and maps `NaN` to `+inf`.
pub(super) fn evaluate_batch(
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
pub(super) fn finite_or_inf(value: f64) -> f64 {
    if value.is_nan() {
        f64::INFINITY
    } else {
        value
    }
}

/// Index of the first smallest value (`values` holds no `NaN`).
pub(super) fn index_of_min(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, &value) in values.iter().enumerate() {
        if value < values[best] {
            best = i;
        }
    }
    best
}

mod minimize;
mod polish;
#[cfg(test)]
mod tests;

pub use minimize::minimize;
pub use polish::polish;
