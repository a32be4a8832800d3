//! What the driver needs of SwingKnee's interface: every variable it reads
//! or writes, with the causality and unit it must have (checked when the FMU
//! is opened), and their value references once looked up.

/// A variable the driver needs: (name, causality, unit).
pub(super) type Required = (&'static str, &'static str, Option<&'static str>);

/// Every variable the driver reads or writes.
pub(super) const REQUIRED: [Required; 41] = [
    ("c_o", "parameter", Some("N.s/m")),
    ("f_c", "parameter", Some("N")),
    ("f_o", "parameter", Some("N")),
    ("K", "parameter", Some("N/m")),
    ("l_o", "parameter", Some("m")),
    ("C", "parameter", Some("N.s/m")),
    ("damper", "parameter", None),
    ("force_convention", "parameter", None),
    ("thigh_source", "parameter", None),
    ("thigh_derivatives", "parameter", None),
    ("amplitude_scale", "parameter", None),
    ("frequency_scale", "parameter", None),
    ("shank_angle_start", "parameter", Some("rad")),
    ("shank_angular_velocity_start", "parameter", Some("rad/s")),
    ("thigh_angle", "input", Some("rad")),
    ("thigh_angular_velocity", "input", Some("rad/s")),
    ("thigh_angular_acceleration", "input", Some("rad/s2")),
    ("hip_acceleration_x", "input", Some("m/s2")),
    ("hip_acceleration_y", "input", Some("m/s2")),
    ("knee_angle", "output", Some("rad")),
    ("shank_angle", "output", Some("rad")),
    ("shank_angular_velocity", "output", Some("rad/s")),
    ("damper_length", "output", Some("m")),
    ("damper_velocity", "output", Some("m/s")),
    ("damper_force", "output", Some("N")),
    ("stop_force", "output", Some("N")),
    ("damper_command", "input", None),
    ("field_c_o", "parameter", Some("N.s/m")),
    ("field_f_c", "parameter", Some("N")),
    ("field_saturation", "parameter", None),
    ("field_time_constant", "parameter", Some("s")),
    ("spencer_c0", "parameter", Some("N.s/m")),
    ("spencer_k0", "parameter", Some("N/m")),
    ("spencer_c1", "parameter", Some("N.s/m")),
    ("spencer_k1", "parameter", Some("N/m")),
    ("spencer_x0", "parameter", Some("m")),
    ("spencer_alpha", "parameter", Some("N/m")),
    ("spencer_gamma", "parameter", None),
    ("spencer_beta", "parameter", None),
    ("spencer_A", "parameter", None),
    ("spencer_n", "parameter", None),
];

/// The Spencer damper's parameters, in [`swingknee_model::SpencerDamper`]'s
/// field order.
pub(super) const SPENCER_PARAMETERS: [&str; 10] = [
    "spencer_c0",
    "spencer_k0",
    "spencer_c1",
    "spencer_k1",
    "spencer_x0",
    "spencer_alpha",
    "spencer_gamma",
    "spencer_beta",
    "spencer_A",
    "spencer_n",
];

/// Value references of the variables in [`REQUIRED`], in that order.
#[derive(Debug, Clone, Copy)]
pub(super) struct Vrs(pub(super) [u32; REQUIRED.len()]);

impl Vrs {
    pub(super) fn of(&self, name: &str) -> u32 {
        let i = REQUIRED.iter().position(|(n, _, _)| *n == name);
        self.0[i.expect("REQUIRED lists every name the driver uses")]
    }
}
