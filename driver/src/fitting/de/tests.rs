//! Differential evolution and the polish on the usual benchmark functions,
//! determinism, bounds and bad input.

use std::cell::Cell;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::minimize::{make_trial, population_converged};
use super::*;

/// Evaluates a batch with a point-wise function.
fn batch(f: impl Fn(&[f64]) -> f64) -> impl FnMut(&[Vec<f64>]) -> Vec<f64> {
    move |xs: &[Vec<f64>]| xs.iter().map(|x| f(x)).collect()
}

/// Like [`batch`], but asserts that every candidate lies within `bounds`
/// and counts the candidates.
fn checked<'a>(
    bounds: &'a Bounds,
    count: &'a Cell<usize>,
    f: impl Fn(&[f64]) -> f64 + 'a,
) -> impl FnMut(&[Vec<f64>]) -> Vec<f64> + 'a {
    move |xs: &[Vec<f64>]| {
        count.set(count.get() + xs.len());
        xs.iter()
            .map(|x| {
                assert!(bounds.contains(x), "{x:?} is outside {:?}", bounds.0);
                f(x)
            })
            .collect()
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn sphere(x: &[f64], centre: &[f64]) -> f64 {
    x.iter().zip(centre).map(|(a, c)| (a - c) * (a - c)).sum()
}

fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
}

fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64
        + x.iter()
            .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos())
            .sum::<f64>()
}

const CENTRE: [f64; 3] = [1.5, -2.0, 0.25];

#[test]
fn shifted_sphere_3d() {
    let bounds = Bounds(vec![(-5.0, 5.0); 3]);
    let config = DeConfig::for_dim(3);
    let count = Cell::new(0);
    let f = checked(&bounds, &count, |x| sphere(x, &CENTRE));
    let r = minimize(&bounds, &config, f, |_, _| {}).unwrap();
    let err = distance(&r.best, &CENTRE);
    eprintln!(
        "sphere 3-D: {} evaluations, {} generations, converged {}, value {:e}, error {err:e}",
        r.evaluations, r.generations, r.converged, r.best_value
    );
    assert!(err < 1e-6, "{r:?}");
    assert!(r.best_value < 1e-12, "{r:?}");
    assert_eq!(r.evaluations, count.get());
    assert_eq!(r.evaluations, 45 * (1 + r.generations));
}

#[test]
fn rosenbrock_2d_and_3d() {
    for dim in [2, 3] {
        let bounds = Bounds(vec![(-2.0, 2.0); dim]);
        let minimum = vec![1.0; dim];
        let count = Cell::new(0);

        // Differential evolution alone, scipy's defaults.
        let config = DeConfig::for_dim(dim);
        let r = minimize(
            &bounds,
            &config,
            checked(&bounds, &count, rosenbrock),
            |_, _| {},
        )
        .unwrap();
        let err = distance(&r.best, &minimum);
        eprintln!(
            "rosenbrock {dim}-D, DE: {} evaluations, {} generations, converged {}, value {:e}, error {err:e}",
            r.evaluations, r.generations, r.converged, r.best_value
        );
        assert!(err < 1e-4, "{r:?}");

        // A short DE run (10 generations) finished by the polish.
        let short = DeConfig {
            generations: 10,
            ..config
        };
        let coarse = minimize(
            &bounds,
            &short,
            checked(&bounds, &count, rosenbrock),
            |_, _| {},
        )
        .unwrap();
        let coarse_err = distance(&coarse.best, &minimum);
        assert!(
            coarse_err > 1e-2,
            "the short run is already too good: {coarse:?}"
        );
        let p = polish(
            &bounds,
            &coarse.best,
            coarse.best_value,
            1e-9,
            20_000,
            checked(&bounds, &count, rosenbrock),
        )
        .unwrap();
        let err = distance(&p.best, &minimum);
        eprintln!(
            "rosenbrock {dim}-D, 10 generations ({} evaluations, error {coarse_err:.2e}) + polish: {} evaluations, {} rounds, converged {}, value {:e}, error {err:e}",
            coarse.evaluations, p.evaluations, p.generations, p.converged, p.best_value
        );
        assert!(err < 1e-4, "{p:?}");
        assert!(p.converged, "{p:?}");
    }
}

