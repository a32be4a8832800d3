//! Serde mirror of the FMI 2.0 `fmiModelDescription` schema (fmi2ModelDescription.xsd
//! and the files it includes).
//!
//! Field order is element order: quick-xml writes fields in declaration order and the XSD
//! prescribes a sequence (ModelExchange, CoSimulation, UnitDefinitions, TypeDefinitions,
//! LogCategories, DefaultExperiment, VendorAnnotations, ModelVariables, ModelStructure).
//! Attributes are the fields renamed `@name`, as quick-xml's serde support expects, and
//! every optional attribute is an `Option` that is not written when `None`.
//!
//! The mirror covers what this FMU writes plus what a reader of other FMI 2.0 files is
//! likely to want (ModelExchange, Derivatives, String variables, Real/Integer type
//! definitions, source files). Anything else (VendorAnnotations, Annotations, Boolean
//! and String type definitions, unknown attributes) is skipped when parsing: serde
//! ignores unknown fields, and this module never denies them on purpose.

use serde::{Deserialize, Serialize};

use crate::attributes::{Causality, Initial, Variability};
use crate::xsd::opt_double;

/// The root element `<fmiModelDescription>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct FmiModelDescription {
    /// `fmiVersion`: "2.0" for FMI 2.0.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// `modelName`: "Class name of FMU, e.g. A.B.C".
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// `guid`: "Fingerprint of xml-file content to verify that xml-file and C-functions
    /// are compatible to each other".
    #[serde(rename = "@guid")]
    pub guid: String,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `author`.
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    /// `version`: "Version of FMU, e.g., 1.4.1".
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// `copyright`.
    #[serde(
        rename = "@copyright",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub copyright: Option<String>,
    /// `license`.
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    /// `generationTool`.
    #[serde(
        rename = "@generationTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_tool: Option<String>,
    /// `generationDateAndTime` (`xs:dateTime`). This crate never sets it, so that the
    /// generated XML is reproducible.
    #[serde(
        rename = "@generationDateAndTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` (default `flat`).
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<VariableNamingConvention>,
    /// `numberOfEventIndicators` (Model Exchange only; 0 here).
    #[serde(
        rename = "@numberOfEventIndicators",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub number_of_event_indicators: Option<u32>,
    /// `<ModelExchange>`: present if the FMU supports Model Exchange.
    #[serde(
        rename = "ModelExchange",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub model_exchange: Option<ModelExchange>,
    /// `<CoSimulation>`: present if the FMU supports Co-Simulation.
    #[serde(
        rename = "CoSimulation",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub co_simulation: Option<CoSimulation>,
    /// `<UnitDefinitions>`.
    #[serde(
        rename = "UnitDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unit_definitions: Option<UnitDefinitions>,
    /// `<TypeDefinitions>`.
    #[serde(
        rename = "TypeDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub type_definitions: Option<TypeDefinitions>,
    /// `<LogCategories>`.
    #[serde(
        rename = "LogCategories",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub log_categories: Option<LogCategories>,
    /// `<DefaultExperiment>`.
    #[serde(
        rename = "DefaultExperiment",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`: "Ordered list of all variables (first definition has
    /// index = 1)."
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    /// `<ModelStructure>`.
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// `variableNamingConvention`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum VariableNamingConvention {
    /// Any name without carriage return, line feed or tab.
    Flat,
    /// Hierarchical names such as `a.b[3].c` (section 2.2.9).
    Structured,
}

/// `<SourceFiles>` of `<ModelExchange>` or `<CoSimulation>` (source-code FMUs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceFiles {
    /// The `<File>` elements.
    #[serde(rename = "File", default)]
    pub files: Vec<SourceFile>,
}

/// A `<File>` of `<SourceFiles>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceFile {
    /// `name`: path relative to the FMU's `sources` directory.
    #[serde(rename = "@name")]
    pub name: String,
}

