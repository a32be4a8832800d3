//! The Rust side of `scripts/bench` (not a criterion bench: a plain program,
//! `harness = false`). Prints one JSON object per line on stdout, each
//! `{"name": ..., "median_s": ..., "runs": [...], ...}`, with medians of
//! several timed runs. `--smoke` runs every measurement once on a tiny budget.
//!
//! ```text
//! cargo bench -p swingknee-driver --bench compare -- [--smoke] [--fmu PATH]
//! ```

use std::path::PathBuf;
use std::time::Instant;

use swingknee_driver::fitting::de::DeConfig;
use swingknee_driver::fitting::fit::{fit, FitOptions};
use swingknee_driver::simulation::case::{
    Control, DamperKind, DamperParams, SwingCase, ThighChoice,
};
use swingknee_driver::simulation::evaluator::Evaluator;
use swingknee_driver::simulation::fmu::controller::ControllerFile;
use swingknee_driver::simulation::fmu::FmuFile;
use swingknee_driver::simulation::study::Study;
use swingknee_model::{
    closed_loop, knee_loads, simulate, simulate_with_work, Controller, Damper, ForceConvention,
    GaitTable, HydraulicDamper, MrDamper, MrField, PhaseGains, Scaled, SwingConfig, ThighMotion,
    DEFAULT_WINDOW,
};

/// One swing of the issue: toe-off to the end of the metric window.
const SWING_END: f64 = 0.344;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Times `f` (which does `per_call` units of work) `repeats` times; median
/// seconds per unit.
fn time_per(repeats: usize, per_call: usize, mut f: impl FnMut()) -> (f64, Vec<f64>) {
    f(); // warm-up
    let mut runs: Vec<f64> = (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() / per_call as f64
        })
        .collect();
    let m = median(&mut runs.clone());
    runs.sort_by(f64::total_cmp);
    (m, runs)
}

fn emit(name: &str, median_s: f64, runs: &[f64], extra: &str) {
    let runs: Vec<String> = runs.iter().map(|r| format!("{r:e}")).collect();
    println!(
        "{{\"name\": \"{name}\", \"median_s\": {median_s:e}, \"runs\": [{}]{extra}}}",
        runs.join(", ")
    );
}

