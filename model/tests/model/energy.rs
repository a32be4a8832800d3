//! The damper's force tied to the motion it causes: with the thigh still and
//! the hip fixed (the stop off), the shank is a pendulum about the knee, and
//! the mechanical energy lost must be the work the reported damper force did
//! on the reported damper velocity, integrated by the test itself (the
//! trapezoidal rule on 0.1 ms samples). In the physical convention the
//! mechanical energy plus the potential of the damper's conservative parts
//! (computed here from the length: f_o x for the MR offset, K (x - l_o)^2 / 2
//! for the hydraulic spring) never increases: this does not use the
//! model's `dissipated_power`, so a sign slip in the dissipative force fails.

use swingknee_model::{
    Damper, DamperState, ExtensionStop, ForceConvention, HydraulicDamper, Integrator, LegParams,
    MrDamper, ShankState, SpencerDamper, Swing, SwingConfig, ThighInputs, ThighMotion,
};

/// The thigh held still, vertical, with the hip fixed.
struct StillThigh;
impl ThighMotion for StillThigh {
    fn at(&self, _t: f64) -> ThighInputs {
        ThighInputs::default()
    }
}

/// Under fixed RK4, whose error at the 0.1 ms steps here the balances'
/// bounds were set from (the adaptive integrator's accuracy is tested in
/// its own module and in `tolerance.rs`).
fn config(damper: Damper, convention: ForceConvention) -> SwingConfig {
    SwingConfig {
        damper,
        convention,
        stop: ExtensionStop {
            enabled: false,
            ..ExtensionStop::default()
        },
        integrator: Integrator::FixedRk4,
        ..SwingConfig::default()
    }
}

/// Kinetic plus gravitational energy of the shank about the knee, J.
fn mechanical(leg: &LegParams, s: &ShankState) -> f64 {
    0.5 * leg.inertia_about_knee() * s.shank_angular_velocity.powi(2)
        + leg.m2 * leg.g * leg.a2 * (1.0 - s.shank_angle.cos())
}

/// The potential of the damper's conservative part at length `x` and
/// internal state `s`, J (Spencer's: its two springs).
fn damper_potential(damper: &Damper, x: f64, s: DamperState) -> f64 {
    match *damper {
        Damper::None => 0.0,
        Damper::Mr(MrDamper { f_o, .. }) => f_o * x,
        Damper::Hydraulic(HydraulicDamper { k, l_o, .. }) => 0.5 * k * (x - l_o).powi(2),
        Damper::Spencer(d) => 0.5 * (d.k0 * s.deflection.powi(2) + d.k1 * (x - d.x0).powi(2)),
    }
}

/// Over 1 s at 0.1 ms steps: the largest |E(t) + W(t) - E(0)| relative to
/// E(0), with W the work absorbed by the damper (tension times lengthening
/// rate, integrated); the largest increase of E + U between samples (J); and
/// the fall of E + U over the second relative to E(0).
fn balance(config: SwingConfig) -> (f64, f64, f64) {
    let dt = 1e-4;
    let start = ShankState {
        t: 0.0,
        shank_angle: -0.8,
        shank_angular_velocity: 2.0,
        damper: Default::default(),
    };
    let mut swing = Swing::new(config, start).unwrap();
    let leg = config.leg;
    let power = |swing: &Swing| {
        let l = swing.loads(&StillThigh);
        (l.damper_force * l.damper_velocity, l.damper_length)
    };
    let e0 = mechanical(&leg, &start);
    let (mut p, x0) = power(&swing);
    let first = mechanical(&leg, &start) + damper_potential(&config.damper, x0, start.damper);
    let mut stored = first;
    let (mut work, mut worst, mut rise) = (0.0, 0.0f64, 0.0f64);
    for _ in 0..10_000 {
        swing.step(dt, &StillThigh).unwrap();
        let (q, x) = power(&swing);
        work += 0.5 * (p + q) * dt;
        p = q;
        let e = mechanical(&leg, &swing.state());
        worst = worst.max((e + work - e0).abs() / e0);
        let now = e + damper_potential(&config.damper, x, swing.state().damper);
        rise = rise.max(now - stored);
        stored = now;
    }
    (worst, rise, (first - stored) / e0)
}

