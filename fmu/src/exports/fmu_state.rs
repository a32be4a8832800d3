//! Saving, restoring, freeing and (de)serializing FMU states. The bodies are
//! shared with FMI 3.0's functions of the same names (`fmi3/fmu_state.rs`):
//! a state handle is a boxed [`Saved`] in both.

use std::ffi::c_void;

use super::*;

fmi_function! {
    /// Saves the instance's state (into `*state`, reused if not null).
    ///
    /// # Safety
    /// `c` live; `state` valid; `*state` null or from this FMU.
    fn fmi2GetFMUstate(c, state: *mut fmi2FMUstate) under state::ANY_BUT_FATAL => |i| {
        get_state(i, state)
    }
}

fmi_function! {
    /// Restores a saved state.
    ///
    /// # Safety
    /// `c` live; `state` null or from fmi2GetFMUstate of this FMU.
    fn fmi2SetFMUstate(c, state: fmi2FMUstate) under state::ANY_BUT_FATAL => |i| {
        set_state(i, state)
    }
}

fmi_function! {
    /// Frees a saved state and nulls the handle.
    ///
    /// # Safety
    /// `c` live; `state` null or valid, `*state` null or from this FMU.
    fn fmi2FreeFMUstate(c, state: *mut fmi2FMUstate) under state::ANY_BUT_FATAL => |_| {
        free_state(state)
    }
}

fmi_function! {
    /// The size of a saved state's serialized form.
    ///
    /// # Safety
    /// `c` live; `state` from this FMU; `size` valid.
    fn fmi2SerializedFMUstateSize(
        c,
        state: fmi2FMUstate,
        size: *mut usize,
    ) under state::ANY_BUT_FATAL => |i| {
        state_size(i, state, size)
    }
}

fmi_function! {
    /// Serializes a saved state into `bytes` (exactly its size).
    ///
    /// # Safety
    /// `c` live; `state` from this FMU; `bytes` points to `size` bytes.
    fn fmi2SerializeFMUstate(
        c,
        state: fmi2FMUstate,
        bytes: *mut fmi2Byte,
        size: usize,
    ) under state::ANY_BUT_FATAL => |i| {
        serialize(i, state, bytes as *mut u8, size)
    }
}

fmi_function! {
    /// Reads a serialized state into `*state` (reused if not null), checked
    /// field by field.
    ///
    /// # Safety
    /// `c` live; `bytes` points to `size` bytes; `state` valid, `*state` null
    /// or from this FMU.
    fn fmi2DeSerializeFMUstate(
        c,
        bytes: *const fmi2Byte,
        size: usize,
        state: *mut fmi2FMUstate,
    ) under state::ANY_BUT_FATAL => |i| {
        deserialize(i, bytes as *const u8, size, state)
    }
}

/// fmi2GetFMUstate, fmi3GetFMUState.
///
/// # Safety
/// `state` null or valid; `*state` null or a [`Saved`] from this FMU.
pub(super) unsafe fn get_state(i: &mut Instance, state: *mut *mut c_void) -> Outcome<fmi2Status> {
    if state.is_null() {
        return Err(Failure::Error("FMUstate is a null pointer".into()));
    }
    // SAFETY: per the contract.
    unsafe { store(state, i.slave.save()) };
    Ok(OK)
}

/// fmi2SetFMUstate, fmi3SetFMUState.
///
/// # Safety
/// `state` null or a [`Saved`] from this FMU.
pub(super) unsafe fn set_state(i: &mut Instance, state: *mut c_void) -> Outcome<fmi2Status> {
    // SAFETY: per the contract.
    let saved = unsafe { saved(state) }?;
    fits(i, saved)?;
    i.slave.restore(saved)?;
    Ok(OK)
}

