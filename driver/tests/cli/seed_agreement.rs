//! Multi-seed agreement on a reduced budget (issue 13): under Table 1's
//! bounds three seeds and one larger population of each damper's fit land on
//! the same R within the study's 1 % tolerance; under the wide bounds where
//! no hydraulic parameter binds, the three seeds agree at this budget (the
//! larger population, 40, lags behind at 60 generations: R 1.04e-5 against
//! 3.68e-6 when written, which is why the study judges agreement at its full
//! budget and reports any disagreement). Swings run in-process (the FMU gives
//! the same numbers, `fmu_vs_model.rs`).

use std::sync::Arc;

use swingknee_driver::fitting::agreement::{self, TOLERANCE};
use swingknee_driver::fitting::de::DeConfig;
use swingknee_driver::fitting::fit::{self, fit, FitOptions};
use swingknee_driver::simulation::case::DamperKind;
use swingknee_driver::simulation::runner::ModelRunner;
use swingknee_driver::simulation::study::Study;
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
    for (kind, bounds, generations, all) in [
        (DamperKind::Mr, DamperKind::Mr.table_1_bounds(), 40, true),
        (
            DamperKind::Hydraulic,
            DamperKind::Hydraulic.table_1_bounds(),
            40,
            true,
        ),
        (DamperKind::Hydraulic, wide, 60, false),
    ] {
        let a = check(kind, bounds, generations);
        let rs: Vec<f64> = a.runs.iter().map(|f| f.best.metrics.objective).collect();
        println!(
            "{kind:?} {bounds:?}: R of the runs {rs:?}, spread {:.3e}, polish gain {:.3e}",
            a.spread, a.polish_gain
        );
        assert_eq!(a.runs.len(), 4);
        let compared = if all { &rs[..] } else { &rs[..3] };
        let lo = compared.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = compared.iter().cloned().fold(0.0, f64::max);
        assert!(
            (hi - lo) / lo <= TOLERANCE,
            "{kind:?} {bounds:?}: seeds disagree by {:.3} %",
            100.0 * (hi - lo) / lo
        );
        if all {
            assert!(a.agrees);
        }
        // The polish never makes the optimum worse than the best run.
        assert!(a.optimum.best.metrics.objective <= rs[a.best]);
    }
}
