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
        let refs = slice(vr, nvr, "fmi2GetReal: vr")?;
        let out = slice_mut(value, nvr, "fmi2GetReal: value")?;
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
        let refs = slice(vr, nvr, "fmi2GetInteger: vr")?;
        let out = slice_mut(value, nvr, "fmi2GetInteger: value")?;
        let values = read(refs, "fmi2GetInteger", |r| i.slave.get_integer(r))?;
        out.copy_from_slice(&values);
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
        let refs = slice(vr, nvr, "fmi2GetBoolean: vr")?;
        let out = slice_mut(value, nvr, "fmi2GetBoolean: value")?;
        let values = read(refs, "fmi2GetBoolean", |r| {
            i.slave.get_boolean(r).map(fmi2Boolean::from)
        })?;
        out.copy_from_slice(&values);
        Ok(OK)
    }
}

/// The values of `refs`, all or none (an unknown reference is an error).
fn read<T>(
    refs: &[fmi2ValueReference],
    function: &str,
    get: impl Fn(u32) -> Option<T>,
) -> Outcome<Vec<T>> {
    refs.iter()
        .map(|&r| {
            get(r).ok_or_else(|| Failure::Error(format!("{function}: unknown value reference {r}")))
        })
        .collect()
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
        no_strings("fmi2GetString", vr, nvr)
    }
}

/// # Safety
/// `vr` points to `nvr` elements.
unsafe fn no_strings(
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
) -> Outcome<fmi2Status> {
    // SAFETY: per the contract.
    match unsafe { slice(vr, nvr, "vr") }?.first() {
        None => Ok(OK),
        Some(r) => Err(Failure::Error(format!(
            "{function}: unknown value reference {r} (this FMU has no String variables)"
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
        let refs = slice(vr, nvr, "fmi2SetReal: vr")?;
        let values = slice(value, nvr, "fmi2SetReal: value")?;
        let changes: Vec<(u32, f64)> =
            refs.iter().copied().zip(values.iter().copied()).collect();
        i.slave
            .set_values("fmi2SetReal", BaseType::Real, &changes)?;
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
    ) under state::SET => |i| {
        let refs = slice(vr, nvr, "fmi2SetInteger: vr")?;
        let values = slice(value, nvr, "fmi2SetInteger: value")?;
        let changes: Vec<(u32, f64)> = refs
            .iter()
            .zip(values)
            .map(|(&r, &v)| (r, v as f64))
            .collect();
        i.slave
            .set_values("fmi2SetInteger", BaseType::Integer, &changes)?;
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
    ) under state::SET => |i| {
        let refs = slice(vr, nvr, "fmi2SetBoolean: vr")?;
        let values = slice(value, nvr, "fmi2SetBoolean: value")?;
        let changes: Vec<(u32, f64)> = refs
            .iter()
            .zip(values)
            .map(|(&r, &v)| (r, if v != 0 { 1.0 } else { 0.0 }))
            .collect();
        i.slave
            .set_values("fmi2SetBoolean", BaseType::Boolean, &changes)?;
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
    ) under state::SET => |_| {
        no_strings("fmi2SetString", vr, nvr)
    }
}
