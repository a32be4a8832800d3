//! The setting every subcommand shares: the gait data, the normal
//! trajectory, the metric window and how swings are built and scored.

use std::path::Path;

use rayon::prelude::*;
use std::sync::Arc;

use swingknee_model::{
    normal_metrics, swing_metrics, ForceConvention, GaitTable, NormalGait, NormalMetrics,
    SwingMetrics, Window,
};

use crate::simulation::case::{DamperParams, SwingCase, ThighChoice};
use crate::simulation::runner::Runner;
use crate::simulation::sample::SwingTrajectory;
use crate::DriverError;

/// Communication step of every simulation, s: the FMU's default experiment.
pub const STEP: f64 = 1e-3;

/// The data, the reference and the scoring.
pub struct Study {
    /// The gait table (Winter's unless --data was given).
    pub gait: Arc<GaitTable>,
    /// Whether the table is the FMU's built-in Winter data (then the FMU's
    /// built-in sources are used; else the thigh goes in through its inputs).
    pub embedded: bool,
    /// The normal trajectory.
    pub normal: NormalGait,
    /// The normal trajectory's own metrics.
    pub normal_metrics: NormalMetrics,
    /// The window of Eq. (6) and of the error metrics, s.
    pub window: Window,
}

/// A simulated and scored swing.
#[derive(Debug, Clone)]
pub struct Scored {
    /// The case.
    pub case: SwingCase,
    /// Its samples.
    pub trajectory: SwingTrajectory,
    /// Its metrics against the normal gait.
    pub metrics: SwingMetrics,
}

impl Study {
    /// The embedded Winter data, or a gait file.
    pub fn new(data: Option<&Path>, window: Window) -> Result<Self, DriverError> {
        let (gait, embedded) = Self::read(data)?;
        Self::from_table(gait, embedded, window)
    }

    /// The embedded Winter data (and `true`), or a gait file's table.
    pub fn read(data: Option<&Path>) -> Result<(GaitTable, bool), DriverError> {
        Ok(match data {
            None => (GaitTable::winter(), true),
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| DriverError::Data {
                    path: path.into(),
                    reason: e.to_string(),
                })?;
                let gait = GaitTable::from_csv(&text).map_err(|e| DriverError::Data {
                    path: path.into(),
                    reason: e.to_string(),
                })?;
                (gait, false)
            }
        })
    }

    /// A given table; `embedded` when it is the FMU's built-in Winter data.
    pub fn from_table(
        gait: GaitTable,
        embedded: bool,
        window: Window,
    ) -> Result<Self, DriverError> {
        let normal = gait.normal()?;
        let (start, end) = normal.domain();
        if !(window.start >= start && window.end <= end && window.start < window.end) {
            return Err(DriverError::Usage(format!(
                "--window {}:{} must lie within the data's {start}:{end} s",
                window.start, window.end
            )));
        }
        Ok(Self {
            normal_metrics: normal_metrics(&normal),
            gait: Arc::new(gait),
            embedded,
            normal,
            window,
        })
    }

    /// Heel contact: the end of the data, s.
    pub fn heel_contact(&self) -> f64 {
        self.gait.end_time()
    }

    /// The measured thigh motion, as the FMU should take it.
    pub fn measured_thigh(&self) -> ThighChoice {
        if self.embedded {
            ThighChoice::Winter {
                amplitude: 1.0,
                frequency: 1.0,
            }
        } else {
            ThighChoice::Table(self.gait.clone())
        }
    }

    /// A swing over the measured thigh motion, from toe-off to heel contact.
    pub fn case(&self, damper: DamperParams, convention: ForceConvention) -> SwingCase {
        SwingCase {
            damper,
            convention,
            thigh: self.measured_thigh(),
            initial: self.gait.toe_off_state(),
            t_end: self.heel_contact(),
            step: STEP,
            control: None,
            spencer: None,
        }
    }

    /// Simulates and scores every case.
    pub fn score(
        &self,
        runner: &dyn Runner,
        cases: Vec<SwingCase>,
    ) -> Vec<Result<Scored, DriverError>> {
        let trajectories = runner.run_all(&cases);
        cases
            .into_par_iter()
            .zip(trajectories)
            .map(|(case, trajectory)| {
                let trajectory = trajectory?;
                let metrics = swing_metrics(&trajectory, &self.normal, self.window)?;
                Ok(Scored {
                    case,
                    trajectory,
                    metrics,
                })
            })
            .collect()
    }
}