#[test]
fn polish_alone_on_rosenbrock_from_the_classic_start() {
    let bounds = Bounds(vec![(-2.0, 2.0); 2]);
    let start = [-1.2, 1.0];
    let count = Cell::new(0);
    let f = checked(&bounds, &count, rosenbrock);
    let p = polish(&bounds, &start, rosenbrock(&start), 1e-9, 20_000, f).unwrap();
    let err = distance(&p.best, &[1.0, 1.0]);
    eprintln!(
        "polish, rosenbrock 2-D from (-1.2, 1): {} evaluations, {} rounds, value {:e}, error {err:e}",
        p.evaluations, p.generations, p.best_value
    );
    assert!(err < 1e-4, "{p:?}");
    assert_eq!(p.evaluations, count.get());
}

#[test]
fn rastrigin_3d_five_seeds() {
    let bounds = Bounds(vec![(-5.12, 5.12); 3]);
    for seed in 0..5 {
        let config = DeConfig {
            seed,
            ..DeConfig::for_dim(3)
        };
        let count = Cell::new(0);
        let r = minimize(
            &bounds,
            &config,
            checked(&bounds, &count, rastrigin),
            |_, _| {},
        )
        .unwrap();
        let err = distance(&r.best, &[0.0; 3]);
        eprintln!(
            "rastrigin 3-D, seed {seed}: {} evaluations, {} generations, converged {}, value {:e}, error {err:e}",
            r.evaluations, r.generations, r.converged, r.best_value
        );
        assert!(r.best_value < 1e-6, "seed {seed}: {r:?}");
        assert!(err < 1e-6, "seed {seed}: {r:?}");
        assert!(r.evaluations <= 10_000, "seed {seed}: {r:?}");
    }
}

#[test]
fn rand1bin_finds_rastrigin_minimum() {
    let bounds = Bounds(vec![(-5.12, 5.12); 3]);
    let config = DeConfig {
        strategy: Strategy::Rand1Bin,
        ..DeConfig::for_dim(3)
    };
    let count = Cell::new(0);
    let r = minimize(
        &bounds,
        &config,
        checked(&bounds, &count, rastrigin),
        |_, _| {},
    )
    .unwrap();
    eprintln!(
        "rastrigin 3-D, Rand1Bin: {} evaluations, {} generations, value {:e}",
        r.evaluations, r.generations, r.best_value
    );
    assert!(distance(&r.best, &[0.0; 3]) < 1e-6, "{r:?}");
}

/// Runs DE on a non-dyadic sphere and records every candidate it sees.
fn recorded_run(
    seed: u64,
    evaluate_batch: impl Fn(&[Vec<f64>]) -> Vec<f64>,
) -> (DeResult, Vec<Vec<f64>>) {
    let bounds = Bounds(vec![(-3.0, 4.0), (0.1, 0.7), (-10.0, -1.0)]);
    let config = DeConfig {
        seed,
        generations: 40,
        strategy: Strategy::Rand1Bin,
        ..DeConfig::for_dim(3)
    };
    let mut seen = Vec::new();
    let r = minimize(
        &bounds,
        &config,
        |xs: &[Vec<f64>]| {
            seen.extend_from_slice(xs);
            evaluate_batch(xs)
        },
        |_, _| {},
    )
    .unwrap();
    (r, seen)
}

fn point_bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

fn bits(xs: &[Vec<f64>]) -> Vec<Vec<u64>> {
    xs.iter().map(|x| point_bits(x)).collect()
}

