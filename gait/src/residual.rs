//! Winter's residual analysis (Winter 2009, chapter 3): the cutoff at
//! which the signal distortion let through equals the noise removed.
//!
//! For each trial cutoff f the residual R(f) = rms(x - filtered(x, f)) is
//! computed. At high f only noise is removed and R falls on a straight line
//! whose value at 0 Hz, `a`, estimates the noise's rms; the chosen cutoff is
//! the lowest f at which R(f) <= a, where the residual is about as large as
//! the noise. The line is fitted (least squares) over the upper part of the
//! scan, [`NOISE_BAND`] of the Nyquist frequency, where a gait signal (power
//! below about 6 Hz) has no content left at the rates labs use.

use crate::filter::ZeroLag;
use crate::GaitError;

/// Trial cutoffs: from this, Hz...
pub const SCAN_START: f64 = 0.5;
/// ... in steps of this, Hz ...
pub const SCAN_STEP: f64 = 0.1;
/// ... to this fraction of the Nyquist frequency.
pub const SCAN_END: f64 = 0.9;
/// The part of the Nyquist frequency over which R is taken as pure noise.
pub const NOISE_BAND: (f64, f64) = (0.5, 0.9);

/// One signal's residual curve and the cutoff it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Residuals {
    /// Trial cutoffs, Hz.
    pub frequencies: Vec<f64>,
    /// R(f), in the signal's unit.
    pub rms: Vec<f64>,
    /// The noise line's value at 0 Hz, in the signal's unit.
    pub noise: f64,
    /// The chosen cutoff, Hz.
    pub cutoff: f64,
}

/// The residual analysis of `signal` sampled at `rate` Hz.
pub fn residual_analysis(signal: &[f64], rate: f64) -> Result<Residuals, GaitError> {
    let nyquist = rate / 2.0;
    let steps = ((SCAN_END * nyquist - SCAN_START) / SCAN_STEP).floor() as usize;
    let frequencies: Vec<f64> = (0..=steps)
        .map(|i| SCAN_START + i as f64 * SCAN_STEP)
        .collect();
    let rms = frequencies
        .iter()
        .map(|&f| {
            let filtered = ZeroLag::unchecked(f, rate).apply(signal);
            let sum: f64 = signal
                .iter()
                .zip(&filtered)
                .map(|(x, y)| (x - y).powi(2))
                .sum();
            (sum / signal.len() as f64).sqrt()
        })
        .collect::<Vec<_>>();
    let band: Vec<usize> = (0..frequencies.len())
        .filter(|&i| {
            frequencies[i] >= NOISE_BAND.0 * nyquist && frequencies[i] <= NOISE_BAND.1 * nyquist
        })
        .collect();
    if band.len() < 3 {
        return Err(GaitError::Invalid(format!(
            "a {rate:.2} Hz trial is too slow for the residual analysis: give --cutoff HZ"
        )));
    }
    let noise = line_at_zero(
        &band.iter().map(|&i| frequencies[i]).collect::<Vec<_>>(),
        &band.iter().map(|&i| rms[i]).collect::<Vec<_>>(),
    );
    let cutoff = frequencies
        .iter()
        .zip(&rms)
        .find(|(_, &r)| r <= noise)
        .map_or(frequencies[band[0]], |(&f, _)| f);
    Ok(Residuals {
        frequencies,
        rms,
        noise,
        cutoff,
    })
}

/// The least-squares line through (x, y), evaluated at x = 0.
fn line_at_zero(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    my - sxy / sxx * mx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noise_line_is_exact_for_a_line() {
        let x = [1.0, 2.0, 3.0, 4.0];
        let y = x.map(|v| 0.5 - 0.1 * v);
        assert!((line_at_zero(&x, &y) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn a_slow_signal_with_white_noise_gets_a_cutoff_above_its_content() {
        // 1 Hz motion plus deterministic pseudo-random noise of rms ~3 mm at
        // 100 Hz: the noise intercept estimates that rms, and the cutoff lies
        // above the 1 Hz content and well below the Nyquist frequency.
        let rate = 100.0;
        let mut state = 12345u64;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.01
        };
        let x: Vec<f64> = (0..300)
            .map(|i| 0.2 * (2.0 * std::f64::consts::PI * i as f64 / rate).sin() + noise())
            .collect();
        let r = residual_analysis(&x, rate).unwrap();
        let uniform_rms = 0.01 / 12f64.sqrt();
        assert!((r.noise / uniform_rms - 1.0).abs() < 0.2, "{}", r.noise);
        assert!(r.cutoff > 1.5 && r.cutoff < 10.0, "{}", r.cutoff);
    }
}
