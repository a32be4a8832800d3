//! The SwingKnee FMU as the driver uses it: loaded once with the `fmi` crate,
//! its interface checked against what the driver needs (read with
//! `fmi-description`, which also sees units), and instances that run whole
//! swings, reused between candidates by restoring a saved FMU state.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiImport;
use fmi_description::schema::FmiModelDescription;
use swingknee_model::{ThighMotion, Trajectory};

use crate::simulation::case::{InstanceKey, SwingCase, ThighChoice};
use crate::simulation::sample::{SwingSample, SwingTrajectory};
use crate::simulation::selectors;
use crate::DriverError;

/// (name, causality, unit) of every variable the driver reads or writes.
const REQUIRED: [(&str, &str, Option<&str>); 26] = [
    ("c_o", "parameter", Some("N.s/m")),
    ("f_c", "parameter", Some("N")),
    ("f_o", "parameter", Some("N")),
    ("K", "parameter", Some("N/m")),
    ("l_o", "parameter", Some("m")),
    ("C", "parameter", Some("N.s/m")),
    ("damper", "parameter", None),
    ("force_convention", "parameter", None),
    ("thigh_source", "parameter", None),
    ("thigh_derivatives", "parameter", None),
    ("amplitude_scale", "parameter", None),
    ("frequency_scale", "parameter", None),
    ("shank_angle_start", "parameter", Some("rad")),
    ("shank_angular_velocity_start", "parameter", Some("rad/s")),
    ("thigh_angle", "input", Some("rad")),
    ("thigh_angular_velocity", "input", Some("rad/s")),
    ("thigh_angular_acceleration", "input", Some("rad/s2")),
    ("hip_acceleration_x", "input", Some("m/s2")),
    ("hip_acceleration_y", "input", Some("m/s2")),
    ("knee_angle", "output", Some("rad")),
    ("shank_angle", "output", Some("rad")),
    ("shank_angular_velocity", "output", Some("rad/s")),
    ("damper_length", "output", Some("m")),
    ("damper_velocity", "output", Some("m/s")),
    ("damper_force", "output", Some("N")),
    ("stop_force", "output", Some("N")),
];

/// Value references of the variables in [`REQUIRED`], in that order.
#[derive(Debug, Clone, Copy)]
struct Vrs([u32; 26]);

impl Vrs {
    fn of(&self, name: &str) -> u32 {
        let i = REQUIRED.iter().position(|(n, _, _)| *n == name);
        self.0[i.expect("REQUIRED lists every name the driver uses")]
    }
}

/// A loaded FMU file.
pub struct FmuFile {
    import: Fmi2Import,
    vrs: Vrs,
    path: PathBuf,
}

impl FmuFile {
    /// Unpacks and checks the FMU at `path`.
    pub fn open(path: &Path) -> Result<Self, DriverError> {
        std::fs::metadata(path).map_err(|e| DriverError::FmuMissing {
            path: path.into(),
            reason: e.to_string(),
        })?;
        let invalid = |reason: String| DriverError::FmuInvalid {
            path: path.into(),
            reason,
        };
        let import: Fmi2Import =
            fmi::import::from_path(path).map_err(|e| invalid(e.to_string()))?;
        let xml_path = import.archive_path().join("modelDescription.xml");
        let text = std::fs::read_to_string(&xml_path).map_err(|e| invalid(e.to_string()))?;
        let description = fmi_description::from_xml(&text).map_err(|e| invalid(e.to_string()))?;
        let vrs = check_interface(&description).map_err(|reason| DriverError::Interface {
            path: path.into(),
            reason,
        })?;
        Ok(Self {
            import,
            vrs,
            path: path.into(),
        })
    }

    /// A new instance.
    pub fn instance(&self) -> Result<FmuInstance, DriverError> {
        install_logger();
        let inner = self
            .import
            .instantiate_cs("swingknee-driver", false, false)
            .map_err(|e| DriverError::FmuInvalid {
                path: self.path.clone(),
                reason: format!("fmi2Instantiate failed: {e}{}", last_message_suffix()),
            })?;
        Ok(FmuInstance {
            inner,
            vrs: self.vrs,
            configured: None,
        })
    }
}

fn check_interface(d: &FmiModelDescription) -> Result<Vrs, String> {
    let mut vrs = [0; 26];
    for (slot, (name, causality, unit)) in vrs.iter_mut().zip(REQUIRED) {
        let v = d
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("it has no variable {name:?}"))?;
        let theirs = v.causality.map(|c| c.as_str()).unwrap_or("local");
        if theirs != causality {
            return Err(format!(
                "{name} has causality {theirs}, expected {causality}"
            ));
        }
        if let Some(unit) = unit {
            let found = v.real.as_ref().and_then(|r| r.unit.as_deref());
            if found != Some(unit) {
                return Err(format!("{name} has unit {found:?}, expected {unit:?}"));
            }
        }
        *slot = v.value_reference;
    }
    Ok(Vrs(vrs))
}

