//! Serde mirror of the parts of `fmi3ModelDescription.xsd` (and the files it
//! includes) that a table of this crate defines.
//!
//! As in the FMI 2.0 mirror ([`crate::schema`]), field order is element order and
//! attributes are the fields renamed `@name`. Write-only: this project reads no FMI
//! 3.0 description (importers read them: fmpy's reader checks these files in the
//! tests), and the common attributes are shared through `serde(flatten)`, which
//! quick-xml can write but not read back with typed attributes. FMI 3.0 has no `<ScalarVariable>`: the
//! type element is the variable, so `<ModelVariables>` is a sequence of
//! [`Variable`]s of different element names. Units, log categories and the default
//! experiment have the same XML as in FMI 2.0 and reuse its structs.

use serde::Serialize;

use crate::attributes::{Causality, Initial, Variability};
use crate::schema::{DefaultExperiment, LogCategories, UnitDefinitions, VariableNamingConvention};
use crate::xsd::opt_double;

/// The root element `<fmiModelDescription>` of FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename = "fmiModelDescription")]
pub struct Fmi3ModelDescription {
    /// `fmiVersion`: "3.0".
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// `modelName`.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// `instantiationToken`: "used to check that the XML file is compatible with the
    /// C code of the FMU"; the importer passes it to fmi3Instantiate*.
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: String,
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
    /// `version`.
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// `generationTool`.
    #[serde(
        rename = "@generationTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_tool: Option<String>,
    /// `variableNamingConvention`.
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<VariableNamingConvention>,
    /// `<ModelExchange>`.
    #[serde(
        rename = "ModelExchange",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub model_exchange: Option<ModelExchange3>,
    /// `<CoSimulation>`.
    #[serde(
        rename = "CoSimulation",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub co_simulation: Option<CoSimulation3>,
    /// `<UnitDefinitions>`.
    #[serde(
        rename = "UnitDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unit_definitions: Option<UnitDefinitions>,
    /// `<TypeDefinitions>`: a `<Float64Type>` per unit.
    #[serde(
        rename = "TypeDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub type_definitions: Option<TypeDefinitions3>,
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
    /// `<ModelVariables>`.
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables3,
    /// `<ModelStructure>`.
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure3,
}

/// `<TypeDefinitions>` of FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TypeDefinitions3 {
    /// The `<Float64Type>` elements.
    #[serde(rename = "Float64Type", default)]
    pub float64_types: Vec<Float64Type>,
}

/// `<Float64Type>`: a unit and its display unit, for the variables that declare it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Float64Type {
    /// `name`, what a variable's `declaredType` refers to.
    #[serde(rename = "@name")]
    pub name: String,
    /// `unit`.
    #[serde(rename = "@unit")]
    pub unit: String,
    /// `displayUnit`.
    #[serde(
        rename = "@displayUnit",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub display_unit: Option<String>,
}

/// The attributes every FMI 3.0 interface element has (`fmi3InterfaceType`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Interface3 {
    /// `modelIdentifier`: the name of the shared library.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canGetAndSetFMUState` (note FMI 3.0's spelling, "State").
    #[serde(rename = "@canGetAndSetFMUState")]
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUState`.
    #[serde(rename = "@canSerializeFMUState")]
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivatives`.
    #[serde(rename = "@providesDirectionalDerivatives")]
    pub provides_directional_derivatives: bool,
    /// `providesAdjointDerivatives`.
    #[serde(rename = "@providesAdjointDerivatives")]
    pub provides_adjoint_derivatives: bool,
}

/// `<ModelExchange>` of FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelExchange3 {
    /// The interface's common attributes.
    #[serde(flatten)]
    pub interface: Interface3,
    /// `needsCompletedIntegratorStep`.
    #[serde(rename = "@needsCompletedIntegratorStep")]
    pub needs_completed_integrator_step: bool,
}

