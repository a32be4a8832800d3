//! SwingKnee's part of a serialized FMU state, after the lifecycle and the
//! values the FMI layer writes (the frame, with its GUID and CRC, is
//! [`crate::snapshot`]'s): the MR field's level, the input derivatives, the estimator's history,
//! the swing (its integrator's continuation included), the gait file's CRC
//! and Model Exchange's record.

use swingknee_model::{
    AcceptedStep, AngleHistory, Continuation, DamperState, FullExtension, ShankState, StopPhase,
    SwingEvents, ThighInputs, Work,
};

use super::exchange::Exchange;
use super::settings::Settings;
use super::{LoadsCache, SwingKnee};
use crate::lifecycle::{Experiment, Interface};
use crate::snapshot::{Reader, Writer};
use crate::values::Values;

/// Appends SwingKnee's part.
pub fn write(w: &mut Writer, data: &SwingKnee) {
    w.f64(data.field_level);
    data.input_derivatives
        .iter()
        .flatten()
        .for_each(|&v| w.f64(v));
    w.u8(data.angle_derivatives_given as u8);
    let samples = data.history.samples();
    w.u8(samples.len() as u8);
    for &(t, a) in samples {
        w.f64(t);
        w.f64(a);
    }
    match &data.swing {
        None => w.u8(0),
        Some(swing) => {
            w.u8(1);
            let (s, e) = (swing.state(), swing.events());
            write_state(w, &s);
            w.f64(e.max_flexion.0);
            w.f64(e.max_flexion.1);
            w.f64(e.peak_stop_force);
            match e.full_extension {
                None => w.u8(0),
                Some(f) => {
                    w.u8(1);
                    for v in [f.t, f.shank_angular_velocity, f.knee_rate] {
                        w.f64(v);
                    }
                }
            }
            write_continuation(w, &swing.continuation());
            let work = swing.work();
            for v in [work.steps, work.rejected, work.evaluations, work.events] {
                w.u64(v);
            }
        }
    }
    crate::user_gait::write(w, &data.gait);
    match &data.exchange {
        None => w.u8(0),
        Some(x) => {
            w.u8(1);
            w.u8(phase_code(x.phase));
            let (a, u) = (x.accepted, x.accepted_thigh);
            write_state(w, &a);
            for v in super::end_fields(&u) {
                w.f64(v);
            }
        }
    }
}

/// Appends a shank state: time, angle, velocity, the damper's deflection
/// and hysteretic variable.
fn write_state(w: &mut Writer, s: &ShankState) {
    let d = s.damper;
    for v in [
        s.t,
        s.shank_angle,
        s.shank_angular_velocity,
        d.deflection,
        d.hysteresis,
    ] {
        w.f64(v);
    }
}

/// Reads what [`write_state`] wrote (the swing checks the values).
fn read_state(r: &mut Reader) -> Result<ShankState, String> {
    Ok(ShankState {
        t: r.f64()?,
        shank_angle: r.f64()?,
        shank_angular_velocity: r.f64()?,
        damper: DamperState {
            deflection: r.f64()?,
            hysteresis: r.f64()?,
        },
    })
}

/// The stop phase's code in a state.
fn phase_code(p: StopPhase) -> u8 {
    match p {
        StopPhase::Free => 0,
        StopPhase::Contact => 1,
    }
}

/// Reads what [`phase_code`] wrote.
fn read_phase(r: &mut Reader) -> Result<StopPhase, String> {
    match r.u8()? {
        0 => Ok(StopPhase::Free),
        1 => Ok(StopPhase::Contact),
        other => Err(format!("bad stop phase {other}")),
    }
}

/// Appends the adaptive integrator's continuation: the step size, the held
/// phase (0 none, else 1 + the phase's code), and the step it is in.
fn write_continuation(w: &mut Writer, c: &Continuation) {
    w.f64(c.next_h);
    w.u8(c.phase.map_or(0, |p| 1 + phase_code(p)));
    match &c.step {
        None => w.u8(0),
        Some(s) => {
            w.u8(1);
            for v in [s.t0, s.t1, s.h] {
                w.f64(v);
            }
            for v in s.y0.iter().chain(&s.y1).chain(s.k.iter().flatten()) {
                w.f64(*v);
            }
            w.u8(phase_code(s.phase));
            w.u8(s.ends_at_event as u8);
        }
    }
}

