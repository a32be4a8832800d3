//! A study on a tiny budget: the report's numbers are the JSON's (the
//! `--json` summary and `fit.json`), every fit the study made is in
//! `fit.json`, and the widened fits end with no parameter on a bound that is
//! not a physical limit.

use crate::common;

use serde_json::Value;
use swingknee_driver::fitting::record::{BoundsSet, FitFile, Role};
use swingknee_driver::fitting::widen::physical_limits;
use swingknee_driver::simulation::case::DamperKind;

#[test]
fn the_report_says_what_the_json_holds() {
    let dir = common::scratch("study-report");
    let out = dir.join("out");
    let report = dir.join("study.md");
    let run = common::swingknee(
        &out,
        &[
            "--json",
            "study",
            "--report",
            report.to_str().unwrap(),
            "--population",
            "8",
            "--generations",
            "2",
            "--seeds",
            "2",
            "--profile-points",
            "5",
            "--amplitudes",
            "0.8:1.0:0.1",
            "--frequencies",
            "0.9:1.0:0.1",
            "--control-population",
            "6",
            "--control-generations",
            "2",
            "--control-seeds",
            "4,5",
        ],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: Value = serde_json::from_slice(&run.stdout).unwrap();
    let md = std::fs::read_to_string(&report).unwrap();
    let file = FitFile::read(&out.join("fit.json")).unwrap();

    // Every fit is recorded, and the report counts them.
    assert_eq!(summary["fits"].as_array().unwrap().len(), file.fits.len());
    assert!(
        md.contains(&format!("The study made {} fits", file.fits.len())),
        "fit count"
    );
    // Each optimum: two seeds, one larger population, one polished optimum.
    for kind in [DamperKind::Mr, DamperKind::Hydraulic] {
        let optima: Vec<_> = file
            .fits
            .iter()
            .filter(|f| f.damper == kind && f.role == Role::Optimum)
            .collect();
        assert!(!optima.is_empty() && optima.len() <= 2, "{kind:?}");
        assert!(optima.iter().all(|f| f.polished && f.metrics.is_some()));
        let searches = file
            .fits
            .iter()
            .filter(|f| f.damper == kind && f.role == Role::Search)
            .count();
        assert_eq!(searches, 3 * optima.len(), "{kind:?}");
    }
    // Widened optima sit on physical limits only.
    for f in file
        .fits
        .iter()
        .filter(|f| f.bounds_set == BoundsSet::Widened)
    {
        if f.role != Role::Optimum {
            continue;
        }
        let names = f.damper.parameter_names();
        let limits = physical_limits(f.damper);
        for name in &f.on_bounds {
            let i = names.iter().position(|n| n == name).unwrap();
            let value = f.parameters[name.as_str()];
            let [lo, hi] = f.bounds[i];
            let at_limit = ((value - lo).abs() < 1e-3 * (hi - lo) && lo == limits[i].0)
                || ((value - hi).abs() < 1e-3 * (hi - lo) && hi == limits[i].1);
            assert!(
                at_limit,
                "{name} = {value} on a non-physical bound {lo}:{hi}"
            );
        }
    }
    // The conclusions' figures are the summary's.
    for v in summary["verdicts"].as_array().unwrap() {
        let rms = v["rms_deg"].as_array().unwrap();
        let text = format!(
            "MR {:.3} deg, hydraulic {:.3} deg",
            rms[0].as_f64().unwrap(),
            rms[1].as_f64().unwrap()
        );
        assert!(md.contains(&text), "conclusions lack {text:?}");
        let acc = v["acceptable"].as_array().unwrap();
        let text = format!("({} vs {} of 6 grid points", acc[0], acc[1]);
        let tie = format!("have {} of 6 grid points", acc[0]);
        assert!(md.contains(&text) || md.contains(&tie), "lack {text:?}");
    }
    // Table 3 rows carry the optima's RMS from fit.json.
    for f in file.fits.iter().filter(|f| f.role == Role::Optimum) {
        let rms = f.metrics.as_ref().unwrap().rms_error_deg;
        assert!(
            md.contains(&format!("| {rms:.3} |")),
            "RMS {rms:.3} not in the report"
        );
    }
    // Section 8: each law's acceptable count is the JSON's, and so are the
    // phase law's runs (one per seed).
    let control = &summary["control"];
    assert!(md.contains("## 8. Swing-phase control"));
    for g in control["grids"].as_array().unwrap() {
        let row = format!(
            "| {} (commanded) | {} of 6 |",
            g["law"].as_str().unwrap(),
            g["acceptable"]
        );
        assert!(md.contains(&row), "lacks {row:?}");
    }
    let runs = control["phase_runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for r in runs {
        let row = format!("| {} | ", r["seed"]);
        assert!(md.contains(&row), "lacks the run of seed {}", r["seed"]);
        assert!(
            r["mean_shortfall"].as_f64().unwrap()
                <= r["mean_shortfall_before_polish"].as_f64().unwrap(),
            "the polish never worsens"
        );
    }
    // The passive command is the passive fit: the same acceptable count.
    let passive = &control["grids"][0];
    let fit_count = summary["table_1"][0]["acceptable"].as_u64().unwrap();
    assert_eq!(passive["acceptable"].as_u64().unwrap(), fit_count);
    // Each optimum's summary matches its fit.json record.
    for o in summary["table_1"].as_array().unwrap() {
        let kind = o["damper"].as_str().unwrap();
        let record = file
            .fits
            .iter()
            .find(|f| {
                f.role == Role::Optimum
                    && f.bounds_set == BoundsSet::Table1
                    && serde_json::to_value(f.damper).unwrap() == kind
            })
            .unwrap();
        assert_eq!(
            o["metrics"]["objective"].as_f64().unwrap(),
            record.metrics.as_ref().unwrap().objective
        );
    }
}
