//! A small but complete variable table: every variable kind, the causalities
//! independent, parameter, calculatedParameter, input, output and local, an enumeration
//! type, units with display units, log categories and output dependencies. Declared as a
//! `static`, which proves that the table types are const-constructible the way the FMU
//! crate needs.
//!
//! [`ME_SPEC`] is the same table with Model Exchange: two continuous states appended.

use std::sync::LazyLock;

use fmi_description::{
    BaseUnitExponents, Causality, CoSimulationCapabilities, DefaultExperimentSpec, DisplayUnitSpec,
    EnumItemSpec, EnumerationTypeSpec, Initial, ModelExchangeCapabilities, ModelSpec, StateSpec,
    UnitSpec, Variability, VariableKind, VariableSpec,
};

const fn real(
    unit: Option<&'static str>,
    display_unit: Option<&'static str>,
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
) -> VariableKind {
    VariableKind::Real {
        unit,
        display_unit,
        start,
        min,
        max,
    }
}

const fn var(
    name: &'static str,
    value_reference: u32,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    kind: VariableKind,
) -> VariableSpec {
    VariableSpec {
        name,
        value_reference,
        description: "",
        causality,
        variability,
        initial,
        kind,
    }
}

use Causality::{CalculatedParameter, Independent, Input, Local, Output, Parameter};
use Variability::{Continuous, Discrete, Fixed, Tunable};

/// ScalarVariable indices (1-based) of [`SPEC`]'s variables, for ModelStructure checks.
pub mod index {
    pub const TIME: u32 = 1;
    pub const THIGH_ANGLE: u32 = 2;
    pub const DAMPER_MODE: u32 = 3;
    pub const BRAKE: u32 = 4;
    pub const DAMPING: u32 = 5;
    pub const MAX_STEPS: u32 = 7;
    pub const DAMPING_TOTAL: u32 = 8;
    pub const KNEE_ANGLE: u32 = 9;
    pub const KNEE_VELOCITY: u32 = 10;
    pub const KNEE_TORQUE: u32 = 11;
    pub const AT_STOP: u32 = 12;
    pub const ACTIVE_MODE: u32 = 13;
}

pub static VARIABLES: [VariableSpec; 14] = [
    VariableSpec {
        description: "Simulation time",
        ..var(
            "time",
            0,
            Independent,
            Continuous,
            None,
            real(Some("s"), None, None, None, None),
        )
    },
    VariableSpec {
        description: "Thigh angle from the vertical, flexion positive",
        ..var(
            "thigh_angle",
            1,
            Input,
            Continuous,
            None,
            real(Some("rad"), Some("deg"), Some(0.0), Some(-1.5), Some(1.5)),
        )
    },
    var(
        "damper_mode",
        0,
        Input,
        Discrete,
        None,
        VariableKind::Enumeration {
            type_name: "DamperMode",
            start: Some(1),
        },
    ),
    var(
        "brake",
        0,
        Input,
        Discrete,
        None,
        VariableKind::Boolean { start: Some(false) },
    ),
    var(
        "damping",
        2,
        Parameter,
        Tunable,
        None,
        real(None, None, Some(2.5), Some(0.0), Some(10.0)),
    ),
    var(
        "inertia",
        3,
        Parameter,
        Fixed,
        Some(Initial::Exact),
        real(Some("kg.m2"), None, Some(0.05), Some(1e-9), None),
    ),
    var(
        "max_steps",
        1,
        Parameter,
        Fixed,
        None,
        VariableKind::Integer {
            start: Some(100),
            min: Some(1),
            max: Some(1000),
        },
    ),
    var(
        "damping_total",
        4,
        CalculatedParameter,
        Fixed,
        None,
        real(None, None, None, None, None),
    ),
    var(
        "knee_angle",
        5,
        Output,
        Continuous,
        Some(Initial::Exact),
        real(Some("rad"), Some("deg"), Some(0.1), None, None),
    ),
    var(
        "knee_velocity",
        6,
        Output,
        Continuous,
        Some(Initial::Approx),
        real(Some("rad/s"), None, Some(0.0), None, None),
    ),
    var(
        "knee_torque",
        7,
        Output,
        Continuous,
        None,
        real(Some("N.m"), None, None, None, None),
    ),
    var(
        "at_stop",
        1,
        Output,
        Discrete,
        None,
        VariableKind::Boolean { start: None },
    ),
    var(
        "active_mode",
        2,
        Output,
        Discrete,
        None,
        VariableKind::Enumeration {
            type_name: "DamperMode",
            start: None,
        },
    ),
    var(
        "internal_state",
        8,
        Local,
        Continuous,
        None,
        real(None, None, None, None, None),
    ),
];

