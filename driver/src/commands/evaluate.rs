//! `swingknee evaluate`: metrics and plots of given parameters (the rest
//! from the paper's Table 2).

use serde_json::json;

use crate::context::Context;
use crate::output::Output;
use crate::report::files::table_3_beside_paper;
use crate::request::{EvaluateRequest, Setting};
use crate::{report::figures, report::tables, DriverError};

use super::print_written;

/// Simulates and scores the dampers, writes their CSVs and plots, prints
/// Table 3.
pub fn run(
    context: &Context,
    setting: &Setting,
    args: &EvaluateRequest,
) -> Result<(), DriverError> {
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
            tables::trajectory_csv(&s.trajectory).as_bytes(),
        )?;
    }
    figures::knee_and_force(
        &mut out,
        "evaluate",
        "Knee angle and damper force",
        context.study,
        &scored,
    )?;
    let written = out.commit()?;
    if setting.json {
        let items: Vec<_> = scored
            .iter()
            .map(|s| json!({"damper": s.case.damper.kind(), "parameters": tables::parameters_json(&s.case.damper), "metrics": tables::metrics_json(&s.metrics)}))
            .collect();
        println!("{}", json!({ "evaluations": items }));
    } else {
        println!(
            "{}",
            table_3_beside_paper(
                context.study,
                &scored
                    .iter()
                    .map(|s| (s.case.damper.kind().label().to_string(), s))
                    .collect::<Vec<_>>()
            )
        );
        print_written(&written);
    }
    Ok(())
}
