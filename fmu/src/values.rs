//! The typed value store of an instance: every variable's value, Reals,
//! Integers, Booleans and Strings each in their own column indexed by value reference
//! (a table's references are contiguous from 0 per base type, tested for
//! every model in `registry`), and the checks a set makes, done here once
//! for every model: the reference, the causality and variability against the
//! state (FMI 2.0 section 4.2.4), finiteness and the Integers' declared
//! ranges. What a value means, and its physical range, is the model's
//! business ([`crate::model::Model::parameters_changed`]).

use fmi_description::{BaseType, Causality, ModelSpec, Variability, VariableKind, VariableSpec};

use crate::snapshot::{Reader, Writer};
use crate::state::State;

/// Every variable's value.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    /// Reals, by value reference.
    pub reals: Vec<f64>,
    /// Integers (and selectors), by value reference.
    pub integers: Vec<i32>,
    /// Booleans, by value reference.
    pub booleans: Vec<bool>,
    /// Strings, by value reference.
    pub strings: Vec<String>,
}

/// A value type of FMI 2.0 and its column in [`Values`].
pub trait Scalar: Clone + std::fmt::Display {
    /// Its base type in the table.
    const BASE: BaseType;
    /// Its column.
    fn column(values: &Values) -> &[Self];
    /// Its column, to change.
    fn column_mut(values: &mut Values) -> &mut [Self];
    /// Whether `self` may be the value of `spec`, or why not.
    fn check(&self, spec: &VariableSpec) -> Result<(), String>;
}

impl Scalar for f64 {
    const BASE: BaseType = BaseType::Real;
    fn column(values: &Values) -> &[Self] {
        &values.reals
    }
    fn column_mut(values: &mut Values) -> &mut [Self] {
        &mut values.reals
    }
    /// Finite; an input also within its declared min and max.
    fn check(&self, spec: &VariableSpec) -> Result<(), String> {
        if !self.is_finite() {
            return Err(format!("{} = {self} is not finite", spec.name));
        }
        if let (Causality::Input, VariableKind::Real { min, max, .. }) = (spec.causality, spec.kind)
        {
            let (lo, hi) = (min.unwrap_or(f64::MIN), max.unwrap_or(f64::MAX));
            if !(lo..=hi).contains(self) {
                return Err(format!(
                    "{} = {self} is outside its range [{lo}, {hi}]",
                    spec.name
                ));
            }
        }
        Ok(())
    }
}

impl Scalar for i32 {
    const BASE: BaseType = BaseType::Integer;
    fn column(values: &Values) -> &[Self] {
        &values.integers
    }
    fn column_mut(values: &mut Values) -> &mut [Self] {
        &mut values.integers
    }
    fn check(&self, spec: &VariableSpec) -> Result<(), String> {
        check_integer(spec, *self)
    }
}

impl Scalar for bool {
    const BASE: BaseType = BaseType::Boolean;
    fn column(values: &Values) -> &[Self] {
        &values.booleans
    }
    fn column_mut(values: &mut Values) -> &mut [Self] {
        &mut values.booleans
    }
    fn check(&self, _spec: &VariableSpec) -> Result<(), String> {
        Ok(())
    }
}

impl Scalar for String {
    const BASE: BaseType = BaseType::String;
    fn column(values: &Values) -> &[Self] {
        &values.strings
    }
    fn column_mut(values: &mut Values) -> &mut [Self] {
        &mut values.strings
    }
    /// Any text; a model checks what it means (a file that exists, say).
    fn check(&self, _spec: &VariableSpec) -> Result<(), String> {
        Ok(())
    }
}

/// What a set of changes touched.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Touched {
    /// Some parameter.
    pub parameters: bool,
    /// Some input.
    pub inputs: bool,
}

impl Values {
    /// The table's start values (0 or false where a variable has none).
    pub fn start(model: &ModelSpec) -> Self {
        let count = |base| {
            model
                .variables
                .iter()
                .filter(|v| v.kind.base_type() == base)
                .count()
        };
        let mut values = Self {
            reals: vec![0.0; count(BaseType::Real)],
            integers: vec![0; count(BaseType::Integer)],
            booleans: vec![false; count(BaseType::Boolean)],
            strings: vec![String::new(); count(BaseType::String)],
        };
        for v in model.variables {
            let i = v.value_reference as usize;
            match v.kind {
                VariableKind::Real { start, .. } => values.reals[i] = start.unwrap_or(0.0),
                VariableKind::Integer { start, .. } | VariableKind::Enumeration { start, .. } => {
                    values.integers[i] = start.unwrap_or(0)
                }
                VariableKind::Boolean { start } => values.booleans[i] = start.unwrap_or(false),
                VariableKind::String { start } => {
                    values.strings[i] = start.unwrap_or_default().to_owned()
                }
            }
        }
        values
    }

