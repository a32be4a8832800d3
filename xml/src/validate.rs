//! [`ModelSpec::validate`]: the FMI 2.0 rules a variable table must satisfy before XML is
//! generated from it.
//!
//! The checks are the standard's, each quoted where it is made; [`SpecError`] says which
//! one failed and for what. The XSD alone would accept many of these mistakes (duplicate
//! names, a parameter without a start value, an output missing from `ModelStructure`),
//! and importers such as fmpy reject them, so they are caught here, at build time of the
//! XML and in the crate's tests, rather than in someone else's simulator.

use std::collections::{HashMap, HashSet};

use crate::attributes::{BaseType, Causality, Initial, Variability};
use crate::rules;
use crate::spec_error::SpecError;
use crate::table::{ModelSpec, VariableKind, VariableSpec};

impl ModelSpec {
    /// Checks the table against the rules of FMI 2.0 and returns the first violation.
    ///
    /// [`crate::model_description`] calls this first; the FMU's own tests should too, so
    /// that a bad table fails `cargo test` and not an importer.
    pub fn validate(&self) -> Result<(), SpecError> {
        check_model_identifier(self.model_identifier)?;
        check_units(self)?;
        check_types(self)?;
        check_log_categories(self)?;
        check_default_experiment(self)?;
        check_variable_set(self)?;
        for v in self.variables {
            check_variable(self, v)?;
        }
        check_dependencies(self)?;
        check_states(self)?;
        check_event_indicators(self)
    }
}

fn check_model_identifier(id: &'static str) -> Result<(), SpecError> {
    let mut chars = id.chars();
    let head_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if head_ok && chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err(SpecError::InvalidModelIdentifier(id))
    }
}

fn finite(value: Option<f64>, what: impl FnOnce() -> String) -> Result<(), SpecError> {
    match value {
        Some(v) if !v.is_finite() => Err(SpecError::NonFinite(what())),
        _ => Ok(()),
    }
}

fn check_units(spec: &ModelSpec) -> Result<(), SpecError> {
    let mut names = HashSet::new();
    for unit in spec.units {
        if !names.insert(unit.name) {
            return Err(SpecError::DuplicateUnit(unit.name));
        }
        finite(Some(unit.base.factor), || {
            format!("factor of unit {:?}", unit.name)
        })?;
        finite(Some(unit.base.offset), || {
            format!("offset of unit {:?}", unit.name)
        })?;
        let mut display_names = HashSet::new();
        for du in unit.display_units {
            if !display_names.insert(du.name) {
                return Err(SpecError::DuplicateDisplayUnit {
                    unit: unit.name,
                    display_unit: du.name,
                });
            }
            let what =
                |attr: &str| format!("{attr} of display unit {:?} of {:?}", du.name, unit.name);
            finite(Some(du.factor), || what("factor"))?;
            finite(Some(du.offset), || what("offset"))?;
        }
    }
    Ok(())
}

fn check_types(spec: &ModelSpec) -> Result<(), SpecError> {
    let mut names = HashSet::new();
    for ty in spec.enumeration_types {
        if !names.insert(ty.name) {
            return Err(SpecError::DuplicateType(ty.name));
        }
        if spec.by_name(ty.name).is_some() {
            return Err(SpecError::TypeNameIsVariableName(ty.name));
        }
        if ty.items.is_empty() {
            return Err(SpecError::EmptyEnumeration(ty.name));
        }
        let mut item_names = HashSet::new();
        let mut item_values = HashSet::new();
        for item in ty.items {
            if !item_names.insert(item.name) || !item_values.insert(item.value) {
                return Err(SpecError::DuplicateItem {
                    type_name: ty.name,
                    item: item.name,
                });
            }
        }
    }
    Ok(())
}

fn check_log_categories(spec: &ModelSpec) -> Result<(), SpecError> {
    let mut names = HashSet::new();
    match spec
        .log_categories
        .iter()
        .find(|(name, _)| !names.insert(*name))
    {
        Some((name, _)) => Err(SpecError::DuplicateLogCategory(name)),
        None => Ok(()),
    }
}

fn check_default_experiment(spec: &ModelSpec) -> Result<(), SpecError> {
    let de = &spec.default_experiment;
    finite(de.start_time, || "DefaultExperiment startTime".to_owned())?;
    finite(de.stop_time, || "DefaultExperiment stopTime".to_owned())?;
    finite(de.tolerance, || "DefaultExperiment tolerance".to_owned())?;
    finite(de.step_size, || "DefaultExperiment stepSize".to_owned())
}

