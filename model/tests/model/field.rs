//! The commanded MR damper on Winter's swing: a held command is the plain
//! Bingham damper to the last bit; a field with no gains changes nothing
//! whatever the command; the step-mean hold of the field converges at second
//! order in the step to the continuous field (an RK4 of its own with the lag
//! as a third state); more field means less flexion.

use swingknee_model::{
    knee_loads, CommandedSwing, Damper, GaitTable, Integrator, MrDamper, MrField, Swing,
    SwingConfig, ThighMotion,
};

const FIELD: MrField = MrField {
    c_o_gain: 300.0,
    f_c_gain: 20.0,
    saturation: 2.0,
    time_constant: 0.01,
};

fn config(tolerance: f64) -> SwingConfig {
    SwingConfig {
        integrator: Integrator::Adaptive { tolerance },
        ..SwingConfig::default()
    }
}

/// Knee angles at every step of `h` to `t_end`, the command `command(t)`
/// held over each step from `t`, the field starting at `level`.
fn commanded(
    field: MrField,
    level: f64,
    h: f64,
    t_end: f64,
    tolerance: f64,
    command: impl Fn(f64) -> f64,
) -> Vec<(f64, f64)> {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let start = gait.toe_off_state();
    let mut s = CommandedSwing::new(config(tolerance), start, field, level).unwrap();
    let n = ((t_end - start.t) / h).round() as usize;
    (0..n)
        .map(|k| {
            let t = start.t + k as f64 * h;
            let r = s.step(h, &thigh, command(t)).unwrap();
            (
                r.thigh.angle - r.state.shank_angle,
                r.state.shank_angular_velocity,
            )
        })
        .collect()
}

#[test]
fn a_held_command_is_the_plain_damper_bit_for_bit() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let start = gait.toe_off_state();
    for u in [0.0, 0.35, 1.0] {
        let run = commanded(FIELD, u, 1e-3, 0.344, 1e-7, |_| u);
        let plain = SwingConfig {
            damper: Damper::Mr(FIELD.damper(MrDamper::TABLE_2, u)),
            ..config(1e-7)
        };
        let mut swing = Swing::new(plain, start).unwrap();
        for (k, &(knee, rate)) in run.iter().enumerate() {
            let r = swing.step(1e-3, &thigh).unwrap();
            let expected = (
                r.thigh.angle - r.state.shank_angle,
                r.state.shank_angular_velocity,
            );
            assert_eq!(
                (knee.to_bits(), rate.to_bits()),
                (expected.0.to_bits(), expected.1.to_bits()),
                "u = {u}, step {k}"
            );
        }
    }
    // No gains: the command, however it moves, changes nothing.
    let plain = commanded(MrField::OFF, 0.0, 1e-3, 0.344, 1e-7, |_| 0.0);
    let wild = commanded(MrField::OFF, 0.3, 1e-3, 0.344, 1e-7, |t| {
        (50.0 * t).sin().abs()
    });
    assert_eq!(plain, wild);
}

/// The continuous model, written here independently of the hold: classical
/// RK4 at `h` on (shank angle, shank velocity, field level) with
/// `tau z' = u(t) - z` as a third state and the damper at z(t) in every
/// stage. Knee angles at every `every`-th step.
fn continuous(h: f64, t_end: f64, every: usize, command: impl Fn(f64) -> f64) -> Vec<f64> {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let start = gait.toe_off_state();
    let base = config(1e-7);
    let rate = |t: f64, y: [f64; 3], u: f64| {
        let c = SwingConfig {
            damper: Damper::Mr(FIELD.damper(MrDamper::TABLE_2, y[2])),
            ..base
        };
        let a = knee_loads(
            &c,
            &thigh.at(t),
            y[0],
            y[1],
            swingknee_model::DamperState::RELAXED,
        )
        .shank_angular_acceleration;
        [y[1], a, (u - y[2]) / FIELD.time_constant]
    };
    let mut y = [start.shank_angle, start.shank_angular_velocity, 0.0];
    let n = ((t_end - start.t) / h).round() as usize;
    let mut out = Vec::new();
    for k in 0..n {
        let t = start.t + k as f64 * h;
        let u = command(t);
        let add = |y: [f64; 3], d: [f64; 3], f: f64| [0, 1, 2].map(|i| y[i] + f * d[i]);
        let k1 = rate(t, y, u);
        let k2 = rate(t + h / 2.0, add(y, k1, h / 2.0), u);
        let k3 = rate(t + h / 2.0, add(y, k2, h / 2.0), u);
        let k4 = rate(t + h, add(y, k3, h), u);
        y = [0, 1, 2].map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        if (k + 1) % every == 0 {
            out.push(thigh.at(t + h).angle - y[0]);
        }
    }
    out
}

