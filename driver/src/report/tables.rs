//! Tables (text, Markdown), JSON and CSV of fits, evaluations and robustness
//! grids. Degrees appear here only, for display; everything else is SI.

use std::fmt::Write as _;

use serde_json::{json, Value};
use swingknee_model::{NormalMetrics, SwingMetrics};

use crate::evidence::robustness::Grid;
use crate::fitting::fit::Fit;
use crate::fitting::record::{BoundsSet, FitRecord, MetricsRecord, Role};
use crate::simulation::case::{DamperKind, DamperParams};
use crate::simulation::sample::SwingTrajectory;

/// The paper's Table 3 (max flexion deg, duration s, shank velocity at 0.3 s
/// rad/s, "mean square error" deg) per damper.
pub fn paper_table_3(kind: DamperKind) -> (f64, f64, f64, f64) {
    match kind {
        DamperKind::Mr => (50.631, 0.368, 3.766, 3.790),
        DamperKind::Hydraulic => (49.587, 0.394, 3.233, 3.941),
    }
}

/// The metrics as JSON, with the names of the driver's documented schema
/// ([`MetricsRecord`]).
pub fn metrics_json(m: &SwingMetrics) -> Value {
    serde_json::to_value(MetricsRecord::from(m)).unwrap_or(Value::Null)
}

/// Parameters by the FMU's variable names.
pub fn parameters_json(d: &DamperParams) -> Value {
    let names = d.kind().parameter_names();
    let values = d.values();
    Value::Object(
        names
            .iter()
            .zip(values)
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect(),
    )
}

/// One fit as JSON: its [`FitRecord`] (a fit of `swingknee fit`, so Table 1
/// or --bounds, and the optimum it stands for).
pub fn fit_json(fit: &Fit) -> Value {
    serde_json::to_value(FitRecord::of(fit, BoundsSet::Table1, Role::Optimum, 0))
        .unwrap_or(Value::Null)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// Table 2 style: fitted parameters beside the paper's.
pub fn table_2(fits: &[Fit]) -> String {
    let mut s = String::from(
        "| Damper | Parameter | This fit | Paper (Table 2) | Bounds |\n|---|---|---|---|---|\n",
    );
    for fit in fits {
        let kind = fit.options.kind;
        let values = fit.best.case.damper.values();
        let rows = kind
            .parameter_names()
            .into_iter()
            .zip(kind.parameter_units())
            .zip(values.iter().zip(kind.table_2()))
            .zip(fit.options.bounds);
        for (((name, unit), (value, paper)), (lo, hi)) in rows {
            let flag = if fit.on_bounds.contains(&name) {
                " (on a bound)"
            } else {
                ""
            };
            let _ = writeln!(
                s,
                "| {} | {name} ({unit}) | {value:.6}{flag} | {paper} | {lo} to {hi} |",
                kind.label()
            );
        }
    }
    s
}

/// A row of a Table 3 style table.
pub struct Row<'a> {
    /// Label.
    pub label: String,
    /// Metrics.
    pub metrics: &'a SwingMetrics,
    /// The paper's row to print beside it, if any: its name and figures.
    pub paper: Option<(String, (f64, f64, f64, f64))>,
}

/// Table 3 style: max flexion, swing duration, shank velocity at 0.3 s, the
/// two error readings, the objective, and the impact.
pub fn table_3(normal: &NormalMetrics, rows: &[Row]) -> String {
    let mut s = String::from("| Swing | Max flexion (deg) | Swing duration (s) | Shank velocity at 0.3 s (rad/s) | RMS error (deg) | Mean abs error (deg) | R (rad^2 s) | Impact (rad/s) |\n|---|---|---|---|---|---|---|---|\n");
    let _ = writeln!(
        s,
        "| Normal (data) | {:.2} | {} | {:.3} | - | - | - | - |",
        normal.max_flexion.to_degrees(),
        opt(normal.swing_duration, 3),
        normal.shank_velocity_at_0_3_s
    );
    let _ = writeln!(
        s,
        "| Normal (paper) | 60.56 | 0.344 | 3.887 | - | - | - | - |"
    );
    for r in rows {
        let m = r.metrics;
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {} | {:.3} | {:.3} | {:.3e} | {} |",
            r.label,
            m.max_flexion.to_degrees(),
            opt(m.swing_duration, 3),
            opt(m.shank_velocity_at_0_3_s, 3),
            m.rms_error.to_degrees(),
            m.mean_abs_error.to_degrees(),
            m.objective,
            opt(m.shank_velocity_at_extension, 2)
        );
        if let Some((name, (f, d, v, e))) = &r.paper {
            let _ = writeln!(
                s,
                "| {name} (paper) | {f} | {d} | {v} | {e} (\"mean square error\") | - | - | - |"
            );
        }
    }
    s
}

