//! FMI 3.0's FMU-state functions: FMI 2.0's bodies under FMI 3.0's names
//! (a state saved through either is the same [`crate::slave::Saved`]).

use super::super::fmu_state::{
    deserialize, free_state, get_state, serialize, set_state, state_size,
};
use super::*;

fmi_function! {
    /// Saves the instance's state (into `*state`, reused if not null).
    ///
    /// # Safety
    /// `c` live; `state` valid; `*state` null or from this FMU.
    fn fmi3GetFMUState(c, state: *mut fmi3FMUState) under state::ANY_BUT_FATAL => |i| {
        get_state(i, state)
    }
}

fmi_function! {
    /// Restores a saved state.
    ///
    /// # Safety
    /// `c` live; `state` null or from this FMU.
    fn fmi3SetFMUState(c, state: fmi3FMUState) under state::ANY_BUT_FATAL => |i| {
        set_state(i, state)
    }
}

fmi_function! {
    /// Frees a saved state and nulls the handle.
    ///
    /// # Safety
    /// `c` live; `state` null or valid, `*state` null or from this FMU.
    fn fmi3FreeFMUState(c, state: *mut fmi3FMUState) under state::ANY_BUT_FATAL => |_| {
        free_state(state)
    }
}

fmi_function! {
    /// The size of a saved state's serialized form.
    ///
    /// # Safety
    /// `c` live; `state` from this FMU; `size` valid.
    fn fmi3SerializedFMUStateSize(c, state: fmi3FMUState, size: *mut usize) under state::ANY_BUT_FATAL => |i| {
        state_size(i, state, size)
    }
}

fmi_function! {
    /// Serializes a saved state into `bytes` (exactly its size).
    ///
    /// # Safety
    /// `c` live; `state` from this FMU; `bytes` points to `size` bytes.
    fn fmi3SerializeFMUState(
        c,
        state: fmi3FMUState,
        bytes: *mut fmi3Byte,
        size: usize,
    ) under state::ANY_BUT_FATAL => |i| {
        serialize(i, state, bytes, size)
    }
}

fmi_function! {
    /// Reads a serialized state into `*state` (reused if not null), checked
    /// field by field.
    ///
    /// # Safety
    /// `c` live; `bytes` points to `size` bytes; `state` valid, `*state` null
    /// or from this FMU.
    fn fmi3DeserializeFMUState(
        c,
        bytes: *const fmi3Byte,
        size: usize,
        state: *mut fmi3FMUState,
    ) under state::ANY_BUT_FATAL => |i| {
        deserialize(i, bytes, size, state)
    }
}
