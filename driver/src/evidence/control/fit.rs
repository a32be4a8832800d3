//! The controllers' fits, each against many gaits at once (a multi-condition
//! objective: the mean [`shortfall`] over a set of grid points), never
//! against normal gait alone.
//!
//! * **The schedule**: at each knot's cadence, the constant command that
//!   serves every amplitude of that frequency best, found by a scan of the
//!   command (0 to 1 by 0.01, then by 0.001 around the best): a
//!   one-dimensional problem, where a scan shows the minimum is global on
//!   its grid, which a search could not.
//! * **The phase law**: its five constants by differential evolution
//!   ([`minimize`]) over the training points, from several seeds, so that
//!   the spread of the optima found is on record beside the best, each
//!   refined by a compass search ([`polish`]) until a step of 0.1 % of
//!   every range improves nothing (or its budget is spent).

use swingknee_model::{CadenceSchedule, Controller, PhaseGains};

use super::objective::shortfall;
use super::Commanded;
use crate::context::Context;
use crate::evidence::robustness::{grid_case, Acceptance};
use crate::evidence::seeded::{seeded_searches, SearchPlan};
use crate::fitting::de::{Bounds, DeConfig};
use crate::simulation::case::{Knee, SwingCase};
use crate::DriverError;

/// The phase law's search box: base command, flexion onset (rad), flexion
/// gain (1/rad), extension onset (rad), extension gain (1/rad). The onsets
/// span the swing's knee angles (toe-off is at 0.75 rad, the normal peak at
/// 1.06 rad); a gain of 100 per rad takes the command from 0 to 1 within
/// 0.6 deg, a switch for an encoder of 0.1 deg.
pub const PHASE_BOUNDS: [(f64, f64); 5] = [
    (0.0, 1.0),
    (0.5, 1.3),
    (0.0, 100.0),
    (0.0, 1.2),
    (0.0, 100.0),
];

/// The polish's smallest step, as a fraction of each range, and its most
/// candidates.
const POLISH: (f64, usize) = (1e-3, 200);

/// The gains of a point in [`PHASE_BOUNDS`]' order.
pub fn phase_gains(x: &[f64]) -> PhaseGains {
    PhaseGains {
        base: x[0],
        flexion_onset: x[1],
        flexion_gain: x[2],
        extension_onset: x[3],
        extension_gain: x[4],
    }
}

/// The mean shortfall of each law over the grid points `points` (amplitude,
/// frequency scale), every swing in one parallel batch. A scheduled law
/// takes each point's frequency scale as its cadence.
pub fn mean_shortfalls(
    context: &Context,
    commanded: &Commanded,
    laws: &[Controller],
    points: &[(f64, f64)],
) -> Vec<f64> {
    let study = context.study;
    let cases: Vec<SwingCase> = laws
        .iter()
        .flat_map(|law| {
            points.iter().map(move |&(a, f)| {
                let knee = Knee {
                    control: Some(commanded.control(*law)),
                    ..Knee::passive(commanded.off)
                };
                grid_case(study, knee, context.convention, a, f)
            })
        })
        .collect();
    let scored = study.score(context.evaluator, cases);
    let rules = Acceptance::default();
    scored
        .chunks(points.len())
        .map(|chunk| {
            let total: f64 = chunk
                .iter()
                .zip(points)
                .map(|(s, &(_, f))| match s {
                    Ok(s) => shortfall(&s.metrics, study.heel_contact() / f, &rules),
                    Err(_) => f64::NAN,
                })
                .sum();
            total / points.len() as f64
        })
        .collect()
}

/// One knot of the fitted schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knot {
    /// Its cadence (frequency scale).
    pub cadence: f64,
    /// The command found.
    pub command: f64,
    /// The mean shortfall over the knot's gaits at that command.
    pub shortfall: f64,
    /// The mean shortfall at the command's ends, 0 and 1 (the scan's
    /// range, to show how much the command matters there).
    pub at_ends: (f64, f64),
}