pub static UNITS: [UnitSpec; 5] = [
    UnitSpec {
        name: "s",
        base: BaseUnitExponents {
            s: 1,
            ..BaseUnitExponents::ONE
        },
        display_units: &[DisplayUnitSpec {
            name: "ms",
            factor: 1000.0,
            offset: 0.0,
        }],
    },
    UnitSpec {
        name: "rad",
        base: BaseUnitExponents {
            rad: 1,
            ..BaseUnitExponents::ONE
        },
        display_units: &[DisplayUnitSpec {
            name: "deg",
            factor: 57.29577951308232,
            offset: 0.0,
        }],
    },
    UnitSpec {
        name: "rad/s",
        base: BaseUnitExponents {
            rad: 1,
            s: -1,
            ..BaseUnitExponents::ONE
        },
        display_units: &[],
    },
    UnitSpec {
        name: "N.m",
        base: BaseUnitExponents {
            kg: 1,
            m: 2,
            s: -2,
            ..BaseUnitExponents::ONE
        },
        display_units: &[],
    },
    UnitSpec {
        name: "kg.m2",
        base: BaseUnitExponents {
            kg: 1,
            m: 2,
            ..BaseUnitExponents::ONE
        },
        display_units: &[],
    },
];

pub static DAMPER_MODE: EnumerationTypeSpec = EnumerationTypeSpec {
    name: "DamperMode",
    items: &[
        EnumItemSpec {
            name: "passive",
            value: 1,
            description: "Valve open",
        },
        EnumItemSpec {
            name: "active",
            value: 2,
            description: "Closed-loop damping",
        },
        EnumItemSpec {
            name: "locked",
            value: 3,
            description: "Valve closed",
        },
    ],
};

pub static SPEC: ModelSpec = ModelSpec {
    model_name: "SwingKneeTest",
    model_identifier: "SwingKneeTest",
    description: "Test table of fmi-description",
    author: "SwingKnee developers",
    version: "0.1.0",
    generation_tool: "fmi-description tests",
    units: &UNITS,
    enumeration_types: std::slice::from_ref(&DAMPER_MODE),
    log_categories: &[
        ("logEvents", "Log events"),
        ("logStatusError", "Log error messages"),
    ],
    default_experiment: DefaultExperimentSpec {
        start_time: Some(0.0),
        stop_time: Some(1.2),
        tolerance: None,
        step_size: Some(1e-3),
    },
    capabilities: CoSimulationCapabilities {
        needs_execution_tool: false,
        can_handle_variable_communication_step_size: true,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        can_run_asynchronuously: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: false,
        can_serialize_fmu_state: false,
        provides_directional_derivative: false,
    },
    model_exchange: None,
    states: &[],
    event_indicators: 0,
    variables: &VARIABLES,
    output_dependencies: &[
        ("knee_angle", &["thigh_angle"]),
        ("knee_velocity", &[]),
        ("knee_torque", &["damper_mode", "thigh_angle", "time"]),
        ("at_stop", &["brake"]),
        ("active_mode", &["brake", "damper_mode"]),
    ],
};

/// `SPEC` with variable `name` changed by `edit`. The edited copy is leaked to get the
/// `'static` slice the table types hold; fine in a test process.
pub fn with_variable(name: &str, edit: impl FnOnce(&mut VariableSpec)) -> ModelSpec {
    let mut variables = SPEC.variables.to_vec();
    let v = variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name} in SPEC"));
    edit(v);
    ModelSpec {
        variables: variables.leak(),
        ..SPEC
    }
}

/// `SPEC` with `extra` appended to the variables.
pub fn with_extra_variable(extra: VariableSpec) -> ModelSpec {
    let mut variables = SPEC.variables.to_vec();
    variables.push(extra);
    ModelSpec {
        variables: variables.leak(),
        ..SPEC
    }
}

/// `SPEC` with the units changed by `edit`.
pub fn with_units(edit: impl FnOnce(&mut Vec<UnitSpec>)) -> ModelSpec {
    let mut units = SPEC.units.to_vec();
    edit(&mut units);
    ModelSpec {
        units: units.leak(),
        ..SPEC
    }
}

/// `SPEC` with the output dependencies changed by `edit`.
pub fn with_dependencies(
    edit: impl FnOnce(&mut Vec<(&'static str, &'static [&'static str])>),
) -> ModelSpec {
    let mut deps = SPEC.output_dependencies.to_vec();
    edit(&mut deps);
    ModelSpec {
        output_dependencies: deps.leak(),
        ..SPEC
    }
}

/// `SPEC` with `types` as its enumeration types.
pub fn with_types(types: Vec<EnumerationTypeSpec>) -> ModelSpec {
    ModelSpec {
        enumeration_types: types.leak(),
        ..SPEC
    }
}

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
        event_indicators: 1,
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