/// `<ModelExchange>` and its capability flags.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelExchange {
    /// `modelIdentifier`.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(
        rename = "@needsExecutionTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub needs_execution_tool: Option<bool>,
    /// `completedIntegratorStepNotNeeded`.
    #[serde(
        rename = "@completedIntegratorStepNotNeeded",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub completed_integrator_step_not_needed: Option<bool>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<bool>,
    /// `canGetAndSetFMUstate`.
    #[serde(
        rename = "@canGetAndSetFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUstate`.
    #[serde(
        rename = "@canSerializeFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_serialize_fmu_state: Option<bool>,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<bool>,
    /// `<SourceFiles>`.
    #[serde(
        rename = "SourceFiles",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub source_files: Option<SourceFiles>,
}

/// `<CoSimulation>` and its capability flags (see
/// [`CoSimulationCapabilities`](crate::CoSimulationCapabilities) for their meaning).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoSimulation {
    /// `modelIdentifier`.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(
        rename = "@needsExecutionTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub needs_execution_tool: Option<bool>,
    /// `canHandleVariableCommunicationStepSize`.
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_variable_communication_step_size: Option<bool>,
    /// `canInterpolateInputs`.
    #[serde(
        rename = "@canInterpolateInputs",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_interpolate_inputs: Option<bool>,
    /// `maxOutputDerivativeOrder`.
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub max_output_derivative_order: Option<u32>,
    /// `canRunAsynchronuously` (the standard's spelling).
    #[serde(
        rename = "@canRunAsynchronuously",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_run_asynchronuously: Option<bool>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<bool>,
    /// `canGetAndSetFMUstate`.
    #[serde(
        rename = "@canGetAndSetFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUstate`.
    #[serde(
        rename = "@canSerializeFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_serialize_fmu_state: Option<bool>,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<bool>,
    /// `<SourceFiles>`.
    #[serde(
        rename = "SourceFiles",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub source_files: Option<SourceFiles>,
}

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitDefinitions {
    /// The `<Unit>` elements (at least one).
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// `<Unit>`: "Unit definition (with respect to SI base units) and default display units".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    /// `name`, unique among the units.
    #[serde(rename = "@name")]
    pub name: String,
    /// `<BaseUnit>`.
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    /// The `<DisplayUnit>` elements.
    #[serde(rename = "DisplayUnit", default, skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: "BaseUnit_value = factor*Unit_value + offset". Absent exponents are 0,
/// an absent factor is 1 and an absent offset 0.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BaseUnit {
    /// Exponent of "kg".
    #[serde(rename = "@kg", default, skip_serializing_if = "Option::is_none")]
    pub kg: Option<i32>,
    /// Exponent of "m".
    #[serde(rename = "@m", default, skip_serializing_if = "Option::is_none")]
    pub m: Option<i32>,
    /// Exponent of "s".
    #[serde(rename = "@s", default, skip_serializing_if = "Option::is_none")]
    pub s: Option<i32>,
    /// Exponent of "A".
    #[serde(rename = "@A", default, skip_serializing_if = "Option::is_none")]
    pub a: Option<i32>,
    /// Exponent of "K".
    #[serde(rename = "@K", default, skip_serializing_if = "Option::is_none")]
    pub k: Option<i32>,
    /// Exponent of "mol".
    #[serde(rename = "@mol", default, skip_serializing_if = "Option::is_none")]
    pub mol: Option<i32>,
    /// Exponent of "cd".
    #[serde(rename = "@cd", default, skip_serializing_if = "Option::is_none")]
    pub cd: Option<i32>,
    /// Exponent of "rad".
    #[serde(rename = "@rad", default, skip_serializing_if = "Option::is_none")]
    pub rad: Option<i32>,
    /// `factor`.
    #[serde(
        rename = "@factor",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub factor: Option<f64>,
    /// `offset`.
    #[serde(
        rename = "@offset",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub offset: Option<f64>,
}

