//! The SwingKnee FMU as the driver uses it, FMI 2.0 or 3.0: loaded once with
//! the `fmi` crate, its interface checked against what the driver needs (names,
//! causalities, units), and instances that run whole swings. The standards'
//! calls differ in name and shape only ([`v2`], [`v3`]); what a swing is, here.
//! FMI 2.0 instances are reused between candidates by restoring a saved FMU
//! state; FMI 3.0 ones are reset and initialised again, since the `fmi` crate
//! (0.8) does not offer FMI 3.0's FMU states. A controlled swing couples the
//! instance with a SwingController.fmu instance ([`controller`]), the two
//! stepped side by side as a co-simulation master would.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use swingknee_model::{ThighMotion, Trajectory};

use crate::simulation::case::{InstanceKey, SwingCase, ThighChoice};
use crate::simulation::sample::{SwingSample, SwingTrajectory};
use crate::simulation::selectors;
use crate::DriverError;
use controller::ControllerInstance;
use interface::{Required, Vrs, REQUIRED, SPENCER_PARAMETERS};

pub mod controller;
pub mod gait_source;
mod interface;
mod system;
mod v2;
mod v3;

/// A variable as the FMU's model description declares it.
struct Declared {
    name: String,
    causality: &'static str,
    /// The unit of a Real (Float64), through its declared type in FMI 3.0.
    unit: Option<String>,
    value_reference: u32,
}

/// The import of either standard.
enum Import {
    V2(fmi::fmi2::import::Fmi2Import),
    V3(fmi::fmi3::import::Fmi3Import),
}

/// A loaded FMU file.
pub struct FmuFile {
    import: Import,
    vrs: Vrs,
    path: PathBuf,
}

impl FmuFile {
    /// Unpacks and checks the FMU at `path`.
    pub fn open(path: &Path) -> Result<Self, DriverError> {
        let expected = Expected {
            model: "SwingKnee",
            flag: "--fmu",
        };
        let (import, vrs) = open_checked(path, expected, &REQUIRED)?;
        Ok(Self {
            import,
            vrs: Vrs(vrs),
            path: path.into(),
        })
    }

    /// A new instance.
    pub fn instance(&self) -> Result<FmuInstance, DriverError> {
        Ok(FmuInstance {
            inner: instantiate(&self.import, &self.path)?,
            vrs: self.vrs,
            configured: None,
        })
    }
}

/// What an FMU file should be: its model's name and the flag that names
/// the file, for the messages.
#[derive(Debug, Clone, Copy)]
struct Expected {
    model: &'static str,
    flag: &'static str,
}

/// Unpacks the FMU at `path` (either standard) and finds the value
/// references of `required`, checking their causalities and units.
fn open_checked<const N: usize>(
    path: &Path,
    expected: Expected,
    required: &[Required; N],
) -> Result<(Import, [u32; N]), DriverError> {
    std::fs::metadata(path).map_err(|e| DriverError::FmuMissing {
        path: path.into(),
        flag: expected.flag,
        reason: e.to_string(),
    })?;
    let invalid = |reason: String| DriverError::FmuInvalid {
        path: path.into(),
        reason,
    };
    let version = fmi::import::peek_descr_path(path)
        .map_err(|e| invalid(e.to_string()))?
        .fmi_version;
    let (import, declared) = if version.starts_with("3.") {
        let import: fmi::fmi3::import::Fmi3Import =
            fmi::import::from_path(path).map_err(|e| invalid(e.to_string()))?;
        let declared = v3::declared(&import);
        (Import::V3(import), declared)
    } else {
        let import: fmi::fmi2::import::Fmi2Import =
            fmi::import::from_path(path).map_err(|e| invalid(e.to_string()))?;
        let declared = v2::declared(&import).map_err(invalid)?;
        (Import::V2(import), declared)
    };
    let vrs = check_interface(&declared, required).map_err(|reason| DriverError::Interface {
        path: path.into(),
        model: expected.model,
        reason,
    })?;
    Ok((import, vrs))
}

