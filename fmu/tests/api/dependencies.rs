//! Output dependencies, measured: after each step of a whole swing, each
//! input is perturbed alone and the outputs that change are compared with
//! what ModelStructure declares (the variable table that writes
//! modelDescription.xml). An output may change only if it declares the
//! input; with the thigh given by the inputs and their derivatives (the mode
//! where every declared input is used) each declared dependency must show
//! at least once over the swing. Also: setting an input to the value it
//! reads back changes no output by a bit, and knee_angle = thigh_angle -
//! shank_angle whenever it is read, also between a step and the next inputs
//! (with thigh_source = inputs; a built-in source ignores thigh_angle).

use crate::common;

use common::*;
use fmi_description::Causality;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingknee::variables::MODEL;
use swingknee_model::{GaitTable, ThighMotion};

const H: f64 = 1e-3;
/// Steps of a swing: Winter's toe-off to past heel contact (0.3861 s), so
/// that the extension stop is hit.
const STEPS: usize = 370;

fn names(causality: Causality) -> Vec<&'static str> {
    MODEL
        .variables
        .iter()
        .filter(|v| v.causality == causality)
        .map(|v| v.name)
        .collect()
}

fn read(fmu: &Fmu, names: &[&str]) -> Vec<f64> {
    names
        .iter()
        .map(|n| {
            let (s, v) = fmu.get_real(n);
            assert_eq!(s, OK, "fmi2GetReal {n}");
            v
        })
        .collect()
}

fn declared(output: &str, input: &str) -> bool {
    MODEL
        .output_dependencies
        .iter()
        .find(|(o, _)| *o == output)
        .unwrap_or_else(|| panic!("{output} has no ModelStructure entry"))
        .1
        .contains(&input)
}

