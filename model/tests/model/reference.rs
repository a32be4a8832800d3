//! Agreement with an independent implementation: SciPy's CubicSpline and a
//! sympy-derived equation of motion integrated by solve_ivp at rtol 1e-12
//! (scripts/reference/, data in tests/data/).

use crate::common;

use common::table;
use swingknee_model::{
    normal_metrics, simulate, winter_harmonic, Damper, ForceConvention, GaitTable, HydraulicDamper,
    Integrator, MrDamper, SwingConfig, ThighMotion,
};

#[test]
fn splines_match_scipy_cubicspline() {
    let reference = table("scipy_spline.csv");
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let normal = gait.normal().unwrap();
    for (i, &t) in reference["t"].iter().enumerate() {
        let u = thigh.at(t);
        let close = |ours: f64, column: &str| {
            let theirs = reference[column][i];
            assert!(
                (ours - theirs).abs() <= 1e-9 * (1.0 + theirs.abs()),
                "{column} at t = {t}: {ours} vs {theirs}"
            );
        };
        close(u.angle, "thigh_angle_rad");
        close(u.angular_velocity, "thigh_angle_rad_d1");
        close(u.angular_acceleration, "thigh_angle_rad_d2");
        close(u.hip_acceleration_x, "hip_ax_m_s2");
        close(u.hip_acceleration_y, "hip_ay_m_s2");
        // Knee flexion: spline of thigh - shank (scipy splined the rounded column).
        assert!(
            (normal.knee(t)[0] - reference["knee_flex_rad"][i]).abs() < 2e-6,
            "knee at {t}"
        );
        close(normal.shank(t)[0], "shank_angle_rad");
        close(normal.shank(t)[1], "shank_angle_rad_d1");
    }
}

#[test]
fn trajectories_match_the_independent_solver() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let cases = [
        ("none", Damper::None, ForceConvention::Physical),
        (
            "mr_physical",
            Damper::Mr(MrDamper::TABLE_2),
            ForceConvention::Physical,
        ),
        (
            "mr_literal",
            Damper::Mr(MrDamper::TABLE_2),
            ForceConvention::PaperLiteral,
        ),
        (
            "hydraulic",
            Damper::Hydraulic(HydraulicDamper::TABLE_2),
            ForceConvention::Physical,
        ),
    ];
    for ((name, damper, convention), (integrator, bounds)) in
        cases.into_iter().flat_map(|c| INTEGRATORS.map(|i| (c, i)))
    {
        let reference = table(&format!("reference_{name}.csv"));
        let config = SwingConfig {
            damper,
            convention,
            integrator,
            ..SwingConfig::default()
        };
        let ours = simulate(&config, &thigh, gait.toe_off_state(), 0.386, 1e-3).unwrap();
        // The largest |ours - reference| of each column.
        let mut worst = [0.0f64; 5];
        for (i, s) in ours.samples.iter().enumerate() {
            assert!((reference["t"][i] - s.state.t).abs() < 1e-12);
            let pairs = [
                (s.loads.knee_angle, "knee_angle_rad"),
                (s.loads.damper_length, "damper_length_m"),
                (s.loads.damper_velocity, "damper_velocity_m_s"),
                (s.loads.damper_force, "damper_tension_N"),
                (s.loads.stop_force, "stop_force_N"),
            ];
            for (w, (ours, column)) in worst.iter_mut().zip(pairs) {
                *w = w.max((ours - reference[column][i]).abs());
            }
        }
        println!(
            "{name}, {integrator:?}: max |ours - reference|: knee angle {:.2e} rad, damper length {:.2e} m, velocity {:.2e} m/s, force {:.2e} N, stop force {:.2e} N",
            worst[0], worst[1], worst[2], worst[3], worst[4]
        );
        // Within about 10x of what the code achieves (docs/reliability.md).
        let [knee, length, velocity, force, stop] = worst;
        let what = format!("{name}, {integrator:?}");
        assert!(knee < bounds.0, "{what}: knee angle {knee} rad");
        assert!(length < bounds.1, "{what}: damper length {length} m");
        assert!(
            velocity < bounds.2,
            "{what}: damper velocity {velocity} m/s"
        );
        assert!(force < bounds.3, "{what}: damper force {force} N");
        assert!(stop < bounds.4, "{what}: stop force {stop} N");
    }
}

/// Bounds on |ours - reference| over the four cases: knee angle (rad),
/// damper length (m), velocity (m/s), force (N), stop force (N).
type Bounds = (f64, f64, f64, f64, f64);

/// Each integrator at its default with its bounds. Fixed RK4 at 0.5 ms,
/// measured worst (MR, physical): 1.04e-5 rad, 5.2e-7 m, 8.5e-6 m/s,
/// 1.44e-3 N of about 196 N, 7.2e-2 N. Adaptive at its default 1e-7,
/// measured worst (MR, physical): 1.86e-6 rad, 9.1e-8 m, 1.02e-5 m/s,
/// 1.74e-3 N, 0.168 N.
const INTEGRATORS: [(Integrator, Bounds); 2] = [
    (Integrator::FixedRk4, (1e-4, 5e-6, 1e-4, 1.5e-2, 0.75)),
    (
        Integrator::Adaptive {
            tolerance: swingknee_model::DEFAULT_TOLERANCE,
        },
        (2e-5, 1e-6, 1e-4, 2e-2, 2.0),
    ),
];

#[test]
fn harmonic_fit_matches_numpy_lstsq() {
    let reference = table("harmonic_fit.csv");
    let fit = winter_harmonic(&GaitTable::winter()).unwrap().fit;
    for (ours, column) in [
        (fit.w, "w"),
        (fit.p1, "p1"),
        (fit.p2, "p2"),
        (fit.p3, "p3"),
        (fit.rms_residual, "rms_rad"),
    ] {
        assert!(
            (ours - reference[column][0]).abs() < 1e-10,
            "{column}: {ours} vs {}",
            reference[column][0]
        );
    }
}

#[test]
fn normal_trajectory_has_the_papers_figures() {
    let m = normal_metrics(&GaitTable::winter().normal().unwrap());
    let duration = m.swing_duration.unwrap();
    println!(
        "normal: max flexion {:.3} deg, full extension at {duration:.4} s, shank velocity at 0.3 s {:.3} rad/s",
        m.max_flexion.to_degrees(),
        m.shank_velocity_at_0_3_s
    );
    assert!((m.max_flexion.to_degrees() - 60.56).abs() <= 0.05);
    assert!((duration - 0.344).abs() <= 0.002);
    assert!((m.shank_velocity_at_0_3_s - 3.887).abs() <= 0.03);
    // And the independent SciPy computation of the same figures.
    let r = table("normal_metrics.csv");
    assert!((m.max_flexion.to_degrees() - r["max_flexion_deg"][0]).abs() < 1e-3);
    assert!((duration - r["t_full_extension_s"][0]).abs() < 1e-6);
    assert!((m.shank_velocity_at_0_3_s - r["shank_velocity_at_0_3_s"][0]).abs() < 1e-9);
}
