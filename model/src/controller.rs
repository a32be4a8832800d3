//! Swing-phase controllers: what a microprocessor knee computes, sample by
//! sample, from its knee-angle sensor and sends to the MR damper's coil
//! (docs/model.md, "Swing-phase controllers").
//!
//! * **Sampled, with one sample of delay.** A controller samples the knee
//!   angle at each instant `t_k` and computes a command in [0, 1] during the
//!   sample period; the command acts from `t_{k+1}` ([`closed_loop`]). The
//!   knee's angular velocity is the difference of the last two samples, as a
//!   microcontroller reading an encoder has it.
//! * **Three laws.** [`Controller::Passive`] holds one command (the passive
//!   damper); [`Controller::Scheduled`] holds the command its schedule gives
//!   for the walking cadence, measured over the last stride and constant over
//!   the swing; [`Controller::Phase`] is a phase-based feedback law after
//!   Herr and Wilkenfeld (2003): while the knee flexes, damping that rises
//!   past a knee angle and so steers the peak flexion, and once the knee
//!   extends, damping that rises as it nears full extension and so slows the
//!   shank before the stop.
//!
//! Units: knee angle rad (flexion positive, 0 fully extended), gains per rad,
//! cadence relative to normal walking (Winter's 1.0), time s.

use crate::field::validate_command;
use crate::params::{finite, non_negative, positive};
use crate::simulate::{output_intervals, sample};
use crate::{
    CommandedSwing, ModelError, MrField, ShankState, SwingConfig, ThighMotion, Trajectory,
};

/// The most knots a cadence schedule has (the FMU's table has this many).
pub const SCHEDULE_KNOTS: usize = 4;

/// Commands at given cadences, interpolated linearly between the knots and
/// held beyond the first and the last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CadenceSchedule {
    /// Cadences, relative to normal walking, strictly increasing, > 0.
    pub cadences: [f64; SCHEDULE_KNOTS],
    /// The command at each cadence, in [0, 1].
    pub commands: [f64; SCHEDULE_KNOTS],
}

impl CadenceSchedule {
    /// The command at `cadence`.
    pub fn command(&self, cadence: f64) -> f64 {
        let (c, u) = (&self.cadences, &self.commands);
        if cadence <= c[0] {
            return u[0];
        }
        for i in 1..SCHEDULE_KNOTS {
            if cadence <= c[i] {
                let w = (cadence - c[i - 1]) / (c[i] - c[i - 1]);
                return u[i - 1] + w * (u[i] - u[i - 1]);
            }
        }
        u[SCHEDULE_KNOTS - 1]
    }

    /// Refuses cadences that are not positive and increasing, and commands
    /// outside [0, 1].
    pub fn validate(&self) -> Result<(), ModelError> {
        const CADENCES: [&str; SCHEDULE_KNOTS] = [
            "schedule_cadence_1",
            "schedule_cadence_2",
            "schedule_cadence_3",
            "schedule_cadence_4",
        ];
        const COMMANDS: [&str; SCHEDULE_KNOTS] = [
            "schedule_command_1",
            "schedule_command_2",
            "schedule_command_3",
            "schedule_command_4",
        ];
        for (i, (&c, &u)) in self.cadences.iter().zip(&self.commands).enumerate() {
            positive(CADENCES[i], c)?;
            validate_command(COMMANDS[i], u)?;
            if i > 0 && c <= self.cadences[i - 1] {
                return Err(ModelError::InvalidParameter {
                    name: CADENCES[i],
                    value: c,
                    reason: "the schedule's cadences must increase strictly",
                });
            }
        }
        Ok(())
    }
}

/// The phase-based law's constants. The command is
/// `base + flexion_gain * max(0, angle - flexion_onset)` while the knee
/// flexes and `base + extension_gain * max(0, extension_onset - angle)` once
/// it extends, clamped to [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseGains {
    /// The command throughout, in [0, 1].
    pub base: f64,
    /// Knee angle from which flexion damping rises, rad (finite).
    pub flexion_onset: f64,
    /// Command per rad of flexion beyond the onset, 1/rad (>= 0).
    pub flexion_gain: f64,
    /// Knee angle below which extension damping rises, rad (finite).
    pub extension_onset: f64,
    /// Command per rad nearer full extension than the onset, 1/rad (>= 0).
    pub extension_gain: f64,
}

