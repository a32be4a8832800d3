//! The zero-lag low-pass Butterworth filter of biomechanics (Winter 2009,
//! chapter 3): a 2nd-order Butterworth run forward then backward, 4th order
//! overall with no phase lag.
//!
//! The filter comes from `sci-rs`, whose `butter_dyn` and `sosfiltfilt_dyn`
//! port scipy's `butter` and `sosfiltfilt` (same odd extension of
//! 3 x (2 sections + 1) samples at each end, same initial states scaled to the
//! first sample), so the result is scipy's `filtfilt(*butter(2, fc / (fs / 2)),
//! x)` to rounding (tests/test_gait_filter.py compares them). The cutoff is
//! the -3 dB frequency of one pass (scipy's and Winter's data's usage: the
//! -3 dB point of the two passes together lies at 0.80 fc); Winter's filtered
//! Table A.2 is reproduced with fc = 6 Hz this way.

use sci_rs::signal::filter::design::{
    butter_dyn, DigitalFilter, FilterBandType, FilterOutputType, Sos,
};
use sci_rs::signal::filter::sosfiltfilt_dyn;

use crate::GaitError;

/// The order of each pass.
pub const ORDER: usize = 2;

/// The lowest sampling rate per hertz of cutoff. A digital Butterworth needs
/// fc < fs/2; near it the bilinear transform's warping leaves the filter
/// passing nearly everything, so the pipeline asks for fs >= 4 fc (a 6 Hz
/// gait cutoff needs 24 Hz; labs record at 50 to 200 Hz).
pub const RATE_PER_CUTOFF: f64 = 4.0;

/// Fewest samples the filter accepts: more than the 9 samples of padding.
pub const MIN_SAMPLES: usize = 10;

/// A zero-lag low-pass filter at one cutoff and rate.
#[derive(Debug, Clone)]
pub struct ZeroLag {
    sections: Vec<Sos<f64>>,
    /// Cutoff of each pass, Hz.
    pub cutoff: f64,
    /// Sampling rate, Hz.
    pub rate: f64,
}

impl ZeroLag {
    /// The filter for `cutoff` Hz at `rate` Hz; refuses a rate below
    /// [`RATE_PER_CUTOFF`] times the cutoff.
    pub fn new(cutoff: f64, rate: f64) -> Result<Self, GaitError> {
        if !(cutoff.is_finite() && cutoff > 0.0) {
            return Err(GaitError::Invalid(format!(
                "--cutoff {cutoff} must be a positive number of Hz"
            )));
        }
        if !(rate.is_finite() && rate > 0.0) {
            return Err(GaitError::Invalid(format!(
                "the sampling rate {rate} Hz must be positive: give --rate HZ"
            )));
        }
        if rate < RATE_PER_CUTOFF * cutoff {
            return Err(GaitError::RateTooLow {
                cutoff,
                rate,
                needed: RATE_PER_CUTOFF * cutoff,
            });
        }
        Ok(Self::unchecked(cutoff, rate))
    }

    /// The filter without the rate check (the residual analysis scans
    /// cutoffs up to near the Nyquist frequency); needs 0 < cutoff < rate/2.
    pub(crate) fn unchecked(cutoff: f64, rate: f64) -> Self {
        let DigitalFilter::Sos(design) = butter_dyn(
            ORDER,
            vec![cutoff],
            Some(FilterBandType::Lowpass),
            Some(false),
            Some(FilterOutputType::Sos),
            Some(rate),
        ) else {
            unreachable!("butter_dyn returns the output type it is asked for");
        };
        Self {
            sections: design.sos,
            cutoff,
            rate,
        }
    }

    /// The filtered signal (same length); `signal` needs at least
    /// [`MIN_SAMPLES`] finite samples.
    pub fn apply(&self, signal: &[f64]) -> Vec<f64> {
        debug_assert!(signal.len() >= MIN_SAMPLES);
        sosfiltfilt_dyn(signal.iter(), &self.sections)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_slow_and_stops_fast_without_lag() {
        // 1 Hz + 20 Hz at 200 Hz through a 6 Hz filter: the gain of the two
        // passes is |H|^2 = 1 / (1 + (f/fc)^4) (analogue prototype; the
        // bilinear warping changes it by < 1 % here).
        let rate = 200.0;
        let f = ZeroLag::new(6.0, rate).unwrap();
        let t: Vec<f64> = (0..400).map(|i| i as f64 / rate).collect();
        let slow = |t: f64| (2.0 * std::f64::consts::PI * t).sin();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| slow(t) + (2.0 * std::f64::consts::PI * 20.0 * t).sin())
            .collect();
        let y = f.apply(&x);
        let gain_1hz = 1.0 / (1.0 + (1.0f64 / 6.0).powi(4));
        for i in 50..350 {
            // No lag: the 1 Hz part comes through in phase.
            assert!((y[i] - gain_1hz * slow(t[i])).abs() < 0.01, "{i}: {}", y[i]);
        }
        assert!(ZeroLag::new(20.0, 69.9)
            .unwrap_err()
            .to_string()
            .contains("at least 80.0 Hz"));
        assert!(ZeroLag::new(-1.0, 69.9).is_err());
    }
}
