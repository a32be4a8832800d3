//! Criterion bench: one swing of the model called directly (Winter's thigh,
//! the Table 2 MR damper, toe-off to 0.344 s at the default 1 ms output step).
// criterion_group! defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use swingknee_model::{simulate, GaitTable, SwingConfig, DEFAULT_OUTPUT_STEP};

fn one_swing(c: &mut Criterion) {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().expect("Winter's data splines");
    let config = SwingConfig::default();
    c.bench_function("swing_direct_0.344s_1ms", |b| {
        b.iter(|| {
            simulate(
                black_box(&config),
                &thigh,
                gait.toe_off_state(),
                0.344,
                DEFAULT_OUTPUT_STEP,
            )
            .expect("the swing runs")
        })
    });
}

criterion_group!(benches, one_swing);
criterion_main!(benches);
