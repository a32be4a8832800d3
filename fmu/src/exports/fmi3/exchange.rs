//! FMI 3.0 Model Exchange (and fmi3UpdateDiscreteStates, which Co-Simulation
//! would share if it had Event Mode), over the same instance operations as FMI
//! 2.0's.

use super::*;

/// Refuses a Model Exchange function on a Co-Simulation instance.
fn model_exchange_only(i: &mut Instance) -> Outcome {
    i.slave
        .experiment()
        .require(Interface::ModelExchange)
        .map_err(Failure::Error)
}

fmi_function! {
    /// Sets the independent variable.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3SetTime(c, time: fmi3Float64) under state::SET_TIME => |i| {
        i.slave.set_time(time)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets the continuous states (Continuous-Time Mode).
    ///
    /// # Safety
    /// `c` live; `x` points to `nx` elements.
    fn fmi3SetContinuousStates(c, x: *const fmi3Float64, nx: usize) under state::CONTINUOUS_TIME => |i| {
        i.slave.set_continuous_states(slice(x, nx, "continuousStates")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The continuous states.
    ///
    /// # Safety
    /// `c` live; `x` points to `nx` writable elements.
    fn fmi3GetContinuousStates(c, x: *mut fmi3Float64, nx: usize) under state::GET_STATES => |i| {
        i.slave.get_continuous_states(slice_mut(x, nx, "continuousStates")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The states' nominal values.
    ///
    /// # Safety
    /// `c` live; `x` points to `nx` writable elements.
    fn fmi3GetNominalsOfContinuousStates(c, x: *mut fmi3Float64, nx: usize) under state::GET_STATE_VECTORS3 => |i| {
        i.slave.get_nominals(slice_mut(x, nx, "nominals")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The states' time derivatives (fmi2GetDerivatives).
    ///
    /// # Safety
    /// `c` live; `dx` points to `nx` writable elements.
    fn fmi3GetContinuousStateDerivatives(c, dx: *mut fmi3Float64, nx: usize) under state::GET_STATE_VECTORS3 => |i| {
        i.slave.get_derivatives(slice_mut(dx, nx, "derivatives")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The event indicators (the variables of ModelStructure's
    /// EventIndicator elements, in order).
    ///
    /// # Safety
    /// `c` live; `z` points to `nz` writable elements.
    fn fmi3GetEventIndicators(c, z: *mut fmi3Float64, nz: usize) under state::GET_STATES => |i| {
        i.slave.get_event_indicators(slice_mut(z, nz, "eventIndicators")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The number of event indicators (no structural parameters: always the
    /// model description's).
    ///
    /// # Safety
    /// `c` live; `n` valid for a write.
    fn fmi3GetNumberOfEventIndicators(c, n: *mut usize) under state::ANY_BUT_FATAL => |i| {
        model_exchange_only(i)?;
        put(n, i.slave.counts().event_indicators, "nEventIndicators")?;
        Ok(OK)
    }
}

fmi_function! {
    /// The number of continuous states.
    ///
    /// # Safety
    /// `c` live; `n` valid for a write.
    fn fmi3GetNumberOfContinuousStates(c, n: *mut usize) under state::ANY_BUT_FATAL => |i| {
        model_exchange_only(i)?;
        put(n, i.slave.counts().continuous_states, "nContinuousStates")?;
        Ok(OK)
    }
}

fmi_function! {
    /// The event iteration's step (fmi2NewDiscreteStates): this FMU's one
    /// iteration always settles.
    ///
    /// # Safety
    /// `c` live; the six out-pointers valid for a write.
    fn fmi3UpdateDiscreteStates(
        c,
        discrete_states_need_update: *mut bool,
        terminate_simulation: *mut bool,
        nominals_changed: *mut bool,
        values_changed: *mut bool,
        next_event_time_defined: *mut bool,
        next_event_time: *mut fmi3Float64,
    ) under state::EVENT => |i| {
        for p in [discrete_states_need_update, terminate_simulation, nominals_changed, values_changed, next_event_time_defined] {
            if p.is_null() {
                return Err(Failure::Error("an out-argument is a null pointer".into()));
            }
        }
        if next_event_time.is_null() {
            return Err(Failure::Error("nextEventTime is a null pointer".into()));
        }
        // Co-Simulation's Event Mode has no discrete states to update: the
        // iteration settles at once.
        let update = match i.slave.experiment().interface {
            Interface::ModelExchange => i.slave.new_discrete_states()?,
            Interface::CoSimulation => crate::model::EventUpdate::default(),
        };
        for note in update.notes {
            log_note(i, "fmi3UpdateDiscreteStates", note);
        }
        put(discrete_states_need_update, false, "discreteStatesNeedUpdate")?;
        put(terminate_simulation, false, "terminateSimulation")?;
        put(nominals_changed, false, "nominalsOfContinuousStatesChanged")?;
        put(values_changed, update.continuous_states_changed, "valuesOfContinuousStatesChanged")?;
        put(next_event_time_defined, update.next_event_time.is_some(), "nextEventTimeDefined")?;
        put(next_event_time, update.next_event_time.unwrap_or(0.0), "nextEventTime")?;
        Ok(OK)
    }
}

fmi_function! {
    /// From Event Mode to Continuous-Time Mode.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3EnterContinuousTimeMode(c) under state::EVENT => |i| {
        i.slave.enter_continuous_time_mode()?;
        Ok(OK)
    }
}

fmi_function! {
    /// The importer accepted its integrator step; whether that was a step
    /// event.
    ///
    /// # Safety
    /// `c` live; both out-pointers valid for a write.
    fn fmi3CompletedIntegratorStep(
        c,
        _no_set_fmu_state_prior: u8,
        enter_event_mode: *mut bool,
        terminate_simulation: *mut bool,
    ) under state::CONTINUOUS_TIME => |i| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return Err(Failure::Error("an out-argument is a null pointer".into()));
        }
        let end = i.slave.completed_integrator_step()?;
        for note in end.notes {
            log_note(i, "fmi3CompletedIntegratorStep", note);
        }
        put(enter_event_mode, end.enter_event_mode, "enterEventMode")?;
        put(terminate_simulation, false, "terminateSimulation")?;
        Ok(OK)
    }
}
