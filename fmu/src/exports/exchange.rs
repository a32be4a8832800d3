//! The 10 functions of the FMI 2.0 Model Exchange API (section 3.2), over
//! the instance's [`crate::slave::Slave`]. The mode changes happen here,
//! after the instance accepted the call.

use super::*;

/// Writes an fmi2Boolean through an out pointer.
fn put(out: &mut fmi2Boolean, value: bool) {
    *out = fmi2Boolean::from(value);
}

fmi_function! {
    /// Sets the time of the continuous-time model.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2SetTime(c, time: fmi2Real) under state::SET_TIME => |i| {
        i.slave.set_time(time)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets the continuous states (in the order of ModelStructure/Derivatives).
    ///
    /// # Safety
    /// `c` live; `x` points to `nx` elements.
    fn fmi2SetContinuousStates(c, x: *const fmi2Real, nx: usize) under state::CONTINUOUS_TIME => |i| {
        i.slave.set_continuous_states(slice(x, nx, "x")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The continuous states.
    ///
    /// # Safety
    /// `c` live; `x` points to `nx` writable elements.
    fn fmi2GetContinuousStates(c, x: *mut fmi2Real, nx: usize) under state::GET_STATES => |i| {
        i.slave.get_continuous_states(slice_mut(x, nx, "x")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The nominal values of the continuous states.
    ///
    /// # Safety
    /// `c` live; `x_nominal` points to `nx` writable elements.
    fn fmi2GetNominalsOfContinuousStates(
        c,
        x_nominal: *mut fmi2Real,
        nx: usize,
    ) under state::GET_NOMINALS => |i| {
        i.slave.get_nominals(slice_mut(x_nominal, nx, "x_nominal")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The states' derivatives at the current time and states.
    ///
    /// # Safety
    /// `c` live; `derivatives` points to `nx` writable elements.
    fn fmi2GetDerivatives(
        c,
        derivatives: *mut fmi2Real,
        nx: usize,
    ) under state::GET_DERIVATIVES => |i| {
        i.slave.get_derivatives(slice_mut(derivatives, nx, "derivatives")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// The event indicators at the current time and states.
    ///
    /// # Safety
    /// `c` live; `event_indicators` points to `ni` writable elements.
    fn fmi2GetEventIndicators(
        c,
        event_indicators: *mut fmi2Real,
        ni: usize,
    ) under state::GET_STATES => |i| {
        i.slave.get_event_indicators(slice_mut(event_indicators, ni, "eventIndicators")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Enters Event Mode (a state, time or step event).
    ///
    /// # Safety
    /// `c` live.
    fn fmi2EnterEventMode(c) under state::ENTER_EVENT_MODE => |i| {
        i.slave.enter_event_mode()?;
        Ok(OK)
    }
}

fmi_function! {
    /// Updates the discrete states at an event; fills `event_info`.
    ///
    /// # Safety
    /// `c` live; `event_info` valid.
    fn fmi2NewDiscreteStates(c, event_info: *mut fmi2EventInfo) under state::EVENT => |i| {
        let info = slice_mut(event_info, 1, "fmi2EventInfo")?;
        let update = i.slave.new_discrete_states()?;
        for note in update.notes {
            log_note(i, "fmi2NewDiscreteStates", note);
        }
        info[0] = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: fmi2Boolean::from(update.continuous_states_changed),
            nextEventTimeDefined: fmi2Boolean::from(update.next_event_time.is_some()),
            nextEventTime: update.next_event_time.unwrap_or(0.0),
        };
        Ok(OK)
    }
}

fmi_function! {
    /// Leaves Event Mode for Continuous-Time Mode.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2EnterContinuousTimeMode(c) under state::EVENT => |i| {
        i.slave.enter_continuous_time_mode()?;
        Ok(OK)
    }
}

fmi_function! {
    /// The importer's integrator completed a step: a step event is asked for
    /// when the model needs one (SwingKnee: the knee crossed the stop without
    /// the importer locating it); the simulation is never asked to end.
    ///
    /// # Safety
    /// `c` live; `enter_event_mode` and `terminate_simulation` valid.
    fn fmi2CompletedIntegratorStep(
        c,
        _no_set_fmu_state_prior: fmi2Boolean,
        enter_event_mode: *mut fmi2Boolean,
        terminate_simulation: *mut fmi2Boolean,
    ) under state::CONTINUOUS_TIME => |i| {
        let event = slice_mut(enter_event_mode, 1, "enterEventMode")?;
        let terminate = slice_mut(terminate_simulation, 1, "terminateSimulation")?;
        let end = i.slave.completed_integrator_step()?;
        for note in end.notes {
            log_note(i, "fmi2CompletedIntegratorStep", note);
        }
        put(&mut event[0], end.enter_event_mode);
        put(&mut terminate[0], false);
        Ok(OK)
    }
}
