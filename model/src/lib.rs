//! # swingknee-model: the swing phase of a single-axis prosthetic knee
//!
//! The amputee's swing leg as a two-link chain: the thigh moves as prescribed
//! (measured or synthetic), the shank swings freely about a single-axis knee
//! under gravity, the knee's acceleration, a damper between a thigh pin (offset
//! `s`) and a shank pin (offset `b`), and an extension stop. Pure, safe Rust with
//! no FMI types: the FMU (fmu/) and the driver (driver/) wrap this crate and hold
//! no physics of their own.
//!
//! ## Units and conventions
//! * SI throughout: m, kg, s, N, rad (degrees only for display, by callers).
//! * World frame: x forward (direction of walking), y up; gravity along -y.
//! * Segment angles are measured from the **downward vertical**, positive
//!   **forward** (counter-clockwise seen from the subject's right side), as in
//!   Winter's data (`data/PROVENANCE.md`): thigh theta_t, shank theta_s.
//! * Knee flexion theta_k = theta_t - theta_s, positive flexed, 0 fully extended.
//! * Damper force: axial, **positive in tension** (pins pulled together, flexing
//!   the knee). Knee torques: positive in the **flexion** direction.
//! * Time: seconds from toe-off.
//!
//! The derivation of the equation of motion and where it departs from the
//! paper's Eqs. (2)-(5) are in `docs/model.md`; see [`dynamics`].
//!
//! ## Use
//! ```
//! use swingknee_model::{simulate, GaitTable, SwingConfig, Damper, MrDamper, swing_metrics, DEFAULT_WINDOW};
//! let gait = GaitTable::winter();
//! let config = SwingConfig { damper: Damper::Mr(MrDamper::TABLE_2), ..SwingConfig::default() };
//! let trajectory = simulate(&config, &gait.thigh()?, gait.toe_off_state(), gait.end_time(), 1e-3)?;
//! let m = swing_metrics(&trajectory, &gait.normal()?, DEFAULT_WINDOW)?;
//! assert!(m.max_flexion.to_degrees() > 0.0);
//! # Ok::<(), swingknee_model::ModelError>(())
//! ```
#![forbid(unsafe_code)]

mod commanded;
pub mod controller;
pub mod damper;
mod dopri;
pub mod dynamics;
mod error;
mod estimator;
pub mod field;
pub mod gait_data;
pub mod geometry;
pub mod gradient;
pub mod harmonic;
pub mod integrator;
pub mod loads;
pub mod metrics;
mod params;
pub mod simulate;
pub mod spencer;
pub mod spline;
pub mod stop;
pub mod swing;
pub mod thigh;

pub use commanded::CommandedSwing;
pub use controller::{
    closed_loop, CadenceSchedule, ControlledSwing, Controller, ControllerState, PhaseGains,
};
pub use damper::{Damper, DamperForce, ForceConvention, HydraulicDamper, MrDamper};
pub use dynamics::{knee_loads, knee_loads_in, KneeLoads};
pub use error::ModelError;
pub use estimator::AngleHistory;
pub use field::MrField;
pub use gait_data::{GaitTable, NormalGait, WINTER_STRIDE_PERIOD};
pub use gradient::{acceleration_gradient, acceleration_gradient_in, AccelerationGradient};
pub use harmonic::HarmonicFit;
pub use integrator::{Integrator, Work, DEFAULT_TOLERANCE};
pub use metrics::{
    normal_metrics, swing_metrics, NormalMetrics, SwingMetrics, Window, DEFAULT_WINDOW,
};
pub use params::LegParams;
pub use simulate::{simulate, simulate_with_work, Observed, Sample, Trajectory};
pub use spencer::{DamperState, SpencerDamper};
pub use stop::{ExtensionStop, StopPhase};
pub use swing::{
    AcceptedStep, Continuation, FullExtension, ShankState, StepReport, Swing, SwingEvents,
    MAX_SUBSTEPS_PER_STEP,
};
pub use thigh::{
    ExtrapolatedInputs, HarmonicThigh, SampledThigh, Scaled, ThighInputs, ThighMotion, ThighRates,
};

/// Default largest RK4 substep, s ([`Integrator::FixedRk4`]). Keeps the
/// knee-angle error on Winter's swing far below 0.01 deg (tests/convergence.rs).
pub const DEFAULT_MAX_SUBSTEP: f64 = 5e-4;

/// The knee rate, rad/s, that bounds the Spencer damper's stroke rate in
/// [`SwingConfig::stable_step`] (a swing's peak is some 8 rad/s).
const SPENCER_KNEE_RATE_BOUND: f64 = 20.0;

/// Default output (communication) interval, s.
pub const DEFAULT_OUTPUT_STEP: f64 = 1e-3;

