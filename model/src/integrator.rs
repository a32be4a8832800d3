//! Which integrator advances the swing, and what a run of it cost.
//!
//! Two schemes, one setting ([`SwingConfig::integrator`](crate::SwingConfig)):
//! - [`Integrator::Adaptive`] (the default): Dormand-Prince 5(4) with its step
//!   size chosen from the local error estimate against a tolerance, the
//!   extension stop's contact located as an event, and the communication
//!   points served from the steps' dense output, so that the steps do not
//!   shrink to the communication step and the answer depends on it only
//!   within the tolerance. docs/model.md argues the choice and the default
//!   tolerance.
//! - [`Integrator::FixedRk4`]: classical RK4 on a fixed grid of substeps no
//!   longer than `max_substep` (shortened for a stiff damper), the scheme of
//!   earlier versions: the answer depends only on the substep and the
//!   communication step, bit for bit.

use crate::ModelError;

/// The default tolerance of [`Integrator::Adaptive`]: the knee angle within
/// 0.01 deg of a 1e-12 reference on every parameter set of the study
/// (`tests/model/tolerance.rs`), with a margin (docs/model.md).
pub const DEFAULT_TOLERANCE: f64 = 1e-7;

/// The tolerances the adaptive integrator accepts: below 1e-12 rounding
/// dominates the error estimate; above 1e-2 the steps no longer resolve the
/// swing.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-12, 1e-2);

/// How the shank's equation of motion is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Error-controlled Dormand-Prince 5(4): each step's local error at most
    /// `tolerance` times the states' scales (1 rad + |angle|,
    /// 5 rad/s + |velocity|), in the root mean square over the two states.
    Adaptive {
        /// Relative tolerance, from 1e-12 to 1e-2 ([`TOLERANCE_RANGE`]).
        tolerance: f64,
    },
    /// Classical RK4 on equal substeps of at most
    /// [`SwingConfig::effective_substep`](crate::SwingConfig::effective_substep).
    FixedRk4,
}

impl Default for Integrator {
    /// Adaptive at [`DEFAULT_TOLERANCE`].
    fn default() -> Self {
        Integrator::Adaptive {
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

impl Integrator {
    /// Checks the tolerance's range.
    pub fn validate(&self) -> Result<(), ModelError> {
        match *self {
            Integrator::FixedRk4 => Ok(()),
            Integrator::Adaptive { tolerance } => {
                let (lo, hi) = TOLERANCE_RANGE;
                if tolerance.is_finite() && (lo..=hi).contains(&tolerance) {
                    Ok(())
                } else {
                    Err(ModelError::InvalidParameter {
                        name: "tolerance",
                        value: tolerance,
                        reason: "must be from 1e-12 to 1e-2",
                    })
                }
            }
        }
    }
}

/// What a swing's integration cost so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Work {
    /// Accepted steps (RK4: substeps).
    pub steps: u64,
    /// Rejected steps (RK4: none).
    pub rejected: u64,
    /// Evaluations of the right-hand side, the shank's acceleration (RK4:
    /// four a substep, not counting a contact search's).
    pub evaluations: u64,
    /// Contacts made or left, located as events (RK4: contacts located).
    pub events: u64,
}
