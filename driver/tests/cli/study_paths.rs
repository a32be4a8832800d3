//! `swingknee study` with every placement of --out and --report: each keeps
//! every file it writes (the results in --out, the report and its figures in
//! `study/` beside it), or is refused in one line before anything is written.

use crate::common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{fmu, scratch};

/// Every file under `dir`, as paths relative to it.
fn files_under(dir: &Path) -> BTreeSet<PathBuf> {
    let mut found = BTreeSet::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                todo.push(path);
            } else {
                found.insert(path.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    found
}

/// Runs a tiny study from `cwd` with `--out out --report report`.
fn study(cwd: &Path, out: &str, report: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_swingknee"))
        .current_dir(cwd)
        .args(["--fmu", fmu().to_str().unwrap(), "--out", out])
        .args(["study", "--report", report])
        .args(["--population", "8", "--generations", "2"])
        .args(["--seeds", "1", "--profile-points", "3"])
        .args(["--control-population", "5", "--control-generations", "1"])
        .args(["--control-seeds", "1"])
        .args([
            "--amplitudes",
            "0.9:1.0:0.1",
            "--frequencies",
            "1.0:1.0:0.1",
        ])
        .output()
        .unwrap()
}

/// The files a study writes with --out `out` and --report `report`, from
/// the reference run into separate folders.
fn expected(
    out: &str,
    report: &str,
    reference: &BTreeSet<PathBuf>,
    figures: &BTreeSet<PathBuf>,
) -> BTreeSet<PathBuf> {
    let mut all: BTreeSet<PathBuf> = reference.iter().map(|f| Path::new(out).join(f)).collect();
    let report = Path::new(report);
    let dir = report.parent().unwrap();
    all.insert(report.to_path_buf());
    all.extend(figures.iter().map(|f| dir.join("study").join(f)));
    all.into_iter().map(|p| normal(&p)).collect()
}

/// `p` without `.` components (the test's paths have no `..`).
fn normal(p: &Path) -> PathBuf {
    p.components().filter(|c| c.as_os_str() != ".").collect()
}

#[test]
fn every_placement_of_out_and_report_keeps_every_file() {
    // The reference: results and report in unrelated folders.
    let base = scratch("study-paths-reference");
    let o = study(&base, "results", "docs/study.md");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results = files_under(&base.join("results"));
    let figures = files_under(&base.join("docs/study"));
    assert!(results.len() > 20, "only {results:?}");
    assert!(results.contains(Path::new("fit.json")));
    assert!(!figures.is_empty());
    assert!(
        figures.iter().all(|f| results.contains(f)),
        "figures are copies of results"
    );

    // (out, report, absolute paths): the case (the report inside the
    // results folder, relative paths); the results inside the report's
    // folder, where they are the figures' folder too (absolute paths); the
    // report's folder below the results; both in the working folder. The
    // reference above has them apart.
    let cases: &[(&str, &str, bool)] = &[
        ("X", "X/study.md", false),
        ("docs/study", "docs/study.md", true),
        ("X", "X/study/study.md", false),
        (".", "study.md", false),
    ];
    for (i, &(out, report, absolute)) in cases.iter().enumerate() {
        let cwd = scratch(&format!("study-paths-{i}"));
        let (o_arg, r_arg) = if absolute {
            (cwd.join(out), cwd.join(report))
        } else {
            (PathBuf::from(out), PathBuf::from(report))
        };
        let o = study(&cwd, o_arg.to_str().unwrap(), r_arg.to_str().unwrap());
        assert!(
            o.status.success(),
            "{out} {report}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let got = files_under(&cwd);
        let want = expected(out, report, &results, &figures);
        assert_eq!(
            got, want,
            "--out {out} --report {report} (absolute: {absolute})"
        );
        let _ = std::fs::remove_dir_all(&cwd);
    }
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_report_that_is_not_markdown_is_refused_before_anything_is_written() {
    for report in ["X/fit.json", "X/", "X/study.txt"] {
        let cwd = scratch("study-paths-refused");
        let o = study(&cwd, "X", report);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{report} accepted");
        assert_eq!(err.trim_end().lines().count(), 1, "{report}: {err}");
        assert!(
            err.contains("--report") && err.contains(".md"),
            "{report}: {err}"
        );
        assert!(
            files_under(&cwd).is_empty(),
            "{report} wrote {:?}",
            files_under(&cwd)
        );
        let _ = std::fs::remove_dir_all(&cwd);
    }
}
