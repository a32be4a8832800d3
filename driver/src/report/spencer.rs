//! The Spencer comparison rendered: the report's section 9 and its JSON.

use std::fmt::Write as _;

use serde_json::{json, Value};

use crate::evidence::spencer::{Row, SpencerStudy, FIT_BOUNDS};
use crate::report::control::grid_summary;

/// The row's normal-gait RMS error, deg.
fn rms(r: &Row) -> f64 {
    r.normal.metrics.rms_error.to_degrees()
}

/// Each row: normal gait, the grid, the integrator's work.
fn table(s: &SpencerStudy) -> String {
    let mut md = String::from("| Damper | Model | RMS error, normal gait (deg) | Peak flexion (deg) | Impact (rad/s) | Acceptable of the grid | Mean RMS error over the grid (deg) | Largest impact on the grid (rad/s) | Integrator: steps (rejected), evaluations |\n|---|---|---|---|---|---|---|---|---|\n");
    for r in &s.rows {
        let m = &r.normal.metrics;
        let (ok, total, grid_rms, _, impact) = grid_summary(&r.grid);
        let normal_impact = m
            .shank_velocity_at_extension
            .map_or("none".into(), |v| format!("{:.2}", v.abs()));
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} | {:.2} | {normal_impact} | {ok} of {total} | {grid_rms:.3} | {impact:.2} | {} ({}), {} |",
            r.label,
            r.model,
            rms(r),
            m.max_flexion.to_degrees(),
            r.work.steps,
            r.work.rejected,
            r.work.evaluations
        );
    }
    md
}

/// The Spencer fit's runs.
fn fit_table(s: &SpencerStudy) -> String {
    let mut md = String::from("| Seed | R: DE, polished (rad^2 s) | c_o (N s/m) | f_c (N) | f_o (N) | Swings |\n|---|---|---|---|---|---|\n");
    for f in &s.fit {
        let [c, y, o] = f.asymptote;
        let _ = writeln!(
            md,
            "| {} | {:.6e}, {:.6e} | {c:.2} | {y:.3} | {o:.2} | {} |",
            f.seed, f.objective.0, f.objective.1, f.swings
        );
    }
    md
}

/// The row of `label` and `model`.
fn find<'a>(s: &'a SpencerStudy, label: &str, model: &str) -> Option<&'a Row> {
    s.rows
        .iter()
        .find(|r| r.label.starts_with(label) && r.model == model)
}

/// What the rows say of the study's conclusions: how far the Spencer
/// model moves the grid's count and the tracking of normal gait.
fn verdict(s: &SpencerStudy) -> String {
    // The Bingham damper and its Spencer reading, by label.
    let pairs: Vec<(&Row, &Row)> = s
        .rows
        .iter()
        .filter(|r| r.model == "Bingham")
        .filter_map(|b| find(s, &b.label, "Spencer").map(|sp| (b, sp)))
        .collect();
    let shift = pairs
        .iter()
        .map(|(b, sp)| sp.grid.acceptable().abs_diff(b.grid.acceptable()))
        .max()
        .unwrap_or(0);
    let tracking = pairs
        .iter()
        .map(|(b, sp)| rms(sp) - rms(b))
        .fold(f64::NEG_INFINITY, f64::max);
    let fitted = find(s, "the Spencer damper fitted", "Spencer");
    let bingham_fit = find(s, "the Table 1", "Bingham");
    let mut md = format!(
        "\nBetween the two readings of each damper the grid's count moves by at most {shift} of {} cells, and the RMS error on normal gait by up to {tracking:+.3} deg.",
        s.rows.first().map_or(0, |r| r.grid.cells.iter().flatten().count()),
    );
    if let (Some(own), Some(b), Some(best)) = (fitted, bingham_fit, s.fit.first()) {
        let worst = s
            .fit
            .iter()
            .map(|f| f.objective.1)
            .fold(f64::NEG_INFINITY, f64::max);
        let names = ["c_o", "f_c", "f_o"];
        let on_bound: Vec<&str> = best
            .asymptote
            .iter()
            .zip(FIT_BOUNDS)
            .zip(names)
            .filter(|((&v, (lo, hi)), _)| v - lo <= 1e-3 * (hi - lo) || hi - v <= 1e-3 * (hi - lo))
            .map(|(_, n)| n)
            .collect();
        let bound_words = if on_bound.is_empty() {
            String::new()
        } else {
            format!("; {} on a bound", on_bound.join(", "))
        };
        let _ = write!(
            md,
            " The Spencer damper fitted to normal gait ({} seeds within {:.3} % of R{bound_words}) tracks it at {:.3} deg against the Bingham fit's {:.3} deg, and is acceptable on {} cells against the Bingham fit's {}.",
            s.fit.len(),
            100.0 * (worst - best.objective.1) / best.objective.1,
            rms(own),
            rms(b),
            own.grid.acceptable(),
            b.grid.acceptable()
        );
    }
    let moved = match (fitted, bingham_fit) {
        (Some(own), Some(b)) => shift.max(own.grid.acceptable().abs_diff(b.grid.acceptable())),
        _ => shift,
    };
    let _ = write!(md, " So the MR damper's count of acceptable gaits changes with the damper law by at most {moved} cells, and its tracking of normal gait by the differences above.");
    md.push_str(" Which law a real knee damper follows is a matter of measurement (a force-velocity loop of the damper, as Spencer et al. made), not of this study. The coil current's effect on the parameters (Spencer's alpha, c0 and c1 linear in the voltage) is not modelled: the Spencer damper is passive here.\n\n");
    md
}

