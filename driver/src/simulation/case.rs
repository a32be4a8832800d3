//! What one swing simulation is: the damper and its parameters, the force
//! convention, the thigh motion, the time grid.

use std::sync::Arc;

use swingknee_model::{
    Controller, ForceConvention, GaitTable, HydraulicDamper, MrDamper, MrField, ShankState,
    SpencerDamper,
};

/// Which damper, with its three parameters (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DamperParams {
    /// MR (Bingham): c_o N s/m, f_c N, f_o N.
    Mr {
        /// Viscous coefficient, N s/m.
        c_o: f64,
        /// Yield force, N.
        f_c: f64,
        /// Offset force, N.
        f_o: f64,
    },
    /// Hydraulic: K N/m, l_o m, C N s/m.
    Hydraulic {
        /// Stiffness, N/m.
        k: f64,
        /// Free length, m.
        l_o: f64,
        /// Damping, N s/m.
        c: f64,
    },
}

/// The two damper kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DamperKind {
    /// MR damper (c_o, f_c, f_o).
    Mr,
    /// Hydraulic damper (K, l_o, C).
    Hydraulic,
}

impl DamperKind {
    /// The FMU's variable names of the three parameters, in order.
    pub fn parameter_names(self) -> [&'static str; 3] {
        match self {
            DamperKind::Mr => ["c_o", "f_c", "f_o"],
            DamperKind::Hydraulic => ["K", "l_o", "C"],
        }
    }

    /// Their units.
    pub fn parameter_units(self) -> [&'static str; 3] {
        match self {
            DamperKind::Mr => ["N s/m", "N", "N"],
            DamperKind::Hydraulic => ["N/m", "m", "N s/m"],
        }
    }

    /// The paper's Table 1 bounds.
    pub fn table_1_bounds(self) -> [(f64, f64); 3] {
        match self {
            DamperKind::Mr => [(0.0, 1000.0), (0.0, 200.0), (-300.0, 250.0)],
            DamperKind::Hydraulic => [(100.0, 1500.0), (0.0, 0.208), (0.0, 50.0)],
        }
    }

    /// Whether each parameter is physically non-negative: a damping,
    /// stiffness, length or yield force below 0 has no meaning, while the MR
    /// damper's force offset f_o may take either sign (an accumulator pushing
    /// the pins apart is negative).
    pub fn non_negative(self) -> [bool; 3] {
        match self {
            DamperKind::Mr => [true, true, false],
            DamperKind::Hydraulic => [true, true, true],
        }
    }

    /// The paper's Table 2 optimum (the model's `TABLE_2` dampers).
    pub fn table_2(self) -> [f64; 3] {
        let MrDamper { c_o, f_c, f_o } = MrDamper::TABLE_2;
        let HydraulicDamper { k, l_o, c } = HydraulicDamper::TABLE_2;
        match self {
            DamperKind::Mr => [c_o, f_c, f_o],
            DamperKind::Hydraulic => [k, l_o, c],
        }
    }

    /// "MR" or "hydraulic".
    pub fn label(self) -> &'static str {
        match self {
            DamperKind::Mr => "MR",
            DamperKind::Hydraulic => "hydraulic",
        }
    }
}

impl DamperParams {
    /// Parameters of `kind` in the order of [`DamperKind::parameter_names`].
    pub fn new(kind: DamperKind, p: [f64; 3]) -> Self {
        match kind {
            DamperKind::Mr => DamperParams::Mr {
                c_o: p[0],
                f_c: p[1],
                f_o: p[2],
            },
            DamperKind::Hydraulic => DamperParams::Hydraulic {
                k: p[0],
                l_o: p[1],
                c: p[2],
            },
        }
    }

    /// The kind.
    pub fn kind(&self) -> DamperKind {
        match self {
            DamperParams::Mr { .. } => DamperKind::Mr,
            DamperParams::Hydraulic { .. } => DamperKind::Hydraulic,
        }
    }

