//! The Spencer comparison rendered: the report's section 9 and its JSON.

use std::fmt::Write as _;

use serde_json::{json, Value};

use crate::evidence::spencer::SpencerStudy;
use crate::report::control::grid_summary;

/// Each model's line: normal gait and the grid.
fn rows(s: &SpencerStudy) -> String {
    let mut md = String::from("| Damper | Model | RMS error, normal gait (deg) | Peak flexion (deg) | Impact (rad/s) | Acceptable of the grid | Mean RMS error over the grid (deg) | Largest impact on the grid (rad/s) | Integrator: steps (rejected), evaluations |\n|---|---|---|---|---|---|---|---|---|\n");
    for p in &s.pairs {
        for (i, model) in ["Bingham", "Spencer"].iter().enumerate() {
            let m = &p.normal[i].metrics;
            let (ok, total, rms, _, impact) = grid_summary(&p.grids[i]);
            let w = p.work[i];
            let normal_impact = m
                .shank_velocity_at_extension
                .map_or("none".into(), |v| format!("{:.2}", v.abs()));
            let _ = writeln!(
                md,
                "| {} | {model} | {:.3} | {:.2} | {normal_impact} | {ok} of {total} | {rms:.3} | {impact:.2} | {} ({}), {} |",
                p.label,
                m.rms_error.to_degrees(),
                m.max_flexion.to_degrees(),
                w.steps,
                w.rejected,
                w.evaluations
            );
        }
    }
    md
}

/// Section 9 of the report.
pub fn section(s: &SpencerStudy) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "## 9. A more faithful MR damper: Spencer et al.'s model\n\nThe Bingham law (Eq. 4) is the crudest MR damper model. Spencer, Dyke, Sain and Carlson (1997)'s modified Bouc-Wen model (`damper = 3`; docs/model.md, \"The Spencer damper\") adds what MR dampers measurably do at low stroke rates: the force rolls off near zero velocity (the series dashpot c1) and lags the motion in a hysteresis loop (the variable z). Each Bingham damper below is given that behaviour with Spencer's identified shape (gamma = beta = 3.63e6 m^-2, A = 301, n = 2; c1 / c0, k0 / c0 and k1 / c0 as Spencer's) and its own forces at speed: the Spencer damper whose large-rate asymptote is the Bingham damper at full extension (x = {:.4} m). Same swings, grids and rules of acceptance as sections 7 and 8; the integrator's work is the model's adaptive Dormand-Prince at its default tolerance on normal gait.\n", s.length);
    md.push_str(&rows(s));
    for p in &s.pairs {
        let d = &p.spencer;
        let rms = |i: usize| p.normal[i].metrics.rms_error.to_degrees();
        let (b, sp) = (grid_summary(&p.grids[0]).0, grid_summary(&p.grids[1]).0);
        let _ = writeln!(
            md,
            "\n- **{}**: Spencer damper c0 = {:.1} N s/m, k0 = {:.1} N/m, c1 = {:.0} N s/m, k1 = {:.2} N/m, x0 = {:.3} m, alpha = {:.1} N/m. On normal gait its RMS error is {:.3} deg against the Bingham damper's {:.3} deg ({:+.3} deg); over the grid {sp} cells are acceptable against {b}. The hysteresis costs the integrator {:.1}x the Bingham damper's evaluations.",
            p.label,
            d.c0,
            d.k0,
            d.c1,
            d.k1,
            d.x0,
            d.alpha,
            rms(1),
            rms(0),
            rms(1) - rms(0),
            p.work[1].evaluations as f64 / p.work[0].evaluations.max(1) as f64
        );
    }
    md.push_str("\nWhat differs is what the Bingham law leaves out at low stroke rates, where the swing reverses (peak flexion) and ends (full extension); the conclusions of sections 1 to 8 stand or fall with the figures above. The parameters' dependence on the coil current (Spencer's alpha, c0 and c1 linear in the voltage) is not modelled: the Spencer damper is passive here.\n");
    md
}

/// The comparison as JSON.
pub fn json(s: &SpencerStudy) -> Value {
    json!({
        "length": s.length,
        "pairs": s.pairs.iter().map(|p| json!({
            "label": p.label,
            "bingham": p.bingham.values(),
            "spencer": {
                "c0": p.spencer.c0, "k0": p.spencer.k0, "c1": p.spencer.c1, "k1": p.spencer.k1,
                "x0": p.spencer.x0, "alpha": p.spencer.alpha, "gamma": p.spencer.gamma,
                "beta": p.spencer.beta, "A": p.spencer.a, "n": p.spencer.n,
            },
            "normal_rms_deg": p.normal.iter().map(|s| s.metrics.rms_error.to_degrees()).collect::<Vec<_>>(),
            "acceptable": p.grids.iter().map(|g| g.acceptable()).collect::<Vec<_>>(),
            "evaluations": p.work.iter().map(|w| w.evaluations).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}