#[test]
fn deterministic_for_a_seed_however_a_batch_is_evaluated() {
    let centre = [0.1, 0.3, -std::f64::consts::E];
    let f = move |x: &[f64]| sphere(x, &centre);
    let sequential = |xs: &[Vec<f64>]| xs.iter().map(|x| f(x)).collect::<Vec<_>>();
    // Back to front.
    let reversed = |xs: &[Vec<f64>]| {
        let mut values: Vec<f64> = xs.iter().rev().map(|x| f(x)).collect();
        values.reverse();
        values
    };
    // On three threads.
    let threaded = |xs: &[Vec<f64>]| {
        let chunk = xs.len().div_ceil(3);
        std::thread::scope(|scope| {
            let handles: Vec<_> = xs
                .chunks(chunk)
                .map(|part| scope.spawn(move || part.iter().map(|x| f(x)).collect::<Vec<_>>()))
                .collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().unwrap())
                .collect()
        })
    };

    let (a, seen_a) = recorded_run(7, sequential);
    for (name, (b, seen_b)) in [
        ("same", recorded_run(7, sequential)),
        ("reversed", recorded_run(7, reversed)),
        ("threaded", recorded_run(7, threaded)),
    ] {
        assert_eq!(bits(&seen_a), bits(&seen_b), "{name}: candidates differ");
        assert_eq!(point_bits(&a.best), point_bits(&b.best), "{name}");
        assert_eq!(a.best_value.to_bits(), b.best_value.to_bits(), "{name}");
        assert_eq!(a, b, "{name}");
    }

    let (c, seen_c) = recorded_run(8, sequential);
    assert_eq!(seen_a.len(), seen_c.len());
    assert_ne!(
        bits(&seen_a[..1]),
        bits(&seen_c[..1]),
        "first candidates equal"
    );
    assert_ne!(point_bits(&a.best), point_bits(&c.best), "bests equal");
    assert_ne!(a.best_value, c.best_value);
}

#[test]
fn candidates_stay_within_bounds_when_the_minimum_is_outside() {
    // The unconstrained minimum (7, -9, 0.3) lies outside the box, so most
    // mutants leave it and are repaired; the constrained one is the
    // corner-edge point (2, -3, 0.3).
    let bounds = Bounds(vec![(-1.0, 2.0), (-3.0, 1.0), (0.0, 0.5)]);
    let centre = [7.0, -9.0, 0.3];
    let expected = [2.0, -3.0, 0.3];
    for strategy in [Strategy::Best1Bin, Strategy::Rand1Bin] {
        let count = Cell::new(0);
        let config = DeConfig {
            strategy,
            generations: 300,
            // The minimum value, 61, is far from 0, so the relative
            // tolerance would stop the run long before 1e-6.
            tolerance: None,
            ..DeConfig::for_dim(3)
        };
        let f = checked(&bounds, &count, |x| sphere(x, &centre));
        let r = minimize(&bounds, &config, f, |_, _| {}).unwrap();
        assert!(bounds.contains(&r.best));
        assert!(distance(&r.best, &expected) < 1e-6, "{strategy:?}: {r:?}");
        assert_eq!(r.evaluations, count.get());
    }

    // The polish, started near the corner, clamps its polls to the box.
    let count = Cell::new(0);
    let start = [1.95, -2.9, 0.45];
    let f = checked(&bounds, &count, |x| sphere(x, &centre));
    let p = polish(&bounds, &start, sphere(&start, &centre), 1e-9, 10_000, f).unwrap();
    assert!(bounds.contains(&p.best));
    assert!(distance(&p.best, &expected) < 1e-6, "{p:?}");
    assert_eq!(p.evaluations, count.get());
    assert!(p.converged);
}

