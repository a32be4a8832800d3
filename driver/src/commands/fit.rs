//! `swingknee fit`: the dampers fitted to normal gait; with `--swing all`,
//! one fit per swing of a trial and the spread of the parameters.

use serde_json::json;

use crate::context::Context;
use crate::output::Output;
use crate::report::files::{table_3_beside_paper, write_fits};
use crate::report::tables;
use crate::request::{FitRequest, Setting};
use crate::simulation::evaluator::Evaluator;
use crate::simulation::gait::Selected;
use crate::DriverError;

use super::{context, print_written, study_of};

/// Fits, writes the CSVs, `fit.json` and the plots, prints Tables 2 and 3.
pub fn run(context: &Context, setting: &Setting, args: &FitRequest) -> Result<(), DriverError> {
    let mut out = Output::create(&setting.out)?;
    let fits = context.fit_all(args)?;
    write_fits(&mut out, context.study, &fits)?;
    let written = out.commit()?;
    if setting.json {
        println!(
            "{}",
            json!({ "fits": fits.iter().map(tables::fit_json).collect::<Vec<_>>() })
        );
    } else {
        println!("{}", tables::table_2(&fits));
        println!(
            "{}",
            table_3_beside_paper(
                context.study,
                &fits
                    .iter()
                    .map(|f| (format!("{} (fit)", f.options.kind.label()), &f.best))
                    .collect::<Vec<_>>()
            )
        );
        print_written(&written);
    }
    Ok(())
}

/// One fit per swing, the spread of the parameters (`fit_swings.json`).
pub fn run_swings(
    setting: &Setting,
    selected: Vec<Selected>,
    evaluator: &Evaluator,
    args: &FitRequest,
) -> Result<(), DriverError> {
    let mut out = Output::create(&setting.out)?;
    let mut all = Vec::new();
    for s in selected {
        let label = s.label.clone();
        let study = study_of(s, setting)?;
        all.push((label, context(&study, evaluator, setting).fit_all(args)?));
    }
    let (table, json) = crate::report::strides::table(&all);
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
