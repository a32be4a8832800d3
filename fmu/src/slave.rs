//! What a model must do to be served by this FMU layer, and the checks all
//! models share.
//!
//! `exports` owns the C boundary (pointers, the state mask, `catch_unwind`,
//! statuses, logging) and calls a [`Slave`] through a trait object, so one
//! library serves every model in [`crate::models`]: fmi2Instantiate picks the
//! model by the GUID of the modelDescription.xml the master read. No FFI
//! types here.

use std::any::Any;

use swingknee_xml::{BaseType, Causality, ModelSpec, Variability, VariableSpec};

use crate::snapshot::{Reader, Writer};
use crate::state::State;

/// A failed call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// fmi2Discard: the step could not be completed; the instance is
    /// unchanged and may be restored or stepped differently.
    Discard(String),
    /// fmi2Error: the call was refused; nothing was changed by it.
    Error(String),
}

/// Result of an instance operation.
pub type Outcome<T = ()> = Result<T, Failure>;

/// An fmi2Error outcome with `message`.
pub fn error<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure::Error(message.into()))
}

/// A saved FMU state: a copy of whatever the model saves, behind `Any` so
/// that the C layer need not know its type.
pub struct Saved(Box<dyn Any + Send>);

impl Saved {
    /// A copy of `data`.
    pub fn of<T: Clone + Send + 'static>(data: &T) -> Self {
        Saved(Box::new(data.clone()))
    }

    /// The saved data as the model's type, or an error if `self` was saved
    /// by another model.
    pub fn get<T: 'static>(&self, function: &str) -> Outcome<&T> {
        self.0.downcast_ref::<T>().ok_or_else(|| {
            Failure::Error(format!(
                "{function}: the FMUstate was saved by an instance of another model"
            ))
        })
    }

    /// fmi2SerializeFMUstate's bytes: the model's `write` of the data in the
    /// frame of the model whose GUID is `guid`.
    pub fn serialize<T: 'static>(
        &self,
        guid: &str,
        write: fn(&mut Writer, &T),
    ) -> Outcome<Vec<u8>> {
        let data = self.get::<T>("fmi2SerializeFMUstate")?;
        Ok(crate::snapshot::frame(guid, |w| write(w, data)))
    }

    /// fmi2DeSerializeFMUstate: the data the model's `read` finds in the
    /// frame of `bytes`.
    pub fn deserialize<T: Send + 'static>(
        bytes: &[u8],
        guid: &str,
        read: fn(&mut Reader) -> Result<T, String>,
    ) -> Outcome<Self> {
        let data = crate::snapshot::unframe(bytes, guid, read)
            .map_err(|e| Failure::Error(format!("fmi2DeSerializeFMUstate: {e}")))?;
        Ok(Saved(Box::new(data)))
    }
}

/// The FMI state and the experiment's times: what every model keeps besides its
/// own values, saved and restored with them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    /// The state machine.
    pub state: State,
    /// fmi2SetupExperiment's start time, s.
    pub start_time: f64,
    /// fmi2SetupExperiment's stop time, if defined, s.
    pub stop_time: Option<f64>,
    /// The current communication point, s.
    pub time: f64,
}

impl Experiment {
    /// Right after fmi2Instantiate: start time 0, no stop time.
    pub const INITIAL: Self = Self {
        state: State::Instantiated,
        start_time: 0.0,
        stop_time: None,
        time: 0.0,
    };

    /// Checks fmi2DoStep's arguments against the current time and the stop
    /// time.
    pub fn check_step(&self, t: f64, h: f64) -> Outcome {
        if !(h.is_finite() && h > 0.0) {
            return error(format!(
                "fmi2DoStep: communicationStepSize = {h} must be positive and finite"
            ));
        }
        let now = self.time;
        let tolerance = 1e-9 * now.abs().max(1.0);
        if !t.is_finite() || (t - now).abs() > tolerance {
            return error(format!(
                "fmi2DoStep: currentCommunicationPoint = {t} but the FMU is at t = {now}"
            ));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return error(format!(
                    "fmi2DoStep: t + h = {} is past the stop time {stop}",
                    t + h
                ));
            }
        }
        Ok(())
    }

    /// Appends the serialized form (state code, start, time, stop).
    pub fn write(&self, w: &mut Writer) {
        w.u8(self.state as u8);
        w.f64(self.start_time);
        w.f64(self.time);
        w.option(self.stop_time);
    }

    /// Reads what [`Experiment::write`] wrote, refusing what no saved state
    /// can hold: the Fatal state (fmi2GetFMUstate is refused there) and
    /// times that are not finite or out of order.
    pub fn read(r: &mut Reader) -> Result<Self, String> {
        let state = State::from_code(r.u8()?)
            .filter(|s| *s != State::Fatal)
            .ok_or("unknown state code")?;
        let (start_time, time) = (r.f64()?, r.f64()?);
        let stop_time = r.option()?;
        let ordered = start_time.is_finite()
            && time.is_finite()
            && time >= start_time
            && stop_time.is_none_or(|stop| stop.is_finite() && stop >= start_time);
        if !ordered {
            return Err(format!(
                "bad times in the FMU state: start {start_time}, time {time}, stop {stop_time:?}"
            ));
        }
        Ok(Self {
            state,
            start_time,
            time,
            stop_time,
        })
    }
}

/// Something a successful step has to say.
#[derive(Debug, Clone, PartialEq)]
pub enum StepNote {
    /// A model event (category logEvents, when switched on).
    Event(String),
    /// A warning, always logged; the step still returns fmi2OK.
    Warning(String),
}