/// The (amplitude, frequency) scalings of the paper's Table 4: unscaled,
/// amplitude 70 % and 80 %, frequency 85 %, and both reduced.
pub const TABLE_4_SCALINGS: [(f64, f64); 5] =
    [(1.0, 1.0), (0.7, 1.0), (0.8, 1.0), (1.0, 0.85), (0.8, 0.85)];

/// Table 4 style: the scalings of [`TABLE_4_SCALINGS`] in a grid, with the
/// verdict (scalings the grid does not hold are left out).
pub fn table_4(grid: &Grid) -> String {
    let mut s = String::from("| Scaling (amplitude, frequency) | Max flexion (deg) | Swing duration (s) | Shank velocity at 0.3 s (rad/s) | RMS error (deg) | Acceptable |\n|---|---|---|---|---|---|\n");
    for &(a, f) in &TABLE_4_SCALINGS {
        let Some(cell) = grid.at(a, f) else { continue };
        let verdict = match &cell.verdict {
            Ok(()) => "yes".to_string(),
            Err(why) => format!("no: {why}"),
        };
        match &cell.scored {
            Some(sc) => {
                let m = &sc.metrics;
                let _ = writeln!(
                    s,
                    "| {:.0} %, {:.0} % | {:.2} | {} | {} | {:.3} | {verdict} |",
                    a * 100.0,
                    f * 100.0,
                    m.max_flexion.to_degrees(),
                    opt(m.swing_duration, 3),
                    opt(m.shank_velocity_at_0_3_s, 3),
                    m.rms_error.to_degrees()
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "| {:.0} %, {:.0} % | - | - | - | - | {verdict} |",
                    a * 100.0,
                    f * 100.0
                );
            }
        }
    }
    s
}

/// A grid as JSON: scales, per-cell metrics and verdicts, acceptable ranges.
pub fn grid_json(grid: &Grid) -> Value {
    let (amp, freq) = grid.acceptable_from();
    let cells: Vec<Value> = grid
        .cells
        .iter()
        .flatten()
        .map(|c| {
            json!({
                "amplitude_scale": c.amplitude,
                "frequency_scale": c.frequency,
                "heel_contact_s": c.heel_contact,
                "metrics": c.scored.as_ref().map(|s| metrics_json(&s.metrics)),
                "acceptable": c.verdict.is_ok(),
                "reason": c.verdict.as_ref().err(),
            })
        })
        .collect();
    json!({
        "damper": grid.damper.kind(),
        "parameters": parameters_json(&grid.damper),
        "acceptable_from_amplitude_scale": amp,
        "acceptable_from_frequency_scale": freq,
        "cells": cells,
    })
}

/// The samples as CSV (SI units).
pub fn trajectory_csv(t: &SwingTrajectory) -> String {
    let mut s = String::from("time_s,knee_angle_rad,shank_angle_rad,shank_angular_velocity_rad_s,thigh_angle_rad,damper_length_m,damper_velocity_m_s,damper_force_n,stop_force_n\n");
    for x in &t.samples {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            x.t,
            x.knee_angle,
            x.shank_angle,
            x.shank_angular_velocity,
            x.thigh_angle(),
            x.damper_length,
            x.damper_velocity,
            x.damper_force,
            x.stop_force
        );
    }
    s
}
