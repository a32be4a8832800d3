//! The variable table: the FMU's whole FMI 2.0 interface as `const`-constructible data.
//!
//! The FMU crate declares one `static` [`ModelSpec`] and uses it twice: to dispatch
//! `fmi2Get*`/`fmi2Set*` calls (by [`BaseType`] and value reference) and, through this
//! crate, to generate `modelDescription.xml` and the GUID. Because both come from the
//! same table, the XML cannot drift from the binary. Everything here is `&'static` data
//! and plain scalars (no `String`, no `Vec`) so that a table can be written as a
//! `static` item.

use crate::attributes::{BaseType, Causality, Initial, Variability};
use crate::rules;

/// The type element of a `ScalarVariable` and its type-specific attributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VariableKind {
    /// `<Real>`: a double-precision value.
    Real {
        /// `unit`: name of a [`UnitSpec`] of [`ModelSpec::units`]. "The variable values of
        /// fmi2SetXXX and fmi2GetXXX are with respect to this unit."
        unit: Option<&'static str>,
        /// `displayUnit`: name of a [`DisplayUnitSpec`] of `unit`, the unit a tool should
        /// show by default. Requires `unit`.
        display_unit: Option<&'static str>,
        /// `start`: "Value before initialization, if initial=exact or approx."
        start: Option<f64>,
        /// `min`: "max >= start >= min required."
        min: Option<f64>,
        /// `max`: "max >= start >= min required."
        max: Option<f64>,
    },
    /// `<Integer>`: a 32-bit signed integer.
    Integer {
        /// `start`: "Value before initialization, if initial=exact or approx."
        start: Option<i32>,
        /// `min`: "max >= start >= min required."
        min: Option<i32>,
        /// `max`: "max >= start >= min required."
        max: Option<i32>,
    },
    /// `<Boolean>`: a boolean.
    Boolean {
        /// `start`: "Value before initialization, if initial=exact or approx."
        start: Option<bool>,
    },
    /// `<String>`: a text (a file name, say).
    String {
        /// `start`: "Value before initialization, if initial=exact or approx."
        start: Option<&'static str>,
    },
    /// `<Enumeration>`: an integer restricted to the items of an enumeration type.
    Enumeration {
        /// `declaredType`: name of an [`EnumerationTypeSpec`] of
        /// [`ModelSpec::enumeration_types`] (required by FMI 2.0 for enumerations).
        type_name: &'static str,
        /// `start`: the value of one of the type's items.
        start: Option<i32>,
    },
}

impl VariableKind {
    /// The base type, i.e. the `fmi2Get*`/`fmi2Set*` family this variable is accessed with.
    pub const fn base_type(&self) -> BaseType {
        match self {
            Self::Real { .. } => BaseType::Real,
            Self::Integer { .. } | Self::Enumeration { .. } => BaseType::Integer,
            Self::Boolean { .. } => BaseType::Boolean,
            Self::String { .. } => BaseType::String,
        }
    }

    /// Whether a `start` value is given.
    pub const fn has_start(&self) -> bool {
        match self {
            Self::Real { start, .. } => start.is_some(),
            Self::Integer { start, .. } | Self::Enumeration { start, .. } => start.is_some(),
            Self::Boolean { start } => start.is_some(),
            Self::String { start } => start.is_some(),
        }
    }

    /// The name of the type element, e.g. `"Enumeration"`.
    pub const fn element_name(&self) -> &'static str {
        match self {
            Self::Real { .. } => "Real",
            Self::Integer { .. } => "Integer",
            Self::Boolean { .. } => "Boolean",
            Self::String { .. } => "String",
            Self::Enumeration { .. } => "Enumeration",
        }
    }
}

/// One `ScalarVariable` of `ModelVariables`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariableSpec {
    /// `name`: unique among all variables. With `variableNamingConvention="flat"` any
    /// Unicode string without carriage return, line feed or tab.
    pub name: &'static str,
    /// `valueReference`: the handle of the variable in `fmi2Get*`/`fmi2Set*` calls; unique
    /// per [`BaseType`] in this table (FMI 2.0 would allow aliases sharing one; this table
    /// does not).
    pub value_reference: u32,
    /// `description`: free text for users. Not part of the interface (not in the GUID).
    pub description: &'static str,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial`; `None` means the default the standard derives from causality and
    /// variability (see [`VariableSpec::effective_initial`]).
    pub initial: Option<Initial>,
    /// The type element and its attributes.
    pub kind: VariableKind,
}

