//! The Spencer damper beside the Bingham fit: how much of the study's
//! conclusion rests on the Bingham law, the crudest MR model.
//!
//! A Spencer damper here has Spencer et al. (1997)'s identified shape
//! (gamma, beta, A, n and the ratios of c1, k0 and k1 to c0) and is named
//! by its Bingham asymptote at full extension, the (c_o, f_c, f_o) it tends
//! to at large stroke rates ([`SpencerDamper::matching`]). Four comparisons,
//! each on normal gait, over the robustness grid, and by the adaptive
//! integrator's work on the swing:
//! - the Table 1 MR fit, and the Spencer damper with it as its asymptote;
//! - that Spencer damper without its branch spring (k0 = 0), which shows
//!   what of the difference is the spring's and what the roll-off's;
//! - the fit with the largest yield force the data allow (the top of f_c's
//!   identifiability profile, section 4), where the hysteresis has a force
//!   to act with, and its Spencer damper;
//! - the Spencer damper fitted to normal gait itself: its asymptote found by
//!   DE (the control budget's population, generations and seeds, each run
//!   polished) within Table 1's bounds (c_o from 1 N s/m: Spencer's dashpots
//!   must be > 0), and that asymptote as a Bingham damper. A candidate
//!   whose offset would need the accumulator's free length beyond the
//!   model's 100 m ceiling (a large f_o on a damper of a few N s/m, whose
//!   k1 is then well under 10 N/m) is refused by the FMU and scores
//!   infinity, DE's worst.

use swingknee_model::geometry::damper_length;
use swingknee_model::{
    simulate_with_work, Damper, LegParams, MrDamper, SpencerDamper, SwingConfig, Work,
};

use crate::context::Context;
use crate::evidence::robustness::{grid_of, Acceptance, Grid, Scales};
use crate::evidence::seeded::{seeded_searches, SearchPlan};
use crate::fitting::de::{Bounds, DeConfig};
use crate::request::{ControlBudget, GridRequest};
use crate::simulation::case::{DamperParams, Knee};
use crate::simulation::study::{Scored, STEP};
use crate::DriverError;

/// The bounds of the Spencer fit's asymptote (c_o, f_c, f_o): Table 1's,
/// c_o from 1 N s/m.
pub const FIT_BOUNDS: [(f64, f64); 3] = [(1.0, 1000.0), (0.0, 200.0), (-300.0, 250.0)];

/// The fit's polish: smallest step (a share of each range) and budget.
const POLISH: (f64, usize) = (1e-4, 200);

/// One damper, one model.
#[derive(Debug, Clone)]
pub struct Row {
    /// Which damper.
    pub label: String,
    /// "Bingham" or "Spencer" (and how).
    pub model: String,
    /// The knee simulated (its `spencer` set for the Spencer model).
    pub knee: Knee,
    /// Normal gait.
    pub normal: Scored,
    /// The robustness grid.
    pub grid: Grid,
    /// The model's adaptive integrator on normal gait.
    pub work: Work,
}

/// One seed's Spencer fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitRun {
    /// The seed.
    pub seed: u64,
    /// The asymptote found (c_o, f_c, f_o).
    pub asymptote: [f64; 3],
    /// Its objective R (rad^2 s), DE's and polished.
    pub objective: (f64, f64),
    /// Swings simulated.
    pub swings: usize,
}

/// What the comparison found.
#[derive(Debug, Clone)]
pub struct SpencerStudy {
    /// The length the asymptotes are taken at (full extension), m.
    pub length: f64,
    /// The rows, two per comparison but for the spring's (one).
    pub rows: Vec<Row>,
    /// The Spencer fit's runs, best first.
    pub fit: Vec<FitRun>,
}

/// The Spencer damper with the asymptote `bingham` at `length`.
pub fn matched(bingham: DamperParams, length: f64) -> SpencerDamper {
    let [c_o, f_c, f_o] = bingham.values();
    SpencerDamper::matching(
        &SpencerDamper::SPENCER_1997,
        &MrDamper { c_o, f_c, f_o },
        length,
    )
}

