//! The subcommands: load, run, write, print.

use std::path::PathBuf;

use serde_json::json;
use swingknee_model::ForceConvention;

use crate::case::DamperKind;
use crate::cli::{self, Cli, Command, FitArgs, SwingChoice};
pub use crate::context::{previous_fits, Context};
use crate::evaluator::Evaluator;
use crate::fmu::FmuFile;
use crate::output::Output;
use crate::report;
use crate::robustness::Grid;
use crate::study::Study;
use crate::{figures, DriverError};

/// The paper's window of Eq. (6), s.
pub const PAPER_WINDOW_END: f64 = 0.344;

/// Runs the command line; the error is the one line to print.
pub fn run(cli: Cli) -> Result<(), DriverError> {
    if let Command::Gait(args) = &cli.command {
        return crate::gait::command(&args.file, &cli.gait, &cli.out, cli.json);
    }
    let mut selected = crate::gait::select(cli.data.as_deref(), &cli.gait)?;
    let all = cli.gait.swing.is_some() && cli.gait.swing()? == SwingChoice::All;
    if all && !matches!(cli.command, Command::Fit(_)) {
        return Err(DriverError::Usage(
            "--swing all works with fit (one fit per swing); for the other commands pick one swing with --swing N".into(),
        ));
    }
    let fmu = FmuFile::open(&cli.fmu)?;
    let evaluator = Evaluator::new(&fmu, cli.threads)?;
    let convention: ForceConvention = cli.convention.into();
    if all {
        let Command::Fit(args) = &cli.command else {
            unreachable!("checked above")
        };
        return fit_swings(&cli, selected, &evaluator, args);
    }
    let chosen = selected.remove(0);
    let window = window(cli.window.as_deref(), chosen.table.end_time())?;
    let study = Study::from_table(chosen.table, chosen.embedded, window)?;
    let context = Context {
        study: &study,
        evaluator: &evaluator,
        convention,
        json: cli.json,
    };
    match &cli.command {
        Command::Fit(args) => {
            let mut out = Output::create(&cli.out)?;
            let fits = context.fit_all(args)?;
            context.write_fits(&mut out, &fits)?;
            let written = out.commit()?;
            if cli.json {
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
        Command::Evaluate(args) => {
            let mut out = Output::create(&cli.out)?;
            let dampers = args.dampers.params(DamperKind::table_2)?;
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
            if cli.json {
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
        Command::Robustness(args) => {
            let mut out = Output::create(&cli.out)?;
            let previous = previous_fits(&cli.out.join("fit.json"));
            let dampers = args.dampers.params(|k| {
                previous
                    .iter()
                    .find(|(kind, _)| *kind == k)
                    .map_or(k.table_2(), |(_, p)| *p)
            })?;
            let grids =
                context.robustness(&dampers, &args.grid.amplitudes, &args.grid.frequencies)?;
            context.write_grids(&mut out, &grids)?;
            let written = out.commit()?;
            if cli.json {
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
        Command::Study(args) => {
            crate::markdown::report_path(args)?;
            let mut out = Output::create(&cli.out)?;
            let study = crate::markdown::study(&context, &mut out, args)?;
            let written = out.commit()?;
            let figures = study.figures.commit()?;
            study.report.commit()?;
            if cli.json {
                println!("{}", study.summary);
            } else {
                print_written(&written);
                print_written(&figures);
                println!("report: {}", args.report.display());
            }
        }
        Command::Gait(_) => unreachable!("handled before the FMU is loaded"),
        Command::Explore(args) => {
            let explorer = crate::explore::Explorer::new(&context, &cli.out);
            crate::explore::serve(&explorer, args.port, |url| {
                println!("swingknee explore: serving {url} (Ctrl-C to stop)");
                let _ = std::io::Write::flush(&mut std::io::stdout());
            })?;
        }
    }
    Ok(())
}

/// `--window`, or the paper's 0 to 0.344 s cut at heel contact.
fn window(text: Option<&str>, heel_contact: f64) -> Result<swingknee_model::Window, DriverError> {
    match text {
        Some(t) => cli::parse_window(t),
        None => Ok(swingknee_model::Window {
            start: 0.0,
            end: PAPER_WINDOW_END.min(heel_contact),
        }),
    }
}

/// One fit per swing, the spread of the parameters (`fit_swings.json`).
fn fit_swings(
    cli: &Cli,
    selected: Vec<crate::gait::Selected>,
    evaluator: &Evaluator,
    args: &FitArgs,
) -> Result<(), DriverError> {
    let mut out = Output::create(&cli.out)?;
    let mut all = Vec::new();
    for s in selected {
        let window = window(cli.window.as_deref(), s.table.end_time())?;
        let study = Study::from_table(s.table, s.embedded, window)?;
        let context = Context {
            study: &study,
            evaluator,
            convention: cli.convention.into(),
            json: cli.json,
        };
        all.push((s.label, context.fit_all(args)?));
    }
    let (table, json) = crate::strides::table(&all);
    out.write("fit_swings.json", format!("{json:#}\n").as_bytes())?;
    let written = out.commit()?;
    if cli.json {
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