impl VariableSpec {
    /// The `initial` in force: the explicit one, or else the default that FMI 2.0
    /// section 2.2.7 derives from causality and variability ("If initial is not present,
    /// it is defined by the table below based on causality and variability"). `None` for
    /// inputs and the independent variable, which have no `initial`, and for combinations
    /// the standard does not allow.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial.or_else(|| {
            rules::initial_choice(self.causality, self.variability)
                .and_then(rules::InitialChoice::default_initial)
        })
    }

    /// Whether this is an input or the independent variable: the knowns of
    /// `ModelStructure` besides the continuous states ([`ModelSpec::is_known`]).
    pub(crate) fn is_input_or_independent(&self) -> bool {
        matches!(self.causality, Causality::Input | Causality::Independent)
    }
}

/// `a == b`, usable in `const` code (a table's lookups by name run at compile
/// time, where `==` on `&str` is not available).
pub const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Exponents of the SI base units and the affine map of a unit (`<BaseUnit>`).
///
/// "BaseUnit_value = factor*Unit_value + offset" (fmi2Unit.xsd).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnitExponents {
    /// Exponent of the SI base unit "kg".
    pub kg: i32,
    /// Exponent of the SI base unit "m".
    pub m: i32,
    /// Exponent of the SI base unit "s".
    pub s: i32,
    /// Exponent of the SI base unit "A".
    pub a: i32,
    /// Exponent of the SI base unit "K".
    pub k: i32,
    /// Exponent of the SI base unit "mol".
    pub mol: i32,
    /// Exponent of the SI base unit "cd".
    pub cd: i32,
    /// Exponent of the SI derived unit "rad".
    pub rad: i32,
    /// `factor` of the map to the base unit (FMI default 1).
    pub factor: f64,
    /// `offset` of the map to the base unit (FMI default 0).
    pub offset: f64,
}

impl BaseUnitExponents {
    /// Dimensionless, factor 1, offset 0: the starting point for `..BaseUnitExponents::ONE`.
    pub const ONE: Self = Self {
        kg: 0,
        m: 0,
        s: 0,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad: 0,
        factor: 1.0,
        offset: 0.0,
    };
}

/// A `<DisplayUnit>` of a unit: "DisplayUnit_value = factor*Unit_value + offset".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnitSpec {
    /// `name`: unique among the display units of the same unit, e.g. `"deg"`.
    pub name: &'static str,
    /// `factor` (FMI default 1), e.g. 57.29577951308232 for rad → deg.
    pub factor: f64,
    /// `offset` (FMI default 0).
    pub offset: f64,
}

/// A `<Unit>` of `UnitDefinitions`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitSpec {
    /// `name`: unique among all units, e.g. `"N.m"`; referenced by [`VariableKind::Real`].
    pub name: &'static str,
    /// The unit in SI base units.
    pub base: BaseUnitExponents,
    /// The display units a tool may offer for values in this unit.
    pub display_units: &'static [DisplayUnitSpec],
}

/// An `<Item>` of an enumeration type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumItemSpec {
    /// `name`: unique within the enumeration.
    pub name: &'static str,
    /// `value`: "Must be a unique number in the same enumeration."
    pub value: i32,
    /// `description`: free text. Not part of the interface (not in the GUID).
    pub description: &'static str,
}

/// A `<SimpleType>` of `TypeDefinitions` holding an `<Enumeration>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumerationTypeSpec {
    /// `name`: unique among the type definitions and different from every variable name.
    pub name: &'static str,
    /// The items; at least one.
    pub items: &'static [EnumItemSpec],
}

/// `<DefaultExperiment>`: values an importer should use unless told otherwise.
///
/// Not part of the interface (not in the GUID): a changed default does not make an
/// existing binary incompatible with the XML.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperimentSpec {
    /// `startTime`: "Default start time of simulation."
    pub start_time: Option<f64>,
    /// `stopTime`: "Default stop time of simulation."
    pub stop_time: Option<f64>,
    /// `tolerance`: "Default relative integration tolerance."
    pub tolerance: Option<f64>,
    /// `stepSize`: for Co-Simulation the "preferred communicationStepSize".
    pub step_size: Option<f64>,
}

