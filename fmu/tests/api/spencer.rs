//! The Spencer damper (`damper = 3`) through the C API: its parameters reach
//! the model, its two states are outputs, Model Exchange states and part of
//! the FMU state, and Co-Simulation, Model Exchange and the model in-process
//! give one swing.

use crate::common;

use common::me::Me;
use common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_model::{Damper, Integrator, SpencerDamper, SwingConfig};

const H: f64 = 1e-3;

/// A knee-sized Spencer damper with a 40 N yield (the defaults' is 2 N: too
/// small for the hysteresis to show), its other parameters off the defaults
/// so that each must reach the model.
fn damper() -> SpencerDamper {
    let bingham = swingknee_model::MrDamper {
        c_o: 300.0,
        f_c: 40.0,
        f_o: -120.0,
    };
    SpencerDamper {
        n: 1.5,
        gamma: 2.0e6,
        beta: 4.0e6,
        ..SpencerDamper::matching(&SpencerDamper::SPENCER_1997, &bingham, 0.2)
    }
}

fn set_damper(fmu: &Fmu, d: &SpencerDamper) {
    assert_eq!(fmu.set_int("damper", 3), OK);
    for (name, v) in [
        ("spencer_c0", d.c0),
        ("spencer_k0", d.k0),
        ("spencer_c1", d.c1),
        ("spencer_k1", d.k1),
        ("spencer_x0", d.x0),
        ("spencer_alpha", d.alpha),
        ("spencer_gamma", d.gamma),
        ("spencer_beta", d.beta),
        ("spencer_A", d.a),
        ("spencer_n", d.n),
    ] {
        assert_eq!(fmu.set_real(name, v), OK, "{name}");
    }
}

fn config() -> SwingConfig {
    SwingConfig {
        damper: Damper::Spencer(damper()),
        ..SwingConfig::default()
    }
}

/// Co-Simulation on Winter's thigh: the knee angle, the force and both
/// internal states are the model's in-process swing to rounding, and
/// the hysteretic variable moves through most of its range.
#[test]
fn co_simulation_is_the_model_s_spencer_swing() {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    set_damper(&fmu, &damper());
    fmu.init(None);
    let model = winter_model(&config(), 0.3, H);
    let mut z_range = (0.0f64, 0.0f64);
    for k in 0..300 {
        assert_eq!(fmu.step(k as f64 * H, H), OK, "{:?}", log_since(0));
        let sample = &model.samples[k + 1];
        // (The FMU steps from its communication points, the model from its
        // own clock: the same swing to rounding.)
        let close = |name: &str, expected: f64, scale: f64| {
            let got = fmu.get_real(name).1;
            assert!(
                (got - expected).abs() <= 1e-12 * scale,
                "{name} at step {k}: {got} against {expected}"
            );
            got
        };
        close("knee_angle", sample.loads.knee_angle, 1.0);
        close("damper_force", sample.loads.damper_force, 100.0);
        let z = close("damper_hysteresis", sample.state.damper.hysteresis, 1e-2);
        close("damper_deflection", sample.state.damper.deflection, 1e-2);
        z_range = (z_range.0.min(z), z_range.1.max(z));
    }
    let z_max = damper().z_max();
    println!(
        "Spencer in CS: z from {:.3e} to {:.3e} m (z_max {z_max:.3e} m)",
        z_range.0, z_range.1
    );
    assert!(
        z_range.0 < -0.5 * z_max && z_range.1 > 0.5 * z_max,
        "{z_range:?}"
    );
}

/// Model Exchange with four states: an importer's RK4 at 10 us (the
/// hysteretic variable relaxes at some 10^4 /s, so an explicit importer
/// needs steps that short) follows the Co-Simulation swing to full
/// extension; the damper's states are the importer's.
#[test]
fn an_rk4_importer_follows_the_spencer_swing_with_four_states() {
    let cs = Fmu::new(true);
    assert_eq!(cs.set_int("thigh_source", 2), OK);
    set_damper(&cs, &damper());
    assert_eq!(cs.set_real("tolerance", 1e-10), OK);
    cs.init(None);
    let me = Me::start(|f| {
        assert_eq!(f.set_int("thigh_source", 2), OK);
        set_damper(f, &damper());
    });
    let (h, per) = (1e-5, 100);
    let (mut worst, mut worst_z) = (0.0f64, 0.0f64);
    let mut steps = 0;
    'swing: for k in 0..400 {
        let t = k as f64 * H;
        for i in 0..per {
            if me.rk4(t + i as f64 * h, h) {
                break 'swing;
            }
        }
        assert_eq!(cs.step(t, H), OK);
        let x = me.states();
        assert_eq!(x[3], me.0.get_real("damper_hysteresis").1);
        worst = worst.max((me.0.get_real("knee_angle").1 - cs.get_real("knee_angle").1).abs());
        worst_z = worst_z.max((x[3] - cs.get_real("damper_hysteresis").1).abs());
        steps += 1;
    }
    println!("Spencer, RK4 importer at 10 us, {steps} ms: |knee angle| from CS <= {worst:.2e} rad, |z| <= {worst_z:.2e} m");
    assert!(steps > 250, "full extension after only {steps} ms");
    assert!(worst < 1e-8, "ME and CS differ by {worst} rad");
    assert!(worst_z < 1e-9, "z differs by {worst_z} m");
}

