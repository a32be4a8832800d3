//! Evidence that an optimum is global: the same fit from several seeds and
//! one other population size, the spread of R and of the parameters across
//! them, and a local polish from the best point with its gain.
//!
//! Differential evolution gives no proof of a global minimum; independent
//! runs that land on the same R (within [`TOLERANCE`]) from different random
//! starts are the practical evidence, and a polish that gains little shows
//! the point is a local minimum too. Runs that disagree are reported, never
//! hidden: the study prints [`Agreement::agrees`] beside every fit.

use rayon::prelude::*;

use crate::fitting::fit::Fit;
use crate::DriverError;

/// Largest relative spread of R, (max - min) / min, over the runs for them
/// to count as agreeing: 1 %.
pub const TOLERANCE: f64 = 0.01;

/// The runs to make: `seeds` seeds from `first` at `population`, and
/// `first` at a population a third larger. Each item is (seed, population).
pub fn plan(first: u64, seeds: usize, population: usize) -> Vec<(u64, usize)> {
    let mut runs: Vec<(u64, usize)> = (first..first + seeds as u64)
        .map(|s| (s, population))
        .collect();
    runs.push((first, population + population.div_ceil(3)));
    runs
}

/// The runs of one fit, compared.
#[derive(Debug, Clone)]
pub struct Agreement {
    /// Every run, in the order of [`plan`].
    pub runs: Vec<Fit>,
    /// Index of the run with the smallest R.
    pub best: usize,
    /// The best run polished: the optimum the conclusions use.
    pub optimum: Fit,
    /// R of the best run minus R after the polish, rad^2 s (>= 0).
    pub polish_gain: f64,
    /// (max R - min R) / min R over the runs.
    pub spread: f64,
    /// Each parameter's (min, max) over the runs, SI, in name order.
    pub parameter_ranges: [(f64, f64); 3],
    /// Whether `spread <= TOLERANCE`.
    pub agrees: bool,
}

/// Runs `fit_with(seed, population)` for every item of `plan`, several at
/// once, and polishes the best with `polish`.
///
/// The runs are independent and each is deterministic in its seed, so
/// running them side by side changes no result; it keeps the cores busy
/// between one run's generations, which are too small (45 swings) to fill
/// two cores on their own.
pub fn check(
    plan: &[(u64, usize)],
    fit_with: impl Fn(u64, usize) -> Result<Fit, DriverError> + Sync,
    polish: impl FnOnce(&Fit) -> Result<Fit, DriverError>,
) -> Result<Agreement, DriverError> {
    let runs = plan
        .par_iter()
        .map(|&(seed, population)| fit_with(seed, population))
        .collect::<Result<Vec<_>, _>>()?;
    let objective = |f: &Fit| f.best.metrics.objective;
    let best = (0..runs.len())
        .min_by(|&a, &b| objective(&runs[a]).total_cmp(&objective(&runs[b])))
        .ok_or_else(|| DriverError::Usage("the agreement check needs at least one run".into()))?;
    let optimum = polish(&runs[best])?;
    let (lo, hi) = runs
        .iter()
        .map(objective)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
            (lo.min(r), hi.max(r))
        });
    let spread = (hi - lo) / lo;
    let mut parameter_ranges = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    for f in &runs {
        for (range, v) in parameter_ranges.iter_mut().zip(f.best.case.damper.values()) {
            *range = (range.0.min(v), range.1.max(v));
        }
    }
    Ok(Agreement {
        polish_gain: (objective(&runs[best]) - objective(&optimum)).max(0.0),
        best,
        optimum,
        spread,
        parameter_ranges,
        agrees: spread <= TOLERANCE,
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_has_the_seeds_and_one_other_population() {
        assert_eq!(
            plan(1, 5, 45),
            vec![(1, 45), (2, 45), (3, 45), (4, 45), (5, 45), (1, 60)]
        );
        assert_eq!(plan(7, 1, 8), vec![(7, 8), (7, 11)]);
    }
}
