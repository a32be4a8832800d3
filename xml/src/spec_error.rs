//! [`SpecError`]: each way a variable table can break the FMI 2.0 rules that
//! [`ModelSpec::validate`](crate::ModelSpec::validate) checks, with the standard's words where they apply.

use thiserror::Error;

use crate::attributes::{BaseType, Causality, Initial, Variability};

/// A way in which a [`ModelSpec`](crate::ModelSpec) breaks the FMI 2.0 rules.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpecError {
    /// A terminal without members, named twice, with a member that is no
    /// variable of the table, or with a member name used twice.
    #[error("terminal {0:?}: no members, a second terminal of that name, a member that is not a variable, or a member name used twice")]
    BadTerminal(&'static str),
    /// FMI 3.0 value references are the table's plus an offset per base type
    /// ([`crate::fmi3::value_reference`]), which leaves each type 1000.
    #[error("variable {name:?}: value reference {value_reference} does not fit FMI 3.0's numbering (below 1000 per base type)")]
    Fmi3ValueReference {
        /// The variable.
        name: &'static str,
        /// Its value reference.
        value_reference: u32,
    },
    /// The FMI 3.0 description does not write enumerations (no table here has one).
    #[error("variable {0:?}: enumerations are not written as FMI 3.0")]
    Fmi3Enumeration(&'static str),
    /// An event indicator that is not a continuous Real output or local variable, or
    /// is named twice.
    #[error("event indicator {0:?} is not a continuous Real output or local variable, or is named twice")]
    BadEventIndicator(&'static str),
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
    /// A dependency (of an output or a state derivative) names no variable.
    #[error("{output:?} depends on {dependency:?}, which is not a variable")]
    UnknownDependency {
        /// The output.
        output: &'static str,
        /// The unknown name.
        dependency: &'static str,
    },
    /// A dependency is listed twice for one output or state derivative.
    #[error("{output:?} lists dependency {dependency:?} more than once")]
    DuplicateDependency {
        /// The output.
        output: &'static str,
        /// The repeated dependency.
        dependency: &'static str,
    },
    /// A dependency is not a known: "The Knowns are inputs, continuous states and
    /// independent variable" (fmi2VariableDependency.xsd). Parameters are not knowns
    /// there.
    #[error("{output:?} cannot depend on {dependency:?}: only inputs, continuous states and the independent variable are knowns")]
    IllegalDependency {
        /// The output.
        output: &'static str,
        /// The dependency.
        dependency: &'static str,
    },
    /// A continuous state or its derivative breaks a rule of `ModelStructure/Derivatives`
    /// (section 2.2.8) or of the `derivative` attribute.
    #[error("continuous state {state:?}: {why}")]
    BadState {
        /// The state variable's name.
        state: &'static str,
        /// The rule it breaks.
        why: &'static str,
    },
}
