//! Saving, restoring, freeing and (de)serializing FMU states.

use super::*;

fmi_function! {
    /// Saves the instance's state (into `*state`, reused if not null).
    ///
    /// # Safety
    /// `c` live; `state` valid; `*state` null or from this FMU.
    fn fmi2GetFMUstate(c, state: *mut fmi2FMUstate) under state::ANY_BUT_FATAL => |i| {
        if state.is_null() {
            return Err(Failure::Error(
                "FMUstate is a null pointer".into(),
            ));
        }
        store(state, i.slave.save());
        Ok(OK)
    }
}

/// Puts `saved` into `*state`, reusing a saved state there.
///
/// # Safety
/// `state` valid; `*state` null or a [`Saved`] from this FMU.
unsafe fn store(state: *mut fmi2FMUstate, saved: Saved) {
    // SAFETY: per the contract.
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(saved)) as fmi2FMUstate;
        } else {
            *(*state as *mut Saved) = saved;
        }
    }
}

fmi_function! {
    /// Restores a saved state.
    ///
    /// # Safety
    /// `c` live; `state` null or from fmi2GetFMUstate / fmi2DeSerializeFMUstate.
    fn fmi2SetFMUstate(c, state: fmi2FMUstate) under state::ANY_BUT_FATAL => |i| {
        if state.is_null() {
            return Err(Failure::Error(
                "FMUstate is a null pointer".into(),
            ));
        }
        i.slave.restore(&*(state as *const Saved))?;
        Ok(OK)
    }
}

fmi_function! {
    /// Frees a saved state and nulls the handle.
    ///
    /// # Safety
    /// `c` live; `state` null or valid, `*state` null or a saved state.
    fn fmi2FreeFMUstate(c, state: *mut fmi2FMUstate) under state::ANY_BUT_FATAL => |_| {
        if !state.is_null() && !(*state).is_null() {
            drop(Box::from_raw(*state as *mut Saved));
            *state = std::ptr::null_mut();
        }
        Ok(OK)
    }
}

/// # Safety
/// `state` null or a saved state.
unsafe fn saved<'a>(state: fmi2FMUstate) -> Outcome<&'a Saved> {
    if state.is_null() {
        return Err(Failure::Error("FMUstate is a null pointer".into()));
    }
    // SAFETY: per the contract.
    Ok(unsafe { &*(state as *const Saved) })
}

fmi_function! {
    /// Size of a serialized state.
    ///
    /// # Safety
    /// `c` live; `state` a saved state; `size` valid.
    fn fmi2SerializedFMUstateSize(
        c,
        state: fmi2FMUstate,
        size: *mut usize,
    ) under state::ANY_BUT_FATAL => |i| {
        let data = saved(state)?;
        let out = slice_mut(size, 1, "size")?;
        out[0] = i.slave.serialize(data)?.len();
        Ok(OK)
    }
}

fmi_function! {
    /// Serializes a saved state into `size` bytes.
    ///
    /// # Safety
    /// `c` live; `state` a saved state; `bytes` points to `size` bytes.
    fn fmi2SerializeFMUstate(
        c,
        state: fmi2FMUstate,
        bytes: *mut fmi2Byte,
        size: usize,
    ) under state::ANY_BUT_FATAL => |i| {
        let blob = i.slave.serialize(saved(state)?)?;
        if size != blob.len() {
            return Err(Failure::Error(format!(
                "size = {size} but the state takes {} bytes (fmi2SerializedFMUstateSize)",
                blob.len()
            )));
        }
        let out = slice_mut(
            bytes as *mut u8,
            size,
            "serializedState",
        )?;
        out.copy_from_slice(&blob);
        Ok(OK)
    }
}

fmi_function! {
    /// Reads a serialized state into `*state` (new or reused).
    ///
    /// # Safety
    /// `c` live; `bytes` points to `size` bytes; `state` valid.
    fn fmi2DeSerializeFMUstate(
        c,
        bytes: *const fmi2Byte,
        size: usize,
        state: *mut fmi2FMUstate,
    ) under state::ANY_BUT_FATAL => |i| {
        let blob = slice(
            bytes as *const u8,
            size,
            "serializedState",
        )?;
        if state.is_null() {
            return Err(Failure::Error(
                "FMUstate is a null pointer".into(),
            ));
        }
        store(state, i.slave.deserialize(blob)?);
        Ok(OK)
    }
}
