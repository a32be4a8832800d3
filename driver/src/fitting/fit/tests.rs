//! `fit` and `polish` on the in-process model: the fit is the best swing it
//! simulated (re-scored here one by one), every swing is counted, progress
//! only improves, polishing never worsens, and the bound report's margin.

use std::sync::{Arc, Mutex};

use swingknee_model::{ForceConvention, DEFAULT_WINDOW};

use super::*;
use crate::simulation::case::SwingCase;
use crate::simulation::runner::ModelRunner;
use crate::simulation::sample::SwingTrajectory;

/// The model, recording the damper of every case it is asked to simulate,
/// and refusing those whose first parameter exceeds `refuse_above`.
struct Recording {
    model: ModelRunner,
    refuse_above: f64,
    seen: Mutex<Vec<[f64; 3]>>,
}

impl Recording {
    fn new(study: &Study, refuse_above: f64) -> Self {
        Self {
            model: ModelRunner {
                gait: Arc::clone(&study.gait),
            },
            refuse_above,
            seen: Mutex::new(Vec::new()),
        }
    }

    fn seen(&self) -> Vec<[f64; 3]> {
        self.seen.lock().unwrap().clone()
    }
}

impl Runner for Recording {
    fn run_all(&self, cases: &[SwingCase]) -> Vec<Result<SwingTrajectory, DriverError>> {
        let mut seen = self.seen.lock().unwrap();
        seen.extend(cases.iter().map(|c| c.damper.values()));
        drop(seen);
        let mut all = self.model.run_all(cases);
        for (result, case) in all.iter_mut().zip(cases) {
            if case.damper.values()[0] > self.refuse_above {
                *result = Err(DriverError::Usage("refused by the test".into()));
            }
        }
        all
    }
}

/// A small MR fit under Table 1's bounds: 6 members, 3 generations, seed 7.
fn options(polish: bool) -> FitOptions {
    FitOptions {
        kind: DamperKind::Mr,
        bounds: DamperKind::Mr.table_1_bounds(),
        convention: ForceConvention::Physical,
        de: DeConfig {
            population: 6,
            generations: 3,
            seed: 7,
            tolerance: None,
            ..DeConfig::for_dim(3)
        },
        polish,
    }
}

/// The objective of one MR damper, simulated on its own by the model.
fn objective_of(study: &Study, p: [f64; 3]) -> f64 {
    let runner = ModelRunner {
        gait: Arc::clone(&study.gait),
    };
    let case = study.case(
        DamperParams::new(DamperKind::Mr, p),
        ForceConvention::Physical,
    );
    study
        .score(&runner, vec![case])
        .pop()
        .unwrap()
        .map_or(f64::INFINITY, |s| s.metrics.objective)
}

#[test]
fn the_fit_is_the_best_swing_simulated_and_every_swing_is_counted() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    // Refusing c_o above 700 N.s/m: refused candidates must lose, not win.
    let runner = Recording::new(&study, 700.0);
    let mut reports = Vec::new();
    let fit = fit(&study, &runner, &options(false), |n, best| {
        reports.push((n, best))
    })
    .unwrap();

    let seen = runner.seen();
    // 6 initial members, 3 generations of 6 trials, and the final swing.
    assert_eq!(seen.len(), 6 + 3 * 6 + 1);
    assert_eq!(fit.evaluations, seen.len());
    assert_eq!(fit.generations, 3);
    // The final swing is the best point's, simulated once more.
    let best = fit.best.case.damper.values();
    assert_eq!(*seen.last().unwrap(), best);
    // Re-scored one by one, no candidate the search saw beats the fit.
    let objectives: Vec<f64> = seen[..seen.len() - 1]
        .iter()
        .map(|p| {
            if p[0] > 700.0 {
                f64::INFINITY
            } else {
                objective_of(&study, *p)
            }
        })
        .collect();
    let least = objectives.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(least.is_finite());
    assert_eq!(fit.best.metrics.objective, least);
    assert_eq!(objective_of(&study, best), least);
    assert!(best[0] <= 700.0);
    assert!(seen.iter().any(|p| p[0] > 700.0), "no refused candidate");
    // Progress: the evaluations after each generation, then after the final
    // swing (not counted until the fit returns); the best so far never
    // rises and ends at the fit's.
    let counts: Vec<usize> = reports.iter().map(|r| r.0).collect();
    assert_eq!(counts, [12, 18, 24, 24]);
    assert!(reports.windows(2).all(|w| w[1].1 <= w[0].1));
    assert_eq!(reports.last().unwrap().1, least);
    assert!(fit.seconds > 0.0);
    assert!(!fit.options.polish);
}

#[test]
fn polishing_never_worsens_and_polish_after_a_fit_equals_a_polished_fit() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let plain_runner = Recording::new(&study, f64::INFINITY);
    let plain = fit(&study, &plain_runner, &options(false), |_, _| {}).unwrap();
    let runner = Recording::new(&study, f64::INFINITY);
    let polished = polish(&study, &runner, &plain).unwrap();
    assert!(polished.options.polish);
    assert!(polished.best.metrics.objective < plain.best.metrics.objective);
    assert_eq!(polished.evaluations, runner.seen().len());
    assert!(polished.evaluations <= POLISH_EVALUATIONS + 1);
    let rescored = objective_of(&study, polished.best.case.damper.values());
    assert_eq!(polished.best.metrics.objective, rescored);
    // The same search polished inside `fit`: the same point.
    let in_fit = fit(
        &study,
        &Recording::new(&study, f64::INFINITY),
        &options(true),
        |_, _| {},
    )
    .unwrap();
    assert!(in_fit.options.polish);
    assert_eq!(
        in_fit.best.case.damper.values(),
        polished.best.case.damper.values()
    );
    assert_eq!(
        in_fit.best.metrics.objective,
        polished.best.metrics.objective
    );
}

#[test]
fn a_fit_whose_every_swing_fails_is_an_error() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let runner = Recording::new(&study, f64::NEG_INFINITY);
    assert!(fit(&study, &runner, &options(false), |_, _| {}).is_err());
}

#[test]
fn a_parameter_is_on_its_bound_strictly_within_a_thousandth_of_its_range() {
    let options = FitOptions {
        bounds: [(0.0, 1000.0), (0.0, 200.0), (-300.0, 250.0)],
        ..options(false)
    };
    // Margins 1 N.s/m, 0.2 N and 0.55 N.
    assert_eq!(
        on_bounds(&options, &[500.0, 100.0, 0.0]),
        Vec::<&str>::new()
    );
    assert_eq!(on_bounds(&options, &[0.999, 100.0, 0.0]), vec!["c_o"]);
    assert_eq!(on_bounds(&options, &[1.0, 199.7, 0.0]), Vec::<&str>::new());
    // Exactly a margin from either bound is off it.
    assert_eq!(
        on_bounds(&options, &[999.0, 100.0, 0.0]),
        Vec::<&str>::new()
    );
    assert_eq!(
        on_bounds(&options, &[999.5, 199.9, -299.5]),
        vec!["c_o", "f_c", "f_o"]
    );
    assert_eq!(
        on_bounds(&options, &[500.0, 0.1, 249.5]),
        vec!["f_c", "f_o"]
    );
}
