use super::*;
use crate::instance::Instance;
use crate::lifecycle::Interface;
use crate::slave::{Failure, Slave};
use crate::swingknee::{variables as knee, SwingKnee};
use swingknee_model::{closed_loop, Damper, MrDamper, MrField, SwingConfig};

const V: fn(&str) -> u32 = vr;

fn instance(interface: Interface) -> Instance<SwingController> {
    Instance::new(&GaitTable::winter(), interface).unwrap()
}

const GAINS: PhaseGains = PhaseGains {
    base: 0.05,
    flexion_onset: 0.7,
    flexion_gain: 5.0,
    extension_onset: 0.5,
    extension_gain: 2.0,
};

fn set_phase(c: &mut dyn Slave, gains: PhaseGains) {
    c.set_integers(&[V("controller")], &[3]).unwrap();
    let refs = [
        "base_command",
        "flexion_onset",
        "flexion_gain",
        "extension_onset",
        "extension_gain",
    ]
    .map(V);
    let values = [
        gains.base,
        gains.flexion_onset,
        gains.flexion_gain,
        gains.extension_onset,
        gains.extension_gain,
    ];
    c.set_reals(&refs, &values).unwrap();
}

fn command(c: &impl Slave) -> f64 {
    let mut out = [0.0];
    c.get_reals(&[V("damper_command")], &mut out).unwrap();
    out[0]
}

/// Knee angles of a swing-like sweep: up to 1.1 rad and back.
fn angles() -> Vec<f64> {
    (0..300)
        .map(|k| 1.1 * (std::f64::consts::PI * k as f64 / 280.0).sin())
        .collect()
}

#[test]
fn co_simulation_commands_the_law_one_sample_late() {
    let mut c = instance(Interface::CoSimulation);
    set_phase(&mut c, GAINS);
    c.exit_initialization().unwrap();
    c.experiment().state = State::StepComplete;
    let law = Controller::Phase(GAINS);
    let mut memory = ControllerState::default();
    let mut expected = law.initial_command();
    for (k, &a) in angles().iter().enumerate() {
        assert_eq!(command(&c), expected, "sample {k}");
        c.set_reals(&[V("knee_angle")], &[a]).unwrap();
        let t = k as f64 * 1e-3;
        c.do_step(t, 1e-3).unwrap();
        expected = memory.sample(&law, t, a);
    }
    let mut rate = [0.0];
    c.get_reals(&[V("knee_angular_velocity")], &mut rate)
        .unwrap();
    assert_eq!(rate[0], memory.knee_rate);
    assert!(memory.extending && rate[0] < 0.0);
}

#[test]
fn model_exchange_samples_at_its_time_events_as_co_simulation_does() {
    let mut cs = instance(Interface::CoSimulation);
    let mut me = instance(Interface::ModelExchange);
    for c in [&mut cs as &mut dyn Slave, &mut me] {
        set_phase(c, GAINS);
        c.exit_initialization().unwrap();
    }
    cs.experiment().state = State::StepComplete;
    me.experiment().state = State::EventMode;
    let period = 1e-3;
    for (k, &a) in angles().iter().enumerate() {
        let t = k as f64 * period;
        // Model Exchange: the sample instant is a time event.
        me.set_reals(&[V("knee_angle")], &[a]).unwrap();
        let update = me.new_discrete_states().unwrap();
        assert_eq!(update.next_event_time, Some((k + 1) as f64 * period));
        assert_eq!(command(&me), command(&cs), "sample {k}");
        // Between events nothing changes, whatever the input does.
        me.enter_continuous_time_mode().unwrap();
        me.set_time(t + 0.5 * period).unwrap();
        me.set_reals(&[V("knee_angle")], &[a + 0.3]).unwrap();
        me.enter_event_mode().unwrap();
        me.new_discrete_states().unwrap();
        me.enter_continuous_time_mode().unwrap();
        me.set_time(t + period).unwrap();
        me.enter_event_mode().unwrap();
        cs.set_reals(&[V("knee_angle")], &[a]).unwrap();
        cs.do_step(t, period).unwrap();
    }
}

