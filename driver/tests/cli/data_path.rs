//! `--data` given a good gait file. A copy of the embedded Winter data gives
//! the embedded study's numbers up to the input-hold error: with a file the
//! driver feeds the thigh to the FMU as inputs at each 1 ms point
//! (`ThighChoice::Table`), while the embedded data uses the FMU's built-in
//! spline, and the FMU holds the accelerations over a step (3.07e-3 rad in
//! the shank, tests/test_crosscheck.py): measured 0.075 deg of max flexion,
//! 0.3 ms of swing duration, 1.5 % of the objective. A file whose normal shank
//! angle (after toe-off) is moved by 0.01 rad changes the error metrics
//! against it and, bit for bit, nothing of the swing itself, which depends
//! only on the thigh, the hip and the toe-off state.

use crate::common;

use serde_json::Value;

use common::{scratch, swingknee};

fn evaluate(name: &str, data: Option<&std::path::Path>) -> Value {
    let out = scratch(name);
    let mut args = vec!["evaluate", "--damper", "mr", "--json"];
    let data = data.map(|p| p.display().to_string());
    if let Some(d) = &data {
        args.extend(["--data", d]);
    }
    let run = swingknee(&out, &args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v: Value = serde_json::from_slice(&run.stdout).unwrap();
    v["evaluations"][0]["metrics"].clone()
}

/// Winter's CSV with `shift` rad added to shank_angle_rad (and its degrees)
/// on every row but the first (toe-off).
fn winter_with_shank_shift(shift: f64) -> String {
    let text = swingknee_model::gait_data::WINTER_SWING_CSV;
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let names: Vec<&str> = header.split(',').collect();
    let col = |n: &str| names.iter().position(|c| *c == n).unwrap();
    let (rad, deg) = (col("shank_angle_rad"), col("shank_angle_deg"));
    let mut out = vec![header.to_string()];
    for (i, line) in lines.enumerate() {
        let mut fields: Vec<String> = line.split(',').map(str::to_string).collect();
        if i > 0 && shift != 0.0 {
            let r: f64 = fields[rad].parse().unwrap();
            fields[rad] = format!("{:?}", r + shift);
            fields[deg] = format!("{:?}", (r + shift).to_degrees());
        }
        out.push(fields.join(","));
    }
    out.join("\n") + "\n"
}

#[test]
fn a_gait_file_is_used_as_given() {
    let dir = scratch("data-files");
    let copy = dir.join("winter_copy.csv");
    std::fs::write(&copy, winter_with_shank_shift(0.0)).unwrap();
    let shifted = dir.join("winter_shank_shifted.csv");
    std::fs::write(&shifted, winter_with_shank_shift(0.01)).unwrap();

    let embedded = evaluate("data-embedded", None);
    let from_file = evaluate("data-copy", Some(&copy));
    let num = |v: &Value, k: &str| v[k].as_f64().unwrap();
    for (key, bound) in [
        ("max_flexion_deg", 0.1),
        ("swing_duration_s", 1e-3),
        ("objective", 0.03 * num(&embedded, "objective")),
    ] {
        let d = (num(&from_file, key) - num(&embedded, key)).abs();
        assert!(d < bound, "{key}: file {from_file} vs embedded {embedded}");
    }

    let moved = evaluate("data-shifted", Some(&shifted));
    for swing in [
        "max_flexion_deg",
        "swing_duration_s",
        "shank_velocity_at_0_3_s_rad_s",
        "shank_velocity_at_extension_rad_s",
        "peak_stop_force_n",
    ] {
        assert_eq!(moved[swing], from_file[swing], "{swing}");
    }
    for error in ["objective", "rms_error_deg", "mean_abs_error_deg"] {
        assert_ne!(moved[error], from_file[error], "{error}");
    }
}