/// The yardstick's ODE: a linearised pendulum driven by a thigh-like sine,
/// with the damper's length (a square root of a cosine) in its damping:
/// one sin, one cos and one sqrt an evaluation, RK4 at 1 ms for 344 steps;
/// returns the final angle.
fn bare_rk4_swing(drive: f64) -> f64 {
    let f = |t: f64, q: f64, w: f64| {
        let thigh = drive * (6.0 * t).sin();
        let length = (0.05f64.powi(2) + 0.2f64.powi(2) - 0.02 * (thigh - q).cos()).sqrt();
        -26.0 * q - 3.0 * length * w
    };
    let (h, mut t, mut q, mut w) = (1e-3, 0.0, -0.9, -2.4);
    for _ in 0..344 {
        let k1 = (w, f(t, q, w));
        let k2 = (
            w + 0.5 * h * k1.1,
            f(t + 0.5 * h, q + 0.5 * h * k1.0, w + 0.5 * h * k1.1),
        );
        let k3 = (
            w + 0.5 * h * k2.1,
            f(t + 0.5 * h, q + 0.5 * h * k2.0, w + 0.5 * h * k2.1),
        );
        let k4 = (w + h * k3.1, f(t + h, q + h * k3.0, w + h * k3.1));
        q += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        w += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        t += h;
    }
    q
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let smoke = args.iter().any(|a| a == "--smoke");
    let fmu_path = args
        .iter()
        .position(|a| a == "--fmu")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/SwingKnee.fmu")
        });
    let fmu = FmuFile::open(&fmu_path).unwrap_or_else(|e| {
        eprintln!("compare: {e}");
        std::process::exit(1)
    });
    let (repeats, batch): (usize, usize) = if smoke { (1, 2) } else { (7, 200) };

    // 0. The machine's yardstick: a bare RK4 loop of a knee-like two-state
    // ODE with sin, cos and sqrt at 1 ms steps over a swing (the performance
    // issue's reference, about 75 us on the host it was written on), so that
    // the absolute goals can be read on a faster or slower host.
    let (bare, runs) = time_per(repeats, batch, || {
        for _ in 0..batch {
            std::hint::black_box(bare_rk4_swing(std::hint::black_box(0.3)));
        }
    });
    emit("bare_rk4_loop", bare, &runs, ", \"steps\": 344");

    // 1. One swing, direct and through the FMU, at several communication steps.
    let gait = GaitTable::winter();
    let thigh = gait.thigh().expect("Winter's data splines");
    let config = SwingConfig::default();
    let mut instance = fmu.instance().expect("an FMU instance");
    for step in [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4] {
        let steps = ((SWING_END / step) * (1.0 - 1e-12)).ceil() as usize;
        let n = if step < 1e-3 {
            batch.div_ceil(4)
        } else {
            batch
        };
        let (direct, runs) = time_per(repeats, n, || {
            for _ in 0..n {
                let t = simulate(&config, &thigh, gait.toe_off_state(), SWING_END, step)
                    .expect("the swing runs");
                std::hint::black_box(t);
            }
        });
        let evaluations =
            simulate_with_work(&config, &thigh, gait.toe_off_state(), SWING_END, step)
                .expect("the swing runs")
                .1
                .evaluations;
        let extra =
            format!(", \"step\": {step:e}, \"steps\": {steps}, \"evaluations\": {evaluations}");
        emit("swing_direct", direct, &runs, &extra);
        let case = SwingCase {
            damper: DamperParams::new(DamperKind::Mr, DamperKind::Mr.table_2()),
            convention: ForceConvention::Physical,
            thigh: ThighChoice::Winter {
                amplitude: 1.0,
                frequency: 1.0,
            },
            initial: gait.toe_off_state(),
            t_end: SWING_END,
            step,
            control: None,
            spencer: None,
        };
        let (via_fmu, runs) = time_per(repeats, n, || {
            for _ in 0..n {
                std::hint::black_box(instance.run(&case).expect("the FMU swing runs"));
            }
        });
        emit("swing_fmu", via_fmu, &runs, &extra);
    }

    // 1a. One right-hand side evaluation (the thigh's splines and the
    // knee's loads, the unit the integrators' work is counted in) over the
    // swing's times, so that a swing's time splits into integration and the
    // work per communication point.
    let times: Vec<f64> = (0..1000)
        .map(|i| f64::from(i) * SWING_END / 1000.0)
        .collect();
    let (evaluation, runs) = time_per(repeats, batch * times.len(), || {
        for _ in 0..batch {
            for &t in &times {
                let u = thigh.at(std::hint::black_box(t));
                std::hint::black_box(knee_loads(
                    &config,
                    &u,
                    0.3 * t - 0.2,
                    -1.0,
                    swingknee_model::DamperState::RELAXED,
                ));
            }
        }
    });
    emit("rhs_evaluation", evaluation, &runs, "");

    // 1b. Cost against the swing's duration: the gait replayed slower or
    // faster (the frequency scale F_s of the robustness study), the swing
    // lasting 0.344 s / F_s, at 1 ms communication steps.
    for frequency in [0.7, 0.85, 1.0, 1.2, 1.4] {
        let t_end = SWING_END / frequency;
        let steps = ((t_end / 1e-3) * (1.0 - 1e-12)).ceil() as usize;
        let scaled = Scaled::new(&thigh, 1.0, frequency).expect("a positive scale");
        let run = || simulate_with_work(&config, &scaled, gait.toe_off_state(), t_end, 1e-3);
        let evaluations = run().expect("the swing runs").1.evaluations;
        let (direct, runs) = time_per(repeats, batch, || {
            for _ in 0..batch {
                std::hint::black_box(run().expect("the swing runs"));
            }
        });
        let extra = format!(
            ", \"frequency\": {frequency}, \"t_end\": {t_end:e}, \"steps\": {steps}, \"evaluations\": {evaluations}"
        );
        emit("duration_direct", direct, &runs, &extra);
        let case = SwingCase {
            damper: DamperParams::new(DamperKind::Mr, DamperKind::Mr.table_2()),
            convention: ForceConvention::Physical,
            thigh: ThighChoice::Winter {
                amplitude: 1.0,
                frequency,
            },
            initial: gait.toe_off_state(),
            t_end,
            step: 1e-3,
            control: None,
            spencer: None,
        };
        let (via_fmu, runs) = time_per(repeats, batch, || {
            for _ in 0..batch {
                std::hint::black_box(instance.run(&case).expect("the FMU swing runs"));
            }
        });
        emit("duration_fmu", via_fmu, &runs, &extra);
    }

    // 1c. Cost against the damper's stiffness: the MR damper's viscous
    // coefficient and the hydraulic damper's spring raised to the stiff
    // cases of docs/reliability.md, model/ direct at 1 ms.
    let mr = |c_o: f64| {
        Damper::Mr(MrDamper {
            c_o,
            ..MrDamper::TABLE_2
        })
    };
    let hydraulic = |k: f64| {
        Damper::Hydraulic(HydraulicDamper {
            k,
            ..HydraulicDamper::TABLE_2
        })
    };
    let dampers = [
        (
            "mr",
            "c_o",
            MrDamper::TABLE_2.c_o,
            mr(MrDamper::TABLE_2.c_o),
        ),
        ("mr", "c_o", 1e4, mr(1e4)),
        ("mr", "c_o", 1e5, mr(1e5)),
        ("mr", "c_o", 1e6, mr(1e6)),
        (
            "hydraulic",
            "K",
            HydraulicDamper::TABLE_2.k,
            hydraulic(HydraulicDamper::TABLE_2.k),
        ),
        ("hydraulic", "K", 1e5, hydraulic(1e5)),
        ("hydraulic", "K", 1e6, hydraulic(1e6)),
    ];
    for (kind, parameter, value, damper) in dampers {
        let stiff = SwingConfig { damper, ..config };
        let run = || simulate_with_work(&stiff, &thigh, gait.toe_off_state(), SWING_END, 1e-3);
        let work = run().expect("the swing runs").1;
        // About as many swings as a tenth of a second of work, at least one.
        let n = if smoke {
            1
        } else {
            (20_000 / work.evaluations.max(1) as usize).clamp(1, batch)
        };
        let (direct, runs) = time_per(repeats, n, || {
            for _ in 0..n {
                std::hint::black_box(run().expect("the swing runs"));
            }
        });
        let extra = format!(
            ", \"damper\": \"{kind}\", \"parameter\": \"{parameter}\", \"value\": {value:e}, \"evaluations\": {}, \"steps\": {}, \"rejected\": {}",
            work.evaluations, work.steps, work.rejected
        );
        emit("stiffness_direct", direct, &runs, &extra);
    }

    // 1d. The controlled swing: the commanded MR damper under the phase law,
    // the model's closed loop against SwingKnee and SwingController coupled
    // through the `fmi` crate, beside the same damper held passive through
    // the FMU, at 1 ms.
    let controller_path = fmu_path.with_file_name("SwingController.fmu");
    let controller = ControllerFile::open(&controller_path).unwrap_or_else(|e| {
        eprintln!("compare: {e}");
        std::process::exit(1)
    });
    let mut pair = controller.instance().expect("a controller instance");
    let field = MrField {
        c_o_gain: 1000.0,
        f_c_gain: 0.0,
        ..MrField::OFF
    };
    let gains = PhaseGains {
        base: 0.05,
        flexion_onset: 0.7,
        flexion_gain: 5.0,
        extension_onset: 0.5,
        extension_gain: 2.0,
    };
    let off = MrDamper {
        c_o: 0.0,
        f_c: 0.0,
        f_o: -97.04,
    };
    let commanded = SwingConfig {
        damper: Damper::Mr(off),
        ..config
    };
    let law = Controller::Phase(gains);
    let (direct, runs) = time_per(repeats, batch, || {
        for _ in 0..batch {
            let r = closed_loop(
                &commanded,
                field,
                &law,
                &thigh,
                gait.toe_off_state(),
                SWING_END,
                1e-3,
            )
            .expect("the swing runs");
            std::hint::black_box(r);
        }
    });
    emit("controlled_direct", direct, &runs, "");
    let case = SwingCase {
        damper: DamperParams::Mr {
            c_o: off.c_o,
            f_c: off.f_c,
            f_o: off.f_o,
        },
        convention: ForceConvention::Physical,
        thigh: ThighChoice::Winter {
            amplitude: 1.0,
            frequency: 1.0,
        },
        initial: gait.toe_off_state(),
        t_end: SWING_END,
        step: 1e-3,
        control: Some(Control { field, law }),
        spencer: None,
    };
    let (via_fmus, runs) = time_per(repeats, batch, || {
        for _ in 0..batch {
            let r = instance
                .run_controlled(&case, &mut pair)
                .expect("the FMU swing runs");
            std::hint::black_box(r);
        }
    });
    emit("controlled_fmu", via_fmus, &runs, "");
    let passive = SwingCase {
        control: None,
        damper: DamperParams::Mr {
            c_o: 923.4,
            f_c: 0.0,
            f_o: -97.04,
        },
        ..case
    };
    let (held, runs) = time_per(repeats, batch, || {
        for _ in 0..batch {
            std::hint::black_box(instance.run(&passive).expect("the FMU swing runs"));
        }
    });
    emit("passive_fmu", held, &runs, "");

    // 1e. The Spencer damper (damper = 3): its stiff hysteresis against the
    // Bingham damper it tends to at speed, in model/ and through the FMU, at
    // 1 ms on Winter's thigh (the FMU's defaults, and a 40 N yield).
    let length = swingknee_model::geometry::damper_length(&config.leg, 0.0);
    for (label, bingham) in [
        ("table2", MrDamper::TABLE_2),
        (
            "yield40",
            MrDamper {
                c_o: 923.4,
                f_c: 40.0,
                f_o: -97.04,
            },
        ),
    ] {
        let spencer = swingknee_model::SpencerDamper::matching(
            &swingknee_model::SpencerDamper::SPENCER_1997,
            &bingham,
            length,
        );
        for (model, damper) in [
            ("bingham", Damper::Mr(bingham)),
            ("spencer", Damper::Spencer(spencer)),
        ] {
            let c = SwingConfig { damper, ..config };
            let (direct, runs) = time_per(repeats, batch, || {
                for _ in 0..batch {
                    let t = simulate(&c, &thigh, gait.toe_off_state(), SWING_END, 1e-3)
                        .expect("the swing runs");
                    std::hint::black_box(t);
                }
            });
            let work = simulate_with_work(&c, &thigh, gait.toe_off_state(), SWING_END, 1e-3)
                .expect("the swing runs")
                .1;
            let extra = format!(
                ", \"set\": \"{label}\", \"model\": \"{model}\", \"evaluations\": {}, \"steps\": {}, \"rejected\": {}",
                work.evaluations, work.steps, work.rejected
            );
            emit("spencer_direct", direct, &runs, &extra);
            let case = SwingCase {
                damper: DamperParams::Mr {
                    c_o: bingham.c_o,
                    f_c: bingham.f_c,
                    f_o: bingham.f_o,
                },
                convention: ForceConvention::Physical,
                thigh: ThighChoice::Winter {
                    amplitude: 1.0,
                    frequency: 1.0,
                },
                initial: gait.toe_off_state(),
                t_end: SWING_END,
                step: 1e-3,
                control: None,
                spencer: (model == "spencer").then_some(spencer),
            };
            let (via_fmu, runs) = time_per(repeats, batch, || {
                for _ in 0..batch {
                    std::hint::black_box(instance.run(&case).expect("the FMU swing runs"));
                }
            });
            emit("spencer_fmu", via_fmu, &runs, &extra);
        }
    }

    // 2. The fixed-budget MR fit through the FMU, on 1 and 2 threads, and
    // 4. its time against the budget.
    let study = Study::new(None, DEFAULT_WINDOW).expect("the study");
    let run_fit = |threads: usize, population: usize, generations: usize| {
        let evaluator = Evaluator::new(&fmu, threads).expect("the evaluator");
        let kind = DamperKind::Mr;
        let mut de = DeConfig::for_dim(3);
        de.population = population;
        de.generations = generations;
        de.tolerance = None;
        de.seed = 1;
        let options = FitOptions {
            kind,
            bounds: kind.table_1_bounds(),
            convention: ForceConvention::Physical,
            de,
            polish: false,
        };
        let t = Instant::now();
        let f = fit(&study, &evaluator, &options, |_, _| {}).expect("the fit runs");
        (
            t.elapsed().as_secs_f64(),
            f.evaluations,
            f.best.metrics.objective,
        )
    };
    let (population, generations) = if smoke { (5, 2) } else { (30, 99) };
    let fit_repeats = if smoke { 1 } else { 5 };
    for threads in [1, 2] {
        let mut runs = Vec::new();
        let mut swings = 0;
        let mut objective = 0.0;
        for _ in 0..fit_repeats {
            let (s, n, o) = run_fit(threads, population, generations);
            runs.push(s);
            (swings, objective) = (n, o);
        }
        let m = median(&mut runs);
        emit(
            "fit_mr",
            m,
            &runs,
            &format!(
                ", \"threads\": {threads}, \"population\": {population}, \"generations\": {generations}, \"swings\": {swings}, \"objective\": {objective:e}"
            ),
        );
    }
    let budgets: &[usize] = if smoke {
        &[1]
    } else {
        &[4, 9, 24, 49, 99, 199]
    };
    for &g in budgets {
        let mut runs = Vec::new();
        let mut swings = 0;
        for _ in 0..fit_repeats.min(3) {
            let (s, n, _) = run_fit(2, population, g);
            runs.push(s);
            swings = n;
        }
        let m = median(&mut runs);
        emit(
            "fit_budget",
            m,
            &runs,
            &format!(", \"threads\": 2, \"population\": {population}, \"generations\": {g}, \"swings\": {swings}"),
        );
    }
}
