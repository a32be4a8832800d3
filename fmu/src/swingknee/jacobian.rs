//! fmi2GetDirectionalDerivative for SwingKnee: `J seed` for unknowns among
//! the outputs and the state derivatives, knowns among the thigh inputs and
//! the continuous states, at the current point (the stop's phase as the
//! loads take it: held in Model Exchange).
//!
//! The seed is first turned into one direction of the point's arguments
//! (the shank's angle and velocity, the five fields of the thigh and the
//! damper's two states). The
//! thigh at the point is the inputs themselves (their partials exactly 1),
//! independent of them (a built-in source), or the estimator's linear fit of
//! past angles, whose change under a unit change of each input is exact up
//! to rounding. Then:
//! - der(shank_angular_velocity) is the analytic gradient of the shank's
//!   acceleration ([`acceleration_gradient_in`]) along the direction;
//! - der(shank_angle), shank_angle, shank_angular_velocity, knee_angle and
//!   the damper's states are linear in the arguments, so exact;
//! - the damper's states' derivatives, like the loads, are central
//!   differences (the Spencer damper's rates, 0 for the other dampers);
//! - every other output (the loads) is a central difference of the limb
//!   loads along the direction (relative accuracy about 1e-8; the phase is
//!   held, so the difference never straddles the stop's jump).
//!
//! A call costs one evaluation of the gradient, two of the loads if a load
//! is asked for, and with estimated thigh derivatives one of the thigh per
//! known input with a nonzero seed.

use fmi_description::VariableSpec;
use swingknee_model::loads::{limb_loads_in, LimbLoads};
use swingknee_model::{acceleration_gradient_in, ThighInputs};

use super::settings::{DerivativeMode, ThighSource};
use super::{
    inputs, load_output, SwingKnee, DAMPER_DEFLECTION, DAMPER_HYSTERESIS, DER_SHANK_ANGLE,
    DER_SHANK_ANGULAR_VELOCITY, INPUTS, KNEE_ANGLE, SHANK_ANGLE, SHANK_ANGULAR_VELOCITY,
};
use crate::model::Direction;
use crate::sources::Sources;
use crate::values::Values;
use swingknee_model::DamperState;

/// The arguments of the loads at one point: shank angle, shank velocity,
/// the thigh's five fields in input order, the damper's deflection and
/// hysteretic variable.
type Point = [f64; 9];

/// The arguments' scales below which a difference step is not shrunk: 1
/// (rad, rad/s, rad/s^2, m/s^2), and 1 cm for the damper's states.
const SCALES: Point = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1e-2, 1e-2];

fn damper_of(p: &Point) -> DamperState {
    DamperState {
        deflection: p[7],
        hysteresis: p[8],
    }
}

fn thigh_of(p: &Point) -> ThighInputs {
    ThighInputs {
        angle: p[2],
        angular_velocity: p[3],
        angular_acceleration: p[4],
        hip_acceleration_x: p[5],
        hip_acceleration_y: p[6],
    }
}