impl PhaseGains {
    /// No feedback: the base command 0, both gains 0 (the passive damper at
    /// its field-off parameters).
    pub const OFF: Self = Self {
        base: 0.0,
        flexion_onset: 1.0,
        flexion_gain: 0.0,
        extension_onset: 0.3,
        extension_gain: 0.0,
    };

    /// Refuses a base outside [0, 1], negative gains and non-finite onsets.
    pub fn validate(&self) -> Result<(), ModelError> {
        validate_command("base_command", self.base)?;
        finite("flexion_onset", self.flexion_onset)?;
        non_negative("flexion_gain", self.flexion_gain)?;
        finite("extension_onset", self.extension_onset)?;
        non_negative("extension_gain", self.extension_gain)
    }

    /// The command at knee angle `angle` (rad), extending or not.
    pub fn command(&self, angle: f64, extending: bool) -> f64 {
        let raise = if extending {
            self.extension_gain * (self.extension_onset - angle).max(0.0)
        } else {
            self.flexion_gain * (angle - self.flexion_onset).max(0.0)
        };
        (self.base + raise).clamp(0.0, 1.0)
    }
}

/// A controller's law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Controller {
    /// One command, in [0, 1], throughout.
    Passive(f64),
    /// The schedule's command at the cadence (relative to normal).
    Scheduled {
        /// The schedule.
        schedule: CadenceSchedule,
        /// The walking cadence, relative to normal (> 0).
        cadence: f64,
    },
    /// The phase-based feedback law.
    Phase(PhaseGains),
}

impl Controller {
    /// Refuses constants out of range, named as SwingController.fmu names
    /// them.
    pub fn validate(&self) -> Result<(), ModelError> {
        match self {
            Self::Passive(u) => validate_command("passive_command", *u),
            Self::Scheduled { schedule, cadence } => {
                positive("cadence", *cadence)?;
                schedule.validate()
            }
            Self::Phase(gains) => gains.validate(),
        }
    }

    /// The law at the walking cadence `cadence` (relative to normal): a
    /// scheduled law takes it, the others do not read it.
    pub fn at_cadence(self, cadence: f64) -> Self {
        match self {
            Self::Scheduled { schedule, .. } => Self::Scheduled { schedule, cadence },
            other => other,
        }
    }

    /// The command before the first sample: the passive and scheduled
    /// laws' only one, the phase law's base.
    pub fn initial_command(&self) -> f64 {
        match self {
            Self::Passive(u) => *u,
            Self::Scheduled { schedule, cadence } => schedule.command(*cadence),
            Self::Phase(gains) => gains.base,
        }
    }
}

/// What a controller remembers between samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerState {
    /// The last sample: time (s) and knee angle (rad).
    pub last: Option<(f64, f64)>,
    /// The knee's angular velocity between the last two samples, rad/s
    /// (0 before the second sample).
    pub knee_rate: f64,
    /// Whether the knee has started to extend (latched for the swing: the
    /// first sample whose angle is below the one before).
    pub extending: bool,
}

impl ControllerState {
    /// Takes the sample (`t` s, `angle` rad) and returns the command it
    /// calls for. A sample at the time of the last (a repeated instant)
    /// changes no rate. Times must not decrease (the caller's clock).
    pub fn sample(&mut self, law: &Controller, t: f64, angle: f64) -> f64 {
        if let Some((t0, a0)) = self.last {
            if t > t0 {
                self.knee_rate = (angle - a0) / (t - t0);
                self.extending |= self.knee_rate < 0.0;
            }
        }
        self.last = Some((t, angle));
        match law {
            Controller::Phase(gains) => gains.command(angle, self.extending),
            _ => law.initial_command(),
        }
    }
}

/// A controlled swing: the knee's samples and, per sample, the command that
/// acted over the step that starts there.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlledSwing {
    /// Output points, every `output_step` and at the end time.
    pub trajectory: Trajectory,
    /// `commands[i]`: the command over the step from sample `i` (one fewer
    /// than the samples).
    pub commands: Vec<f64>,
}

