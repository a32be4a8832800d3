//! The whole study (`swingknee study`): fit both dampers, refit where an
//! optimum sits on a bound, evaluate Table 2 under both conventions, test
//! robustness, and write docs/study.md with its tables, figures and one
//! paragraph of interpretation each, every number taken from this run.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use serde_json::json;
use swingknee_model::ForceConvention;

use crate::app::Context;
use crate::case::{DamperKind, DamperParams};
use crate::cli::StudyArgs;
use crate::fit::Fit;
use crate::output::Output;
use crate::report;
use crate::robustness::{Acceptance, Grid};
use crate::{figures, DriverError};

/// Lower bounds that are physical limits (a negative damping, stiffness,
/// length or yield force has no meaning), so are never widened.
fn physical_floor(kind: DamperKind, i: usize) -> Option<f64> {
    match (kind, i) {
        (DamperKind::Mr, 2) => None,
        _ => Some(0.0),
    }
}

/// Bounds widened outward by their width at every parameter of `fit` that
/// sits on one, except where the bound is a physical limit.
fn widened(fit: &Fit) -> Option<[(f64, f64); 3]> {
    let kind = fit.options.kind;
    let mut bounds = fit.options.bounds;
    let values = fit.best.case.damper.values();
    let mut changed = false;
    for i in 0..3 {
        let (lo, hi) = bounds[i];
        let margin = 1e-3 * (hi - lo);
        if values[i] - lo < margin && physical_floor(kind, i).is_none_or(|f| lo > f) {
            bounds[i].0 = physical_floor(kind, i).map_or(lo - (hi - lo), |f| f.max(lo - (hi - lo)));
            changed = true;
        }
        if hi - values[i] < margin {
            bounds[i].1 = hi + (hi - lo);
            changed = true;
        }
    }
    changed.then_some(bounds)
}

/// What the study wrote, nothing of it in place yet: the caller commits
/// `figures` and `report` after the results folder, so a failure anywhere
/// leaves no part of the study behind.
pub struct StudyOutputs {
    /// The JSON summary.
    pub summary: serde_json::Value,
    /// The report's figures (`study/` beside the report).
    pub figures: Output,
    /// The report itself.
    pub report: Output,
}

/// Where the report of `args` goes: its folder and its file name. Refused
/// (one line, before anything is written) unless it names a Markdown file,
/// since the results folder holds CSV, JSON, PNG and SVG files only, a `.md`
/// report can share that folder with them and never overwrite one.
pub fn report_path(args: &StudyArgs) -> Result<(PathBuf, String), DriverError> {
    let bad = |why: &str| {
        DriverError::Usage(format!(
            "--report {}: {why}; give a Markdown file such as docs/study.md",
            args.report.display()
        ))
    };
    let name = args
        .report
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| bad("names no file"))?;
    if args.report.extension().is_none_or(|e| e != "md") {
        return Err(bad("is not a .md file"));
    }
    if args.report.is_dir() {
        return Err(bad("is a folder"));
    }
    let dir = match args.report.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((dir, name))
}

/// Runs the study; writes results to `out`, and the report and its figures
/// to the outputs it returns (uncommitted).
pub fn study(
    context: &Context,
    out: &mut Output,
    args: &StudyArgs,
) -> Result<StudyOutputs, DriverError> {
    let (report_dir, report_file) = report_path(args)?;
    let started = Instant::now();
    let study = context.study;
    let mut fit_args = args.fit.clone();
    fit_args.damper = crate::cli::DamperChoice::Both;
    let fits = context.fit_all(&fit_args)?;
    let mut wide = Vec::new();
    for f in &fits {
        // Widen and refit while the optimum sits on a widenable bound, at
        // most three times (each round doubles the range).
        let mut last = f.clone();
        for _ in 0..3 {
            let Some(bounds) = widened(&last) else { break };
            last = context.fit_one(f.options.kind, bounds, &fit_args)?;
        }
        if last.options.bounds != f.options.bounds {
            wide.push(last);
        }
    }
    context.write_fits(out, &fits)?;
    let table2: Vec<DamperParams> = [DamperKind::Mr, DamperKind::Hydraulic]
        .iter()
        .map(|k| DamperParams::new(*k, k.table_2()))
        .collect();
    let physical = context.evaluate_with(&table2, ForceConvention::Physical)?;
    let literal = context.evaluate_with(&table2, ForceConvention::PaperLiteral)?;
    figures::knee_and_force(
        out,
        "table2_physical",
        "Table 2 parameters, physical convention",
        study,
        &physical,
    )?;
    figures::knee_and_force(
        out,
        "table2_literal",
        "Table 2 parameters, paper-literal convention",
        study,
        &literal,
    )?;
    let fitted: Vec<DamperParams> = fits.iter().map(|f| f.best.case.damper).collect();
    let grids = context.robustness(&fitted, &args.grid.amplitudes, &args.grid.frequencies)?;
    context.write_grids(out, &grids)?;
    let seconds = started.elapsed().as_secs_f64();

    let mut docs = Output::create(&report_dir.join("study"))?;
    let md = markdown(context, &fits, &wide, &physical, &literal, &grids, seconds);
    for name in figure_names(&grids) {
        let from = out.staged(&name);
        let bytes = std::fs::read(&from).map_err(|e| DriverError::Output {
            path: out.dir().into(),
            reason: format!("{}: {e}", from.display()),
        })?;
        docs.write(&name, &bytes)?;
    }
    let mut report = Output::create(&report_dir)?;
    report.write(&report_file, md.as_bytes())?;
    Ok(StudyOutputs {
        summary: json!({
            "fits": fits.iter().map(report::fit_json).collect::<Vec<_>>(),
            "wide_bounds_fits": wide.iter().map(report::fit_json).collect::<Vec<_>>(),
            "grids": grids.iter().map(report::grid_json).collect::<Vec<_>>(),
            "seconds": seconds,
        }),
        figures: docs,
        report,
    })
}

