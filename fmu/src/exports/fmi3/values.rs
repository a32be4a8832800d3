//! Reading and writing FMI 3.0 variables by value reference, all or nothing:
//! Float64 (with `time`), Int32, Boolean and String.

use super::*;

fmi_function! {
    /// Reads Float64 variables; `time` (value reference 4000) is the current
    /// time.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`.
    fn fmi3GetFloat64(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *mut fmi3Float64,
        n_values: usize,
    ) under state::GET3 => |i| {
        scalars(nvr, n_values)?;
        let refs = slice(vr, nvr, "valueReferences")?;
        let out = slice_mut(value, nvr, "values")?;
        if !refs.contains(&TIME) {
            i.slave.get_reals(&table_refs(refs, BaseType::Real, "Float64")?, out)?;
            return Ok(OK);
        }
        // `time` among them: the others read, then merged in order.
        let others: Vec<u32> = refs.iter().copied().filter(|&r| r != TIME).collect();
        let mut read = vec![0.0; others.len()];
        i.slave.get_reals(&table_refs(&others, BaseType::Real, "Float64")?, &mut read)?;
        let time = i.slave.experiment().time;
        let mut read = read.into_iter();
        for (slot, &r) in out.iter_mut().zip(refs) {
            *slot = if r == TIME { time } else { read.next().unwrap_or_default() };
        }
        Ok(OK)
    }
}

fmi_function! {
    /// Reads Int32 variables.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`.
    fn fmi3GetInt32(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *mut fmi3Int32,
        n_values: usize,
    ) under state::GET3 => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::Integer, "Int32")?;
        i.slave.get_integers(&refs, slice_mut(value, nvr, "values")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Reads Boolean variables (one byte each).
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`.
    fn fmi3GetBoolean(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *mut u8,
        n_values: usize,
    ) under state::GET3 => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::Boolean, "Boolean")?;
        // Written as bytes 0 and 1: the importer's buffer need not hold valid
        // `bool`s before the call.
        let out = slice_mut(value, nvr, "values")?;
        let mut read = vec![0; nvr];
        i.slave.get_booleans(&refs, &mut read)?;
        for (slot, v) in out.iter_mut().zip(read) {
            *slot = u8::from(v != 0);
        }
        Ok(OK)
    }
}

fmi_function! {
    /// Reads String variables: the pointers stay valid until the next
    /// fmi3GetString (the instance holds the texts).
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`.
    fn fmi3GetString(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *mut fmi3String,
        n_values: usize,
    ) under state::GET3 => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::String, "String")?;
        super::super::values::hand_out_strings(i, &refs, slice_mut(value, nvr, "values")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets Float64 inputs and parameters, all or nothing.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`.
    fn fmi3SetFloat64(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *const fmi3Float64,
        n_values: usize,
    ) under state::SET => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::Real, "Float64")?;
        i.slave.set_reals(&refs, slice(value, nvr, "values")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets Int32 parameters, all or nothing.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`.
    fn fmi3SetInt32(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *const fmi3Int32,
        n_values: usize,
    ) under state::SET_DISCRETE => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::Integer, "Int32")?;
        i.slave.set_integers(&refs, slice(value, nvr, "values")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets Boolean parameters, all or nothing (each byte other than 0 is
    /// true).
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`.
    fn fmi3SetBoolean(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *const u8,
        n_values: usize,
    ) under state::SET_DISCRETE => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::Boolean, "Boolean")?;
        let values: Vec<bool> = slice(value, nvr, "values")?.iter().map(|&b| boolean(b)).collect();
        i.slave.set_booleans(&refs, &values)?;
        Ok(OK)
    }
}

fmi_function! {
    /// Sets String parameters, all or nothing; the texts must be UTF-8.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements, `value` to `n_values`, each
    /// text null or NUL-terminated.
    fn fmi3SetString(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        value: *const fmi3String,
        n_values: usize,
    ) under state::SET_DISCRETE => |i| {
        scalars(nvr, n_values)?;
        let refs = table_refs(slice(vr, nvr, "valueReferences")?, BaseType::String, "String")?;
        let texts = super::super::values::texts(slice(value, nvr, "values")?)?;
        i.slave.set_strings(&refs, &texts)?;
        Ok(OK)
    }
}
