//! The FMU path adds no error: a fit through the FMU and the same fit (same
//! seed) evaluating the model in-process agree to the integrator's tolerance;
//! through the FMI 3.0 FMU it is the FMI 2.0 FMU's fit to the last bit.

use crate::common;

use std::sync::Arc;

use swingknee_driver::fitting::de::DeConfig;
use swingknee_driver::fitting::fit::{fit, FitOptions};
use swingknee_driver::simulation::case::DamperKind;
use swingknee_driver::simulation::evaluator::Evaluator;
use swingknee_driver::simulation::fmu::FmuFile;
use swingknee_driver::simulation::runner::ModelRunner;
use swingknee_driver::simulation::study::Study;
use swingknee_model::{ForceConvention, DEFAULT_WINDOW};

/// A fit of `kind` under Table 1's bounds, from `seed`, for `generations`
/// (no tolerance stop, no polish: the same work whatever runs the swings).
fn options(kind: DamperKind, seed: u64, generations: usize) -> FitOptions {
    let mut de = DeConfig::for_dim(3);
    de.seed = seed;
    de.generations = generations;
    de.tolerance = None;
    FitOptions {
        kind,
        bounds: kind.table_1_bounds(),
        convention: ForceConvention::Physical,
        de,
        polish: false,
    }
}

#[test]
fn fits_through_the_fmu_and_through_the_model_agree() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let fmu = FmuFile::open(&common::fmu()).unwrap();
    let through_fmu = Evaluator::new(&fmu, 2).unwrap();
    let in_process = ModelRunner {
        gait: Arc::clone(&study.gait),
    };
    for kind in [DamperKind::Mr, DamperKind::Hydraulic] {
        let options = options(kind, 7, 15);
        let a = fit(&study, &through_fmu, &options, |_, _| {}).unwrap();
        let b = fit(&study, &in_process, &options, |_, _| {}).unwrap();
        let (pa, pb) = (a.best.case.damper.values(), b.best.case.damper.values());
        let (ra, rb) = (a.best.metrics.objective, b.best.metrics.objective);
        println!("{kind:?}: FMU {pa:?} R = {ra:e}; model {pb:?} R = {rb:e}");
        for (x, y) in pa.iter().zip(pb) {
            assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{x} vs {y}");
        }
        assert!((ra - rb).abs() <= 1e-9 * rb, "{ra} vs {rb}");
        let worst = a
            .best
            .trajectory
            .samples
            .iter()
            .zip(&b.best.trajectory.samples)
            .map(|(x, y)| (x.knee_angle - y.knee_angle).abs())
            .fold(0.0, f64::max);
        println!("{kind:?}: max knee-angle difference between the two best swings {worst:e} rad");
        assert!(worst < 1e-9);
    }
}

#[test]
fn a_fit_through_fmi3_is_the_fit_through_fmi2() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let (fmu2, fmu3) = (
        FmuFile::open(&common::fmu()).unwrap(),
        FmuFile::open(&common::fmu3()).unwrap(),
    );
    let (via2, via3) = (
        Evaluator::new(&fmu2, 2).unwrap(),
        Evaluator::new(&fmu3, 2).unwrap(),
    );
    for kind in [DamperKind::Mr, DamperKind::Hydraulic] {
        let options = options(kind, 11, 8);
        let a = fit(&study, &via2, &options, |_, _| {}).unwrap();
        let b = fit(&study, &via3, &options, |_, _| {}).unwrap();
        let (pa, pb) = (a.best.case.damper.values(), b.best.case.damper.values());
        println!(
            "{kind:?}: FMI 2.0 {pa:?} R = {:e}; FMI 3.0 {pb:?} R = {:e}",
            a.best.metrics.objective, b.best.metrics.objective
        );
        assert_eq!(pa, pb);
        assert_eq!(
            a.best.metrics.objective.to_bits(),
            b.best.metrics.objective.to_bits()
        );
    }
}
