//! SwingKnee's interface: one table of variables, the single source of truth for
//! the value references, the get/set dispatch and modelDescription.xml (written
//! from this table by `scripts/package`). Code refers to a variable by name
//! through [`vr`], which is evaluated at compile time: a misspelt name does not
//! compile, and no value reference is written twice.
//!
//! Real value references are contiguous from 0, so an instance keeps its Real
//! values in one array indexed by value reference (likewise Integers and
//! Booleans); `tests` check this.

use fmi_description::{
    Causality, ModelSpec, StateSpec, UnitSpec, Variability, VariableKind, VariableSpec,
};

use crate::table;
use fmi_description::rows::{real, selector, text_parameter};
use fmi_description::units;
use swingknee_model::damper::DEFAULT_FRICTION_VELOCITY;
use swingknee_model::loads::ThighParams;
use swingknee_model::{
    ExtensionStop, HydraulicDamper, LegParams, MrDamper, MrField, SpencerDamper,
    DEFAULT_MAX_SUBSTEP, DEFAULT_TOLERANCE,
};

use Causality::{Input, Local, Output, Parameter};
use Variability::{Continuous, Fixed, Tunable};

const LEG: LegParams = LegParams::PAPER;
const STOP: ExtensionStop = ExtensionStop::DEFAULT;
const THIGH: ThighParams = ThighParams::PAPER;
const MR: MrDamper = MrDamper::TABLE_2;
const HYDRAULIC: HydraulicDamper = HydraulicDamper::TABLE_2;
const FIELD: MrField = MrField::OFF;
const SPENCER: SpencerDamper = SpencerDamper::KNEE;