/// A Co-Simulation instance of `import` (the FMU at `path`).
fn instantiate(import: &Import, path: &Path) -> Result<Box<dyn Calls>, DriverError> {
    install_logger();
    let failed = |call: &str, e: String| DriverError::FmuInvalid {
        path: path.into(),
        reason: format!("{call} failed: {e}{}", last_message_suffix()),
    };
    Ok(match import {
        Import::V2(import) => {
            Box::new(v2::Instance::new(import).map_err(|e| failed("fmi2Instantiate", e))?)
        }
        Import::V3(import) => Box::new(
            v3::Instance::new(import).map_err(|e| failed("fmi3InstantiateCoSimulation", e))?,
        ),
    })
}

fn check_interface<const N: usize>(
    declared: &[Declared],
    required: &[Required; N],
) -> Result<[u32; N], String> {
    let mut vrs = [0; N];
    for (slot, &(name, causality, unit)) in vrs.iter_mut().zip(required) {
        let v = declared
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("it has no variable {name:?}"))?;
        if v.causality != causality {
            return Err(format!(
                "{name} has causality {}, expected {causality}",
                v.causality
            ));
        }
        if let Some(unit) = unit {
            if v.unit.as_deref() != Some(unit) {
                return Err(format!("{name} has unit {:?}, expected {unit:?}", v.unit));
            }
        }
        *slot = v.value_reference;
    }
    Ok(vrs)
}

/// An instance of either standard.
/// What a swing asks of an instance, whichever the standard ([`v2`], [`v3`]):
/// each call's error names the FMI function that failed.
trait Calls {
    fn reset(&mut self) -> Result<(), DriverError>;
    fn set_reals(&mut self, refs: &[u32], values: &[f64]) -> Result<(), DriverError>;
    fn set_integers(&mut self, refs: &[u32], values: &[i32]) -> Result<(), DriverError>;
    fn initialize(&mut self) -> Result<(), DriverError>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), DriverError>;
    fn get_reals(&mut self, refs: &[u32], out: &mut [f64]) -> Result<(), DriverError>;
    /// Saves the state after initialisation, where the standard's import
    /// can (true).
    fn save(&mut self) -> Result<bool, DriverError>;
    /// Restores what [`Calls::save`] saved.
    fn restore(&mut self) -> Result<(), DriverError>;
}

/// One FMU instance, freed on drop (by the `fmi` crate's instance).
pub struct FmuInstance {
    /// Boxed: the `fmi` crate's instances hold their whole bindings
    /// (kilobytes), and either standard's.
    inner: Box<dyn Calls>,
    vrs: Vrs,
    /// The configuration the instance was initialised for, and whether its
    /// state then was saved (restored for the next case of that key).
    configured: Option<(InstanceKey, bool)>,
}

// SAFETY: FMI 2.0 and 3.0 let an importer call an instance from any thread as
// long as calls to one instance never overlap; `FmuInstance` is only reached
// through `&mut` (the evaluator keeps each in its own Mutex), so they cannot.
unsafe impl Send for FmuInstance {}

const OUTPUTS: [&str; 7] = [
    "knee_angle",
    "shank_angle",
    "shank_angular_velocity",
    "damper_length",
    "damper_velocity",
    "damper_force",
    "stop_force",
];

/// The thigh inputs, in the order [`FmuInstance::set_inputs`] writes them.
const INPUTS: [&str; 5] = [
    "thigh_angle",
    "thigh_angular_velocity",
    "thigh_angular_acceleration",
    "hip_acceleration_x",
    "hip_acceleration_y",
];

impl FmuInstance {
    /// Simulates `case` and returns its samples (one per communication
    /// point). The first case of a configuration initialises the instance and
    /// saves its state at t = 0; later cases with the same configuration
    /// restore that state and set only the damper's tunable parameters. A
    /// controlled case needs [`FmuInstance::run_controlled`].
    pub fn run(&mut self, case: &SwingCase) -> Result<SwingTrajectory, DriverError> {
        self.run_with(case, None)
    }

