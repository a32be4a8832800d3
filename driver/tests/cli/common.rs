//! Shared by the driver's integration tests.

use std::path::PathBuf;
use std::process::{Command, Output};

/// The FMU packaged by `scripts/build-fmu` (run before `cargo test` by
/// `scripts/test`).
pub fn fmu() -> PathBuf {
    packaged("SwingKnee.fmu")
}

/// The packaged FMI 3.0 SwingKnee (target/fmu/fmi3/SwingKnee.fmu).
pub fn fmu3() -> PathBuf {
    packaged("fmi3/SwingKnee.fmu")
}

/// The packaged SwingController (target/fmu/SwingController.fmu, or its
/// FMI 3.0 twin with `fmi3`).
pub fn controller(fmi3: bool) -> PathBuf {
    packaged(if fmi3 {
        "fmi3/SwingController.fmu"
    } else {
        "SwingController.fmu"
    })
}

/// `name` in target/fmu/, which must exist.
fn packaged(name: &str) -> PathBuf {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../target/fmu/")).join(name);
    assert!(
        path.exists(),
        "{} is missing: run `bash scripts/build-fmu` first",
        path.display()
    );
    path
}

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swingknee-driver-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `swingknee` with `args` (after `--fmu` and `--out`).
pub fn swingknee(out: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swingknee"))
        .arg("--fmu")
        .arg(fmu())
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap()
}