fn figure_names(grids: &[Grid]) -> Vec<String> {
    let mut names: Vec<String> = ["fit_knee", "table2_physical_knee", "table2_literal_knee"]
        .iter()
        .map(|n| format!("{n}.png"))
        .collect();
    for g in grids {
        let name = g.damper.kind().label().to_lowercase();
        for key in ["rms", "flexion", "duration", "knee"] {
            names.push(format!("robustness_{name}_{key}.png"));
        }
    }
    names
}

fn pct(v: Option<f64>) -> String {
    v.map_or("none (not acceptable even unscaled)".into(), |v| {
        format!("{:.0} %", v * 100.0)
    })
}

#[allow(clippy::too_many_arguments)]
fn markdown(
    context: &Context,
    fits: &[Fit],
    wide: &[Fit],
    physical: &[crate::study::Scored],
    literal: &[crate::study::Scored],
    grids: &[Grid],
    seconds: f64,
) -> String {
    let study = context.study;
    let mut md = String::new();
    let _ = writeln!(md, "# SwingKnee study\n\nGenerated by `swingknee study` (the README's main command) in {seconds:.1} s; do not edit by hand. Every swing was simulated by stepping `SwingKnee.fmu` at 1 ms from Winter's toe-off to heel contact ({:.4} s); errors are over {}-{} s against Winter's knee angle. Convention: physical unless stated (damping dissipates; `docs/model.md`).\n", study.heel_contact(), study.window.start, study.window.end);

    let _ = writeln!(
        md,
        "## 1. Fitted parameters (Table 2)\n\n{}",
        report::table_2(fits)
    );
    let mut para = String::new();
    for f in fits {
        let names = f.options.kind.parameter_names();
        let _ = write!(
            para,
            "The {} fit took {} swings in {:.1} s (seed {}). ",
            f.options.kind.label(),
            f.evaluations,
            f.seconds,
            f.options.de.seed
        );
        if f.on_bounds.is_empty() {
            let _ = write!(para, "No parameter sits on a bound of Table 1. ");
        } else {
            let _ = write!(para, "On a bound of Table 1: {}. ", f.on_bounds.join(", "));
        }
        let _ = write!(
            para,
            "Against the paper's Table 2 ({}): ours {}. ",
            names
                .iter()
                .zip(f.options.kind.table_2())
                .map(|(n, v)| format!("{n} = {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            names
                .iter()
                .zip(f.best.case.damper.values())
                .map(|(n, v)| format!("{n} = {v:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(md, "{para}\n");
    if !wide.is_empty() {
        let _ = writeln!(md, "### With wider bounds\n\nWhere an optimum sat on a bound that is not a physical limit, the fit was repeated with that bound moved out by the range's width, up to three times while the optimum stayed on a bound (lower bounds of damping, stiffness, lengths and yield force stay at 0).\n\n{}", report::table_2(wide));
        for w in wide {
            let base = fits.iter().find(|f| f.options.kind == w.options.kind);
            if let Some(b) = base {
                let _ = writeln!(
                    md,
                    "{}: objective R {:.4e} -> {:.4e} rad^2 s, RMS error {:.3} -> {:.3} deg.\n",
                    w.options.kind.label(),
                    b.best.metrics.objective,
                    w.best.metrics.objective,
                    b.best.metrics.rms_error.to_degrees(),
                    w.best.metrics.rms_error.to_degrees()
                );
            }
        }
    }

    let rows: Vec<(String, &crate::study::Scored)> = fits
        .iter()
        .map(|f| (format!("{} (fit)", f.options.kind.label()), &f.best))
        .collect();
    let _ = writeln!(
        md,
        "## 2. Metrics of the fits (Table 3)\n\n{}\n![Fitted dampers](study/fit_knee.png)\n",
        context.table_3(&rows)
    );
    let better = fits.iter().min_by(|a, b| {
        a.best
            .metrics
            .objective
            .total_cmp(&b.best.metrics.objective)
    });
    if let Some(b) = better {
        let others: Vec<String> = fits
            .iter()
            .filter(|f| f.options.kind != b.options.kind)
            .map(|f| {
                format!(
                    "{} {:.3} deg",
                    f.options.kind.label(),
                    f.best.metrics.rms_error.to_degrees()
                )
            })
            .collect();
        let _ = writeln!(md, "The {} damper follows normal gait more closely: RMS knee-angle error {:.3} deg against {} (the paper: MR 3.790, hydraulic 3.941 deg, its undefined \"mean square error\"). Peak flexion {:.1} deg against the normal {:.1} deg.\n", b.options.kind.label(), b.best.metrics.rms_error.to_degrees(), others.join(", "), b.best.metrics.max_flexion.to_degrees(), study.normal_metrics.max_flexion.to_degrees());
    }

    let rows_p: Vec<(String, &crate::study::Scored)> = physical
        .iter()
        .map(|s| {
            (
                format!("{} Table 2, physical", s.case.damper.kind().label()),
                s,
            )
        })
        .collect();
    let rows_l: Vec<(String, &crate::study::Scored)> = literal
        .iter()
        .map(|s| {
            (
                format!("{} Table 2, literal", s.case.damper.kind().label()),
                s,
            )
        })
        .collect();
    let mut both = rows_p;
    both.extend(rows_l);
    let _ = writeln!(md, "## 3. The paper's Table 2 in this model\n\n{}\n![Table 2, physical](study/table2_physical_knee.png)\n![Table 2, literal](study/table2_literal_knee.png)\n", context.table_3(&both));
    let _ = writeln!(md, "Neither reading of the paper's force laws makes its Table 2 reproduce its Table 3 here (docs/model.md, note 9): the published parameters give the errors above, not 3.8-3.9 deg. The hydraulic damper is the same in both conventions.\n");

    let acc = Acceptance::default();
    let _ = writeln!(md, "## 4. Robustness (Table 4)\n\nThe thigh follows Eq. (7) scaled by A_s in amplitude and F_s in frequency (hip accelerations time-scaled with it); the fitted parameters are held fixed. **Acceptable** (one definition for both dampers): the knee returns to full extension before the scaled heel contact (0.3861 s / F_s), peak flexion within {:.0}-{:.0} deg, and the shank reaches full extension at no more than {:.1} rad/s.\n", acc.flexion_band.0, acc.flexion_band.1, acc.max_impact_velocity);
    let mut ranges = Vec::new();
    for g in grids {
        let name = g.damper.kind().label();
        let key = name.to_lowercase();
        let (a, f) = g.acceptable_from();
        let count = g
            .cells
            .iter()
            .flatten()
            .filter(|c| c.verdict.is_ok())
            .count();
        let total = g.cells.iter().flatten().count();
        ranges.push((name, a, f, count));
        let _ = writeln!(md, "### {name} damper\n\n{}\nAcceptable from amplitude scale {} (frequency 100 %) and from frequency scale {} (amplitude 100 %); {count} of {total} grid points acceptable.\n\n![{name} RMS](study/robustness_{key}_rms.png)\n![{name} flexion](study/robustness_{key}_flexion.png)\n![{name} duration](study/robustness_{key}_duration.png)\n![{name} trajectories](study/robustness_{key}_knee.png)\n", report::table_4(g, &[(1.0, 1.0), (0.7, 1.0), (0.8, 1.0), (1.0, 0.85), (0.8, 0.85)]), pct(a), pct(f));
    }
    if let [(n1, a1, f1, c1), (n2, a2, f2, c2)] = ranges[..] {
        let more = if c1 >= c2 { n1 } else { n2 };
        let _ = writeln!(md, "Under this definition the {more} damper is the more robust: {c1} vs {c2} acceptable grid points ({n1}: from {} amplitude and {} frequency; {n2}: from {} and {}). The paper reports MR acceptable from 70 % amplitude and 85 % frequency, hydraulic from 80 % and 85 %; where the figures above differ, this model and definition disagree with it.\n", pct(a1), pct(f1), pct(a2), pct(f2));
    }
    md
}
