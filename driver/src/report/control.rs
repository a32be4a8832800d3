//! The control study rendered: its summary table (each damper and law over
//! the grid), the fitted laws, JSON, and the report's section.

use std::fmt::Write as _;

use serde_json::{json, Value};

use crate::evidence::control::fit::{PhaseRun, PHASE_BOUNDS};
use crate::evidence::control::{ControlStudy, FIELD_C_O};
use crate::evidence::robustness::Grid;
use crate::report::sections::sig;

/// Over a grid: acceptable cells, the mean RMS error (deg), the peak
/// flexion's range (deg), the largest impact speed (rad/s), over the cells
/// that ran and extended.
pub fn grid_summary(g: &Grid) -> (usize, usize, f64, (f64, f64), f64) {
    let scored: Vec<_> = g
        .cells
        .iter()
        .flatten()
        .filter_map(|c| c.scored.as_ref())
        .collect();
    let total = g.cells.iter().flatten().count();
    let rms = scored
        .iter()
        .map(|s| s.metrics.rms_error.to_degrees())
        .sum::<f64>()
        / scored.len().max(1) as f64;
    let flexion = scored.iter().map(|s| s.metrics.max_flexion.to_degrees());
    let low = flexion.clone().fold(f64::INFINITY, f64::min);
    let high = flexion.fold(f64::NEG_INFINITY, f64::max);
    let impact = scored
        .iter()
        .filter_map(|s| s.metrics.shank_velocity_at_extension)
        .map(f64::abs)
        .fold(0.0, f64::max);
    (g.acceptable(), total, rms, (low, high), impact)
}

/// The table of `rows` (label, grid): one line each.
pub fn summary_table(rows: &[(String, &Grid)]) -> String {
    let mut s = String::from("| Damper or law | Acceptable | Mean RMS error (deg) | Peak flexion (deg) | Largest impact (rad/s) |\n|---|---|---|---|---|\n");
    for (label, g) in rows {
        let (ok, total, rms, (low, high), impact) = grid_summary(g);
        let _ = writeln!(
            s,
            "| {label} | {ok} of {total} | {rms:.3} | {low:.1} to {high:.1} | {impact:.2} |"
        );
    }
    s
}

