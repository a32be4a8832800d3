//! The String parameter `gait_file`: a user's swing CSV in place of the
//! resources' Winter data, for both models. Winter's own file gives the
//! built-in swing bit for bit; another gait gives the model's swing on that
//! gait; a bad file is refused when it is set, in one line naming it; a
//! saved FMU state is refused once the file has changed.

use crate::common;

use std::ffi::{c_char, CStr, CString};
use std::path::PathBuf;

use common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_model::{simulate, GaitTable, SwingConfig};

const WINTER: &str = include_str!("../../../model/data/winter_swing.csv");

/// `text` written to a file of its own in the temporary folder.
fn file(name: &str, text: &str) -> PathBuf {
    let path =
        std::env::temp_dir().join(format!("swingknee-gait-file-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// Winter's CSV with the thigh angle scaled by `factor` (another gait).
fn scaled_winter(factor: f64) -> String {
    let mut lines = WINTER.lines();
    let header = lines.next().unwrap();
    let column = header
        .split(',')
        .position(|h| h == "thigh_angle_rad")
        .unwrap();
    let mut out = vec![header.to_owned()];
    for line in lines {
        let mut fields: Vec<String> = line.split(',').map(str::to_owned).collect();
        let v: f64 = fields[column].parse().unwrap();
        fields[column] = (v * factor).to_string();
        out.push(fields.join(","));
    }
    out.join("\n") + "\n"
}

fn set_text(fmu: &Fmu, value: &str) -> fmi2Status {
    let text = CString::new(value).unwrap();
    let (vr, p) = (0u32, text.as_ptr());
    // SAFETY: one reference, one NUL-terminated text.
    unsafe { fmi2SetString(fmu.0, &vr, 1, &p) }
}

fn get_text(fmu: &Fmu) -> String {
    let vr = 0u32;
    let mut p: *const c_char = std::ptr::null();
    // SAFETY: one reference, one out-pointer; the text is copied at once.
    unsafe {
        assert_eq!(fmi2GetString(fmu.0, &vr, 1, &mut p), OK);
        CStr::from_ptr(p).to_str().unwrap().to_owned()
    }
}

/// The knee angle after each of 344 steps of 1 ms on thigh_source = 2.
fn knee_run(gait_file: Option<&str>) -> Vec<f64> {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    if let Some(path) = gait_file {
        assert_eq!(set_text(&fmu, path), OK, "{:?}", log_since(0));
    }
    fmu.init(None);
    (0..344)
        .map(|k| {
            assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
            fmu.get_real("knee_angle").1
        })
        .collect()
}

#[test]
fn winters_own_file_gives_the_built_in_swing_bit_for_bit() {
    let path = file("winter.csv", WINTER);
    let path = path.to_str().unwrap();
    assert_eq!(knee_run(Some(path)), knee_run(None));
    // A file: URI names the same file.
    let uri = url::Url::from_file_path(path).unwrap();
    assert_eq!(knee_run(Some(uri.as_str())), knee_run(None));
}

#[test]
fn another_gait_drives_the_built_in_source_as_the_model_does() {
    let text = scaled_winter(0.9);
    let path = file("scaled.csv", &text);
    let knee = knee_run(Some(path.to_str().unwrap()));
    let gait = GaitTable::from_csv(&text).unwrap();
    let model = simulate(
        &SwingConfig::default(),
        &gait.thigh().unwrap(),
        GaitTable::winter().toe_off_state(),
        0.344,
        1e-3,
    )
    .unwrap();
    for (i, k) in knee.iter().enumerate() {
        assert!(
            (k - model.samples[i + 1].loads.knee_angle).abs() < 1e-12,
            "step {i}"
        );
    }
    let winter = knee_run(None);
    assert!(
        (knee[200] - winter[200]).abs() > 1e-3,
        "the file changed nothing"
    );
}

#[test]
fn gait_source_outputs_the_files_motion() {
    let text = scaled_winter(0.9);
    let path = file("gait-source.csv", &text);
    let run = |gait_file: Option<&str>| {
        let fmu = Fmu::of(swingknee_fmu::gaitsource::guid(), true);
        if let Some(p) = gait_file {
            assert_eq!(set_text(&fmu, p), OK, "{:?}", log_since(0));
        }
        fmu.init(None);
        assert_eq!(fmu.step(0.0, 0.1), OK);
        let vr = swingknee_fmu::gaitsource::variables::vr("thigh_angle");
        let mut v = f64::NAN;
        // SAFETY: one reference, one value.
        assert_eq!(unsafe { fmi2GetReal(fmu.0, &vr, 1, &mut v) }, OK);
        v
    };
    let (theirs, winter) = (run(Some(path.to_str().unwrap())), run(None));
    let expected = GaitTable::from_csv(&text).unwrap().thigh().unwrap();
    use swingknee_model::ThighMotion;
    assert_eq!(theirs, expected.at(0.1).angle);
    assert!((theirs - winter).abs() > 1e-3);
}

#[test]
fn bad_files_are_refused_when_set_in_one_line() {
    let fmu = Fmu::new(true);
    let missing = std::env::temp_dir().join("swingknee-no-such-gait.csv");
    let no_column = file("no-column.csv", "time_from_toe_off_s,x\n0,1\n");
    let cases = [
        (missing.to_str().unwrap().to_owned(), "cannot read"),
        (no_column.to_str().unwrap().to_owned(), "missing column"),
        ("http://example.com/gait.csv".to_owned(), "cannot read"),
    ];
    for (value, words) in cases {
        // Each refusal ends the instance (fmi2Error): a fresh one each time.
        let fmu = Fmu::new(true);
        log_clear();
        assert_eq!(set_text(&fmu, &value), ERROR);
        let log = log_since(0);
        assert_eq!(log.len(), 1, "{log:?}");
        let message = &log[0].1;
        assert!(
            message.contains(&format!("gait_file = {value:?}")) && message.contains(words),
            "{message}"
        );
        assert_eq!(get_text(&fmu), "", "a refused file is not kept");
    }
    // A text that is not UTF-8 is refused by fmi2SetString itself.
    let bytes = [0xffu8, 0xfe, 0];
    let (vr, p) = (0u32, bytes.as_ptr() as *const c_char);
    log_clear();
    // SAFETY: one reference, one NUL-terminated byte string.
    assert_eq!(unsafe { fmi2SetString(fmu.0, &vr, 1, &p) }, ERROR);
    assert!(log_since(0)[0].1.contains("value[0] is not UTF-8"));
}

#[test]
fn the_path_reads_back_and_a_changed_file_refuses_a_saved_state() {
    let path = file("state.csv", WINTER);
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    assert_eq!(set_text(&fmu, path.to_str().unwrap()), OK);
    fmu.init(None);
    assert_eq!(get_text(&fmu), path.to_str().unwrap());
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    let bytes = fmu.serialize_state();
    let size = bytes.len();
    // SAFETY: live instance, a buffer of `size` bytes, states freed once.
    unsafe {
        let mut copy: fmi2FMUstate = std::ptr::null_mut();
        // Same file: the state reads back.
        assert_eq!(
            fmi2DeSerializeFMUstate(fmu.0, bytes.as_ptr(), size, &mut copy),
            OK
        );
        assert_eq!(fmi2FreeFMUstate(fmu.0, &mut copy), OK);
        std::fs::write(&path, scaled_winter(0.9)).unwrap();
        log_clear();
        assert_eq!(
            fmi2DeSerializeFMUstate(fmu.0, bytes.as_ptr(), size, &mut copy),
            ERROR
        );
    }
    assert!(log_since(0)[0]
        .1
        .contains("has changed since the FMU state was saved"));
}

/// What is not a swing file is refused without reading it to the end: a
/// directory, a device, a file with a byte-order mark is read.
#[test]
fn only_regular_files_are_read_and_a_byte_order_mark_is_skipped() {
    for (value, words) in [
        (
            std::env::temp_dir().to_str().unwrap().to_owned(),
            "not a regular file",
        ),
        ("/dev/zero".to_owned(), "not a regular file"),
    ] {
        let fmu = Fmu::new(true);
        log_clear();
        assert_eq!(set_text(&fmu, &value), ERROR, "{value}");
        assert!(log_since(0)[0].1.contains(words), "{:?}", log_since(0));
    }
    let marked = file("bom.csv", &format!("\u{feff}{WINTER}"));
    let fmu = Fmu::new(true);
    assert_eq!(
        set_text(&fmu, marked.to_str().unwrap()),
        OK,
        "{:?}",
        log_since(0)
    );
}

/// Setting gait_file again to another file reads that one; setting the same
/// path keeps the file read (the same motion).
#[test]
fn a_second_gait_file_replaces_the_first() {
    let (a, b) = (
        file("first.csv", WINTER),
        file("second.csv", &scaled_winter(0.9)),
    );
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    assert_eq!(set_text(&fmu, a.to_str().unwrap()), OK);
    assert_eq!(set_text(&fmu, b.to_str().unwrap()), OK);
    fmu.init(None);
    for k in 0..200 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
    }
    let knee = fmu.get_real("knee_angle").1;
    let scaled = knee_run(Some(b.to_str().unwrap()))[199];
    assert_eq!(knee, scaled, "the second file drives the swing");
}

/// A file over 16 MiB is refused as not a swing file, without parsing it.
#[test]
fn a_huge_file_is_refused_as_not_a_swing() {
    let big = file("big.csv", &"x".repeat((16 << 20) + 10));
    let fmu = Fmu::new(true);
    log_clear();
    assert_eq!(set_text(&fmu, big.to_str().unwrap()), ERROR);
    let log = log_since(0);
    assert!(
        log[0].1.contains("is larger than 16 MiB: not a swing file"),
        "{log:?}"
    );
    std::fs::remove_file(big).unwrap();
}