/// Runs a swing with `thigh_source` and `thigh_derivatives`, the inputs set
/// from Winter's splined thigh at every point; returns, per (output, input),
/// whether a perturbation of the input ever changed the output.
fn observed_dependencies(source: i32, derivatives: i32) -> Vec<Vec<bool>> {
    let (inputs, outputs) = (names(Causality::Input), names(Causality::Output));
    let thigh = GaitTable::winter().thigh().unwrap();
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", source), OK);
    assert_eq!(fmu.set_int("thigh_derivatives", derivatives), OK);
    // The commanded MR damper's field acts, so that damper_command, which
    // changes the field only over the next steps, is seen to change no
    // output at the instant (ModelStructure declares none).
    assert_eq!(fmu.set_real("field_c_o", 300.0), OK);
    assert_eq!(fmu.set_real("field_f_c", 20.0), OK);
    fmu.init(None);
    let mut seen = vec![vec![false; inputs.len()]; outputs.len()];
    for k in 0..STEPS {
        let t = k as f64 * H;
        if k > 0 {
            assert_eq!(fmu.step(t - H, H), OK, "step to {t}");
            // Between the step and the next inputs: consistent, and setting
            // an input to what it reads back changes nothing.
            if source == 1 {
                knee_angle_is_consistent(&fmu, t);
            }
            let before = read(&fmu, &outputs);
            for input in &inputs {
                let v = fmu.get_real(input).1;
                assert_eq!(fmu.set_real(input, v), OK);
                let after = read(&fmu, &outputs);
                assert_eq!(
                    bits(&after),
                    bits(&before),
                    "t = {t}: setting {input} to its own value {v} changed the outputs"
                );
            }
        }
        let u = thigh.at(t);
        let values = [
            u.angle,
            u.angular_velocity,
            u.angular_acceleration,
            u.hip_acceleration_x,
            u.hip_acceleration_y,
            0.5 + 0.4 * (10.0 * t).sin(),
        ];
        for (name, v) in inputs.iter().zip(values) {
            assert_eq!(fmu.set_real(name, v), OK);
        }
        if source == 1 {
            knee_angle_is_consistent(&fmu, t);
        }
        let base = read(&fmu, &outputs);
        for (j, input) in inputs.iter().enumerate() {
            assert_eq!(fmu.set_real(input, values[j] + 0.01), OK);
            let moved = read(&fmu, &outputs);
            for (i, output) in outputs.iter().enumerate() {
                if moved[i].to_bits() != base[i].to_bits() {
                    assert!(
                        declared(output, input),
                        "t = {t}: {output} changed ({} -> {}) with {input}, which ModelStructure does not declare",
                        base[i],
                        moved[i]
                    );
                    seen[i][j] = true;
                }
            }
            assert_eq!(fmu.set_real(input, values[j]), OK);
            assert_eq!(
                bits(&read(&fmu, &outputs)),
                bits(&base),
                "t = {t}: {input} put back"
            );
        }
    }
    seen
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn knee_angle_is_consistent(fmu: &Fmu, t: f64) {
    let [knee, thigh, shank] = [
        fmu.get_real("knee_angle").1,
        fmu.get_real("thigh_angle").1,
        fmu.get_real("shank_angle").1,
    ];
    assert_eq!(
        knee,
        thigh - shank,
        "t = {t}: knee_angle {knee} but thigh_angle - shank_angle = {}",
        thigh - shank
    );
}

#[test]
fn inputs_and_derivatives_given_every_declared_dependency_shows_and_no_other() {
    let seen = observed_dependencies(1, 1);
    let (inputs, outputs) = (names(Causality::Input), names(Causality::Output));
    for (i, output) in outputs.iter().enumerate() {
        for (j, input) in inputs.iter().enumerate() {
            assert_eq!(
                seen[i][j],
                declared(output, input),
                "{output} on {input}: observed {} but declared {}",
                seen[i][j],
                declared(output, input)
            );
        }
    }
}

#[test]
fn estimated_derivatives_depend_on_no_undeclared_input() {
    // The velocity and acceleration inputs are ignored here: a subset of
    // the declared dependencies (checked inside).
    let seen = observed_dependencies(1, 2);
    let velocity = names(Causality::Input)
        .iter()
        .position(|n| *n == "thigh_angular_velocity")
        .unwrap();
    assert!(seen.iter().all(|row| !row[velocity]));
}

#[test]
fn built_in_sources_depend_on_no_input() {
    for source in [2, 3] {
        let seen = observed_dependencies(source, 1);
        assert!(seen.iter().flatten().all(|s| !s), "thigh_source = {source}");
    }
}

/// The case the issue found: after a step with thigh_source = inputs the
/// outputs are those of the extrapolated thigh (thigh_angle reads it back),
/// and setting thigh_angular_velocity to its own value does not move
/// knee_angle by omega * h.
#[test]
fn setting_an_input_to_its_value_after_a_step_moves_no_output() {
    let fmu = Fmu::new(true);
    fmu.init(None);
    assert_eq!(fmu.set_real("thigh_angle", 0.3), OK);
    assert_eq!(fmu.set_real("thigh_angular_velocity", 1.0), OK);
    assert_eq!(fmu.step(0.0, H), OK);
    // The input holds its extrapolation: 0.3 + 1.0 h (no acceleration).
    assert_eq!(fmu.get_real("thigh_angle").1, 0.3 + 1.0 * H);
    let knee = fmu.get_real("knee_angle").1;
    assert_eq!(fmu.set_real("thigh_angular_velocity", 1.0), OK);
    assert_eq!(fmu.get_real("knee_angle").1, knee);
    // An FMU state saved there restores the same outputs.
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance, valid out-pointer.
    unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.0, &mut state), OK);
        assert_eq!(fmu.set_real("thigh_angle", 0.0), OK);
        assert_ne!(fmu.get_real("knee_angle").1, knee);
        assert_eq!(fmi2SetFMUstate(fmu.0, state), OK);
        assert_eq!(fmu.get_real("knee_angle").1, knee);
        assert_eq!(fmi2FreeFMUstate(fmu.0, &mut state), OK);
    }
}
