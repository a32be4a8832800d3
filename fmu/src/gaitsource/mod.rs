//! The GaitSource model as a [`Slave`]: the thigh and hip motion of the
//! swing, Winter's data or Eq. (7), scaled by amplitude_scale and
//! frequency_scale, as outputs named like SwingKnee's inputs. It stands for
//! the larger gait model a user couples SwingKnee with, and has no state:
//! its outputs at a communication point are the motion's exact values there
//! (within the samples; past their end the splines' end cubics are extended,
//! and the step that crosses it logs a warning), and their first and second
//! time derivatives are exact (fmi2GetRealOutputDerivatives), for masters
//! that pass them on as SwingKnee's input derivatives.

pub mod variables;

use std::sync::OnceLock;

use swingknee_model::{GaitTable, Scaled, ThighInputs, ThighMotion, ThighRates};
use swingknee_xml::{BaseType, Causality};

use crate::slave::{apply_changes, error, Experiment, Failure, Outcome, Slave, StepNote};
use crate::snapshot::{Reader, Writer};
use crate::sources::{Builtin, Sources};
use variables::{vr, MODEL, N_BOOLEAN, N_INTEGER, N_REAL, VARIABLES};

/// The GUID of GaitSource's interface (a hash of its variable table).
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| swingknee_xml::guid(&MODEL))
}

const AMPLITUDE: usize = vr("amplitude_scale") as usize;
const FREQUENCY: usize = vr("frequency_scale") as usize;
const SOURCE: usize = vr("source") as usize;
const ANGLE: usize = vr("thigh_angle") as usize;
const VELOCITY: usize = vr("thigh_angular_velocity") as usize;
const ACCELERATION: usize = vr("thigh_angular_acceleration") as usize;
const HIP_X: usize = vr("hip_acceleration_x") as usize;
const HIP_Y: usize = vr("hip_acceleration_y") as usize;

/// Everything that fmi2GetFMUstate saves and fmi2Reset restores.
#[derive(Debug, Clone, PartialEq)]
struct Data {
    experiment: Experiment,
    reals: [f64; N_REAL],
    integers: [i32; N_INTEGER],
    /// The checked meaning of the parameters.
    settings: Settings,
}

/// The parameters, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Settings {
    source: Builtin,
    amplitude: f64,
    frequency: f64,
}

impl Settings {
    /// The meaning of the values, or a message naming the value out of range.
    fn from_values(reals: &[f64; N_REAL], integers: &[i32; N_INTEGER]) -> Result<Self, String> {
        let (amplitude, frequency) = (reals[AMPLITUDE], reals[FREQUENCY]);
        // Scaled::new checks that both factors are positive and finite.
        Scaled::new((), amplitude, frequency).map_err(|e| e.to_string())?;
        let source = match integers[SOURCE] {
            1 => Builtin::Winter,
            _ => Builtin::Harmonic,
        };
        Ok(Self {
            source,
            amplitude,
            frequency,
        })
    }
}

impl Data {
    fn initial() -> Self {
        let reals = crate::table::real_starts(VARIABLES);
        let integers = crate::table::integer_starts(VARIABLES);
        Self {
            experiment: Experiment::INITIAL,
            settings: Settings::from_values(&reals, &integers)
                .expect("the table's start values are valid (tested)"),
            reals,
            integers,
        }
    }
}

/// A GaitSource instance.
pub struct GaitSource {
    sources: Sources,
    data: Data,
}

impl GaitSource {
    /// A new instance with the motions of `gait`.
    pub fn new(gait: &GaitTable) -> Result<Self, String> {
        Ok(Self {
            sources: Sources::new(gait)?,
            data: Data::initial(),
        })
    }

    /// The motion at the current communication point.
    fn now(&self) -> ThighInputs {
        let s = &self.data.settings;
        self.sources
            .motion(s.source, s.amplitude, s.frequency)
            .at(self.data.experiment.time)
    }
}