/// Reads what [`write_continuation`] wrote.
fn read_continuation(r: &mut Reader) -> Result<Continuation, String> {
    let next_h = r.f64()?;
    if !(next_h.is_finite() && next_h >= 0.0) {
        return Err(format!("bad integrator step size {next_h}"));
    }
    let phase = match r.u8()? {
        0 => None,
        1 => Some(StopPhase::Free),
        2 => Some(StopPhase::Contact),
        other => return Err(format!("bad held stop phase {other}")),
    };
    let step = match r.u8()? {
        0 => None,
        1 => {
            let (t0, t1, h) = (r.f64()?, r.f64()?, r.f64()?);
            let mut y = [0.0; 8];
            for v in &mut y {
                *v = r.f64()?;
            }
            let mut k = [[0.0; 4]; 7];
            for v in k.iter_mut().flatten() {
                *v = r.f64()?;
            }
            let phase = read_phase(r)?;
            let ends_at_event = match r.u8()? {
                0 => false,
                1 => true,
                other => return Err(format!("bad event flag {other}")),
            };
            let finite = [t0, t1, h]
                .iter()
                .chain(&y)
                .chain(k.iter().flatten())
                .all(|v| v.is_finite());
            if !(finite && h > 0.0 && t0 <= t1) {
                return Err("bad integrator step".into());
            }
            Some(AcceptedStep {
                t0,
                t1,
                h,
                y0: [y[0], y[1], y[2], y[3]],
                y1: [y[4], y[5], y[6], y[7]],
                k,
                phase,
                ends_at_event,
            })
        }
        other => return Err(format!("bad integrator step flag {other}")),
    };
    Ok(Continuation {
        step,
        next_h,
        phase,
    })
}

/// Reads Model Exchange's record, if one was written.
fn read_exchange(r: &mut Reader) -> Result<Option<Exchange>, String> {
    Ok(match r.u8()? {
        0 => None,
        1 => {
            let phase = read_phase(r)?;
            let accepted = read_state(r)?;
            let accepted_thigh = ThighInputs {
                angle: r.f64()?,
                angular_velocity: r.f64()?,
                angular_acceleration: r.f64()?,
                hip_acceleration_x: r.f64()?,
                hip_acceleration_y: r.f64()?,
            };
            Some(Exchange {
                phase,
                accepted,
                accepted_thigh,
            })
        }
        other => return Err(format!("bad Model Exchange flag {other}")),
    })
}

/// Reads what [`write`] wrote, checking every field; `values` and
/// `experiment` were read before it.
pub fn read(r: &mut Reader, values: &Values, experiment: &Experiment) -> Result<SwingKnee, String> {
    let field_level = r.f64()?;
    swingknee_model::field::validate_command("field_level", field_level)
        .map_err(|e| e.to_string())?;
    let mut input_derivatives = [[0.0; 2]; 5];
    for v in input_derivatives.iter_mut().flatten() {
        *v = r.f64()?;
    }
    let angle_derivatives_given = r.u8()? != 0;
    let n = r.u8()? as usize;
    if n > 3 {
        return Err(format!("{n} history samples (at most 3)"));
    }
    let mut samples = Vec::with_capacity(n);
    for _ in 0..n {
        samples.push((r.f64()?, r.f64()?));
    }
    let settings = Settings::from_values(values, experiment.start_time)?;
    let swing = match r.u8()? {
        0 => None,
        1 => {
            let state = read_state(r)?;
            let max_flexion = (r.f64()?, r.f64()?);
            let peak_stop_force = r.f64()?;
            let full_extension = match r.u8()? {
                0 => None,
                1 => Some(FullExtension {
                    t: r.f64()?,
                    shank_angular_velocity: r.f64()?,
                    knee_rate: r.f64()?,
                }),
                other => return Err(format!("bad full-extension flag {other}")),
            };
            let continuation = read_continuation(r)?;
            let work = Work {
                steps: r.u64()?,
                rejected: r.u64()?,
                evaluations: r.u64()?,
                events: r.u64()?,
            };
            // (The damper at the field's level now: the configuration the
            // swing had if the level did not move in its last step.)
            let mut swing = swingknee_model::Swing::new(settings.config_at(field_level), state)
                .map_err(|e| e.to_string())?;
            swing.restore(
                state,
                SwingEvents {
                    max_flexion,
                    full_extension,
                    peak_stop_force,
                },
                continuation,
                work,
            );
            Some(swing)
        }
        other => return Err(format!("bad swing flag {other}")),
    };
    let gait = crate::user_gait::read(r, &values.strings[super::GAIT_FILE])?;
    let exchange = read_exchange(r)?;
    if exchange.is_some() != (swing.is_some() && experiment.interface == Interface::ModelExchange) {
        return Err("the Model Exchange record does not match the interface and the swing".into());
    }
    Ok(SwingKnee {
        field_level,
        exchange,
        gait,
        settings,
        input_derivatives,
        angle_derivatives_given,
        history: AngleHistory::from_samples(&samples),
        swing,
        loads: LoadsCache::default(),
    })
}

#[cfg(test)]
mod tests {
    use swingknee_model::{AcceptedStep, Continuation, StopPhase};

    use crate::instance::Data;
    use crate::lifecycle::Interface;
    use crate::snapshot::{frame, unframe};
    use crate::state::State;
    use crate::swingknee::SwingKnee;

    fn serialize(data: &Data<SwingKnee>, guid: &str) -> Vec<u8> {
        frame(guid, |w| data.write(w))
    }

    fn deserialize(bytes: &[u8], guid: &str) -> Result<Data<SwingKnee>, String> {
        unframe(bytes, guid, Data::read)
    }

