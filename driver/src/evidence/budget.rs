//! The error budget: how much each modelling and numerical choice moves a
//! fitted damper's RMS knee-angle error and its knee trajectory: at the
//! fitted parameters, and after re-fitting them under the alternative (a
//! pattern search from the optimum, so a choice the damper can absorb by
//! other parameters shows as the smaller re-fitted change).
//!
//! Each choice is swapped for an alternative, one at a time, and the swing
//! simulated in-process by the model (which gives the FMU's numbers,
//! `tests/fmu_vs_model.rs`); the integrator's row runs the model's
//! error-controlled Dormand-Prince integrator at [`REFERENCE_TOLERANCE`]
//! instead of the study's default tolerance (checked against SciPy in
//! `tests/cli/reference_solution.rs`).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use swingknee_model::{
    simulate, swing_metrics, ExtensionStop, ForceConvention, GaitTable, Integrator, ShankState,
    SwingConfig, ThighMotion, Trajectory, Window, DEFAULT_TOLERANCE,
};

use crate::fitting::de::{self, Bounds};
use crate::simulation::case::DamperParams;
use crate::simulation::natural_spline::NaturalThigh;
use crate::simulation::study::{Study, STEP};
use crate::DriverError;

/// The tolerance of the integrator row's reference solution.
pub const REFERENCE_TOLERANCE: f64 = 1e-10;

/// Random draws of the rounding of Winter's data.
pub const ROUNDING_DRAWS: usize = 10;

/// Seed of those draws (fixed: the budget is reproducible).
const ROUNDING_SEED: u64 = 13;

/// Largest number of swings of the re-fit under one alternative.
const REFIT_EVALUATIONS: usize = 150;

/// One choice swapped for its alternative.
#[derive(Debug, Clone, PartialEq)]
pub struct Effect {
    /// The choice and its alternative, e.g. "stop stiffness x 2".
    pub label: String,
    /// RMS error with the alternative minus the study's, deg, at the fitted
    /// parameters (for the rounding row: the largest change in absolute
    /// value over the draws, with its sign).
    pub rms_change_deg: f64,
    /// The same after re-fitting the parameters under the alternative (a
    /// pattern search from the optimum): how much the choice moves the
    /// *fitted* RMS.
    pub refit_change_deg: f64,
    /// Largest |knee angle with the alternative - the study's| over the swing
    /// at the fitted parameters, deg.
    pub knee_change_deg: f64,
}

/// The budget of one damper.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// The damper.
    pub damper: DamperParams,
    /// Its RMS error as the study computes it, deg.
    pub rms_deg: f64,
    /// One row per choice.
    pub effects: Vec<Effect>,
}

/// A swing of given damper parameters under one alternative: trajectory,
/// RMS error (deg), objective R (rad^2 s).
type Alternative<'a> =
    Box<dyn Fn(DamperParams) -> Result<(Trajectory, f64, f64), DriverError> + Sync + 'a>;

/// The study's swing with `config` (damper replaced), `thigh` and `initial`
/// on the table `gait`, whose normal gait is the reference, sampled every
/// `step`.
fn run(
    gait: &GaitTable,
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    initial: ShankState,
    window: Window,
    step: f64,
    damper: DamperParams,
) -> Result<(Trajectory, f64, f64), DriverError> {
    let config = SwingConfig {
        damper: damper.to_model(),
        ..*config
    };
    let trajectory = simulate(&config, thigh, initial, gait.end_time(), step)?;
    let m = swing_metrics(&trajectory, &gait.normal()?, window)?;
    Ok((trajectory, m.rms_error.to_degrees(), m.objective))
}

/// Largest |knee angle difference| over the samples both share, deg.
fn knee_change(a: &Trajectory, b: &Trajectory) -> f64 {
    a.samples
        .iter()
        .filter_map(|s| {
            b.samples
                .iter()
                .find(|o| (o.state.t - s.state.t).abs() < 1e-12)
                .map(|o| (o.loads.knee_angle - s.loads.knee_angle).abs())
        })
        .fold(0.0, f64::max)
        .to_degrees()
}

/// `gait` with every value moved by a uniform draw within half a unit of the
/// digit it was published to: angles 0.1 deg, hip accelerations 0.1 m/s^2,
/// shank angular velocity 0.01 rad/s (Winter's Appendix A).
fn rounded(gait: &GaitTable, rng: &mut ChaCha8Rng) -> GaitTable {
    let mut jitter = |column: &[f64], half: f64| -> Vec<f64> {
        column
            .iter()
            .map(|v| v + rng.random_range(-half..half))
            .collect()
    };
    let half_angle = 0.05_f64.to_radians();
    GaitTable {
        time: gait.time.clone(),
        thigh_angle: jitter(&gait.thigh_angle, half_angle),
        hip_acceleration_x: jitter(&gait.hip_acceleration_x, 0.05),
        hip_acceleration_y: jitter(&gait.hip_acceleration_y, 0.05),
        shank_angle: jitter(&gait.shank_angle, half_angle),
        shank_angular_velocity: jitter(&gait.shank_angular_velocity, 0.005),
    }
}