/// Fits the schedule: at each cadence of `knots`, the command that
/// minimises the mean shortfall over `amplitudes` at that frequency scale.
pub fn fit_schedule(
    context: &Context,
    commanded: &Commanded,
    knots: [f64; 4],
    amplitudes: &[f64],
) -> Result<(CadenceSchedule, Vec<Knot>), DriverError> {
    let mut fitted = Vec::new();
    for &f in &knots {
        let points: Vec<(f64, f64)> = amplitudes.iter().map(|&a| (a, f)).collect();
        let scan = |commands: &[f64]| -> Vec<f64> {
            let laws: Vec<Controller> = commands.iter().map(|&u| Controller::Passive(u)).collect();
            mean_shortfalls(context, commanded, &laws, &points)
        };
        let coarse: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
        let values = scan(&coarse);
        let best = argmin(&values)
            .ok_or_else(|| DriverError::Usage(format!("no swing at cadence {f} ran")))?;
        let fine: Vec<f64> = (-10..=10)
            .map(|i| (coarse[best] + i as f64 / 1000.0).clamp(0.0, 1.0))
            .collect();
        let fine_values = scan(&fine);
        let j = argmin(&fine_values).expect("the coarse best is among them");
        fitted.push(Knot {
            cadence: f,
            command: fine[j],
            shortfall: fine_values[j],
            at_ends: (values[0], values[100]),
        });
    }
    let schedule = CadenceSchedule {
        cadences: knots,
        commands: [0, 1, 2, 3].map(|i| fitted[i].command),
    };
    schedule.validate()?;
    Ok((schedule, fitted))
}

/// The index of the smallest finite value.
fn argmin(values: &[f64]) -> Option<usize> {
    values
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
}

/// One seed's run of the phase law's fit.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseRun {
    /// The seed.
    pub seed: u64,
    /// The gains found.
    pub gains: PhaseGains,
    /// Their mean shortfall over the training points.
    pub shortfall: f64,
    /// The shortfall DE reached before the polish.
    pub de_shortfall: f64,
    /// Which gains sit on a bound of [`PHASE_BOUNDS`] (within 0.1 % of its
    /// range), by index.
    pub on_bounds: Vec<usize>,
    /// Swings simulated.
    pub swings: usize,
    /// Generations run.
    pub generations: usize,
}

/// The indices of the components of `x` within 0.1 % of a bound.
fn on_bounds(x: &[f64]) -> Vec<usize> {
    x.iter()
        .zip(PHASE_BOUNDS)
        .enumerate()
        .filter(|(_, (&v, (low, high)))| {
            let range = high - low;
            v - low <= 1e-3 * range || high - v <= 1e-3 * range
        })
        .map(|(i, _)| i)
        .collect()
}

/// Fits the phase law over `points` from each seed of `seeds` (DE of
/// `de`, its seed replaced, then a compass-search polish of its best); the
/// runs, best first.
pub fn fit_phase(
    context: &Context,
    commanded: &Commanded,
    points: &[(f64, f64)],
    de: &DeConfig,
    seeds: &[u64],
) -> Result<Vec<PhaseRun>, DriverError> {
    let bounds =
        Bounds::new(PHASE_BOUNDS.to_vec()).map_err(|e| DriverError::Usage(e.to_string()))?;
    let plan = SearchPlan {
        what: "phase law",
        bounds: &bounds,
        de,
        seeds,
        polish: POLISH,
        swings_per_candidate: points.len(),
    };
    let evaluate = |candidates: &[Vec<f64>]| {
        let laws: Vec<Controller> = candidates
            .iter()
            .map(|x| Controller::Phase(phase_gains(x)))
            .collect();
        mean_shortfalls(context, commanded, &laws, points)
    };
    let mut runs: Vec<PhaseRun> = seeded_searches(context, &plan, evaluate)?
        .into_iter()
        .map(|s| PhaseRun {
            seed: s.seed,
            gains: phase_gains(&s.polished.best),
            shortfall: s.polished.best_value,
            de_shortfall: s.found.best_value,
            on_bounds: on_bounds(&s.polished.best),
            swings: (s.found.evaluations + s.polished.evaluations) * points.len(),
            generations: s.found.generations,
        })
        .collect();
    runs.sort_by(|a, b| a.shortfall.total_cmp(&b.shortfall));
    Ok(runs)
}
