//! SwingKnee's payload of a serialized FMU state (the frame, with its GUID
//! and CRC, is [`crate::snapshot`]'s): the state machine, the experiment's
//! times, every value, the input derivatives, the estimator's history, the
//! swing and the held inputs.

use swingknee_model::{AngleHistory, FullExtension, ShankState, SwingEvents};

use super::settings::Values;
use super::variables::N_BOOLEAN;
use super::Data;
use crate::slave::Experiment;
use crate::snapshot::{Reader, Writer};

/// Appends SwingKnee's payload.
pub fn write(w: &mut Writer, data: &Data) {
    data.experiment.write(w);
    w.f64s(&data.values.reals);
    w.i32s(&data.values.integers);
    w.u32(N_BOOLEAN as u32);
    data.values.booleans.iter().for_each(|&v| w.u8(v as u8));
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
}

/// Reads what [`write`] wrote, checking every field.
pub fn read(r: &mut Reader) -> Result<Data, String> {
    let experiment = Experiment::read(r)?;
    let mut values = Values::start();
    r.f64s(&mut values.reals)?;
    r.i32s(&mut values.integers)?;
    for (vr, &v) in values.integers.iter().enumerate() {
        crate::table::check_integer(&super::variables::MODEL, vr as u32, v)?;
    }
    r.expect_count(N_BOOLEAN)?;
    for v in values.booleans.iter_mut() {
        *v = r.u8()? != 0;
    }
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
    let settings = values.settings(experiment.start_time)?;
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
    Ok(Data {
        experiment,
        values,
        settings,
        input_derivatives,
        angle_derivatives_given,
        history: AngleHistory::from_samples(&samples),
        swing,
        outputs: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::{frame, unframe};

    fn serialize(data: &Data, guid: &str) -> Vec<u8> {
        frame(guid, |w| write(w, data))
    }

    fn deserialize(bytes: &[u8], guid: &str) -> Result<Data, String> {
        unframe(bytes, guid, read)
    }
    use crate::state::State;

    fn sample() -> Data {
        let mut d = Data::initial();
        d.experiment.state = State::StepComplete;
        d.experiment.time = 0.1;
        d.experiment.stop_time = Some(0.344);
        d.history.push(0.099, 0.2);
        d.history.push(0.1, 0.21);
        d.swing = Some(swingknee_model::Swing::new(d.settings.config, d.settings.initial).unwrap());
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
        type Spoil = fn(&mut Data);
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
