//! SwingController.fmu as the driver uses it: loaded with the `fmi` crate
//! (either standard), its interface checked, and instances that take a law,
//! sample the knee angle each step and put out the damper command.

use std::path::{Path, PathBuf};

use swingknee_model::Controller;

use super::{instantiate, open_checked, Calls, Expected, Import, Required};
use crate::DriverError;

/// Every variable the driver reads or writes.
const REQUIRED: [Required; 14] = [
    ("controller", "parameter", None),
    ("passive_command", "parameter", None),
    ("cadence", "parameter", None),
    ("schedule_cadence_1", "parameter", None),
    ("schedule_command_1", "parameter", None),
    ("base_command", "parameter", None),
    ("flexion_onset", "parameter", Some("rad")),
    ("flexion_gain", "parameter", Some("1/rad")),
    ("extension_onset", "parameter", Some("rad")),
    ("extension_gain", "parameter", Some("1/rad")),
    ("knee_angle", "input", Some("rad")),
    ("damper_command", "output", None),
    ("schedule_cadence_4", "parameter", None),
    ("schedule_command_4", "parameter", None),
];

/// Value references of [`REQUIRED`], in that order.
#[derive(Debug, Clone, Copy)]
struct Vrs([u32; 14]);

impl Vrs {
    fn of(&self, name: &str) -> u32 {
        let i = REQUIRED.iter().position(|(n, _, _)| *n == name);
        self.0[i.expect("REQUIRED lists every name the driver uses")]
    }
}

/// A loaded SwingController.fmu.
pub struct ControllerFile {
    import: Import,
    vrs: Vrs,
    path: PathBuf,
}

impl ControllerFile {
    /// Unpacks and checks the FMU at `path`.
    pub fn open(path: &Path) -> Result<Self, DriverError> {
        let expected = Expected {
            model: "SwingController",
            flag: "--controller-fmu",
        };
        let (import, vrs) = open_checked(path, expected, &REQUIRED)?;
        // The schedule's knots 2 and 3 sit between 1 and 4 (the table's
        // contiguous references, checked by the FMU's own tests).
        Ok(Self {
            import,
            vrs: Vrs(vrs),
            path: path.into(),
        })
    }

    /// A new instance.
    pub fn instance(&self) -> Result<ControllerInstance, DriverError> {
        Ok(ControllerInstance {
            inner: instantiate(&self.import, &self.path)?,
            vrs: self.vrs,
        })
    }
}

/// One SwingController instance.
pub struct ControllerInstance {
    inner: Box<dyn Calls>,
    vrs: Vrs,
}

// SAFETY: as for `FmuInstance`: calls to one instance never overlap, since it
// is only reached through `&mut` (the evaluator keeps each in its own Mutex).
unsafe impl Send for ControllerInstance {}

impl ControllerInstance {
    /// Resets and initialises the instance with `law`; returns its command
    /// before the first sample.
    pub fn start(&mut self, law: &Controller) -> Result<f64, DriverError> {
        self.inner.reset()?;
        let v = self.vrs;
        let (selector, names, values): (i32, Vec<&str>, Vec<f64>) = match *law {
            Controller::Passive(u) => (1, vec!["passive_command"], vec![u]),
            Controller::Scheduled { schedule, cadence } => {
                let first = v.of("schedule_cadence_1");
                let commands = v.of("schedule_command_1");
                let mut refs: Vec<u32> = (0..4).map(|k| first + k).collect();
                refs.extend((0..4).map(|k| commands + k));
                refs.push(v.of("cadence"));
                let mut values = schedule.cadences.to_vec();
                values.extend(schedule.commands);
                values.push(cadence);
                self.inner.set_integers(&[v.of("controller")], &[2])?;
                self.inner.set_reals(&refs, &values)?;
                return self.initialised();
            }
            Controller::Phase(g) => (
                3,
                vec![
                    "base_command",
                    "flexion_onset",
                    "flexion_gain",
                    "extension_onset",
                    "extension_gain",
                ],
                vec![
                    g.base,
                    g.flexion_onset,
                    g.flexion_gain,
                    g.extension_onset,
                    g.extension_gain,
                ],
            ),
        };
        self.inner
            .set_integers(&[v.of("controller")], &[selector])?;
        let refs: Vec<u32> = names.iter().map(|n| v.of(n)).collect();
        self.inner.set_reals(&refs, &values)?;
        self.initialised()
    }

    fn initialised(&mut self) -> Result<f64, DriverError> {
        self.inner.initialize()?;
        self.command()
    }

    /// The command it puts out now.
    pub fn command(&mut self) -> Result<f64, DriverError> {
        let mut out = [0.0];
        self.inner
            .get_reals(&[self.vrs.of("damper_command")], &mut out)?;
        Ok(out[0])
    }

    /// Samples `knee_angle` (rad) at `t` and steps by `h` (s).
    pub fn step(&mut self, t: f64, h: f64, knee_angle: f64) -> Result<(), DriverError> {
        self.inner
            .set_reals(&[self.vrs.of("knee_angle")], &[knee_angle])?;
        self.inner.do_step(t, h)
    }
}
