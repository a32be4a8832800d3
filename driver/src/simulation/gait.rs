//! Motion-capture trials in the driver: `swingknee gait FILE` and the
//! `--data` of every other command when it names a trial (C3D or marker CSV)
//! rather than a swing file. The processing is `swingknee-gait`'s; this
//! module picks the swing(s) and makes the files of `swingknee gait`.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};
use swingknee_gait::{CutoffSource, Processed, ROLES};
use swingknee_model::gait_data::REQUIRED_COLUMNS;
use swingknee_model::GaitTable;

use crate::output::Output;
use crate::simulation::study::Study;
use crate::DriverError;
use swingknee_plots::{self as plots, LinePlot, LineStyle, Series};

/// A swing that starts or ends within this many seconds of the record's
/// ends is flagged: the filter and the one-sided differences there make its
/// initial state uncertain (Winter's first swing, which starts at frame 1,
/// gets a shank velocity 0.8 rad/s off his; docs/own-data.md).
pub const EDGE_WARNING: f64 = 0.1;

/// A swing to study, with what to call it.
pub struct Selected {
    /// "Winter (embedded)", "swing 2 of trial.c3d", or the swing file.
    pub label: String,
    /// Its table.
    pub table: GaitTable,
    /// Whether it is the FMU's built-in Winter data.
    pub embedded: bool,
}

/// Which swings of a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SwingChoice {
    /// One, numbered from 1.
    One(usize),
    /// Every complete swing.
    All,
}

/// Whether `path` is a motion-capture trial: a C3D file, or a CSV whose
/// header has none of the swing file's columns (a swing file missing some of
/// them is a broken swing file, and is told so).
pub fn is_trial(path: &Path) -> Result<bool, DriverError> {
    let bytes = std::fs::read(path).map_err(|e| DriverError::Data {
        path: path.into(),
        reason: e.to_string(),
    })?;
    if swingknee_gait::is_c3d(path, &bytes) {
        return Ok(true);
    }
    let header = String::from_utf8_lossy(&bytes);
    let first = header.lines().next().unwrap_or("");
    Ok(!first
        .split(',')
        .any(|h| REQUIRED_COLUMNS.contains(&h.trim())))
}

/// Reads and processes a trial.
pub fn process(path: &Path, options: &swingknee_gait::Options) -> Result<Processed, DriverError> {
    let trial_error = |e: swingknee_gait::GaitError| DriverError::Trial {
        path: path.into(),
        reason: e.to_string(),
    };
    let trial = swingknee_gait::read_trial(path, options).map_err(trial_error)?;
    swingknee_gait::process(&trial, options).map_err(trial_error)
}

/// The swing(s) that `--data` and `--swing` name.
pub fn select(
    data: Option<&Path>,
    options: &swingknee_gait::Options,
    swing: Option<SwingChoice>,
) -> Result<Vec<Selected>, DriverError> {
    let Some(path) = data.filter(|p| is_trial(p).unwrap_or(false)) else {
        if swing.is_some() {
            return Err(DriverError::Usage(
                "--swing needs --data with a motion-capture trial (C3D or marker CSV)".into(),
            ));
        }
        let (table, embedded) = Study::read(data)?;
        let label = data.map_or("Winter (embedded)".into(), |p| p.display().to_string());
        return Ok(vec![Selected {
            label,
            table,
            embedded,
        }]);
    };
    let processed = process(path, options)?;
    let swings = match swing.unwrap_or(SwingChoice::One(1)) {
        SwingChoice::All => processed.swings.iter().collect(),
        SwingChoice::One(n) => vec![processed.swing(n).map_err(|e| DriverError::Trial {
            path: path.into(),
            reason: e.to_string(),
        })?],
    };
    Ok(swings
        .into_iter()
        .map(|s| Selected {
            label: format!("swing {} of {}", s.number, path.display()),
            table: s.table.clone(),
            embedded: false,
        })
        .collect())
}

