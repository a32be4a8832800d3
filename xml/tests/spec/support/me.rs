//! [`ME_SPEC`]: [`SPEC`] with Model Exchange, and helpers to vary it. Its own file to
//! keep `support` short; re-exported from there.

use std::sync::LazyLock;

use fmi_description::{
    Causality::{Local, Output},
    Initial, ModelExchangeCapabilities, ModelSpec, StateSpec,
    Variability::Continuous,
    VariableSpec,
};

use super::{real, var, SPEC};

/// ScalarVariable indices of the variables [`ME_SPEC`] appends to [`SPEC`]'s 14.
pub mod me_index {
    pub const X: u32 = 15;
    pub const DER_X: u32 = 16;
    pub const V: u32 = 17;
    pub const DER_V: u32 = 18;
}

/// The variables [`ME_SPEC`] appends: a position `x` (an output and a state, initial
/// exact, so not an initial unknown), a velocity `v` (a local state with initial approx,
/// so an initial unknown) and their derivatives (locals, initial calculated).
pub static ME_VARIABLES: [VariableSpec; 4] = [
    var(
        "x",
        9,
        Output,
        Continuous,
        Some(Initial::Exact),
        real(Some("rad"), None, Some(0.0), None, None),
    ),
    var(
        "der(x)",
        10,
        Local,
        Continuous,
        None,
        real(Some("rad/s"), None, None, None, None),
    ),
    var(
        "v",
        11,
        Local,
        Continuous,
        Some(Initial::Approx),
        real(Some("rad/s"), None, Some(0.0), None, None),
    ),
    var(
        "der(v)",
        12,
        Local,
        Continuous,
        None,
        real(None, None, None, None, None),
    ),
];

/// `x' = v`, `v' = f(x, v, thigh_angle, time)`. The dependencies of `der(v)` are out of
/// index order on purpose: the XML must sort them.
pub static ME_STATES: [StateSpec; 2] = [
    StateSpec {
        state: "x",
        derivative: "der(x)",
        dependencies: &["v"],
    },
    StateSpec {
        state: "v",
        derivative: "der(v)",
        dependencies: &["x", "v", "thigh_angle", "time"],
    },
];

/// Model Exchange flags that differ from the Co-Simulation ones where both exist
/// (`canGetAndSetFMUstate`), so that flags copied from the wrong interface show.
pub const ME_CAPS: ModelExchangeCapabilities = ModelExchangeCapabilities {
    needs_execution_tool: false,
    completed_integrator_step_not_needed: true,
    can_be_instantiated_only_once_per_process: false,
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: false,
    provides_directional_derivative: false,
};

/// The `<ModelExchange>` attributes as the standard spells them, with the flag of
/// [`ModelExchangeCapabilities`] each one stands for. Written out here, independently
/// of the generator, so that a swapped or misspelt attribute fails a test.
pub fn me_flags(caps: &mut ModelExchangeCapabilities) -> [(&'static str, &mut bool); 7] {
    [
        ("needsExecutionTool", &mut caps.needs_execution_tool),
        (
            "completedIntegratorStepNotNeeded",
            &mut caps.completed_integrator_step_not_needed,
        ),
        (
            "canBeInstantiatedOnlyOncePerProcess",
            &mut caps.can_be_instantiated_only_once_per_process,
        ),
        (
            "canNotUseMemoryManagementFunctions",
            &mut caps.can_not_use_memory_management_functions,
        ),
        ("canGetAndSetFMUstate", &mut caps.can_get_and_set_fmu_state),
        ("canSerializeFMUstate", &mut caps.can_serialize_fmu_state),
        (
            "providesDirectionalDerivative",
            &mut caps.provides_directional_derivative,
        ),
    ]
}

/// [`SPEC`] with Model Exchange: [`ME_VARIABLES`] appended, [`ME_STATES`], [`ME_CAPS`]
/// and one event indicator. The output `x` depends on itself (a state is a known) and
/// `knee_velocity` on the state `v`. Built from `SPEC` (leaked slices, as the helpers
/// above) rather than written out again, so the two tables cannot drift apart.
pub static ME_SPEC: LazyLock<ModelSpec> = LazyLock::new(|| {
    let mut variables = SPEC.variables.to_vec();
    variables.extend_from_slice(&ME_VARIABLES);
    let mut output_dependencies = SPEC.output_dependencies.to_vec();
    for (output, deps) in &mut output_dependencies {
        if *output == "knee_velocity" {
            *deps = &["v"];
        }
    }
    output_dependencies.push(("x", &["x"]));
    ModelSpec {
        model_exchange: Some(ME_CAPS),
        states: &ME_STATES,
        event_indicators: &["x"],
        variables: variables.leak(),
        output_dependencies: output_dependencies.leak(),
        ..SPEC
    }
});

/// [`ME_SPEC`] with the states changed by `edit`.
pub fn me_with_states(edit: impl FnOnce(&mut Vec<StateSpec>)) -> ModelSpec {
    let mut states = ME_SPEC.states.to_vec();
    edit(&mut states);
    ModelSpec {
        states: states.leak(),
        ..*ME_SPEC
    }
}

/// [`ME_SPEC`] with variable `name` changed by `edit`.
pub fn me_with_variable(name: &str, edit: impl FnOnce(&mut VariableSpec)) -> ModelSpec {
    let mut variables = ME_SPEC.variables.to_vec();
    let v = variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name} in ME_SPEC"));
    edit(v);
    ModelSpec {
        variables: variables.leak(),
        ..*ME_SPEC
    }
}

/// [`ME_SPEC`] with variable `extra` appended.
pub fn me_with_extra_variable(extra: VariableSpec) -> ModelSpec {
    let mut variables = ME_SPEC.variables.to_vec();
    variables.push(extra);
    ModelSpec {
        variables: variables.leak(),
        ..*ME_SPEC
    }
}

/// [`ME_SPEC`] with the dependency list of output `output` replaced.
pub fn me_with_output_dependencies(output: &str, deps: &'static [&'static str]) -> ModelSpec {
    let mut entries = ME_SPEC.output_dependencies.to_vec();
    entries
        .iter_mut()
        .find(|(name, _)| *name == output)
        .unwrap_or_else(|| panic!("no output {output} in ME_SPEC"))
        .1 = deps;
    ModelSpec {
        output_dependencies: entries.leak(),
        ..*ME_SPEC
    }
}
