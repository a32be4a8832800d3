//! The result files of fits and grids (CSV, `fit.json`, robustness JSON,
//! plots) and Table 3 beside the paper's rows: what `fit`, `robustness`
//! and `study` write and print alike.

use crate::evidence::robustness::Grid;
use crate::fitting::fit::Fit;
use crate::fitting::record::{BoundsSet, FitFile, FitRecord, Role};
use crate::output::Output;
use crate::report::figures;
use crate::report::tables::{grid_json, paper_table_3, table_3, trajectory_csv, Row};
use crate::simulation::study::{Scored, Study};
use crate::DriverError;

/// Table 3 rows for scored swings, with the paper's rows beside.
pub fn table_3_beside_paper(study: &Study, rows: &[(String, &Scored)]) -> String {
    let rows: Vec<Row> = rows
        .iter()
        .map(|(label, s)| Row {
            label: label.clone(),
            metrics: &s.metrics,
            paper: Some((
                format!("{} damper", s.case.damper.kind().label()),
                paper_table_3(s.case.damper.kind()),
            )),
        })
        .collect();
    table_3(&study.normal_metrics, &rows)
}

/// CSVs, JSON and plots of fits.
pub fn write_fits(out: &mut Output, study: &Study, fits: &[Fit]) -> Result<(), DriverError> {
    for f in fits {
        out.write(
            &format!("fit_{}.csv", f.options.kind.label().to_lowercase()),
            trajectory_csv(&f.best.trajectory).as_bytes(),
        )?;
    }
    let records = fits
        .iter()
        .map(|f| FitRecord::of(f, BoundsSet::Table1, Role::Optimum, 0))
        .collect();
    write_fit_file(out, records)?;
    let scored: Vec<Scored> = fits.iter().map(|f| f.best.clone()).collect();
    figures::knee_and_force(out, "fit", "Fitted dampers (Fig. 6)", study, &scored)
}

/// CSVs, JSON and plots of robustness grids.
pub fn write_grids(out: &mut Output, study: &Study, grids: &[Grid]) -> Result<(), DriverError> {
    for g in grids {
        let name = g.damper.kind().label().to_lowercase();
        out.write(
            &format!("robustness_{name}.json"),
            format!("{:#}\n", grid_json(g)).as_bytes(),
        )?;
        figures::robustness(out, &name, study, g)?;
    }
    Ok(())
}

/// Writes `fit.json` with `fits`.
pub fn write_fit_file(out: &mut Output, fits: Vec<FitRecord>) -> Result<(), DriverError> {
    let text = serde_json::to_string_pretty(&FitFile { fits })
        .map_err(|e| DriverError::Usage(format!("cannot encode fit.json: {e}")))?;
    out.write("fit.json", format!("{text}\n").as_bytes())
}
