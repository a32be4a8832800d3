//! The FMI layer every model shares: an [`Instance`] of a [`Model`] holds the
//! lifecycle ([`Experiment`]), the typed value store ([`Values`]) and the
//! model's own state, and does once, for every model, what a call has to
//! check: value references, causality and variability against the state,
//! finiteness, Integer ranges, fmi2DoStep's arguments, outputs that are not
//! finite, FMU states saved by another model. Every operation is all or
//! nothing. `exports` reaches an instance through the object-safe
//! [`Slave`] trait, so one binary serves every model of the registry.

use fmi_description::{BaseType, Causality, VariableKind, VariableSpec};
use swingknee_model::GaitTable;

use crate::lifecycle::{Experiment, Interface};
use crate::model::{EventUpdate, Model, StepEnd, StepNote};
use crate::slave::{error, Counts, Failure, Outcome, Saved, Slave};
use crate::snapshot::{Reader, Writer};
use crate::state::State;
use crate::values::{Scalar, Values};

/// Everything fmi2GetFMUstate saves and fmi2Reset rebuilds.
#[derive(Debug, Clone, PartialEq)]
pub struct Data<M> {
    /// The state machine and the experiment's times.
    pub experiment: Experiment,
    /// Every variable's value.
    pub values: Values,
    /// The model's own state.
    pub model: M,
}

impl<M: Model> Data<M> {
    /// Right after fmi2Instantiate for `interface`.
    pub fn initial(interface: Interface) -> Self {
        let values = Values::start(M::SPEC);
        Self {
            experiment: Experiment::initial(interface),
            model: M::new(&values),
            values,
        }
    }

    /// The serialized form: lifecycle, values, then the model's part.
    pub(crate) fn write(&self, w: &mut Writer) {
        self.experiment.write(w);
        self.values.write(w);
        self.model.write(w);
    }

    /// Reads what [`Data::write`] wrote.
    pub(crate) fn read(r: &mut Reader) -> Result<Self, String> {
        let experiment = Experiment::read(r)?;
        let values = Values::read(M::SPEC, r)?;
        let model = M::read(r, &values, &experiment)?;
        Ok(Self {
            experiment,
            values,
            model,
        })
    }
}

/// An instance of the model `M`.
pub struct Instance<M: Model> {
    /// Built from the resources, never saved.
    fixed: M::Fixed,
    /// The saved-and-restored part.
    data: Data<M>,
}

impl<M: Model> Instance<M> {
    /// A new instance for `interface` with the resources' gait table.
    pub fn new(gait: &GaitTable, interface: Interface) -> Result<Self, String> {
        Ok(Self {
            fixed: M::fixed(gait)?,
            data: Data::initial(interface),
        })
    }

    /// A new instance behind the trait `exports` uses.
    pub fn boxed(gait: &GaitTable, interface: Interface) -> Result<Box<dyn Slave>, String> {
        Ok(Box::new(Self::new(gait, interface)?))
    }

    /// Refuses a function of `interface` on an instance of the other.
    fn require(&self, interface: Interface) -> Outcome {
        self.data
            .experiment
            .require(interface)
            .map_err(Failure::Error)
    }

    /// The experiment a Co-Simulation step from `t` by `h` (checked) runs in:
    /// the master's communication point agrees with the FMU's time to 1e-9,
    /// and the step starts at the master's.
    fn step_from(&self, t: f64, h: f64) -> Outcome<Experiment> {
        self.require(Interface::CoSimulation)?;
        let e = &self.data.experiment;
        e.check_step(t, h).map_err(Failure::Error)?;
        Ok(Experiment { time: t, ..*e })
    }

    /// The saved-and-restored part (for tests of the models).
    pub fn data(&self) -> &Data<M> {
        &self.data
    }

    /// The variable of base type `base` with value reference `vr`.
    fn variable(base: BaseType, vr: u32) -> Option<&'static VariableSpec> {
        match base {
            BaseType::Real => M::real_variable(vr),
            _ => M::SPEC.variable(base, vr),
        }
    }

    /// fmi2Set{Real,Integer,Boolean}: checks every change, then applies them
    /// all, or none when the model refuses the parameters they make.
    fn set<T: Scalar>(&mut self, refs: &[u32], new: &[T]) -> Outcome {
        let d = &mut self.data;
        let touched =
            Values::check(Self::variable, d.experiment.state, refs, new).map_err(Failure::Error)?;
        if touched.parameters {
            let mut values = d.values.clone();
            values.apply(refs, new);
            d.model
                .parameters_changed(&values, &d.experiment)
                .map_err(Failure::Error)?;
            d.values = values;
        } else {
            d.values.apply(refs, new);
        }
        if touched.inputs {
            d.model.invalidate();
        }
        Ok(())
    }

    /// The values of `refs` (base type `T`, read from the store), all or none.
    fn get_stored<T: Scalar + Copy, U: Copy + Default>(
        &self,
        refs: &[u32],
        out: &mut [U],
        convert: fn(T) -> U,
    ) -> Outcome {
        let column = T::column(&self.data.values);
        all_or_nothing(refs, out, |_, r| match column.get(r as usize) {
            Some(&v) => Ok(convert(v)),
            None => error(format!("unknown value reference {r}")),
        })
    }

    /// A model's value, refused when it is not finite; `what` names it in
    /// the message (made only then: this is on every get's path).
    fn finite(&self, spec: &VariableSpec, what: impl Fn() -> String, value: f64) -> Outcome<f64> {
        if value.is_finite() {
            Ok(value)
        } else {
            // The likelier cause: inputs far out of range, or, for a model
            // without inputs, parameters.
            let has_inputs = M::SPEC
                .variables
                .iter()
                .any(|v| v.causality == Causality::Input);
            let suspect = if has_inputs { "inputs" } else { "parameters" };
            error(format!(
                "{} {} = {value} is not finite at t = {} ({suspect} out of range?)",
                what(),
                spec.name,
                self.data.experiment.time
            ))
        }
    }
}

