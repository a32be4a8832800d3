//! From a validated [`ModelSpec`] to the [`FmiModelDescription`] it stands for.
//!
//! Everything is written explicitly (causality, variability, the `initial` in force,
//! every capability flag) rather than left to XSD defaults, so that a reader of the XML
//! does not need the defaulting rules of section 2.2.7 to know what the FMU does.

use crate::attributes::Causality;
use crate::guid::guid;
use crate::schema::{
    BaseUnit, BooleanVariable, Category, CoSimulation, DefaultExperiment, DisplayUnit,
    EnumerationType, EnumerationVariable, FmiModelDescription, IntegerVariable, Item,
    LogCategories, ModelExchange, ModelStructure, ModelVariables, RealVariable, ScalarVariable,
    SimpleType, StringVariable, TypeDefinitions, Unit, UnitDefinitions, Unknown, UnknownList,
    VariableNamingConvention,
};
use crate::spec_error::SpecError;
use crate::table::{
    BaseUnitExponents, CoSimulationCapabilities, DefaultExperimentSpec, EnumerationTypeSpec,
    ModelExchangeCapabilities, ModelSpec, UnitSpec, VariableKind, VariableSpec,
};

/// The `fmiVersion` this crate writes.
pub const FMI_VERSION: &str = "2.0";

/// Validates `spec` and builds the model description it defines, GUID included.
pub fn model_description(spec: &ModelSpec) -> Result<FmiModelDescription, SpecError> {
    spec.validate()?;
    Ok(FmiModelDescription {
        fmi_version: FMI_VERSION.to_owned(),
        model_name: spec.model_name.to_owned(),
        guid: guid(spec),
        description: text(spec.description),
        author: text(spec.author),
        version: text(spec.version),
        copyright: None,
        license: None,
        generation_tool: text(spec.generation_tool),
        generation_date_and_time: None,
        variable_naming_convention: Some(VariableNamingConvention::Flat),
        number_of_event_indicators: Some(spec.event_indicators.len() as u32),
        model_exchange: spec
            .model_exchange
            .as_ref()
            .map(|caps| model_exchange(spec.model_identifier, caps)),
        co_simulation: Some(co_simulation(spec.model_identifier, &spec.capabilities)),
        unit_definitions: unit_definitions(spec),
        type_definitions: non_empty(spec.enumeration_types.iter().map(simple_type).collect())
            .map(|simple_types| TypeDefinitions { simple_types }),
        log_categories: log_categories(spec),
        default_experiment: default_experiment(&spec.default_experiment),
        model_variables: ModelVariables {
            variables: spec
                .variables
                .iter()
                .map(|v| scalar_variable(spec, v))
                .collect(),
        },
        model_structure: model_structure(spec),
    })
}

/// `<UnitDefinitions>` (the same XML in FMI 2.0 and 3.0).
pub(crate) fn unit_definitions(spec: &ModelSpec) -> Option<UnitDefinitions> {
    non_empty(spec.units.iter().map(unit).collect()).map(|units| UnitDefinitions { units })
}

/// `<LogCategories>` (the same XML in FMI 2.0 and 3.0).
pub(crate) fn log_categories(spec: &ModelSpec) -> Option<LogCategories> {
    non_empty(
        spec.log_categories
            .iter()
            .map(|(name, description)| Category {
                name: (*name).to_owned(),
                description: text(description),
            })
            .collect(),
    )
    .map(|categories| LogCategories { categories })
}

/// An optional text attribute: absent rather than empty.
pub(crate) fn text(s: &str) -> Option<String> {
    (!s.is_empty()).then(|| s.to_owned())
}

/// A list element that the XSD requires to have at least one child: absent if empty.
fn non_empty<T>(items: Vec<T>) -> Option<Vec<T>> {
    (!items.is_empty()).then_some(items)
}

