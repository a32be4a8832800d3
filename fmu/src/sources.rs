//! The thigh motions built into the FMUs (Winter's samples splined, and the
//! paper's Eq. (7) fitted to them), read from an FMU's resources at
//! instantiation, and their scaled versions theta(t) = A_s theta0(F_s t).

use swingknee_model::{
    winter_harmonic, GaitTable, HarmonicThigh, SampledThigh, Scaled, ThighInputs, ThighMotion,
};

/// Which built-in motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Builtin {
    /// Winter's samples, splined.
    Winter,
    /// Eq. (7) fitted to Winter's samples.
    Harmonic,
}

/// The built-in motions of one gait table.
pub struct Sources {
    winter: SampledThigh,
    harmonic: HarmonicThigh<SampledThigh>,
}

impl Sources {
    /// Splines and Eq. (7) fit of a gait table.
    pub fn new(gait: &GaitTable) -> Result<Self, String> {
        let err = |e: swingknee_model::ModelError| format!("the gait data cannot be used: {e}");
        Ok(Self {
            winter: gait.thigh().map_err(err)?,
            harmonic: winter_harmonic(gait).map_err(err)?,
        })
    }

    /// `which` motion scaled by the amplitude and frequency factors (checked
    /// positive by the caller's settings).
    pub fn motion(&self, which: Builtin, amplitude: f64, frequency: f64) -> BuiltinMotion<'_> {
        match which {
            Builtin::Winter => BuiltinMotion::Winter(Scaled {
                inner: &self.winter,
                amplitude,
                frequency,
            }),
            Builtin::Harmonic => BuiltinMotion::Harmonic(Scaled {
                inner: &self.harmonic,
                amplitude,
                frequency,
            }),
        }
    }
}

/// A scaled built-in motion.
pub enum BuiltinMotion<'a> {
    /// Winter's samples.
    Winter(Scaled<&'a SampledThigh>),
    /// Eq. (7).
    Harmonic(Scaled<&'a HarmonicThigh<SampledThigh>>),
}

impl ThighMotion for BuiltinMotion<'_> {
    fn at(&self, t: f64) -> ThighInputs {
        match self {
            BuiltinMotion::Winter(m) => m.at(t),
            BuiltinMotion::Harmonic(m) => m.at(t),
        }
    }
}
