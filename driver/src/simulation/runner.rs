//! Where swings are simulated: through the FMU (the driver's purpose) or, to
//! show that the FMU path adds no error, by the model in-process.

use std::sync::Arc;

use rayon::prelude::*;
use swingknee_model::{
    closed_loop, simulate, winter_harmonic, GaitTable, Scaled, SwingConfig, ThighMotion,
};

use crate::simulation::case::{SwingCase, ThighChoice};
use crate::simulation::evaluator::Evaluator;
use crate::simulation::sample::{SwingSample, SwingTrajectory};
use crate::DriverError;

/// Simulates batches of swings.
pub trait Runner: Sync {
    /// One result per case, in order.
    fn run_all(&self, cases: &[SwingCase]) -> Vec<Result<SwingTrajectory, DriverError>>;
}

impl Runner for Evaluator {
    fn run_all(&self, cases: &[SwingCase]) -> Vec<Result<SwingTrajectory, DriverError>> {
        Evaluator::run_all(self, cases)
    }
}

/// The model called directly (no FMU), for cross-checks.
pub struct ModelRunner {
    /// The data the FMU's built-in sources stand for.
    pub gait: Arc<GaitTable>,
}

impl ModelRunner {
    fn run(&self, case: &SwingCase) -> Result<SwingTrajectory, DriverError> {
        let config = SwingConfig {
            damper: case.acting_damper(),
            convention: case.convention,
            ..SwingConfig::default()
        };
        let go = |thigh: &dyn ThighMotion| match &case.control {
            None => simulate(&config, &thigh, case.initial, case.t_end, case.step)
                .map(|t| SwingSample::trajectory(&t)),
            Some(c) => closed_loop(
                &config,
                c.field,
                &c.law,
                &thigh,
                case.initial,
                case.t_end,
                case.step,
            )
            .map(|r| SwingSample::trajectory(&r.trajectory)),
        };
        Ok(match &case.thigh {
            ThighChoice::Winter {
                amplitude,
                frequency,
            } => go(&Scaled::new(self.gait.thigh()?, *amplitude, *frequency)?),
            ThighChoice::Harmonic {
                amplitude,
                frequency,
            } => go(&Scaled::new(
                winter_harmonic(&self.gait)?,
                *amplitude,
                *frequency,
            )?),
            ThighChoice::Table(gait) => go(&gait.thigh()?),
        }?)
    }
}

impl Runner for ModelRunner {
    fn run_all(&self, cases: &[SwingCase]) -> Vec<Result<SwingTrajectory, DriverError>> {
        cases.par_iter().map(|c| self.run(c)).collect()
    }
}