/// One FMU instance, freed on drop (by the `fmi` crate's instance).
pub struct FmuInstance {
    inner: InstanceCS,
    vrs: Vrs,
    configured: Option<(InstanceKey, FmuState)>,
}

// SAFETY: FMI 2.0 lets a master call an instance from any thread as long as
// calls to one instance never overlap; `FmuInstance` is only reached through
// `&mut` (the evaluator keeps each in its own Mutex), so they cannot.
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
    /// restore that state and set only the damper's tunable parameters.
    pub fn run(&mut self, case: &SwingCase) -> Result<SwingTrajectory, DriverError> {
        let key = case.key();
        match &self.configured {
            Some((k, state)) if *k == key => {
                let status = self.inner.set_fmu_state(state);
                check("fmi2SetFMUstate", fmi::traits::FmiStatus::ok(status))?;
            }
            _ => self.initialise(case)?,
        }
        let names = case.damper.kind().parameter_names();
        let refs = names.map(|n| self.vrs.of(n));
        check(
            "fmi2SetReal",
            self.inner.set_real(&refs, &case.damper.values()),
        )?;

        let n = ((case.t_end / case.step) * (1.0 - 1e-12)).ceil() as usize;
        let mut samples = Vec::with_capacity(n + 1);
        let table = match &case.thigh {
            ThighChoice::Table(gait) => Some(gait.thigh()?),
            _ => None,
        };
        // Value references looked up once per swing, not once per step.
        let outputs = OUTPUTS.map(|n| self.vrs.of(n));
        let inputs = INPUTS.map(|n| self.vrs.of(n));
        let mut t = 0.0;
        if let Some(thigh) = &table {
            self.set_inputs(&inputs, thigh, t)?;
        }
        samples.push(self.sample(&outputs, t)?);
        for i in 1..=n {
            let next = (i as f64 * case.step).min(case.t_end);
            check("fmi2DoStep", self.inner.do_step(t, next - t, true))?;
            t = next;
            if let Some(thigh) = &table {
                self.set_inputs(&inputs, thigh, t)?;
            }
            samples.push(self.sample(&outputs, t)?);
        }
        Ok(Trajectory::from_samples(samples))
    }

    fn initialise(&mut self, case: &SwingCase) -> Result<(), DriverError> {
        self.configured = None;
        check("fmi2Reset", Common::reset(&mut self.inner))?;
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
        check(
            "fmi2SetInteger",
            self.inner.set_integer(
                &ints,
                &[
                    selectors::damper(case.damper.kind()),
                    selectors::convention(case.convention),
                    selectors::thigh_source(&case.thigh),
                    1,
                ],
            ),
        )?;
        let reals = [
            v.of("amplitude_scale"),
            v.of("frequency_scale"),
            v.of("shank_angle_start"),
            v.of("shank_angular_velocity_start"),
        ];
        check(
            "fmi2SetReal",
            self.inner.set_real(
                &reals,
                &[
                    amplitude,
                    frequency,
                    case.initial.shank_angle,
                    case.initial.shank_angular_velocity,
                ],
            ),
        )?;
        check(
            "fmi2SetupExperiment",
            self.inner.setup_experiment(None, 0.0, None),
        )?;
        check(
            "fmi2EnterInitializationMode",
            self.inner.enter_initialization_mode(),
        )?;
        check(
            "fmi2ExitInitializationMode",
            self.inner.exit_initialization_mode(),
        )?;
        let state = self
            .inner
            .get_fmu_state()
            .map_err(|e| fmu_error("fmi2GetFMUstate", e))?;
        self.configured = Some((case.key(), state));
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
        check("fmi2SetReal", self.inner.set_real(refs, &values))
    }

    fn sample(&mut self, refs: &[u32; 7], t: f64) -> Result<SwingSample, DriverError> {
        let mut out = [0.0; 7];
        check("fmi2GetReal", self.inner.get_real(refs, &mut out))?;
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

fn check<T>(call: &'static str, result: Result<T, Fmi2Error>) -> Result<(), DriverError> {
    result.map(|_| ()).map_err(|e| fmu_error(call, e))
}

fn fmu_error(call: &'static str, e: Fmi2Error) -> DriverError {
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