/// Every variable, in modelDescription order.
pub const VARIABLES: &[VariableSpec] = &[
    real("c_o", 0, Parameter, Tunable, Some("N.s/m"), Some(MR.c_o), Some(0.0), "MR damper (Bingham, Eq. 4): viscous damping coefficient (0 to 1e8)"),
    real("f_c", 1, Parameter, Tunable, Some("N"), Some(MR.f_c), Some(0.0), "MR damper: yield (friction) force, multiplies the smoothed sgn of the damper velocity (0 to 1e6)"),
    real("f_o", 2, Parameter, Tunable, Some("N"), Some(MR.f_o), None, "MR damper: force offset (accumulator); in the physical convention tension positive, so f_o < 0 pushes the pins apart (-1e6 to 1e6)"),
    real("K", 3, Parameter, Tunable, Some("N/m"), Some(HYDRAULIC.k), Some(0.0), "Hydraulic damper (spring-damper, Eq. 5): spring stiffness (0 to 1e9)"),
    real("l_o", 4, Parameter, Tunable, Some("m"), Some(HYDRAULIC.l_o), Some(0.0), "Hydraulic damper: spring free length (0 to 100)"),
    real("C", 5, Parameter, Tunable, Some("N.s/m"), Some(HYDRAULIC.c), Some(0.0), "Hydraulic damper: damping coefficient (0 to 1e8)"),
    real("l1", 6, Parameter, Fixed, Some("m"), Some(LEG.l1), None, "Thigh length, hip to knee (> 0)"),
    real("m2", 7, Parameter, Fixed, Some("kg"), Some(LEG.m2), None, "Shank-and-foot mass (> 0)"),
    real("a2", 8, Parameter, Fixed, Some("m"), Some(LEG.a2), None, "Knee to shank centre of mass (> 0)"),
    real("I2", 9, Parameter, Fixed, Some("kg.m2"), Some(LEG.i2), None, "Shank moment of inertia about its centre of mass (> 0)"),
    real("s", 10, Parameter, Fixed, Some("m"), Some(LEG.s), None, "Damper thigh pin: offset posterior of the knee, perpendicular to the thigh (> 0)"),
    real("b", 11, Parameter, Fixed, Some("m"), Some(LEG.b), None, "Damper shank pin: offset below the knee along the shank (> 0)"),
    real("g", 12, Parameter, Fixed, Some("m/s2"), Some(LEG.g), Some(0.0), "Gravitational acceleration, along -y"),
    real("stop_stiffness", 13, Parameter, Fixed, Some("N/m"), Some(STOP.stiffness), Some(0.0), "Extension stop: pad stiffness"),
    real("stop_damping", 14, Parameter, Fixed, Some("N.s/m"), Some(STOP.damping), Some(0.0), "Extension stop: pad damping"),
    real("stop_lever_arm", 15, Parameter, Fixed, Some("m"), Some(STOP.lever_arm), None, "Extension stop: pad distance from the knee axis (> 0)"),
    real("friction_velocity", 16, Parameter, Fixed, Some("m/s"), Some(DEFAULT_FRICTION_VELOCITY), None, "Velocity scale of the smoothed friction sgn(v) = tanh(v / friction_velocity) (> 0)"),
    real("max_substep", 17, Parameter, Fixed, Some("s"), Some(DEFAULT_MAX_SUBSTEP), None, "With integrator = 2 (fixed RK4): the largest internal substep; each communication step is cut into equal substeps no longer than this (> 0)"),
    real("shank_angle_start", 18, Parameter, Fixed, Some("rad"), Some(-0.876155), None, "Shank angle at the start time (default: Winter's toe-off)"),
    real("shank_angular_velocity_start", 19, Parameter, Fixed, Some("rad/s"), Some(-2.41), None, "Shank angular velocity at the start time (default: Winter's toe-off)"),
    real("amplitude_scale", 20, Parameter, Fixed, None, Some(1.0), None, "Built-in thigh sources: amplitude scale A_s of the thigh angle (> 0)"),
    real("frequency_scale", 21, Parameter, Fixed, None, Some(1.0), None, "Built-in thigh sources: frequency scale F_s, theta(t) = A_s theta0(F_s t) (> 0)"),
    real("thigh_angle", 22, Input, Continuous, Some("rad"), Some(0.0), None, "Thigh angle from the downward vertical, positive forward (knee anterior of the hip)"),
    real("thigh_angular_velocity", 23, Input, Continuous, Some("rad/s"), Some(0.0), None, "Thigh angular velocity (used when thigh_derivatives = inputs)"),
    real("thigh_angular_acceleration", 24, Input, Continuous, Some("rad/s2"), Some(0.0), None, "Thigh angular acceleration (used when thigh_derivatives = inputs)"),
    real("hip_acceleration_x", 25, Input, Continuous, Some("m/s2"), Some(0.0), None, "Hip horizontal acceleration, forward positive"),
    real("hip_acceleration_y", 26, Input, Continuous, Some("m/s2"), Some(0.0), None, "Hip vertical acceleration, up positive"),
    real("knee_angle", 27, Output, Continuous, Some("rad"), None, None, "Knee flexion, thigh_angle - shank_angle; 0 = full extension, positive flexed"),
    real("shank_angle", 28, Output, Continuous, Some("rad"), None, None, "Shank angle from the downward vertical, positive forward"),
    real("shank_angular_velocity", 29, Output, Continuous, Some("rad/s"), None, None, "Shank angular velocity, positive forward"),
    real("damper_length", 30, Output, Continuous, Some("m"), None, None, "Damper length between its pins"),
    real("damper_velocity", 31, Output, Continuous, Some("m/s"), None, None, "Damper lengthening rate"),
    real("damper_force", 32, Output, Continuous, Some("N"), None, None, "Damper axial force, positive in tension (pins pulled together, flexing the knee)"),
    real("knee_torque", 33, Output, Continuous, Some("N.m"), None, None, "The damper's torque about the knee, positive in the flexion direction"),
    real("stop_force", 34, Output, Continuous, Some("N"), None, None, "Extension-stop pad force (>= 0)"),
    real("m1", 35, Parameter, Fixed, Some("kg"), Some(THIGH.m1), None, "Thigh mass, for hip_torque only (> 0)"),
    real("a1", 36, Parameter, Fixed, Some("m"), Some(THIGH.a1), Some(0.0), "Hip to thigh centre of mass, for hip_torque only"),
    real("I1", 37, Parameter, Fixed, Some("kg.m2"), Some(THIGH.i1), None, "Thigh moment of inertia about its centre of mass, for hip_torque only (> 0)"),
    real("knee_force_x", 38, Output, Continuous, Some("N"), None, None, "Knee joint's force on the thigh, world frame, forward positive"),
    real("knee_force_y", 39, Output, Continuous, Some("N"), None, None, "Knee joint's force on the thigh, world frame, up positive"),
    real("knee_moment_on_thigh", 40, Output, Continuous, Some("N.m"), None, None, "Moment of the damper and the extension stop on the thigh about the knee, counter-clockwise seen from the right (thigh-forward) positive"),
    real("hip_torque", 41, Output, Continuous, Some("N.m"), None, None, "Hip torque that moves the thigh as prescribed (first row of the paper's Eq. 1), counter-clockwise (hip flexion) positive"),
    real("der(shank_angle)", 42, Local, Continuous, Some("rad/s"), None, None, "Time derivative of the continuous state shank_angle (Model Exchange; equals shank_angular_velocity)"),
    real("der(shank_angular_velocity)", 43, Local, Continuous, Some("rad/s2"), None, None, "Shank angular acceleration: the time derivative of the continuous state shank_angular_velocity (Model Exchange)"),
    real("tolerance", 44, Parameter, Fixed, None, Some(DEFAULT_TOLERANCE), None, "With integrator = 1 (adaptive, Co-Simulation): the relative tolerance of each internal step (1e-12 to 1e-2); fmi2SetupExperiment's tolerance, when defined, is set here"),
    VariableSpec {
        name: "damper_command",
        value_reference: 45,
        description: "MR damper (damper = 1): the normalised coil command, 0 = off to 1 = full field, held over each step; it acts through the field (field_c_o, field_f_c, field_saturation, field_time_constant), and changes nothing while both gains are 0 (the default)",
        causality: Input,
        variability: Continuous,
        initial: None,
        kind: VariableKind::Real {
            unit: None,
            display_unit: None,
            start: Some(0.0),
            min: Some(0.0),
            max: Some(1.0),
        },
    },
    real("field_c_o", 46, Parameter, Tunable, Some("N.s/m"), Some(FIELD.c_o_gain), Some(0.0), "Commanded MR damper: viscous coefficient added to c_o at full field (0 to 1e8; 0: no field effect)"),
    real("field_f_c", 47, Parameter, Tunable, Some("N"), Some(FIELD.f_c_gain), Some(0.0), "Commanded MR damper: yield force added to f_c at full field (0 to 1e6; 0: no field effect)"),
    real("field_saturation", 48, Parameter, Tunable, None, Some(FIELD.saturation), None, "Commanded MR damper: saturation k of the field's effect, s(z) = tanh(k z) / tanh(k) of the gains at field level z (> 0, at most 50)"),
    real("field_time_constant", 49, Parameter, Tunable, Some("s"), Some(FIELD.time_constant), Some(0.0), "Commanded MR damper: time constant of the field's first-order lag behind the command (>= 0; 0: the field follows at once)"),
    real("field_level", 50, Output, Continuous, None, None, None, "Commanded MR damper: the field level z in [0, 1], the command lagged (tau z' = damper_command - z); it starts settled at the command of initialization"),
    real("spencer_c0", 51, Parameter, Tunable, Some("N.s/m"), Some(SPENCER.c0), None, "Spencer MR damper (damper = 3, modified Bouc-Wen): dashpot c0 of the Bouc-Wen branch (> 0, at most 1e8); the defaults are Spencer et al. 1997's shape with the Table 2 MR damper's forces"),
    real("spencer_k0", 52, Parameter, Tunable, Some("N/m"), Some(SPENCER.k0), Some(0.0), "Spencer damper: spring k0 of the Bouc-Wen branch (0 to 1e9)"),
    real("spencer_c1", 53, Parameter, Tunable, Some("N.s/m"), Some(SPENCER.c1), None, "Spencer damper: series dashpot c1, the force's roll-off at low stroke rates (> 0, at most 1e8)"),
    real("spencer_k1", 54, Parameter, Tunable, Some("N/m"), Some(SPENCER.k1), Some(0.0), "Spencer damper: accumulator stiffness k1; the accumulator's force is k1 (damper_length - spencer_x0) (0 to 1e9)"),
    real("spencer_x0", 55, Parameter, Tunable, Some("m"), Some(SPENCER.x0), None, "Spencer damper: the accumulator's free length x0 (-100 to 100)"),
    real("spencer_alpha", 56, Parameter, Tunable, Some("N/m"), Some(SPENCER.alpha), Some(0.0), "Spencer damper: hysteretic force per metre of the hysteretic variable, alpha (0 to 1e9)"),
    real("spencer_gamma", 57, Parameter, Tunable, None, Some(SPENCER.gamma), Some(0.0), "Spencer damper: shape gamma, m^-n (0 to 1e12)"),
    real("spencer_beta", 58, Parameter, Tunable, None, Some(SPENCER.beta), Some(0.0), "Spencer damper: shape beta, m^-n (0 to 1e12)"),
    real("spencer_A", 59, Parameter, Tunable, None, Some(SPENCER.a), Some(0.0), "Spencer damper: shape A (0 to 1e12)"),
    real("spencer_n", 60, Parameter, Tunable, None, Some(SPENCER.n), None, "Spencer damper: the hysteresis' sharpness exponent n (1 to 10)"),
    real("damper_deflection", 61, Output, Continuous, Some("m"), None, None, "Spencer damper: the Bouc-Wen branch's deflection d = x - y, a continuous state (0 at rest; 0 throughout for the other dampers)"),
    real("damper_hysteresis", 62, Output, Continuous, Some("m"), None, None, "Spencer damper: the hysteretic variable z, a continuous state (0 at rest; 0 throughout for the other dampers)"),
    real("der(damper_deflection)", 63, Local, Continuous, Some("m/s"), None, None, "Time derivative of the continuous state damper_deflection (Model Exchange)"),
    real("der(damper_hysteresis)", 64, Local, Continuous, Some("m/s"), None, None, "Time derivative of the continuous state damper_hysteresis (Model Exchange)"),
    selector("damper", 0, 1, 3, "Which damper acts: 1 = MR (c_o, f_c, f_o), 2 = hydraulic (K, l_o, C), 3 = Spencer MR (the spencer_ parameters; two more continuous states)"),
    selector("force_convention", 1, 1, 2, "1 = physical (damping always dissipates), 2 = paper-literal (both formulas fed into the paper's Eq. 3 as printed)"),
    selector("thigh_source", 2, 1, 3, "Thigh motion: 1 = the inputs, 2 = built-in Winter data, 3 = built-in Eq. (7) fit"),
    selector("thigh_derivatives", 3, 1, 2, "With thigh_source = inputs: 1 = use the velocity and acceleration inputs, 2 = estimate them from thigh_angle alone"),
    selector("integrator", 4, 1, 2, "Co-Simulation's internal integrator: 1 = adaptive Dormand-Prince 5(4) at the tolerance, communication points from its dense output; 2 = fixed-step RK4 at max_substep"),
    text_parameter("gait_file", 0, "", "A swing CSV with the columns of resources/winter_swing.csv (as swingknee gait writes them), a path or a file: URI, read when set, in place of the built-in Winter data; empty (default): the built-in data (thigh_source 2 and 3)"),
    VariableSpec {
        name: "stop_enabled",
        value_reference: 0,
        description: "Whether the extension stop acts",
        causality: Parameter,
        variability: Fixed,
        initial: None,
        kind: VariableKind::Boolean {
            start: Some(STOP.enabled),
        },
    },
];