impl<M: Model> Slave for Instance<M> {
    fn experiment(&mut self) -> &mut Experiment {
        &mut self.data.experiment
    }
    fn set_tolerance(&mut self, tolerance: f64) -> Outcome {
        let parameter = M::SPEC.by_name("tolerance").filter(|v| {
            v.causality == Causality::Parameter && matches!(v.kind, VariableKind::Real { .. })
        });
        match parameter {
            Some(v) => self.set(&[v.value_reference], &[tolerance]),
            None => Ok(()),
        }
    }
    fn exit_initialization(&mut self) -> Outcome {
        let d = &mut self.data;
        d.experiment.time = d.experiment.start_time;
        d.model
            .start(&self.fixed, &d.values, &d.experiment)
            .map_err(Failure::Error)?;
        d.experiment.state = d.experiment.initialized();
        Ok(())
    }
    fn reset(&mut self) {
        self.data = Data::initial(self.data.experiment.interface);
    }
    fn get_reals(&self, refs: &[u32], out: &mut [f64]) -> Outcome {
        let d = &self.data;
        all_or_nothing(refs, out, |_, r| {
            let Some(spec) = M::real_variable(r) else {
                return error(format!("unknown value reference {r}"));
            };
            // Outputs and locals (the state derivatives) are the model's;
            // parameters and inputs are the values set.
            if !matches!(spec.causality, Causality::Output | Causality::Local) {
                return Ok(f64::column(&d.values)[r as usize]);
            }
            let v = d
                .model
                .output(&self.fixed, &d.values, &d.experiment, spec)
                .map_err(Failure::Error)?;
            self.finite(spec, || "output".into(), v)
        })
    }
    fn get_integers(&self, refs: &[u32], out: &mut [i32]) -> Outcome {
        self.get_stored::<i32, i32>(refs, out, |v| v)
    }
    fn get_booleans(&self, refs: &[u32], out: &mut [i32]) -> Outcome {
        self.get_stored::<bool, i32>(refs, out, i32::from)
    }
    fn set_reals(&mut self, refs: &[u32], values: &[f64]) -> Outcome {
        self.set(refs, values)
    }
    fn set_integers(&mut self, refs: &[u32], values: &[i32]) -> Outcome {
        self.set(refs, values)
    }
    fn set_booleans(&mut self, refs: &[u32], values: &[bool]) -> Outcome {
        self.set(refs, values)
    }
    fn get_strings(&self, refs: &[u32]) -> Outcome<Vec<String>> {
        let column = String::column(&self.data.values);
        refs.iter()
            .map(|&r| match column.get(r as usize) {
                Some(s) => Ok(s.clone()),
                None => error(format!("unknown value reference {r}")),
            })
            .collect()
    }
    fn set_strings(&mut self, refs: &[u32], values: &[String]) -> Outcome {
        self.set(refs, values)
    }
    fn set_input_derivatives(&mut self, changes: &[(u32, i32, f64)]) -> Outcome {
        self.require(Interface::CoSimulation)?;
        let mut model = self.data.model.clone();
        for &(vr, order, value) in changes {
            let Some(spec) = M::real_variable(vr).filter(|v| v.causality == Causality::Input)
            else {
                return error(format!("value reference {vr} is not a Real input"));
            };
            if !value.is_finite() {
                return error(format!(
                    "derivative {order} of {} = {value} is not finite",
                    spec.name
                ));
            }
            model
                .set_input_derivative(vr, order, value)
                .map_err(Failure::Error)?;
        }
        self.data.model = model;
        Ok(())
    }
    fn get_output_derivatives(&self, refs: &[u32], orders: &[i32], out: &mut [f64]) -> Outcome {
        self.require(Interface::CoSimulation)?;
        let d = &self.data;
        let max = M::SPEC.capabilities.max_output_derivative_order;
        if max == 0 {
            return error("not supported: maxOutputDerivativeOrder is 0");
        }
        all_or_nothing(refs, out, |k, r| {
            let order = orders[k];
            let Some(spec) = M::real_variable(r).filter(|v| v.causality == Causality::Output)
            else {
                return error(format!("value reference {r} is not a Real output"));
            };
            if !(order >= 1 && order as u32 <= max) {
                return error(format!(
                    "order {order} of {} is not available (maxOutputDerivativeOrder is {max})",
                    spec.name
                ));
            }
            let v = d
                .model
                .output_derivative(&self.fixed, &d.values, &d.experiment, spec, order)
                .map_err(Failure::Error)?;
            self.finite(spec, || format!("derivative {order} of"), v)
        })
    }
    fn do_step(&mut self, t: f64, h: f64) -> Outcome<Vec<StepNote>> {
        let experiment = self.step_from(t, h)?;
        let d = &mut self.data;
        let notes = d
            .model
            .step(&self.fixed, &mut d.values, &experiment, h)
            .map_err(|e| Failure::Discard(format!("the step from t = {t} by h = {h}: {e}")))?;
        d.experiment.time = t + h;
        Ok(notes)
    }
    fn event_within(&self, t: f64, h: f64) -> Outcome<Option<f64>> {
        let experiment = self.step_from(t, h)?;
        let d = &self.data;
        let event = d
            .model
            .next_event(&self.fixed, &d.values, &experiment, h)
            .map_err(|e| Failure::Discard(format!("the step from t = {t} by h = {h}: {e}")))?;
        let margin = 1e-9 * t.abs().max(1.0);
        Ok(event.filter(|&te| te > t + margin && te < t + h - margin))
    }
    fn save(&self) -> Saved {
        Saved::of(&self.data)
    }
    fn restore(&mut self, saved: &Saved) -> Outcome {
        let data = saved.get::<Data<M>>()?;
        self.require(data.experiment.interface).map_err(|_| {
            Failure::Error(format!(
                "the FMUstate was saved by a {} instance; this one is {}",
                data.experiment.interface.name(),
                self.data.experiment.interface.name()
            ))
        })?;
        self.data = data.clone();
        Ok(())
    }
    fn serialize(&self, saved: &Saved) -> Outcome<Vec<u8>> {
        let data = saved.get::<Data<M>>()?;
        Ok(crate::snapshot::frame(M::guid(), |w| data.write(w)))
    }
    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        self.directional_derivative_of(unknowns, knowns, seed, out)
    }
    fn counts(&self) -> Counts {
        Counts {
            continuous_states: M::SPEC.states.len(),
            event_indicators: M::SPEC.event_indicators.len(),
        }
    }
    fn set_time(&mut self, t: f64) -> Outcome {
        self.exchange_set_time(t)
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        self.exchange_set_states(x)
    }
    fn get_continuous_states(&self, x: &mut [f64]) -> Outcome {
        self.exchange_states(x)
    }
    fn get_nominals(&self, x: &mut [f64]) -> Outcome {
        self.exchange_nominals(x)
    }
    fn get_derivatives(&self, dx: &mut [f64]) -> Outcome {
        self.exchange_derivatives(dx)
    }
    fn get_event_indicators(&self, z: &mut [f64]) -> Outcome {
        self.exchange_indicators(z)
    }
    fn enter_event_mode(&mut self) -> Outcome {
        self.exchange_enter(State::EventMode)
    }
    fn new_discrete_states(&mut self) -> Outcome<EventUpdate> {
        self.exchange_update()
    }
    fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.exchange_enter(State::ContinuousTimeMode)
    }
    fn completed_integrator_step(&mut self) -> Outcome<StepEnd> {
        self.exchange_completed_step()
    }
    fn saved_experiment(&self, saved: &Saved) -> Outcome<Experiment> {
        Ok(saved.get::<Data<M>>()?.experiment)
    }
    fn deserialize(&self, bytes: &[u8]) -> Outcome<Saved> {
        let data =
            crate::snapshot::unframe(bytes, M::guid(), Data::<M>::read).map_err(Failure::Error)?;
        Ok(Saved::of(&data))
    }
}

/// `out[k] = value(k, refs[k])` for every k, or nothing written when one
/// fails: the values go to a buffer first, on the stack for the usual few
/// (a get is on every communication step's path).
fn all_or_nothing<T: Copy + Default>(
    refs: &[u32],
    out: &mut [T],
    mut value: impl FnMut(usize, u32) -> Outcome<T>,
) -> Outcome {
    let (mut stack, mut heap) = ([T::default(); 16], Vec::new());
    let buffer = if refs.len() <= stack.len() {
        &mut stack[..refs.len()]
    } else {
        heap.resize(refs.len(), T::default());
        &mut heap[..]
    };
    for (k, (slot, &r)) in buffer.iter_mut().zip(refs).enumerate() {
        *slot = value(k, r)?;
    }
    out.copy_from_slice(buffer);
    Ok(())
}

mod derivatives;
mod exchange;
#[cfg(test)]
mod tests;
