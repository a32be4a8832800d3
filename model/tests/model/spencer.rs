//! The Spencer damper against an independent implementation
//! (`scripts/reference/spencer.py`: Spencer et al.'s equations in their own
//! form, with the internal displacement y as the state, integrated by
//! SciPy's implicit Radau at rtol 1e-11): the damper alone under Spencer's
//! test stroke (2.5 Hz, 1.5 cm) with his identified parameters, and the
//! knee's swing on Winter's thigh with a knee-sized damper.

use crate::common;

use common::table;
use swingknee_model::{
    simulate, Damper, DamperState, GaitTable, Integrator, MrDamper, SpencerDamper, SwingConfig,
};

/// The damper alone, its state advanced by classical RK4 at 1 us under the
/// sinusoidal stroke: its force is the reference's at every millisecond
/// through two cycles, hysteresis loop included (the force at a given
/// velocity differs on the way out and back).
#[test]
fn the_damper_alone_follows_the_reference_loop() {
    let reference = table("spencer_loop.csv");
    let d = SpencerDamper::SPENCER_1997;
    let (a, w) = (0.015, 2.0 * std::f64::consts::PI * 2.5);
    let stroke = |t: f64| (a * (w * t).sin(), a * w * (w * t).cos());
    let rate = |t: f64, s: DamperState| {
        let (x, v) = stroke(t);
        d.force(x, v, s).rate
    };
    let along = |s: DamperState, k: DamperState, h: f64| DamperState {
        deflection: s.deflection + h * k.deflection,
        hysteresis: s.hysteresis + h * k.hysteresis,
    };
    let (h, per) = (1e-6, 1000);
    let mut s = DamperState::RELAXED;
    let mut worst = 0.0f64;
    for (i, &t) in reference["t"].iter().enumerate() {
        let (x, v) = stroke(t);
        let force = d.force(x, v, s).tension;
        worst = worst.max((force - reference["force_N"][i]).abs());
        let z_err = (s.hysteresis - reference["z_m"][i]).abs();
        assert!(z_err < 1e-9, "z at {t}: {z_err:e} m");
        for j in 0..per {
            let tj = t + j as f64 * h;
            let k1 = rate(tj, s);
            let k2 = rate(tj + 0.5 * h, along(s, k1, 0.5 * h));
            let k3 = rate(tj + 0.5 * h, along(s, k2, 0.5 * h));
            let k4 = rate(tj + h, along(s, k3, h));
            s.deflection += h / 6.0
                * (k1.deflection + 2.0 * k2.deflection + 2.0 * k3.deflection + k4.deflection);
            s.hysteresis += h / 6.0
                * (k1.hysteresis + 2.0 * k2.hysteresis + 2.0 * k3.hysteresis + k4.hysteresis);
        }
    }
    let f = &reference["force_N"];
    let span = f.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - f.iter().cloned().fold(f64::INFINITY, f64::min);
    println!("Spencer loop: max |force - reference| = {worst:.2e} N of a {span:.0} N range");
    assert!(worst < 1e-5, "{worst} N");
    // The loop is one: in the second cycle, the force at zero stroke rate
    // differs by more than 100 N between the strokes out and back (a
    // Bingham damper's would not).
    let at = |t: f64| {
        let i = reference["t"]
            .iter()
            .position(|&s| (s - t).abs() < 1e-9)
            .unwrap();
        reference["force_N"][i]
    };
    assert!((at(0.5) - at(0.7)).abs() > 100.0, "{} {}", at(0.5), at(0.7));
}

/// The knee's swing to full extension with a Spencer damper whose Bingham
/// asymptote is c_o = 300 N s/m, f_c = 40 N, f_o = -120 N at 0.2 m, under
/// both integrators: knee angle, damper force and the two internal states.
/// Measured: adaptive at its default 1e-7, 1.75e-7 rad, 7.5e-3 N, 1.0e-8 m
/// and 1.2e-6 m (of z's 6.4 mm range; the dense output where z turns);
/// fixed RK4 (its substep shortened to 5.7 us for the damper), 1.4e-9 rad,
/// 2.7e-5 N, 6.4e-11 m, 4.3e-9 m. The bounds are within about 10x.
#[test]
fn the_spencer_swing_matches_the_independent_solver() {
    let reference = table("reference_spencer.csv");
    let bingham = MrDamper {
        c_o: 300.0,
        f_c: 40.0,
        f_o: -120.0,
    };
    let damper = SpencerDamper::matching(&SpencerDamper::SPENCER_1997, &bingham, 0.2);
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let n = reference["t"].len();
    for (integrator, bounds) in [
        (Integrator::default(), [2e-6, 8e-2, 1e-7, 1e-5]),
        (Integrator::FixedRk4, [1.5e-8, 3e-4, 1e-9, 5e-8]),
    ] {
        let config = SwingConfig {
            damper: Damper::Spencer(damper),
            integrator,
            ..SwingConfig::default()
        };
        let t_end = reference["t"][n - 1];
        let ours = simulate(&config, &thigh, gait.toe_off_state(), t_end, 1e-3).unwrap();
        let mut worst = [0.0f64; 4];
        for (i, s) in ours.samples.iter().take(n).enumerate() {
            assert!((reference["t"][i] - s.state.t).abs() < 1e-12);
            let pairs = [
                (s.loads.knee_angle, "knee_angle_rad"),
                (s.loads.damper_force, "damper_tension_N"),
                (s.state.damper.deflection, "damper_deflection_m"),
                (s.state.damper.hysteresis, "damper_hysteresis_m"),
            ];
            for (w, (ours, column)) in worst.iter_mut().zip(pairs) {
                *w = w.max((ours - reference[column][i]).abs());
            }
        }
        println!(
            "Spencer swing, {integrator:?}: max |ours - reference|: knee angle {:.2e} rad, force {:.2e} N, deflection {:.2e} m, z {:.2e} m",
            worst[0], worst[1], worst[2], worst[3]
        );
        for ((w, b), what) in worst.iter().zip(bounds).zip(["knee", "force", "d", "z"]) {
            assert!(*w < b, "{integrator:?}: {what} off by {w:e}");
        }
    }
}
