//! Model Exchange over the same [`Model`] as Co-Simulation: the importer's
//! integrator sets the time and the continuous states and reads the
//! derivatives and event indicators; events are handled in Event Mode
//! (FMI 2.0 chapter 3). What is checked here, once for every model: the
//! interface, the lengths of the state and indicator vectors, finiteness in
//! both directions (a non-finite derivative or indicator is fmi2Discard, so
//! that the integrator can retry with a smaller step), and the mode
//! changes. The state masks are `exports`'.

use crate::lifecycle::Interface;
use crate::model::{EventUpdate, Model, StepEnd};
use crate::slave::{error, Failure, Outcome};
use crate::state::State;

use super::Instance;

impl<M: Model> Instance<M> {
    /// The number of continuous states.
    fn state_count() -> usize {
        M::SPEC.states.len()
    }

    /// Checks that this is an ME instance and that a vector argument called
    /// `what` has the length `expected`.
    fn check_vector(&self, what: &str, given: usize, expected: usize) -> Outcome {
        self.require(Interface::ModelExchange)?;
        if given != expected {
            return error(format!(
                "{what} = {given}, but the model has {expected} (modelDescription.xml)"
            ));
        }
        Ok(())
    }

    pub(super) fn exchange_set_time(&mut self, t: f64) -> Outcome {
        self.require(Interface::ModelExchange)?;
        let d = &mut self.data;
        d.experiment.check_time(t).map_err(Failure::Error)?;
        d.experiment.time = t;
        d.model.invalidate();
        Ok(())
    }

    pub(super) fn exchange_set_states(&mut self, x: &[f64]) -> Outcome {
        self.check_vector("nx", x.len(), Self::state_count())?;
        if let Some((k, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return error(format!(
                "x[{k}] ({}) = {v} is not finite",
                M::SPEC.states[k].state
            ));
        }
        let d = &mut self.data;
        d.model.set_continuous_states(x).map_err(Failure::Error)?;
        d.model.invalidate();
        Ok(())
    }

    pub(super) fn exchange_states(&self, x: &mut [f64]) -> Outcome {
        self.check_vector("nx", x.len(), Self::state_count())?;
        self.data.model.continuous_states(x);
        Ok(())
    }

    pub(super) fn exchange_nominals(&self, x: &mut [f64]) -> Outcome {
        self.check_vector("nx", x.len(), Self::state_count())?;
        M::nominals(x);
        Ok(())
    }

    pub(super) fn exchange_derivatives(&self, dx: &mut [f64]) -> Outcome {
        self.check_vector("nx", dx.len(), Self::state_count())?;
        let d = &self.data;
        let mut buffer = vec![0.0; dx.len()];
        d.model
            .derivatives(&self.fixed, &d.values, &d.experiment, &mut buffer)
            .map_err(Failure::Error)?;
        self.finite_or_discard(&buffer, |k| M::SPEC.states[k].derivative.to_string())?;
        dx.copy_from_slice(&buffer);
        Ok(())
    }

    pub(super) fn exchange_indicators(&self, z: &mut [f64]) -> Outcome {
        self.check_vector("ni", z.len(), M::SPEC.event_indicators.len())?;
        let d = &self.data;
        let mut buffer = vec![0.0; z.len()];
        d.model
            .event_indicators(&self.fixed, &d.values, &d.experiment, &mut buffer)
            .map_err(Failure::Error)?;
        self.finite_or_discard(&buffer, |k| format!("event indicator {k}"))?;
        z.copy_from_slice(&buffer);
        Ok(())
    }

    /// fmi2Discard naming the first value of `values` that is not finite:
    /// the states the integrator tried are out of the model's reach, and a
    /// smaller step may do.
    fn finite_or_discard(&self, values: &[f64], name: impl Fn(usize) -> String) -> Outcome {
        match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            None => Ok(()),
            Some((k, v)) => Err(Failure::Discard(format!(
                "{} = {v} is not finite at t = {} (continuous states out of range?)",
                name(k),
                self.data.experiment.time
            ))),
        }
    }

    /// fmi2EnterEventMode and fmi2EnterContinuousTimeMode.
    pub(super) fn exchange_enter(&mut self, mode: State) -> Outcome {
        self.require(Interface::ModelExchange)?;
        self.data.experiment.state = mode;
        Ok(())
    }

    pub(super) fn exchange_update(&mut self) -> Outcome<EventUpdate> {
        self.require(Interface::ModelExchange)?;
        let d = &mut self.data;
        let update = d
            .model
            .update_discrete_states(&self.fixed, &d.values, &d.experiment)
            .map_err(Failure::Error)?;
        d.model.invalidate();
        Ok(update)
    }

    pub(super) fn exchange_completed_step(&mut self) -> Outcome<StepEnd> {
        self.require(Interface::ModelExchange)?;
        let d = &mut self.data;
        Ok(d.model
            .completed_integrator_step(&self.fixed, &d.values, &d.experiment))
    }
}