    /// The three values, in the order of [`DamperKind::parameter_names`].
    pub fn values(&self) -> [f64; 3] {
        match *self {
            DamperParams::Mr { c_o, f_c, f_o } => [c_o, f_c, f_o],
            DamperParams::Hydraulic { k, l_o, c } => [k, l_o, c],
        }
    }

    /// The model's damper with these parameters.
    pub fn to_model(&self) -> swingknee_model::Damper {
        match *self {
            DamperParams::Mr { c_o, f_c, f_o } => {
                swingknee_model::Damper::Mr(MrDamper { c_o, f_c, f_o })
            }
            DamperParams::Hydraulic { k, l_o, c } => {
                swingknee_model::Damper::Hydraulic(HydraulicDamper { k, l_o, c })
            }
        }
    }
}

/// The thigh motion of a case.
#[derive(Debug, Clone, PartialEq)]
pub enum ThighChoice {
    /// The FMU's built-in Winter data (thigh_source = 2), scaled.
    Winter {
        /// A_s.
        amplitude: f64,
        /// F_s.
        frequency: f64,
    },
    /// The FMU's built-in Eq. (7) fit (thigh_source = 3), scaled.
    Harmonic {
        /// A_s.
        amplitude: f64,
        /// F_s.
        frequency: f64,
    },
    /// A user's gait table, fed through the FMU's inputs (thigh_source = 1).
    Table(Arc<GaitTable>),
}

/// One swing to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct SwingCase {
    /// The damper.
    pub damper: DamperParams,
    /// The force convention.
    pub convention: ForceConvention,
    /// The thigh motion.
    pub thigh: ThighChoice,
    /// The shank's state at t = 0.
    pub initial: ShankState,
    /// End time, s.
    pub t_end: f64,
    /// Communication step, s.
    pub step: f64,
    /// A controller commanding the MR damper, if any (then `damper` is its
    /// field-off damper).
    pub control: Option<Control>,
    /// The Spencer MR damper that acts instead of `damper`, if any (then
    /// `damper` is the MR damper it is compared with, not simulated).
    pub spencer: Option<SpencerDamper>,
}

/// The knee a swing simulates: its damper, the controller commanding it (if
/// any), and the Spencer damper acting instead of it (if any): what a grid
/// of gaits varies nothing of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knee {
    /// The damper ([`SwingCase::damper`]).
    pub damper: DamperParams,
    /// Its controller ([`SwingCase::control`]).
    pub control: Option<Control>,
    /// The Spencer damper instead ([`SwingCase::spencer`]).
    pub spencer: Option<SpencerDamper>,
}

impl Knee {
    /// The passive `damper`.
    pub fn passive(damper: DamperParams) -> Self {
        Self {
            damper,
            control: None,
            spencer: None,
        }
    }
}

/// A commanded MR damper: how its field changes it, and the controller
/// (SwingController.fmu's law) that commands it every communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// The field's gains, shape and lag (SwingKnee's field_* parameters).
    pub field: MrField,
    /// The law.
    pub law: Controller,
}

/// What must match for an FMU instance initialised for one case to be reused
/// for another by restoring its saved state: everything but the damper's
/// (tunable) parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct InstanceKey {
    /// The damper kind.
    pub kind: DamperKind,
    /// The convention.
    pub convention: ForceConvention,
    /// The thigh motion.
    pub thigh: ThighChoice,
    /// The initial state.
    pub initial: ShankState,
    /// Whether the Spencer damper acts.
    pub spencer: bool,
}

impl SwingCase {
    /// The reuse key.
    pub fn key(&self) -> InstanceKey {
        InstanceKey {
            kind: self.damper.kind(),
            convention: self.convention,
            thigh: self.thigh.clone(),
            initial: self.initial,
            spencer: self.spencer.is_some(),
        }
    }

    /// The model's damper that acts: the Spencer damper if the case has
    /// one, else `damper`'s.
    pub fn acting_damper(&self) -> swingknee_model::Damper {
        self.spencer
            .map_or(self.damper.to_model(), swingknee_model::Damper::Spencer)
    }
}
