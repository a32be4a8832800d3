//! Every parameter wired: each Real, Integer and Boolean parameter of
//! SwingKnee set to a value other than its start through FMI, read back, and
//! the twelve outputs of a swing compared with the pure-Rust model run on the
//! configuration that value means (bit for bit: the same arithmetic). Each
//! case must also differ from the default run, so that a parameter the FMU
//! ignored would fail. A tunable changed mid-swing is compared with a model
//! run reconfigured at that time.

use crate::common;

use common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingknee::variables::vr;
use swingknee_model::loads::{limb_loads, ThighParams};
use swingknee_model::{
    winter_harmonic, Damper, ForceConvention, GaitTable, HydraulicDamper, Integrator, Scaled,
    ShankState, Swing, SwingConfig, ThighMotion,
};

const H: f64 = 1e-3;
/// Past Winter's full extension and heel contact, so that the stop acts.
const STEPS: usize = 390;

/// What the model needs for one swing: the FMU's parameters, as model types.
#[derive(Debug, Clone, Copy)]
struct Setup {
    config: SwingConfig,
    thigh: ThighParams,
    /// 2: Winter's samples, 3: Eq. (7).
    source: i32,
    amplitude: f64,
    frequency: f64,
    initial: ShankState,
}

impl Setup {
    fn default(damper: i32) -> Self {
        let mut config = SwingConfig::default();
        if damper == 2 {
            config.damper = Damper::Hydraulic(HydraulicDamper::TABLE_2);
        }
        Setup {
            config,
            thigh: ThighParams::PAPER,
            source: 2,
            amplitude: 1.0,
            frequency: 1.0,
            initial: GaitTable::winter().toe_off_state(),
        }
    }
}

/// The twelve outputs in the order of [`Fmu::outputs`].
type Outputs = [f64; 12];

/// The model's outputs after each step, the configuration replaced by
/// `change.1` after step `change.0`.
fn model_run(setup: &Setup, change: Option<(usize, SwingConfig)>) -> Vec<Outputs> {
    let gait = GaitTable::winter();
    let motion: Box<dyn ThighMotion> = match setup.source {
        2 => {
            Box::new(Scaled::new(gait.thigh().unwrap(), setup.amplitude, setup.frequency).unwrap())
        }
        _ => Box::new(
            Scaled::new(
                winter_harmonic(&gait).unwrap(),
                setup.amplitude,
                setup.frequency,
            )
            .unwrap(),
        ),
    };
    let mut swing = Swing::new(setup.config, setup.initial).unwrap();
    let mut config = setup.config;
    let mut out = Vec::new();
    for k in 0..STEPS {
        if let Some((at, new)) = change {
            if k == at {
                swing.reconfigure(new).unwrap();
                config = new;
            }
        }
        // The FMU aligns the state's time to the master's communication point.
        let t = k as f64 * H;
        swing.step_from(t, H, &motion.as_ref()).unwrap();
        let s = swing.state();
        let l = limb_loads(
            &config,
            &setup.thigh,
            &motion.at(t + H),
            s.shank_angle,
            s.shank_angular_velocity,
            s.damper,
        );
        let k = l.knee;
        out.push([
            k.knee_angle,
            s.shank_angle,
            s.shank_angular_velocity,
            k.damper_length,
            k.damper_velocity,
            k.damper_force,
            k.knee_torque,
            k.stop_force,
            l.knee_force_x,
            l.knee_force_y,
            l.knee_moment_on_thigh,
            l.hip_torque,
        ]);
    }
    out
}

/// The FMU's outputs after each step; `set` runs in Instantiated and again
/// after initialization (`true`: to read the values back, fmi2Get* being
/// refused in Instantiated), `change` (reals set with fmi2SetReal) after
/// step `change.0`.
fn fmu_run(
    damper: i32,
    set: impl Fn(&Fmu, bool),
    change: Option<(usize, &[(&str, f64)])>,
) -> Vec<Outputs> {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    assert_eq!(fmu.set_int("damper", damper), OK);
    set(&fmu, false);
    fmu.init(None);
    set(&fmu, true);
    assert_eq!(get_int(&fmu, "damper"), damper);
    let mut out = Vec::new();
    for k in 0..STEPS {
        if let Some((at, values)) = change {
            if k == at {
                for &(name, v) in values {
                    assert_eq!(fmu.set_real(name, v), OK, "{name} mid-swing");
                    assert_eq!(fmu.get_real(name), (OK, v));
                }
            }
        }
        assert_eq!(fmu.step(k as f64 * H, H), OK, "step {k}");
        let (s, v) = fmu.outputs();
        assert_eq!(s, OK);
        out.push(v);
    }
    out
}