fn co_simulation(model_identifier: &str, caps: &CoSimulationCapabilities) -> CoSimulation {
    CoSimulation {
        model_identifier: model_identifier.to_owned(),
        needs_execution_tool: Some(caps.needs_execution_tool),
        can_handle_variable_communication_step_size: Some(
            caps.can_handle_variable_communication_step_size,
        ),
        can_interpolate_inputs: Some(caps.can_interpolate_inputs),
        max_output_derivative_order: Some(caps.max_output_derivative_order),
        can_run_asynchronuously: Some(caps.can_run_asynchronuously),
        can_be_instantiated_only_once_per_process: Some(
            caps.can_be_instantiated_only_once_per_process,
        ),
        can_not_use_memory_management_functions: Some(caps.can_not_use_memory_management_functions),
        can_get_and_set_fmu_state: Some(caps.can_get_and_set_fmu_state),
        can_serialize_fmu_state: Some(caps.can_serialize_fmu_state),
        provides_directional_derivative: Some(caps.provides_directional_derivative),
        source_files: None,
    }
}

fn model_exchange(model_identifier: &str, caps: &ModelExchangeCapabilities) -> ModelExchange {
    ModelExchange {
        model_identifier: model_identifier.to_owned(),
        needs_execution_tool: Some(caps.needs_execution_tool),
        completed_integrator_step_not_needed: Some(caps.completed_integrator_step_not_needed),
        can_be_instantiated_only_once_per_process: Some(
            caps.can_be_instantiated_only_once_per_process,
        ),
        can_not_use_memory_management_functions: Some(caps.can_not_use_memory_management_functions),
        can_get_and_set_fmu_state: Some(caps.can_get_and_set_fmu_state),
        can_serialize_fmu_state: Some(caps.can_serialize_fmu_state),
        provides_directional_derivative: Some(caps.provides_directional_derivative),
        source_files: None,
    }
}

fn unit(u: &UnitSpec) -> Unit {
    Unit {
        name: u.name.to_owned(),
        base_unit: Some(base_unit(&u.base)),
        display_units: u
            .display_units
            .iter()
            .map(|du| DisplayUnit {
                name: du.name.to_owned(),
                factor: Some(du.factor),
                offset: Some(du.offset),
            })
            .collect(),
    }
}

/// `<BaseUnit>` with only the exponents that are not 0 (the XSD default), and factor
/// and offset written out.
fn base_unit(b: &BaseUnitExponents) -> BaseUnit {
    let exponent = |e: i32| (e != 0).then_some(e);
    BaseUnit {
        kg: exponent(b.kg),
        m: exponent(b.m),
        s: exponent(b.s),
        a: exponent(b.a),
        k: exponent(b.k),
        mol: exponent(b.mol),
        cd: exponent(b.cd),
        rad: exponent(b.rad),
        factor: Some(b.factor),
        offset: Some(b.offset),
    }
}

fn simple_type(t: &EnumerationTypeSpec) -> SimpleType {
    SimpleType {
        name: t.name.to_owned(),
        description: None,
        real: None,
        integer: None,
        enumeration: Some(EnumerationType {
            quantity: None,
            items: t
                .items
                .iter()
                .map(|item| Item {
                    name: item.name.to_owned(),
                    value: item.value,
                    description: text(item.description),
                })
                .collect(),
        }),
    }
}

pub(crate) fn default_experiment(de: &DefaultExperimentSpec) -> Option<DefaultExperiment> {
    let out = DefaultExperiment {
        start_time: de.start_time,
        stop_time: de.stop_time,
        tolerance: de.tolerance,
        step_size: de.step_size,
    };
    (out != DefaultExperiment::default()).then_some(out)
}