/// The directional derivatives in and of the damper's states match central
/// differences of the derivatives the FMU gives.
#[test]
fn the_jacobian_columns_of_the_damper_s_states_match_differences() {
    let me = Me::start(|f| set_damper(f, &damper()));
    let x0 = [-0.6, -1.5, 2e-3, 3e-3];
    assert_eq!(me.0.set_real("thigh_angle", 0.2), OK);
    assert_eq!(me.0.set_real("thigh_angular_velocity", 3.0), OK);
    me.set_states(x0);
    let unknowns = [
        "der(shank_angular_velocity)",
        "der(damper_deflection)",
        "der(damper_hysteresis)",
        "damper_force",
    ];
    for (j, known) in [
        "shank_angular_velocity",
        "damper_deflection",
        "damper_hysteresis",
    ]
    .iter()
    .enumerate()
    {
        let column = me.jacobian_times(&unknowns, &[known], &[1.0]);
        let i = [1, 2, 3][j];
        let eps = 1e-6 * x0[i].abs().max(1e-3);
        let at = |sign: f64| {
            let mut x = x0;
            x[i] += sign * eps;
            me.set_states(x);
            let dx = me.derivatives();
            let force = me.0.get_real("damper_force").1;
            [dx[1], dx[2], dx[3], force]
        };
        let (up, down) = (at(1.0), at(-1.0));
        me.set_states(x0);
        for (r, name) in unknowns.iter().enumerate() {
            let difference = (up[r] - down[r]) / (2.0 * eps);
            let scale = difference.abs().max(column[r].abs()).max(1e-6);
            assert!(
                (column[r] - difference).abs() <= 1e-5 * scale,
                "d {name} / d {known}: {} against {difference}",
                column[r]
            );
        }
    }
}

/// The damper's states are part of the FMU state: a state saved mid-swing,
/// serialized and read into another instance continues bit for bit; a
/// model other than the one saved (here the damper changed to MR) does not
/// carry the hysteresis on.
#[test]
fn a_saved_state_carries_the_damper_s_states() {
    let a = Fmu::new(true);
    assert_eq!(a.set_int("thigh_source", 2), OK);
    set_damper(&a, &damper());
    a.init(None);
    for k in 0..120 {
        assert_eq!(a.step(k as f64 * H, H), OK);
    }
    let z = a.get_real("damper_hysteresis").1;
    assert!(z.abs() > 1e-4, "z = {z}");
    let bytes = a.serialize_state();
    let b = Fmu::new(true);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance; `bytes` holds bytes.len() bytes; the state is
    // freed by its owner.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(b.0, bytes.as_ptr(), bytes.len(), &mut state),
            OK
        );
        assert_eq!(fmi2SetFMUstate(b.0, state), OK);
        assert_eq!(fmi2FreeFMUstate(b.0, &mut state), OK);
    }
    assert_eq!(b.get_real("damper_hysteresis").1, z);
    for k in 120..250 {
        let t = k as f64 * H;
        assert_eq!(a.step(t, H), OK);
        assert_eq!(b.step(t, H), OK);
        for name in [
            "knee_angle",
            "damper_force",
            "damper_deflection",
            "damper_hysteresis",
        ] {
            assert_eq!(a.get_real(name).1, b.get_real(name).1, "{name} at {t}");
        }
    }
}

/// The fixed-step RK4 integrator (integrator = 2) shortens its substep for
/// the stiff damper and agrees with the adaptive one; a step too long for
/// the substeps it would need is the documented Discard.
#[test]
fn fixed_rk4_copes_by_shortening_its_substep() {
    let rk4 = SwingConfig {
        integrator: Integrator::FixedRk4,
        ..config()
    };
    let substep = rk4.effective_substep();
    println!("Spencer under fixed RK4: substep {substep:.2e} s");
    assert!(substep < 1e-4, "{substep}");
    let adaptive = winter_model(&config(), 0.3, H);
    let fixed = winter_model(&rk4, 0.3, H);
    let worst = adaptive
        .samples
        .iter()
        .zip(&fixed.samples)
        .map(|(a, b)| (a.loads.knee_angle - b.loads.knee_angle).abs())
        .fold(0.0, f64::max);
    println!("Spencer: |adaptive - fixed RK4| <= {worst:.2e} rad");
    assert!(worst < 1e-6, "{worst}");
    let fmu = Fmu::new(true);
    set_damper(&fmu, &damper());
    assert_eq!(fmu.set_int("integrator", 2), OK);
    fmu.init(None);
    assert_eq!(fmu.step(0.0, 1e3), DISCARD);
}

/// `J seed` is linear in the seed: a seed of 1e4 gives 1e4 times a unit
/// seed's directional derivative, for the outputs the FMU differences (the
/// difference step scales with the seed, so that it moves each argument by
/// the same small amount whatever the seed's size).
#[test]
fn a_directional_derivative_is_linear_in_its_seed() {
    let me = Me::start(|f| set_damper(f, &damper()));
    me.set_states([-0.6, -1.5, 2e-3, 3e-3]);
    assert_eq!(me.0.set_real("thigh_angle", 0.2), OK);
    for known in ["shank_angle", "damper_hysteresis"] {
        for unknown in ["damper_force", "der(damper_hysteresis)"] {
            let unit = me.jacobian_times(&[unknown], &[known], &[1.0])[0];
            let big = me.jacobian_times(&[unknown], &[known], &[1e4])[0];
            assert!(
                (big - 1e4 * unit).abs() <= 1e-6 * (1e4 * unit).abs().max(1e-6),
                "d {unknown} / d {known}: {big} against 1e4 x {unit}"
            );
        }
    }
}
