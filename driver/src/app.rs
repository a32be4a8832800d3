//! The subcommands: load, run, write, print.

use std::path::PathBuf;

pub use crate::context::{previous_fits, Context};
use crate::evaluator::Evaluator;
use crate::fmu::FmuFile;
use crate::output::Output;
use crate::report;
use crate::request::{CommandRequest, FitRequest, Request, Setting, SwingChoice};
use crate::robustness::Grid;
use crate::study::Study;
use crate::{figures, DriverError};
use serde_json::json;

/// The paper's window of Eq. (6), s.
pub const PAPER_WINDOW_END: f64 = 0.344;

/// Runs a request; the error is the one line to print.
pub fn run(request: Request) -> Result<(), DriverError> {
    let Request { setting, command } = request;
    if let CommandRequest::Gait(args) = &command {
        return crate::gait::command(
            &args.file,
            &setting.trial.options,
            &setting.out,
            setting.json,
        );
    }
    let mut selected = crate::gait::select(setting.data.as_deref(), &setting.trial)?;
    let all = setting.trial.swing == Some(SwingChoice::All);
    if all && !matches!(command, CommandRequest::Fit(_)) {
        return Err(DriverError::Usage(
            "--swing all works with fit (one fit per swing); for the other commands pick one swing with --swing N".into(),
        ));
    }
    let fmu = FmuFile::open(&setting.fmu)?;
    let evaluator = Evaluator::new(&fmu, setting.threads)?;
    let convention = setting.convention;
    if all {
        let CommandRequest::Fit(args) = &command else {
            unreachable!("checked above")
        };
        return fit_swings(&setting, selected, &evaluator, args);
    }
    let chosen = selected.remove(0);
    let window = window(setting.window, chosen.table.end_time());
    let study = Study::from_table(chosen.table, chosen.embedded, window)?;
    let context = Context {
        study: &study,
        evaluator: &evaluator,
        convention,
        json: setting.json,
    };
    match &command {
        CommandRequest::Fit(args) => {
            let mut out = Output::create(&setting.out)?;
            let fits = context.fit_all(args)?;
            context.write_fits(&mut out, &fits)?;
            let written = out.commit()?;
            if setting.json {
                println!(
                    "{}",
                    json!({ "fits": fits.iter().map(report::fit_json).collect::<Vec<_>>() })
                );
            } else {
                println!("{}", report::table_2(&fits));
                println!(
                    "{}",
                    context.table_3(
                        &fits
                            .iter()
                            .map(|f| (format!("{} (fit)", f.options.kind.label()), &f.best))
                            .collect::<Vec<_>>()
                    )
                );
                print_written(&written);
            }
        }
        CommandRequest::Evaluate(args) => {
            let mut out = Output::create(&setting.out)?;
            let dampers: Vec<_> = args
                .dampers
                .iter()
                .map(|d| d.over(d.kind.table_2()))
                .collect();
            let scored = context.evaluate(&dampers)?;
            for s in &scored {
                out.write(
                    &format!(
                        "evaluate_{}.csv",
                        s.case.damper.kind().label().to_lowercase()
                    ),
                    report::trajectory_csv(&s.trajectory).as_bytes(),
                )?;
            }
            figures::knee_and_force(
                &mut out,
                "evaluate",
                "Knee angle and damper force",
                &study,
                &scored,
            )?;
            let written = out.commit()?;
            if setting.json {
                let items: Vec<_> = scored
                    .iter()
                    .map(|s| json!({"damper": s.case.damper.kind(), "parameters": report::parameters_json(&s.case.damper), "metrics": report::metrics_json(&s.metrics)}))
                    .collect();
                println!("{}", json!({ "evaluations": items }));
            } else {
                println!(
                    "{}",
                    context.table_3(
                        &scored
                            .iter()
                            .map(|s| (s.case.damper.kind().label().to_string(), s))
                            .collect::<Vec<_>>()
                    )
                );
                print_written(&written);
            }
        }
        CommandRequest::Robustness(args) => {
            let mut out = Output::create(&setting.out)?;
            let previous = previous_fits(&setting.out.join("fit.json"));
            let dampers: Vec<_> = args
                .dampers
                .iter()
                .map(|d| {
                    d.over(
                        previous
                            .iter()
                            .find(|(kind, _)| *kind == d.kind)
                            .map_or(d.kind.table_2(), |(_, p)| *p),
                    )
                })
                .collect();
            let grids = context.robustness(&dampers, &args.grid)?;
            context.write_grids(&mut out, &grids)?;
            let written = out.commit()?;
            if setting.json {
                println!(
                    "{}",
                    json!({ "grids": grids.iter().map(report::grid_json).collect::<Vec<_>>() })
                );
            } else {
                for g in &grids {
                    print_grid(g);
                }
                print_written(&written);
            }
        }
        CommandRequest::Study(args) => {
            crate::markdown::report_path(args)?;
            let mut out = Output::create(&setting.out)?;
            let study = crate::markdown::study(&context, &mut out, args)?;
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
        }
        CommandRequest::Gait(_) => unreachable!("handled before the FMU is loaded"),
        CommandRequest::Explore(args) => {
            let explorer = crate::explore::Explorer::new(&context, &setting.out);
            crate::explore::serve(&explorer, args.port, |url| {
                println!("swingknee explore: serving {url} (Ctrl-C to stop)");
                let _ = std::io::Write::flush(&mut std::io::stdout());
            })?;
        }
    }
    Ok(())
}

/// `--window`, or the paper's 0 to 0.344 s cut at heel contact.
fn window(given: Option<swingknee_model::Window>, heel_contact: f64) -> swingknee_model::Window {
    given.unwrap_or(swingknee_model::Window {
        start: 0.0,
        end: PAPER_WINDOW_END.min(heel_contact),
    })
}

/// One fit per swing, the spread of the parameters (`fit_swings.json`).
fn fit_swings(
    setting: &Setting,
    selected: Vec<crate::gait::Selected>,
    evaluator: &Evaluator,
    args: &FitRequest,
) -> Result<(), DriverError> {
    let mut out = Output::create(&setting.out)?;
    let mut all = Vec::new();
    for s in selected {
        let window = window(setting.window, s.table.end_time());
        let study = Study::from_table(s.table, s.embedded, window)?;
        let context = Context {
            study: &study,
            evaluator,
            convention: setting.convention,
            json: setting.json,
        };
        all.push((s.label, context.fit_all(args)?));
    }
    let (table, json) = crate::strides::table(&all);
    out.write("fit_swings.json", format!("{json:#}\n").as_bytes())?;
    let written = out.commit()?;
    if setting.json {
        println!("{json}");
    } else {
        for (i, (label, _)) in all.iter().enumerate() {
            println!("swing {}: {label}", i + 1);
        }
        println!("{table}");
        print_written(&written);
    }
    Ok(())
}

fn print_grid(g: &Grid) {
    let (a, f) = g.acceptable_from();
    println!("{} damper {:?}", g.damper.kind().label(), g.damper.values());
    println!(
        "{}",
        report::table_4(
            g,
            &[(1.0, 1.0), (0.7, 1.0), (0.8, 1.0), (1.0, 0.85), (0.8, 0.85)]
        )
    );
    let pct = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{:.0} %", v * 100.0));
    println!(
        "acceptable from amplitude scale {} and from frequency scale {} (the other at 100 %)\n",
        pct(a),
        pct(f)
    );
}

fn print_written(paths: &[PathBuf]) {
    println!(
        "wrote {} files in {}",
        paths.len(),
        paths
            .first()
            .and_then(|p| p.parent())
            .map_or(".".into(), |p| p.display().to_string())
    );
}
