//! The controlled knee's whole system, as `systems/control/` couples it:
//! GaitSource's thigh and hip motion into SwingKnee's inputs, SwingKnee's
//! knee angle into SwingController, SwingController's command into
//! SwingKnee's damper, the three stepped side by side by a fixed-step Jacobi
//! master (libcosim's algorithm): at each communication point every output
//! is read, then every input set, then every instance steps.

use super::controller::ControllerInstance;
use super::gait_source::{GaitSourceInstance, SOURCE_HARMONIC, SOURCE_WINTER};
use super::{FmuInstance, INPUTS, OUTPUTS};
use crate::simulation::case::{SwingCase, ThighChoice};
use crate::simulation::sample::SwingTrajectory;
use crate::DriverError;
use swingknee_model::Trajectory;

impl FmuInstance {
    /// Simulates the controlled `case` as the coupled system: its thigh
    /// (Winter's or Eq. (7), scaled) from `gait`, its damper commanded by
    /// `controller`. The samples are the knee's outputs after each step,
    /// before the next transfer (what libcosim observes).
    pub fn run_system(
        &mut self,
        case: &SwingCase,
        controller: &mut ControllerInstance,
        gait: &mut GaitSourceInstance,
    ) -> Result<SwingTrajectory, DriverError> {
        let (source, amplitude, frequency) =
            match case.thigh {
                ThighChoice::Winter {
                    amplitude,
                    frequency,
                } => (SOURCE_WINTER, amplitude, frequency),
                ThighChoice::Harmonic {
                    amplitude,
                    frequency,
                } => (SOURCE_HARMONIC, amplitude, frequency),
                ThighChoice::Table(_) => return Err(DriverError::Usage(
                    "the coupled system's thigh comes from GaitSource: Winter's data or Eq. (7)"
                        .into(),
                )),
            };
        let control = case.control.ok_or_else(|| {
            DriverError::Usage("the coupled system commands the damper: give a controller".into())
        })?;
        let thigh = gait.start(source, amplitude, frequency)?;
        let command = controller.start(&control.law)?;
        self.initialise(case, Some(command), Some(thigh))?;
        self.set_damper(case)?;
        let outputs = OUTPUTS.map(|n| self.vrs.of(n));
        let inputs = INPUTS.map(|n| self.vrs.of(n));
        let command_ref = self.vrs.of("damper_command");
        let n = ((case.t_end / case.step) * (1.0 - 1e-12)).ceil() as usize;
        let mut samples = Vec::with_capacity(n + 1);
        let mut t = 0.0;
        samples.push(self.sample(&outputs, t)?);
        for i in 1..=n {
            let next = (i as f64 * case.step).min(case.t_end);
            // The transfer at t: every output read, then every input set.
            let thigh = gait.outputs()?;
            let u = controller.command()?;
            let angle = samples[samples.len() - 1].knee_angle;
            self.inner.set_reals(&inputs, &thigh)?;
            self.inner.set_reals(&[command_ref], &[u])?;
            controller.step(t, next - t, angle)?;
            gait.step(t, next - t)?;
            self.inner.do_step(t, next - t)?;
            t = next;
            samples.push(self.sample(&outputs, t)?);
        }
        Ok(Trajectory::from_samples(samples))
    }
}
