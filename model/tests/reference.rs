//! Agreement with an independent implementation: SciPy's CubicSpline and a
//! sympy-derived equation of motion integrated by solve_ivp at rtol 1e-12
//! (scripts/reference/, data in tests/data/).

mod common;

use common::table;
use swingknee_model::{
    normal_metrics, simulate, winter_harmonic, Damper, ForceConvention, GaitTable, HydraulicDamper,
    MrDamper, SwingConfig, ThighMotion,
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
    for (name, damper, convention) in cases {
        let reference = table(&format!("reference_{name}.csv"));
        let config = SwingConfig {
            damper,
            convention,
            ..SwingConfig::default()
        };
        let ours = simulate(&config, &thigh, gait.toe_off_state(), 0.386, 1e-3).unwrap();
        let mut worst: f64 = 0.0;
        for (i, s) in ours.samples.iter().enumerate() {
            assert!((reference["t"][i] - s.t).abs() < 1e-12);
            worst = worst.max((s.knee_angle - reference["knee_angle_rad"][i]).abs());
            assert!(
                (s.damper_length - reference["damper_length_m"][i]).abs() < 1e-5,
                "{name} x at {}",
                s.t
            );
            let stop = reference["stop_force_N"][i];
            assert!(
                (s.stop_force - stop).abs() < 1e-2 * (1.0 + stop),
                "{name} stop at {}",
                s.t
            );
        }
        println!(
            "{name}: max |knee angle - reference| = {:.2e} deg",
            worst.to_degrees()
        );
        assert!(worst.to_degrees() < 0.01, "{name}: {worst} rad");
    }
}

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
