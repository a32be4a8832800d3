//! Conservation laws and analytic solutions the dynamics must satisfy.

use std::f64::consts::PI;

use swingknee_model::{
    simulate, Damper, ExtensionStop, ForceConvention, GaitTable, HydraulicDamper, Integrator,
    LegParams, MrDamper, ShankState, Swing, SwingConfig, ThighInputs, ThighMotion,
};

/// The thigh held still at angle `0.0` with the hip fixed.
struct FixedThigh(f64);
impl ThighMotion for FixedThigh {
    fn at(&self, _t: f64) -> ThighInputs {
        ThighInputs {
            angle: self.0,
            ..ThighInputs::default()
        }
    }
}

/// No damper, no stop; under fixed RK4, whose drift the bound was set
/// from.
fn free_knee() -> SwingConfig {
    SwingConfig {
        damper: Damper::None,
        stop: ExtensionStop {
            enabled: false,
            ..ExtensionStop::default()
        },
        integrator: Integrator::FixedRk4,
        ..SwingConfig::default()
    }
}

fn energy(leg: &LegParams, s: &ShankState) -> f64 {
    0.5 * leg.inertia_about_knee() * s.shank_angular_velocity.powi(2)
        + leg.m2 * leg.g * leg.a2 * (1.0 - s.shank_angle.cos())
}

#[test]
fn energy_is_conserved_without_damper_and_with_the_hip_fixed() {
    let config = free_knee();
    let start = ShankState {
        t: 0.0,
        shank_angle: -0.8,
        shank_angular_velocity: 2.0,
        damper: Default::default(),
    };
    let mut swing = Swing::new(config, start).unwrap();
    let e0 = energy(&config.leg, &start);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        swing.step(1e-3, &FixedThigh(0.0)).unwrap();
        worst = worst.max((energy(&config.leg, &swing.state()) - e0).abs() / e0);
    }
    println!("relative energy drift over 1 s: {worst:.3e}");
    assert!(worst < 1e-6, "energy drift {worst:e}");
}

#[test]
fn small_swings_have_the_pendulum_period() {
    let config = free_knee();
    let leg = config.leg;
    let expected = 2.0 * PI * (leg.inertia_about_knee() / (leg.m2 * leg.g * leg.a2)).sqrt();
    let amplitude = 1e-3;
    let mut swing = Swing::new(
        config,
        ShankState {
            t: 0.0,
            shank_angle: amplitude,
            shank_angular_velocity: 0.0,
            damper: Default::default(),
        },
    )
    .unwrap();
    // Upward zero crossings of the shank angle, interpolated within a 0.1 ms step.
    let mut crossings = Vec::new();
    let mut previous = swing.state();
    while crossings.len() < 6 {
        swing.step(1e-4, &FixedThigh(0.0)).unwrap();
        let s = swing.state();
        if previous.shank_angle < 0.0 && s.shank_angle >= 0.0 {
            let f = previous.shank_angle / (previous.shank_angle - s.shank_angle);
            crossings.push(previous.t + f * (s.t - previous.t));
        }
        previous = s;
    }
    let period = (crossings[5] - crossings[0]) / 5.0;
    let error = (period - expected).abs() / expected;
    println!("period {period:.6} s, 2 pi sqrt(I_K / m2 g a2) = {expected:.6} s, relative error {error:.2e}");
    assert!(error < 1e-3, "period {period} vs {expected}");
}

