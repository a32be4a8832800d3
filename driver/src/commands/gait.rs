//! `swingknee gait FILE`: a motion-capture trial's report on stdout (or
//! JSON), each swing as a gait file, the filtered markers and a plot in
//! `--out`. No FMU is loaded.

use crate::output::Output;
use crate::request::{GaitRequest, Setting};
use crate::simulation::gait::{figure, markers_csv, process, report, summary};
use crate::DriverError;

/// Processes the trial and writes its files.
pub fn run(setting: &Setting, args: &GaitRequest) -> Result<(), DriverError> {
    let file = &args.file;
    let p = process(file, &setting.trial.options)?;
    let mut out = Output::create(&setting.out)?;
    for s in &p.swings {
        out.write(
            &format!("gait_swing_{}.csv", s.number),
            s.to_csv(p.first_frame).as_bytes(),
        )?;
    }
    out.write("gait_markers.csv", markers_csv(&p).as_bytes())?;
    let summary = summary(file, &p);
    out.write("gait.json", format!("{summary:#}\n").as_bytes())?;
    figure(&mut out, &p)?;
    let written = out.commit()?;
    if setting.json {
        println!("{summary}");
    } else {
        print!("{}", report(file, &p));
        println!("wrote {} files in {}", written.len(), setting.out.display());
    }
    Ok(())
}