    /// Simulates the controlled `case`, its controller on `controller`
    /// (reset and initialised for the case's law), the two coupled as a
    /// fixed-step Jacobi master couples them (libcosim's): at each
    /// communication point the controller samples the knee angle and the knee
    /// takes the command the controller put out there, one sample late.
    pub fn run_controlled(
        &mut self,
        case: &SwingCase,
        controller: &mut ControllerInstance,
    ) -> Result<SwingTrajectory, DriverError> {
        self.run_with(case, Some(controller))
    }

    /// Simulates `case`, and its controller on `controller` when it has one.
    fn run_with(
        &mut self,
        case: &SwingCase,
        mut controller: Option<&mut ControllerInstance>,
    ) -> Result<SwingTrajectory, DriverError> {
        let start_command = match (&case.control, controller.as_deref_mut()) {
            (None, _) => None,
            (Some(control), Some(c)) => Some(c.start(&control.law)?),
            (Some(_), None) => {
                return Err(DriverError::Usage(
                    "a controlled swing needs SwingController.fmu (--controller-fmu)".into(),
                ))
            }
        };
        let key = case.key();
        match &self.configured {
            Some((k, true)) if *k == key && start_command.is_none() => self.inner.restore()?,
            _ => self.initialise(case, start_command, None)?,
        }
        self.set_damper(case)?;

        let n = ((case.t_end / case.step) * (1.0 - 1e-12)).ceil() as usize;
        let mut samples = Vec::with_capacity(n + 1);
        let table = match &case.thigh {
            ThighChoice::Table(gait) => Some(gait.thigh()?),
            _ => None,
        };
        // Value references looked up once per swing, not once per step.
        let outputs = OUTPUTS.map(|n| self.vrs.of(n));
        let inputs = INPUTS.map(|n| self.vrs.of(n));
        let command = self.vrs.of("damper_command");
        let mut t = 0.0;
        if let Some(thigh) = &table {
            self.set_inputs(&inputs, thigh, t)?;
        }
        samples.push(self.sample(&outputs, t)?);
        for i in 1..=n {
            let next = (i as f64 * case.step).min(case.t_end);
            if let Some(c) = controller.as_deref_mut() {
                // A Jacobi master's transfer: the controller samples the
                // knee angle at t, the knee takes the command the controller
                // put out at t; then both step from t.
                let u = c.command()?;
                let angle = samples[samples.len() - 1].knee_angle;
                c.step(t, next - t, angle)?;
                self.inner.set_reals(&[command], &[u])?;
            }
            self.inner.do_step(t, next - t)?;
            t = next;
            if let Some(thigh) = &table {
                self.set_inputs(&inputs, thigh, t)?;
            }
            samples.push(self.sample(&outputs, t)?);
        }
        Ok(Trajectory::from_samples(samples))
    }

    /// Sets the case's damper parameters (tunable: after initialisation
    /// too), and the Spencer damper's when it acts.
    fn set_damper(&mut self, case: &SwingCase) -> Result<(), DriverError> {
        let names = case.damper.kind().parameter_names();
        let refs = names.map(|n| self.vrs.of(n));
        self.inner.set_reals(&refs, &case.damper.values())?;
        if let Some(d) = &case.spencer {
            let refs = SPENCER_PARAMETERS.map(|n| self.vrs.of(n));
            let values = [
                d.c0, d.k0, d.c1, d.k1, d.x0, d.alpha, d.gamma, d.beta, d.a, d.n,
            ];
            self.inner.set_reals(&refs, &values)?;
        }
        Ok(())
    }