/// The phase law's runs: seed, shortfall (DE's, then polished), gains,
/// acceptable cells on the grid, cost.
pub fn phase_runs(runs: &[PhaseRun], acceptable: &[usize], cells: usize) -> String {
    let mut s = String::from("| Seed | Mean shortfall: DE, polished | Base | Flexion onset (deg) | Flexion gain (1/rad) | Extension onset (deg) | Extension gain (1/rad) | On a bound | Acceptable on the grid | Generations | Swings |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    const NAMES: [&str; 5] = [
        "base",
        "flexion onset",
        "flexion gain",
        "extension onset",
        "extension gain",
    ];
    for (r, ok) in runs.iter().zip(acceptable) {
        let g = r.gains;
        let bound = if r.on_bounds.is_empty() {
            "none".to_string()
        } else {
            r.on_bounds
                .iter()
                .map(|&i| NAMES[i])
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(
            s,
            "| {} | {}, {} | {:.3} | {:.1} | {:.2} | {:.1} | {:.2} | {bound} | {ok} of {cells} | {} | {} |",
            r.seed,
            sig(r.de_shortfall),
            sig(r.shortfall),
            g.base,
            g.flexion_onset.to_degrees(),
            g.flexion_gain,
            g.extension_onset.to_degrees(),
            g.extension_gain,
            r.generations,
            r.swings
        );
    }
    s
}

/// The schedule's knots.
pub fn schedule(c: &ControlStudy) -> String {
    let mut s = String::from("| Cadence (frequency scale) | Command | c_o (N s/m) | Mean shortfall | at command 0 | at command 1 |\n|---|---|---|---|---|---|\n");
    for k in &c.schedule.1 {
        let c_o = c
            .commanded
            .field
            .damper(
                swingknee_model::MrDamper {
                    c_o: 0.0,
                    f_c: 0.0,
                    f_o: 0.0,
                },
                k.command,
            )
            .c_o;
        let _ = writeln!(
            s,
            "| {:.2} | {:.3} | {:.1} | {} | {} | {} |",
            k.cadence,
            k.command,
            c_o,
            sig(k.shortfall),
            sig(k.at_ends.0),
            sig(k.at_ends.1)
        );
    }
    s
}

/// A grid's [`grid_summary`] as JSON, with its label.
pub fn summary_json(g: &Grid) -> Value {
    let (ok, total, rms, (low, high), impact) = grid_summary(g);
    json!({
        "law": g.label(),
        "acceptable": ok,
        "cells": total,
        "mean_rms_error_deg": rms,
        "peak_flexion_deg": [low, high],
        "largest_impact_rad_s": impact,
    })
}

/// The control study as JSON.
pub fn json(c: &ControlStudy) -> Value {
    let runs: Vec<Value> = c
        .phase
        .iter()
        .zip(&c.phase_acceptable)
        .map(|(r, ok)| {
            json!({
                "seed": r.seed,
                "mean_shortfall": r.shortfall,
                "mean_shortfall_before_polish": r.de_shortfall,
                "on_bounds": r.on_bounds,
                "acceptable_on_grid": ok,
                "base_command": r.gains.base,
                "flexion_onset_rad": r.gains.flexion_onset,
                "flexion_gain_per_rad": r.gains.flexion_gain,
                "extension_onset_rad": r.gains.extension_onset,
                "extension_gain_per_rad": r.gains.extension_gain,
                "generations": r.generations,
                "swings": r.swings,
            })
        })
        .collect();
    let grids: Vec<Value> = c.grids.iter().map(summary_json).collect();
    json!({
        "field_off": crate::report::tables::parameters_json(&c.commanded.off),
        "field_c_o_n_s_per_m": FIELD_C_O,
        "passive": { "c_o": c.passive.0, "command": c.passive.1 },
        "schedule": c.schedule.1.iter().map(|k| json!({
            "cadence": k.cadence, "command": k.command, "mean_shortfall": k.shortfall,
        })).collect::<Vec<_>>(),
        "phase_runs": runs,
        "training_points": c.training.len(),
        "grids": grids,
    })
}

/// The report's section on control: `passive` the study's passive grids
/// (label, grid), then the commanded damper's laws.
pub fn section(c: &ControlStudy, passive: &[(String, &Grid)], figure_dir: &str) -> String {
    let mut rows: Vec<(String, &Grid)> = passive.to_vec();
    rows.extend(
        c.grids
            .iter()
            .map(|g| (format!("{} (commanded)", g.label()), g)),
    );
    let cells = c.grids[0].cells.iter().flatten().count();
    let best_passive = passive
        .iter()
        .map(|(_, g)| g.acceptable())
        .max()
        .unwrap_or(0);
    let phase = c.grids[2].acceptable();
    let (low, high) = (
        c.phase_acceptable.iter().min().copied().unwrap_or(0),
        c.phase_acceptable.iter().max().copied().unwrap_or(0),
    );
    let mut s = String::new();
    let _ = writeln!(s, "## 8. Swing-phase control\n\nThe MR damper's case is that its damping can change while the person walks. Here the Table 1 MR fit's damper is commanded by `SwingController.fmu`, coupled with `SwingKnee.fmu` by the driver as a fixed-step co-simulation master couples them (the command computed from the knee angle at one step acts over the next; docs/model.md, \"Swing-phase controllers\"). Field off, the damper has no viscous damping (c_o = 0) and keeps the fit's yield force and offset; full field adds {FIELD_C_O:.0} N s/m, Table 1's whole c_o range, through a 10 ms lag. The passive fit is then one constant command ({:.4}, c_o = {:.1} N s/m), and its grid below is the passive fit's. Each law is fitted against many gaits at once, never against normal gait alone: the objective is the mean shortfall from acceptable (10 ms late, 5 deg of flexion outside the band, 0.5 rad/s too fast each cost 1, inside margins of 5 ms, 1 deg and 0.2 rad/s; `driver/src/evidence/control/objective.rs`) plus 1e-3 per degree of RMS error. Same grid, same definition of acceptable as section 7.\n", c.passive.1, c.passive.0);
    let _ = writeln!(s, "{}", summary_table(&rows));
    let verdict = if phase >= best_passive {
        format!("The fitted phase law is acceptable on {phase} of {cells} grid points, the best passive damper on {best_passive}.")
    } else {
        format!("The fitted phase law is acceptable on {phase} of {cells} grid points, fewer than the best passive damper's {best_passive}: a negative result.")
    };
    let _ = writeln!(
        s,
        "{verdict} Its fits from {} seeds give {low} to {high} acceptable points (below).\n",
        c.phase.len()
    );
    let _ = writeln!(s, "### The phase law\n\nWhile the knee flexes: base + flexion gain x (angle - flexion onset), once past the onset; once it extends (the first sample lower than the one before): base + extension gain x (extension onset - angle), once below the onset; clamped to [0, 1]. Fitted by differential evolution over {} training points (every other amplitude and frequency scale of the grid; the other points of the grid are held out) from each seed, then polished by a compass search; the table gives each run's shortfall before and after the polish, its gains, and its acceptable count on the whole grid. The spread between seeds is the fit's uncertainty.\n\n{}", c.training.len(), phase_runs(&c.phase, &c.phase_acceptable, cells));
    let ceiling: Vec<String> = c
        .phase
        .iter()
        .filter(|r| r.on_bounds.iter().any(|&i| i == 2 || i == 4))
        .map(|r| r.seed.to_string())
        .collect();
    if !ceiling.is_empty() {
        let same = c.phase_acceptable.windows(2).all(|w| w[0] == w[1]);
        let counts = if same {
            "the runs whose gains stay below it reach the same acceptable count, so the ceiling does not decide the result".to_string()
        } else {
            format!(
                "the runs' acceptable counts differ ({:?}), so the ceiling may bind",
                c.phase_acceptable
            )
        };
        let _ = writeln!(s, "A gain at the search box's ceiling (seed {}: {:.0} per rad, which takes the command from 0 to 1 within {:.1} deg) is a law that wants a switch at its onset; {counts}.\n", ceiling.join(", "), PHASE_BOUNDS[2].1, (1.0 / PHASE_BOUNDS[2].1).to_degrees());
    }
    let _ = writeln!(s, "### The cadence schedule\n\nAt each knot's cadence, the constant command that serves every amplitude at that frequency scale best (a scan of the command by 0.01, then by 0.001 around the best: the minimum is global on that grid); between knots the command is interpolated, beyond them held. The last columns are the shortfall at the scan's ends.\n\n{}", schedule(c));
    for (key, g) in ["passive", "scheduled", "phase"].iter().zip(&c.grids) {
        let name = g.label();
        let _ = writeln!(s, "![{name} flexion]({figure_dir}/robustness_control_{key}_flexion.png)\n![{name} impact]({figure_dir}/robustness_control_{key}_impact.png)\n");
    }
    s
}
