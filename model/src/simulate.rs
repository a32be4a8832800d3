//! Whole-trajectory convenience over [`Swing::step`].

use crate::swing::{EventPoint, ShankState, Swing, SwingEvents};
use crate::thigh::ThighMotion;
use crate::{KneeLoads, ModelError, SwingConfig, Work};

/// One output point: the shank's state, the thigh angle and the loads at
/// that instant. SI units; see [`KneeLoads`] for the signs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// The shank's state; its time (from toe-off, s) is the sample's.
    pub state: ShankState,
    /// Thigh angle, rad.
    pub thigh_angle: f64,
    /// The loads (knee angle and rate, damper, stop, torque, power).
    pub loads: KneeLoads,
}

/// What the events and the metrics need of an output point, so that they
/// work alike on the model's [`Sample`]s and on the fewer outputs an FMU
/// gives (the driver's own sample type).
pub trait Observed {
    /// Time from toe-off, s.
    fn t(&self) -> f64;
    /// Knee flexion, rad.
    fn knee_angle(&self) -> f64;
    /// Shank angle, rad.
    fn shank_angle(&self) -> f64;
    /// Shank angular velocity, rad/s.
    fn shank_angular_velocity(&self) -> f64;
    /// Extension-stop force, N.
    fn stop_force(&self) -> f64;
    /// Knee flexion rate, rad/s, where the point has it (an FMU's outputs
    /// do not).
    fn knee_rate(&self) -> Option<f64>;
}

impl Observed for Sample {
    fn t(&self) -> f64 {
        self.state.t
    }
    fn knee_angle(&self) -> f64 {
        self.loads.knee_angle
    }
    fn shank_angle(&self) -> f64 {
        self.state.shank_angle
    }
    fn shank_angular_velocity(&self) -> f64 {
        self.state.shank_angular_velocity
    }
    fn stop_force(&self) -> f64 {
        self.loads.stop_force
    }
    fn knee_rate(&self) -> Option<f64> {
        Some(self.loads.knee_rate)
    }
}

/// A simulated swing: samples at the output times and the events.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory<S = Sample> {
    /// Output points, at `t0 + i * output_step` and at the end time.
    pub samples: Vec<S>,
    /// Peak flexion, first full extension, peak stop force.
    pub events: SwingEvents,
}

impl<S: Observed> Trajectory<S> {
    /// A trajectory from output samples alone (say, read from an FMU), its
    /// events found on the samples: the largest sampled flexion, the first
    /// fall of the knee angle through 0 (times and shank velocity linearly
    /// interpolated), the largest sampled stop force. The knee rate at full
    /// extension is NaN where the samples have none.
    pub fn from_samples(samples: Vec<S>) -> Self {
        let mut events = SwingEvents {
            max_flexion: (f64::NEG_INFINITY, samples.first().map_or(0.0, |s| s.t())),
            ..SwingEvents::default()
        };
        let point = |s: &S| EventPoint {
            t: s.t(),
            knee_angle: s.knee_angle(),
            knee_rate: s.knee_rate().unwrap_or(f64::NAN),
            shank_angular_velocity: s.shank_angular_velocity(),
            stop_force: s.stop_force(),
        };
        for (i, s) in samples.iter().enumerate() {
            let previous = i.checked_sub(1).map(|j| point(&samples[j]));
            events.record(&point(s), previous.as_ref());
        }
        Self { samples, events }
    }
}

impl Trajectory {
    /// The largest |knee angle difference| (rad) between this run and
    /// `other` over their common output points (the first of the shorter's
    /// length): how far two runs of one swing are apart.
    pub fn max_knee_difference(&self, other: &Trajectory) -> f64 {
        self.samples
            .iter()
            .zip(&other.samples)
            .map(|(a, b)| (a.loads.knee_angle - b.loads.knee_angle).abs())
            .fold(0.0, f64::max)
    }
}

/// Simulates from `initial` to `t_end` (s), recording every `output_step` (s).
/// Each output interval is one [`Swing::step`], so an FMI master stepping at
/// `output_step` gets the same numbers.
pub fn simulate(
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    initial: ShankState,
    t_end: f64,
    output_step: f64,
) -> Result<Trajectory, ModelError> {
    simulate_with_work(config, thigh, initial, t_end, output_step).map(|(t, _)| t)
}

/// [`simulate`], and what the integration cost.
pub fn simulate_with_work(
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    initial: ShankState,
    t_end: f64,
    output_step: f64,
) -> Result<(Trajectory, Work), ModelError> {
    let intervals = output_intervals(initial.t, t_end, output_step)?;
    let mut swing = Swing::new(*config, initial)?;
    let mut samples = Vec::with_capacity(intervals + 1);
    samples.push(sample(swing.state(), swing.loads(thigh)));
    for i in 1..=intervals {
        let target = (initial.t + i as f64 * output_step).min(t_end);
        // The step's end loads are those of the new state, from the thigh
        // the step already has (`Swing::loads` would evaluate it again).
        let end = swing.step(target - swing.state().t, thigh)?;
        samples.push(sample(end.state, end.loads(config)));
    }
    let work = swing.work();
    Ok((
        Trajectory {
            samples,
            events: swing.events(),
        },
        work,
    ))
}

/// How many output intervals a run from `t0` to `t_end` (s) every
/// `output_step` (s) has (the last one shorter, if need be), or the reason
/// the span or the step is refused.
pub(crate) fn output_intervals(t0: f64, t_end: f64, output_step: f64) -> Result<usize, ModelError> {
    if !(output_step.is_finite() && output_step > 0.0) {
        return Err(ModelError::InvalidStep(output_step));
    }
    if !(t_end.is_finite() && t_end > t0) {
        return Err(ModelError::InvalidParameter {
            name: "stop time",
            value: t_end,
            reason: "must be finite and after the start time",
        });
    }
    Ok(((t_end - t0) / output_step * (1.0 - 1e-12)).ceil() as usize)
}

/// The output point of `state` with its `loads`.
pub(crate) fn sample(state: ShankState, loads: KneeLoads) -> Sample {
    Sample {
        state,
        thigh_angle: loads.knee_angle + state.shank_angle,
        loads,
    }
}