impl Slave for GaitSource {
    fn experiment(&mut self) -> &mut Experiment {
        &mut self.data.experiment
    }
    fn exit_initialization(&mut self) -> Outcome {
        let e = &mut self.data.experiment;
        e.time = e.start_time;
        match self.now().first_non_finite() {
            None => Ok(()),
            Some((name, value)) => error(format!(
                "fmi2ExitInitializationMode: {name} would be {value} at the start time (parameters out of range?)"
            )),
        }
    }
    fn reset(&mut self) {
        self.data = Data::initial();
    }
    fn get_reals(&self, refs: &[u32], out: &mut [f64]) -> Outcome {
        let motion = self.now();
        let mut values = Vec::with_capacity(refs.len());
        for &r in refs {
            let Some(spec) = variables::real_variable(r) else {
                return error(format!("fmi2GetReal: unknown value reference {r}"));
            };
            let value = if spec.causality == Causality::Output {
                output(&motion, r)
            } else {
                self.data.reals[r as usize]
            };
            if !value.is_finite() {
                return error(format!(
                    "fmi2GetReal: output {} = {value} is not finite at t = {} (parameters out of range?)",
                    spec.name, self.data.experiment.time
                ));
            }
            values.push(value);
        }
        out.copy_from_slice(&values);
        Ok(())
    }
    fn get_integer(&self, value_reference: u32) -> Option<i32> {
        self.data.integers.get(value_reference as usize).copied()
    }
    fn get_boolean(&self, _value_reference: u32) -> Option<bool> {
        None
    }
    fn set_values(&mut self, function: &str, base: BaseType, changes: &[(u32, f64)]) -> Outcome {
        let (mut reals, mut integers) = (self.data.reals, self.data.integers);
        let mut booleans = [false; N_BOOLEAN];
        let touched = apply_changes(
            &MODEL,
            variables::real_variable,
            self.data.experiment.state,
            function,
            base,
            changes,
            &mut reals,
            &mut integers,
            &mut booleans,
        )?;
        if touched.parameters {
            self.data.settings = Settings::from_values(&reals, &integers)
                .map_err(|m| Failure::Error(format!("{function}: {m}")))?;
        }
        self.data.reals = reals;
        self.data.integers = integers;
        Ok(())
    }
    fn get_output_derivatives(&self, refs: &[u32], orders: &[i32], out: &mut [f64]) -> Outcome {
        let s = &self.data.settings;
        let rates = self
            .sources
            .motion(s.source, s.amplitude, s.frequency)
            .rates(self.data.experiment.time);
        let mut values = Vec::with_capacity(refs.len());
        for (&r, &order) in refs.iter().zip(orders) {
            let Some(spec) =
                variables::real_variable(r).filter(|v| v.causality == Causality::Output)
            else {
                return error(format!(
                    "fmi2GetRealOutputDerivatives: value reference {r} is not a Real output"
                ));
            };
            if !(1..=2).contains(&order) {
                return error(format!(
                    "fmi2GetRealOutputDerivatives: order {order} of {} is not available (1 or 2: maxOutputDerivativeOrder is 2)",
                    spec.name
                ));
            }
            let value = output(&rates[order as usize - 1], r);
            if !value.is_finite() {
                return error(format!(
                    "fmi2GetRealOutputDerivatives: derivative {order} of {} = {value} is not finite (parameters out of range?)",
                    spec.name
                ));
            }
            values.push(value);
        }
        out.copy_from_slice(&values);
        Ok(())
    }
    fn set_input_derivatives(&mut self, changes: &[(u32, i32, f64)]) -> Outcome {
        match changes.first() {
            None => Ok(()),
            Some((r, _, _)) => error(format!(
                "fmi2SetRealInputDerivatives: value reference {r} is not a Real input (GaitSource has no inputs)"
            )),
        }
    }
    fn do_step(&mut self, t: f64, h: f64) -> Outcome<Vec<StepNote>> {
        self.data.experiment.check_step(t, h)?;
        let s = self.data.settings;
        let end = self
            .sources
            .motion(s.source, s.amplitude, s.frequency)
            .at(t + h);
        // Finite parameters far out of range (amplitude_scale = 1e300) or a
        // time far past the data can overflow the motion: refuse the step
        // rather than hand inf on to the model the outputs feed.
        if let Some((name, value)) = end.first_non_finite() {
            return Err(Failure::Discard(format!(
                "fmi2DoStep at t = {t}: {name} would be {value} at t = {} (parameters out of range?)",
                t + h
            )));
        }
        self.data.experiment.time = t + h;
        Ok(self
            .sources
            .leaves_the_data(s.frequency, t, t + h)
            .map(StepNote::Warning)
            .into_iter()
            .collect())
    }
    crate::slave::saved_state_methods!(Data, guid, write, read);
}

/// The field of `u` that the output with value reference `vr` carries (the
/// outputs are exactly the five fields, tested against the table).
fn output(u: &ThighInputs, vr: u32) -> f64 {
    match vr as usize {
        ANGLE => u.angle,
        VELOCITY => u.angular_velocity,
        ACCELERATION => u.angular_acceleration,
        HIP_X => u.hip_acceleration_x,
        HIP_Y => u.hip_acceleration_y,
        _ => unreachable!("value reference {vr} is not one of GaitSource's outputs"),
    }
}

