//! The FMI 3.0 functions this FMU exports only to refuse (the standard requires
//! every function of the interfaces an FMU supports to be present): the getters
//! and setters of types it has no variable of, clocks and their intervals and
//! shifts, Scheduled Execution's partitions, and what its model description
//! declares it does not provide. Each returns fmi3Error with the reason, in the
//! states where the standard allows the call (an empty getter or setter of a
//! missing type returns fmi3OK: it asks for nothing).

use super::*;

/// A getter or setter of a type the FMU has no variables of: `$state` the mask,
/// `$elem` the value pointer type.
macro_rules! no_variables_of_type {
    ($( $name:ident, $type_name:literal, $state:expr, $elem:ty; )*) => {$(
        fmi_function! {
            #[doc = concat!("Refused unless empty: this FMU has no ", $type_name, " variables.")]
            ///
            /// # Safety
            /// `c` live; `vr` points to `nvr` elements.
            fn $name(
                c,
                vr: *const fmi3ValueReference,
                nvr: usize,
                _value: $elem,
                _n_values: usize,
            ) under $state => |_| {
                match slice(vr, nvr, "valueReferences")?.first() {
                    None => Ok(OK),
                    Some(r) => Err(Failure::Error(format!(
                        concat!("value reference {} is not a ", $type_name, " variable: this FMU has none"),
                        r
                    ))),
                }
            }
        }
    )*};
}

no_variables_of_type! {
    fmi3GetFloat32, "Float32", state::GET, *mut f32;
    fmi3GetInt8, "Int8", state::GET, *mut i8;
    fmi3GetUInt8, "UInt8", state::GET, *mut u8;
    fmi3GetInt16, "Int16", state::GET, *mut i16;
    fmi3GetUInt16, "UInt16", state::GET, *mut u16;
    fmi3GetUInt32, "UInt32", state::GET, *mut u32;
    fmi3GetInt64, "Int64", state::GET, *mut i64;
    fmi3GetUInt64, "UInt64", state::GET, *mut u64;
    fmi3SetFloat32, "Float32", state::SET, *const f32;
    fmi3SetInt8, "Int8", state::SET_DISCRETE, *const i8;
    fmi3SetUInt8, "UInt8", state::SET_DISCRETE, *const u8;
    fmi3SetInt16, "Int16", state::SET_DISCRETE, *const i16;
    fmi3SetUInt16, "UInt16", state::SET_DISCRETE, *const u16;
    fmi3SetUInt32, "UInt32", state::SET_DISCRETE, *const u32;
    fmi3SetInt64, "Int64", state::SET_DISCRETE, *const i64;
    fmi3SetUInt64, "UInt64", state::SET_DISCRETE, *const u64;
}

fmi_function! {
    /// Refused unless empty: this FMU has no Binary variables.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements.
    fn fmi3GetBinary(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        _value_sizes: *mut usize,
        _values: *mut *const fmi3Byte,
        _n_values: usize,
    ) under state::GET => |_| {
        no_binary(slice(vr, nvr, "valueReferences")?)
    }
}

fmi_function! {
    /// Refused unless empty: this FMU has no Binary variables.
    ///
    /// # Safety
    /// `c` live; `vr` points to `nvr` elements.
    fn fmi3SetBinary(
        c,
        vr: *const fmi3ValueReference,
        nvr: usize,
        _value_sizes: *const usize,
        _values: *const *const fmi3Byte,
        _n_values: usize,
    ) under state::SET_DISCRETE => |_| {
        no_binary(slice(vr, nvr, "valueReferences")?)
    }
}

fn no_binary(refs: &[u32]) -> Outcome<fmi3Status> {
    match refs.first() {
        None => Ok(OK),
        Some(r) => Err(Failure::Error(format!(
            "value reference {r} is not a Binary variable: this FMU has none"
        ))),
    }
}

