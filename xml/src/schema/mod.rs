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

use crate::xsd::opt_double;

mod interfaces;
mod structure;
mod types;
mod units;
mod variables;

pub use interfaces::*;
pub use structure::*;
pub use types::*;
pub use units::*;
pub use variables::*;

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
