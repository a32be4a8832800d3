//! The error budget's reference solution (the model's error-controlled
//! Dormand-Prince 5(4) at 1e-10) agrees with the study's default tolerance
//! and with the model's fixed RK4 to their discretisation errors, with RK4
//! at a fine substep (no stepping code in common) to far less, and with
//! SciPy's independent solution of the sympy-derived equations
//! (model/tests/data, made by scripts/reference/).

use std::collections::HashMap;

use swingknee_driver::evidence::budget::REFERENCE_TOLERANCE;
use swingknee_model::{
    simulate, Damper, ExtensionStop, ForceConvention, GaitTable, HydraulicDamper, Integrator,
    MrDamper, SwingConfig,
};

/// The reference's integrator.
const REFERENCE: Integrator = Integrator::Adaptive {
    tolerance: REFERENCE_TOLERANCE,
};

/// Largest knee-angle difference between the default tolerance (1e-7) and
/// the reference, rad: 1.9e-6 rad at most over these dampers (printed).
const DEFAULT_TOLERANCE_ERROR: f64 = 1e-5;

/// Largest knee-angle difference between the model's RK4 at its default
/// 0.5 ms substep and the reference, rad: RK4's error, 1.0e-5 rad (6e-4
/// deg) at most over these dampers (printed).
const RK4_TOLERANCE: f64 = 3e-5;

/// The same with RK4 at a 20 us substep, rad: the two converge to 9.6e-9
/// rad at most (printed), so the reference is the limit RK4 approaches.
const FINE_TOLERANCE: f64 = 1e-7;

/// Largest knee-angle difference to SciPy's solution, rad (6.1e-9 reached).
const SCIPY_TOLERANCE: f64 = 1e-8;

fn table(name: &str) -> HashMap<String, Vec<f64>> {
    let path = format!("{}/../model/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut columns: HashMap<String, Vec<f64>> = HashMap::new();
    for line in lines {
        for (h, v) in header.iter().zip(line.split(',')) {
            columns
                .entry(h.clone())
                .or_default()
                .push(v.parse().unwrap());
        }
    }
    columns
}

fn worst(a: &swingknee_model::Trajectory, b: &swingknee_model::Trajectory) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| {
            assert!((x.state.t - y.state.t).abs() < 1e-12);
            (x.loads.knee_angle - y.loads.knee_angle).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn reference_agrees_with_rk4_and_with_scipy() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let initial = gait.toe_off_state();
    let dampers = [
        Damper::Mr(MrDamper::TABLE_2),
        Damper::Mr(MrDamper {
            c_o: 923.0,
            f_c: 0.0,
            f_o: -97.0,
        }),
        Damper::Hydraulic(HydraulicDamper {
            k: 4630.0,
            l_o: 0.188,
            c: 773.0,
        }),
    ];
    for damper in dampers {
        let config = SwingConfig {
            damper,
            ..SwingConfig::default()
        };
        let run = |c: &SwingConfig| simulate(c, &thigh, initial, gait.end_time(), 1e-3).unwrap();
        let exact = run(&SwingConfig {
            integrator: REFERENCE,
            ..config
        });
        let default = run(&config);
        let rk4 = SwingConfig {
            integrator: Integrator::FixedRk4,
            ..config
        };
        let rk4_fine = SwingConfig {
            max_substep: 2e-5,
            ..rk4
        };
        let (d, e, f) = (
            worst(&exact, &default),
            worst(&exact, &run(&rk4)),
            worst(&exact, &run(&rk4_fine)),
        );
        println!("{damper:?}: max |knee - Dormand-Prince 1e-10|: default tolerance {d:.2e} rad, RK4 0.5 ms {e:.2e} rad, RK4 20 us: {f:.2e} rad");
        assert!(d < DEFAULT_TOLERANCE_ERROR, "{damper:?}: {d}");
        assert!(e < RK4_TOLERANCE, "{damper:?}: {e}");
        assert!(f < FINE_TOLERANCE, "{damper:?}: {f}");
    }
    // SciPy's solve_ivp (rtol 1e-12) on the sympy-derived equations: the MR
    // damper of Table 2, with the model's default stop.
    let scipy = table("reference_mr_physical.csv");
    let config = SwingConfig {
        damper: Damper::Mr(MrDamper::TABLE_2),
        convention: ForceConvention::Physical,
        stop: ExtensionStop::default(),
        integrator: REFERENCE,
        ..SwingConfig::default()
    };
    let exact = simulate(&config, &thigh, initial, 0.386, 1e-3).unwrap();
    let mut largest: f64 = 0.0;
    for (i, s) in exact.samples.iter().enumerate() {
        assert!((scipy["t"][i] - s.state.t).abs() < 1e-12);
        largest = largest.max((s.loads.knee_angle - scipy["knee_angle_rad"][i]).abs());
    }
    println!("max |knee Dormand-Prince - SciPy| = {largest:.2e} rad");
    assert!(largest < SCIPY_TOLERANCE, "{largest}");
}