/// `out = J seed` (see the module doc); `t` is the current time.
pub fn directional_derivative(
    model: &SwingKnee,
    sources: &Sources,
    values: &Values,
    t: f64,
    question: &Direction,
    out: &mut [f64],
) -> Result<(), String> {
    let v = inputs(values);
    let thigh = model.thigh_at(sources, &v, t);
    let shank = model.shank();
    let mut point: Point = [0.0; 9];
    point[0] = shank.shank_angle;
    point[1] = shank.shank_angular_velocity;
    point[2..7].copy_from_slice(&super::end_fields(&thigh));
    point[7] = shank.damper.deflection;
    point[8] = shank.damper.hysteresis;
    let direction = direction(
        model,
        sources,
        &v,
        t,
        &thigh,
        question.knowns,
        question.seed,
    )?;
    let config = &model.settings.config_at(model.field_level);
    let phase = model.phase(&thigh, &shank);
    let loads = |p: &Point| -> LimbLoads {
        limb_loads_in(
            config,
            phase,
            &model.settings.thigh,
            &thigh_of(p),
            p[0],
            p[1],
            damper_of(p),
        )
    };
    let mut difference: Option<(LimbLoads, LimbLoads, f64)> = None;
    for (slot, spec) in out.iter_mut().zip(question.unknowns) {
        let d = &direction;
        *slot = match spec.value_reference as usize {
            DER_SHANK_ANGLE | SHANK_ANGULAR_VELOCITY => d[1],
            SHANK_ANGLE => d[0],
            KNEE_ANGLE => d[2] - d[0],
            DAMPER_DEFLECTION => d[7],
            DAMPER_HYSTERESIS => d[8],
            DER_SHANK_ANGULAR_VELOCITY => {
                let g = acceleration_gradient_in(
                    config,
                    phase,
                    &thigh,
                    point[0],
                    point[1],
                    damper_of(&point),
                );
                let partials = [
                    g.shank_angle,
                    g.shank_angular_velocity,
                    g.thigh.angle,
                    g.thigh.angular_velocity,
                    g.thigh.angular_acceleration,
                    g.thigh.hip_acceleration_x,
                    g.thigh.hip_acceleration_y,
                    g.damper_state[0],
                    g.damper_state[1],
                ];
                partials.iter().zip(d).map(|(a, b)| a * b).sum()
            }
            vr => {
                let (up, down, width) = *difference.get_or_insert_with(|| {
                    // The largest step that moves no argument by more than
                    // 1e-6 of its own scale (they mix rad, rad/s, rad/s^2,
                    // m/s^2 and the damper's millimetres).
                    let eps = point
                        .iter()
                        .zip(d)
                        .zip(SCALES)
                        .filter(|((_, dx), _)| **dx != 0.0)
                        .map(|((x, dx), scale)| 1e-6 * x.abs().max(scale) / dx.abs())
                        .fold(f64::INFINITY, f64::min);
                    let eps = if eps.is_finite() { eps } else { 0.0 };
                    let shifted = |sign: f64| {
                        let mut p = point;
                        p.iter_mut()
                            .zip(d)
                            .for_each(|(x, dx)| *x += sign * eps * dx);
                        loads(&p)
                    };
                    (shifted(1.0), shifted(-1.0), 2.0 * eps)
                });
                if width == 0.0 {
                    0.0
                } else {
                    let not_an_output = || format!("value reference {vr} is not an output");
                    let a = load_output(&up, vr).ok_or_else(not_an_output)?;
                    let b = load_output(&down, vr).ok_or_else(not_an_output)?;
                    (a - b) / width
                }
            }
        };
    }
    Ok(())
}

/// The direction of the point's arguments that `seed` on `knowns` makes.
fn direction(
    model: &SwingKnee,
    sources: &Sources,
    v: &[f64; 5],
    t: f64,
    thigh: &ThighInputs,
    knowns: &[&'static VariableSpec],
    seed: &[f64],
) -> Result<Point, String> {
    let mut d: Point = [0.0; 9];
    let base = super::end_fields(thigh);
    for (spec, &s) in knowns.iter().zip(seed) {
        if s == 0.0 {
            continue;
        }
        match spec.value_reference as usize {
            SHANK_ANGLE => d[0] += s,
            SHANK_ANGULAR_VELOCITY => d[1] += s,
            DAMPER_DEFLECTION => d[7] += s,
            DAMPER_HYSTERESIS => d[8] += s,
            vr => {
                let k = INPUTS
                    .iter()
                    .position(|&i| i == vr)
                    .ok_or_else(|| format!("{} is not a known", spec.name))?;
                match (model.settings.source, model.settings.derivatives) {
                    // The built-in motion ignores the inputs.
                    (ThighSource::Builtin(_), _) => {}
                    // The thigh is the inputs themselves: exactly 1.
                    (ThighSource::Inputs, DerivativeMode::Inputs) => d[2 + k] += s,
                    // The estimator's fit is linear in the angles: its change
                    // under a unit change, exact to rounding.
                    (ThighSource::Inputs, DerivativeMode::Estimated) => {
                        let mut shifted = *v;
                        shifted[k] += 1.0;
                        let moved = super::end_fields(&model.thigh_at(sources, &shifted, t));
                        for (j, (a, b)) in moved.iter().zip(&base).enumerate() {
                            d[2 + j] += s * (a - b);
                        }
                    }
                }
            }
        }
    }
    Ok(d)
}
