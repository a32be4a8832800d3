//! The whole study (`swingknee study`): runs `analysis` (multi-seed fits
//! under Table 1's bounds and under bounds that do not bind, identifiability,
//! error budget, robustness, threshold sensitivity), evaluates Table 2 under
//! both conventions, writes every result file, and renders docs/study.md
//! with its tables, figures and interpretation, every number taken from this
//! run (the evidence sections are rendered by `sections`).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use serde_json::json;
use swingknee_model::ForceConvention;

use crate::analysis::{self, Analysis, Optimum};
use crate::case::{DamperKind, DamperParams};
use crate::context::{write_fit_file, Context};
use crate::output::Output;
use crate::record::FitRecord;
use crate::request::StudyRequest;
use crate::robustness::Acceptance;
use crate::study::Scored;
use crate::verdict::{self, Verdict};
use crate::{figures, report, sections, DriverError};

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
pub fn report_path(args: &StudyRequest) -> Result<(PathBuf, String), DriverError> {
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
                report::trajectory_csv(&s.trajectory).as_bytes(),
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
    for o in distinct(&analysis) {
        let key = o.key();
        out.write(
            &format!("robustness_{key}.json"),
            format!("{:#}\n", report::grid_json(&o.grid)).as_bytes(),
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
    let seconds = started.elapsed().as_secs_f64();

    let mut docs = Output::create(&report_dir.join("study"))?;
    let md = markdown(
        context, &analysis, &verdicts, &records, &physical, &literal, seconds,
    );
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
            "parameters": report::parameters_json(&o.fit().best.case.damper),
            "metrics": report::metrics_json(&o.fit().best.metrics),
            "bounds": o.fit().options.bounds,
            "on_bounds": o.fit().on_bounds,
            "seeds_agree": o.agreement.agrees,
            "r_spread": o.agreement.spread,
            "polish_gain": o.agreement.polish_gain,
            "acceptable": crate::thresholds::count(&o.grid, &Acceptance::default()),
            "profile_ranges": o.identifiability.profiles.iter().map(|p| [p.range.0, p.range.1]).collect::<Vec<_>>(),
            "budget_max_rms_change_deg": o.budget.effects.iter().map(|e| e.rms_change_deg.abs()).fold(0.0, f64::max),
        })
    };
    Ok(StudyOutputs {
        summary: json!({
            "table_1": analysis.table_1.iter().map(summary_of).collect::<Vec<_>>(),
            "widened": analysis.widened.iter().map(summary_of).collect::<Vec<_>>(),
            "fits": records,
            "grids": distinct(&analysis).iter().map(|o| report::grid_json(&o.grid)).collect::<Vec<_>>(),
            "verdicts": [verdict_json(&verdicts.0), verdict_json(&verdicts.1)],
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

/// The optima with their own results (a widened optimum that is the Table 1
/// one is left out).
fn distinct(analysis: &Analysis) -> Vec<&Optimum> {
    analysis
        .table_1
        .iter()
        .chain(analysis.widened.iter().filter(|o| !o.same_as_table_1))
        .collect()
}

fn pct(v: Option<f64>) -> String {
    v.map_or("none (not acceptable even unscaled)".into(), |v| {
        format!("{:.0} %", v * 100.0)
    })
}

fn widening_words(o: &Optimum) -> String {
    if o.same_as_table_1 {
        return format!(
            "{}: no parameter sits on a bound that is not a physical limit under Table 1, so nothing was widened; this is the Table 1 optimum.",
            o.fit().options.kind.label()
        );
    }
    let mut s = format!(
        "{}: {} widening fit(s) before the final bounds: ",
        o.fit().options.kind.label(),
        o.rounds.len()
    );
    let steps: Vec<String> = o
        .rounds
        .iter()
        .map(|f| {
            format!(
                "bounds {} gave R {:.4e} with {} on a bound",
                bounds_text(f.options.kind, &f.options.bounds),
                f.best.metrics.objective,
                f.on_bounds.join(", ")
            )
        })
        .collect();
    s.push_str(&steps.join("; "));
    let _ = write!(
        s,
        ". Final bounds {}; on a bound there: {}.",
        bounds_text(o.fit().options.kind, &o.fit().options.bounds),
        if o.fit().on_bounds.is_empty() {
            "none".to_string()
        } else {
            format!("{} (a physical limit)", o.fit().on_bounds.join(", "))
        }
    );
    s
}

fn bounds_text(kind: DamperKind, bounds: &[(f64, f64); 3]) -> String {
    kind.parameter_names()
        .iter()
        .zip(bounds)
        .map(|(n, (lo, hi))| format!("{n} {}:{}", sections::sig(*lo), sections::sig(*hi)))
        .collect::<Vec<_>>()
        .join(", ")
}

#[allow(clippy::too_many_arguments)]
fn markdown(
    context: &Context,
    analysis: &Analysis,
    verdicts: &(Verdict, Verdict),
    records: &[FitRecord],
    physical: &[Scored],
    literal: &[Scored],
    seconds: f64,
) -> String {
    let study = context.study;
    let mut md = String::new();
    let _ = writeln!(md, "# SwingKnee study\n\nGenerated by `swingknee study` (the README's main command) in {seconds:.1} s; do not edit by hand. Every swing was simulated by stepping `SwingKnee.fmu` at 1 ms from Winter's toe-off to heel contact ({:.4} s); errors are over {}-{} s against Winter's knee angle. Convention: physical unless stated (damping dissipates; `docs/model.md`). The study made {} fits, all in `out/fit.json` with their bounds, seeds, populations, metrics and the parameters on a bound.\n", study.heel_contact(), study.window.start, study.window.end, records.len());
    md.push_str(&sections::conclusions(&verdicts.0, &verdicts.1));

    let fits_t1: Vec<_> = analysis.table_1.iter().map(|o| o.fit().clone()).collect();
    let fits_w: Vec<_> = analysis.widened.iter().map(|o| o.fit().clone()).collect();
    let _ = writeln!(
        md,
        "## 1. Fitted parameters (Table 2)\n\nEach optimum is the best of the multi-seed runs of section 2, polished by a bounded pattern search.\n\n### Under Table 1's bounds\n\n{}",
        report::table_2(&fits_t1)
    );
    let _ = writeln!(md, "### With bounds that do not bind\n\nA bound binds when the optimum sits within 0.1 % of the range from it. Bounds that are physical limits stay: damping, stiffness, free length and yield force are >= 0, and every parameter has a ceiling from the largest force a knee damper of this size produces (5 kN: a 20 mm bore at 16 MPa; c_o, C <= 5e5 N s/m, K <= 5e5 N/m, f_c, |f_o| <= 5 kN, l_o <= 0.5 m; `driver/src/widen.rs`). Every other bound that binds is moved out (an upper bound to three times the range, a lower bound to its physical floor), and the fit repeated, until none binds; there is no fixed number of rounds.\n\n{}", report::table_2(&fits_w));
    for o in &analysis.widened {
        let _ = writeln!(md, "{}\n", widening_words(o));
    }

    let optima: Vec<&Optimum> = analysis.table_1.iter().chain(&analysis.widened).collect();
    let distinct_optima = distinct(analysis);
    let _ = writeln!(md, "## 2. Is each optimum the global one?\n\nDifferential evolution proves no global minimum. The evidence here: every fit is repeated from {} seeds and once with a population a third larger; their R must agree within {:.0} % (else the fit is flagged below), and a pattern search from the best run must gain little.\n\n{}", analysis.table_1[0].agreement.runs.len() - 1, crate::agreement::TOLERANCE * 100.0, sections::agreement(&distinct_optima));

    let rows: Vec<(String, &Scored)> = optima
        .iter()
        .map(|o| (sections::title(o), &o.fit().best))
        .collect();
    let _ = writeln!(
        md,
        "## 3. Metrics of the fits (Table 3)\n\n{}\n![Fitted dampers, Table 1 bounds](study/fit_knee.png)\n![Fitted dampers, bounds that do not bind](study/fit_wide_knee.png)\n",
        context.table_3(&rows)
    );

    let _ = writeln!(md, "## 4. Identifiability\n\nAround each optimum, each parameter in turn is held at {} values across its bounds while the other two are re-fitted (its profile); the range where the re-fitted RMS error stays within {} deg of the optimum's is what the data allow. The map shows RMS over the two most correlated parameters (from the Hessian of R) on a {n} x {n} grid, the third at the optimum, with the contour of the optimum's RMS + {m} deg and the optimum marked; the grid spans {s} times the extent of that region predicted by the Hessian, so a contour that meets the map's edge there is cut by the window (or by a bound), not closed.\n", optima[0].identifiability.profiles[0].points.len().saturating_sub(1), crate::identifiability::RMS_MARGIN_DEG, n = crate::identifiability::MAP_POINTS, m = crate::identifiability::RMS_MARGIN_DEG, s = crate::identifiability::MAP_SPAN);
    for o in &distinct_optima {
        md.push_str(&sections::identifiability(o, "study"));
    }

    let _ = writeln!(md, "## 5. Error budget\n\nEach modelling or numerical choice swapped for an alternative, one at a time, at the fitted parameters: the change of the RMS error and the largest change of the knee angle over the swing. The integrator row compares the model's RK4 with an independent solution of the same equations (adaptive Dormand-Prince 5(4) at tolerance 1e-10, written independently of the model's RK4; `driver/src/reference.rs`).\n\n{}", sections::budget(&distinct_optima));
    for o in &distinct_optima {
        let worst = o.budget.effects.iter().max_by(|a, b| {
            a.refit_change_deg
                .abs()
                .total_cmp(&b.refit_change_deg.abs())
        });
        if let Some(w) = worst {
            let _ = writeln!(md, "- {}: the largest re-fitted RMS change is {:.3} deg ({}), against an RMS error of {:.3} deg.", sections::title(o), w.refit_change_deg.abs(), w.label, o.budget.rms_deg);
        }
    }
    let _ = writeln!(md, "\nSo the RMS errors in this report are real to about the change of their own row above (the data's rounding and the toe-off velocity dominate; the integrator, the sampling and the stop change less than 0.02 deg); the comparisons in the conclusions are judged against twice these changes.\n");

    let mut both: Vec<(String, &Scored)> = physical
        .iter()
        .map(|s| {
            (
                format!("{} Table 2, physical", s.case.damper.kind().label()),
                s,
            )
        })
        .collect();
    both.extend(literal.iter().map(|s| {
        (
            format!("{} Table 2, literal", s.case.damper.kind().label()),
            s,
        )
    }));
    let _ = writeln!(md, "## 6. The paper's Table 2 in this model\n\n{}\n![Table 2, physical](study/table2_physical_knee.png)\n![Table 2, literal](study/table2_literal_knee.png)\n", context.table_3(&both));
    let _ = writeln!(md, "Neither reading of the paper's force laws makes its Table 2 reproduce its Table 3 here (docs/model.md, note 9): the published parameters give the errors above, not 3.8-3.9 deg. The hydraulic damper is the same in both conventions.\n");

    let acc = Acceptance::default();
    let _ = writeln!(md, "## 7. Robustness (Table 4)\n\nThe thigh follows Eq. (7) scaled by A_s in amplitude and F_s in frequency (hip accelerations time-scaled with it); the fitted parameters are held fixed. **Acceptable** (one definition for both dampers): the knee returns to full extension before the scaled heel contact (0.3861 s / F_s), peak flexion within {:.0}-{:.0} deg, and the shank reaches full extension at no more than {:.1} rad/s. Every optimum the conclusions compare has its grid.\n", acc.flexion_band.0, acc.flexion_band.1, acc.max_impact_velocity);
    for o in &distinct_optima {
        let g = &o.grid;
        let key = o.key();
        let (a, f) = g.acceptable_from();
        let count = crate::thresholds::count(g, &acc);
        let total = g.cells.iter().flatten().count();
        let name = sections::title(o);
        let _ = writeln!(md, "### {name}\n\n{}\nAcceptable from amplitude scale {} (frequency 100 %) and from frequency scale {} (amplitude 100 %); {count} of {total} grid points acceptable.\n\n![{name} RMS](study/robustness_{key}_rms.png)\n![{name} flexion](study/robustness_{key}_flexion.png)\n![{name} duration](study/robustness_{key}_duration.png)\n![{name} trajectories](study/robustness_{key}_knee.png)\n", report::table_4(g, &[(1.0, 1.0), (0.7, 1.0), (0.8, 1.0), (1.0, 0.85), (0.8, 0.85)]), pct(a), pct(f));
    }
    let labels: Vec<String> = optima.iter().map(|o| sections::title(o)).collect();
    let total = optima[0].grid.cells.iter().flatten().count();
    let _ = writeln!(md, "### How the verdict depends on the thresholds\n\nEach threshold moved on its own, the others at their defaults (no new simulation: the grids above re-judged).\n\n{}", sections::thresholds(&analysis.thresholds, &labels, total));
    let _ = writeln!(md, "The paper reports MR acceptable from 70 % amplitude and 85 % frequency, hydraulic from 80 % and 85 %; where the figures above differ, this model and definition disagree with it.\n");
    md
}
