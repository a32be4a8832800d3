//! GaitSource.fmu as the driver uses it: loaded with the `fmi` crate (either
//! standard), its interface checked, and instances that put out the thigh
//! and hip motion SwingKnee's inputs take.

use std::path::{Path, PathBuf};

use super::{instantiate, open_checked, Calls, Expected, Import, Required};
use crate::DriverError;

/// Every variable the driver reads or writes.
const REQUIRED: [Required; 8] = [
    ("source", "parameter", None),
    ("amplitude_scale", "parameter", None),
    ("frequency_scale", "parameter", None),
    ("thigh_angle", "output", Some("rad")),
    ("thigh_angular_velocity", "output", Some("rad/s")),
    ("thigh_angular_acceleration", "output", Some("rad/s2")),
    ("hip_acceleration_x", "output", Some("m/s2")),
    ("hip_acceleration_y", "output", Some("m/s2")),
];

/// GaitSource's `source`: Winter's data, splined.
pub const SOURCE_WINTER: i32 = 1;
/// GaitSource's `source`: the paper's Eq. (7) fitted to it.
pub const SOURCE_HARMONIC: i32 = 2;

/// A loaded GaitSource.fmu.
pub struct GaitSourceFile {
    import: Import,
    vrs: [u32; 8],
    path: PathBuf,
}

impl GaitSourceFile {
    /// Unpacks and checks the FMU at `path`.
    pub fn open(path: &Path) -> Result<Self, DriverError> {
        let expected = Expected {
            model: "GaitSource",
            flag: "--gait-source-fmu",
        };
        let (import, vrs) = open_checked(path, expected, &REQUIRED)?;
        Ok(Self {
            import,
            vrs,
            path: path.into(),
        })
    }

    /// A new instance.
    pub fn instance(&self) -> Result<GaitSourceInstance, DriverError> {
        Ok(GaitSourceInstance {
            inner: instantiate(&self.import, &self.path)?,
            vrs: self.vrs,
        })
    }
}

/// One GaitSource instance.
pub struct GaitSourceInstance {
    inner: Box<dyn Calls>,
    vrs: [u32; 8],
}

// SAFETY: as for `FmuInstance`: calls to one instance never overlap, since it
// is only reached through `&mut`.
unsafe impl Send for GaitSourceInstance {}

impl GaitSourceInstance {
    /// Resets and initialises the instance for `source` (`SOURCE_WINTER` or
    /// `SOURCE_HARMONIC`) at the scales `amplitude` and `frequency`; returns
    /// its outputs at the start.
    pub fn start(
        &mut self,
        source: i32,
        amplitude: f64,
        frequency: f64,
    ) -> Result<[f64; 5], DriverError> {
        self.inner.reset()?;
        self.inner.set_integers(&[self.vrs[0]], &[source])?;
        self.inner
            .set_reals(&self.vrs[1..3], &[amplitude, frequency])?;
        self.inner.initialize()?;
        self.outputs()
    }

    /// The thigh angle, velocity and acceleration and the hip's two
    /// accelerations it puts out now (SwingKnee's five inputs, in order).
    pub fn outputs(&mut self) -> Result<[f64; 5], DriverError> {
        let mut out = [0.0; 5];
        self.inner.get_reals(&self.vrs[3..], &mut out)?;
        Ok(out)
    }

    /// Steps by `h` (s) from `t`.
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), DriverError> {
        self.inner.do_step(t, h)
    }
}
