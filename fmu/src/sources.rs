//! The thigh motions built into the FMUs (Winter's samples splined, and the
//! paper's Eq. (7) fitted to them), read from an FMU's resources at
//! instantiation, and their scaled versions theta(t) = A_s theta0(F_s t).

use swingknee_model::{
    winter_harmonic, GaitTable, HarmonicThigh, SampledThigh, Scaled, ThighInputs, ThighMotion,
    ThighRates,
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

    /// A warning when a step from `t0` to `t1` (model time, s) takes a motion
    /// run at `frequency` past the end of the samples, where the splines'
    /// end cubics are extended (the hip accelerations, which Eq. (7) also
    /// takes from the samples, included): said once, on the step that crosses.
    pub fn leaves_the_data(&self, frequency: f64, t0: f64, t1: f64) -> Option<String> {
        let (_, end) = self.winter.domain();
        (frequency * t0 <= end && frequency * t1 > end).then(|| {
            format!(
                "t = {t1} s is past the end of the gait data ({end} s, {} s at frequency_scale = {frequency}): from here on the motion is the splines' end cubics extended",
                end / frequency
            )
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
    fn next_knot(&self, t: f64) -> Option<f64> {
        match self {
            BuiltinMotion::Winter(m) => m.next_knot(t),
            BuiltinMotion::Harmonic(m) => m.next_knot(t),
        }
    }
}

impl ThighRates for BuiltinMotion<'_> {
    fn rates(&self, t: f64) -> [ThighInputs; 2] {
        match self {
            BuiltinMotion::Winter(m) => m.rates(t),
            BuiltinMotion::Harmonic(m) => m.rates(t),
        }
    }
}