fn scalar_variable(spec: &ModelSpec, v: &VariableSpec) -> ScalarVariable {
    let mut sv = ScalarVariable {
        name: v.name.to_owned(),
        value_reference: v.value_reference,
        description: text(v.description),
        causality: Some(v.causality),
        variability: Some(v.variability),
        initial: v.effective_initial(),
        can_handle_multiple_set_per_time_instant: None,
        real: None,
        integer: None,
        boolean: None,
        string: None,
        enumeration: None,
    };
    match v.kind {
        VariableKind::Real {
            unit,
            display_unit,
            start,
            min,
            max,
        } => {
            sv.real = Some(RealVariable {
                unit: unit.map(str::to_owned),
                display_unit: display_unit.map(str::to_owned),
                start,
                min,
                max,
                derivative: spec
                    .state_of_derivative(v.name)
                    .and_then(|s| spec.index_of(s.state)),
                ..RealVariable::default()
            });
        }
        VariableKind::Integer { start, min, max } => {
            sv.integer = Some(IntegerVariable {
                start,
                min,
                max,
                ..IntegerVariable::default()
            });
        }
        VariableKind::Boolean { start } => {
            sv.boolean = Some(BooleanVariable {
                declared_type: None,
                start,
            });
        }
        VariableKind::String { start } => {
            sv.string = Some(StringVariable {
                declared_type: None,
                start: start.map(str::to_owned),
            });
        }
        VariableKind::Enumeration { type_name, start } => {
            sv.enumeration = Some(EnumerationVariable {
                declared_type: type_name.to_owned(),
                quantity: None,
                min: None,
                max: None,
                start,
            });
        }
    }
    sv
}

/// `<ModelStructure>`: `<Outputs>`, `<Derivatives>` and `<InitialUnknowns>`, in
/// ScalarVariable index order ("The Unknowns in this list must be ordered according to their ScalarVariable
/// index"). Outputs carry their tabled `dependencies` as ascending indices ("The indices
/// are ordered according to size, starting with the smallest index").
fn model_structure(spec: &ModelSpec) -> ModelStructure {
    let indexed = || (1u32..).zip(spec.variables.iter());
    let outputs: Vec<Unknown> = indexed()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(index, v)| Unknown {
            index,
            dependencies: Some(dependency_indices(spec, v.name)),
            dependencies_kind: None,
        })
        .collect();
    let initial_unknowns: Vec<Unknown> = indexed()
        .filter(|(_, v)| spec.is_initial_unknown(v))
        .map(|(index, _)| Unknown {
            index,
            // No `dependencies`: "If not present, it must be assumed that the Unknown
            // depends on all Knowns", which is always true. The knowns of Initialization
            // Mode include every parameter (initial=exact), and a table that lists only
            // the inputs an output depends on would otherwise claim a false independence.
            dependencies: None,
            dependencies_kind: None,
        })
        .collect();
    // In the order of the state vector, which is ScalarVariable index order
    // (validated).
    let derivatives: Vec<Unknown> = spec
        .states
        .iter()
        .filter_map(|s| {
            Some(Unknown {
                index: spec.index_of(s.derivative)?,
                dependencies: Some(indices(spec, s.dependencies)),
                dependencies_kind: None,
            })
        })
        .collect();
    ModelStructure {
        outputs: non_empty(outputs).map(|unknowns| UnknownList { unknowns }),
        derivatives: non_empty(derivatives).map(|unknowns| UnknownList { unknowns }),
        initial_unknowns: non_empty(initial_unknowns).map(|unknowns| UnknownList { unknowns }),
    }
}

/// The ascending ScalarVariable indices of the tabled dependencies of `output`.
fn dependency_indices(spec: &ModelSpec, output: &str) -> Vec<u32> {
    indices(spec, spec.dependencies_of(output).unwrap_or_default())
}

/// The ascending ScalarVariable indices of the variables called `names`.
fn indices(spec: &ModelSpec, names: &[&str]) -> Vec<u32> {
    let mut indices: Vec<u32> = names.iter().filter_map(|n| spec.index_of(n)).collect();
    indices.sort_unstable();
    indices
}
