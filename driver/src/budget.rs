//! The error budget: how much each modelling and numerical choice moves a
//! fitted damper's RMS knee-angle error and its knee trajectory, at the
//! fitted parameters (not re-fitted: a change far below the gap between two
//! dampers cannot reverse their comparison, and one near it is flagged by the
//! report).
//!
//! Each choice is swapped for an alternative, one at a time, and the swing
//! simulated in-process by the model (which gives the FMU's numbers bit for
//! bit, `tests/fmu_vs_model.rs`); the integrator's row uses the independent
//! Dormand-Prince reference of [`crate::reference`] instead.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swingknee_model::{
    simulate, swing_metrics, ExtensionStop, ForceConvention, GaitTable, ShankState, SwingConfig,
    ThighMotion, Trajectory,
};

use crate::case::DamperParams;
use crate::natural_spline::NaturalThigh;
use crate::study::{Study, STEP};
use crate::{reference, DriverError};

/// Random draws of the rounding of Winter's data.
pub const ROUNDING_DRAWS: usize = 20;

/// Seed of those draws (fixed: the budget is reproducible).
const ROUNDING_SEED: u64 = 13;

/// One choice swapped for its alternative.
#[derive(Debug, Clone, PartialEq)]
pub struct Effect {
    /// The choice and its alternative, e.g. "stop stiffness x 2".
    pub label: String,
    /// RMS error with the alternative minus the study's, deg (for the
    /// rounding row: the largest change in absolute value over the draws,
    /// with its sign).
    pub rms_change_deg: f64,
    /// Largest |knee angle with the alternative - the study's| over the swing,
    /// deg.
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

/// The study's swing with `config`, `thigh` and `initial` (from the table
/// `gait`, whose normal gait is the reference), sampled every `step`.
fn run(
    gait: &GaitTable,
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    initial: ShankState,
    study: &Study,
    step: f64,
) -> Result<(Trajectory, f64), DriverError> {
    let trajectory = simulate(config, thigh, initial, gait.end_time(), step)?;
    let metrics = swing_metrics(&trajectory, &gait.normal()?, study.window)?;
    Ok((trajectory, metrics.rms_error.to_degrees()))
}

/// Largest |knee angle difference| over the samples both share, deg.
fn knee_change(a: &Trajectory, b: &Trajectory) -> f64 {
    a.samples
        .iter()
        .filter_map(|s| {
            b.samples
                .iter()
                .find(|o| (o.t - s.t).abs() < 1e-12)
                .map(|o| (o.knee_angle - s.knee_angle).abs())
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

/// The budget of `damper` on the study's data.
pub fn budget(
    study: &Study,
    damper: DamperParams,
    convention: ForceConvention,
) -> Result<Budget, DriverError> {
    let gait: &GaitTable = &study.gait;
    let config = SwingConfig {
        damper: damper.to_model(),
        convention,
        ..SwingConfig::default()
    };
    let thigh = gait.thigh()?;
    let initial = gait.toe_off_state();
    let (base, rms_deg) = run(gait, &config, &thigh, initial, study, STEP)?;
    let mut effects = Vec::new();
    let mut push = |label: String, (t, rms): (Trajectory, f64)| {
        effects.push(Effect {
            label,
            rms_change_deg: rms - rms_deg,
            knee_change_deg: knee_change(&base, &t),
        });
    };

    let exact = reference::solve(&config, &thigh, initial, gait.end_time(), STEP)?;
    let exact_rms = swing_metrics(&exact, &study.normal, study.window)?
        .rms_error
        .to_degrees();
    push(
        format!(
            "integrator: RK4 at {:.1} ms substeps -> Dormand-Prince 5(4) at tolerance {:.0e}",
            config.effective_substep() * 1e3,
            reference::TOLERANCE
        ),
        (exact, exact_rms),
    );
    push(
        "metric sampling: 1 ms -> 0.5 ms samples".into(),
        run(gait, &config, &thigh, initial, study, STEP / 2.0)?,
    );
    push(
        "thigh splines: not-a-knot -> natural end conditions".into(),
        run(gait, &config, &NaturalThigh::new(gait)?, initial, study, STEP)?,
    );
    let spline_velocity = ShankState {
        shank_angular_velocity: study.normal.shank(initial.t)[1],
        ..initial
    };
    push(
        format!(
            "toe-off shank velocity: tabulated {:.3} -> spline derivative {:.3} rad/s",
            initial.shank_angular_velocity, spline_velocity.shank_angular_velocity
        ),
        run(gait, &config, &thigh, spline_velocity, study, STEP)?,
    );
    let sharp = SwingConfig {
        friction_velocity: config.friction_velocity / 10.0,
        ..config
    };
    push(
        format!(
            "sgn(v) smoothing: tanh(v / {:.0e} m/s) -> tanh(v / {:.0e} m/s)",
            config.friction_velocity, sharp.friction_velocity
        ),
        run(gait, &sharp, &thigh, initial, study, STEP)?,
    );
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
        push(
            format!("{what} x {factor}"),
            run(
                gait,
                &SwingConfig { stop, ..config },
                &thigh,
                initial,
                study,
                STEP,
            )?,
        );
    }
    let mut rng = ChaCha8Rng::seed_from_u64(ROUNDING_SEED);
    let mut worst = Effect {
        label: format!(
            "Winter's rounding: values moved within half their last digit ({ROUNDING_DRAWS} draws, largest change)"
        ),
        rms_change_deg: 0.0,
        knee_change_deg: 0.0,
    };
    for _ in 0..ROUNDING_DRAWS {
        let g = rounded(gait, &mut rng);
        let (t, rms) = run(&g, &config, &g.thigh()?, g.toe_off_state(), study, STEP)?;
        if (rms - rms_deg).abs() > worst.rms_change_deg.abs() {
            worst.rms_change_deg = rms - rms_deg;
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