#[test]
fn the_held_field_converges_at_second_order_to_the_continuous_field() {
    // The command steps from 0 to 1 at 0.1 s and down to 0.2 at 0.2 s (on
    // every grid below; Winter's swing starts at 0 s); knee angles every
    // 0.04 s to 0.28 s, before the stop's impact at 0.29 s (across it the
    // reference's RK4 loses its order to the pad's force jump).
    assert_eq!(GaitTable::winter().toe_off_state().t, 0.0);
    let command = |t: f64| {
        if t < 0.1 - 1e-12 {
            0.0
        } else if t < 0.2 - 1e-12 {
            1.0
        } else {
            0.2
        }
    };
    let at = |h: f64| {
        let run = commanded(FIELD, 0.0, h, 0.28, 1e-11, command);
        let every = (0.04 / h).round() as usize;
        run.iter()
            .skip(every - 1)
            .step_by(every)
            .map(|p| p.0)
            .collect::<Vec<_>>()
    };
    let reference = continuous(1e-5, 0.28, 4000, command);
    assert_eq!(reference.len(), 7);
    let steps = [4e-3, 2e-3, 1e-3, 5e-4];
    let errors: Vec<f64> = steps
        .iter()
        .map(|&h| {
            at(h)
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("held-field knee error against the continuous field at h = 4, 2, 1, 0.5 ms: {errors:?} rad; orders {orders:.2?}");
    assert!(
        errors[0] > 1e-6,
        "the hold must be visible at 4 ms: {errors:?}"
    );
    for o in orders {
        assert!((1.8..2.4).contains(&o), "order {o}: {errors:?}");
    }
}

#[test]
fn the_level_follows_the_lag_and_the_damper_the_level() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let mut s = CommandedSwing::new(config(1e-7), gait.toe_off_state(), FIELD, 0.0).unwrap();
    assert_eq!((s.level(), s.damper_now()), (0.0, MrDamper::TABLE_2));
    for k in 1..=30 {
        s.step(1e-3, &thigh, 1.0).unwrap();
        // The lag's solution from 0 under a unit step: 1 - exp(-t / tau).
        let expected = 1.0 - (-(k as f64) * 1e-3 / FIELD.time_constant).exp();
        assert!(
            (s.level() - expected).abs() < 1e-14,
            "step {k}: {}",
            s.level()
        );
        assert_eq!(s.damper_now(), FIELD.damper(MrDamper::TABLE_2, s.level()));
    }
    // The damper in the swing's configuration is the one of the last step's
    // mean level, between the levels at its ends.
    let Damper::Mr(last) = s.swing().config().damper else {
        panic!("an MR damper")
    };
    assert!(last.c_o < s.damper_now().c_o && last.c_o > MrDamper::TABLE_2.c_o);
    // The configuration now: the damper at the level now, the rest the
    // swing's.
    let now = s.config_now();
    assert_eq!(now.damper, Damper::Mr(s.damper_now()));
    assert_eq!(
        SwingConfig {
            damper: Damper::Mr(last),
            ..now
        },
        *s.swing().config()
    );
}

#[test]
fn more_field_flexes_the_knee_less() {
    let peak = |u: f64| {
        commanded(FIELD, u, 1e-3, 0.344, 1e-7, |_| u)
            .iter()
            .map(|p| p.0)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let peaks: Vec<f64> = [0.0, 0.25, 0.5, 1.0].iter().map(|&u| peak(u)).collect();
    println!(
        "peak knee flexion at commands 0, 0.25, 0.5, 1: {:.2?} deg",
        peaks.iter().map(|p| p.to_degrees()).collect::<Vec<_>>()
    );
    for w in peaks.windows(2) {
        assert!(w[1] < w[0] - 1e-3, "{peaks:?}");
    }
}

#[test]
fn bad_commands_and_dampers_are_refused_and_change_nothing() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let mut s = CommandedSwing::new(config(1e-7), gait.toe_off_state(), FIELD, 0.5).unwrap();
    let before = s.clone();
    for u in [-0.1, 1.5, f64::NAN] {
        let e = s.step(1e-3, &thigh, u).unwrap_err().to_string();
        assert!(e.starts_with("damper_command"), "{e}");
        assert_eq!(s, before);
    }
    assert!(s.step(-1e-3, &thigh, 0.5).is_err());
    assert_eq!(s, before);
    let hydraulic = SwingConfig {
        damper: Damper::Hydraulic(swingknee_model::HydraulicDamper::TABLE_2),
        ..SwingConfig::default()
    };
    let e = CommandedSwing::new(hydraulic, gait.toe_off_state(), FIELD, 0.0).unwrap_err();
    assert!(e.to_string().contains("MR damper"), "{e}");
}
