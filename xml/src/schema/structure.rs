//! `<ModelStructure>`: outputs, derivatives and initial unknowns with their
//! dependencies.

use serde::{Deserialize, Serialize};

/// `<ModelStructure>`: "Ordered lists of outputs, exposed state derivatives, and the
/// initial unknowns. Optionally, the functional dependency of these variables can be
/// defined."
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    /// `<Outputs>`: "Exactly all variables with causality=output must be in this list."
    #[serde(rename = "Outputs", default, skip_serializing_if = "Option::is_none")]
    pub outputs: Option<UnknownList>,
    /// `<Derivatives>`: exposed state derivatives (the continuous states of Model Exchange).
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