/// Everything about the leg and the knee that stays fixed during a swing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingConfig {
    /// Geometry and inertia.
    pub leg: LegParams,
    /// The damper and its parameters.
    pub damper: Damper,
    /// How the damper formulas become a force (docs/model.md, note 4).
    pub convention: ForceConvention,
    /// The extension stop.
    pub stop: ExtensionStop,
    /// Velocity scale of the smoothed friction sgn, m/s.
    pub friction_velocity: f64,
    /// Largest RK4 substep, s (used by [`Integrator::FixedRk4`]).
    pub max_substep: f64,
    /// The integrator.
    pub integrator: Integrator,
}

impl Default for SwingConfig {
    /// The paper's leg, its Table 2 MR damper, the physical convention, the
    /// default stop, friction scale, substep and integrator.
    fn default() -> Self {
        Self {
            leg: LegParams::default(),
            damper: Damper::Mr(MrDamper::TABLE_2),
            convention: ForceConvention::Physical,
            stop: ExtensionStop::default(),
            friction_velocity: damper::DEFAULT_FRICTION_VELOCITY,
            max_substep: DEFAULT_MAX_SUBSTEP,
            integrator: Integrator::default(),
        }
    }
}

impl SwingConfig {
    /// Checks every parameter's physical range; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.leg.validate()?;
        self.damper.validate()?;
        self.stop.validate()?;
        damper::validate_friction_velocity(self.friction_velocity)?;
        params::positive("max_substep", self.max_substep)?;
        self.integrator.validate()
    }

    /// The RK4 substep actually used: `max_substep`, or less where the damper or
    /// the stop is so stiff that fixed-step RK4 would be unstable at it.
    ///
    /// Linearised about any state, the shank is a damped oscillator with rate
    /// `lambda = (c r^2 + c_stop r_b^2) / I_K` and frequency
    /// `omega = sqrt((k r^2 + k_stop r_b^2) / I_K)`, where `c` is the damper's
    /// largest viscous slope (MR: c_o + f_c / friction_velocity, the steepest
    /// slope of the smoothed friction; hydraulic: C), `k` its stiffness
    /// (hydraulic K), and `r <= s b / |b - s|` bounds the moment arm over all
    /// knee angles. RK4's stability region reaches 2.78 on the negative real
    /// axis and 2.83 on the imaginary one, so `h <= 2.5 / (lambda + omega)`
    /// keeps every mode inside it. For the paper's parameters and all of
    /// Table 1's ranges this exceeds the 0.5 ms default, which is then used
    /// unchanged; stiff settings (c_o = 1e6 N s/m, f_c = 1e4 N) get more
    /// substeps instead of a blow-up (`tests/convergence.rs`).
    pub fn effective_substep(&self) -> f64 {
        self.max_substep.min(self.stable_step())
    }

    /// The longest step RK4 stays stable at, `2.5 / (lambda + omega)` (see
    /// [`SwingConfig::effective_substep`]), s; infinite without damping or
    /// stiffness. The adaptive integrator's steps are bounded alike (its
    /// stability region is a little larger), which bounds the steps a long
    /// step may need where the stiff parts act.
    pub fn stable_step(&self) -> f64 {
        let leg = &self.leg;
        let r = leg.s * leg.b / (leg.b - leg.s).abs().max(1e-6 * leg.b);
        let (damping, stiffness) = match self.damper {
            Damper::None => (0.0, 0.0),
            Damper::Mr(m) => (m.c_o + m.f_c / self.friction_velocity, 0.0),
            Damper::Hydraulic(h) => (h.c, h.k),
            Damper::Spencer(d) => {
                // The internal modes add to the shank's: z's relaxation at
                // stroke rates up to r times a 20 rad/s knee rate.
                let internal = d.internal_rate(r * SPENCER_KNEE_RATE_BOUND);
                let g = d.tension_gradient();
                (g[1] + internal * leg.inertia_about_knee() / (r * r), 0.0)
            }
        };
        let (stop_damping, stop_stiffness) = if self.stop.enabled {
            let r_b = self.stop.lever_arm;
            (
                self.stop.damping * r_b * r_b,
                self.stop.stiffness * r_b * r_b,
            )
        } else {
            (0.0, 0.0)
        };
        let inertia = leg.inertia_about_knee();
        let lambda = (damping * r * r + stop_damping) / inertia;
        let omega = ((stiffness * r * r + stop_stiffness) / inertia).sqrt();
        let stable = 2.5 / (lambda + omega);
        if stable.is_nan() {
            f64::INFINITY
        } else {
            stable
        }
    }
}

/// Eq. (7) fitted to Winter's swing with w tied to Winter's stride, with the
/// measured hip accelerations.
pub fn winter_harmonic(gait: &GaitTable) -> Result<HarmonicThigh<SampledThigh>, ModelError> {
    let w = 2.0 * std::f64::consts::PI / WINTER_STRIDE_PERIOD;
    Ok(HarmonicThigh {
        fit: HarmonicFit::fit(&gait.time, &gait.thigh_angle, w)?,
        hip: gait.thigh()?,
    })
}