#[test]
fn energy_lost_is_the_work_of_the_damper_force() {
    for (name, damper, convention, tolerance) in [
        (
            "MR, physical",
            Damper::Mr(MrDamper::TABLE_2),
            ForceConvention::Physical,
            1.5e-6,
        ),
        (
            "MR, paper-literal",
            Damper::Mr(MrDamper::TABLE_2),
            ForceConvention::PaperLiteral,
            4e-7,
        ),
        (
            "hydraulic",
            Damper::Hydraulic(HydraulicDamper::TABLE_2),
            ForceConvention::Physical,
            4e-7,
        ),
    ] {
        let (worst, rise, fall) = balance(config(damper, convention));
        println!("{name}: |E + W - E0| / E0 <= {worst:.2e}, largest rise of E + U {rise:.2e} J, fall of E + U over 1 s {fall:.3} E0");
        assert!(worst < tolerance, "{name}: energy balance off by {worst:e}");
    }
}

#[test]
fn the_physical_damper_only_takes_energy_out() {
    for damper in [
        Damper::Mr(MrDamper::TABLE_2),
        Damper::Mr(MrDamper {
            f_o: 0.0,
            ..MrDamper::TABLE_2
        }),
        // (Table 2's C = 0.0026 N s/m dissipates almost nothing.)
        Damper::Hydraulic(HydraulicDamper {
            c: 1000.0,
            ..HydraulicDamper::TABLE_2
        }),
    ] {
        let (_, rise, fall) = balance(config(damper, ForceConvention::Physical));
        assert!(rise <= 1e-12, "{damper:?}: E + U rose by {rise:e} J");
        assert!(fall > 0.05, "{damper:?}: E + U fell by only {fall} E0");
    }
    // The paper-literal MR formula pushes energy in (docs/model.md, the
    // errata's item 4: both formulas as printed): E + U rises.
    let (_, rise, _) = balance(config(
        Damper::Mr(MrDamper::TABLE_2),
        ForceConvention::PaperLiteral,
    ));
    assert!(rise > 1e-3, "paper-literal rise {rise:e}");
}

/// The Spencer damper (a knee-sized one: Spencer's shape, the forces of the
/// study's Bingham fit with a 40 N yield) carries two more states: the work
/// the reported force does on the reported velocity is still the mechanical
/// energy lost, and that work is the springs' energy (k0 d^2 / 2 and k1 (x -
/// x0)^2 / 2, from the state the swing reports) plus the integral of the
/// reported dissipated power (dashpots and hysteretic element).
#[test]
fn the_spencer_damper_s_work_is_its_springs_energy_and_its_dissipation() {
    let bingham = MrDamper {
        c_o: 923.4,
        f_c: 40.0,
        f_o: -97.04,
    };
    let spencer = SpencerDamper::matching(&SpencerDamper::SPENCER_1997, &bingham, 0.21);
    let c = config(Damper::Spencer(spencer), ForceConvention::Physical);
    let (worst, _, fall) = balance(c);
    println!("Spencer: |E + W - E0| / E0 <= {worst:.2e}, fall of E + U {fall:.3} E0");
    assert!(worst < 5e-6, "energy balance off by {worst:e}");
    assert!(fall > 0.05, "E + U fell by only {fall} E0");

    // W = U(t) - U(0) + integral of the dissipated power.
    let start = ShankState {
        t: 0.0,
        shank_angle: -0.8,
        shank_angular_velocity: 2.0,
        damper: DamperState::RELAXED,
    };
    let mut swing = Swing::new(c, start).unwrap();
    let dt = 1e-4;
    let at = |swing: &Swing| {
        let l = swing.loads(&StillThigh);
        (
            l.damper_force * l.damper_velocity,
            l.dissipated_power,
            spencer.stored_energy(l.damper_length, swing.state().damper),
        )
    };
    let (mut p, mut q, u0) = at(&swing);
    let (mut work, mut lost, mut worst) = (0.0, 0.0, 0.0f64);
    let mut hysteresis_peak = 0.0f64;
    for _ in 0..5_000 {
        swing.step(dt, &StillThigh).unwrap();
        let (p1, q1, u) = at(&swing);
        work += 0.5 * (p + p1) * dt;
        lost += 0.5 * (q + q1) * dt;
        (p, q) = (p1, q1);
        worst = worst.max((work - (u - u0) - lost).abs());
        hysteresis_peak = hysteresis_peak.max(swing.state().damper.hysteresis.abs());
    }
    println!("Spencer: work {work:.4} J, largest |W - dU - D| {worst:.2e} J, |z| up to {hysteresis_peak:.2e} m");
    assert!(worst < 1e-6 * work.abs(), "{worst:e} J of {work} J");
    // The hysteretic variable moved and stayed within its saturation.
    assert!(hysteresis_peak > 0.5 * spencer.z_max() && hysteresis_peak <= spencer.z_max() * 1.0001);
}