/// Units: SI, angles in rad with deg display units.
pub const UNITS: &[UnitSpec] = &[
    units::RAD,
    units::RAD_PER_S,
    units::RAD_PER_S2,
    units::M,
    units::M_PER_S,
    units::M_PER_S2,
    units::S,
    units::KG,
    units::KG_M2,
    units::N,
    units::N_M,
    units::N_PER_M,
    units::N_S_PER_M,
];

/// What the loads at one instant depend on: the knee's angle and rate, and
/// the Spencer damper's state.
const LOADS_DEPEND_ON: &[&str] = &[
    "thigh_angle",
    "thigh_angular_velocity",
    "shank_angle",
    "shank_angular_velocity",
    "damper_deflection",
    "damper_hysteresis",
];
/// What the shank's acceleration, and the loads that need it, depend on.
const EVERY_KNOWN: &[&str] = &[
    "thigh_angle",
    "thigh_angular_velocity",
    "thigh_angular_acceleration",
    "hip_acceleration_x",
    "hip_acceleration_y",
    "shank_angle",
    "shank_angular_velocity",
    "damper_deflection",
    "damper_hysteresis",
];

/// The continuous states of Model Exchange: the shank's angle and velocity,
/// the Spencer damper's deflection and hysteretic variable (constant 0 for
/// the other dampers).
const STATES: &[StateSpec] = &[
    StateSpec {
        state: "shank_angle",
        derivative: "der(shank_angle)",
        dependencies: &["shank_angular_velocity"],
    },
    StateSpec {
        state: "shank_angular_velocity",
        derivative: "der(shank_angular_velocity)",
        dependencies: EVERY_KNOWN,
    },
    StateSpec {
        state: "damper_deflection",
        derivative: "der(damper_deflection)",
        dependencies: LOADS_DEPEND_ON,
    },
    StateSpec {
        state: "damper_hysteresis",
        derivative: "der(damper_hysteresis)",
        dependencies: LOADS_DEPEND_ON,
    },
];

