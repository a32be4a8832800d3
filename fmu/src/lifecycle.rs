//! The lifecycle every instance shares, whatever its model: which interface
//! it was instantiated for, the FMI state machine's current state and the
//! experiment's times, with the checks of fmi2DoStep's and fmi2SetTime's
//! arguments against them. Saved and restored with the values.

use crate::snapshot::{Reader, Writer};
use crate::state::State;

/// The interface an instance was made for (fmi2Instantiate's fmuType).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// fmi2ModelExchange (0): the importer integrates the continuous states.
    ModelExchange = 0,
    /// fmi2CoSimulation (1): the FMU steps itself.
    CoSimulation = 1,
}

impl Interface {
    /// The interface of fmuType `code`, if it is one.
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(Self::ModelExchange),
            1 => Some(Self::CoSimulation),
            _ => None,
        }
    }

    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::ModelExchange => "Model Exchange",
            Self::CoSimulation => "Co-Simulation",
        }
    }
}

/// The FMI state and the experiment's times: what every model keeps besides its
/// own values, saved and restored with them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    /// The interface, fixed at instantiation.
    pub interface: Interface,
    /// The state machine.
    pub state: State,
    /// fmi2SetupExperiment's start time, s.
    pub start_time: f64,
    /// fmi2SetupExperiment's stop time, if defined, s.
    pub stop_time: Option<f64>,
    /// The current communication point (Co-Simulation) or the time
    /// fmi2SetTime set (Model Exchange), s.
    pub time: f64,
}

impl Experiment {
    /// Right after fmi2Instantiate for `interface`: start time 0, no stop
    /// time.
    pub const fn initial(interface: Interface) -> Self {
        Self {
            interface,
            state: State::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
        }
    }

    /// The state fmi2ExitInitializationMode leaves the instance in.
    pub fn initialized(&self) -> State {
        match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        }
    }

    /// Refuses a function of the interface `interface` on an instance of the
    /// other (the two machines share the states before initialization and
    /// Terminated, where the state masks cannot tell them apart).
    pub fn require(&self, interface: Interface) -> Result<(), String> {
        if self.interface == interface {
            Ok(())
        } else {
            Err(format!(
                "a {} function, but this instance was instantiated for {}",
                interface.name(),
                self.interface.name()
            ))
        }
    }

    /// Checks fmi2SetTime's argument: finite and not before the start time
    /// (an integrator may go back within its step, so earlier times than the
    /// last are allowed; the stop time is not enforced, as an integrator may
    /// look past it).
    pub fn check_time(&self, t: f64) -> Result<(), String> {
        if t.is_finite() && t >= self.start_time {
            Ok(())
        } else {
            Err(format!(
                "time = {t} must be finite and >= startTime = {}",
                self.start_time
            ))
        }
    }

    /// fmi2SetupExperiment: the start time and the stop time, if any,
    /// checked (finite, stop not before start).
    pub fn setup(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), String> {
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(format!(
                    "stopTime = {stop} must be finite and >= startTime = {start_time}"
                ));
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        Ok(())
    }

    /// Checks fmi2DoStep's arguments against the current time and the stop
    /// time.
    pub fn check_step(&self, t: f64, h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communicationStepSize = {h} must be positive and finite"
            ));
        }
        let now = self.time;
        let tolerance = 1e-9 * now.abs().max(1.0);
        if !t.is_finite() || (t - now).abs() > tolerance {
            return Err(format!(
                "currentCommunicationPoint = {t} but the FMU is at t = {now}"
            ));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return Err(format!("t + h = {} is past the stop time {stop}", t + h));
            }
        }
        Ok(())
    }

    /// Appends the serialized form (interface, state code, start, time,
    /// stop).
    pub fn write(&self, w: &mut Writer) {
        w.u8(self.interface as u8);
        w.u8(self.state as u8);
        w.f64(self.start_time);
        w.f64(self.time);
        w.option(self.stop_time);
    }

    /// Reads what [`Experiment::write`] wrote, refusing what no saved state
    /// can hold: the Fatal state (fmi2GetFMUstate is refused there) and
    /// times that are not finite or out of order.
    pub fn read(r: &mut Reader) -> Result<Self, String> {
        let interface = Interface::from_code(r.u8()?.into()).ok_or("unknown interface code")?;
        let state = State::from_code(r.u8()?)
            .filter(|s| *s != State::Fatal)
            .ok_or("unknown state code")?;
        let (start_time, time) = (r.f64()?, r.f64()?);
        let stop_time = r.option()?;
        let ordered = start_time.is_finite()
            && time.is_finite()
            && time >= start_time
            && stop_time.is_none_or(|stop| stop.is_finite() && stop >= start_time);
        if !ordered {
            return Err(format!(
                "bad times in the FMU state: start {start_time}, time {time}, stop {stop_time:?}"
            ));
        }
        let own: &[State] = match interface {
            // (FMI 3.0 Co-Simulation with eventModeUsed has Event Mode too;
            // the C layer refuses such a state for an instance without it.)
            Interface::CoSimulation => &[State::StepComplete, State::StepFailed, State::EventMode],
            Interface::ModelExchange => &[State::EventMode, State::ContinuousTimeMode],
        };
        let shared = [
            State::Instantiated,
            State::InitializationMode,
            State::Terminated,
        ];
        if !own.contains(&state) && !shared.contains(&state) {
            return Err(format!(
                "state {state:?} is not a {} state",
                interface.name()
            ));
        }
        Ok(Self {
            interface,
            state,
            start_time,
            time,
            stop_time,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The communication point and the stop time are matched to 1e-9
    /// relative (1e-9 absolute below 1 s), at any time scale.
    #[test]
    fn steps_are_checked_to_a_relative_tolerance() {
        let mut e = Experiment::initial(Interface::CoSimulation);
        e.setup(0.0, Some(1000.0)).unwrap();
        e.time = 999.0;
        assert!(
            e.check_step(999.0 + 5e-7, 1.0).is_ok(),
            "within 1e-9 x 999 s"
        );
        assert!(e.check_step(999.0 + 5e-6, 0.5).is_err());
        // Ending 5e-7 s past a stop time of 1000 s is within its tolerance.
        assert!(e.check_step(999.0, 1.0 + 5e-7).is_ok());
        assert!(e.check_step(999.0, 1.0 + 5e-6).is_err());
        e.time = 0.5;
        assert!(e.check_step(0.5 + 5e-10, 0.1).is_ok());
        assert!(e.check_step(0.5 + 5e-9, 0.1).is_err());
    }
}
