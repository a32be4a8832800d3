//! The metrics `evaluate` reports, re-scored by the test from the trajectory
//! it wrote (evaluate_<damper>.csv) and Winter's normal gait: Eq. (6) and the
//! knee errors integrated here (trapezoids over the 1 ms samples of the
//! 0 .. 0.344 s window), the shank velocity at 0.3 s read off its sample, and
//! the peak flexion against the largest sampled knee angle (the reported one
//! is tracked on every RK4 substep, so it may only be a little larger).

use crate::common;

use serde_json::Value;
use swingknee_model::GaitTable;

use common::{scratch, swingknee};

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

/// Trapezoidal integral of `f` over samples at `t` within 0 .. `end`
/// (`end` on the grid).
fn integral(t: &[f64], f: &[f64], end: f64) -> f64 {
    (1..t.len())
        .take_while(|&i| t[i] <= end + 1e-12)
        .map(|i| 0.5 * (f[i] + f[i - 1]) * (t[i] - t[i - 1]))
        .sum()
}

#[test]
fn reported_metrics_are_those_of_the_written_trajectory() {
    let out = scratch("rescore");
    let run = swingknee(&out, &["evaluate", "--damper", "both", "--json"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v: Value = serde_json::from_slice(&run.stdout).unwrap();
    let normal = GaitTable::winter().normal().unwrap();
    let window = 0.344;
    for e in v["evaluations"].as_array().unwrap() {
        let damper = e["damper"].as_str().unwrap();
        let m = &e["metrics"];
        let num = |k: &str| m[k].as_f64().unwrap();
        let csv = std::fs::read_to_string(out.join(format!("evaluate_{damper}.csv"))).unwrap();
        let t = column(&csv, "time_s");
        let knee = column(&csv, "knee_angle_rad");
        let shank = column(&csv, "shank_angle_rad");
        let omega = column(&csv, "shank_angular_velocity_rad_s");
        let shank_error: Vec<f64> = t
            .iter()
            .zip(&shank)
            .map(|(&t, s)| (s - normal.shank(t)[0]).powi(2))
            .collect();
        let knee_error: Vec<f64> = t
            .iter()
            .zip(&knee)
            .map(|(&t, k)| k - normal.knee(t)[0])
            .collect();
        let squares: Vec<f64> = knee_error.iter().map(|e| e * e).collect();
        let absolute: Vec<f64> = knee_error.iter().map(|e| e.abs()).collect();
        let objective = integral(&t, &shank_error, window);
        let rms = (integral(&t, &squares, window) / window)
            .sqrt()
            .to_degrees();
        let mean_abs = (integral(&t, &absolute, window) / window).to_degrees();
        println!(
            "{damper}: objective {objective:e} vs {}, rms {rms} vs {} deg",
            num("objective"),
            num("rms_error_deg")
        );
        for (name, ours, reported) in [
            ("objective", objective, num("objective")),
            ("rms_error_deg", rms, num("rms_error_deg")),
            ("mean_abs_error_deg", mean_abs, num("mean_abs_error_deg")),
        ] {
            // The CSV holds the samples with 17 significant digits: measured
            // agreement to 6e-16 relative.
            assert!(
                (ours - reported).abs() <= 5e-15 * reported.abs(),
                "{damper} {name}: {ours} vs {reported}"
            );
        }
        let i = t.iter().position(|&x| (x - 0.3).abs() < 1e-9).unwrap();
        assert!(
            (omega[i] - num("shank_velocity_at_0_3_s_rad_s")).abs() < 1e-12,
            "{damper}"
        );
        let sampled = knee.iter().fold(f64::MIN, |a, &b| a.max(b)).to_degrees();
        let peak = num("max_flexion_deg");
        assert!(
            peak >= sampled - 1e-12 && peak - sampled < 0.05,
            "{damper}: {peak} vs {sampled}"
        );
    }
}