/// The loads the knee puts on the thigh, for a gait model's thigh: an FMI 3.0
/// terminal beside the thigh motion's ([`crate::table::THIGH_MOTION`]).
pub const LIMB_LOADS: fmi_description::fmi3::TerminalSpec = fmi_description::fmi3::TerminalSpec {
    name: "limbLoads",
    description: "The knee joint's force on the thigh (N, world frame, forward and up positive) and the moment of the damper and the stop on the thigh about the knee (N.m, counter-clockwise seen from the right positive)",
    members: &[
        ("knee_force_x", "kneeForceX"),
        ("knee_force_y", "kneeForceY"),
        ("knee_moment_on_thigh", "kneeMomentOnThigh"),
    ],
};

/// The event indicators, in the order of fmi2GetEventIndicators.
pub const EVENT_INDICATORS: &[&str] = &["knee_angle"];

/// The SwingKnee FMU's model description table.
pub static MODEL: ModelSpec = table::model(
    "SwingKnee",
    "Swing phase of a single-axis prosthetic knee with an MR (Bingham or Spencer) or hydraulic damper and an extension stop; thigh prescribed, shank free",
    UNITS,
    VARIABLES,
    &[
        ("knee_angle", &["thigh_angle", "shank_angle"]),
        ("shank_angle", &["shank_angle"]),
        ("shank_angular_velocity", &["shank_angular_velocity"]),
        ("damper_length", &["thigh_angle", "shank_angle"]),
        ("damper_velocity", LOADS_DEPEND_ON),
        ("damper_force", LOADS_DEPEND_ON),
        ("knee_torque", LOADS_DEPEND_ON),
        ("stop_force", LOADS_DEPEND_ON),
        ("knee_force_x", EVERY_KNOWN),
        ("knee_force_y", EVERY_KNOWN),
        ("knee_moment_on_thigh", LOADS_DEPEND_ON),
        ("hip_torque", EVERY_KNOWN),
        // The field level is a state of Co-Simulation's steps, not a
        // function of any input or state at the instant.
        ("field_level", &[]),
        ("damper_deflection", &["damper_deflection"]),
        ("damper_hysteresis", &["damper_hysteresis"]),
    ],
    table::Abilities {
        can_interpolate_inputs: true,
        max_output_derivative_order: 0,
        directional_derivatives: true,
        states: STATES,
        event_indicators: EVENT_INDICATORS,
        tolerance: Some(DEFAULT_TOLERANCE),
    },
);

/// The array index (= value reference) of the SwingKnee variable called
/// `name`, evaluated at compile time: `slot!("c_o")`.
#[macro_export]
macro_rules! slot {
    ($name:literal) => {
        const { $crate::swingknee::variables::vr($name) as usize }
    };
}

fmi_description::lookups!();

/// Real start values, indexed by value reference.
pub fn real_starts() -> Vec<f64> {
    crate::values::Values::start(&MODEL).reals
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_are_the_models_defaults() {
        let starts = real_starts();
        assert_eq!(starts[vr("c_o") as usize], 169.845);
        assert_eq!(starts[vr("K") as usize], 816.508);
        let toe_off = swingknee_model::GaitTable::winter().toe_off_state();
        assert_eq!(
            starts[vr("shank_angle_start") as usize],
            toe_off.shank_angle
        );
        assert_eq!(
            starts[vr("shank_angular_velocity_start") as usize],
            toe_off.shank_angular_velocity
        );
    }
}
