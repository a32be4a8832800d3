//! [`ModelSpec::validate`]: the FMI 2.0 rules a variable table must satisfy before XML is
//! generated from it.
//!
//! The checks are the standard's, each quoted where it is made; [`SpecError`] says which
//! one failed and for what. The XSD alone would accept many of these mistakes (duplicate
//! names, a parameter without a start value, an output missing from `ModelStructure`),
//! and importers such as fmpy reject them, so they are caught here, at build time of the
//! XML and in the crate's tests, rather than in someone else's simulator.

use std::collections::{HashMap, HashSet};

use thiserror::Error;

use crate::attributes::{BaseType, Causality, Initial, Variability};
use crate::rules;
use crate::table::{ModelSpec, VariableKind, VariableSpec};

/// A way in which a [`ModelSpec`] breaks the FMI 2.0 rules.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpecError {
    /// `modelIdentifier` is "Short class name according to C-syntax", and it names the
    /// shared library.
    #[error("model identifier {0:?} is not a C identifier")]
    InvalidModelIdentifier(&'static str),
    /// `ModelVariables` needs at least one `ScalarVariable` (XSD).
    #[error("the table has no variables; ModelVariables needs at least one")]
    NoVariables,
    /// A name is empty or, against `variableNamingConvention="flat"`, contains a carriage
    /// return, line feed or tab.
    #[error("variable name {0:?} is empty or contains a carriage return, line feed or tab")]
    InvalidName(&'static str),
    /// "name must be unique with respect to all other elements of the ModelVariables list".
    #[error("variable name {0:?} is used more than once")]
    DuplicateName(&'static str),
    /// Two variables of one base type share a value reference. FMI 2.0 allows that only
    /// for aliases, which this table does not support.
    #[error("{base} value reference {value_reference} is used by both {first:?} and {second:?}")]
    DuplicateValueReference {
        /// The base type whose value references collide.
        base: BaseType,
        /// The value reference.
        value_reference: u32,
        /// The first variable with it.
        first: &'static str,
        /// The second variable with it.
        second: &'static str,
    },
    /// The causality/variability combination is excluded by the first table of 2.2.7.
    #[error(
        "variable {name:?}: causality {causality} with variability {variability} is not allowed"
    )]
    IllegalCombination {
        /// The variable.
        name: &'static str,
        /// Its causality.
        causality: Causality,
        /// Its variability.
        variability: Variability,
    },
    /// "Only a variable of type = Real can be continuous."
    #[error("variable {0:?}: only Real variables can be continuous")]
    ContinuousNonReal(&'static str),
    /// The explicit `initial` is not one the second table of 2.2.7 allows for the
    /// variable's causality and variability.
    #[error("variable {name:?}: initial={initial} is not allowed for causality {causality} with variability {variability}")]
    IllegalInitial {
        /// The variable.
        name: &'static str,
        /// The initial given.
        initial: Initial,
        /// Its causality.
        causality: Causality,
        /// Its variability.
        variability: Variability,
    },
    /// "If initial = exact or approx, or causality = input, a start value must be
    /// provided."
    #[error("variable {0:?} needs a start value (initial exact or approx, or causality input)")]
    MissingStart(&'static str),
    /// "If initial = calculated, or causality = independent, it is not allowed to provide
    /// a start value."
    #[error(
        "variable {0:?} must not have a start value (initial calculated, or causality independent)"
    )]
    ForbiddenStart(&'static str),
    /// "At most one ScalarVariable of an FMU can be defined as independent."
    #[error("variables {first:?} and {second:?} are both independent; at most one may be")]
    MultipleIndependent {
        /// The first independent variable.
        first: &'static str,
        /// The second independent variable.
        second: &'static str,
    },
    /// A real number of the table is NaN or infinite. `xs:double` could carry it, but no
    /// start value, bound, unit factor or default experiment setting means anything then
    /// (an absent bound is `None`).
    #[error("{0} is not a finite number")]
    NonFinite(String),
    /// "max >= min required".
    #[error("variable {name:?}: min {min} is greater than max {max}")]
    MinAboveMax {
        /// The variable.
        name: &'static str,
        /// Its min.
        min: f64,
        /// Its max.
        max: f64,
    },
    /// "max >= start >= min required".
    #[error("variable {name:?}: start {start} is outside [min, max]")]
    StartOutOfRange {
        /// The variable.
        name: &'static str,
        /// Its start value.
        start: f64,
    },
    /// Unit "name must be unique with respect to all other elements of the
    /// UnitDefinitions list".
    #[error("unit {0:?} is defined more than once")]
    DuplicateUnit(&'static str),
    /// Display unit "name must be unique with respect to all other names of the
    /// DisplayUnit definitions of the same Unit".
    #[error("unit {unit:?} defines display unit {display_unit:?} more than once")]
    DuplicateDisplayUnit {
        /// The unit.
        unit: &'static str,
        /// The repeated display unit.
        display_unit: &'static str,
    },
    /// A variable's unit is not in `UnitDefinitions`.
    #[error("variable {variable:?} uses unit {unit:?}, which is not defined")]
    UnknownUnit {
        /// The variable.
        variable: &'static str,
        /// The missing unit.
        unit: &'static str,
    },
    /// A display unit is "of unit", so a variable without unit cannot have one.
    #[error("variable {0:?} has a display unit but no unit")]
    DisplayUnitWithoutUnit(&'static str),
    /// A variable's display unit is not defined on its unit.
    #[error("variable {variable:?}: unit {unit:?} has no display unit {display_unit:?}")]
    UnknownDisplayUnit {
        /// The variable.
        variable: &'static str,
        /// Its unit.
        unit: &'static str,
        /// The missing display unit.
        display_unit: &'static str,
    },
    /// SimpleType "name must be unique with respect to all other elements of the
    /// TypeDefinitions list".
    #[error("type {0:?} is defined more than once")]
    DuplicateType(&'static str),
    /// "Furthermore, name of a SimpleType must be different to all names of
    /// ScalarVariable."
    #[error("type name {0:?} is also a variable name")]
    TypeNameIsVariableName(&'static str),
    /// An `<Enumeration>` needs at least one `<Item>` (XSD).
    #[error("enumeration type {0:?} has no items")]
    EmptyEnumeration(&'static str),
    /// Item names and values must be unique within their enumeration ("value: Must be a
    /// unique number in the same enumeration").
    #[error(
        "enumeration type {type_name:?}: item {item:?} repeats the name or value of another item"
    )]
    DuplicateItem {
        /// The enumeration type.
        type_name: &'static str,
        /// The item that repeats.
        item: &'static str,
    },
    /// An enumeration variable's `declaredType` is not in `TypeDefinitions`.
    #[error("variable {variable:?} uses enumeration type {type_name:?}, which is not defined")]
    UnknownEnumerationType {
        /// The variable.
        variable: &'static str,
        /// The missing type.
        type_name: &'static str,
    },
    /// An enumeration variable's start is not the value of one of its type's items.
    #[error("variable {variable:?}: start {start} is not a value of enumeration {type_name:?}")]
    StartNotAnItem {
        /// The variable.
        variable: &'static str,
        /// Its enumeration type.
        type_name: &'static str,
        /// The start value.
        start: i32,
    },
    /// Category "name must be unique with respect to all other elements of the
    /// LogCategories list".
    #[error("log category {0:?} is defined more than once")]
    DuplicateLogCategory(&'static str),
    /// An entry of `output_dependencies` names something that is not an output.
    #[error("output_dependencies has an entry for {0:?}, which is not an output")]
    NotAnOutput(&'static str),
    /// An output has more than one entry in `output_dependencies`.
    #[error("output {0:?} has more than one entry in output_dependencies")]
    DuplicateOutputEntry(&'static str),
    /// An output has no entry in `output_dependencies`: `<Outputs>` must list "exactly all
    /// variables with causality=output", with their dependencies.
    #[error("output {0:?} has no entry in output_dependencies")]
    MissingOutputDependencies(&'static str),
    /// A dependency names no variable.
    #[error("output {output:?} depends on {dependency:?}, which is not a variable")]
    UnknownDependency {
        /// The output.
        output: &'static str,
        /// The unknown name.
        dependency: &'static str,
    },
    /// A dependency is listed twice for one output.
    #[error("output {output:?} lists dependency {dependency:?} more than once")]
    DuplicateDependency {
        /// The output.
        output: &'static str,
        /// The repeated dependency.
        dependency: &'static str,
    },
    /// A dependency is not a known at Communication Points: "The Knowns are inputs,
    /// continuous states and independent variable" (fmi2VariableDependency.xsd), and this
    /// Co-Simulation FMU exposes no continuous states. Parameters are not knowns there.
    #[error("output {output:?} cannot depend on {dependency:?}: only inputs and the independent variable are knowns at Communication Points")]
    IllegalDependency {
        /// The output.
        output: &'static str,
        /// The dependency.
        dependency: &'static str,
    },
}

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
        check_dependencies(self)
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
        VariableKind::Boolean { .. } => Ok(()),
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
        let mut seen = HashSet::new();
        for dependency in *deps {
            let known = spec
                .by_name(dependency)
                .ok_or(SpecError::UnknownDependency { output, dependency })?;
            if !seen.insert(*dependency) {
                return Err(SpecError::DuplicateDependency { output, dependency });
            }
            if !known.is_known_at_communication_points() {
                return Err(SpecError::IllegalDependency { output, dependency });
            }
        }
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