/// The rules about the set of variables: names, value references, the independent
/// variable.
fn check_variable_set(spec: &ModelSpec) -> Result<(), SpecError> {
    if spec.variables.is_empty() {
        return Err(SpecError::NoVariables);
    }
    let mut names = HashSet::new();
    let mut references: HashMap<(BaseType, u32), &'static str> = HashMap::new();
    let mut independent: Option<&'static str> = None;
    for v in spec.variables {
        if v.name.is_empty() || v.name.contains(['\r', '\n', '\t']) {
            return Err(SpecError::InvalidName(v.name));
        }
        if !names.insert(v.name) {
            return Err(SpecError::DuplicateName(v.name));
        }
        let base = v.kind.base_type();
        if let Some(first) = references.insert((base, v.value_reference), v.name) {
            return Err(SpecError::DuplicateValueReference {
                base,
                value_reference: v.value_reference,
                first,
                second: v.name,
            });
        }
        if v.causality == Causality::Independent {
            if let Some(first) = independent {
                return Err(SpecError::MultipleIndependent {
                    first,
                    second: v.name,
                });
            }
            independent = Some(v.name);
        }
    }
    Ok(())
}

/// The rules about one variable: causality/variability/initial, start, and its type.
fn check_variable(spec: &ModelSpec, v: &VariableSpec) -> Result<(), SpecError> {
    let choice =
        rules::initial_choice(v.causality, v.variability).ok_or(SpecError::IllegalCombination {
            name: v.name,
            causality: v.causality,
            variability: v.variability,
        })?;
    if v.variability == Variability::Continuous && !matches!(v.kind, VariableKind::Real { .. }) {
        return Err(SpecError::ContinuousNonReal(v.name));
    }
    if let Some(initial) = v.initial {
        if !choice.allows(initial) {
            return Err(SpecError::IllegalInitial {
                name: v.name,
                initial,
                causality: v.causality,
                variability: v.variability,
            });
        }
    }
    let initial = v.effective_initial();
    let start_required = matches!(initial, Some(Initial::Exact | Initial::Approx))
        || v.causality == Causality::Input;
    let start_forbidden =
        initial == Some(Initial::Calculated) || v.causality == Causality::Independent;
    if start_required && !v.kind.has_start() {
        return Err(SpecError::MissingStart(v.name));
    }
    if start_forbidden && v.kind.has_start() {
        return Err(SpecError::ForbiddenStart(v.name));
    }
    check_kind(spec, v)
}

/// The rules about a variable's type element.
fn check_kind(spec: &ModelSpec, v: &VariableSpec) -> Result<(), SpecError> {
    match v.kind {
        VariableKind::Real {
            unit,
            display_unit,
            start,
            min,
            max,
        } => {
            finite(start, || format!("start of {:?}", v.name))?;
            finite(min, || format!("min of {:?}", v.name))?;
            finite(max, || format!("max of {:?}", v.name))?;
            check_range(v.name, start, min, max)?;
            check_unit(spec, v.name, unit, display_unit)
        }
        VariableKind::Integer { start, min, max } => check_range(
            v.name,
            start.map(f64::from),
            min.map(f64::from),
            max.map(f64::from),
        ),
        VariableKind::Boolean { .. } | VariableKind::String { .. } => Ok(()),
        VariableKind::Enumeration { type_name, start } => {
            let ty = spec
                .enumeration_type(type_name)
                .ok_or(SpecError::UnknownEnumerationType {
                    variable: v.name,
                    type_name,
                })?;
            match start {
                Some(s) if !ty.items.iter().any(|item| item.value == s) => {
                    Err(SpecError::StartNotAnItem {
                        variable: v.name,
                        type_name,
                        start: s,
                    })
                }
                _ => Ok(()),
            }
        }
    }
}

/// "max >= start >= min required" (and so max >= min).
fn check_range(
    name: &'static str,
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
) -> Result<(), SpecError> {
    if let (Some(min), Some(max)) = (min, max) {
        if min > max {
            return Err(SpecError::MinAboveMax { name, min, max });
        }
    }
    if let Some(start) = start {
        let below = min.is_some_and(|min| start < min);
        let above = max.is_some_and(|max| start > max);
        if below || above {
            return Err(SpecError::StartOutOfRange { name, start });
        }
    }
    Ok(())
}