    /// Checks every change (`new[i]` to `refs[i]`, of base type `T`) against the
    /// variables `lookup` finds by (base type, value reference) and the state
    /// `state`, without applying any: what the changes touch, or the message
    /// naming the first bad one.
    pub fn check<T: Scalar>(
        lookup: impl Fn(BaseType, u32) -> Option<&'static VariableSpec>,
        state: State,
        refs: &[u32],
        new: &[T],
    ) -> Result<Touched, String> {
        let mut touched = Touched::default();
        for (&vr, value) in refs.iter().zip(new) {
            let Some(spec) = lookup(T::BASE, vr) else {
                return Err(format!("unknown value reference {vr}"));
            };
            check_settable(spec, state)?;
            value.check(spec)?;
            touched.parameters |= spec.causality == Causality::Parameter;
            touched.inputs |= spec.causality == Causality::Input;
        }
        Ok(touched)
    }

    /// Applies changes that [`Values::check`] accepted.
    pub fn apply<T: Scalar>(&mut self, refs: &[u32], new: &[T]) {
        let column = T::column_mut(self);
        for (&vr, value) in refs.iter().zip(new) {
            column[vr as usize] = value.clone();
        }
    }

    /// Appends the serialized form: the Reals, the Integers, then the
    /// Booleans with their count if the model has any, then the Strings
    /// likewise (each its UTF-8 bytes with their length).
    pub fn write(&self, w: &mut Writer) {
        w.f64s(&self.reals);
        w.i32s(&self.integers);
        if !self.booleans.is_empty() {
            w.u32(self.booleans.len() as u32);
            self.booleans.iter().for_each(|&v| w.u8(v as u8));
        }
        if !self.strings.is_empty() {
            w.u32(self.strings.len() as u32);
            self.strings.iter().for_each(|s| w.text(s));
        }
    }

    /// Reads what [`Values::write`] wrote for `model`, refusing Integers out
    /// of their declared ranges.
    pub fn read(model: &ModelSpec, r: &mut Reader) -> Result<Self, String> {
        let mut values = Self::start(model);
        r.f64s(&mut values.reals)?;
        r.i32s(&mut values.integers)?;
        for (vr, &v) in values.integers.iter().enumerate() {
            let spec = model
                .variable(BaseType::Integer, vr as u32)
                .ok_or_else(|| format!("unknown Integer value reference {vr}"))?;
            check_integer(spec, v)?;
        }
        if !values.booleans.is_empty() {
            r.expect_count(values.booleans.len())?;
            for v in values.booleans.iter_mut() {
                *v = r.u8()? != 0;
            }
        }
        if !values.strings.is_empty() {
            r.expect_count(values.strings.len())?;
            for v in values.strings.iter_mut() {
                *v = r.text()?;
            }
        }
        Ok(values)
    }
}

/// Whether `spec` may be set in `state` (FMI 2.0 sections 4.2.4 and 3.2.3:
/// inputs and tunable parameters between steps and at events, inputs alone in
/// Continuous-Time Mode, fixed parameters before the end of initialization).
fn check_settable(spec: &VariableSpec, state: State) -> Result<(), String> {
    let ok = match (spec.causality, spec.variability) {
        (Causality::Input, _) => matches!(
            state,
            State::Instantiated
                | State::InitializationMode
                | State::StepComplete
                | State::EventMode
                | State::ContinuousTimeMode
        ),
        (Causality::Parameter, Variability::Tunable) => matches!(
            state,
            State::Instantiated
                | State::InitializationMode
                | State::StepComplete
                | State::EventMode
        ),
        (Causality::Parameter, Variability::Fixed) => {
            matches!(state, State::Instantiated | State::InitializationMode)
        }
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{} ({} {}) cannot be set in state {state:?}",
            spec.name,
            spec.causality.as_str(),
            spec.variability.as_str()
        ))
    }
}

/// Checks that an Integer's value is within its declared min and max.
pub(crate) fn check_integer(spec: &VariableSpec, value: i32) -> Result<(), String> {
    if let VariableKind::Integer { min, max, .. } = spec.kind {
        let (lo, hi) = (min.unwrap_or(i32::MIN), max.unwrap_or(i32::MAX));
        if !(lo..=hi).contains(&value) {
            return Err(format!(
                "{} = {value} is invalid: must be from {lo} to {hi} ({})",
                spec.name, spec.description
            ));
        }
    }
    Ok(())
}
