//! Reading and writing variables by value reference, all or nothing.

use super::*;

fmi_function! {
    /// Reads Real variables.
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements.
    fn fmi2GetReal(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Real,
    ) under state::GET => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        i.slave.get_reals(refs, out)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Reads Integer and Enumeration variables.
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements.
    fn fmi2GetInteger(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Integer,
    ) under state::GET => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        i.slave.get_integers(refs, out)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Reads Boolean variables.
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements.
    fn fmi2GetBoolean(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Boolean,
    ) under state::GET => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        i.slave.get_booleans(refs, out)?;
        Ok(OK)
    }
}

fmi_function! {
    /// There are no String variables: any reference is unknown.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements.
    fn fmi2GetString(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        _value: *mut fmi2String,
    ) under state::GET => |_| {
        no_strings(vr, nvr)
    }
}

/// # Safety
/// `vr` points to `nvr` elements.
unsafe fn no_strings(vr: *const fmi2ValueReference, nvr: usize) -> Outcome<fmi2Status> {
    // SAFETY: per the contract.
    match unsafe { slice(vr, nvr, "vr") }?.first() {
        None => Ok(OK),
        Some(r) => Err(Failure::Error(format!(
            "unknown value reference {r} (this FMU has no String variables)"
        ))),
    }
}

fmi_function! {
    /// Sets Real inputs and parameters, all or nothing.
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements.
    fn fmi2SetReal(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Real,
    ) under state::SET => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let values = slice(value, nvr, "value")?;
        i.slave.set_reals(refs, values)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets Integer and Enumeration parameters, all or nothing.
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements.
    fn fmi2SetInteger(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Integer,
    ) under state::SET_DISCRETE => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let values = slice(value, nvr, "value")?;
        i.slave.set_integers(refs, values)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets Boolean parameters, all or nothing.
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements.
    fn fmi2SetBoolean(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Boolean,
    ) under state::SET_DISCRETE => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let values = slice(value, nvr, "value")?;
        let values: Vec<bool> = values.iter().map(|&v| v != 0).collect();
        i.slave.set_booleans(refs, &values)?;
        Ok(OK)
    }
}

fmi_function! {
    /// There are no String variables.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements.
    fn fmi2SetString(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        _value: *const fmi2String,
    ) under state::SET_DISCRETE => |_| {
        no_strings(vr, nvr)
    }
}