#[test]
fn the_passive_and_scheduled_laws_hold_their_command() {
    let mut c = instance(Interface::CoSimulation);
    c.set_reals(&[V("passive_command")], &[0.4]).unwrap();
    assert_eq!(
        command(&c),
        0.4,
        "before the start the output follows the parameters"
    );
    c.set_integers(&[V("controller")], &[2]).unwrap();
    c.set_reals(
        &["schedule_command_2", "schedule_command_3", "cadence"].map(V),
        &[0.2, 0.6, 0.9],
    )
    .unwrap();
    // Halfway between the knots at 0.8 and 1.0.
    assert!((command(&c) - 0.4).abs() < 1e-15);
    c.exit_initialization().unwrap();
    c.experiment().state = State::StepComplete;
    c.set_reals(&[V("knee_angle")], &[0.9]).unwrap();
    c.do_step(0.0, 1e-3).unwrap();
    assert!((command(&c) - 0.4).abs() < 1e-15);
    // A tunable change acts from the next sample.
    c.set_reals(&[V("cadence")], &[1.0]).unwrap();
    assert!((command(&c) - 0.4).abs() < 1e-15);
    c.do_step(1e-3, 1e-3).unwrap();
    assert_eq!(command(&c), 0.6);
}

#[test]
fn bad_parameters_are_refused_by_name_and_change_nothing() {
    let mut c = instance(Interface::CoSimulation);
    let before = c.data().clone();
    for (name, value, says) in [
        ("passive_command", 1.5, "passive_command"),
        ("schedule_cadence_3", 0.7, "schedule_cadence_3"),
        ("sample_period", 0.0, "sample_period"),
        ("flexion_gain", -1.0, "flexion_gain"),
        ("cadence", -1.0, "cadence"),
    ] {
        let mut law = 1;
        if name.starts_with("schedule") || name == "cadence" {
            law = 2;
        } else if name.starts_with("flexion") {
            law = 3;
        }
        let mut d = instance(Interface::CoSimulation);
        d.set_integers(&[V("controller")], &[law]).unwrap();
        let e = d.set_reals(&[V(name)], &[value]).unwrap_err();
        assert!(
            matches!(&e, Failure::Error(m) if m.contains(says)),
            "{name}: {e:?}"
        );
    }
    assert!(c.set_integers(&[V("controller")], &[4]).is_err());
    assert!(c.set_reals(&[V("damper_command")], &[0.1]).is_err());
    assert_eq!(*c.data(), before);
}

