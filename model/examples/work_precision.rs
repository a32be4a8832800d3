//! The model's integrators judged by error against cost: for each parameter
//! set of the study and each method setting (fixed RK4 at several substeps,
//! the adaptive Dormand-Prince 5(4) at several tolerances), the largest
//! knee-angle error over Winter's swing (0 to 0.344 s, 1 ms communication
//! steps) against the adaptive integrator at tolerance 1e-12, and the time
//! of one swing (the median of `repeats` timings of a batch of swings).
//! Prints CSV on stdout; `benchmarks/python/work_precision.py` adds SciPy's
//! and CVode's points and draws the diagram of docs/performance.md.
//!
//! ```text
//! cargo run --release -p swingknee-model --example work_precision -- [repeats] [--reference | --sets]
//! ```
//!
//! With `--reference` it prints the reference knee angles instead
//! (`set,time,knee_angle`), which the Python side measures its errors
//! against; with `--sets` the parameter sets (`set,damper,p1,p2,p3`: MR
//! c_o, f_c, f_o or hydraulic K, l_o, C, SI units), which it runs too.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use swingknee_model::{
    simulate_with_work, Damper, GaitTable, HydraulicDamper, Integrator, MrDamper, SampledThigh,
    SwingConfig, Trajectory,
};

/// The parameter sets: a short name and the damper.
fn sets() -> Vec<(&'static str, Damper)> {
    let mr = |c_o, f_c, f_o| Damper::Mr(MrDamper { c_o, f_c, f_o });
    let hydraulic = |k, l_o, c| Damper::Hydraulic(HydraulicDamper { k, l_o, c });
    vec![
        ("mr_table2", Damper::Mr(MrDamper::TABLE_2)),
        (
            "hydraulic_table2",
            Damper::Hydraulic(HydraulicDamper::TABLE_2),
        ),
        ("mr_fitted", mr(923.4, 0.0, -97.04)),
        ("hydraulic_fitted", hydraulic(4631.0, 0.188, 773.2)),
        ("mr_stiff", mr(1e5, 1e3, -150.0)),
    ]
}

/// The swing's end, s, and the communication step, s.
const T_END: f64 = 0.344;
const STEP: f64 = 1e-3;

fn run(config: &SwingConfig, gait: &GaitTable, thigh: &SampledThigh) -> (Trajectory, u64) {
    let (t, work) = simulate_with_work(config, thigh, gait.toe_off_state(), T_END, STEP)
        .expect("a valid configuration");
    (t, work.evaluations)
}

/// Seconds per swing: the median over `repeats` batches of enough swings
/// for about 20 ms each.
fn seconds_per_swing(
    config: &SwingConfig,
    gait: &GaitTable,
    thigh: &SampledThigh,
    repeats: usize,
) -> f64 {
    let once = Instant::now();
    black_box(run(config, gait, thigh));
    let batch = ((0.02 / once.elapsed().as_secs_f64()).ceil() as usize).clamp(1, 10_000);
    let mut times: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                black_box(run(black_box(config), gait, thigh));
            }
            start.elapsed().as_secs_f64() / batch as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let reference_only = args.iter().any(|a| a == "--reference");
    if args.iter().any(|a| a == "--sets") {
        println!("set,damper,p1,p2,p3");
        for (name, damper) in sets() {
            match damper {
                Damper::Mr(m) => println!("{name},mr,{:?},{:?},{:?}", m.c_o, m.f_c, m.f_o),
                Damper::Hydraulic(h) => {
                    println!("{name},hydraulic,{:?},{:?},{:?}", h.k, h.l_o, h.c)
                }
                Damper::None => println!("{name},none,0.0,0.0,0.0"),
                Damper::Spencer(d) => {
                    println!("{name},spencer,{:?},{:?},{:?}", d.c0, d.alpha, d.x0)
                }
            }
        }
        return ExitCode::SUCCESS;
    }
    let repeats = match args.iter().find(|a| !a.starts_with("--")) {
        None => 5,
        Some(text) => match text.parse::<usize>() {
            Ok(n) if n > 0 => n,
            _ => {
                eprintln!("work_precision: repeats must be a positive integer, not '{text}'");
                return ExitCode::FAILURE;
            }
        },
    };
    let gait = GaitTable::winter();
    let thigh = gait.thigh().expect("Winter's data interpolate");
    let adaptive = |tolerance| Integrator::Adaptive { tolerance };
    if reference_only {
        println!("set,time,knee_angle");
    } else {
        println!("set,method,setting,max_knee_error_rad,us_per_swing,evaluations");
    }
    for (name, damper) in sets() {
        let base = SwingConfig {
            damper,
            ..SwingConfig::default()
        };
        let reference = run(
            &SwingConfig {
                integrator: adaptive(1e-12),
                ..base
            },
            &gait,
            &thigh,
        )
        .0;
        if reference_only {
            for s in &reference.samples {
                println!("{name},{:?},{:?}", s.state.t, s.loads.knee_angle);
            }
            continue;
        }
        let mut settings: Vec<(&str, f64, SwingConfig)> = [1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5]
            .iter()
            .map(|&h| {
                let config = SwingConfig {
                    integrator: Integrator::FixedRk4,
                    max_substep: h,
                    ..base
                };
                ("rk4", h, config)
            })
            .collect();
        for tolerance in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
            let config = SwingConfig {
                integrator: adaptive(tolerance),
                ..base
            };
            settings.push(("dopri5", tolerance, config));
        }
        for (method, setting, config) in settings {
            let (t, evaluations) = run(&config, &gait, &thigh);
            let error = t.max_knee_difference(&reference);
            let us = 1e6 * seconds_per_swing(&config, &gait, &thigh, repeats);
            println!("{name},{method},{setting:e},{error:e},{us:.3},{evaluations}");
        }
    }
    ExitCode::SUCCESS
}
