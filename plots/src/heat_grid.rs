//! Validation and geometry of a heatmap grid: cell edges, value range and
//! cell colours.

use plotters::prelude::*;

use super::axes::Bounds;
use super::{Heatmap, PlotError, MISSING_COLOUR};

/// Validated heatmap geometry.
pub(super) struct HeatGrid {
    pub(super) x_edges: Vec<f64>,
    pub(super) y_edges: Vec<f64>,
    /// Colour scale range (min, max) of the finite values, if any.
    pub(super) value_range: Option<(f64, f64)>,
    pub(super) any_missing: bool,
    pub(super) any_marked: bool,
}

impl HeatGrid {
    pub(super) fn new(map: &Heatmap) -> Result<Self, PlotError> {
        let bad = PlotError::InvalidInput;
        let x_edges = cell_edges(map.x).map_err(|m| bad(format!("x: {m}")))?;
        let y_edges = cell_edges(map.y).map_err(|m| bad(format!("y: {m}")))?;
        if map.values.len() != map.y.len() {
            return Err(bad(format!(
                "values has {} rows but y has {} centres",
                map.values.len(),
                map.y.len()
            )));
        }
        if let Some((r, row)) = map
            .values
            .iter()
            .enumerate()
            .find(|(_, row)| row.len() != map.x.len())
        {
            return Err(bad(format!(
                "values row {r} has {} columns but x has {} centres",
                row.len(),
                map.x.len()
            )));
        }
        if !map.marked.is_empty()
            && (map.marked.len() != map.y.len()
                || map.marked.iter().any(|row| row.len() != map.x.len()))
        {
            return Err(bad(format!(
                "marked must be empty or {} rows of {} columns",
                map.y.len(),
                map.x.len()
            )));
        }
        let mut b = Bounds::default();
        let mut any_missing = false;
        for v in map.values.iter().flatten() {
            match v {
                Some(v) if v.is_finite() => b.add(*v),
                _ => any_missing = true,
            }
        }
        let value_range = match b.0 {
            None => None,
            Some((lo, hi)) if hi > lo && (hi - lo).is_finite() => Some((lo, hi)),
            Some(_) => Some(b.padded(0.0).map_err(bad)?),
        };
        Ok(Self {
            x_edges,
            y_edges,
            value_range,
            any_missing,
            any_marked: map.marked.iter().flatten().any(|&m| m),
        })
    }

    pub(super) fn colour(&self, v: Option<f64>) -> RGBColor {
        match (v, self.value_range) {
            (Some(v), Some((lo, hi))) if v.is_finite() => {
                ViridisRGB::get_color_normalized(v, lo, hi)
            }
            _ => MISSING_COLOUR,
        }
    }
}

/// Cell edges around strictly monotonic centres (half-way between
/// neighbours, extrapolated by half a step at both ends).
fn cell_edges(centres: &[f64]) -> Result<Vec<f64>, String> {
    if centres.is_empty() {
        return Err("no cell centres".into());
    }
    if centres.iter().any(|c| !c.is_finite()) {
        return Err("cell centres must be finite".into());
    }
    if let [c] = centres {
        let half = if *c == 0.0 { 0.5 } else { 0.05 * c.abs() };
        return Ok(vec![c - half, c + half]);
    }
    let increasing = centres.windows(2).all(|w| w[1] > w[0]);
    let decreasing = centres.windows(2).all(|w| w[1] < w[0]);
    if !(increasing || decreasing) {
        return Err("cell centres must be strictly increasing or decreasing".into());
    }
    let n = centres.len();
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(centres[0] - (centres[1] - centres[0]) / 2.0);
    edges.extend(centres.windows(2).map(|w| w[0] + (w[1] - w[0]) / 2.0));
    edges.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
    if edges.iter().all(|e| e.is_finite()) {
        Ok(edges)
    } else {
        Err("cell centres span too large a range".into())
    }
}

pub(super) fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &e| {
            (lo.min(e), hi.max(e))
        })
}