/// Refuses a state saved in Co-Simulation's Event Mode for an instance that
/// has no such mode: FMI 2.0, or FMI 3.0 made with eventModeUsed false (a
/// serialized state does not say which standard made it).
fn fits(i: &Instance, saved: &Saved) -> Outcome {
    let e = i.slave.saved_experiment(saved)?;
    if e.interface == Interface::CoSimulation && e.state == State::EventMode && !i.event_mode {
        return Err(Failure::Error(
            "the FMU state was saved in Co-Simulation's Event Mode, which this instance does not have (FMI 2.0, or FMI 3.0 instantiated with eventModeUsed false)".into(),
        ));
    }
    Ok(())
}

/// fmi2FreeFMUstate, fmi3FreeFMUState.
///
/// # Safety
/// `state` null or valid; `*state` null or a [`Saved`] from this FMU.
pub(super) unsafe fn free_state(state: *mut *mut c_void) -> Outcome<fmi2Status> {
    // SAFETY: per the contract; the box came from `store`.
    unsafe {
        if !state.is_null() && !(*state).is_null() {
            drop(Box::from_raw(*state as *mut Saved));
            *state = std::ptr::null_mut();
        }
    }
    Ok(OK)
}

/// fmi2SerializedFMUstateSize, fmi3SerializedFMUStateSize.
///
/// # Safety
/// `state` null or a [`Saved`]; `size` null or valid.
pub(super) unsafe fn state_size(
    i: &mut Instance,
    state: *mut c_void,
    size: *mut usize,
) -> Outcome<fmi2Status> {
    // SAFETY: per the contract.
    let (data, out) = unsafe { (saved(state)?, slice_mut(size, 1, "size")?) };
    out[0] = i.slave.serialize(data)?.len();
    Ok(OK)
}

/// fmi2SerializeFMUstate, fmi3SerializeFMUState.
///
/// # Safety
/// `state` null or a [`Saved`]; `bytes` null or `size` writable bytes.
pub(super) unsafe fn serialize(
    i: &mut Instance,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Outcome<fmi2Status> {
    // SAFETY: per the contract.
    let blob = i.slave.serialize(unsafe { saved(state) }?)?;
    if size != blob.len() {
        return Err(Failure::Error(format!(
            "size = {size} but the state takes {} bytes (the SerializedFMUStateSize function says so)",
            blob.len()
        )));
    }
    // SAFETY: per the contract.
    unsafe { slice_mut(bytes, size, "serializedState") }?.copy_from_slice(&blob);
    Ok(OK)
}

/// fmi2DeSerializeFMUstate, fmi3DeserializeFMUState.
///
/// # Safety
/// `bytes` null or `size` readable bytes; `state` null or valid, `*state`
/// null or a [`Saved`] from this FMU.
pub(super) unsafe fn deserialize(
    i: &mut Instance,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Outcome<fmi2Status> {
    // SAFETY: per the contract.
    let blob = unsafe { slice(bytes, size, "serializedState") }?;
    if state.is_null() {
        return Err(Failure::Error("FMUstate is a null pointer".into()));
    }
    let data = i.slave.deserialize(blob)?;
    fits(i, &data)?;
    // SAFETY: per the contract.
    unsafe { store(state, data) };
    Ok(OK)
}

/// Puts `saved` into `*state`, reusing a saved state there.
///
/// # Safety
/// `state` valid; `*state` null or a [`Saved`] from this FMU.
unsafe fn store(state: *mut *mut c_void, saved: Saved) {
    // SAFETY: per the contract.
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(saved)) as *mut c_void;
        } else {
            *(*state as *mut Saved) = saved;
        }
    }
}

/// The saved state behind a handle.
///
/// # Safety
/// `state` null or a saved state.
unsafe fn saved<'a>(state: *mut c_void) -> Outcome<&'a Saved> {
    if state.is_null() {
        return Err(Failure::Error("FMUstate is a null pointer".into()));
    }
    // SAFETY: per the contract.
    Ok(unsafe { &*(state as *const Saved) })
}
