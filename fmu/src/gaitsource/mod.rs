//! The GaitSource model: the thigh and hip motion of the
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

use fmi_description::{ModelSpec, VariableSpec};
use swingknee_model::{GaitTable, Scaled, ThighInputs, ThighMotion, ThighRates};

use crate::lifecycle::Experiment;
use crate::model::{Model, StepNote};
use crate::snapshot::{Reader, Writer};
use crate::sources::{Builtin, Sources};
use crate::user_gait::{self, UserGait};
use crate::values::Values;
use variables::{vr, MODEL};

/// The GUID of GaitSource's interface (a hash of its variable table).
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| fmi_description::guid(&MODEL))
}

const AMPLITUDE: usize = vr("amplitude_scale") as usize;
const FREQUENCY: usize = vr("frequency_scale") as usize;
const SOURCE: usize = vr("source") as usize;
const ANGLE: usize = vr("thigh_angle") as usize;
const VELOCITY: usize = vr("thigh_angular_velocity") as usize;
const ACCELERATION: usize = vr("thigh_angular_acceleration") as usize;
const HIP_X: usize = vr("hip_acceleration_x") as usize;
const HIP_Y: usize = vr("hip_acceleration_y") as usize;

/// GaitSource's state: the checked meaning of its parameters (it has no
/// other; the values hold the rest).
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSource {
    source: Builtin,
    amplitude: f64,
    frequency: f64,
    /// The user's gait file, if `gait_file` names one.
    gait: Option<UserGait>,
}

const GAIT_FILE: usize = vr("gait_file") as usize;

impl GaitSource {
    /// The meaning of the values, or a message naming the value out of range;
    /// `gait` is the file read so far (kept if `gait_file` still names it).
    fn from_values(values: &Values, gait: &Option<UserGait>) -> Result<Self, String> {
        let (amplitude, frequency) = (values.reals[AMPLITUDE], values.reals[FREQUENCY]);
        // Scaled::new checks that both factors are positive and finite.
        Scaled::new((), amplitude, frequency).map_err(|e| e.to_string())?;
        let source = match values.integers[SOURCE] {
            1 => Builtin::Winter,
            _ => Builtin::Harmonic,
        };
        Ok(Self {
            source,
            amplitude,
            frequency,
            gait: user_gait::for_value(gait, &values.strings[GAIT_FILE])?,
        })
    }

    /// The motions: the user's gait file's, else the resources'.
    fn sources<'a>(&'a self, fixed: &'a Sources) -> &'a Sources {
        user_gait::sources(&self.gait, fixed)
    }

    /// The motion at time `t`.
    fn at(&self, fixed: &Sources, t: f64) -> ThighInputs {
        self.sources(fixed)
            .motion(self.source, self.amplitude, self.frequency)
            .at(t)
    }
}

impl Model for GaitSource {
    type Fixed = Sources;

    const SPEC: &'static ModelSpec = &MODEL;
    const DOCUMENTATION: Option<&'static str> = Some(include_str!("documentation.html"));
    const TERMINALS: &'static [fmi_description::fmi3::TerminalSpec] = &[crate::table::THIGH_MOTION];
    fn guid() -> &'static str {
        guid()
    }
    fn real_variable(vr: u32) -> Option<&'static VariableSpec> {
        variables::real_variable(vr)
    }
    fn fixed(gait: &GaitTable) -> Result<Sources, String> {
        Sources::new(gait)
    }
    fn new(values: &Values) -> Self {
        Self::from_values(values, &None).expect("the table's start values are valid (tested)")
    }
    fn parameters_changed(&mut self, values: &Values, _: &Experiment) -> Result<(), String> {
        *self = Self::from_values(values, &self.gait)?;
        Ok(())
    }
    fn start(&mut self, sources: &Sources, _: &Values, e: &Experiment) -> Result<(), String> {
        match self.at(sources, e.start_time).first_non_finite() {
            None => Ok(()),
            Some((name, value)) => Err(format!(
                "{name} would be {value} at the start time (parameters out of range?)"
            )),
        }
    }
    fn output(
        &self,
        sources: &Sources,
        _: &Values,
        e: &Experiment,
        spec: &VariableSpec,
    ) -> Result<f64, String> {
        Ok(output(&self.at(sources, e.time), spec.value_reference))
    }
    fn output_derivative(
        &self,
        sources: &Sources,
        _: &Values,
        e: &Experiment,
        spec: &VariableSpec,
        order: i32,
    ) -> Result<f64, String> {
        let rates = self
            .sources(sources)
            .motion(self.source, self.amplitude, self.frequency)
            .rates(e.time);
        Ok(output(&rates[order as usize - 1], spec.value_reference))
    }
    fn step(
        &mut self,
        sources: &Sources,
        _: &mut Values,
        e: &Experiment,
        h: f64,
    ) -> Result<Vec<StepNote>, String> {
        let (t, end) = (e.time, e.time + h);
        // Finite parameters far out of range (amplitude_scale = 1e300) or a
        // time far past the data can overflow the motion: refuse the step
        // rather than hand inf on to the model the outputs feed.
        if let Some((name, value)) = self.at(sources, end).first_non_finite() {
            return Err(format!(
                "{name} would be {value} at t = {end} (parameters out of range?)"
            ));
        }
        Ok(self
            .sources(sources)
            .leaves_the_data(self.frequency, t, end)
            .map(StepNote::Warning)
            .into_iter()
            .collect())
    }
    /// The gait file's CRC; the parameters' meaning is read back from the
    /// values.
    fn write(&self, w: &mut Writer) {
        user_gait::write(w, &self.gait);
    }
    fn read(r: &mut Reader, values: &Values, _: &Experiment) -> Result<Self, String> {
        let gait = user_gait::read(r, &values.strings[GAIT_FILE])?;
        Self::from_values(values, &gait)
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::lifecycle::Interface;
    use crate::slave::{Failure, Slave};
    use crate::state::State;
    use fmi_description::Causality;
    use variables::VARIABLES;

    fn instance() -> Instance<GaitSource> {
        Instance::new(&GaitTable::winter(), Interface::CoSimulation).unwrap()
    }

    fn outputs(g: &Instance<GaitSource>) -> [f64; 5] {
        let mut out = [0.0; 5];
        let refs = [ANGLE, VELOCITY, ACCELERATION, HIP_X, HIP_Y].map(|r| r as u32);
        g.get_reals(&refs, &mut out).unwrap();
        out
    }

    #[test]
    fn outputs_are_the_scaled_motion_at_the_communication_point() {
        let gait = GaitTable::winter();
        let mut g = instance();
        g.set_reals(&[AMPLITUDE as u32, FREQUENCY as u32], &[1.2, 0.9])
            .unwrap();
        g.set_integers(&[SOURCE as u32], &[2]).unwrap();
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
        let before = g.data().clone();
        let e = g
            .set_reals(&[FREQUENCY as u32, AMPLITUDE as u32], &[2.0, -1.0])
            .unwrap_err();
        assert!(
            matches!(&e, Failure::Error(m) if m.contains("amplitude_scale")),
            "{e:?}"
        );
        assert!(g.set_integers(&[SOURCE as u32], &[3]).is_err());
        assert!(g.set_reals(&[ANGLE as u32], &[0.1]).is_err());
        assert!(g.set_booleans(&[0], &[true]).is_err());
        assert_eq!(*g.data(), before);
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
        assert_eq!(other.data(), g.data());
        assert_eq!(outputs(&other), outputs(&g));
    }
}