/// Functions about clocks: the FMU has none.
macro_rules! no_clocks {
    ($( $name:ident ( $( $arg:ident: $ty:ty ),* ); )*) => {$(
        fmi_function! {
            /// Refused: this FMU has no clocks.
            ///
            /// # Safety
            /// `c` live.
            fn $name(c $(, $arg: $ty)*) under state::ANY_BUT_FATAL => |_| {
                Err(Failure::Error("this FMU has no clocks".into()))
            }
        }
    )*};
}

no_clocks! {
    fmi3GetClock(_vr: *const fmi3ValueReference, _nvr: usize, _values: *mut bool);
    fmi3SetClock(_vr: *const fmi3ValueReference, _nvr: usize, _values: *const u8);
    fmi3GetIntervalDecimal(_vr: *const fmi3ValueReference, _nvr: usize, _intervals: *mut f64, _qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction(_vr: *const fmi3ValueReference, _nvr: usize, _counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal(_vr: *const fmi3ValueReference, _nvr: usize, _shifts: *mut f64);
    fmi3GetShiftFraction(_vr: *const fmi3ValueReference, _nvr: usize, _counters: *mut u64, _resolutions: *mut u64);
    fmi3SetIntervalDecimal(_vr: *const fmi3ValueReference, _nvr: usize, _intervals: *const f64);
    fmi3SetIntervalFraction(_vr: *const fmi3ValueReference, _nvr: usize, _counters: *const u64, _resolutions: *const u64);
    fmi3SetShiftDecimal(_vr: *const fmi3ValueReference, _nvr: usize, _shifts: *const f64);
    fmi3SetShiftFraction(_vr: *const fmi3ValueReference, _nvr: usize, _counters: *const u64, _resolutions: *const u64);
    fmi3ActivateModelPartition(_clock: fmi3ValueReference, _activation_time: f64);
}

fmi_function! {
    /// Refused: providesEvaluateDiscreteStates is false (this FMU has no
    /// discrete states to evaluate).
    ///
    /// # Safety
    /// `c` live.
    fn fmi3EvaluateDiscreteStates(c) under state::ANY_BUT_FATAL => |_| {
        Err(Failure::Error("not supported: providesEvaluateDiscreteStates is false".into()))
    }
}

fmi_function! {
    /// Refused: providesAdjointDerivatives is false (the directional
    /// derivative gives the same Jacobian, one column at a time).
    ///
    /// # Safety
    /// `c` live.
    fn fmi3GetAdjointDerivative(
        c,
        _unknowns: *const fmi3ValueReference,
        _n_unknowns: usize,
        _knowns: *const fmi3ValueReference,
        _n_knowns: usize,
        _seed: *const f64,
        _n_seed: usize,
        _sensitivity: *mut f64,
        _n_sensitivity: usize,
    ) under state::GET => |_| {
        Err(Failure::Error("not supported: providesAdjointDerivatives is false; use fmi3GetDirectionalDerivative".into()))
    }
}

fmi_function! {
    /// Refused: providesPerElementDependencies is false (the model
    /// description's ModelStructure has the dependencies).
    ///
    /// # Safety
    /// `c` live.
    fn fmi3GetNumberOfVariableDependencies(
        c,
        _vr: fmi3ValueReference,
        _n: *mut usize,
    ) under state::ANY_BUT_FATAL => |_| {
        Err(Failure::Error("not supported: providesPerElementDependencies is false (ModelStructure lists the dependencies)".into()))
    }
}

fmi_function! {
    /// Refused, as fmi3GetNumberOfVariableDependencies.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3GetVariableDependencies(
        c,
        _dependent: fmi3ValueReference,
        _element_indices_of_dependent: *mut usize,
        _independents: *mut fmi3ValueReference,
        _element_indices_of_independents: *mut usize,
        _dependency_kinds: *mut fmi3DependencyKind,
        _n: usize,
    ) under state::ANY_BUT_FATAL => |_| {
        Err(Failure::Error("not supported: providesPerElementDependencies is false (ModelStructure lists the dependencies)".into()))
    }
}