/// Simulates the swing of `config` (its MR damper the field-off damper)
/// from `initial` to `t_end` (s) under `field`, with `law` sampling the knee
/// angle every `output_step` (s): the command computed from the sample at
/// `t_k` acts over the step from `t_{k+1}`; the first step takes the
/// initial command, and the field starts settled at it. The knee angle
/// sampled is the model's at `t_k`; the loads at a sample are those of the
/// damper at the field level there.
pub fn closed_loop(
    config: &SwingConfig,
    field: MrField,
    law: &Controller,
    thigh: &impl ThighMotion,
    initial: ShankState,
    t_end: f64,
    output_step: f64,
) -> Result<ControlledSwing, ModelError> {
    law.validate()?;
    let intervals = output_intervals(initial.t, t_end, output_step)?;
    let mut applied = law.initial_command();
    let mut swing = CommandedSwing::new(*config, initial, field, applied)?;
    let mut state = ControllerState::default();
    let mut samples = vec![sample(initial, swing.swing().loads(thigh))];
    let mut commands = Vec::with_capacity(intervals);
    for i in 1..=intervals {
        let now = samples[i - 1];
        let next = state.sample(law, now.state.t, now.loads.knee_angle);
        let target = (initial.t + i as f64 * output_step).min(t_end);
        let end = swing.step(target - now.state.t, thigh, applied)?;
        samples.push(sample(end.state, end.loads(&swing.config_now())));
        commands.push(applied);
        applied = next;
    }
    Ok(ControlledSwing {
        trajectory: Trajectory {
            samples,
            events: swing.swing().events(),
        },
        commands,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCHEDULE: CadenceSchedule = CadenceSchedule {
        cadences: [0.6, 0.8, 1.0, 1.2],
        commands: [0.1, 0.3, 0.2, 0.9],
    };

    #[test]
    fn the_schedule_interpolates_between_its_knots_and_holds_beyond() {
        for (c, u) in [
            (0.3, 0.1),
            (0.6, 0.1),
            (0.7, 0.2),
            (0.8, 0.3),
            (0.9, 0.25),
            (1.1, 0.55),
            (1.2, 0.9),
            (2.0, 0.9),
        ] {
            assert!((SCHEDULE.command(c) - u).abs() < 1e-15, "{c}");
        }
        let mut unordered = SCHEDULE;
        unordered.cadences[2] = 0.8;
        assert!(unordered.validate().is_err());
        let mut loud = SCHEDULE;
        loud.commands[3] = 1.5;
        assert!(loud.validate().is_err());
        SCHEDULE.validate().unwrap();
    }

    #[test]
    fn the_phase_law_raises_flexion_damping_past_the_onset_and_latches_extension() {
        let gains = PhaseGains {
            base: 0.1,
            flexion_onset: 0.8,
            flexion_gain: 2.0,
            extension_onset: 0.4,
            extension_gain: 1.0,
        };
        let law = Controller::Phase(gains);
        let mut s = ControllerState::default();
        // Flexing: base below the onset, then 0.1 + 2 (a - 0.8).
        assert_eq!(s.sample(&law, 0.0, 0.5), 0.1);
        assert_eq!(s.sample(&law, 0.01, 0.7), 0.1);
        assert!((s.sample(&law, 0.02, 0.9) - 0.3).abs() < 1e-15);
        assert!((s.knee_rate - 20.0).abs() < 1e-12);
        assert_eq!(s.sample(&law, 0.03, 1.5), 1.0, "clamped");
        // The first fall latches extension: base until below 0.4 rad.
        assert_eq!(s.sample(&law, 0.04, 1.4), 0.1);
        assert!(s.extending);
        assert!((s.sample(&law, 0.05, 0.1) - 0.4).abs() < 1e-15);
        // A rise again (a bounce) stays in extension.
        assert!((s.sample(&law, 0.06, 0.2) - 0.3).abs() < 1e-15);
        assert!(s.extending);
        // A repeated instant changes no rate.
        let rate = s.knee_rate;
        s.sample(&law, 0.06, 0.25);
        assert_eq!(s.knee_rate, rate);
    }

    #[test]
    fn each_law_starts_from_its_own_command() {
        assert_eq!(Controller::Passive(0.3).initial_command(), 0.3);
        let scheduled = Controller::Scheduled {
            schedule: SCHEDULE,
            cadence: 0.9,
        };
        assert!((scheduled.initial_command() - 0.25).abs() < 1e-15);
        assert!((scheduled.at_cadence(1.1).initial_command() - 0.55).abs() < 1e-15);
        assert_eq!(
            Controller::Passive(0.3).at_cadence(2.0),
            Controller::Passive(0.3)
        );
        let mut s = ControllerState::default();
        assert!(
            (s.sample(&scheduled, 0.0, 1.2) - 0.25).abs() < 1e-15,
            "no feedback"
        );
        let gains = PhaseGains {
            base: 0.2,
            ..PhaseGains::OFF
        };
        assert_eq!(Controller::Phase(gains).initial_command(), 0.2);
    }

    #[test]
    fn a_knee_at_rest_has_not_started_to_extend() {
        let law = Controller::Phase(PhaseGains::OFF);
        let mut s = ControllerState::default();
        s.sample(&law, 0.0, 0.5);
        s.sample(&law, 0.001, 0.5);
        assert_eq!(s.knee_rate, 0.0);
        assert!(!s.extending);
    }

    #[test]
    fn a_closed_loop_refuses_a_bad_step_end_or_law() {
        let gait = crate::GaitTable::winter();
        let thigh = gait.thigh().unwrap();
        let start = gait.toe_off_state();
        let config = SwingConfig::default();
        let run = |law: &Controller, t_end: f64, h: f64| {
            closed_loop(&config, MrField::OFF, law, &thigh, start, t_end, h)
        };
        let passive = Controller::Passive(0.0);
        assert!(matches!(
            run(&passive, 0.1, 0.0),
            Err(ModelError::InvalidStep(_))
        ));
        assert!(matches!(
            run(&passive, 0.1, f64::NAN),
            Err(ModelError::InvalidStep(_))
        ));
        assert!(run(&passive, start.t, 1e-3).is_err());
        assert!(run(&passive, f64::INFINITY, 1e-3).is_err());
        assert!(run(&Controller::Passive(2.0), 0.1, 1e-3).is_err());
        let ok = run(&passive, 0.0105, 1e-3).unwrap();
        // Ten full steps and the last, shorter one to the end time.
        assert_eq!(ok.trajectory.samples.len(), 12);
        assert_eq!(ok.commands.len(), 11);
        assert_eq!(ok.trajectory.samples[11].state.t, 0.0105);
    }

    /// From a start after 0: as many samples as the span needs, each with
    /// the thigh's angle at its time.
    #[test]
    fn a_closed_loop_from_a_later_start_samples_the_thigh_it_ran_on() {
        let gait = crate::GaitTable::winter();
        let thigh = gait.thigh().unwrap();
        let start = crate::ShankState {
            t: 0.05,
            ..gait.toe_off_state()
        };
        let law = Controller::Phase(PhaseGains {
            base: 0.1,
            ..PhaseGains::OFF
        });
        let run = closed_loop(
            &SwingConfig::default(),
            MrField::OFF,
            &law,
            &thigh,
            start,
            0.1,
            1e-3,
        )
        .unwrap();
        assert_eq!(run.trajectory.samples.len(), 51);
        for s in &run.trajectory.samples {
            let want = thigh.at(s.state.t).angle;
            assert!((s.thigh_angle - want).abs() < 1e-12, "t = {}", s.state.t);
        }
    }

    #[test]
    fn bad_constants_are_refused_by_name() {
        let e = Controller::Passive(1.2).validate().unwrap_err();
        assert!(e.to_string().contains("passive_command"), "{e}");
        let mut gains = PhaseGains::OFF;
        gains.flexion_gain = -1.0;
        let e = Controller::Phase(gains).validate().unwrap_err();
        assert!(e.to_string().contains("flexion_gain"), "{e}");
        gains.flexion_gain = 0.0;
        gains.extension_onset = f64::NAN;
        assert!(Controller::Phase(gains).validate().is_err());
        let e = Controller::Scheduled {
            schedule: SCHEDULE,
            cadence: 0.0,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("cadence"), "{e}");
    }
}
