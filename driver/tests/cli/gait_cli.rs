//! `swingknee gait FILE` and `--data TRIAL` on Winter's raw markers, and the
//! one-line refusals of unusable trials.

use crate::common;

use std::path::{Path, PathBuf};

use common::{scratch, swingknee};

fn raw_markers() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../gait/data/winter_raw_markers.csv"
    ))
}

/// Writes Winter's raw markers, edited line by line, to `dir/name`.
fn edited(dir: &Path, name: &str, edit: impl Fn(usize, &str) -> Option<String>) -> String {
    let text = std::fs::read_to_string(raw_markers()).unwrap();
    let out: Vec<String> = text
        .lines()
        .enumerate()
        .filter_map(|(i, l)| edit(i, l))
        .collect();
    let path = dir.join(name);
    std::fs::write(&path, out.join("\n") + "\n").unwrap();
    path.display().to_string()
}

fn stderr_line(out: &std::process::Output) -> String {
    assert!(
        !out.status.success(),
        "expected a failure: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.trim().lines().count(), 1, "not one line: {err}");
    err
}

#[test]
fn gait_reports_the_trial_and_writes_the_swings() {
    let dir = scratch("gait-report");
    let raw = raw_markers();
    let out = swingknee(&dir, &["--json", "gait", raw.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["toe_off_frames"], serde_json::json!([1, 70]));
    assert_eq!(v["heel_contact_frames"], serde_json::json!([28, 97]));
    assert_eq!(v["markers"]["knee"], "knee");
    assert_eq!(v["swings"].as_array().unwrap().len(), 2);
    for f in [
        "gait_swing_1.csv",
        "gait_swing_2.csv",
        "gait_markers.csv",
        "gait_signals.png",
        "gait_signals.svg",
        "gait.json",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    // The swing file is a gait file: --data takes it like any other, and
    // gives the same result as the trial with --swing 2.
    let swing = dir.join("gait_swing_2.csv");
    let via_file = swingknee(
        &dir,
        &[
            "--json",
            "--data",
            swing.to_str().unwrap(),
            "evaluate",
            "--damper",
            "mr",
        ],
    );
    let via_trial = swingknee(
        &dir,
        &[
            "--json",
            "--data",
            raw.to_str().unwrap(),
            "--swing",
            "2",
            "evaluate",
            "--damper",
            "mr",
        ],
    );
    assert!(
        via_file.status.success(),
        "{}",
        String::from_utf8_lossy(&via_file.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&via_file.stdout),
        String::from_utf8_lossy(&via_trial.stdout)
    );
    // The human report names the cutoff's origin and each swing's duration.
    let text = swingknee(&dir, &["gait", raw.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("cutoff: 6.5 Hz (Winter's residual analysis"),
        "{text}"
    );
    assert!(text.contains("swing 2: frames 70 to 97, 0.386 s"), "{text}");
}

#[test]
fn unusable_trials_are_refused_in_one_line() {
    let dir = scratch("gait-bad");
    let raw = raw_markers().display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["--markers".into(), "knee=RKNE".into(), "gait".into(), raw.clone()],
            "marker knee (RKNE) is not in the trial",
        ),
        (
            vec!["gait".into(), edited(&dir, "gap.csv", |i, l| {
                Some(if (40..=42).contains(&i) {
                    // Blank the knee's x (column 7) on frames 40 to 42.
                    let mut f: Vec<&str> = l.split(',').collect();
                    f[6] = "";
                    f.join(",")
                } else {
                    l.to_string()
                })
            })],
            "marker knee (knee) has a gap of 3 frame(s) from frame 40 to 42",
        ),
        (
            vec!["gait".into(), edited(&dir, "short.csv", |i, l| (i <= 20).then(|| l.to_string()))],
            "no complete swing",
        ),
        (
            vec!["--cutoff".into(), "20".into(), "gait".into(), raw.clone()],
            "a 20.00 Hz cutoff needs a sampling rate of at least 80.0 Hz but the trial has 69.95 Hz",
        ),
        (
            vec!["--rate".into(), "20".into(), "--cutoff".into(), "6".into(), "gait".into(), raw.clone()],
            "give a lower --cutoff or record at a higher rate",
        ),
        (
            vec!["--swing".into(), "3".into(), "--data".into(), raw.clone(), "evaluate".into()],
            "--swing 3: the trial has 2 complete swing(s)",
        ),
        (
            vec!["--swing".into(), "all".into(), "--data".into(), raw.clone(), "evaluate".into()],
            "--swing all works with fit",
        ),
        (
            vec!["gait".into(), edited(&dir, "nounits.csv", |i, l| {
                Some(if i == 0 { l.replace("_cm", "") } else { l.to_string() })
            })],
            "pass --units mm|cm|m",
        ),
    ];
    for (args, expect) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = swingknee(&dir, &args);
        let err = stderr_line(&out);
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}
