//! A small but complete variable table: every variable kind, the causalities
//! independent, parameter, calculatedParameter, input, output and local, an enumeration
//! type, units with display units, log categories and output dependencies. Declared as a
//! `static`, which proves that the table types are const-constructible the way the FMU
//! crate needs.
//!
//! [`ME_SPEC`] (in `me`) is the same table with Model Exchange: two continuous states
//! appended.

mod me;

pub use me::*;

use fmi_description::{
    BaseUnitExponents, Causality, CoSimulationCapabilities, DefaultExperimentSpec, DisplayUnitSpec,
    EnumItemSpec, EnumerationTypeSpec, Initial, ModelSpec, UnitSpec, Variability, VariableKind,
    VariableSpec,
};

pub(crate) const fn real(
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

pub(crate) const fn var(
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
    event_indicators: &[],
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
