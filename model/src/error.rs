//! The model's error type.

use thiserror::Error;

/// Everything the model can refuse or fail at. Messages name the quantity and
/// the value so that a caller (the FMU's logger, the driver's one-line report)
/// can pass them on unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A parameter outside its physical range.
    #[error("{name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The parameter's name, as in the FMU's variable table.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// Tabulated samples that cannot be interpolated.
    #[error("bad samples: {0}")]
    BadSamples(String),
    /// A step that is not positive and finite.
    #[error("step size {0} s is invalid: it must be positive and finite")]
    InvalidStep(f64),
    /// A step that would take more substeps than a step may.
    #[error("a step of {dt} s would take {substeps} substeps of {substep} s (the limit is {limit}): take smaller communication steps")]
    TooManySubsteps {
        /// The step, s.
        dt: f64,
        /// The substep, s.
        substep: f64,
        /// The substeps it would take.
        substeps: u64,
        /// The most a step may take.
        limit: u64,
    },
    /// The adaptive integrator took more steps than one step may.
    #[error("the adaptive integrator took {steps} steps from t = {t} s without reaching the step's end: take smaller communication steps, or check the parameters")]
    TooManySteps {
        /// Where the integrator was, s.
        t: f64,
        /// The steps tried.
        steps: u64,
    },
    /// The adaptive integrator's step fell to rounding (a blow-up, or a
    /// tolerance the problem cannot meet).
    #[error("the adaptive integrator's step size fell to rounding at t = {t} s (tolerance {tolerance}): the solution is blowing up, or the tolerance is too tight")]
    StepSizeUnderflow {
        /// Where the integrator was, s.
        t: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The solution left the finite numbers (a blow-up).
    #[error("the solution is no longer finite at t = {t} s ({what})")]
    NotFinite {
        /// Time at which it happened, s.
        t: f64,
        /// Which quantity went non-finite.
        what: &'static str,
    },
    /// A combination of settings the model does not support.
    #[error("{0}")]
    Unsupported(&'static str),
}
