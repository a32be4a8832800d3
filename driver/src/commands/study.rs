//! `swingknee study`: the whole study. Runs `analysis` (multi-seed fits
//! under Table 1's bounds and under bounds that do not bind,
//! identifiability, error budget, robustness, threshold sensitivity),
//! evaluates Table 2 under both conventions, writes every result file, and
//! has `markdown` render the report (docs/study.md), every number taken
//! from this run. Nothing is in place until all of it has been made.

use std::path::PathBuf;
use std::time::Instant;

use serde_json::json;
use swingknee_model::ForceConvention;

use crate::context::Context;
use crate::evidence::analysis::{self, Optimum};
use crate::evidence::robustness::Acceptance;
use crate::evidence::verdict::{self, Verdict};
use crate::evidence::{control, spencer};
use crate::output::Output;
use crate::report::files::write_fit_file;
use crate::request::{Setting, StudyRequest};
use crate::simulation::case::{DamperKind, DamperParams};
use crate::simulation::study::Scored;
use crate::{report, report::figures, report::markdown, report::tables, DriverError};

use super::print_written;

/// Runs the study, then puts the results folder, the report's figures and
/// the report in place, in that order.
pub fn run(context: &Context, setting: &Setting, args: &StudyRequest) -> Result<(), DriverError> {
    report_path(args)?;
    let mut out = Output::create(&setting.out)?;
    let study = study(context, &mut out, args)?;
    let written = out.commit()?;
    let figures = study.figures.commit()?;
    study.report.commit()?;
    if setting.json {
        println!("{}", study.summary);
    } else {
        print_written(&written);
        print_written(&figures);
        println!("report: {}", args.report.display());
    }
    Ok(())
}

/// What the study wrote, nothing of it in place yet: the caller commits
/// `figures` and `report` after the results folder, so a failure anywhere
/// leaves no part of the study behind.
struct StudyOutputs {
    /// The JSON summary.
    summary: serde_json::Value,
    /// The report's figures (`study/` beside the report).
    figures: Output,
    /// The report itself.
    report: Output,
}