#[test]
fn out_of_range_components_are_redrawn_uniformly() {
    // Every member at the upper face except two whose difference points
    // further out: with F = 1 every mutated component of Best1Bin lands
    // at 1.5 and must be redrawn.
    let mut population = vec![vec![1.0; 2]; 6];
    population[1] = vec![0.5; 2];
    population[2] = vec![0.0; 2];
    let config = DeConfig {
        crossover: 1.0,
        ..DeConfig::for_dim(2)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut redrawn = Vec::new();
    for _ in 0..2000 {
        let trial = make_trial(0, 0, &population, 1.0, &config, &mut rng);
        assert!(trial.iter().all(|v| (0.0..=1.0).contains(v)), "{trial:?}");
        redrawn.extend(
            trial
                .into_iter()
                .filter(|&v| v != 1.0 && v != 0.5 && v != 0.0),
        );
    }
    // Mutants are 1 + (x_r1 - x_r2) with x in {0, 0.5, 1}: 1.5 and 2 lie
    // outside and are redrawn, not clipped to 1 or reflected.
    assert!(redrawn.len() > 500, "{}", redrawn.len());
    let mean = redrawn.iter().sum::<f64>() / redrawn.len() as f64;
    assert!((mean - 0.5).abs() < 0.05, "mean of redrawn values {mean}");
}

fn bad_config(config: &DeConfig) -> String {
    let bounds = Bounds(vec![(0.0, 1.0); 2]);
    let never = |_: &[Vec<f64>]| -> Vec<f64> { panic!("evaluated despite bad input") };
    match minimize(&bounds, config, never, |_, _| {}) {
        Err(e @ DeError::BadConfig(_)) => e.to_string(),
        other => panic!("expected BadConfig, got {other:?}"),
    }
}

fn bad_bounds(limits: Vec<(f64, f64)>) -> String {
    let never = |_: &[Vec<f64>]| -> Vec<f64> { panic!("evaluated despite bad input") };
    let bounds = Bounds(limits);
    let de = minimize(&bounds, &DeConfig::for_dim(2), never, |_, _| {});
    let polished = polish(&bounds, &[0.0, 0.0], 0.0, 1e-6, 100, never);
    assert_eq!(de.as_ref().err(), polished.as_ref().err());
    assert_eq!(
        Bounds::new(bounds.0.clone()).err(),
        de.as_ref().err().cloned()
    );
    match de {
        Err(e @ DeError::BadBounds(_)) => e.to_string(),
        other => panic!("expected BadBounds, got {other:?}"),
    }
}

#[test]
fn bad_input_is_rejected_with_a_message_naming_the_problem() {
    assert!(bad_bounds(vec![]).contains("empty"));
    let msg = bad_bounds(vec![(0.0, 1.0), (3.0, 3.0)]);
    assert!(
        msg.contains("dimension 1") && msg.contains("not below"),
        "{msg}"
    );
    let msg = bad_bounds(vec![(0.0, 1.0), (4.0, -1.0)]);
    assert!(
        msg.contains("dimension 1") && msg.contains("not below"),
        "{msg}"
    );
    let msg = bad_bounds(vec![(f64::NAN, 1.0), (0.0, 1.0)]);
    assert!(msg.contains("dimension 0") && msg.contains("NaN"), "{msg}");
    let msg = bad_bounds(vec![(0.0, 1.0), (0.0, f64::INFINITY)]);
    assert!(
        msg.contains("dimension 1") && msg.contains("not finite"),
        "{msg}"
    );

    let base = DeConfig::for_dim(2);
    let msg = bad_config(&DeConfig {
        population: 4,
        ..base.clone()
    });
    assert!(
        msg.contains("population 4") && msg.contains("minimum of 5"),
        "{msg}"
    );
    for mutation in [(0.0, 1.0), (0.9, 0.5), (0.5, 2.5), (f64::NAN, 1.0)] {
        let msg = bad_config(&DeConfig {
            mutation,
            ..base.clone()
        });
        assert!(msg.contains("mutation"), "{msg}");
    }
    for crossover in [-0.1, 1.5, f64::NAN] {
        let msg = bad_config(&DeConfig {
            crossover,
            ..base.clone()
        });
        assert!(msg.contains("crossover"), "{msg}");
    }
    for tol in [-1.0, f64::NAN, f64::INFINITY] {
        let msg = bad_config(&DeConfig {
            tolerance: Some(tol),
            ..base.clone()
        });
        assert!(msg.contains("tolerance"), "{msg}");
    }
    // The smallest valid population is accepted.
    let five = DeConfig {
        population: 5,
        generations: 3,
        ..base
    };
    assert!(five.validate().is_ok());
    assert_eq!(DeConfig::for_dim(0).population, 5);
    assert_eq!(DeConfig::for_dim(4).population, 60);

    let bounds = Bounds(vec![(0.0, 1.0); 2]);
    let never = |_: &[Vec<f64>]| -> Vec<f64> { panic!("evaluated despite bad input") };
    let err = polish(&bounds, &[0.5], 0.0, 1e-6, 100, never).unwrap_err();
    assert!(matches!(err, DeError::BadStart(_)) && err.to_string().contains("1 components"));
    let err = polish(&bounds, &[0.5, 1.5], 0.0, 1e-6, 100, never).unwrap_err();
    assert!(matches!(err, DeError::BadStart(_)) && err.to_string().contains("component 1"));
    let err = polish(&bounds, &[0.5, f64::NAN], 0.0, 1e-6, 100, never).unwrap_err();
    assert!(matches!(err, DeError::BadStart(_)) && err.to_string().contains("component 1"));
    for min_step in [0.0, -1.0, 2.0, f64::NAN] {
        let err = polish(&bounds, &[0.5, 0.5], 0.0, min_step, 100, never).unwrap_err();
        assert!(err.to_string().contains("min_step"), "{err}");
    }

    // An objective that returns the wrong number of values.
    let short = |xs: &[Vec<f64>]| vec![0.0; xs.len() - 1];
    let err = minimize(&bounds, &five, short, |_, _| {}).unwrap_err();
    assert_eq!(
        err,
        DeError::EvaluationCount {
            expected: 5,
            got: 4
        }
    );
    let err = polish(&bounds, &[0.5, 0.5], 0.0, 1e-6, 100, short).unwrap_err();
    assert_eq!(
        err,
        DeError::EvaluationCount {
            expected: 4,
            got: 3
        }
    );
}

#[test]
fn nan_values_count_as_infinity() {
    // NaN on the left 60% of the box (a simulation that fails there); the
    // minimum (1.5, -2, 0.25) lies in the valid part, near the edge.
    let bounds = Bounds(vec![(-5.0, 5.0); 3]);
    let f = |x: &[f64]| {
        if x[0] < 1.0 {
            f64::NAN
        } else {
            sphere(x, &CENTRE)
        }
    };
    let mut reported = Vec::new();
    let config = DeConfig::for_dim(3);
    let r = minimize(&bounds, &config, batch(f), |g, v| reported.push((g, v))).unwrap();
    assert!(distance(&r.best, &CENTRE) < 1e-6, "{r:?}");
    assert!(r.best_value.is_finite());
    assert_eq!(reported.len(), r.generations);
    for (i, &(generation, value)) in reported.iter().enumerate() {
        assert_eq!(generation, i + 1);
        assert!(!value.is_nan());
    }
    assert!(reported.windows(2).all(|w| w[1].1 <= w[0].1));

    // A start whose value is NaN is improved on by any finite value.
    let p = polish(&bounds, &[0.0, 0.0, 0.0], f64::NAN, 1e-9, 10_000, batch(f)).unwrap();
    assert!(distance(&p.best, &CENTRE) < 1e-6, "{p:?}");

    // Everything NaN: no panic, the value is +inf, the count still exact.
    let all_nan = DeConfig {
        generations: 5,
        ..DeConfig::for_dim(3)
    };
    let r = minimize(&bounds, &all_nan, batch(|_| f64::NAN), |_, v| {
        assert_eq!(v, f64::INFINITY)
    })
    .unwrap();
    assert_eq!(r.best_value, f64::INFINITY);
    assert!(bounds.contains(&r.best));
    assert_eq!(r.evaluations, 45 * 6);
    assert!(!r.converged);
}

#[test]
fn evaluations_progress_and_tolerance() {
    let bounds = Bounds(vec![(-5.0, 5.0); 3]);
    // The minimum value is 1, so the relative tolerance can be met.
    let f = |x: &[f64]| 1.0 + sphere(x, &CENTRE);

    // Without a tolerance every generation runs.
    let fixed = DeConfig {
        generations: 7,
        tolerance: None,
        ..DeConfig::for_dim(3)
    };
    let count = Cell::new(0);
    let calls = Cell::new(0);
    let mut reported = Vec::new();
    let r = minimize(
        &bounds,
        &fixed,
        |xs: &[Vec<f64>]| {
            calls.set(calls.get() + 1);
            assert_eq!(xs.len(), 45, "one whole generation per call");
            checked(&bounds, &count, f)(xs)
        },
        |g, v| reported.push((g, v)),
    )
    .unwrap();
    assert_eq!((r.generations, r.converged), (7, false));
    assert_eq!(r.evaluations, 45 * 8);
    assert_eq!(count.get(), 45 * 8);
    assert_eq!(calls.get(), 8);
    assert_eq!(
        reported.iter().map(|p| p.0).collect::<Vec<_>>(),
        (1..=7).collect::<Vec<_>>()
    );
    assert_eq!(reported.last().unwrap().1, r.best_value);

    // scipy's default tol = 0.01 stops the run early.
    let count = Cell::new(0);
    let config = DeConfig::for_dim(3);
    let r = minimize(&bounds, &config, checked(&bounds, &count, f), |_, _| {}).unwrap();
    eprintln!(
        "1 + sphere, tol 0.01: {} evaluations, {} generations, value {:e}",
        r.evaluations, r.generations, r.best_value
    );
    assert!(r.converged);
    assert!(r.generations < config.generations);
    assert_eq!(r.evaluations, count.get());
    assert_eq!(r.evaluations, 45 * (r.generations + 1));
    assert!(r.best_value < 1.0 + 1e-3, "{r:?}");
}

#[test]
fn polish_respects_its_budget_and_never_gets_worse() {
    let bounds = Bounds(vec![(-5.0, 5.0); 3]);
    let f = |x: &[f64]| sphere(x, &CENTRE);

    // A budget that ends in the middle of a round is met exactly.
    for budget in [0, 1, 7, 20] {
        let count = Cell::new(0);
        let start = [0.0, 0.0, 0.0];
        let p = polish(
            &bounds,
            &start,
            f(&start),
            1e-9,
            budget,
            checked(&bounds, &count, f),
        )
        .unwrap();
        assert_eq!(p.evaluations, budget);
        assert_eq!(count.get(), budget);
        assert!(!p.converged);
        assert!(p.best_value <= f(&start));
    }

    // Started at the minimum, the polish returns the start unchanged.
    let count = Cell::new(0);
    let p = polish(
        &bounds,
        &CENTRE,
        0.0,
        1e-3,
        1000,
        checked(&bounds, &count, f),
    )
    .unwrap();
    assert_eq!(p.best, CENTRE.to_vec());
    assert_eq!(p.best_value, 0.0);
    assert!(p.converged);
    // 0.1 halved to below 1e-3 takes 7 failed rounds of 6 polls.
    assert_eq!(p.evaluations, 7 * 6);
}

/// `contains`, the tests' check that every point stays in the box: one
/// component per dimension, each within its closed interval.
#[test]
fn a_box_contains_exactly_the_points_within_every_interval() {
    let bounds = Bounds(vec![(0.0, 1.0), (-2.0, 3.0)]);
    for inside in [[0.5, 0.0], [0.0, -2.0], [1.0, 3.0]] {
        assert!(bounds.contains(&inside), "{inside:?}");
    }
    for outside in [
        [-0.1, 0.0],
        [1.1, 0.0],
        [0.5, -2.1],
        [0.5, 3.1],
        [f64::NAN, 0.0],
    ] {
        assert!(!bounds.contains(&outside), "{outside:?}");
    }
    assert!(!bounds.contains(&[0.5]));
    assert!(!bounds.contains(&[0.5, 0.0, 0.0]));
}

/// The best member is the first of equal values (documented: ties, such as
/// a population of failed swings at +inf, keep the lowest index).
#[test]
fn the_best_member_is_the_first_of_equal_values() {
    assert_eq!(index_of_min(&[2.0, 1.0, 3.0, 1.0]), 1);
    assert_eq!(index_of_min(&[f64::INFINITY; 4]), 0);
    assert_eq!(index_of_min(&[3.0, 2.0, 1.0]), 2);
}

/// Best1Bin's difference vector joins two distinct members other than the
/// target, crossed component by component with probability CR (one
/// component forced): with five distinct members in one dimension, the
/// best at 0.5 and F = 0.5, a trial is 0.5 + 0.5 (x_r1 - x_r2) for
/// r1 != r2 among the four members that are not the target.
#[test]
fn a_trial_joins_two_distinct_other_members_and_crosses_with_probability_cr() {
    let population: Vec<Vec<f64>> = [0.1, 0.2, 0.3, 0.4, 0.5].iter().map(|&x| vec![x]).collect();
    let config = DeConfig {
        crossover: 1.0,
        ..DeConfig::for_dim(1)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let allowed = [0.35, 0.4, 0.45, 0.55, 0.6, 0.65];
    let mut seen = [false; 6];
    for _ in 0..500 {
        let x = make_trial(0, 4, &population, 0.5, &config, &mut rng)[0];
        let i = allowed.iter().position(|a| (a - x).abs() < 1e-12);
        seen[i.unwrap_or_else(|| panic!("trial {x}: not from two distinct others"))] = true;
    }
    assert!(seen.iter().all(|&s| s), "{seen:?}");

    // Four dimensions, every member distinct in each: a crossed component
    // moves off the target's, one that is not crossed keeps it. CR = 0
    // crosses only the forced one, CR = 0.5 about half.
    let population: Vec<Vec<f64>> = (0..6).map(|i| vec![0.1 + 0.1 * i as f64; 4]).collect();
    let changed = |crossover: f64| {
        let config = DeConfig {
            crossover,
            ..DeConfig::for_dim(4)
        };
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let trials = 1000;
        let mut moved = 0;
        for _ in 0..trials {
            let trial = make_trial(2, 5, &population, 0.5, &config, &mut rng);
            let n = trial
                .iter()
                .zip(&population[2])
                .filter(|(t, p)| t != p)
                .count();
            assert!(n >= 1, "the forced component always crosses");
            moved += n;
        }
        moved as f64 / (4 * trials) as f64
    };
    assert_eq!(changed(0.0), 0.25);
    let half = changed(0.5);
    // Forced 1/4, else crossed with probability 1/2: 1/4 + 3/4 * 1/2.
    assert!((half - 0.625).abs() < 0.03, "{half}");
}

/// scipy's rule: converged when all values are finite and their standard
/// deviation is at most `tol` times the mean's magnitude.
#[test]
fn the_population_converges_when_its_spread_is_within_tol_of_its_mean() {
    // Mean 1, standard deviation sqrt(0.02 / 3) = 0.0816.
    let values = [1.0, 1.1, 0.9];
    assert!(population_converged(&values, 0.09));
    assert!(!population_converged(&values, 0.08));
    assert!(population_converged(&[2.0; 4], 0.0));
    assert!(!population_converged(&[1.0, f64::INFINITY], 1e9));
    // The magnitude of a negative mean.
    assert!(population_converged(&[-1.0, -1.1, -0.9], 0.09));
}

/// The polish stops once its step is below `min_step`, not at it: from the
/// minimum itself, with `min_step` equal to the first step, it polls one
/// round (2 per dimension), finds nothing better, halves the step and stops,
/// converged.
#[test]
fn a_polish_whose_min_step_is_its_first_step_polls_once() {
    let bounds = Bounds(vec![(0.0, 1.0), (0.0, 1.0)]);
    let centre = [0.3, 0.8];
    let f = |xs: &[Vec<f64>]| xs.iter().map(|x| sphere(x, &centre)).collect::<Vec<f64>>();
    let start = centre;
    let p = polish(
        &bounds,
        &start,
        sphere(&start, &centre),
        POLISH_INITIAL_STEP,
        100,
        f,
    )
    .unwrap();
    assert_eq!(
        (p.evaluations, p.generations, p.converged),
        (4, 1, true),
        "{p:?}"
    );
    assert_eq!(p.best, centre);
}

/// At a bound, a step below the coordinate's resolution polls nothing
/// (1 - step rounds to 1): the step keeps halving to `min_step` without
/// evaluating, and the polish ends converged, not by its budget.
#[test]
fn a_step_below_the_resolution_halves_without_polling() {
    let bounds = Bounds(vec![(0.0, 1.0)]);
    let f = |xs: &[Vec<f64>]| xs.iter().map(|x| -x[0]).collect::<Vec<f64>>();
    let p = polish(&bounds, &[1.0], -1.0, 1e-300, 10_000, f).unwrap();
    assert!(p.converged, "{p:?}");
    assert_eq!(p.best, [1.0]);
    // One poll (1 - step) per halving from 0.1 to the resolution, 2^-53.
    assert!((45..=60).contains(&p.evaluations), "{p:?}");
    assert_eq!(p.generations, p.evaluations, "one poll per round");
}
