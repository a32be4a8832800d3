//! Co-Simulation's step and output derivatives, and the directional
//! derivative of both interfaces.

use super::*;

fmi_function! {
    /// One communication step, which ends early at the model's next event when
    /// the importer allowed early return (`earlyReturn` true,
    /// `lastSuccessfulTime` the event's time; the importer continues from
    /// there). An importer that gave an intermediateUpdate callback is told of
    /// the event (at its time, an internal step finished there) and decides. It needs no event handling (no Event Mode) and never asks to
    /// terminate; `lastSuccessfulTime` is the step's end, or its start when the
    /// step is discarded (the instance is then as before the call).
    ///
    /// # Safety
    /// `c` live; the four out-pointers valid for a write.
    fn fmi3DoStep(
        c,
        t: fmi3Float64,
        h: fmi3Float64,
        _no_set_fmu_state_prior: u8,
        event_handling_needed: *mut bool,
        terminate_simulation: *mut bool,
        early_return: *mut bool,
        last_successful_time: *mut fmi3Float64,
    ) under state::DO_STEP => |i| {
        put(event_handling_needed, false, "eventHandlingNeeded")?;
        put(terminate_simulation, false, "terminateSimulation")?;
        put(early_return, false, "earlyReturn")?;
        put(last_successful_time, i.slave.experiment().time, "lastSuccessfulTime")?;
        // The model's event inside the step (SwingKnee: the first full
        // extension), reported to the importer's intermediateUpdate callback
        // if it gave one; the step ends there if early return is allowed and
        // the importer asks for it (without a callback: always).
        let event = if i.early_return || i.intermediate_update.is_some() {
            i.slave.event_within(t, h)?
        } else {
            None
        };
        let stop_at = event.filter(|&te| match i.intermediate_update {
            Some((callback, environment)) => {
                let (mut requested, mut when) = (false, te);
                // The importer may neither get nor set variables during the
                // callback (no variable has intermediateUpdate), so it cannot
                // re-enter this instance.
                callback(environment, te, false, false, true, i.early_return, &mut requested, &mut when);
                i.early_return && requested
            }
            None => i.early_return,
        });
        let notes = i.slave.do_step(t, stop_at.map_or(h, |te| te - t))?;
        let early = stop_at.is_some();
        for note in notes {
            log_note(i, "fmi3DoStep", note);
        }
        put(early_return, early, "earlyReturn")?;
        // With Event Mode, an early return is at an event: handle it there.
        put(event_handling_needed, early && i.event_mode, "eventHandlingNeeded")?;
        put(last_successful_time, i.slave.experiment().time, "lastSuccessfulTime")?;
        Ok(OK)
    }
}

fmi_function! {
    /// The time derivatives of outputs (maxOutputDerivativeOrder of the model
    /// description).
    ///
    /// # Safety
    /// `c` live; `vr` and `orders` point to `nvr` elements, `value` to
    /// `n_values`.
    fn fmi3GetOutputDerivatives(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        orders: *const fmi3Int32,
        value: *mut fmi3Float64,
        n_values: usize,
    ) under state::AFTER_STEP => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::Real, "Float64")?;
        let orders = slice(orders, nvr, "orders")?;
        i.slave.get_output_derivatives(&refs, orders, slice_mut(value, nvr, "values")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// `sensitivity = J seed`, J the partial derivatives of the Float64
    /// unknowns with respect to the Float64 knowns.
    ///
    /// # Safety
    /// `c` live; each array as long as its count.
    fn fmi3GetDirectionalDerivative(
        c,
        unknowns: *const fmi3ValueReference,
        n_unknowns: usize,
        knowns: *const fmi3ValueReference,
        n_knowns: usize,
        seed: *const fmi3Float64,
        n_seed: usize,
        sensitivity: *mut fmi3Float64,
        n_sensitivity: usize,
    ) under state::GET => |i| {
        if n_seed != n_knowns || n_sensitivity != n_unknowns {
            return Err(Failure::Error(format!(
                "nSeed = {n_seed} and nSensitivity = {n_sensitivity} must equal nKnowns = {n_knowns} and nUnknowns = {n_unknowns} (scalars only)"
            )));
        }
        let unknowns = table_refs(slice(unknowns, n_unknowns, "unknowns")?, BaseType::Real, "Float64")?;
        let knowns = table_refs(slice(knowns, n_knowns, "knowns")?, BaseType::Real, "Float64")?;
        let seed = slice(seed, n_seed, "seed")?;
        let out = slice_mut(sensitivity, n_sensitivity, "sensitivity")?;
        i.slave.directional_derivative(&unknowns, &knowns, seed, out)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Co-Simulation with eventModeUsed: from Event Mode back to Step Mode.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3EnterStepMode(c) under state::EVENT => |i| {
        co_simulation_only(i)?;
        event_mode_used(i)?;
        i.slave.experiment().state = State::StepComplete;
        Ok(OK)
    }
}