/// Section 9 of the report, its figures in `figure_dir`.
pub fn section(s: &SpencerStudy, figure_dir: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "## 9. A more faithful MR damper: Spencer et al.'s model\n\nThe Bingham law (Eq. 4) is the crudest MR damper model. Spencer, Dyke, Sain and Carlson (1997)'s modified Bouc-Wen model (`damper = 3`; docs/model.md, \"The Spencer damper\") adds what MR dampers measurably do at low stroke rates: the force rolls off near zero velocity (the series dashpot c1), a spring k0 acts in the Bouc-Wen branch, and the force lags the motion in a hysteresis loop (the variable z). A Spencer damper here has Spencer's identified shape (gamma = beta = 3.63e6 m^-2, A = 301, n = 2; c1 / c0, k0 / c0 and k1 / c0 as his) and is named by its Bingham asymptote: the (c_o, f_c, f_o) it tends to at large stroke rates, at full extension (x = {:.4} m). Same swings, grids and rules of acceptance as sections 7 and 8; the integrator's work is the model's adaptive Dormand-Prince at its default tolerance on normal gait.\n", s.length);
    md.push_str(&table(s));
    let _ = writeln!(md, "\nThe Spencer damper fitted to normal gait: its asymptote by DE within Table 1's bounds (c_o from {} N s/m, Spencer's dashpots must be > 0), one run per seed, each polished by compass search:\n", FIT_BOUNDS[0].0);
    md.push_str(&fit_table(s));
    md.push('\n');
    if let (Some(b), Some(sp), Some(k0), Some(own)) = (
        find(s, "the Table 1", "Bingham"),
        find(s, "the Table 1", "Spencer"),
        find(s, "the Table 1", "Spencer, k0 = 0"),
        find(s, "the Spencer damper fitted", "Spencer"),
    ) {
        let grid = |r: &Row| r.grid.acceptable();
        let _ = writeln!(
            md,
            "- **The Table 1 fit read as a Spencer damper** tracks normal gait worse ({:.3} against {:.3} deg) though it is the same damper at speed; without the branch spring k0 it tracks at {:.3} deg, so the spring makes {:.0} % of the difference and the low-velocity roll-off the rest. Over the grid it is acceptable on {} cells against the Bingham damper's {}.",
            rms(sp),
            rms(b),
            rms(k0),
            100.0 * (rms(sp) - rms(k0)) / (rms(sp) - rms(b)),
            grid(sp),
            grid(b)
        );
        let _ = writeln!(
            md,
            "- **Fitted as a Spencer damper** the MR damper tracks normal gait at {:.3} deg (the Bingham fit: {:.3} deg) and is acceptable on {} of the grid's cells (the Bingham fit: {}). The fitted asymptote differs from the Bingham fit (table above): a Bingham fit's parameters are not the parameters of the damper that would follow normal gait as well, if the damper behaves as Spencer's does.",
            rms(own),
            rms(b),
            grid(own),
            grid(b)
        );
        let _ = writeln!(
            md,
            "- **Cost**: the hysteretic variable's stiffness costs the adaptive integrator {:.0}x the Bingham damper's evaluations on the Table 1 fit's swing, even with alpha = 0, when z moves but exerts no force.",
            sp.work.evaluations as f64 / b.work.evaluations.max(1) as f64
        );
    }
    md.push_str(&verdict(s));
    let mut labels: Vec<&str> = s.rows.iter().map(|r| r.label.as_str()).collect();
    labels.dedup();
    for (i, label) in labels.iter().enumerate() {
        let _ = writeln!(
            md,
            "![{label}: knee angle]({figure_dir}/spencer_{}_knee.png)",
            i + 1
        );
    }
    md
}

/// The comparison as JSON.
pub fn json(s: &SpencerStudy) -> Value {
    json!({
        "length": s.length,
        "rows": s.rows.iter().map(|r| {
            let d = r.knee.spencer;
            json!({
                "label": r.label,
                "model": r.model,
                "bingham": r.knee.damper.values(),
                "spencer": d.map(|d| json!({
                    "c0": d.c0, "k0": d.k0, "c1": d.c1, "k1": d.k1, "x0": d.x0,
                    "alpha": d.alpha, "gamma": d.gamma, "beta": d.beta, "A": d.a, "n": d.n,
                })),
                "normal_rms_deg": rms(r),
                "acceptable": r.grid.acceptable(),
                "cells": r.grid.cells.iter().flatten().count(),
                "evaluations": r.work.evaluations,
            })
        }).collect::<Vec<_>>(),
        "fit": s.fit.iter().map(|f| json!({
            "seed": f.seed,
            "asymptote": f.asymptote,
            "objective_de": f.objective.0,
            "objective": f.objective.1,
            "swings": f.swings,
        })).collect::<Vec<_>>(),
    })
}