#[test]
fn the_damper_never_feeds_energy_in_the_physical_convention() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let dampers = [
        Damper::Mr(MrDamper::TABLE_2),
        Damper::Mr(MrDamper {
            c_o: 800.0,
            f_c: 150.0,
            f_o: 100.0,
        }),
        Damper::Hydraulic(HydraulicDamper::TABLE_2),
        Damper::Hydraulic(HydraulicDamper {
            k: 1200.0,
            l_o: 0.2,
            c: 40.0,
        }),
    ];
    for damper in dampers {
        let config = SwingConfig {
            damper,
            ..SwingConfig::default()
        };
        let t = simulate(
            &config,
            &thigh,
            gait.toe_off_state(),
            gait.end_time(),
            2.5e-4,
        )
        .unwrap();
        let least = t
            .samples
            .iter()
            .map(|s| s.loads.dissipated_power)
            .fold(f64::INFINITY, f64::min);
        assert!(
            least >= 0.0,
            "{damper:?}: dissipated power down to {least} W"
        );
    }
    // The check can fail: read literally, Eq. (4) injects energy.
    let literal = SwingConfig {
        convention: ForceConvention::PaperLiteral,
        ..SwingConfig::default()
    };
    let t = simulate(
        &literal,
        &thigh,
        gait.toe_off_state(),
        gait.end_time(),
        2.5e-4,
    )
    .unwrap();
    assert!(t.samples.iter().any(|s| s.loads.dissipated_power < 0.0));
}

#[test]
fn the_stop_keeps_the_knee_from_hyperextending() {
    // A free knee at Winter's toe-off swings through full extension; the stop
    // catches it within a few degrees, and without it the knee hyperextends.
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let mut config = SwingConfig {
        damper: Damper::Mr(MrDamper::TABLE_2),
        ..SwingConfig::default()
    };
    let with_stop = simulate(&config, &thigh, gait.toe_off_state(), gait.end_time(), 1e-3).unwrap();
    let least = |t: &swingknee_model::Trajectory| {
        t.samples
            .iter()
            .map(|s| s.loads.knee_angle)
            .fold(f64::INFINITY, f64::min)
    };
    let impact = with_stop
        .events
        .full_extension
        .expect("reaches full extension");
    println!(
        "impact at {:.4} s, shank {:.3} rad/s, deepest {:.2} deg, peak stop force {:.0} N",
        impact.t,
        impact.shank_angular_velocity,
        least(&with_stop).to_degrees(),
        with_stop.events.peak_stop_force
    );
    assert!(least(&with_stop).to_degrees() > -5.0);
    assert!(with_stop.events.peak_stop_force > 0.0);
    config.stop.enabled = false;
    let without = simulate(&config, &thigh, gait.toe_off_state(), gait.end_time(), 1e-3).unwrap();
    assert!(least(&without).to_degrees() < -10.0);
    assert_eq!(without.events.peak_stop_force, 0.0);
}

#[test]
fn events_from_samples_agree_with_the_integrators_events() {
    let t = crate::common::winter_swing(&SwingConfig::default());
    let from = swingknee_model::Trajectory::from_samples(t.samples.clone()).events;
    let (a, b) = (
        t.events.full_extension.unwrap(),
        from.full_extension.unwrap(),
    );
    assert!((a.t - b.t).abs() < 1e-5, "{} vs {}", a.t, b.t);
    // Rates at the crossing, interpolated linearly between 1 ms points
    // where the knee decelerates hard into the stop: within a few %.
    for (what, exact, sampled) in [
        ("knee rate", a.knee_rate, b.knee_rate),
        (
            "shank velocity",
            a.shank_angular_velocity,
            b.shank_angular_velocity,
        ),
    ] {
        assert!(
            (exact - sampled).abs() < 0.05 * exact.abs(),
            "{what}: {exact} located, {sampled} from the samples"
        );
    }
    assert!((t.events.max_flexion.0 - from.max_flexion.0).abs() < 1e-5);
    assert!((t.events.max_flexion.1 - from.max_flexion.1).abs() <= 1e-3);
    assert!(from.peak_stop_force <= t.events.peak_stop_force);
    assert!(from.peak_stop_force > 0.9 * t.events.peak_stop_force);
    // A stretch that never flexes: its peak is its largest sampled angle.
    let straight: Vec<_> = t
        .samples
        .iter()
        .filter(|s| s.loads.knee_angle < 0.0)
        .copied()
        .collect();
    let peak = straight
        .iter()
        .max_by(|x, y| x.loads.knee_angle.total_cmp(&y.loads.knee_angle))
        .unwrap();
    let events = swingknee_model::Trajectory::from_samples(straight.clone()).events;
    assert_eq!(events.max_flexion, (peak.loads.knee_angle, peak.state.t));
}
