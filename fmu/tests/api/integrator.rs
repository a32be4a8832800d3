//! SwingKnee's internal integrator through the C API: the tolerance from the
//! parameter or from fmi2SetupExperiment, the communication step changing
//! the answer only within the tolerance, the model's numbers in-process, an
//! FMU state saved inside an integrator step, and fixed RK4 on request.

use crate::common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_model::{
    knee_loads, DamperState, GaitTable, Integrator, SwingConfig, ThighMotion, DEFAULT_TOLERANCE,
};

/// Winter's swing through the FMU (built-in Winter thigh) at communication
/// step `h` to 0.344 s: the knee angle at every step's end.
fn swing(h: f64, setup: impl Fn(&Fmu)) -> Vec<(f64, f64)> {
    let f = Fmu::new(true);
    assert_eq!(f.set_int("thigh_source", 2), OK);
    setup(&f);
    f.init(None);
    let n = (0.344 / h).round() as usize;
    (0..n)
        .map(|k| {
            let t = k as f64 * h;
            assert_eq!(f.step(t, h), OK, "step at {t}");
            (t + h, f.get_real("knee_angle").1)
        })
        .collect()
}

fn setup_experiment(f: &Fmu, tolerance: Option<f64>, start: f64) -> fmi2Status {
    // SAFETY: live instance.
    unsafe {
        fmi2SetupExperiment(
            f.0,
            tolerance.is_some() as i32,
            tolerance.unwrap_or(0.0),
            start,
            0,
            0.0,
        )
    }
}

fn enter_initialization(f: &Fmu) {
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.0) }, OK);
}

#[test]
fn the_tolerance_is_the_parameter_or_the_experiment_s() {
    // The start value (read in initialization mode, where gets are allowed).
    let f = Fmu::new(true);
    assert_eq!(setup_experiment(&f, None, 0.0), OK);
    enter_initialization(&f);
    assert_eq!(f.get_real("tolerance"), (OK, DEFAULT_TOLERANCE));
    // The experiment's, when defined.
    let f = Fmu::new(true);
    assert_eq!(setup_experiment(&f, Some(1e-9), 0.0), OK);
    enter_initialization(&f);
    assert_eq!(f.get_real("tolerance"), (OK, 1e-9));
    // A later fmi2SetReal wins (fmpy sets start values after the setup).
    let f = Fmu::new(true);
    assert_eq!(setup_experiment(&f, Some(1e-9), 0.0), OK);
    assert_eq!(f.set_real("tolerance", 1e-6), OK);
    enter_initialization(&f);
    assert_eq!(f.get_real("tolerance"), (OK, 1e-6));
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.0) }, OK);
    assert_eq!(f.step(0.0, 1e-3), OK);
    // Fixed after initialization.
    assert_eq!(f.set_real("tolerance", 1e-8), ERROR);
    // Out of range: refused by name (fmi2Error: the instance then takes
    // only fmi2Reset, fmi2FreeInstance and the like).
    for bad in [0.0, 1e-13, 0.5, f64::NAN] {
        let f = Fmu::new(true);
        let from = log_len();
        assert_eq!(setup_experiment(&f, Some(bad), 0.25), ERROR, "{bad}");
        assert!(
            log_since(from).iter().any(|(_, m)| m.contains("tolerance")
                && (m.contains("1e-12 to 1e-2") || m.contains("not finite"))),
            "{bad}: {:?}",
            log_since(from)
        );
    }
    // GaitSource has no tolerance: the experiment's is ignored.
    let g = Fmu::of(swingknee_fmu::gaitsource::guid(), true);
    assert_eq!(setup_experiment(&g, Some(1e-4), 0.0), OK);
}

/// The steps run ahead of the communication points, which come from their
/// dense output: at 0.1, 1 and 4 ms steps the knee angles at common points
/// agree within a few times the tolerance, and equal the model's in-process
/// run (the same code) to rounding.
#[test]
fn the_communication_step_changes_the_answer_only_within_the_tolerance() {
    let ms = swing(1e-3, |_| {});
    let fine = swing(1e-4, |_| {});
    let coarse = swing(4e-3, |_| {});
    let mut worst = 0.0f64;
    for (k, &(t, knee)) in ms.iter().enumerate() {
        let (tf, kf) = fine[10 * k + 9];
        assert!((tf - t).abs() < 1e-12);
        worst = worst.max((kf - knee).abs());
    }
    for (k, &(t, knee)) in coarse.iter().enumerate() {
        let (tm, km) = ms[4 * k + 3];
        assert!((tm - t).abs() < 1e-12);
        worst = worst.max((km - knee).abs());
    }
    println!("knee angle at 0.1 ms and 4 ms vs 1 ms steps: {worst:e} rad");
    assert!(worst < 1e-6, "{worst}");
    let model = winter_model(&SwingConfig::default(), 0.344, 1e-3);
    let d = ms
        .iter()
        .zip(&model.samples[1..])
        .map(|(f, m)| (f.1 - m.loads.knee_angle).abs())
        .fold(0.0, f64::max);
    println!("FMU vs the model in-process: {d:e} rad");
    assert!(d < 1e-12, "{d}");
}