    /// Resets and initialises the instance for `case`; with a controller,
    /// its field and `start_command`, the command the field starts settled
    /// at (then no state is saved: the field's start level is in it); with
    /// `thigh`, the thigh from the inputs (`thigh_source` = 1, their
    /// derivatives given), set to those values: the coupled system's knee.
    fn initialise(
        &mut self,
        case: &SwingCase,
        start_command: Option<f64>,
        thigh: Option<[f64; 5]>,
    ) -> Result<(), DriverError> {
        self.configured = None;
        self.inner.reset()?;
        if let (Some(control), Some(u)) = (&case.control, start_command) {
            let f = control.field;
            let names = [
                "field_c_o",
                "field_f_c",
                "field_saturation",
                "field_time_constant",
                "damper_command",
            ];
            let values = [f.c_o_gain, f.f_c_gain, f.saturation, f.time_constant, u];
            self.inner
                .set_reals(&names.map(|n| self.vrs.of(n)), &values)?;
        }
        let (amplitude, frequency) = match case.thigh {
            ThighChoice::Table(_) => (1.0, 1.0),
            ThighChoice::Winter {
                amplitude,
                frequency,
            }
            | ThighChoice::Harmonic {
                amplitude,
                frequency,
            } => (amplitude, frequency),
        };
        let v = self.vrs;
        let ints = [
            v.of("damper"),
            v.of("force_convention"),
            v.of("thigh_source"),
            v.of("thigh_derivatives"),
        ];
        self.inner.set_integers(
            &ints,
            &[
                if case.spencer.is_some() {
                    selectors::DAMPER_SPENCER
                } else {
                    selectors::damper(case.damper.kind())
                },
                selectors::convention(case.convention),
                if thigh.is_some() {
                    selectors::THIGH_INPUTS
                } else {
                    selectors::thigh_source(&case.thigh)
                },
                1,
            ],
        )?;
        let reals = [
            v.of("amplitude_scale"),
            v.of("frequency_scale"),
            v.of("shank_angle_start"),
            v.of("shank_angular_velocity_start"),
        ];
        self.inner.set_reals(
            &reals,
            &[
                amplitude,
                frequency,
                case.initial.shank_angle,
                case.initial.shank_angular_velocity,
            ],
        )?;
        if let Some(values) = thigh {
            self.inner
                .set_reals(&INPUTS.map(|n| self.vrs.of(n)), &values)?;
        }
        self.inner.initialize()?;
        if start_command.is_none() {
            let saved = self.inner.save()?;
            self.configured = Some((case.key(), saved));
        }
        Ok(())
    }

    fn set_inputs(
        &mut self,
        refs: &[u32; 5],
        thigh: &impl ThighMotion,
        t: f64,
    ) -> Result<(), DriverError> {
        let u = thigh.at(t);
        let values = [
            u.angle,
            u.angular_velocity,
            u.angular_acceleration,
            u.hip_acceleration_x,
            u.hip_acceleration_y,
        ];
        self.inner.set_reals(refs, &values)
    }

    fn sample(&mut self, refs: &[u32; 7], t: f64) -> Result<SwingSample, DriverError> {
        let mut out = [0.0; 7];
        self.inner.get_reals(refs, &mut out)?;
        let [knee_angle, shank_angle, shank_angular_velocity, damper_length, damper_velocity, damper_force, stop_force] =
            out;
        Ok(SwingSample {
            t,
            knee_angle,
            shank_angle,
            shank_angular_velocity,
            damper_length,
            damper_velocity,
            damper_force,
            stop_force,
        })
    }
}

/// The error of the FMI function `call` that failed with `e`, with the FMU's
/// last message (both standards).
fn fmu_error(call: &'static str, e: impl std::fmt::Display) -> DriverError {
    DriverError::Fmu {
        call,
        message: format!("{e}{}", last_message_suffix()),
    }
}

thread_local! {
    /// The last Warning/Error message the FMU logged on this thread (the
    /// logger callback runs on the calling thread).
    static LAST_MESSAGE: RefCell<Option<String>> = const { RefCell::new(None) };
}

fn last_message_suffix() -> String {
    LAST_MESSAGE
        .with(|m| m.borrow_mut().take())
        .map_or(String::new(), |m| format!(": {m}"))
}

/// Collects the FMU's messages, which the `fmi` crate forwards to `log`.
struct FmuLog;

impl log::Log for FmuLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            let text = record.args().to_string();
            LAST_MESSAGE.with(|m| *m.borrow_mut() = Some(text));
        }
    }
    fn flush(&self) {}
}

fn install_logger() {
    static LOGGER: FmuLog = FmuLog;
    if log::set_logger(&LOGGER).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
}
