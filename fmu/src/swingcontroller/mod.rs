//! The SwingController model: a microprocessor knee's swing-phase controller
//! ([`swingknee_model::controller`]) as an FMU. It samples `knee_angle` and
//! outputs `damper_command` for SwingKnee, one sample late: the command read
//! at a sample instant was computed from the sample before (the initial
//! command before the first). In Co-Simulation it samples at every
//! communication point, from the input the master set for the step; in Model
//! Exchange at time events every `sample_period` from the start time. Either
//! way a master sees the same commands for a sample period equal to the
//! communication step. No output depends on the input at the same instant,
//! so a loop through SwingKnee (whose outputs do not depend on
//! damper_command either) has no algebraic loop, and every Jacobi master
//! (libcosim's) gives the same swing.

pub mod variables;

use std::sync::OnceLock;

use fmi_description::{ModelSpec, VariableSpec};
use swingknee_model::controller::SCHEDULE_KNOTS;
use swingknee_model::{CadenceSchedule, Controller, ControllerState, GaitTable, PhaseGains};

use crate::lifecycle::Experiment;
use crate::model::{EventUpdate, Model, StepNote};
use crate::snapshot::{Reader, Writer};
use crate::state::State;
use crate::values::Values;
use variables::{vr, MODEL};

/// The GUID of SwingController's interface (a hash of its variable table).
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| fmi_description::guid(&MODEL))
}

const LAW: usize = vr("controller") as usize;
const PASSIVE: usize = vr("passive_command") as usize;
const CADENCE: usize = vr("cadence") as usize;
const KNOT_CADENCES: usize = vr("schedule_cadence_1") as usize;
const KNOT_COMMANDS: usize = vr("schedule_command_1") as usize;
const BASE: usize = vr("base_command") as usize;
const FLEXION_ONSET: usize = vr("flexion_onset") as usize;
const FLEXION_GAIN: usize = vr("flexion_gain") as usize;
const EXTENSION_ONSET: usize = vr("extension_onset") as usize;
const EXTENSION_GAIN: usize = vr("extension_gain") as usize;
const PERIOD: usize = vr("sample_period") as usize;
const KNEE_ANGLE: usize = vr("knee_angle") as usize;
const COMMAND: u32 = vr("damper_command");
const KNEE_RATE: u32 = vr("knee_angular_velocity");

/// SwingController's state: the law its parameters give, what the law
/// remembers, and the command in effect.
#[derive(Debug, Clone, PartialEq)]
pub struct SwingController {
    law: Controller,
    /// Model Exchange's sample period, s.
    period: f64,
    memory: ControllerState,
    /// The command the output carries now.
    command: f64,
    /// Model Exchange: the command the last sample called for, the output
    /// from the next sample instant.
    pending: f64,
    /// Model Exchange: the index of the next sample, at start + k period.
    next_sample: u64,
}

/// The law and the sample period the values give, checked: every law's
/// constants, not only the chosen law's, so that a constant out of range is
/// refused when it is set.
fn law_of(values: &Values) -> Result<(Controller, f64), String> {
    let r = &values.reals;
    let mut schedule = CadenceSchedule {
        cadences: [0.0; SCHEDULE_KNOTS],
        commands: [0.0; SCHEDULE_KNOTS],
    };
    schedule
        .cadences
        .copy_from_slice(&r[KNOT_CADENCES..KNOT_CADENCES + SCHEDULE_KNOTS]);
    schedule
        .commands
        .copy_from_slice(&r[KNOT_COMMANDS..KNOT_COMMANDS + SCHEDULE_KNOTS]);
    let laws = [
        Controller::Passive(r[PASSIVE]),
        Controller::Scheduled {
            schedule,
            cadence: r[CADENCE],
        },
        Controller::Phase(PhaseGains {
            base: r[BASE],
            flexion_onset: r[FLEXION_ONSET],
            flexion_gain: r[FLEXION_GAIN],
            extension_onset: r[EXTENSION_ONSET],
            extension_gain: r[EXTENSION_GAIN],
        }),
    ];
    for law in &laws {
        law.validate().map_err(|e| e.to_string())?;
    }
    let period = r[PERIOD];
    if !(period.is_finite() && period > 0.0) {
        return Err(format!(
            "sample_period = {period} is invalid: it must be positive"
        ));
    }
    let selector = values.integers[LAW];
    let law = usize::try_from(selector - 1)
        .ok()
        .and_then(|i| laws.get(i))
        .ok_or_else(|| format!("controller = {selector} is invalid: 1, 2 or 3"))?;
    Ok((*law, period))
}

impl SwingController {
    fn with(law: Controller, period: f64) -> Self {
        let command = law.initial_command();
        Self {
            law,
            period,
            memory: ControllerState::default(),
            command,
            pending: command,
            next_sample: 0,
        }
    }