    fn sample() -> Data<SwingKnee> {
        let mut d = Data::<SwingKnee>::initial(Interface::CoSimulation);
        d.experiment.state = State::StepComplete;
        d.experiment.time = 0.1;
        d.experiment.stop_time = Some(0.344);
        let m = &mut d.model;
        m.history.push(0.099, 0.2);
        m.history.push(0.1, 0.21);
        m.swing = Some(swingknee_model::Swing::new(m.settings.config, m.settings.initial).unwrap());
        d
    }

    /// The sample with the adaptive integrator's continuation replaced.
    fn continuing(continuation: Continuation) -> Data<SwingKnee> {
        let mut d = sample();
        let swing = d.model.swing.as_mut().unwrap();
        let (state, events, work) = (swing.state(), swing.events(), swing.work());
        swing.restore(state, events, continuation, work);
        d
    }

    /// An accepted step inside the stop, ending at an event, with distinct
    /// values in every field (so a field read into another's place shows).
    fn accepted_step() -> AcceptedStep {
        let mut k = [[0.0; 4]; 7];
        for (i, v) in k.iter_mut().flatten().enumerate() {
            *v = 0.5 + i as f64;
        }
        AcceptedStep {
            t0: 0.099,
            t1: 0.1,
            h: 1e-3,
            y0: [0.1, 0.2, 0.3, 0.4],
            y1: [0.11, 0.21, 0.31, 0.41],
            k,
            phase: StopPhase::Contact,
            ends_at_event: true,
        }
    }

    /// (Damaged, foreign and future blobs are refused by the frame: see
    /// `crate::snapshot`'s tests.)
    #[test]
    fn round_trips() {
        let d = sample();
        let bytes = serialize(&d, "{guid}");
        assert_eq!(deserialize(&bytes, "{guid}").unwrap(), d);
    }

    /// Each held phase of the adaptive integrator (none, free, in contact)
    /// and an accepted step come back as saved.
    #[test]
    fn the_integrator_s_continuation_round_trips() {
        let held = [None, Some(StopPhase::Free), Some(StopPhase::Contact)];
        for phase in held {
            let c = Continuation {
                step: None,
                next_h: 2e-3,
                phase,
            };
            let d = continuing(c);
            let back = deserialize(&serialize(&d, "{guid}"), "{guid}").unwrap();
            assert_eq!(back.model.swing.unwrap().continuation(), c, "{phase:?}");
        }
        let c = Continuation {
            step: Some(accepted_step()),
            next_h: 2e-3,
            phase: None,
        };
        let back = deserialize(&serialize(&continuing(c), "{guid}"), "{guid}").unwrap();
        assert_eq!(back.model.swing.unwrap().continuation(), c);
    }

    /// A continuation no integrator can be in is refused: a negative or
    /// non-finite step size, an accepted step of zero or negative length,
    /// one that ends before it starts, or one with a non-finite stage.
    #[test]
    fn an_impossible_continuation_is_refused() {
        let with_step = |spoil: fn(&mut AcceptedStep)| {
            let mut s = accepted_step();
            spoil(&mut s);
            Continuation {
                step: Some(s),
                next_h: 2e-3,
                phase: None,
            }
        };
        let bare = |next_h| Continuation {
            step: None,
            next_h,
            phase: None,
        };
        let cases = [
            ("bad integrator step size -0.001", bare(-1e-3)),
            ("bad integrator step size inf", bare(f64::INFINITY)),
            ("bad integrator step", with_step(|s| s.h = 0.0)),
            ("bad integrator step", with_step(|s| s.h = -1e-3)),
            ("bad integrator step", with_step(|s| s.t1 = s.t0 - 1e-3)),
            ("bad integrator step", with_step(|s| s.k[6][3] = f64::NAN)),
            (
                "bad integrator step",
                with_step(|s| s.t0 = f64::NEG_INFINITY),
            ),
        ];
        for (expected, c) in cases {
            let err = deserialize(&serialize(&continuing(c), "{guid}"), "{guid}").unwrap_err();
            assert!(err.contains(expected), "{c:?}: {err}");
        }
        // The edges that are states: a first step to come (0), a step
        // that lands where it starts (t0 = t1 after rounding).
        for c in [bare(0.0), with_step(|s| s.t1 = s.t0)] {
            assert!(deserialize(&serialize(&continuing(c), "{guid}"), "{guid}").is_ok());
        }
    }

    #[test]
    fn refuses_what_no_saved_state_can_hold() {
        type Spoil = fn(&mut Data<SwingKnee>);
        let cases: [(&str, Spoil); 4] = [
            ("damper = 7 is invalid", |d| {
                d.values.integers[crate::slot!("damper")] = 7
            }),
            ("unknown state code", |d| d.experiment.state = State::Fatal),
            ("bad times", |d| d.experiment.time = f64::NAN),
            ("bad times", |d| d.experiment.stop_time = Some(-1.0)),
        ];
        for (expected, spoil) in cases {
            let mut d = sample();
            spoil(&mut d);
            let err = deserialize(&serialize(&d, "{guid}"), "{guid}").unwrap_err();
            assert!(err.contains(expected), "{err}");
        }
    }
}