fn check_unit(
    spec: &ModelSpec,
    variable: &'static str,
    unit: Option<&'static str>,
    display_unit: Option<&'static str>,
) -> Result<(), SpecError> {
    let Some(unit_name) = unit else {
        return match display_unit {
            Some(_) => Err(SpecError::DisplayUnitWithoutUnit(variable)),
            None => Ok(()),
        };
    };
    let unit = spec.unit(unit_name).ok_or(SpecError::UnknownUnit {
        variable,
        unit: unit_name,
    })?;
    match display_unit {
        Some(du) if !unit.display_units.iter().any(|d| d.name == du) => {
            Err(SpecError::UnknownDisplayUnit {
                variable,
                unit: unit_name,
                display_unit: du,
            })
        }
        _ => Ok(()),
    }
}

/// The dependencies of `unknown` (an output or a state derivative): variables, each
/// once, all knowns.
fn check_known_list(
    spec: &ModelSpec,
    unknown: &'static str,
    deps: &'static [&'static str],
) -> Result<(), SpecError> {
    let mut seen = HashSet::new();
    for dependency in deps {
        let output = unknown;
        let known = spec
            .by_name(dependency)
            .ok_or(SpecError::UnknownDependency { output, dependency })?;
        if !seen.insert(*dependency) {
            return Err(SpecError::DuplicateDependency { output, dependency });
        }
        if !spec.is_known(known) {
            return Err(SpecError::IllegalDependency { output, dependency });
        }
    }
    Ok(())
}

/// The rules about the continuous states: "derivative: If present, this variable is
/// the derivative of variable with ScalarVariable index "derivative"" (section 2.2.7),
/// and `Derivatives` lists "all state derivatives" (section 2.2.8). Each state and each
/// derivative is a continuous Real that the model computes (output or local), used once;
/// the derivatives appear in ScalarVariable index order, so that the order of the state
/// vector is the same whichever of the two the importer reads it from.
fn check_states(spec: &ModelSpec) -> Result<(), SpecError> {
    let mut used = HashSet::new();
    let mut last_derivative = 0;
    for s in spec.states {
        let bad = |why| {
            Err(SpecError::BadState {
                state: s.state,
                why,
            })
        };
        for name in [s.state, s.derivative] {
            let Some(v) = spec.by_name(name) else {
                return bad("it or its derivative is not a variable");
            };
            let computed = matches!(v.causality, Causality::Output | Causality::Local);
            if v.kind.base_type() != BaseType::Real
                || v.variability != Variability::Continuous
                || !computed
            {
                return bad("states and derivatives must be continuous Reals with causality output or local");
            }
            if !used.insert(name) {
                return bad("a variable is used twice as a state or a derivative");
            }
        }
        let index = spec.index_of(s.derivative).unwrap_or_default();
        if index <= last_derivative {
            return bad("the derivatives must be in ScalarVariable index order");
        }
        last_derivative = index;
        check_known_list(spec, s.derivative, s.dependencies)?;
    }
    Ok(())
}

/// Event indicators are continuous Reals computed by the model (FMI 3.0's
/// `EventIndicator` "must refer to a variable with variability = continuous"), each
/// named once.
fn check_event_indicators(spec: &ModelSpec) -> Result<(), SpecError> {
    let mut used = HashSet::new();
    for &name in spec.event_indicators {
        let computed = spec.by_name(name).is_some_and(|v| {
            v.kind.base_type() == BaseType::Real
                && v.variability == Variability::Continuous
                && matches!(v.causality, Causality::Output | Causality::Local)
        });
        if !computed || !used.insert(name) {
            return Err(SpecError::BadEventIndicator(name));
        }
    }
    Ok(())
}

/// The rules about `output_dependencies`, from which `ModelStructure` is generated.
fn check_dependencies(spec: &ModelSpec) -> Result<(), SpecError> {
    let mut entries = HashSet::new();
    for (output, deps) in spec.output_dependencies {
        if !spec
            .by_name(output)
            .is_some_and(|v| v.causality == Causality::Output)
        {
            return Err(SpecError::NotAnOutput(output));
        }
        if !entries.insert(*output) {
            return Err(SpecError::DuplicateOutputEntry(output));
        }
        check_known_list(spec, output, deps)?;
    }
    match spec
        .variables
        .iter()
        .find(|v| v.causality == Causality::Output && !entries.contains(v.name))
    {
        Some(v) => Err(SpecError::MissingOutputDependencies(v.name)),
        None => Ok(()),
    }
}
