//! Bad files and bad flags: one line naming the problem and the fix, a
//! non-zero exit, and nothing left in the output folder.

use crate::common;

use std::io::Write;
use std::path::Path;
use std::process::Command;

use common::{fmu, scratch};

/// Runs `swingknee` with exactly `args`; returns (exit code, stderr).
fn run(args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_swingknee"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn assert_one_line_failure(args: &[&str], expect: &str, out: &Path) {
    let (code, err) = run(args);
    assert_ne!(code, 0, "{args:?} succeeded");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line:\n{err}"
    );
    assert!(
        err.contains(expect),
        "{args:?}: {err:?} does not mention {expect:?}"
    );
    let left: Vec<_> = std::fs::read_dir(out)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "{args:?} left {left:?}");
}

fn gait_file(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> String {
    let text = edit(swingknee_model::gait_data::WINTER_SWING_CSV.to_string());
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn bad_fmus_are_refused() {
    let dir = scratch("bad-fmu");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    assert_one_line_failure(
        &[
            "--fmu",
            "/nonexistent/SwingKnee.fmu",
            "--out",
            o,
            "evaluate",
        ],
        "scripts/build-fmu",
        &out,
    );
    let garbage = dir.join("garbage.fmu");
    std::fs::write(&garbage, b"this is not a zip file").unwrap();
    assert_one_line_failure(
        &["--fmu", garbage.to_str().unwrap(), "--out", o, "evaluate"],
        "not a usable FMI 2.0 FMU",
        &out,
    );
    // Truncated: the first half of the real FMU.
    let bytes = std::fs::read(fmu()).unwrap();
    let truncated = dir.join("truncated.fmu");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    assert_one_line_failure(
        &["--fmu", truncated.to_str().unwrap(), "--out", o, "evaluate"],
        "not a usable FMI 2.0 FMU",
        &out,
    );
    // A foreign interface: the real FMU with knee_angle renamed.
    let foreign = dir.join("foreign.fmu");
    {
        let mut zin = zip::ZipArchive::new(std::fs::File::open(fmu()).unwrap()).unwrap();
        let mut zout = zip::ZipWriter::new(std::fs::File::create(&foreign).unwrap());
        for i in 0..zin.len() {
            let mut f = zin.by_index(i).unwrap();
            let mut data = Vec::new();
            std::io::Read::read_to_end(&mut f, &mut data).unwrap();
            if f.name() == "modelDescription.xml" {
                data = String::from_utf8(data)
                    .unwrap()
                    .replace("\"knee_angle\"", "\"knee_flexion\"")
                    .into_bytes();
            }
            zout.start_file(f.name(), zip::write::SimpleFileOptions::default())
                .unwrap();
            zout.write_all(&data).unwrap();
        }
        zout.finish().unwrap();
    }
    assert_one_line_failure(
        &["--fmu", foreign.to_str().unwrap(), "--out", o, "evaluate"],
        "no variable \"knee_angle\"",
        &out,
    );
    // The project's other FMU: a valid FMU, but not the knee.
    let gait_source = fmu().with_file_name("GaitSource.fmu");
    assert_one_line_failure(
        &[
            "--fmu",
            gait_source.to_str().unwrap(),
            "--out",
            o,
            "evaluate",
        ],
        "is not a SwingKnee FMU",
        &out,
    );
    // The controller's FMU: missing, or another model's.
    let knee = fmu();
    let knee = knee.to_str().unwrap();
    assert_one_line_failure(
        &[
            "--fmu",
            knee,
            "--controller-fmu",
            "/nonexistent/SwingController.fmu",
            "--out",
            o,
            "control",
        ],
        "or pass --controller-fmu PATH",
        &out,
    );
    assert_one_line_failure(
        &["--fmu", knee, "--controller-fmu", knee, "--out", o, "control"],
        "is not a SwingController FMU: it has no variable \"controller\" (pass the SwingController.fmu",
        &out,
    );
}

#[test]
fn bad_data_files_are_refused() {
    let dir = scratch("bad-data");
    let out = dir.join("out");
    let (f, o) = (fmu(), out.to_str().unwrap().to_string());
    let f = f.to_str().unwrap();
    let missing = gait_file(&dir, "missing.csv", |t| {
        t.replacen("hip_ax_m_s2", "hip_ax", 1)
    });
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "--data", &missing, "evaluate"],
        "missing column 'hip_ax_m_s2'",
        &out,
    );
    let nan = gait_file(&dir, "nan.csv", |t| {
        let mut lines: Vec<Vec<String>> = t
            .lines()
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        let column = lines[0]
            .iter()
            .position(|h| h == "thigh_angle_rad")
            .unwrap();
        lines[5][column] = "NaN".into();
        lines
            .iter()
            .map(|l| l.join(","))
            .collect::<Vec<_>>()
            .join("\n")
    });
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "--data", &nan, "evaluate"],
        "NaN is not finite",
        &out,
    );
    let unsorted = gait_file(&dir, "unsorted.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(String::from).collect();
        lines.swap(3, 4);
        lines.join("\n")
    });
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "--data", &unsorted, "evaluate"],
        "increase strictly",
        &out,
    );
    assert_one_line_failure(
        &[
            "--fmu",
            f,
            "--out",
            &o,
            "--data",
            "/nonexistent.csv",
            "evaluate",
        ],
        "cannot use the gait data",
        &out,
    );
}

#[test]
fn bad_flags_are_refused_in_one_line() {
    let dir = scratch("bad-flags");
    let out = dir.join("out");
    let (f, o) = (fmu(), out.to_str().unwrap().to_string());
    let f = f.to_str().unwrap();
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "fit", "--bounds", "c_o=1000:0"],
        "low bound must be below",
        &out,
    );
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "fit", "--bounds", "x=1:2"],
        "unknown parameter",
        &out,
    );
    for tolerance in ["--tolerance=-1", "--tolerance=nan", "--tolerance=inf"] {
        assert_one_line_failure(
            &["--fmu", f, "--out", &o, "fit", tolerance],
            "--tolerance",
            &out,
        );
    }
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "fit", "--damper", "pneumatic"],
        "possible values",
        &out,
    );
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "--window", "0.3:0.1", "evaluate"],
        "--window",
        &out,
    );
    assert_one_line_failure(
        &["--fmu", f, "--out", &o, "evaluate", "--mr", "c_o=-5"],
        "c_o = -5",
        &out,
    );
}

#[test]
fn an_unwritable_output_folder_is_refused() {
    let dir = scratch("unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let target = file.join("out");
    let (code, err) = run(&[
        "--fmu",
        fmu().to_str().unwrap(),
        "--out",
        target.to_str().unwrap(),
        "evaluate",
    ]);
    assert_ne!(code, 0);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("--out DIR"), "{err}");
}