/// Where the report of `args` goes: its folder and its file name. Refused
/// (one line, before anything is written) unless it names a Markdown file,
/// since the results folder holds CSV, JSON, PNG and SVG files only, a `.md`
/// report can share that folder with them and never overwrite one.
fn report_path(args: &StudyRequest) -> Result<(PathBuf, String), DriverError> {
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
fn study(
    context: &Context,
    out: &mut Output,
    args: &StudyRequest,
) -> Result<StudyOutputs, DriverError> {
    let (report_dir, report_file) = report_path(args)?;
    let started = Instant::now();
    let study = context.study;
    let analysis = analysis::analyse(context, args)?;
    let records = analysis.records();
    write_fit_file(out, records.clone())?;
    let mut figures_written = Vec::new();
    for (name, set) in [("fit", &analysis.table_1), ("fit_wide", &analysis.widened)] {
        let scored: Vec<Scored> = set.iter().map(|o| o.fit().best.clone()).collect();
        for s in &scored {
            out.write(
                &format!("{name}_{}.csv", s.case.damper.kind().label().to_lowercase()),
                tables::trajectory_csv(&s.trajectory).as_bytes(),
            )?;
        }
        let title = if name == "fit" {
            "Fitted dampers, Table 1 bounds (Fig. 6)"
        } else {
            "Fitted dampers, bounds that do not bind"
        };
        figures::knee_and_force(out, name, title, study, &scored)?;
        figures_written.push(format!("{name}_knee.png"));
    }
    let table2: Vec<DamperParams> = [DamperKind::Mr, DamperKind::Hydraulic]
        .iter()
        .map(|k| DamperParams::new(*k, k.table_2()))
        .collect();
    let physical = context.evaluate_with(&table2, ForceConvention::Physical)?;
    let literal = context.evaluate_with(&table2, ForceConvention::PaperLiteral)?;
    for (name, title, scored) in [
        (
            "table2_physical",
            "Table 2 parameters, physical convention",
            &physical,
        ),
        (
            "table2_literal",
            "Table 2 parameters, paper-literal convention",
            &literal,
        ),
    ] {
        figures::knee_and_force(out, name, title, study, scored)?;
        figures_written.push(format!("{name}_knee.png"));
    }
    for o in analysis.distinct() {
        let key = o.key();
        out.write(
            &format!("robustness_{key}.json"),
            format!("{:#}\n", tables::grid_json(&o.grid)).as_bytes(),
        )?;
        figures::robustness(out, &key, study, &o.grid)?;
        figures::identifiability(out, &key, o.fit().options.kind, &o.identifiability)?;
        for k in ["rms", "flexion", "duration", "knee"] {
            figures_written.push(format!("robustness_{key}_{k}.png"));
        }
        figures_written.push(format!("profile_{key}.png"));
        figures_written.push(format!("map_{key}.png"));
    }
    let verdicts = (
        verdict::verdict(&analysis.table_1, &analysis.thresholds, (0, 1)),
        verdict::verdict(&analysis.widened, &analysis.thresholds, (2, 3)),
    );
    let mr_fit = analysis.table_1[0].fit().best.case.damper;
    let control = control::run(context, mr_fit, &args.grid, &args.control)?;
    out.write(
        "control.json",
        format!("{:#}\n", report::control::json(&control)).as_bytes(),
    )?;
    for (key, g) in ["passive", "scheduled", "phase"].iter().zip(&control.grids) {
        figures::robustness(out, &format!("control_{key}"), study, g)?;
        for k in ["flexion", "impact"] {
            figures_written.push(format!("robustness_control_{key}_{k}.png"));
        }
    }
    // The largest yield force the data allow: the top of f_c's profile.
    let yield_force = analysis.table_1[0]
        .identifiability
        .profiles
        .iter()
        .find(|p| p.index == 1)
        .map_or(0.0, |p| p.range.1);
    let spencer = spencer::run(context, mr_fit, yield_force, &args.grid, &args.control)?;
    out.write(
        "spencer.json",
        format!("{:#}\n", report::spencer::json(&spencer)).as_bytes(),
    )?;
    let mut labels: Vec<&str> = spencer.rows.iter().map(|r| r.label.as_str()).collect();
    labels.dedup();
    for (i, label) in labels.iter().enumerate() {
        let name = format!("spencer_{}", i + 1);
        let title = format!("Bingham and Spencer models: {label}");
        let scored: Vec<Scored> = spencer
            .rows
            .iter()
            .filter(|r| r.label == *label)
            .map(|r| r.normal.clone())
            .collect();
        figures::knee_and_force(out, &name, &title, study, &scored)?;
        figures_written.push(format!("{name}_knee.png"));
    }
    let seconds = started.elapsed().as_secs_f64();

    let mut docs = Output::create(&report_dir.join("study"))?;
    let mut md = markdown::markdown(
        context, &analysis, &verdicts, &records, &physical, &literal, &control, seconds,
    );
    md.push_str(&report::spencer::section(&spencer, "study"));
    for name in figures_written {
        let from = out.staged(&name);
        let bytes = std::fs::read(&from).map_err(|e| DriverError::Output {
            path: out.dir().into(),
            reason: format!("{}: {e}", from.display()),
        })?;
        docs.write(&name, &bytes)?;
    }
    let mut report = Output::create(&report_dir)?;
    report.write(&report_file, md.as_bytes())?;
    let summary_of = |o: &Optimum| {
        json!({
            "damper": o.fit().options.kind,
            "bounds_set": o.set,
            "parameters": tables::parameters_json(&o.fit().best.case.damper),
            "metrics": tables::metrics_json(&o.fit().best.metrics),
            "bounds": o.fit().options.bounds,
            "on_bounds": o.fit().on_bounds,
            "seeds_agree": o.agreement.agrees,
            "r_spread": o.agreement.spread,
            "polish_gain": o.agreement.polish_gain,
            "acceptable": crate::evidence::thresholds::count(&o.grid, &Acceptance::default()),
            "profile_ranges": o.identifiability.profiles.iter().map(|p| [p.range.0, p.range.1]).collect::<Vec<_>>(),
            "budget_max_rms_change_deg": o.budget.effects.iter().map(|e| e.rms_change_deg.abs()).fold(0.0, f64::max),
        })
    };
    Ok(StudyOutputs {
        summary: json!({
            "table_1": analysis.table_1.iter().map(summary_of).collect::<Vec<_>>(),
            "widened": analysis.widened.iter().map(summary_of).collect::<Vec<_>>(),
            "fits": records,
            "grids": analysis.distinct().iter().map(|o| tables::grid_json(&o.grid)).collect::<Vec<_>>(),
            "verdicts": [verdict_json(&verdicts.0), verdict_json(&verdicts.1)],
            "control": report::control::json(&control),
            "seconds": seconds,
        }),
        figures: docs,
        report,
    })
}

fn verdict_json(v: &Verdict) -> serde_json::Value {
    json!({
        "tracks_better": v.tracks_better,
        "rms_deg": [v.rms_deg.0, v.rms_deg.1],
        "more_robust": v.more_robust,
        "acceptable": [v.acceptable.0, v.acceptable.1],
        "threshold_settings_mr_hydraulic_ties": [v.settings.0, v.settings.1, v.settings.2],
        "budget_deg": v.budget_deg,
    })
}
