//! Stepping, its status, and input and output derivatives.

use super::*;

fmi_function! {
    /// Partial derivatives of outputs and state derivatives with respect to
    /// inputs and continuous states, times a seed (both interfaces;
    /// SwingKnee: providesDirectionalDerivative = true).
    ///
    /// # Safety
    /// `c` live; the arrays point to `n_unknown` and `n_known` elements.
    fn fmi2GetDirectionalDerivative(
        c,
        unknown: *const fmi2ValueReference,
        n_unknown: usize,
        known: *const fmi2ValueReference,
        n_known: usize,
        dv_known: *const fmi2Real,
        dv_unknown: *mut fmi2Real,
    ) under state::GET => |i| {
        let unknowns = slice(unknown, n_unknown, "vUnknown_ref")?;
        let knowns = slice(known, n_known, "vKnown_ref")?;
        let seed = slice(dv_known, n_known, "dvKnown")?;
        let out = slice_mut(dv_unknown, n_unknown, "dvUnknown")?;
        i.slave.directional_derivative(unknowns, knowns, seed, out)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Derivatives of the inputs for the next step (SwingKnee: orders 1 and 2;
    /// GaitSource has no inputs).
    ///
    /// # Safety
    /// `c` live; the arrays point to `nvr` elements.
    fn fmi2SetRealInputDerivatives(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        order: *const fmi2Integer,
        value: *const fmi2Real,
    ) under state::SET_INPUT_DERIVATIVES => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let orders = slice(order, nvr, "order")?;
        let values = slice(value, nvr, "value")?;
        let changes: Vec<(u32, i32, f64)> =
            (0..nvr).map(|k| (refs[k], orders[k], values[k])).collect();
        i.slave.set_input_derivatives(&changes)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Time derivatives of outputs at the current communication point
    /// (GaitSource: orders 1 and 2; SwingKnee: none, maxOutputDerivativeOrder = 0).
    ///
    /// # Safety
    /// `c` live.
    fn fmi2GetRealOutputDerivatives(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        order: *const fmi2Integer,
        value: *mut fmi2Real,
    ) under state::AFTER_STEP => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let orders = slice(order, nvr, "order")?;
        let out = slice_mut(value, nvr, "value")?;
        i.slave.get_output_derivatives(refs, orders, out)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Advances from `t` by `h`.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2DoStep(
        c,
        t: fmi2Real,
        h: fmi2Real,
        _no_set_fmu_state_prior: fmi2Boolean,
    ) under state::DO_STEP => |i| {
        for note in i.slave.do_step(t, h)? {
            log_note(i, "fmi2DoStep", note);
        }
        Ok(OK)
    }
}

fmi_function! {
    /// Steps are synchronous: there is never a step to cancel.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2CancelStep(c) under state::CANCEL_STEP => |_| { Ok(OK) }
}

fmi_function! {
    /// fmi2DoStepStatus: always fmi2OK (steps are synchronous).
    ///
    /// # Safety
    /// `c` live; `value` valid.
    fn fmi2GetStatus(
        c,
        kind: fmi2StatusKind,
        value: *mut fmi2Status,
    ) under state::AFTER_STEP => |i| {
        co_simulation_only(i)?;
        if kind != DO_STEP_STATUS {
            return Err(Failure::Discard(format!(
                "status kind {kind} is not available"
            )));
        }
        slice_mut(value, 1, "value")?[0] = OK;
        Ok(OK)
    }
}

fmi_function! {
    /// fmi2LastSuccessfulTime: the current communication point.
    ///
    /// # Safety
    /// `c` live; `value` valid.
    fn fmi2GetRealStatus(
        c,
        kind: fmi2StatusKind,
        value: *mut fmi2Real,
    ) under state::AFTER_STEP => |i| {
        co_simulation_only(i)?;
        if kind != LAST_SUCCESSFUL_TIME {
            return Err(Failure::Discard(format!(
                "status kind {kind} is not available"
            )));
        }
        slice_mut(value, 1, "value")?[0] = i.slave.experiment().time;
        Ok(OK)
    }
}

fmi_function! {
    /// No Integer status is defined.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2GetIntegerStatus(
        c,
        kind: fmi2StatusKind,
        _value: *mut fmi2Integer,
    ) under state::AFTER_STEP => |i| {
        co_simulation_only(i)?;
        Err(Failure::Discard(format!(
            "status kind {kind} is not available"
        )))
    }
}

fmi_function! {
    /// fmi2Terminated: false (the FMU never asks to end the simulation).
    ///
    /// # Safety
    /// `c` live; `value` valid.
    fn fmi2GetBooleanStatus(
        c,
        kind: fmi2StatusKind,
        value: *mut fmi2Boolean,
    ) under state::AFTER_STEP => |i| {
        co_simulation_only(i)?;
        if kind != TERMINATED {
            return Err(Failure::Discard(format!(
                "status kind {kind} is not available"
            )));
        }
        slice_mut(value, 1, "value")?[0] = 0;
        Ok(OK)
    }
}

fmi_function! {
    /// fmi2PendingStatus is never available (no asynchronous steps).
    ///
    /// # Safety
    /// `c` live.
    fn fmi2GetStringStatus(
        c,
        kind: fmi2StatusKind,
        _value: *mut fmi2String,
    ) under state::AFTER_STEP => |i| {
        co_simulation_only(i)?;
        let _ = PENDING_STATUS;
        Err(Failure::Discard(format!(
            "status kind {kind} is not available"
        )))
    }
}
