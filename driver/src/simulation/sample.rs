//! One output point of a swing as the driver sees it: exactly what the
//! SwingKnee FMU outputs at a communication point, nothing in its place for
//! what it does not (the knee rate, the knee torque, the dissipated power).
//! The model's in-process runs are cut down to the same, so that every
//! trajectory the driver scores, plots or writes has one shape.

use swingknee_model::{Observed, Sample, Trajectory};

/// A swing's outputs at one instant (SI units; signs as the model's
/// `KneeLoads`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingSample {
    /// Time from toe-off, s.
    pub t: f64,
    /// Knee flexion, rad.
    pub knee_angle: f64,
    /// Shank angle, rad.
    pub shank_angle: f64,
    /// Shank angular velocity, rad/s.
    pub shank_angular_velocity: f64,
    /// Damper length, m.
    pub damper_length: f64,
    /// Damper lengthening rate, m/s.
    pub damper_velocity: f64,
    /// Damper axial force, N, tension positive.
    pub damper_force: f64,
    /// Extension-stop force, N.
    pub stop_force: f64,
}

/// A swing's samples and events, as the driver scores them.
pub type SwingTrajectory = Trajectory<SwingSample>;

impl SwingSample {
    /// Thigh angle, rad: knee flexion plus shank angle (flexion is thigh
    /// minus shank).
    pub fn thigh_angle(&self) -> f64 {
        self.knee_angle + self.shank_angle
    }

    /// The model's trajectory cut down to the FMU's outputs; its events
    /// (found at substep resolution) kept.
    pub fn trajectory(model: &Trajectory) -> SwingTrajectory {
        Trajectory {
            samples: model.samples.iter().map(SwingSample::from).collect(),
            events: model.events,
        }
    }
}

impl From<&Sample> for SwingSample {
    fn from(s: &Sample) -> Self {
        Self {
            t: s.state.t,
            knee_angle: s.loads.knee_angle,
            shank_angle: s.state.shank_angle,
            shank_angular_velocity: s.state.shank_angular_velocity,
            damper_length: s.loads.damper_length,
            damper_velocity: s.loads.damper_velocity,
            damper_force: s.loads.damper_force,
            stop_force: s.loads.stop_force,
        }
    }
}

impl Observed for SwingSample {
    fn t(&self) -> f64 {
        self.t
    }
    fn knee_angle(&self) -> f64 {
        self.knee_angle
    }
    fn shank_angle(&self) -> f64 {
        self.shank_angle
    }
    fn shank_angular_velocity(&self) -> f64 {
        self.shank_angular_velocity
    }
    fn stop_force(&self) -> f64 {
        self.stop_force
    }
    fn knee_rate(&self) -> Option<f64> {
        None
    }
}