    /// The time of sample `k`, s.
    fn sample_time(&self, e: &Experiment, k: u64) -> f64 {
        e.start_time + k as f64 * self.period
    }
}

impl Model for SwingController {
    type Fixed = ();

    const SPEC: &'static ModelSpec = &MODEL;
    fn guid() -> &'static str {
        guid()
    }
    fn real_variable(vr: u32) -> Option<&'static VariableSpec> {
        variables::real_variable(vr)
    }
    fn fixed(_: &GaitTable) -> Result<(), String> {
        Ok(())
    }
    fn new(values: &Values) -> Self {
        let (law, period) = law_of(values).expect("the table's start values are valid (tested)");
        Self::with(law, period)
    }
    /// Before the start the outputs follow the parameters; after it a new
    /// law acts from the next sample, with what the old one remembered.
    fn parameters_changed(&mut self, values: &Values, e: &Experiment) -> Result<(), String> {
        let (law, period) = law_of(values)?;
        if matches!(e.state, State::Instantiated | State::InitializationMode) {
            *self = Self::with(law, period);
        } else {
            (self.law, self.period) = (law, period);
        }
        Ok(())
    }
    /// Nothing to do: until the start the law, the command and the (empty)
    /// memory follow the parameters ([`Model::parameters_changed`]).
    fn start(&mut self, _: &(), _: &Values, _: &Experiment) -> Result<(), String> {
        Ok(())
    }
    fn output(
        &self,
        _: &(),
        _: &Values,
        _: &Experiment,
        spec: &VariableSpec,
    ) -> Result<f64, String> {
        Ok(match spec.value_reference {
            COMMAND => self.command,
            KNEE_RATE => self.memory.knee_rate,
            vr => unreachable!("value reference {vr} is not one of SwingController's outputs"),
        })
    }
    /// Samples the input the master set at `e.time`; the command it calls
    /// for is the output at the step's end.
    fn step(
        &mut self,
        _: &(),
        values: &mut Values,
        e: &Experiment,
        _: f64,
    ) -> Result<Vec<StepNote>, String> {
        self.command = self
            .memory
            .sample(&self.law, e.time, values.reals[KNEE_ANGLE]);
        Ok(Vec::new())
    }
    /// At a sample instant (the time event it asked for, or past it): the
    /// pending command becomes the output and the sample sets the next.
    fn update_discrete_states(
        &mut self,
        _: &(),
        values: &Values,
        e: &Experiment,
    ) -> Result<EventUpdate, String> {
        let due = self.sample_time(e, self.next_sample);
        if e.time + 1e-9 * self.period >= due {
            self.command = self.pending;
            self.pending = self
                .memory
                .sample(&self.law, e.time, values.reals[KNEE_ANGLE]);
            let passed = ((e.time - e.start_time) / self.period + 1e-9).floor();
            self.next_sample = passed.max(0.0) as u64 + 1;
        }
        Ok(EventUpdate {
            next_event_time: Some(self.sample_time(e, self.next_sample)),
            ..EventUpdate::default()
        })
    }
    fn write(&self, w: &mut Writer) {
        match self.memory.last {
            None => w.u8(0),
            Some((t, a)) => {
                w.u8(1);
                w.f64(t);
                w.f64(a);
            }
        }
        w.f64(self.memory.knee_rate);
        w.u8(self.memory.extending as u8);
        w.f64(self.command);
        w.f64(self.pending);
        w.u64(self.next_sample);
    }
    fn read(r: &mut Reader, values: &Values, _: &Experiment) -> Result<Self, String> {
        let (law, period) = law_of(values)?;
        let last = match r.u8()? {
            0 => None,
            1 => Some((r.f64()?, r.f64()?)),
            n => return Err(format!("sample flag {n} (0 or 1)")),
        };
        let knee_rate = r.f64()?;
        let extending = match r.u8()? {
            0 => false,
            1 => true,
            n => return Err(format!("extension flag {n} (0 or 1)")),
        };
        let (command, pending) = (r.f64()?, r.f64()?);
        for (name, u) in [("damper_command", command), ("pending command", pending)] {
            swingknee_model::field::validate_command(name, u).map_err(|e| e.to_string())?;
        }
        let finite = last.is_none_or(|(t, a): (f64, f64)| t.is_finite() && a.is_finite());
        if !(finite && knee_rate.is_finite()) {
            return Err("a sample or the knee rate is not finite".into());
        }
        Ok(Self {
            law,
            period,
            memory: ControllerState {
                last,
                knee_rate,
                extending,
            },
            command,
            pending,
            next_sample: r.u64()?,
        })
    }
}

#[cfg(test)]
mod tests;
