//! The commands, one module each: each takes its request and the shared
//! [`Context`] (or, for `gait`, no FMU at all), runs, writes its files and
//! prints. This module only dispatches: it picks the swing, loads the FMU
//! and builds the context the commands share.
//!
//! The top layer: it may import every layer below (simulation, fitting,
//! analysis, report, explore) and is imported by nothing but `main`.

mod control;
mod evaluate;
mod explore;
mod fit;
mod gait;
mod robustness;
mod study;

use std::path::PathBuf;

use crate::context::Context;
use crate::request::{CommandRequest, Request, Setting, SwingChoice};
use crate::simulation::evaluator::Evaluator;
use crate::simulation::fmu::controller::ControllerFile;
use crate::simulation::fmu::FmuFile;
use crate::simulation::gait::Selected;
use crate::simulation::study::Study;
use crate::DriverError;

/// The paper's window of Eq. (6), s.
pub const PAPER_WINDOW_END: f64 = 0.344;

/// Runs a request; the error is the one line to print.
pub fn run(request: Request) -> Result<(), DriverError> {
    let Request { setting, command } = request;
    if let CommandRequest::Gait(args) = &command {
        return gait::run(&setting, args);
    }
    let trial = &setting.trial;
    let mut selected =
        crate::simulation::gait::select(setting.data.as_deref(), &trial.options, trial.swing)?;
    let all = setting.trial.swing == Some(SwingChoice::All);
    if all && !matches!(command, CommandRequest::Fit(_)) {
        return Err(DriverError::Usage(
            "--swing all works with fit (one fit per swing); for the other commands pick one swing with --swing N".into(),
        ));
    }
    let fmu = FmuFile::open(&setting.fmu)?;
    let evaluator = if matches!(
        command,
        CommandRequest::Control(_) | CommandRequest::Study(_) | CommandRequest::Explore(_)
    ) {
        let controller = ControllerFile::open(&setting.controller_fmu)?;
        Evaluator::with_controller(&fmu, &controller, setting.threads)?
    } else {
        Evaluator::new(&fmu, setting.threads)?
    };
    if all {
        let CommandRequest::Fit(args) = &command else {
            unreachable!("checked above")
        };
        return fit::run_swings(&setting, selected, &evaluator, args);
    }
    let study = study_of(selected.remove(0), &setting)?;
    let context = context(&study, &evaluator, &setting);
    match &command {
        CommandRequest::Fit(args) => fit::run(&context, &setting, args),
        CommandRequest::Evaluate(args) => evaluate::run(&context, &setting, args),
        CommandRequest::Robustness(args) => robustness::run(&context, &setting, args),
        CommandRequest::Study(args) => study::run(&context, &setting, args),
        CommandRequest::Control(args) => control::run(&context, &setting, args),
        CommandRequest::Explore(args) => explore::run(&context, &setting, args),
        CommandRequest::Gait(_) => unreachable!("handled before the FMU is loaded"),
    }
}

/// The study setting of a selected swing, within `--window`, or the
/// paper's 0 to 0.344 s cut at heel contact.
fn study_of(selected: Selected, setting: &Setting) -> Result<Study, DriverError> {
    let window = setting.window.unwrap_or(swingknee_model::Window {
        start: 0.0,
        end: PAPER_WINDOW_END.min(selected.table.end_time()),
    });
    Study::from_table(selected.table, selected.embedded, window)
}

/// What the commands share, for one study.
fn context<'a>(study: &'a Study, evaluator: &'a Evaluator, setting: &Setting) -> Context<'a> {
    Context {
        study,
        evaluator,
        convention: setting.convention,
        json: setting.json,
    }
}

/// "wrote N files in DIR".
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
