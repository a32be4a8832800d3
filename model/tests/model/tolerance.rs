//! The adaptive integrator's default tolerance is enough: on every parameter
//! set of the study (the paper's Table 2 dampers, the fitted optima, a stiff
//! damper) the knee angle is within 0.01 deg of a run at tolerance 1e-12
//! over Winter's swing and after it (to 0.386 s, the stop's impact and
//! rebound included), at the study's 1 ms communication step.

use swingknee_model::{
    simulate_with_work, Damper, GaitTable, HydraulicDamper, Integrator, MrDamper, SwingConfig,
    Trajectory, DEFAULT_TOLERANCE,
};

/// The parameter sets: name and damper.
fn sets() -> [(&'static str, Damper); 6] {
    let mr = |c_o, f_c, f_o| Damper::Mr(MrDamper { c_o, f_c, f_o });
    let hydraulic = |k, l_o, c| Damper::Hydraulic(HydraulicDamper { k, l_o, c });
    [
        ("MR, Table 2", Damper::Mr(MrDamper::TABLE_2)),
        (
            "hydraulic, Table 2",
            Damper::Hydraulic(HydraulicDamper::TABLE_2),
        ),
        ("MR, fitted (study)", mr(923.4, 0.0, -97.04)),
        (
            "hydraulic, fitted within Table 1 (study)",
            hydraulic(1500.0, 0.208, 50.0),
        ),
        (
            "hydraulic, fitted unbound (study)",
            hydraulic(4631.0, 0.188, 773.2),
        ),
        ("MR, stiff (c_o = 1e5, f_c = 1e3)", mr(1e5, 1e3, -150.0)),
    ]
}

fn run(damper: Damper, tolerance: f64) -> (Trajectory, u64) {
    let gait = GaitTable::winter();
    let config = SwingConfig {
        damper,
        integrator: Integrator::Adaptive { tolerance },
        ..SwingConfig::default()
    };
    let (t, work) = simulate_with_work(
        &config,
        &gait.thigh().unwrap(),
        gait.toe_off_state(),
        0.386,
        1e-3,
    )
    .unwrap();
    (t, work.evaluations)
}

#[test]
fn the_default_tolerance_keeps_the_knee_within_a_hundredth_of_a_degree() {
    for (name, damper) in sets() {
        let reference = run(damper, 1e-12).0;
        let mut line = format!("{name}:");
        for tolerance in [1e-5, 1e-6, 1e-7, 1e-8] {
            let (t, evaluations) = run(damper, tolerance);
            let error = t.max_knee_difference(&reference).to_degrees();
            line += &format!(" tol {tolerance:e} {error:.2e} deg ({evaluations} evaluations);");
            if tolerance == DEFAULT_TOLERANCE {
                assert!(error < 0.01, "{name}: {error} deg at the default tolerance");
            }
        }
        println!("{line}");
    }
    assert!([1e-5, 1e-6, 1e-7, 1e-8].contains(&DEFAULT_TOLERANCE));
}