/// Capability flags of `<CoSimulation>` (section 4.3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CoSimulationCapabilities {
    /// `needsExecutionTool`: "If true, a tool is needed to execute the model and the FMU
    /// just contains the communication to this tool."
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`: the slave accepts a different
    /// `communicationStepSize` at each `fmi2DoStep`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`: the slave can interpolate inputs given with
    /// `fmi2SetRealInputDerivatives`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`: the highest order of output derivatives
    /// `fmi2GetRealOutputDerivatives` can deliver (0: none).
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (sic, the standard's spelling): `fmi2DoStep` may return
    /// `fmi2Pending` and finish in the background.
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`: only one instance per process is allowed.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`: the FMU allocates on its own instead of with
    /// the environment's `allocateMemory`/`freeMemory` callbacks.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`: `fmi2GetFMUstate`/`fmi2SetFMUstate`/`fmi2FreeFMUstate` work.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`: `fmi2SerializeFMUstate` and friends work.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`: `fmi2GetDirectionalDerivative` works.
    pub provides_directional_derivative: bool,
}

/// Capability flags of `<ModelExchange>` (section 3.3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelExchangeCapabilities {
    /// `needsExecutionTool`: as for Co-Simulation.
    pub needs_execution_tool: bool,
    /// `completedIntegratorStepNotNeeded`: "If true, function fmi2CompletedIntegratorStep
    /// need not to be called".
    pub completed_integrator_step_not_needed: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
}

/// One continuous-time state of Model Exchange: the variable that holds it, the
/// variable that is its time derivative (`derivative="index of the state"` on that
/// variable's `<Real>`), and the knowns the derivative depends on (`ModelStructure/
/// Derivatives`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateSpec {
    /// The state variable's name (a continuous Real, output or local).
    pub state: &'static str,
    /// The name of the variable that is its derivative (a continuous Real, output or
    /// local).
    pub derivative: &'static str,
    /// The knowns (inputs, states, the independent variable) the derivative depends on.
    pub dependencies: &'static [&'static str],
}

/// The whole FMI 2.0 interface of the FMU: Co-Simulation, and Model Exchange when
/// [`ModelSpec::model_exchange`] is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSpec {
    /// `modelName`: "Class name of FMU, e.g. A.B.C". Informational (not in the GUID).
    pub model_name: &'static str,
    /// `CoSimulation/@modelIdentifier`: a C identifier, the name of the shared library
    /// and the prefix of the functions of a source FMU.
    pub model_identifier: &'static str,
    /// `description` of the model. Informational (not in the GUID).
    pub description: &'static str,
    /// `author`. Informational (not in the GUID).
    pub author: &'static str,
    /// `version` of the FMU, e.g. "1.4.1". Informational (not in the GUID).
    pub version: &'static str,
    /// `generationTool`. Informational (not in the GUID).
    pub generation_tool: &'static str,
    /// `UnitDefinitions`.
    pub units: &'static [UnitSpec],
    /// `TypeDefinitions` (only enumerations: Real and Integer variables carry their
    /// attributes themselves).
    pub enumeration_types: &'static [EnumerationTypeSpec],
    /// `LogCategories` as `(name, description)`: the categories `fmi2SetDebugLogging`
    /// accepts. The names are interface, the descriptions are not.
    pub log_categories: &'static [(&'static str, &'static str)],
    /// `DefaultExperiment`.
    pub default_experiment: DefaultExperimentSpec,
    /// `CoSimulation` capability flags.
    pub capabilities: CoSimulationCapabilities,
    /// `ModelExchange` capability flags, if the FMU implements Model Exchange too (from
    /// the same binary and `modelIdentifier`).
    pub model_exchange: Option<ModelExchangeCapabilities>,
    /// The continuous states, in the order of the state vector of
    /// `fmi2GetContinuousStates` (empty: none).
    pub states: &'static [StateSpec],
    /// The variables whose values are the event indicators, in the order of
    /// `fmi2GetEventIndicators`' vector (continuous Reals, output or local): FMI 2.0
    /// writes only their number (`numberOfEventIndicators`), FMI 3.0 names them
    /// (`ModelStructure/EventIndicator`).
    pub event_indicators: &'static [&'static str],
    /// `ModelVariables`, in order: the n-th entry has ScalarVariable index n + 1, the index
    /// `ModelStructure` refers to.
    pub variables: &'static [VariableSpec],
    /// For each output (by name): the inputs (and the independent variable, if any) it
    /// depends on at Communication Points, directly or via internal variables. Every
    /// output must appear exactly once; an empty list means "depends on none of the
    /// knowns".
    ///
    /// This becomes the `dependencies` of `ModelStructure/Outputs`, where "the Knowns are
    /// inputs, continuous states and independent variable" (fmi2VariableDependency.xsd;
    /// the states are those of [`ModelSpec::states`]), so parameters and other variables
    /// cannot be listed. `ModelStructure/InitialUnknowns` is written without
    /// `dependencies` ("depends on all Knowns"), which is always correct.
    pub output_dependencies: &'static [(&'static str, &'static [&'static str])],
}