/// `<DisplayUnit>`: "DisplayUnit_value = factor*Unit_value + offset".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DisplayUnit {
    /// `name`, unique among the display units of the same unit.
    #[serde(rename = "@name")]
    pub name: String,
    /// `factor` (default 1).
    #[serde(
        rename = "@factor",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub factor: Option<f64>,
    /// `offset` (default 0).
    #[serde(
        rename = "@offset",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub offset: Option<f64>,
}

/// `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TypeDefinitions {
    /// The `<SimpleType>` elements (at least one).
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`: a named set of defaults for variables with `declaredType`. Exactly one
/// of the type elements is present in a valid file; Boolean and String type definitions
/// carry no attributes in FMI 2.0 and are not modelled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    /// `name`: unique among the type definitions and different from all variable names.
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `<Real>` type.
    #[serde(rename = "Real", default, skip_serializing_if = "Option::is_none")]
    pub real: Option<RealType>,
    /// `<Integer>` type.
    #[serde(rename = "Integer", default, skip_serializing_if = "Option::is_none")]
    pub integer: Option<IntegerType>,
    /// `<Enumeration>` type.
    #[serde(
        rename = "Enumeration",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub enumeration: Option<EnumerationType>,
}

/// `<Real>` of a `<SimpleType>` (fmi2RealAttributes).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RealType {
    /// `quantity`, e.g. "Angle".
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `unit`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// `displayUnit`.
    #[serde(
        rename = "@displayUnit",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub display_unit: Option<String>,
    /// `relativeQuantity`.
    #[serde(
        rename = "@relativeQuantity",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub relative_quantity: Option<bool>,
    /// `min`.
    #[serde(
        rename = "@min",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub min: Option<f64>,
    /// `max`.
    #[serde(
        rename = "@max",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub max: Option<f64>,
    /// `nominal`.
    #[serde(
        rename = "@nominal",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub nominal: Option<f64>,
    /// `unbounded`.
    #[serde(
        rename = "@unbounded",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unbounded: Option<bool>,
}

/// `<Integer>` of a `<SimpleType>` (fmi2IntegerAttributes).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct IntegerType {
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
}

/// `<Enumeration>` of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnumerationType {
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// The `<Item>` elements (at least one).
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

/// `<Item>` of an enumeration type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Item {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `value`: "Must be a unique number in the same enumeration".
    #[serde(rename = "@value")]
    pub value: i32,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// `<LogCategories>`: "Log categories available in FMU".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogCategories {
    /// The `<Category>` elements (at least one).
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Category {
    /// `name`: unique among the categories.
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DefaultExperiment {
    /// `startTime`.
    #[serde(
        rename = "@startTime",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub start_time: Option<f64>,
    /// `stopTime`.
    #[serde(
        rename = "@stopTime",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub stop_time: Option<f64>,
    /// `tolerance`.
    #[serde(
        rename = "@tolerance",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub tolerance: Option<f64>,
    /// `stepSize`.
    #[serde(
        rename = "@stepSize",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub step_size: Option<f64>,
}

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelVariables {
    /// The `<ScalarVariable>` elements; the first has index 1.
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// `<ScalarVariable>`. Exactly one of the type elements is present in a valid file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalarVariable {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `valueReference`.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `causality` (default `local`).
    #[serde(
        rename = "@causality",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub causality: Option<Causality>,
    /// `variability` (default `continuous`).
    #[serde(
        rename = "@variability",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variability: Option<Variability>,
    /// `initial` (default derived from causality and variability).
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    /// `canHandleMultipleSetPerTimeInstant` (Model Exchange inputs only).
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// `<Real>`.
    #[serde(rename = "Real", default, skip_serializing_if = "Option::is_none")]
    pub real: Option<RealVariable>,
    /// `<Integer>`.
    #[serde(rename = "Integer", default, skip_serializing_if = "Option::is_none")]
    pub integer: Option<IntegerVariable>,
    /// `<Boolean>`.
    #[serde(rename = "Boolean", default, skip_serializing_if = "Option::is_none")]
    pub boolean: Option<BooleanVariable>,
    /// `<String>`.
    #[serde(rename = "String", default, skip_serializing_if = "Option::is_none")]
    pub string: Option<StringVariable>,
    /// `<Enumeration>`.
    #[serde(
        rename = "Enumeration",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub enumeration: Option<EnumerationVariable>,
}

/// `<Real>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RealVariable {
    /// `declaredType`: name of a `<SimpleType>` providing defaults.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `unit`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// `displayUnit`.
    #[serde(
        rename = "@displayUnit",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub display_unit: Option<String>,
    /// `relativeQuantity`.
    #[serde(
        rename = "@relativeQuantity",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub relative_quantity: Option<bool>,
    /// `min`.
    #[serde(
        rename = "@min",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub min: Option<f64>,
    /// `max`.
    #[serde(
        rename = "@max",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub max: Option<f64>,
    /// `nominal`.
    #[serde(
        rename = "@nominal",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub nominal: Option<f64>,
    /// `unbounded`.
    #[serde(
        rename = "@unbounded",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unbounded: Option<bool>,
    /// `start`: "Value before initialization, if initial=exact or approx."
    #[serde(
        rename = "@start",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub start: Option<f64>,
    /// `derivative`: index of the variable this one is the derivative of.
    #[serde(
        rename = "@derivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivative: Option<u32>,
    /// `reinit` (Model Exchange states only).
    #[serde(rename = "@reinit", default, skip_serializing_if = "Option::is_none")]
    pub reinit: Option<bool>,
}

