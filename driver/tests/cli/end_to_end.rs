//! The command line on the packaged FMU: fits reach documented objectives,
//! reproducibly; robustness on a coarse grid.

use crate::common;

use common::{scratch, swingknee};
use serde_json::Value;

/// Objectives (rad^2 s) that `fit --seed 1 --budget 2000` must reach or beat,
/// set a little above what it reached when this test was written (MR 2.70e-5,
/// hydraulic 7.51e-3; docs/study.md has the full-budget fits).
const MR_OBJECTIVE: f64 = 3.0e-5;
const HYDRAULIC_OBJECTIVE: f64 = 8.0e-3;

fn fit(damper: &str) -> Value {
    let out = scratch(&format!("fit-{damper}"));
    let run = swingknee(
        &out,
        &[
            "fit", "--damper", damper, "--seed", "1", "--budget", "2000", "--json",
        ],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(out.join("fit.json").exists() && out.join("fit_knee.png").exists());
    let mut v: Value = serde_json::from_slice(&run.stdout).unwrap();
    // Everything but the wall time must repeat bit for bit.
    v["fits"][0].as_object_mut().unwrap().remove("seconds");
    v
}

#[test]
fn fits_reach_their_objectives_reproducibly() {
    for (damper, limit) in [("mr", MR_OBJECTIVE), ("hydraulic", HYDRAULIC_OBJECTIVE)] {
        let first = fit(damper);
        let again = fit(damper);
        assert_eq!(first, again, "{damper}: two runs with seed 1 differ");
        let f = &first["fits"][0];
        let objective = f["metrics"]["objective"].as_f64().unwrap();
        println!(
            "{damper}: objective {objective:.4e}, parameters {}",
            f["parameters"]
        );
        assert!(
            objective <= limit,
            "{damper}: objective {objective} > {limit}"
        );
        for key in [
            "max_flexion_deg",
            "swing_duration_s",
            "shank_velocity_at_0_3_s_rad_s",
            "rms_error_deg",
            "mean_abs_error_deg",
        ] {
            assert!(f["metrics"][key].is_number(), "{key} missing");
        }
        assert_eq!(f["seed"], 1);
        assert!(f["evaluations"].as_u64().unwrap() <= 2001);
    }
}

#[test]
fn robustness_on_a_coarse_grid() {
    let out = scratch("robustness");
    let run = swingknee(
        &out,
        &[
            "robustness",
            "--damper",
            "mr",
            "--mr",
            "c_o=923.4,f_c=0,f_o=-97.04",
            "--amplitudes",
            "0.8:1.0:0.1",
            "--frequencies",
            "0.9:1.1:0.1",
            "--json",
        ],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v: Value = serde_json::from_slice(&run.stdout).unwrap();
    let grid = &v["grids"][0];
    let cells = grid["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 9);
    for c in cells {
        let f = c["frequency_scale"].as_f64().unwrap();
        // The scaled gait's heel contact.
        assert!((c["heel_contact_s"].as_f64().unwrap() - 0.3861 / f).abs() < 1e-9);
        let m = &c["metrics"];
        let acceptable = c["acceptable"].as_bool().unwrap();
        // The verdict follows the documented rule.
        let flex = m["max_flexion_deg"].as_f64().unwrap();
        let by_rule = m["swing_duration_s"]
            .as_f64()
            .is_some_and(|t| t <= 0.3861 / f)
            && (45.0..=75.0).contains(&flex)
            && m["shank_velocity_at_extension_rad_s"]
                .as_f64()
                .is_some_and(|v| v.abs() <= 6.0);
        assert_eq!(acceptable, by_rule, "{c}");
    }
    // Slower thigh motion takes longer to reach full extension.
    let duration = |a: f64, f: f64| {
        cells
            .iter()
            .find(|c| {
                (c["amplitude_scale"].as_f64().unwrap() - a).abs() < 1e-9
                    && (c["frequency_scale"].as_f64().unwrap() - f).abs() < 1e-9
            })
            .unwrap()["metrics"]["swing_duration_s"]
            .as_f64()
            .unwrap()
    };
    assert!(duration(1.0, 0.9) > duration(1.0, 1.1));
    for key in ["rms", "flexion", "duration", "knee"] {
        assert!(
            out.join(format!("robustness_mr_{key}.png")).exists(),
            "{key}"
        );
    }
}