/// Runs the four comparisons for the MR fit `fit`, `yield_force` the
/// largest f_c the data allow, over `scales`, the fit on `budget`.
pub fn run(
    context: &Context,
    fit: DamperParams,
    yield_force: f64,
    scales: &GridRequest,
    budget: &ControlBudget,
) -> Result<SpencerStudy, DriverError> {
    let DamperParams::Mr { c_o, f_o, .. } = fit else {
        return Err(DriverError::Usage(
            "the Spencer comparison takes an MR fit".into(),
        ));
    };
    let length = damper_length(&LegParams::PAPER, 0.0);
    let spencer = |b: DamperParams| Knee {
        spencer: Some(matched(b, length)),
        ..Knee::passive(b)
    };
    let with_yield = DamperParams::Mr {
        c_o,
        f_c: yield_force,
        f_o,
    };
    let runs = fit_spencer(context, length, budget)?;
    let [c, y, o] = runs[0].asymptote;
    let fitted = DamperParams::Mr {
        c_o: c,
        f_c: y,
        f_o: o,
    };
    let no_spring = Knee {
        spencer: Some(SpencerDamper {
            k0: 0.0,
            ..matched(fit, length)
        }),
        ..Knee::passive(fit)
    };
    let t1 = "the Table 1 MR fit".to_string();
    let top = format!("the fit with f_c = {yield_force:.2} N, the largest the data allow");
    let own = "the Spencer damper fitted to normal gait".to_string();
    let plan = [
        (t1.clone(), "Bingham", Knee::passive(fit)),
        (t1.clone(), "Spencer", spencer(fit)),
        (t1, "Spencer, k0 = 0", no_spring),
        (top.clone(), "Bingham", Knee::passive(with_yield)),
        (top, "Spencer", spencer(with_yield)),
        (own.clone(), "Spencer", spencer(fitted)),
        (own, "Bingham (its asymptote)", Knee::passive(fitted)),
    ];
    let rows = plan
        .into_iter()
        .map(|(label, model, knee)| row(context, label, model.into(), knee, scales))
        .collect::<Result<_, _>>()?;
    Ok(SpencerStudy {
        length,
        rows,
        fit: runs,
    })
}

/// Normal gait's scores of `knees`, in order.
fn normal_scores(context: &Context, knees: &[Knee]) -> Vec<Result<Scored, DriverError>> {
    let study = context.study;
    let cases = knees
        .iter()
        .map(|k| {
            let mut case = study.case(k.damper, context.convention);
            case.spencer = k.spencer;
            case
        })
        .collect();
    study.score(context.evaluator, cases)
}

fn row(
    context: &Context,
    label: String,
    model: String,
    knee: Knee,
    scales: &GridRequest,
) -> Result<Row, DriverError> {
    let study = context.study;
    let normal = normal_scores(context, &[knee])
        .pop()
        .expect("one case was scored")?;
    let grid = grid_of(
        study,
        context.evaluator,
        knee,
        context.convention,
        Scales {
            amplitudes: &scales.amplitudes,
            frequencies: &scales.frequencies,
        },
        &Acceptance::default(),
    );
    let damper = knee.spencer.map_or(knee.damper.to_model(), Damper::Spencer);
    let config = SwingConfig {
        damper,
        convention: context.convention,
        ..SwingConfig::default()
    };
    let (_, work) = simulate_with_work(
        &config,
        &study.gait.thigh()?,
        study.gait.toe_off_state(),
        study.heel_contact(),
        STEP,
    )?;
    Ok(Row {
        label,
        model,
        knee,
        normal,
        grid,
        work,
    })
}

/// Fits the Spencer damper's asymptote to normal gait from each seed of
/// `budget`; the runs, best first.
fn fit_spencer(
    context: &Context,
    length: f64,
    budget: &ControlBudget,
) -> Result<Vec<FitRun>, DriverError> {
    let bounds = Bounds::new(FIT_BOUNDS.to_vec()).map_err(|e| DriverError::Usage(e.to_string()))?;
    let de = DeConfig {
        population: budget.population,
        generations: budget.generations,
        ..DeConfig::for_dim(3)
    };
    let plan = SearchPlan {
        what: "Spencer damper",
        bounds: &bounds,
        de: &de,
        seeds: &budget.seeds,
        polish: POLISH,
        swings_per_candidate: 1,
    };
    let evaluate = |candidates: &[Vec<f64>]| -> Vec<f64> {
        let knees: Vec<Knee> = candidates
            .iter()
            .map(|x| {
                let b = DamperParams::Mr {
                    c_o: x[0],
                    f_c: x[1],
                    f_o: x[2],
                };
                Knee {
                    spencer: Some(matched(b, length)),
                    ..Knee::passive(b)
                }
            })
            .collect();
        normal_scores(context, &knees)
            .into_iter()
            .map(|s| s.map_or(f64::NAN, |s| s.metrics.objective))
            .collect()
    };
    let mut runs: Vec<FitRun> = seeded_searches(context, &plan, evaluate)?
        .into_iter()
        .map(|s| FitRun {
            seed: s.seed,
            asymptote: [s.polished.best[0], s.polished.best[1], s.polished.best[2]],
            objective: (s.found.best_value, s.polished.best_value),
            swings: s.found.evaluations + s.polished.evaluations,
        })
        .collect();
    runs.sort_by(|a, b| a.objective.1.total_cmp(&b.objective.1));
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_matched_damper_s_asymptote_is_the_bingham_damper() {
        let fit = DamperParams::Mr {
            c_o: 923.4,
            f_c: 42.97,
            f_o: -97.04,
        };
        let length = damper_length(&LegParams::PAPER, 0.0);
        let a = matched(fit, length).asymptote(length);
        for (ours, theirs) in [(a.c_o, 923.4), (a.f_c, 42.97), (a.f_o, -97.04)] {
            assert!((ours - theirs).abs() < 1e-9, "{ours} against {theirs}");
        }
    }
}
