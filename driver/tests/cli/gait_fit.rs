//! The MR fit on swings derived from Winter's raw markers against the fit on
//! Winter's own processed swings (Tables A.2-A.4), and the spread across the
//! trial's two strides. The figures go into docs/own-data.md.
//!
//! Why the limits differ: swing 2 (frames 70-97) lies inside the record, so
//! the pipeline reproduces Winter's inputs to the tables' rounding (see
//! gait/tests/winter.rs) and the fit moves only by what the 0.5 Hz higher
//! residual-analysis cutoff lets through: a few percent. Swing 1 starts at the
//! record's first frame, where the pipeline's shank velocity at toe-off is
//! 0.82 rad/s off Winter's (he had data beyond the table's first frame), and
//! the fit, which depends most on that initial state, moves much more.

use crate::common;

use std::path::PathBuf;

use common::{scratch, swingknee};
use serde_json::Value;

/// A fast but converged DE: on the embedded Winter swing it lands within 1 %
/// of docs/study.md's fit with 200 generations of 45 (checked below).
const DE: [&str; 6] = [
    "--damper",
    "mr",
    "--population",
    "20",
    "--generations",
    "30",
];

fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../gait/data")).join(name)
}

/// [c_o, f_c, f_o] of each fit in the JSON.
fn parameters(v: &Value) -> Vec<[f64; 3]> {
    let fits: Vec<&Value> = match v.get("swings") {
        Some(s) => s
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|s| s["fits"].as_array().unwrap())
            .collect(),
        None => v["fits"].as_array().unwrap().iter().collect(),
    };
    fits.iter()
        .map(|f| ["c_o", "f_c", "f_o"].map(|n| f["parameters"][n].as_f64().unwrap()))
        .collect()
}

fn fit(dir: &std::path::Path, extra: &[&str]) -> Value {
    let mut args = vec!["--json"];
    args.extend_from_slice(extra);
    args.push("fit");
    args.extend_from_slice(&DE);
    let out = swingknee(dir, &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn fits_on_raw_marker_swings_land_near_fits_on_winters_swings() {
    let dir = scratch("gait-fit");
    // Winter's processed swing 2: rows 70-97 of his filtered record.
    let text = std::fs::read_to_string(data("winter_gait.csv")).unwrap();
    // Plain comma-separated numbers and labels, no quoting.
    let mut lines = text.lines();
    let h: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| h.iter().position(|x| *x == n).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let mut swing2 = String::from(
        "time_from_toe_off_s,thigh_angle_rad,hip_ax_m_s2,hip_ay_m_s2,shank_angle_rad,shank_omega_rad_s\n",
    );
    for (i, r) in rows[69..97].iter().enumerate() {
        swing2 += &format!(
            "{},{},{},{},{},{}\n",
            i as f64 * 0.0143,
            r[col("thigh_angle_rad")],
            r[col("hip_ax_m_s2")],
            r[col("hip_ay_m_s2")],
            r[col("shank_angle_rad")],
            r[col("shank_omega_rad_s")]
        );
    }
    let swing2_path = dir.join("winter_swing_2.csv");
    std::fs::write(&swing2_path, swing2).unwrap();

    let winter1 = parameters(&fit(&dir, &[]))[0];
    let winter2 = parameters(&fit(&dir, &["--data", swing2_path.to_str().unwrap()]))[0];
    let raw = data("winter_raw_markers.csv");
    let all = fit(&dir, &["--data", raw.to_str().unwrap(), "--swing", "all"]);
    let raw_fits = parameters(&all);
    let (raw1, raw2) = (raw_fits[0], raw_fits[1]);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    println!("MR fit [c_o N s/m, f_c N, f_o N]:");
    println!("  swing 1: Winter's {winter1:.2?}, from raw markers {raw1:.2?}");
    println!("  swing 2: Winter's {winter2:.2?}, from raw markers {raw2:.2?}");
    println!(
        "  swing 2 differences: c_o {:.1} %, f_o {:.1} %; swing 1: c_o {:.1} %, f_o {:.1} %",
        100.0 * rel(raw2[0], winter2[0]),
        100.0 * rel(raw2[2], winter2[2]),
        100.0 * rel(raw1[0], winter1[0]),
        100.0 * rel(raw1[2], winter1[2])
    );
    for s in all["spread"].as_array().unwrap() {
        println!(
            "  spread of {} across the two raw swings: mean {:.2}, sd {:.2}",
            s["parameter"],
            s["mean"].as_f64().unwrap(),
            s["sd"].as_f64().unwrap()
        );
    }
    // docs/study.md's MR fit (seed 1, 200 generations of 45) on the same
    // embedded swing: c_o = 923.421642, f_o = -97.043426.
    let (study_c_o, study_f_o) = (923.421642, -97.043426);
    println!(
        "  embedded swing vs docs/study.md's fit: c_o {:.2} %, f_o {:.2} %; Winter's two strides differ in c_o by {:.1} %",
        100.0 * rel(winter1[0], study_c_o),
        100.0 * rel(winter1[2], study_f_o),
        100.0 * rel(winter2[0], winter1[0])
    );
    assert!(rel(winter1[0], study_c_o) < 0.01 && rel(winter1[2], study_f_o) < 0.01);
    // Swing 2 (inside the record): within 10 % in c_o and f_o (reached: ~5 %).
    assert!(rel(raw2[0], winter2[0]) < 0.1 && rel(raw2[2], winter2[2]) < 0.1);
    // Swing 1 (starts at the record's first frame): the edge moves c_o by
    // about 40 % and f_o by about half; the limit says only that it stays
    // within the range of Winter's two strides' own differences times three.
    let stride = rel(winter2[0], winter1[0]);
    assert!(
        rel(raw1[0], winter1[0]) < 3.0 * stride,
        "{raw1:?} vs {winter1:?}"
    );
    // f_c goes to its lower bound in every fit (friction is not identifiable
    // from these swings once c_o and f_o are free).
    for p in [winter1, winter2, raw1, raw2] {
        assert!(p[1] < 1.0, "{p:?}");
    }
}