/// A tighter tolerance moves the swing toward the 1e-12 answer; fixed RK4
/// (integrator = 2) is the model's fixed RK4 (to the rounding of the
/// master's clock).
#[test]
fn the_tolerance_and_the_integrator_are_wired() {
    let at = |tolerance: f64| {
        swing(1e-3, move |f| {
            assert_eq!(f.set_real("tolerance", tolerance), OK)
        })
    };
    let reference = at(1e-12);
    let error = |run: &[(f64, f64)]| {
        run.iter()
            .zip(&reference)
            .map(|(a, b)| (a.1 - b.1).abs())
            .fold(0.0, f64::max)
    };
    let (loose, default) = (error(&at(1e-4)), error(&at(DEFAULT_TOLERANCE)));
    println!("knee angle error at tolerance 1e-4: {loose:e} rad; at the default: {default:e} rad");
    assert!(default < 0.1 * loose, "{default} vs {loose}");
    assert!(default.to_degrees() < 0.01);
    let rk4 = swing(1e-3, |f| assert_eq!(f.set_int("integrator", 2), OK));
    let config = SwingConfig {
        integrator: Integrator::FixedRk4,
        ..SwingConfig::default()
    };
    let model = winter_model(&config, 0.344, 1e-3);
    for (f, m) in rk4.iter().zip(&model.samples[1..]) {
        assert!((f.1 - m.loads.knee_angle).abs() < 1e-14, "{f:?}");
    }
    assert!(error(&rk4) > 0.0);
}

/// Fixed RK4 in twelve substeps of h/12, which add up to h only to
/// rounding (at h = 6.75 ms on some of the first 41 steps, counted below):
/// the outputs at a communication point are still those of the thigh at
/// the master's time t + h, bit for bit, not at the swing's own clock (the
/// model's loads of the FMU's shank state under Winter's thigh at t + h).
#[test]
fn fixed_rk4_outputs_take_the_thigh_at_the_master_s_time() {
    let h = 6.75e-3;
    let config = SwingConfig {
        integrator: Integrator::FixedRk4,
        max_substep: 0.6e-3,
        ..SwingConfig::default()
    };
    let f = Fmu::new(true);
    assert_eq!(f.set_int("thigh_source", 2), OK);
    assert_eq!(f.set_int("integrator", 2), OK);
    assert_eq!(f.set_real("max_substep", config.max_substep), OK);
    f.init(None);
    let thigh = GaitTable::winter().thigh().unwrap();
    let loads_at = |t: f64, shank: [f64; 2]| {
        let l = knee_loads(
            &config,
            &thigh.at(t),
            shank[0],
            shank[1],
            DamperState::default(),
        );
        [
            l.knee_angle,
            l.damper_velocity,
            l.damper_force,
            l.knee_torque,
            l.stop_force,
        ]
    };
    // Steps whose swing clock (t + 12 (h/12), the substeps' sum) would give
    // other outputs: the test sees the difference on these.
    let mut telling = 0;
    for k in 0..41 {
        let t = k as f64 * h;
        assert_eq!(f.step(t, h), OK);
        let shank = [
            f.get_real("shank_angle").1,
            f.get_real("shank_angular_velocity").1,
        ];
        let got = [
            "knee_angle",
            "damper_velocity",
            "damper_force",
            "knee_torque",
            "stop_force",
        ]
        .map(|name| f.get_real(name).1);
        assert_eq!(got, loads_at(t + h, shank), "t = {}", t + h);
        telling += (loads_at(t + 12.0 * (h / 12.0), shank) != got) as usize;
    }
    assert!(telling >= 4, "{telling} of 41 steps tell the clocks apart");
}

/// An FMU state saved between two communication points that lie inside one
/// integrator step continues bit for bit after it is restored, serialized
/// or not.
#[test]
fn a_state_saved_inside_an_integrator_step_continues_bit_for_bit() {
    let f = Fmu::new(true);
    assert_eq!(f.set_int("thigh_source", 2), OK);
    f.init(None);
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(f.step(t, 1e-3), OK);
        t += 1e-3;
    }
    let bytes = f.serialize_state();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance, valid out-pointer.
    assert_eq!(unsafe { fmi2GetFMUstate(f.0, &mut state) }, OK);
    let run = |f: &Fmu, mut t: f64| {
        (0..200)
            .map(|_| {
                assert_eq!(f.step(t, 1e-3), OK);
                t += 1e-3;
                f.outputs().1
            })
            .collect::<Vec<_>>()
    };
    let first = run(&f, t);
    // SAFETY: the state from this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(f.0, state) }, OK);
    assert_eq!(run(&f, t), first);
    let g = Fmu::new(true);
    let mut restored: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: the bytes of a serialized state of this model.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(g.0, bytes.as_ptr(), bytes.len(), &mut restored),
            OK
        );
        assert_eq!(fmi2SetFMUstate(g.0, restored), OK);
        assert_eq!(fmi2FreeFMUstate(g.0, &mut restored), OK);
        assert_eq!(fmi2FreeFMUstate(f.0, &mut state), OK);
    }
    assert_eq!(run(&g, t), first);
}
