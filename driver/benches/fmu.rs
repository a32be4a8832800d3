//! Criterion benches of the driver: one swing through the FMU (one instance,
//! its saved state restored per run, as the fit does) and one DE generation
//! (30 MR candidates scored through the rayon evaluator on 2 threads).
//! Needs target/fmu/SwingKnee.fmu (`bash scripts/build-fmu`).
// criterion_group! defines an undocumented public function.
#![allow(missing_docs)]

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use swingknee_driver::simulation::case::{DamperKind, DamperParams, SwingCase, ThighChoice};
use swingknee_driver::simulation::evaluator::Evaluator;
use swingknee_driver::simulation::fmu::FmuFile;
use swingknee_driver::simulation::study::Study;
use swingknee_model::{ForceConvention, GaitTable, DEFAULT_WINDOW};

fn fmu() -> FmuFile {
    let path = std::env::var_os("SWINGKNEE_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/SwingKnee.fmu")
        });
    FmuFile::open(&path).expect("the FMU (bash scripts/build-fmu)")
}

fn swing_through_fmu(c: &mut Criterion) {
    let fmu = fmu();
    let mut instance = fmu.instance().expect("an instance");
    let gait = GaitTable::winter();
    let case = SwingCase {
        damper: DamperParams::new(DamperKind::Mr, DamperKind::Mr.table_2()),
        convention: ForceConvention::Physical,
        thigh: ThighChoice::Winter {
            amplitude: 1.0,
            frequency: 1.0,
        },
        initial: gait.toe_off_state(),
        t_end: 0.344,
        step: 1e-3,
        control: None,
        spencer: None,
    };
    c.bench_function("swing_fmu_0.344s_1ms", |b| {
        b.iter(|| instance.run(&case).expect("the swing runs"))
    });
}

fn de_generation(c: &mut Criterion) {
    let fmu = fmu();
    let evaluator = Evaluator::new(&fmu, 2).expect("the evaluator");
    let study = Study::new(None, DEFAULT_WINDOW).expect("the study");
    let kind = DamperKind::Mr;
    let bounds = kind.table_1_bounds();
    // 30 candidates spread over the bounds, as a generation would be.
    let cases: Vec<SwingCase> = (0..30)
        .map(|i| {
            let u = (i as f64 + 0.5) / 30.0;
            let p = bounds.map(|(lo, hi)| lo + (hi - lo) * ((u * 7.3).fract()));
            study.case(DamperParams::new(kind, p), ForceConvention::Physical)
        })
        .collect();
    c.bench_function("de_generation_30_mr_2_threads", |b| {
        b.iter(|| study.score(&evaluator, cases.clone()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = swing_through_fmu, de_generation
}
criterion_main!(benches);
