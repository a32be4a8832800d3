//! From a validated [`ModelSpec`] to its FMI 3.0 [`Fmi3ModelDescription`], by the
//! rules of [`crate::fmi3`]. As for FMI 2.0, every attribute in force is written out
//! rather than left to the XSD's defaults.

use crate::attributes::{Causality, Variability};
use crate::generate::{default_experiment, log_categories, text, unit_definitions};
use crate::guid::instantiation_token;
use crate::spec_error::SpecError;
use crate::table::{ModelSpec, VariableKind, VariableSpec};
use crate::XmlError;

use super::schema::*;
use super::{value_reference, TIME};

/// The `fmiVersion` of an FMI 3.0 description.
pub const FMI3_VERSION: &str = "3.0";

/// Validates `spec` (the FMI 2.0 rules, and that it fits FMI 3.0's numbering) and
/// builds the FMI 3.0 model description it defines.
pub fn model_description(spec: &ModelSpec) -> Result<Fmi3ModelDescription, SpecError> {
    spec.validate()?;
    for v in spec.variables {
        if let VariableKind::Enumeration { .. } = v.kind {
            return Err(SpecError::Fmi3Enumeration(v.name));
        }
        if v.value_reference >= super::INT32_OFFSET {
            return Err(SpecError::Fmi3ValueReference {
                name: v.name,
                value_reference: v.value_reference,
            });
        }
    }
    let has_independent = has_independent(spec);
    if !has_independent && spec.by_name("time").is_some() {
        return Err(SpecError::DuplicateName("time"));
    }
    let types = type_definitions(spec);
    if let Some(clash) = types
        .iter()
        .flat_map(|t| &t.float64_types)
        .find_map(|t| spec.variables.iter().find(|v| v.name == t.name))
    {
        return Err(SpecError::DuplicateName(clash.name));
    }
    let mut variables: Vec<Variable> = Vec::with_capacity(spec.variables.len() + 1);
    if !has_independent {
        variables.push(time(spec));
    }
    variables.extend(spec.variables.iter().map(|v| variable(spec, v)));
    Ok(Fmi3ModelDescription {
        fmi_version: FMI3_VERSION.to_owned(),
        model_name: spec.model_name.to_owned(),
        instantiation_token: instantiation_token(spec),
        description: text(spec.description),
        author: text(spec.author),
        version: text(spec.version),
        generation_tool: text(spec.generation_tool),
        variable_naming_convention: Some(crate::schema::VariableNamingConvention::Flat),
        model_exchange: spec.model_exchange.as_ref().map(|me| ModelExchange3 {
            interface: Interface3 {
                model_identifier: spec.model_identifier.to_owned(),
                needs_execution_tool: me.needs_execution_tool,
                can_be_instantiated_only_once_per_process: me
                    .can_be_instantiated_only_once_per_process,
                can_get_and_set_fmu_state: me.can_get_and_set_fmu_state,
                can_serialize_fmu_state: me.can_serialize_fmu_state,
                provides_directional_derivatives: me.provides_directional_derivative,
                provides_adjoint_derivatives: false,
            },
            needs_completed_integrator_step: !me.completed_integrator_step_not_needed,
        }),
        co_simulation: Some(co_simulation(spec)),
        unit_definitions: unit_definitions(spec),
        type_definitions: types,
        log_categories: log_categories(spec),
        default_experiment: default_experiment(&spec.default_experiment),
        model_variables: ModelVariables3 { variables },
        model_structure: model_structure(spec),
    })
}

/// `desc` as the text of an FMI 3.0 `modelDescription.xml`.
pub fn to_xml(desc: &Fmi3ModelDescription) -> Result<String, XmlError> {
    crate::codec::document(desc)
}

/// A `<Float64Type>` per unit and display unit the Real variables use
/// ([`type_name`]). Variables refer to their unit through
/// `declaredType` rather than a `unit` attribute: both are FMI 3.0, and rust-fmi's
/// reader (fmi-schema 0.8, under fmi-sim) accepts only the first.
fn type_definitions(spec: &ModelSpec) -> Option<TypeDefinitions3> {
    let mut types: Vec<Float64Type> = Vec::new();
    for v in spec.variables {
        if let VariableKind::Real {
            unit: Some(unit),
            display_unit,
            ..
        } = v.kind
        {
            let name = type_name(unit, display_unit);
            if !types.iter().any(|t| t.name == name) {
                types.push(Float64Type {
                    name,
                    unit: unit.to_owned(),
                    display_unit: display_unit.map(str::to_owned),
                });
            }
        }
    }
    if !has_independent(spec)
        && spec.unit("s").is_some()
        && !types.iter().any(|t| t.name == type_name("s", None))
    {
        types.push(Float64Type {
            name: type_name("s", None),
            unit: "s".to_owned(),
            display_unit: None,
        });
    }
    (!types.is_empty()).then_some(TypeDefinitions3 {
        float64_types: types,
    })
}

/// The name of the `<Float64Type>` of `unit` shown in `display_unit`:
/// `unit.rad.deg`, `unit.s`. The prefix keeps it apart from the variables'
/// names, as FMI 3.0 requires (a type's name "must be different to all name
/// attributes of variables"; a parameter may well be called `s`), which
/// [`model_description`] checks.
fn type_name(unit: &str, display_unit: Option<&str>) -> String {
    match display_unit {
        Some(display) => format!("unit.{unit}.{display}"),
        None => format!("unit.{unit}"),
    }
}

/// Whether the table has its own independent variable.
fn has_independent(spec: &ModelSpec) -> bool {
    spec.variables
        .iter()
        .any(|v| v.causality == Causality::Independent)
}