fn same(fmu: &[Outputs], model: &[Outputs], label: &str) {
    for (k, (a, b)) in fmu.iter().zip(model).enumerate() {
        assert_eq!(a, b, "{label}: step {k}: FMU {a:?} vs model {b:?}");
    }
}

fn differs(a: &[Outputs], b: &[Outputs]) -> bool {
    a.iter().zip(b).any(|(x, y)| x != y)
}

fn get_int(fmu: &Fmu, name: &str) -> i32 {
    let mut v = 0;
    // SAFETY: live instance, one reference, one value.
    assert_eq!(unsafe { fmi2GetInteger(fmu.0, &vr(name), 1, &mut v) }, OK);
    v
}

/// Sets Boolean `name` (`Some`: returns the value set) or reads it back.
fn boolean(fmu: &Fmu, name: &str, set: Option<bool>) -> bool {
    // SAFETY: live instance, one reference, one value.
    unsafe {
        if let Some(v) = set {
            assert_eq!(fmi2SetBoolean(fmu.0, &vr(name), 1, &(v as i32)), OK);
            return v;
        }
        let mut v = -1;
        assert_eq!(fmi2GetBoolean(fmu.0, &vr(name), 1, &mut v), OK);
        v != 0
    }
}

type Apply = fn(&mut Setup, f64);

/// Every Real parameter: (name, value, damper, what it means to the model).
const REALS: &[(&str, f64, i32, Apply)] = &[
    ("c_o", 250.0, 1, |s, v| mr(s).c_o = v),
    ("f_c", 30.0, 1, |s, v| mr(s).f_c = v),
    ("f_o", -40.0, 1, |s, v| mr(s).f_o = v),
    ("K", 1200.0, 2, |s, v| hydraulic(s).k = v),
    ("l_o", 0.03, 2, |s, v| hydraulic(s).l_o = v),
    ("C", 150.0, 2, |s, v| hydraulic(s).c = v),
    ("l1", 0.46, 1, |s, v| s.config.leg.l1 = v),
    ("m2", 4.0, 1, |s, v| s.config.leg.m2 = v),
    ("a2", 0.28, 1, |s, v| s.config.leg.a2 = v),
    ("I2", 0.07, 1, |s, v| s.config.leg.i2 = v),
    ("s", 0.03, 1, |s, v| s.config.leg.s = v),
    ("b", 0.2, 1, |s, v| s.config.leg.b = v),
    ("g", 9.0, 1, |s, v| s.config.leg.g = v),
    ("stop_stiffness", 3e5, 1, |s, v| s.config.stop.stiffness = v),
    ("stop_damping", 400.0, 1, |s, v| s.config.stop.damping = v),
    ("stop_lever_arm", 0.06, 1, |s, v| {
        s.config.stop.lever_arm = v
    }),
    ("friction_velocity", 5e-3, 1, |s, v| {
        s.config.friction_velocity = v
    }),
    ("tolerance", 1e-5, 1, |s, v| {
        s.config.integrator = Integrator::Adaptive { tolerance: v }
    }),
    ("shank_angle_start", -0.8, 1, |s, v| {
        s.initial.shank_angle = v
    }),
    ("shank_angular_velocity_start", -2.0, 1, |s, v| {
        s.initial.shank_angular_velocity = v
    }),
    ("amplitude_scale", 1.1, 1, |s, v| s.amplitude = v),
    ("frequency_scale", 1.1, 1, |s, v| s.frequency = v),
    ("m1", 7.0, 1, |s, v| s.thigh.m1 = v),
    ("a1", 0.16, 1, |s, v| s.thigh.a1 = v),
    ("I1", 0.08, 1, |s, v| s.thigh.i1 = v),
];

fn mr(s: &mut Setup) -> &mut swingknee_model::MrDamper {
    match &mut s.config.damper {
        Damper::Mr(m) => m,
        other => panic!("not MR: {other:?}"),
    }
}

fn hydraulic(s: &mut Setup) -> &mut HydraulicDamper {
    match &mut s.config.damper {
        Damper::Hydraulic(h) => h,
        other => panic!("not hydraulic: {other:?}"),
    }
}

