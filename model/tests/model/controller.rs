//! Swing-phase controllers on the swing: a passive controller is the
//! commanded damper held, which is the plain damper, bit for bit; the phase
//! law with no gains is its base held; each command acts one sample after
//! the sample it was computed from (recomputed here from the samples); and
//! the law does what it is for: flexion damping lowers the peak flexion,
//! extension damping slows the shank before full extension, and a fast,
//! shallow gait the passive fit fails (it does not extend by heel contact)
//! extends in time under field-off damping with damping added where needed.

use swingknee_model::{
    closed_loop, simulate, swing_metrics, winter_harmonic, Controller, ControllerState, Damper,
    GaitTable, MrDamper, MrField, PhaseGains, Scaled, SwingConfig, DEFAULT_WINDOW,
};

/// Table 1's c_o range spanned by the field; no field-dependent yield force.
const FIELD: MrField = MrField {
    c_o_gain: 1000.0,
    f_c_gain: 0.0,
    saturation: 2.0,
    time_constant: 0.01,
};

/// Field off: the Table 1 fit's accumulator offset, no damping.
fn config() -> SwingConfig {
    SwingConfig {
        damper: Damper::Mr(MrDamper {
            c_o: 0.0,
            f_c: 0.0,
            f_o: -97.04,
        }),
        ..SwingConfig::default()
    }
}

#[test]
fn a_passive_controller_is_the_plain_damper_bit_for_bit() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    for u in [0.0, 0.4, 0.711] {
        let run = closed_loop(
            &config(),
            FIELD,
            &Controller::Passive(u),
            &thigh,
            gait.toe_off_state(),
            0.344,
            1e-3,
        )
        .unwrap();
        let plain = simulate(
            &FIELD.config_at(&config(), u),
            &thigh,
            gait.toe_off_state(),
            0.344,
            1e-3,
        )
        .unwrap();
        assert_eq!(run.trajectory.samples.len(), plain.samples.len());
        for (a, b) in run.trajectory.samples.iter().zip(&plain.samples) {
            assert_eq!(a.state, b.state, "u = {u}");
        }
        assert!(run.commands.iter().all(|&c| c == u));
        let phase = closed_loop(
            &config(),
            FIELD,
            &Controller::Phase(PhaseGains {
                base: u,
                ..PhaseGains::OFF
            }),
            &thigh,
            gait.toe_off_state(),
            0.344,
            1e-3,
        )
        .unwrap();
        assert_eq!(phase.trajectory, run.trajectory, "u = {u}");
    }
}

const GAINS: PhaseGains = PhaseGains {
    base: 0.05,
    flexion_onset: 0.7,
    flexion_gain: 5.0,
    extension_onset: 0.5,
    extension_gain: 2.0,
};

#[test]
fn each_command_acts_one_sample_after_its_sample() {
    let gait = GaitTable::winter();
    let law = Controller::Phase(GAINS);
    let run = closed_loop(
        &config(),
        FIELD,
        &law,
        &gait.thigh().unwrap(),
        gait.toe_off_state(),
        0.344,
        1e-3,
    )
    .unwrap();
    let mut state = ControllerState::default();
    let mut expected = vec![law.initial_command()];
    for s in &run.trajectory.samples[..run.commands.len() - 1] {
        expected.push(state.sample(&law, s.state.t, s.loads.knee_angle));
    }
    assert_eq!(run.commands, expected);
    // Both branches acted: the law is not a constant here.
    let peak = run.commands.iter().cloned().fold(0.0, f64::max);
    assert!(peak > 0.5 && run.commands.contains(&GAINS.base), "{peak}");
}

/// The metrics of the swing under `law` on Eq. (7) scaled by (a, f).
fn scaled(law: &Controller, a: f64, f: f64) -> swingknee_model::SwingMetrics {
    let gait = GaitTable::winter();
    let thigh = Scaled::new(winter_harmonic(&gait).unwrap(), a, f).unwrap();
    let t_end = (0.3861 / f).max(DEFAULT_WINDOW.end);
    let run = closed_loop(
        &config(),
        FIELD,
        law,
        &thigh,
        gait.toe_off_state(),
        t_end,
        1e-3,
    )
    .unwrap();
    swing_metrics(&run.trajectory, &gait.normal().unwrap(), DEFAULT_WINDOW).unwrap()
}

#[test]
fn the_phase_law_steers_flexion_and_slows_the_extension() {
    let base = Controller::Phase(PhaseGains {
        base: GAINS.base,
        ..PhaseGains::OFF
    });
    let flexion_only = Controller::Phase(PhaseGains {
        extension_gain: 0.0,
        ..GAINS
    });
    let both = Controller::Phase(GAINS);
    let (m0, m1, m2) = (
        scaled(&base, 1.0, 1.0),
        scaled(&flexion_only, 1.0, 1.0),
        scaled(&both, 1.0, 1.0),
    );
    let deg = f64::to_degrees;
    println!(
        "peak flexion {:.2} / {:.2} / {:.2} deg; impact {:?} / {:?} / {:?} rad/s",
        deg(m0.max_flexion),
        deg(m1.max_flexion),
        deg(m2.max_flexion),
        m0.shank_velocity_at_extension,
        m1.shank_velocity_at_extension,
        m2.shank_velocity_at_extension
    );
    assert!(
        m1.max_flexion < m0.max_flexion - 2f64.to_radians(),
        "flexion damping lowers the peak"
    );
    // Extension damping acts only after the peak.
    assert_eq!(m2.max_flexion, m1.max_flexion);
    let impact = |m: &swingknee_model::SwingMetrics| m.shank_velocity_at_extension.unwrap().abs();
    assert!(
        impact(&m2) < impact(&m1) - 0.3,
        "extension damping slows the shank"
    );
}

#[test]
fn a_fast_shallow_gait_the_passive_fit_fails_extends_in_time() {
    // The passive fit's c_o = 923.4 N s/m is the field at this command.
    let u_fit = ((923.4 / 1000.0 * 2f64.tanh()).atanh()) / 2.0;
    let (a, f) = (0.5, 1.2);
    let heel_contact = 0.3861 / f;
    let passive = scaled(&Controller::Passive(u_fit), a, f);
    let controlled = scaled(&Controller::Phase(GAINS), a, f);
    println!(
        "passive: extension {:?} s; phase law: {:?} s, impact {:?} rad/s (heel contact {heel_contact:.4} s)",
        passive.swing_duration, controlled.swing_duration, controlled.shank_velocity_at_extension
    );
    assert!(passive.swing_duration.is_none_or(|t| t > heel_contact));
    assert!(controlled.swing_duration.unwrap() < heel_contact);
}