impl ModelSpec {
    /// The variable that `fmi2Get*`/`fmi2Set*` of `base` type address with value
    /// reference `vr`.
    ///
    /// Takes the base type as well as the value reference because FMI 2.0 value
    /// references are only unique per base type. Linear search: tables are small, and an
    /// FMU that needs faster dispatch can build its own index from
    /// [`ModelSpec::variables`].
    pub fn variable(&self, base: BaseType, vr: u32) -> Option<&VariableSpec> {
        self.variables
            .iter()
            .find(|v| v.value_reference == vr && v.kind.base_type() == base)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&VariableSpec> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The 1-based ScalarVariable index of the variable called `name`, as used by
    /// `ModelStructure`.
    pub fn index_of(&self, name: &str) -> Option<u32> {
        let position = self.variables.iter().position(|v| v.name == name)?;
        u32::try_from(position + 1).ok()
    }

    /// The unit called `name`.
    pub fn unit(&self, name: &str) -> Option<&UnitSpec> {
        self.units.iter().find(|u| u.name == name)
    }

    /// The enumeration type called `name`.
    pub fn enumeration_type(&self, name: &str) -> Option<&EnumerationTypeSpec> {
        self.enumeration_types.iter().find(|t| t.name == name)
    }

    /// The state whose variable is called `name`, if it is one.
    pub fn state(&self, name: &str) -> Option<&StateSpec> {
        self.states.iter().find(|s| s.state == name)
    }

    /// The state whose derivative is the variable called `name`, if it is one.
    pub fn state_of_derivative(&self, name: &str) -> Option<&StateSpec> {
        self.states.iter().find(|s| s.derivative == name)
    }

    /// Whether `v` is a known at Communication Points and of the continuous-time model,
    /// i.e. may appear in the `dependencies` of `ModelStructure/Outputs` and
    /// `Derivatives`: "The Knowns are inputs, continuous states and independent
    /// variable (usually time)" (fmi2VariableDependency.xsd).
    pub fn is_known(&self, v: &VariableSpec) -> bool {
        v.is_input_or_independent() || self.state(v.name).is_some()
    }

    /// Whether `v` belongs in `ModelStructure/InitialUnknowns`: "all variables with (1)
    /// causality = output and (initial = approx or calculated), (2) causality =
    /// calculatedParameter, and (3) all continuous-time states and all state derivatives
    /// (defined with element Derivatives from ModelStructure) with initial = (approx or
    /// calculated)" (fmi2ModelDescription.xsd).
    pub fn is_initial_unknown(&self, v: &VariableSpec) -> bool {
        let approx_or_calculated = matches!(
            v.effective_initial(),
            Some(Initial::Approx | Initial::Calculated)
        );
        let continuous_state_or_derivative =
            self.state(v.name).is_some() || self.state_of_derivative(v.name).is_some();
        match v.causality {
            Causality::Output => approx_or_calculated,
            Causality::CalculatedParameter => true,
            _ => continuous_state_or_derivative && approx_or_calculated,
        }
    }

    /// The dependency list [`ModelSpec::output_dependencies`] gives for `output`.
    pub fn dependencies_of(&self, output: &str) -> Option<&'static [&'static str]> {
        self.output_dependencies
            .iter()
            .find(|(name, _)| *name == output)
            .map(|(_, deps)| *deps)
    }
}