fn co_simulation(spec: &ModelSpec) -> CoSimulation3 {
    let caps = &spec.capabilities;
    CoSimulation3 {
        interface: Interface3 {
            model_identifier: spec.model_identifier.to_owned(),
            needs_execution_tool: caps.needs_execution_tool,
            can_be_instantiated_only_once_per_process: caps
                .can_be_instantiated_only_once_per_process,
            can_get_and_set_fmu_state: caps.can_get_and_set_fmu_state,
            can_serialize_fmu_state: caps.can_serialize_fmu_state,
            provides_directional_derivatives: caps.provides_directional_derivative,
            provides_adjoint_derivatives: false,
        },
        can_handle_variable_communication_step_size: caps
            .can_handle_variable_communication_step_size,
        max_output_derivative_order: caps.max_output_derivative_order,
        provides_intermediate_update: !spec.event_indicators.is_empty(),
        might_return_early_from_do_step: !spec.event_indicators.is_empty(),
        can_return_early_after_intermediate_update: !spec.event_indicators.is_empty(),
        has_event_mode: !spec.event_indicators.is_empty(),
    }
}

/// The independent variable of a table without one (in s, if the table defines the
/// unit).
fn time(spec: &ModelSpec) -> Variable {
    Variable::Float64(Float64Variable {
        common: Common {
            name: "time".to_owned(),
            value_reference: TIME,
            description: Some("Simulation time".to_owned()),
            causality: Some(Causality::Independent),
            variability: Some(Variability::Continuous),
            initial: None,
        },
        declared_type: spec.unit("s").map(|u| type_name(u.name, None)),
        min: None,
        max: None,
        start: None,
        derivative: None,
    })
}

/// The FMI 3.0 value reference of the table's variable `v`.
fn reference(v: &VariableSpec) -> u32 {
    value_reference(v.kind.base_type(), v.value_reference)
}

/// The FMI 3.0 value reference of the independent variable (the table's, or
/// [`TIME`]).
fn independent_reference(spec: &ModelSpec) -> u32 {
    spec.variables
        .iter()
        .find(|v| v.causality == Causality::Independent)
        .map_or(TIME, reference)
}

/// The FMI 3.0 value reference of the table's variable called `name`, if it is
/// one (the validated table names only its own variables; the added `time`
/// enters the dependencies as [`independent_reference`]).
fn reference_of(spec: &ModelSpec, name: &str) -> Option<u32> {
    spec.by_name(name).map(reference)
}

fn variable(spec: &ModelSpec, v: &VariableSpec) -> Variable {
    let common = Common {
        name: v.name.to_owned(),
        value_reference: reference(v),
        description: text(v.description),
        causality: Some(v.causality),
        variability: Some(v.variability),
        initial: v.effective_initial(),
    };
    match v.kind {
        VariableKind::Real {
            unit,
            display_unit,
            start,
            min,
            max,
        } => Variable::Float64(Float64Variable {
            common,
            declared_type: unit.map(|u| type_name(u, display_unit)),
            min,
            max,
            start,
            derivative: spec
                .state_of_derivative(v.name)
                .and_then(|s| reference_of(spec, s.state)),
        }),
        VariableKind::Integer { start, min, max } => Variable::Int32(Int32Variable {
            common,
            min,
            max,
            start,
        }),
        VariableKind::Boolean { start } => Variable::Boolean(BooleanVariable3 { common, start }),
        VariableKind::String { start } => Variable::String(StringVariable3 {
            common,
            start: start
                .map(|value| StringStart {
                    value: value.to_owned(),
                })
                .into_iter()
                .collect(),
        }),
        // Refused by `model_description` before any variable is built.
        VariableKind::Enumeration { .. } => unreachable!("enumerations are refused first"),
    }
}

/// `<ModelStructure>`: outputs and initial unknowns in ModelVariables order, the
/// state derivatives in state-vector order, the event indicators in the table's
/// order; dependencies as the knowns' value references, ascending.
///
/// FMI 3.0's knowns are more than FMI 2.0's: besides the inputs and the
/// continuous states, the tunable parameters and the independent variable
/// ("Knowns are ... independent variable, ... tunable parameters"). The table
/// lists FMI 2.0's; every tunable parameter and the independent variable are
/// added to each list, which may claim a dependency that is not there (allowed)
/// but never misses one.
fn model_structure(spec: &ModelSpec) -> ModelStructure3 {
    let fmi3_knowns: Vec<u32> = spec
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        .map(reference)
        .chain(std::iter::once(independent_reference(spec)))
        .collect();
    let dependencies = |names: &[&str]| {
        let mut refs: Vec<u32> = names
            .iter()
            .filter_map(|n| reference_of(spec, n))
            .chain(fmi3_knowns.iter().copied())
            .collect();
        refs.sort_unstable();
        refs.dedup();
        Some(refs)
    };
    ModelStructure3 {
        outputs: spec
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| Unknown3 {
                value_reference: reference(v),
                dependencies: dependencies(spec.dependencies_of(v.name).unwrap_or_default()),
            })
            .collect(),
        continuous_state_derivatives: spec
            .states
            .iter()
            .filter_map(|s| {
                Some(Unknown3 {
                    value_reference: reference_of(spec, s.derivative)?,
                    dependencies: dependencies(s.dependencies),
                })
            })
            .collect(),
        // No dependencies: "depends on all knowns", always true (see the FMI 2.0
        // generator).
        initial_unknowns: spec
            .variables
            .iter()
            .filter(|v| spec.is_initial_unknown(v))
            .map(|v| Unknown3 {
                value_reference: reference(v),
                dependencies: None,
            })
            .collect(),
        event_indicators: spec
            .event_indicators
            .iter()
            .filter_map(|name| {
                Some(Unknown3 {
                    value_reference: reference_of(spec, name)?,
                    dependencies: None,
                })
            })
            .collect(),
    }
}
