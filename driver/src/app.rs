//! The subcommands: load, run, write, print.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use swingknee_model::ForceConvention;

use crate::case::{DamperKind, DamperParams};
use crate::cli::{self, Cli, Command, FitArgs, SwingChoice};
use crate::de::DeConfig;
use crate::evaluator::Evaluator;
use crate::fit::{fit, Fit, FitOptions};
use crate::fmu::FmuFile;
use crate::output::Output;
use crate::report::{self, Row};
use crate::robustness::{self, Acceptance, Grid};
use crate::study::{Scored, Study};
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

/// What the subcommands share.
pub struct Context<'a> {
    /// Data, reference, scoring.
    pub study: &'a Study,
    /// The FMU instances.
    pub evaluator: &'a Evaluator,
    /// The force convention.
    pub convention: ForceConvention,
    /// Whether stdout is JSON (then no progress bars).
    pub json: bool,
}

impl Context<'_> {
    /// Fits the dampers of `args`.
    pub fn fit_all(&self, args: &FitArgs) -> Result<Vec<Fit>, DriverError> {
        args.damper
            .kinds()
            .into_iter()
            .map(|kind| {
                let bounds = cli::parse_bounds(kind, args.bounds.as_deref())?;
                self.fit_one(kind, bounds, args)
            })
            .collect()
    }

    /// Fits one damper within `bounds`.
    pub fn fit_one(
        &self,
        kind: DamperKind,
        bounds: [(f64, f64); 3],
        args: &FitArgs,
    ) -> Result<Fit, DriverError> {
        let mut de = DeConfig::for_dim(3);
        de.seed = args.seed;
        de.tolerance = None;
        if let Some(p) = args.population {
            de.population = p;
        }
        de.generations = args.generations;
        if let Some(budget) = args.budget {
            if budget < 2 * de.population {
                return Err(DriverError::Usage(format!(
                    "--budget {budget} is too small: at least two generations of {} swings are needed",
                    de.population
                )));
            }
            de.generations = de.generations.min(budget / de.population - 1);
        }
        let options = FitOptions {
            kind,
            bounds,
            convention: self.convention,
            de,
            polish: args.polish,
        };
        let total = (options.de.population * (options.de.generations + 1)) as u64;
        let bar = self.progress(total, &format!("fit {}", kind.label()));
        let result = fit(self.study, self.evaluator, &options, |evaluations, best| {
            bar.set_position(evaluations as u64);
            bar.set_message(format!("best R = {best:.4e} rad^2 s"));
        });
        bar.finish_and_clear();
        result
    }

    /// A progress bar on stderr (hidden with --json or when not a terminal).
    pub fn progress(&self, total: u64, what: &str) -> ProgressBar {
        if self.json {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(total);
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} swings {elapsed} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_prefix(what.to_string());
        bar
    }

    /// Simulates and scores given parameters over the measured thigh motion.
    pub fn evaluate(&self, dampers: &[DamperParams]) -> Result<Vec<Scored>, DriverError> {
        self.evaluate_with(dampers, self.convention)
    }

    /// The same with an explicit convention.
    pub fn evaluate_with(
        &self,
        dampers: &[DamperParams],
        convention: ForceConvention,
    ) -> Result<Vec<Scored>, DriverError> {
        let cases = dampers
            .iter()
            .map(|d| self.study.case(*d, convention))
            .collect();
        self.study
            .score(self.evaluator, cases)
            .into_iter()
            .collect()
    }

    /// Robustness grids of the given dampers.
    pub fn robustness(
        &self,
        dampers: &[DamperParams],
        amplitudes: &str,
        frequencies: &str,
    ) -> Result<Vec<Grid>, DriverError> {
        let (lo, hi, step) = cli::parse_range("--amplitudes", amplitudes)?;
        let amplitudes = robustness::scales(lo, hi, step)?;
        let (lo, hi, step) = cli::parse_range("--frequencies", frequencies)?;
        let frequencies = robustness::scales(lo, hi, step)?;
        let bar = self.progress(
            (dampers.len() * amplitudes.len() * frequencies.len()) as u64,
            "robustness",
        );
        let grids = dampers
            .iter()
            .map(|d| {
                let g = robustness::grid(
                    self.study,
                    self.evaluator,
                    *d,
                    self.convention,
                    &amplitudes,
                    &frequencies,
                    &Acceptance::default(),
                );
                bar.inc((amplitudes.len() * frequencies.len()) as u64);
                g
            })
            .collect();
        bar.finish_and_clear();
        Ok(grids)
    }

    /// Table 3 rows for scored swings, with the paper's rows beside.
    pub fn table_3(&self, rows: &[(String, &Scored)]) -> String {
        let rows: Vec<Row> = rows
            .iter()
            .map(|(label, s)| Row {
                label: label.clone(),
                metrics: &s.metrics,
                paper: Some((
                    format!("{} damper", s.case.damper.kind().label()),
                    report::paper_table_3(s.case.damper.kind()),
                )),
            })
            .collect();
        report::table_3(&self.study.normal_metrics, &rows)
    }

    /// CSVs, JSON and plots of fits.
    pub fn write_fits(&self, out: &mut Output, fits: &[Fit]) -> Result<(), DriverError> {
        for f in fits {
            out.write(
                &format!("fit_{}.csv", f.options.kind.label().to_lowercase()),
                report::trajectory_csv(&f.best.trajectory).as_bytes(),
            )?;
        }
        let json = json!({ "fits": fits.iter().map(report::fit_json).collect::<Vec<_>>() });
        out.write("fit.json", format!("{json:#}\n").as_bytes())?;
        let scored: Vec<Scored> = fits.iter().map(|f| f.best.clone()).collect();
        figures::knee_and_force(out, "fit", "Fitted dampers (Fig. 6)", self.study, &scored)
    }

    /// CSVs, JSON and plots of robustness grids.
    pub fn write_grids(&self, out: &mut Output, grids: &[Grid]) -> Result<(), DriverError> {
        for g in grids {
            let name = g.damper.kind().label().to_lowercase();
            out.write(
                &format!("robustness_{name}.json"),
                format!("{:#}\n", report::grid_json(g)).as_bytes(),
            )?;
            figures::robustness(out, &name, self.study, g)?;
        }
        Ok(())
    }
}

/// Fitted parameters from an earlier `fit` (missing or unreadable: none).
pub fn previous_fits(path: &Path) -> Vec<(DamperKind, [f64; 3])> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    let mut found = Vec::new();
    for f in value["fits"].as_array().into_iter().flatten() {
        for kind in [DamperKind::Mr, DamperKind::Hydraulic] {
            if f["damper"] == json!(kind) {
                let p: Option<Vec<f64>> = kind
                    .parameter_names()
                    .iter()
                    .map(|n| f["parameters"][n].as_f64())
                    .collect();
                if let Some(p) = p {
                    found.push((kind, [p[0], p[1], p[2]]));
                }
            }
        }
    }
    found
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