/// One model instance, as the C functions see it. Every method leaves the
/// instance unchanged when it fails (all-or-nothing), so that the master
/// loses nothing through a bad call.
pub trait Slave: Send {
    /// The state machine and the times (the C layer runs the state machine).
    fn experiment(&mut self) -> &mut Experiment;
    /// fmi2ExitInitializationMode: the simulation starts from the values set.
    fn exit_initialization(&mut self) -> Outcome;
    /// fmi2Reset: back to the values after fmi2Instantiate.
    fn reset(&mut self);
    /// fmi2GetReal: writes the values of `refs` into `out` (same length).
    fn get_reals(&self, refs: &[u32], out: &mut [f64]) -> Outcome;
    /// The value of an Integer variable, None for an unknown reference.
    fn get_integer(&self, value_reference: u32) -> Option<i32>;
    /// The value of a Boolean variable, None for an unknown reference.
    fn get_boolean(&self, value_reference: u32) -> Option<bool>;
    /// fmi2Set{Real,Integer,Boolean}, all or nothing (values as f64).
    fn set_values(&mut self, function: &str, base: BaseType, changes: &[(u32, f64)]) -> Outcome;
    /// fmi2SetRealInputDerivatives: (value reference, order, value).
    fn set_input_derivatives(&mut self, changes: &[(u32, i32, f64)]) -> Outcome;
    /// fmi2GetRealOutputDerivatives: the `orders[i]`-th time derivative of
    /// output `refs[i]` into `out[i]` (all three of one length).
    fn get_output_derivatives(&self, refs: &[u32], orders: &[i32], out: &mut [f64]) -> Outcome;
    /// fmi2DoStep from `t` by `h`; what to log about it (usually nothing).
    fn do_step(&mut self, t: f64, h: f64) -> Outcome<Vec<StepNote>>;
    /// fmi2GetFMUstate.
    fn save(&self) -> Saved;
    /// fmi2SetFMUstate.
    fn restore(&mut self, saved: &Saved) -> Outcome;
    /// fmi2SerializeFMUstate's bytes of a saved state.
    fn serialize(&self, saved: &Saved) -> Outcome<Vec<u8>>;
    /// fmi2DeSerializeFMUstate.
    fn deserialize(&self, bytes: &[u8]) -> Outcome<Saved>;
}

/// The four FMU-state methods of a [`Slave`] whose saved part is its field
/// `data` of type `$data`, serialized by `$write`, read back by `$read`, in
/// the frame of the GUID `$guid()`. Used inside `impl Slave for ...`.
macro_rules! saved_state_methods {
    ($data:ty, $guid:path, $write:path, $read:path) => {
        fn save(&self) -> $crate::slave::Saved {
            $crate::slave::Saved::of(&self.data)
        }
        fn restore(&mut self, saved: &$crate::slave::Saved) -> $crate::slave::Outcome {
            self.data = saved.get::<$data>("fmi2SetFMUstate")?.clone();
            Ok(())
        }
        fn serialize(&self, saved: &$crate::slave::Saved) -> $crate::slave::Outcome<Vec<u8>> {
            saved.serialize($guid(), $write)
        }
        fn deserialize(&self, bytes: &[u8]) -> $crate::slave::Outcome<$crate::slave::Saved> {
            $crate::slave::Saved::deserialize(bytes, $guid(), $read)
        }
    };
}
pub(crate) use saved_state_methods;

/// Whether `spec` may be set in `state` (FMI 2.0 section 4.2.4).
pub fn check_settable(spec: &VariableSpec, state: State, function: &str) -> Outcome {
    let ok = match (spec.causality, spec.variability) {
        (Causality::Input, _) | (Causality::Parameter, Variability::Tunable) => matches!(
            state,
            State::Instantiated | State::InitializationMode | State::StepComplete
        ),
        (Causality::Parameter, Variability::Fixed) => {
            matches!(state, State::Instantiated | State::InitializationMode)
        }
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        error(format!(
            "{function}: {} ({} {}) cannot be set in state {state:?}",
            spec.name,
            spec.causality.as_str(),
            spec.variability.as_str()
        ))
    }
}

/// What a set of changes touched.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Touched {
    /// Some parameter.
    pub parameters: bool,
    /// Some input.
    pub inputs: bool,
}

/// Applies `changes` of base type `base` to the value arrays, checking each
/// reference, the state, finiteness and the Integers' declared ranges; on an
/// error the arrays may be partly changed, so callers apply to a copy.
#[allow(clippy::too_many_arguments)]
pub fn apply_changes(
    model: &ModelSpec,
    real_variable: impl Fn(u32) -> Option<&'static VariableSpec>,
    state: State,
    function: &str,
    base: BaseType,
    changes: &[(u32, f64)],
    reals: &mut [f64],
    integers: &mut [i32],
    booleans: &mut [bool],
) -> Outcome<Touched> {
    let mut touched = Touched::default();
    for &(vr, value) in changes {
        let spec = match base {
            BaseType::Real => real_variable(vr),
            _ => model.variable(base, vr),
        };
        let Some(spec) = spec else {
            return error(format!("{function}: unknown value reference {vr}"));
        };
        check_settable(spec, state, function)?;
        if !value.is_finite() {
            return error(format!("{function}: {} = {value} is not finite", spec.name));
        }
        touched.parameters |= spec.causality == Causality::Parameter;
        touched.inputs |= spec.causality == Causality::Input;
        let i = vr as usize;
        match base {
            BaseType::Real => reals[i] = value,
            BaseType::Integer => {
                let v = value as i32;
                crate::table::check_integer(model, vr, v)
                    .map_err(|m| Failure::Error(format!("{function}: {m}")))?;
                integers[i] = v;
            }
            BaseType::Boolean => booleans[i] = value != 0.0,
        }
    }
    Ok(touched)
}