/// `<CoSimulation>` of FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoSimulation3 {
    /// The interface's common attributes.
    #[serde(flatten)]
    pub interface: Interface3,
    /// `canHandleVariableCommunicationStepSize`.
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    /// `maxOutputDerivativeOrder`.
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    /// `providesIntermediateUpdate`.
    #[serde(rename = "@providesIntermediateUpdate")]
    pub provides_intermediate_update: bool,
    /// `mightReturnEarlyFromDoStep`.
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    pub might_return_early_from_do_step: bool,
    /// `canReturnEarlyAfterIntermediateUpdate`.
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    pub can_return_early_after_intermediate_update: bool,
    /// `hasEventMode`.
    #[serde(rename = "@hasEventMode")]
    pub has_event_mode: bool,
}

/// `<ModelVariables>`: the variables in order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelVariables3 {
    /// The variables, each its type element.
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// One variable of FMI 3.0: its element name is its type.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Variable {
    /// `<Float64>`.
    Float64(Float64Variable),
    /// `<Int32>`.
    Int32(Int32Variable),
    /// `<Boolean>`.
    Boolean(BooleanVariable3),
    /// `<String>`.
    String(StringVariable3),
}

impl Variable {
    /// The attributes every type element has.
    pub fn common(&self) -> &Common {
        match self {
            Self::Float64(v) => &v.common,
            Self::Int32(v) => &v.common,
            Self::Boolean(v) => &v.common,
            Self::String(v) => &v.common,
        }
    }
}

/// The attributes of `fmi3AbstractVariable` that this crate writes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Common {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `valueReference`: unique over all variables in FMI 3.0.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `causality`.
    #[serde(
        rename = "@causality",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub causality: Option<Causality>,
    /// `variability`.
    #[serde(
        rename = "@variability",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variability: Option<Variability>,
    /// `initial`.
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
}

/// `<Float64>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Float64Variable {
    /// The common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// `declaredType`: the `<Float64Type>` of the variable's unit.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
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
    /// `start`.
    #[serde(
        rename = "@start",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub start: Option<f64>,
    /// `derivative`: the value reference of the state this is the derivative of.
    #[serde(
        rename = "@derivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivative: Option<u32>,
}

/// `<Int32>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Int32Variable {
    /// The common attributes.
    #[serde(flatten)]
    pub common: Common,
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

/// `<Boolean>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BooleanVariable3 {
    /// The common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// `<String>`: its start value is a child element (FMI 3.0 strings may be arrays).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StringVariable3 {
    /// The common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// `<Start value="..."/>`.
    #[serde(rename = "Start", default, skip_serializing_if = "Vec::is_empty")]
    pub start: Vec<StringStart>,
}

/// `<Start>` of a `<String>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StringStart {
    /// `value`.
    #[serde(rename = "@value")]
    pub value: String,
}

/// `<ModelStructure>` of FMI 3.0: the unknowns by value reference.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ModelStructure3 {
    /// `<Output>`: every output, in the order of ModelVariables.
    #[serde(rename = "Output", default, skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<Unknown3>,
    /// `<ContinuousStateDerivative>`: in the order of the state vector.
    #[serde(
        rename = "ContinuousStateDerivative",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub continuous_state_derivatives: Vec<Unknown3>,
    /// `<InitialUnknown>`.
    #[serde(
        rename = "InitialUnknown",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub initial_unknowns: Vec<Unknown3>,
    /// `<EventIndicator>`: in the order of fmi3GetEventIndicators.
    #[serde(
        rename = "EventIndicator",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub event_indicators: Vec<Unknown3>,
}

/// One unknown of `<ModelStructure>` (`fmi3Unknown`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unknown3 {
    /// `valueReference`.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// `dependencies`: the knowns' value references (absent: depends on all).
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_list"
    )]
    pub dependencies: Option<Vec<u32>>,
}

/// An `xs:list` of value references: space-separated (an empty list is `""`).
fn opt_list<S: serde::Serializer>(value: &Option<Vec<u32>>, s: S) -> Result<S::Ok, S::Error> {
    match value {
        Some(list) => {
            let text: Vec<String> = list.iter().map(u32::to_string).collect();
            s.serialize_str(&text.join(" "))
        }
        None => s.serialize_none(),
    }
}
