//! Multi-seed agreement on a reduced budget (issue 13): three seeds and one
//! larger population of each damper's fit land on the same R within the
//! study's 1 % tolerance, under Table 1's bounds and under the wide bounds
//! where no hydraulic parameter binds. Swings run in-process (the FMU gives
//! the same numbers, `fmu_vs_model.rs`).

use std::sync::Arc;

use swingknee_driver::agreement::{self, TOLERANCE};
use swingknee_driver::case::DamperKind;
use swingknee_driver::de::DeConfig;
use swingknee_driver::fit::{self, fit, FitOptions};
use swingknee_driver::runner::ModelRunner;
use swingknee_driver::study::Study;
use swingknee_model::{ForceConvention, DEFAULT_WINDOW};

fn check(kind: DamperKind, bounds: [(f64, f64); 3], generations: usize) -> agreement::Agreement {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let runner = ModelRunner {
        gait: Arc::clone(&study.gait),
    };
    let fit_with = |seed, population| {
        let mut de = DeConfig::for_dim(3);
        de.seed = seed;
        de.population = population;
        de.generations = generations;
        de.tolerance = None;
        let options = FitOptions {
            kind,
            bounds,
            convention: ForceConvention::Physical,
            de,
            polish: false,
        };
        fit(&study, &runner, &options, |_, _| {})
    };
    agreement::check(&agreement::plan(1, 3, 30), fit_with, |best| {
        fit::polish(&study, &runner, best)
    })
    .unwrap()
}

#[test]
fn both_dampers_agree_across_seeds_under_table_1_and_wide_bounds() {
    let wide = [(0.0, 2.0e4), (0.0, 0.416), (0.0, 2000.0)];
    for (kind, bounds) in [
        (DamperKind::Mr, DamperKind::Mr.table_1_bounds()),
        (
            DamperKind::Hydraulic,
            DamperKind::Hydraulic.table_1_bounds(),
        ),
        (DamperKind::Hydraulic, wide),
    ] {
        let a = check(kind, bounds, 60);
        let rs: Vec<f64> = a.runs.iter().map(|f| f.best.metrics.objective).collect();
        println!(
            "{kind:?} {bounds:?}: R of the runs {rs:?}, spread {:.3e}, polish gain {:.3e}",
            a.spread, a.polish_gain
        );
        assert_eq!(a.runs.len(), 4);
        assert!(
            a.agrees && a.spread <= TOLERANCE,
            "{kind:?}: seeds disagree by {:.3} %",
            a.spread * 100.0
        );
        // The polish never makes the optimum worse than the best run.
        assert!(a.optimum.best.metrics.objective <= rs[a.best]);
    }
}
