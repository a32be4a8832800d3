//! `swingknee robustness`: fitted (or given) parameters held fixed while
//! the thigh motion of Eq. (7) is scaled in amplitude and frequency.

use serde_json::json;

use crate::context::Context;
use crate::evidence::robustness::{grids, Grid};
use crate::fitting::record::previous_fits;
use crate::output::Output;
use crate::report::files::write_grids;
use crate::request::{RobustnessRequest, Setting};
use crate::{report::tables, DriverError};

use super::print_written;

/// Runs the grids (parameters not given: the last fit in `--out`, else
/// Table 2), writes them, prints Table 4 of each.
pub fn run(
    context: &Context,
    setting: &Setting,
    args: &RobustnessRequest,
) -> Result<(), DriverError> {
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
    let grids = grids(context, &dampers, &args.grid);
    write_grids(&mut out, context.study, &grids)?;
    let written = out.commit()?;
    if setting.json {
        println!(
            "{}",
            json!({ "grids": grids.iter().map(tables::grid_json).collect::<Vec<_>>() })
        );
    } else {
        for g in &grids {
            print_grid(g);
        }
        print_written(&written);
    }
    Ok(())
}

fn print_grid(g: &Grid) {
    let (a, f) = g.acceptable_from();
    println!("{} damper {:?}", g.damper.kind().label(), g.damper.values());
    println!("{}", tables::table_4(g));
    let pct = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{:.0} %", v * 100.0));
    println!(
        "acceptable from amplitude scale {} and from frequency scale {} (the other at 100 %)\n",
        pct(a),
        pct(f)
    );
}