fn cutoff_text(p: &Processed) -> String {
    match &p.cutoff_source {
        CutoffSource::Given => format!("{} Hz (given)", p.cutoff),
        CutoffSource::Residual(each) => format!(
            "{} Hz (Winter's residual analysis, mean of {})",
            p.cutoff,
            each.iter()
                .map(|(name, c)| format!("{name} {c:.1}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The human-readable report.
pub fn report(file: &Path, p: &Processed) -> String {
    let frames = p.kinematics.thigh.len();
    let roles: Vec<String> = ROLES
        .iter()
        .zip(&p.raw.names)
        .map(|(r, n)| format!("{r}={n}"))
        .collect();
    let mut s = format!(
        "trial: {} ({frames} frames at {:.2} Hz, frames {} to {})\nmarkers: {} (of {} in the file)\naxes: forward {}, up {}\ncutoff: {}\nevents: {}\n",
        file.display(),
        p.rate,
        p.first_frame,
        p.first_frame + frames - 1,
        roles.join(", "),
        p.labels.len(),
        p.raw.forward_axis,
        p.raw.up_axis,
        cutoff_text(p),
        swingknee_gait::describe_events(&p.events, p.first_frame),
    );
    for w in &p.swings {
        let peak = w.knee.iter().copied().fold(f64::MIN, f64::max).to_degrees();
        let edge = (EDGE_WARNING * p.rate).round() as usize;
        let at_edge = w.toe_off < edge || w.heel_contact + edge >= frames;
        s += &format!(
            "swing {}: frames {} to {}, {:.3} s, peak knee flexion {:.1} deg{}\n",
            w.number,
            p.first_frame + w.toe_off,
            p.first_frame + w.heel_contact,
            w.duration,
            peak,
            if at_edge {
                " (near the record's end: its end values carry the filter's edge effects; record 0.1 s more on each side)"
            } else {
                ""
            }
        );
    }
    s
}

/// The same as JSON.
pub fn summary(file: &Path, p: &Processed) -> Value {
    json!({
        "file": file.display().to_string(),
        "rate_hz": p.rate,
        "frames": p.kinematics.thigh.len(),
        "first_frame": p.first_frame,
        "markers": ROLES.iter().zip(&p.raw.names).map(|(r, n)| (r.to_string(), json!(n))).collect::<serde_json::Map<_, _>>(),
        "labels": p.labels,
        "forward_axis": p.raw.forward_axis.to_string(),
        "up_axis": p.raw.up_axis.to_string(),
        "cutoff_hz": p.cutoff,
        "cutoff_source": match &p.cutoff_source {
            CutoffSource::Given => json!("given"),
            CutoffSource::Residual(each) => json!({"residual_analysis": each.iter().map(|(n, c)| (n.clone(), json!(c))).collect::<serde_json::Map<_, _>>()}),
        },
        "toe_off_frames": p.events.toe_offs.iter().map(|i| i + p.first_frame).collect::<Vec<_>>(),
        "heel_contact_frames": p.events.heel_contacts.iter().map(|i| i + p.first_frame).collect::<Vec<_>>(),
        "swings": p.swings.iter().map(|w| json!({
            "number": w.number,
            "toe_off_frame": w.toe_off + p.first_frame,
            "heel_contact_frame": w.heel_contact + p.first_frame,
            "duration_s": w.duration,
            "peak_knee_flexion_deg": w.knee.iter().copied().fold(f64::MIN, f64::max).to_degrees(),
            "file": format!("gait_swing_{}.csv", w.number),
        })).collect::<Vec<_>>(),
    })
}

/// Raw and filtered sagittal coordinates of the role markers, m.
pub fn markers_csv(p: &Processed) -> String {
    let mut s = String::from("frame,time_s");
    for name in ROLES {
        for kind in ["raw", "filtered"] {
            s += &format!(",{name}_forward_{kind}_m,{name}_up_{kind}_m");
        }
    }
    s.push('\n');
    for i in 0..p.kinematics.thigh.len() {
        s += &format!("{},{}", p.first_frame + i, i as f64 / p.rate);
        for r in 0..ROLES.len() {
            for m in [&p.raw, &p.filtered] {
                s += &format!(",{},{}", m.forward[r][i], m.up[r][i]);
            }
        }
        s.push('\n');
    }
    s
}

/// `gait_signals.png/.svg`: thigh angle, knee flexion and the hip's height,
/// raw against filtered, with the events.
pub fn figure(out: &mut Output, p: &Processed) -> Result<(), DriverError> {
    use swingknee_gait::kinematics::segment_angle;
    let t = |i: usize| i as f64 / p.rate;
    let n = p.kinematics.thigh.len();
    let angle = |m: &swingknee_gait::Sagittal, a: usize, b: usize, i: usize| {
        segment_angle((m.forward[a][i], m.up[a][i]), (m.forward[b][i], m.up[b][i]))
    };
    let raw_thigh: Vec<(f64, f64)> = (0..n)
        .map(|i| (t(i), angle(&p.raw, 0, 1, i).to_degrees()))
        .collect();
    let raw_knee: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            (
                t(i),
                (angle(&p.raw, 0, 1, i) - angle(&p.raw, 1, 2, i)).to_degrees(),
            )
        })
        .collect();
    let series = |raw: Vec<(f64, f64)>, filtered: Vec<(f64, f64)>| {
        vec![
            Series::new(
                "raw",
                raw,
                LineStyle::markers().colour(plots::Colour::Palette(7)),
            ),
            Series::new(
                format!("filtered ({} Hz)", p.cutoff),
                filtered,
                LineStyle::solid().colour(plots::Colour::Palette(0)),
            ),
        ]
    };
    let k = &p.kinematics;
    let thigh = series(
        raw_thigh,
        (0..n).map(|i| (t(i), k.thigh[i].to_degrees())).collect(),
    );
    let knee = series(
        raw_knee,
        (0..n).map(|i| (t(i), k.knee[i].to_degrees())).collect(),
    );
    let hip = series(
        (0..n).map(|i| (t(i), p.raw.up[0][i])).collect(),
        (0..n).map(|i| (t(i), p.filtered.up[0][i])).collect(),
    );
    let mut vlines: Vec<(f64, String)> = Vec::new();
    for &i in &p.events.toe_offs {
        vlines.push((t(i), format!("toe-off {}", i + p.first_frame)));
    }
    for &i in &p.events.heel_contacts {
        vlines.push((t(i), format!("heel contact {}", i + p.first_frame)));
    }
    let vlines: Vec<(f64, &str)> = vlines.iter().map(|(x, l)| (*x, l.as_str())).collect();
    let x_label = "time from the first frame (s)";
    let panels = [
        LinePlot {
            title: "Thigh angle (from the downward vertical, forward +)",
            x_label,
            y_label: "thigh (deg)",
            series: &thigh,
            hlines: &[],
            vlines: &vlines,
        },
        LinePlot {
            title: "Knee flexion (thigh - shank)",
            x_label,
            y_label: "knee (deg)",
            series: &knee,
            hlines: &[(0.0, "")],
            vlines: &vlines,
        },
        LinePlot {
            title: "Hip marker height",
            x_label,
            y_label: "height (m)",
            series: &hip,
            hlines: &[],
            vlines: &vlines,
        },
    ];
    out.path("gait_signals.png");
    let stem: PathBuf = out.path("gait_signals.svg").with_extension("");
    plots::stacked_line_plots(&stem, "Raw and filtered signals, with the events", &panels)
        .map_err(|e| DriverError::Plot(e.to_string()))?;
    Ok(())
}