/// `<Integer>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct IntegerVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<Boolean>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BooleanVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// `<String>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StringVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// `<Enumeration>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnumerationVariable {
    /// `declaredType` (required): the enumeration type.
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`: the value of an item.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<ModelStructure>`: "Ordered lists of outputs, exposed state derivatives, and the
/// initial unknowns. Optionally, the functional dependency of these variables can be
/// defined."
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    /// `<Outputs>`: "Exactly all variables with causality=output must be in this list."
    #[serde(rename = "Outputs", default, skip_serializing_if = "Option::is_none")]
    pub outputs: Option<UnknownList>,
    /// `<Derivatives>`: exposed state derivatives (none in this Co-Simulation FMU).
    #[serde(
        rename = "Derivatives",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivatives: Option<UnknownList>,
    /// `<InitialUnknowns>`: the unknowns of Initialization Mode, ordered by index.
    #[serde(
        rename = "InitialUnknowns",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub initial_unknowns: Option<UnknownList>,
}

/// A list of `<Unknown>` elements (`Outputs`, `Derivatives` or `InitialUnknowns`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnknownList {
    /// The `<Unknown>` elements (at least one).
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

/// `<Unknown>`: "Dependency of scalar Unknown from Knowns: Unknown=f(Known_1, Known_2,
/// ...)".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    /// `index`: the 1-based ScalarVariable index of the unknown.
    #[serde(rename = "@index")]
    pub index: u32,
    /// `dependencies` (an `xs:list`): "If not present, it must be assumed that the Unknown
    /// depends on all Knowns. If present as empty list, the Unknown depends on none of
    /// the Knowns. Otherwise the Unknown depends on the Knowns defined by the given
    /// ScalarVariable indices. The indices are ordered according to size, starting with
    /// the smallest index."
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies: Option<Vec<u32>>,
    /// `dependenciesKind`: one entry per entry of `dependencies`; absent means
    /// "dependent" for all.
    #[serde(
        rename = "@dependenciesKind",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies_kind: Option<Vec<DependenciesKind>>,
}

/// One entry of `dependenciesKind`: how a known enters the equation of an unknown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum DependenciesKind {
    /// "no particular structure, f(v)".
    Dependent,
    /// "constant factor, c*v (only for Real variables)".
    Constant,
    /// "fixed factor, p*v (only for Real variables)".
    Fixed,
    /// "tunable factor, p*v (only for Real variables)".
    Tunable,
    /// "discrete factor, d*v (only for Real variables)".
    Discrete,
}