/// RMS (deg) after re-fitting `damper` under `alternative` within `bounds`.
fn refit(
    alternative: &Alternative,
    damper: DamperParams,
    bounds: &[(f64, f64); 3],
) -> Result<f64, DriverError> {
    let kind = damper.kind();
    let (_, rms, objective) = alternative(damper)?;
    let evaluate = |candidates: &[Vec<f64>]| -> Vec<f64> {
        candidates
            .par_iter()
            .map(|p| {
                alternative(DamperParams::new(kind, [p[0], p[1], p[2]]))
                    .map_or(f64::INFINITY, |(_, _, r)| r)
            })
            .collect()
    };
    let polished = de::polish(
        &Bounds(bounds.to_vec()),
        &damper.values(),
        objective,
        1e-4,
        REFIT_EVALUATIONS,
        evaluate,
    )
    .map_err(|e| DriverError::Usage(e.to_string()))?;
    if polished.best_value >= objective {
        return Ok(rms);
    }
    let p = polished.best;
    Ok(alternative(DamperParams::new(kind, [p[0], p[1], p[2]]))?.1)
}

/// The budget of `damper` (fitted within `bounds`) on the study's data.
pub fn budget(
    study: &Study,
    damper: DamperParams,
    bounds: &[(f64, f64); 3],
    convention: ForceConvention,
) -> Result<Budget, DriverError> {
    let gait: &GaitTable = &study.gait;
    let window = study.window;
    let config = SwingConfig {
        convention,
        ..SwingConfig::default()
    };
    let thigh = &gait.thigh()?;
    let natural = &NaturalThigh::new(gait)?;
    let initial = gait.toe_off_state();
    let normal = &study.normal;
    let spline_velocity = ShankState {
        shank_angular_velocity: normal.shank(initial.t)[1],
        ..initial
    };
    let sharp = SwingConfig {
        friction_velocity: config.friction_velocity / 10.0,
        ..config
    };
    let (base, rms_deg, _) = run(gait, &config, thigh, initial, window, STEP, damper)?;
    let mut rows: Vec<(String, Alternative)> = Vec::new();
    let reference = SwingConfig {
        integrator: Integrator::Adaptive {
            tolerance: REFERENCE_TOLERANCE,
        },
        ..config
    };
    rows.push((
        format!("integrator: tolerance {DEFAULT_TOLERANCE:.0e} -> {REFERENCE_TOLERANCE:.0e}"),
        Box::new(move |d| run(gait, &reference, thigh, initial, window, STEP, d)),
    ));
    rows.push((
        "metric sampling: 1 ms -> 0.5 ms samples".into(),
        Box::new(move |d| run(gait, &config, thigh, initial, window, STEP / 2.0, d)),
    ));
    rows.push((
        "thigh splines: not-a-knot -> natural end conditions".into(),
        Box::new(move |d| run(gait, &config, natural, initial, window, STEP, d)),
    ));
    rows.push((
        format!(
            "toe-off shank velocity: tabulated {:.3} -> spline derivative {:.3} rad/s",
            initial.shank_angular_velocity, spline_velocity.shank_angular_velocity
        ),
        Box::new(move |d| run(gait, &config, thigh, spline_velocity, window, STEP, d)),
    ));
    rows.push((
        format!(
            "sgn(v) smoothing: tanh(v / {:.0e} m/s) -> tanh(v / {:.0e} m/s)",
            config.friction_velocity, sharp.friction_velocity
        ),
        Box::new(move |d| run(gait, &sharp, thigh, initial, window, STEP, d)),
    ));
    for (what, factor) in [
        ("stop stiffness", 0.5),
        ("stop stiffness", 2.0),
        ("stop damping", 0.5),
        ("stop damping", 2.0),
    ] {
        let stop = if what == "stop stiffness" {
            ExtensionStop {
                stiffness: config.stop.stiffness * factor,
                ..config.stop
            }
        } else {
            ExtensionStop {
                damping: config.stop.damping * factor,
                ..config.stop
            }
        };
        let c = SwingConfig { stop, ..config };
        rows.push((
            format!("{what} x {factor}"),
            Box::new(move |d| run(gait, &c, thigh, initial, window, STEP, d)),
        ));
    }
    let mut effects = Vec::new();
    for (label, alternative) in &rows {
        let (t, rms, _) = alternative(damper)?;
        effects.push(Effect {
            label: label.clone(),
            rms_change_deg: rms - rms_deg,
            refit_change_deg: refit(alternative, damper, bounds)? - rms_deg,
            knee_change_deg: knee_change(&base, &t),
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(ROUNDING_SEED);
    let mut worst = Effect {
        label: format!(
            "Winter's rounding: values moved within half their last digit ({ROUNDING_DRAWS} draws, largest change)"
        ),
        rms_change_deg: 0.0,
        refit_change_deg: 0.0,
        knee_change_deg: 0.0,
    };
    for _ in 0..ROUNDING_DRAWS {
        let g = rounded(gait, &mut rng);
        let (g_thigh, g_initial) = (g.thigh()?, g.toe_off_state());
        let alternative: Alternative =
            Box::new(|d| run(&g, &config, &g_thigh, g_initial, window, STEP, d));
        let (t, rms, _) = alternative(damper)?;
        if (rms - rms_deg).abs() > worst.rms_change_deg.abs() {
            worst.rms_change_deg = rms - rms_deg;
        }
        let refitted = refit(&alternative, damper, bounds)? - rms_deg;
        if refitted.abs() > worst.refit_change_deg.abs() {
            worst.refit_change_deg = refitted;
        }
        worst.knee_change_deg = worst.knee_change_deg.max(knee_change(&base, &t));
    }
    effects.push(worst);
    Ok(Budget {
        damper,
        rms_deg,
        effects,
    })
}
