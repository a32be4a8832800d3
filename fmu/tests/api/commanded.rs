//! The commanded MR damper through the C API: damper_command and the field's
//! parameters mean what the model's `CommandedSwing` means, bit for bit; a
//! held command is the plain damper at the raised c_o and f_c; an
//! out-of-range command is refused and changes nothing; the field level is
//! in the FMU state; Model Exchange refuses a field that acts.

use crate::common;

use common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_model::{
    CommandedSwing, GaitTable, MrDamper, MrField, Scaled, SwingConfig, ThighMotion,
};

const H: f64 = 1e-3;
const STEPS: usize = 344;
const FIELD: MrField = MrField {
    c_o_gain: 300.0,
    f_c_gain: 20.0,
    saturation: 2.0,
    time_constant: 0.01,
};

/// Off before 0.1 s, full until 0.2 s, then 0.2.
fn command(t: f64) -> f64 {
    if t < 0.1 - 1e-12 {
        0.0
    } else if t < 0.2 - 1e-12 {
        1.0
    } else {
        0.2
    }
}

/// SwingKnee on its built-in Winter thigh with `FIELD`'s parameters.
fn commanded_fmu() -> Fmu {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    for (name, v) in [
        ("field_c_o", FIELD.c_o_gain),
        ("field_f_c", FIELD.f_c_gain),
        ("field_saturation", FIELD.saturation),
        ("field_time_constant", FIELD.time_constant),
    ] {
        assert_eq!(fmu.set_real(name, v), OK, "{name}");
    }
    fmu
}

/// Steps `fmu` from step `from` to `to` with `command`; the knee angle and
/// the field level after each.
fn run(fmu: &Fmu, from: usize, to: usize) -> Vec<[f64; 2]> {
    (from..to)
        .map(|k| {
            let t = k as f64 * H;
            assert_eq!(fmu.set_real("damper_command", command(t)), OK);
            assert_eq!(fmu.step(t, H), OK, "step {k}");
            [fmu.get_real("knee_angle").1, fmu.get_real("field_level").1]
        })
        .collect()
}

#[test]
fn the_command_means_what_the_models_commanded_swing_means() {
    let fmu = commanded_fmu();
    fmu.init(None);
    let through_fmi = run(&fmu, 0, STEPS);
    let gait = GaitTable::winter();
    let thigh = Scaled::new(gait.thigh().unwrap(), 1.0, 1.0).unwrap();
    let mut swing =
        CommandedSwing::new(SwingConfig::default(), gait.toe_off_state(), FIELD, 0.0).unwrap();
    for (k, fmi) in through_fmi.iter().enumerate() {
        let t = k as f64 * H;
        let r = swing.step_from(t, H, &thigh, command(t)).unwrap();
        let knee = thigh.at(t + H).angle - r.state.shank_angle;
        assert_eq!(fmi[0].to_bits(), knee.to_bits(), "knee angle, step {k}");
        assert_eq!(
            fmi[1].to_bits(),
            swing.level().to_bits(),
            "field level, step {k}"
        );
    }
    // The field did something: the knee differs from the passive damper's.
    let passive = Fmu::new(true);
    assert_eq!(passive.set_int("thigh_source", 2), OK);
    passive.init(None);
    let plain: Vec<f64> = (0..STEPS)
        .map(|k| {
            assert_eq!(passive.step(k as f64 * H, H), OK);
            passive.get_real("knee_angle").1
        })
        .collect();
    let most = through_fmi
        .iter()
        .zip(&plain)
        .map(|(a, b)| (a[0] - b).abs())
        .fold(0.0, f64::max);
    println!(
        "the commanded field moves the knee by up to {:.3} deg",
        most.to_degrees()
    );
    assert!(most > 1e-3, "{most}");
}

#[test]
fn a_held_command_is_the_plain_damper_at_the_raised_parameters() {
    let u = 0.6;
    let held = commanded_fmu();
    assert_eq!(held.set_real("damper_command", u), OK);
    held.init(None);
    // s(u) = tanh(k u) / tanh(k), computed here.
    let s = (2.0 * u).tanh() / 2.0f64.tanh();
    let plain = Fmu::new(true);
    assert_eq!(plain.set_int("thigh_source", 2), OK);
    let base = MrDamper::TABLE_2;
    assert_eq!(plain.set_real("c_o", base.c_o + 300.0 * s), OK);
    assert_eq!(plain.set_real("f_c", base.f_c + 20.0 * s), OK);
    plain.init(None);
    for k in 0..STEPS {
        let t = k as f64 * H;
        assert_eq!(held.step(t, H), OK);
        assert_eq!(plain.step(t, H), OK);
        let (a, b) = (held.outputs().1, plain.outputs().1);
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "step {k}");
        assert_eq!(held.get_real("field_level").1, u);
    }
}

#[test]
fn an_out_of_range_command_is_refused_and_changes_nothing() {
    for bad in [1.5, -0.01, f64::NAN] {
        let fmu = commanded_fmu();
        fmu.init(None);
        assert_eq!(fmu.set_real("damper_command", 0.4), OK);
        let from = log_len();
        assert_eq!(fmu.set_real("damper_command", bad), ERROR, "{bad}");
        let log = log_since(from);
        assert!(
            log.iter().any(|(_, m)| m.contains("damper_command")),
            "{bad}: {log:?}"
        );
        assert_eq!(fmu.get_real("damper_command").1, 0.4, "{bad}");
    }
}

#[test]
fn the_field_level_is_in_the_fmu_state() {
    // Save at 0.105 s, while the field rises; run on; restore into a fresh
    // instance; the runs from there agree bit for bit.
    let fmu = commanded_fmu();
    fmu.init(None);
    run(&fmu, 0, 105);
    let bytes = fmu.serialize_state();
    let on = run(&fmu, 105, STEPS);
    let fresh = commanded_fmu();
    fresh.init(None);
    // SAFETY: live instance; `bytes` readable; the state freed by `fresh`.
    unsafe {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(fresh.0, bytes.as_ptr(), bytes.len(), &mut state),
            OK
        );
        assert_eq!(fmi2SetFMUstate(fresh.0, state), OK);
        assert_eq!(fmi2FreeFMUstate(fresh.0, &mut state), OK);
    }
    let level = fresh.get_real("field_level").1;
    assert!(level > 0.3 && level < 0.5, "{level}");
    assert_eq!(run(&fresh, 105, STEPS), on);
}

#[test]
fn model_exchange_refuses_a_field_that_acts() {
    let fmu = Fmu::exchange(true);
    assert_eq!(fmu.set_real("field_c_o", 300.0), OK);
    let from = log_len();
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.0, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.0), OK);
        assert_eq!(fmi2ExitInitializationMode(fmu.0), ERROR);
    }
    let log = log_since(from);
    assert!(
        log.iter()
            .any(|(_, m)| m.contains("Model Exchange does not have that lag")),
        "{log:?}"
    );
    // With the gains 0 (the default) Model Exchange runs, the command inert.
    let plain = Fmu::exchange(true);
    assert_eq!(plain.set_real("damper_command", 0.9), OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(plain.0, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(plain.0), OK);
        assert_eq!(fmi2ExitInitializationMode(plain.0), OK);
    }
}