fn write(w: &mut Writer, d: &Data) {
    d.experiment.write(w);
    w.f64s(&d.reals);
    w.i32s(&d.integers);
}

fn read(r: &mut Reader) -> Result<Data, String> {
    let experiment = Experiment::read(r)?;
    let mut reals = [0.0; N_REAL];
    r.f64s(&mut reals)?;
    let mut integers = [0; N_INTEGER];
    r.i32s(&mut integers)?;
    for (vr, &v) in integers.iter().enumerate() {
        crate::table::check_integer(&MODEL, vr as u32, v)?;
    }
    Ok(Data {
        experiment,
        settings: Settings::from_values(&reals, &integers)?,
        reals,
        integers,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::State;

    fn instance() -> GaitSource {
        GaitSource::new(&GaitTable::winter()).unwrap()
    }

    fn outputs(g: &GaitSource) -> [f64; 5] {
        let mut out = [0.0; 5];
        let refs = [ANGLE, VELOCITY, ACCELERATION, HIP_X, HIP_Y].map(|r| r as u32);
        g.get_reals(&refs, &mut out).unwrap();
        out
    }

    #[test]
    fn outputs_are_the_scaled_motion_at_the_communication_point() {
        let gait = GaitTable::winter();
        let mut g = instance();
        g.set_values(
            "set",
            BaseType::Real,
            &[(AMPLITUDE as u32, 1.2), (FREQUENCY as u32, 0.9)],
        )
        .unwrap();
        g.set_values("set", BaseType::Integer, &[(SOURCE as u32, 2.0)])
            .unwrap();
        g.exit_initialization().unwrap();
        g.experiment().state = State::StepComplete;
        for _ in 0..7 {
            let t = g.experiment().time;
            g.do_step(t, 0.013).unwrap();
        }
        let expected = Scaled::new(swingknee_model::winter_harmonic(&gait).unwrap(), 1.2, 0.9)
            .unwrap()
            .at(7.0 * 0.013);
        let got = outputs(&g);
        let want = [
            expected.angle,
            expected.angular_velocity,
            expected.angular_acceleration,
            expected.hip_acceleration_x,
            expected.hip_acceleration_y,
        ];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-12 * w.abs().max(1.0), "{g} vs {w}");
        }
    }

    #[test]
    fn every_output_of_the_table_is_a_field_of_the_motion() {
        let u = ThighInputs {
            angle: 1.0,
            angular_velocity: 2.0,
            angular_acceleration: 3.0,
            hip_acceleration_x: 4.0,
            hip_acceleration_y: 5.0,
        };
        let mut seen: Vec<f64> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| output(&u, v.value_reference))
            .collect();
        seen.sort_by(f64::total_cmp);
        assert_eq!(seen, [1.0, 2.0, 3.0, 4.0, 5.0]);
    }

    #[test]
    fn bad_parameters_are_refused_and_change_nothing() {
        let mut g = instance();
        let before = g.data.clone();
        let e = g
            .set_values(
                "fmi2SetReal",
                BaseType::Real,
                &[(FREQUENCY as u32, 2.0), (AMPLITUDE as u32, -1.0)],
            )
            .unwrap_err();
        assert!(
            matches!(&e, Failure::Error(m) if m.contains("amplitude_scale")),
            "{e:?}"
        );
        assert!(g
            .set_values("fmi2SetInteger", BaseType::Integer, &[(SOURCE as u32, 3.0)])
            .is_err());
        assert!(g
            .set_values("fmi2SetReal", BaseType::Real, &[(ANGLE as u32, 0.1)])
            .is_err());
        assert!(g
            .set_values("fmi2SetBoolean", BaseType::Boolean, &[(0, 1.0)])
            .is_err());
        assert_eq!(g.data, before);
    }

    #[test]
    fn serialized_states_round_trip() {
        let mut g = instance();
        let e = g.experiment();
        (e.start_time, e.stop_time) = (0.1, Some(0.5));
        g.exit_initialization().unwrap();
        g.experiment().state = State::StepComplete;
        g.do_step(0.1, 0.05).unwrap();
        let bytes = g.serialize(&g.save()).unwrap();
        let mut other = instance();
        let saved = other.deserialize(&bytes).unwrap();
        other.restore(&saved).unwrap();
        assert_eq!(other.data, g.data);
        assert_eq!(outputs(&other), outputs(&g));
    }
}
