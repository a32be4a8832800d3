//! `swingknee control`: the passive MR fit's damper commanded by
//! SwingController.fmu, each law fitted over the robustness grid
//! (`evidence::control`) and judged on it beside the passive fit.

use crate::context::Context;
use crate::evidence::control::{self, ControlStudy};
use crate::evidence::robustness::{grids, Grid};
use crate::fitting::record::previous_fits;
use crate::output::Output;
use crate::report::{control as render, figures};
use crate::request::{ControlRequest, FitRequest, Setting};
use crate::simulation::case::{DamperKind, DamperParams};
use crate::DriverError;

use super::print_written;

/// Runs the control study and writes `control.json` (with the passive fit's
/// grid as `passive_fit`) and the grids' figures.
pub fn run(context: &Context, setting: &Setting, args: &ControlRequest) -> Result<(), DriverError> {
    let mut out = Output::create(&setting.out)?;
    let fit = passive_fit(context, setting, args)?;
    let (study, passive) = evaluate(context, fit, args)?;
    let mut summary = render::json(&study);
    summary["passive_fit"] = render::summary_json(&passive);
    summary["passive_fit"]["parameters"] = crate::report::tables::parameters_json(&fit);
    out.write("control.json", format!("{summary:#}\n").as_bytes())?;
    write(&mut out, context, &study, &passive)?;
    let written = out.commit()?;
    if setting.json {
        println!("{summary:#}");
        return Ok(());
    }
    let rows = rows(&study, &passive);
    println!("{}", render::summary_table(&rows));
    let cells = passive.cells.iter().flatten().count();
    println!(
        "phase law fits (best first):\n{}",
        render::phase_runs(&study.phase, &study.phase_acceptable, cells)
    );
    println!("schedule:\n{}", render::schedule(&study));
    print_written(&written);
    Ok(())
}

/// The control study on `fit`, and the passive fit's own grid.
fn evaluate(
    context: &Context,
    fit: DamperParams,
    args: &ControlRequest,
) -> Result<(ControlStudy, Grid), DriverError> {
    let study = control::run(context, fit, &args.grid, &args.budget)?;
    let passive = grids(context, &[fit], &args.grid).remove(0);
    Ok((study, passive))
}

/// The summary's rows: the passive fit, then each law.
fn rows<'a>(study: &'a ControlStudy, passive: &'a Grid) -> Vec<(String, &'a Grid)> {
    let mut rows = vec![("MR, passive fit (Table 1 bounds)".to_string(), passive)];
    rows.extend(study.grids.iter().map(|g| (g.label().to_string(), g)));
    rows
}

/// Each law's grid figures, and the passive fit's.
fn write(
    out: &mut Output,
    context: &Context,
    study: &ControlStudy,
    passive: &Grid,
) -> Result<(), DriverError> {
    for (key, g) in ["passive", "scheduled", "phase"].iter().zip(&study.grids) {
        figures::robustness(out, &format!("control_{key}"), context.study, g)?;
    }
    figures::robustness(out, "control_fit", context.study, passive)
}

/// The MR fit the damper is built on: the given values over the last MR
/// fit in --out/fit.json, else over a fit under Table 1's bounds, made now.
fn passive_fit(
    context: &Context,
    setting: &Setting,
    args: &ControlRequest,
) -> Result<DamperParams, DriverError> {
    if args.mr.values.iter().all(Option::is_some) {
        return Ok(args.mr.over([0.0; 3]));
    }
    let previous = previous_fits(&setting.out.join("fit.json"));
    if let Some((_, p)) = previous.iter().find(|(k, _)| *k == DamperKind::Mr) {
        return Ok(args.mr.over(*p));
    }
    let request = FitRequest {
        dampers: vec![(DamperKind::Mr, DamperKind::Mr.table_1_bounds())],
        seed: 1,
        population: None,
        generations: 200,
        tolerance: crate::request::DEFAULT_FIT_TOLERANCE,
        budget: None,
        polish: true,
    };
    let fit = context.fit_one(DamperKind::Mr, DamperKind::Mr.table_1_bounds(), &request)?;
    Ok(args.mr.over(fit.best.case.damper.values()))
}
