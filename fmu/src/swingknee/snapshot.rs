//! SwingKnee's part of a serialized FMU state, after the lifecycle and the
//! values the FMI layer writes (the frame, with its GUID and CRC, is
//! [`crate::snapshot`]'s): the input derivatives, the estimator's history,
//! the swing, the gait file's CRC and Model Exchange's record.

use swingknee_model::{
    AngleHistory, FullExtension, ShankState, StopPhase, SwingEvents, ThighInputs,
};

use super::exchange::Exchange;
use super::settings::Settings;
use super::{LoadsCache, SwingKnee};
use crate::lifecycle::{Experiment, Interface};
use crate::snapshot::{Reader, Writer};
use crate::values::Values;

/// Appends SwingKnee's part.
pub fn write(w: &mut Writer, data: &SwingKnee) {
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
            for v in [s.t, s.shank_angle, s.shank_angular_velocity] {
                w.f64(v);
            }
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
        }
    }
    crate::user_gait::write(w, &data.gait);
    match &data.exchange {
        None => w.u8(0),
        Some(x) => {
            w.u8(1);
            w.u8(match x.phase {
                StopPhase::Free => 0,
                StopPhase::Contact => 1,
            });
            let (a, u) = (x.accepted, x.accepted_thigh);
            for v in [a.t, a.shank_angle, a.shank_angular_velocity] {
                w.f64(v);
            }
            for v in super::end_fields(&u) {
                w.f64(v);
            }
        }
    }
}

/// Reads Model Exchange's record, if one was written.
fn read_exchange(r: &mut Reader) -> Result<Option<Exchange>, String> {
    Ok(match r.u8()? {
        0 => None,
        1 => {
            let phase = match r.u8()? {
                0 => StopPhase::Free,
                1 => StopPhase::Contact,
                other => return Err(format!("bad stop phase {other}")),
            };
            let accepted = ShankState {
                t: r.f64()?,
                shank_angle: r.f64()?,
                shank_angular_velocity: r.f64()?,
            };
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
            let state = ShankState {
                t: r.f64()?,
                shank_angle: r.f64()?,
                shank_angular_velocity: r.f64()?,
            };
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
            let mut swing =
                swingknee_model::Swing::new(settings.config, state).map_err(|e| e.to_string())?;
            swing.restore(
                state,
                SwingEvents {
                    max_flexion,
                    full_extension,
                    peak_stop_force,
                },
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

    /// (Damaged, foreign and future blobs are refused by the frame: see
    /// `crate::snapshot`'s tests.)
    #[test]
    fn round_trips() {
        let d = sample();
        let bytes = serialize(&d, "{guid}");
        assert_eq!(deserialize(&bytes, "{guid}").unwrap(), d);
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