#[test]
fn every_real_parameter_is_read_back_and_means_what_the_model_means() {
    let defaults = [fmu_run(1, |_, _| {}, None), fmu_run(2, |_, _| {}, None)];
    for (damper, default) in [1, 2].iter().zip(&defaults) {
        same(
            default,
            &model_run(&Setup::default(*damper), None),
            "defaults",
        );
    }
    let starts = swingknee_fmu::swingknee::variables::real_starts();
    for &(name, value, damper, apply) in REALS {
        assert_ne!(
            starts[vr(name) as usize],
            value,
            "{name}: pick a non-default value"
        );
        let fmu = fmu_run(
            damper,
            |f, initialized| {
                if initialized {
                    assert_eq!(f.get_real(name), (OK, value), "{name} read back");
                } else {
                    assert_eq!(f.set_real(name, value), OK, "{name}");
                }
            },
            None,
        );
        let mut setup = Setup::default(damper);
        apply(&mut setup, value);
        same(&fmu, &model_run(&setup, None), name);
        assert!(
            differs(&fmu, &defaults[damper as usize - 1]),
            "{name} = {value} changes no output of a swing"
        );
    }
}

#[test]
fn every_integer_and_boolean_parameter_is_read_back_and_wired() {
    let default = fmu_run(1, |_, _| {}, None);
    // force_convention = 2 (paper-literal), thigh_source = 3 (Eq. 7),
    // stop_enabled = false, damper = 2 (above: the hydraulic cases).
    type Case = (&'static str, fn(&Fmu, bool), fn(&mut Setup));
    let cases: [Case; 4] = [
        (
            "integrator = 2 (max_substep = 0.25 ms)",
            |f, initialized| match initialized {
                false => {
                    assert_eq!(f.set_int("integrator", 2), OK);
                    assert_eq!(f.set_real("max_substep", 2.5e-4), OK);
                }
                true => assert_eq!(get_int(f, "integrator"), 2),
            },
            |s| {
                s.config.integrator = Integrator::FixedRk4;
                s.config.max_substep = 2.5e-4;
            },
        ),
        (
            "force_convention = 2",
            |f, initialized| match initialized {
                false => assert_eq!(f.set_int("force_convention", 2), OK),
                true => assert_eq!(get_int(f, "force_convention"), 2),
            },
            |s| s.config.convention = ForceConvention::PaperLiteral,
        ),
        (
            "thigh_source = 3",
            |f, initialized| match initialized {
                false => assert_eq!(f.set_int("thigh_source", 3), OK),
                true => assert_eq!(get_int(f, "thigh_source"), 3),
            },
            |s| s.source = 3,
        ),
        (
            "stop_enabled = false",
            |f, initialized| match initialized {
                false => assert!(!boolean(f, "stop_enabled", Some(false))),
                true => assert!(!boolean(f, "stop_enabled", None)),
            },
            |s| s.config.stop.enabled = false,
        ),
    ];
    for (label, set, apply) in cases {
        let fmu = fmu_run(1, set, None);
        let mut setup = Setup::default(1);
        apply(&mut setup);
        same(&fmu, &model_run(&setup, None), label);
        assert!(differs(&fmu, &default), "{label} changes nothing");
    }
    // The start value, read back.
    let f = Fmu::new(true);
    f.init(None);
    assert!(boolean(&f, "stop_enabled", None));
}

/// thigh_derivatives = 2 estimates the velocity from thigh_angle alone: fed
/// Winter's angle with a wrong (zero) velocity input, it follows the
/// built-in Winter run closely, while thigh_derivatives = 1 believes the zero.
#[test]
fn thigh_derivatives_selects_the_estimator() {
    let winter = fmu_run(1, |_, _| {}, None);
    let thigh = GaitTable::winter().thigh().unwrap();
    let knee_error = |mode: i32| {
        let fmu = Fmu::new(true);
        assert_eq!(fmu.set_int("thigh_derivatives", mode), OK);
        fmu.init(None);
        assert_eq!(get_int(&fmu, "thigh_derivatives"), mode);
        let mut worst = 0.0f64;
        for (k, reference) in winter.iter().enumerate().take(300) {
            let u = thigh.at(k as f64 * H);
            for (name, v) in [
                ("thigh_angle", u.angle),
                ("thigh_angular_velocity", 0.0),
                ("thigh_angular_acceleration", 0.0),
                ("hip_acceleration_x", u.hip_acceleration_x),
                ("hip_acceleration_y", u.hip_acceleration_y),
            ] {
                assert_eq!(fmu.set_real(name, v), OK);
            }
            assert_eq!(fmu.step(k as f64 * H, H), OK);
            worst = worst.max((fmu.get_real("shank_angle").1 - reference[1]).abs());
        }
        worst
    };
    let (estimated, given) = (knee_error(2), knee_error(1));
    println!("max |shank angle - Winter run|: estimated {estimated:e} rad, zero velocity input {given:e} rad");
    assert!(estimated < 0.01 && given > 0.1, "{estimated} {given}");
}

#[test]
fn a_tunable_change_mid_swing_is_the_model_reconfigured_then() {
    for (damper, values) in [
        (1, &[("c_o", 300.0), ("f_c", 10.0), ("f_o", -20.0)][..]),
        (2, &[("K", 1500.0), ("l_o", 0.04), ("C", 120.0)][..]),
    ] {
        let fmu = fmu_run(damper, |_, _| {}, Some((150, values)));
        let setup = Setup::default(damper);
        let mut changed = setup;
        for &(name, v) in values {
            let apply = REALS.iter().find(|r| r.0 == name).unwrap().3;
            apply(&mut changed, v);
        }
        let model = model_run(&setup, Some((150, changed.config)));
        same(&fmu, &model, "mid-swing change");
        let unchanged = model_run(&setup, None);
        same(&fmu[..150], &unchanged[..150], "before the change");
        assert!(
            differs(&fmu[150..], &unchanged[150..]),
            "the change changed nothing"
        );
    }
}

/// With thigh_derivatives = 2 the master may still give thigh_angle's
/// derivatives (fmi2SetRealInputDerivatives, orders 1 and 2): they replace
/// the estimate for that step, so the run equals one with thigh_derivatives
/// = 1 fed the same velocity and acceleration as inputs (and no jerk).
#[test]
fn given_angle_derivatives_replace_the_estimate() {
    let thigh = GaitTable::winter().thigh().unwrap();
    let run = |mode: i32| {
        let fmu = Fmu::new(true);
        assert_eq!(fmu.set_int("thigh_derivatives", mode), OK);
        fmu.init(None);
        let mut out = Vec::new();
        for k in 0..200 {
            let u = thigh.at(k as f64 * H);
            assert_eq!(fmu.set_real("thigh_angle", u.angle), OK);
            if mode == 1 {
                assert_eq!(
                    fmu.set_real("thigh_angular_velocity", u.angular_velocity),
                    OK
                );
                assert_eq!(
                    fmu.set_real("thigh_angular_acceleration", u.angular_acceleration),
                    OK
                );
            } else {
                let r = vr("thigh_angle");
                for (order, v) in [(1, u.angular_velocity), (2, u.angular_acceleration)] {
                    // SAFETY: live instance, one reference, order and value.
                    let s = unsafe { fmi2SetRealInputDerivatives(fmu.0, &r, 1, &order, &v) };
                    assert_eq!(s, OK);
                }
            }
            assert_eq!(fmu.step(k as f64 * H, H), OK);
            out.push(fmu.get_real("shank_angle").1);
        }
        out
    };
    assert_eq!(run(2), run(1));
}

/// A damper parameter past its physical ceiling (a unit mistake: f_o in mN,
/// l_o in um) is refused when it is set, mid-swing too, and the swing goes
/// on with the values it had.
#[test]
fn damper_parameters_past_their_ceilings_are_refused_when_set() {
    for (name, value) in [
        ("f_o", 1.797e308),
        ("f_o", -97_043.0 * 1e3),
        ("l_o", 187.99e3),
        ("c_o", 1e9),
    ] {
        let fmu = Fmu::new(true);
        fmu.init(None);
        assert_eq!(fmu.step(0.0, 1e-3), OK);
        let before = fmu.get_real(name).1;
        log_clear();
        assert_eq!(fmu.set_real(name, value), ERROR, "{name} = {value}");
        let log = log_since(0);
        assert!(
            log[0].1.contains(&format!("{name} = {value}")) && log[0].1.contains("a unit mistake?"),
            "{log:?}"
        );
        assert_eq!(fmu.get_real(name).1, before);
    }
}
