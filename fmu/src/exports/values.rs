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
    /// Reads String variables: the pointers written to `value` stay valid
    /// until the next call on this instance (the instance holds the texts).
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements.
    fn fmi2GetString(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2String,
    ) under state::GET => |i| {
        let refs = slice(vr, nvr, "vr")?;
        hand_out_strings(i, refs, slice_mut(value, nvr, "value")?)?;
        Ok(OK)
    }
}

/// The texts of `refs` into `out` as C strings that the instance holds until
/// its next fmi2GetString or fmi3GetString (FMI 2.0 and 3.0 alike).
pub(super) fn hand_out_strings(
    i: &mut Instance,
    refs: &[u32],
    out: &mut [*const c_char],
) -> Outcome {
    let texts = i.slave.get_strings(refs)?;
    // A text with a NUL byte cannot be a C string; FMI texts are C strings,
    // so no setter stores one.
    i.strings = texts
        .into_iter()
        .map(|t| CString::new(t).map_err(|_| Failure::Error("a String holds a NUL byte".into())))
        .collect::<Outcome<_>>()?;
    for (slot, text) in out.iter_mut().zip(&i.strings) {
        *slot = text.as_ptr();
    }
    Ok(())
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
    /// Sets String parameters, all or nothing; the texts must be UTF-8.
    ///
    /// # Safety
    /// `c` live; `vr` and `value` point to `nvr` elements, each text null or
    /// NUL-terminated.
    fn fmi2SetString(
        c,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2String,
    ) under state::SET_DISCRETE => |i| {
        let refs = slice(vr, nvr, "vr")?;
        let texts = texts(slice(value, nvr, "value")?)?;
        i.slave.set_strings(refs, &texts)?;
        Ok(OK)
    }
}

/// The UTF-8 texts behind C string `pointers` (FMI 2.0 and 3.0 alike).
///
/// # Safety
/// Each pointer is null or NUL-terminated.
pub(super) unsafe fn texts(pointers: &[*const c_char]) -> Outcome<Vec<String>> {
    let mut texts = Vec::with_capacity(pointers.len());
    for (k, &p) in pointers.iter().enumerate() {
        if p.is_null() {
            return Err(Failure::Error(format!("value[{k}] is a null pointer")));
        }
        // SAFETY: per the contract, `p` is a NUL-terminated string.
        let text = unsafe { CStr::from_ptr(p) }
            .to_str()
            .map_err(|_| Failure::Error(format!("value[{k}] is not UTF-8")))?;
        texts.push(text.to_owned());
    }
    Ok(texts)
}
