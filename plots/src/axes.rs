//! Axis ranges, tick positions, tick-label and number formatting, and the
//! width of the y label area, shared by line plots and heatmaps.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::text::text_width;
use super::{AXIS_DESC_PX, TICK_PX};

pub(super) const X_TICKS: usize = 10;
pub(super) const Y_TICKS: usize = 8;
pub(super) const MARGIN_LEFT: u32 = 15;

/// Running min/max of finite values.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Bounds(pub(super) Option<(f64, f64)>);

impl Bounds {
    pub(super) fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.0 = Some(match self.0 {
                None => (v, v),
                Some((lo, hi)) => (lo.min(v), hi.max(v)),
            });
        }
    }

    pub(super) fn merge(&mut self, other: Bounds) {
        if let Some((lo, hi)) = other.0 {
            self.add(lo);
            self.add(hi);
        }
    }

    /// The range widened by `frac` of its span on each side (degenerate
    /// ranges are widened to a sensible non-zero span).
    pub(super) fn padded(self, frac: f64) -> Result<(f64, f64), String> {
        let (lo, hi) = match self.0 {
            None => return Ok((0.0, 1.0)),
            Some(b) => b,
        };
        let span = hi - lo;
        if !span.is_finite() {
            return Err(format!("data range {lo:e}..{hi:e} is too large to plot"));
        }
        let scale = lo.abs().max(hi.abs());
        let (lo, hi) = if span <= scale * 1e-9 {
            let pad = if scale > 0.0 { 0.1 * scale } else { 1.0 };
            (lo - pad, hi + pad)
        } else {
            (lo - frac * span, hi + frac * span)
        };
        if lo.is_finite() && hi.is_finite() {
            Ok((lo, hi))
        } else {
            Err("data range is too large to plot".to_string())
        }
    }
}

/// The tick positions plotters uses for `n` labels over `lo..hi`.
pub(super) fn key_points(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    use plotters::coord::ranged1d::Ranged;
    RangedCoordf64::from(lo..hi).key_points(n)
}

/// How tick labels of one axis are written: fixed decimals, or scientific
/// for very large or very small values.
#[derive(Debug, Clone, Copy)]
pub(super) struct TickFormat {
    decimals: usize,
    scientific: bool,
    step: f64,
}

impl TickFormat {
    pub(super) fn for_ticks(ticks: &[f64]) -> Self {
        let step = ticks
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(f64::INFINITY, f64::min);
        let step = if step.is_finite() && step > 0.0 {
            step
        } else {
            ticks.first().map_or(1.0, |v| v.abs().max(1e-300))
        };
        let largest = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scientific = largest >= 1e6 || step < 1e-4;
        let decimals = if scientific {
            // Enough mantissa digits to tell neighbouring ticks apart.
            ((largest / step).log10().ceil() as usize).clamp(1, 6)
        } else {
            ((-step.log10() - 1e-9).ceil().max(0.0) as usize).min(12)
        };
        Self {
            decimals,
            scientific,
            step,
        }
    }

    pub(super) fn format(&self, v: f64) -> String {
        if v.abs() < self.step * 1e-6 {
            return "0".to_string();
        }
        let d = self.decimals;
        if self.scientific {
            format!("{v:.d$e}")
        } else {
            format!("{v:.d$}")
        }
    }
}

/// Formats `v` with `digits` significant digits.
pub(super) fn format_sig(v: f64, digits: i32) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let sci = (digits - 1).max(0) as usize;
    let magnitude = v.abs().log10().floor() as i32;
    let factor = 10f64.powi(digits - 1 - magnitude);
    let rounded = (v * factor).round() / factor;
    if rounded == 0.0 || !rounded.is_finite() {
        return format!("{v:.sci$e}");
    }
    let magnitude = rounded.abs().log10().floor() as i32;
    if !(-3..5).contains(&magnitude) {
        return format!("{rounded:.sci$e}");
    }
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    format!("{rounded:.decimals$}")
}

/// Width of the y label area: tick labels, tick marks and the axis label.
pub(super) fn y_area_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    has_desc: bool,
) -> u32 {
    let ticks = key_points(lo, hi, Y_TICKS);
    let fmt = TickFormat::for_ticks(&ticks);
    let widest = ticks
        .iter()
        .map(|&v| text_width(area, &fmt.format(v), TICK_PX))
        .max()
        .unwrap_or(0);
    let desc = if has_desc { AXIS_DESC_PX + 16 } else { 0 };
    widest + 22 + desc
}