#[test]
fn a_serialized_state_continues_bit_for_bit() {
    let mut c = instance(Interface::CoSimulation);
    set_phase(&mut c, GAINS);
    c.exit_initialization().unwrap();
    c.experiment().state = State::StepComplete;
    let a = angles();
    for (k, &x) in a[..150].iter().enumerate() {
        c.set_reals(&[V("knee_angle")], &[x]).unwrap();
        c.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let bytes = c.serialize(&c.save()).unwrap();
    let mut other = instance(Interface::CoSimulation);
    let saved = other.deserialize(&bytes).unwrap();
    other.restore(&saved).unwrap();
    for (k, &x) in a.iter().enumerate().skip(150) {
        for s in [&mut c as &mut dyn Slave, &mut other] {
            s.set_reals(&[V("knee_angle")], &[x]).unwrap();
            s.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        assert_eq!(command(&c), command(&other));
    }
    // A flipped bit: the frame's CRC refuses it.
    let mut broken = bytes.clone();
    let n = broken.len();
    broken[n - 20] ^= 1;
    assert!(other.deserialize(&broken).is_err());
}

/// SwingKnee and SwingController, coupled here as a master would (the
/// controller reads knee_angle after each step, the knee takes the command
/// for the next), give the model's closed loop to the last bit.
#[test]
fn the_two_fmus_coupled_are_the_models_closed_loop() {
    let gait = GaitTable::winter();
    let field = MrField {
        c_o_gain: 1000.0,
        f_c_gain: 0.0,
        ..MrField::OFF
    };
    let mut k: Instance<SwingKnee> = Instance::new(&gait, Interface::CoSimulation).unwrap();
    k.set_integers(&[knee::vr("thigh_source")], &[2]).unwrap();
    k.set_reals(
        &["c_o", "f_c", "f_o", "field_c_o", "field_f_c"].map(knee::vr),
        &[0.0, 0.0, -97.04, field.c_o_gain, field.f_c_gain],
    )
    .unwrap();
    let mut c = instance(Interface::CoSimulation);
    set_phase(&mut c, GAINS);
    k.set_reals(&[knee::vr("damper_command")], &[command(&c)])
        .unwrap();
    for s in [&mut k as &mut dyn Slave, &mut c] {
        s.exit_initialization().unwrap();
        s.experiment().state = State::StepComplete;
    }
    let h = 1e-3;
    let mut knee_angles = Vec::new();
    for i in 0..344 {
        let t = i as f64 * h;
        let mut angle = [0.0];
        k.get_reals(&[knee::vr("knee_angle")], &mut angle).unwrap();
        knee_angles.push(angle[0]);
        let u = command(&c);
        c.set_reals(&[V("knee_angle")], &angle).unwrap();
        k.set_reals(&[knee::vr("damper_command")], &[u]).unwrap();
        // The master's communication points are i h, as the model's.
        let step = (i + 1) as f64 * h - t;
        k.do_step(t, step).unwrap();
        c.do_step(t, step).unwrap();
    }
    let config = SwingConfig {
        damper: Damper::Mr(MrDamper {
            c_o: 0.0,
            f_c: 0.0,
            f_o: -97.04,
        }),
        ..SwingConfig::default()
    };
    let run = closed_loop(
        &config,
        field,
        &Controller::Phase(GAINS),
        &gait.thigh().unwrap(),
        gait.toe_off_state(),
        0.344,
        h,
    )
    .unwrap();
    let model: Vec<f64> = run.trajectory.samples[..344]
        .iter()
        .map(|s| s.loads.knee_angle)
        .collect();
    assert_eq!(knee_angles, model);
}

/// Model Exchange from a start time after 0: the samples are at start + k
/// period, a call just before one (0.1 us, far outside the 1e-9 period
/// tolerance) takes no sample, and the call at it does.
#[test]
fn model_exchange_samples_from_its_start_time() {
    let mut me = instance(Interface::ModelExchange);
    set_phase(&mut me, GAINS);
    {
        let e = me.experiment();
        (e.start_time, e.time) = (0.1, 0.1);
    }
    me.exit_initialization().unwrap();
    me.experiment().state = State::EventMode;
    me.set_reals(&[V("knee_angle")], &[0.75]).unwrap();
    let first = me.new_discrete_states().unwrap();
    assert_eq!(first.next_event_time, Some(0.1 + 1e-3));
    me.enter_continuous_time_mode().unwrap();
    me.set_time(0.1 + 1e-3 - 1e-7).unwrap();
    me.set_reals(&[V("knee_angle")], &[0.9]).unwrap();
    me.enter_event_mode().unwrap();
    let early = me.new_discrete_states().unwrap();
    assert_eq!(
        early.next_event_time,
        Some(0.1 + 1e-3),
        "not yet the sample"
    );
    assert_eq!(command(&me), GAINS.base, "the initial command still");
    me.enter_continuous_time_mode().unwrap();
    me.set_time(0.1 + 1e-3).unwrap();
    me.enter_event_mode().unwrap();
    let due = me.new_discrete_states().unwrap();
    assert_eq!(due.next_event_time, Some(0.1 + 2.0 * 1e-3));
    // The command of the first sample (0.75 rad, past the 0.7 rad onset).
    let want = GAINS.base + GAINS.flexion_gain * (0.75 - GAINS.flexion_onset);
    assert!((command(&me) - want).abs() < 1e-15);
}

/// A serialized state with a non-finite sample or knee rate is refused.
#[test]
fn a_state_with_a_non_finite_memory_is_refused() {
    let mut c = instance(Interface::CoSimulation);
    set_phase(&mut c, GAINS);
    c.exit_initialization().unwrap();
    c.experiment().state = State::StepComplete;
    for k in 0..3 {
        c.set_reals(&[V("knee_angle")], &[0.8 + 0.01 * k as f64])
            .unwrap();
        c.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let bytes = c.serialize(&c.save()).unwrap();
    let other = instance(Interface::CoSimulation);
    assert!(other.deserialize(&bytes).is_ok(), "the state as saved");
    let n = bytes.len();
    // The model's tail, before the frame's CRC-32 (4 bytes): flag, t, angle,
    // rate, extending, command, pending, next sample.
    let start = n - 4 - (1 + 8 + 8 + 8 + 1 + 8 + 8 + 8);
    for (what, at, says) in [
        ("the sample's time", start + 1, "not finite"),
        ("its angle", start + 9, "not finite"),
        ("the rate", start + 17, "not finite"),
        ("the command", start + 26, "damper_command"),
        ("the pending command", start + 34, "pending command"),
    ] {
        let mut broken = bytes.clone();
        broken[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        let crc = crc32fast::hash(&broken[..n - 4]);
        broken[n - 4..].copy_from_slice(&crc.to_le_bytes());
        let Err(e) = other.deserialize(&broken) else {
            panic!("{what}: a NaN was taken");
        };
        assert!(format!("{e:?}").contains(says), "{what}: {e:?}");
    }
}
