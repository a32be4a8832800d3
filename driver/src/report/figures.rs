//! The study's figures, built from results with `plots`: knee angle and
//! damper force over time (the paper's Fig. 6 and 8), robustness heatmaps,
//! identifiability profiles and maps.

use crate::evidence::identifiability::{Identifiability, RMS_MARGIN_DEG};
use crate::evidence::robustness::Grid;
use crate::output::Output;
use crate::simulation::case::DamperKind;
use crate::simulation::study::{Scored, Study, STEP};
use crate::DriverError;
use swingknee_plots::{self as plots, Heatmap, LinePlot, LineStyle, Series};

/// Registers `<name>.png` and `<name>.svg` in `out` and returns the stem.
fn stem(out: &mut Output, name: &str) -> std::path::PathBuf {
    out.path(&format!("{name}.png"));
    out.path(&format!("{name}.svg")).with_extension("")
}

fn plot_error(e: plots::PlotError) -> DriverError {
    DriverError::Plot(e.to_string())
}

/// The normal knee angle (deg) every `STEP` from 0 to `t_end`.
fn normal_series(study: &Study, t_end: f64) -> Series {
    let n = (t_end / STEP).round() as usize;
    let points = (0..=n)
        .map(|i| {
            let t = i as f64 * STEP;
            (t, study.normal.knee(t)[0].to_degrees())
        })
        .collect();
    Series::new(
        "normal (Winter)",
        points,
        LineStyle::dashed().colour(plots::Colour::Rgb(0, 0, 0)),
    )
}

fn label(s: &Scored) -> String {
    if let Some(d) = &s.case.spencer {
        return format!(
            "MR, Spencer model (c0={:.1}, k0={:.1}, alpha={:.1}, x0={:.3})",
            d.c0, d.k0, d.alpha, d.x0
        );
    }
    let kind = s.case.damper.kind();
    let values = s.case.damper.values();
    let names = kind.parameter_names();
    format!(
        "{} ({}={:.4}, {}={:.4}, {}={:.4})",
        kind.label(),
        names[0],
        values[0],
        names[1],
        values[1],
        names[2],
        values[2]
    )
}

/// Knee angle above, damper force below, for each swing: `<name>_knee`.
pub fn knee_and_force(
    out: &mut Output,
    name: &str,
    title: &str,
    study: &Study,
    scored: &[Scored],
) -> Result<(), DriverError> {
    let mut knee = vec![normal_series(study, study.heel_contact())];
    let mut force = Vec::new();
    for (i, s) in scored.iter().enumerate() {
        let style = LineStyle::solid().colour(plots::Colour::Palette(i));
        let samples = &s.trajectory.samples;
        knee.push(Series::new(
            label(s),
            samples
                .iter()
                .map(|x| (x.t, x.knee_angle.to_degrees()))
                .collect(),
            style,
        ));
        force.push(Series::new(
            label(s),
            samples.iter().map(|x| (x.t, x.damper_force)).collect(),
            style,
        ));
    }
    let vlines = [
        (study.window.end, "end of fit window"),
        (study.heel_contact(), "heel contact"),
    ];
    let panels = [
        LinePlot {
            title: "Knee flexion",
            x_label: "time from toe-off (s)",
            y_label: "knee flexion (deg)",
            series: &knee,
            hlines: &[(0.0, "full extension")],
            vlines: &vlines,
        },
        LinePlot {
            title: "Damper force (tension positive)",
            x_label: "time from toe-off (s)",
            y_label: "damper force (N)",
            series: &force,
            hlines: &[(0.0, "")],
            vlines: &vlines,
        },
    ];
    plots::stacked_line_plots(&stem(out, &format!("{name}_knee")), title, &panels)
        .map_err(plot_error)?;
    Ok(())
}

/// Heatmaps of RMS error, peak flexion and swing duration over the grid, with
/// the acceptable cells outlined, and Fig. 8-style trajectories.
pub fn robustness(
    out: &mut Output,
    name: &str,
    study: &Study,
    grid: &Grid,
) -> Result<(), DriverError> {
    let marked: Vec<Vec<bool>> = grid
        .cells
        .iter()
        .map(|row| row.iter().map(|c| c.verdict.is_ok()).collect())
        .collect();
    let metric =
        |f: &dyn Fn(&swingknee_model::SwingMetrics) -> Option<f64>| -> Vec<Vec<Option<f64>>> {
            grid.cells
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|c| c.scored.as_ref().and_then(|s| f(&s.metrics)))
                        .collect()
                })
                .collect()
        };
    let label = grid.label();
    let maps = [
        (
            "rms",
            format!("{label} damper: RMS knee-angle error vs normal"),
            "RMS error (deg)",
            metric(&|m| Some(m.rms_error.to_degrees())),
        ),
        (
            "flexion",
            format!("{label} damper: peak knee flexion"),
            "peak flexion (deg)",
            metric(&|m| Some(m.max_flexion.to_degrees())),
        ),
        (
            "duration",
            format!("{label} damper: toe-off to full extension"),
            "swing duration (s)",
            metric(&|m| m.swing_duration),
        ),
        (
            "impact",
            format!("{label} damper: shank speed at full extension"),
            "impact velocity (rad/s)",
            metric(&|m| m.shank_velocity_at_extension.map(f64::abs)),
        ),
    ];
    for (key, title, value_label, values) in &maps {
        let map = Heatmap {
            title,
            x_label: "frequency scale F_s",
            y_label: "amplitude scale A_s",
            x: &grid.frequencies,
            y: &grid.amplitudes,
            values,
            value_label,
            marked: &marked,
            marked_label: "acceptable",
            contours: &[],
            marker: None,
        };
        plots::heatmap(&stem(out, &format!("robustness_{name}_{key}")), &map)
            .map_err(plot_error)?;
    }
    let picks = [(1.0, 1.0), (0.7, 1.0), (1.0, 0.85), (0.8, 0.85)];
    let mut series = vec![normal_series(study, study.heel_contact())];
    for (i, (a, f)) in picks.iter().enumerate() {
        if let Some(s) = grid.at(*a, *f).and_then(|c| c.scored.as_ref()) {
            let style = LineStyle::solid().colour(plots::Colour::Palette(i));
            let points = s
                .trajectory
                .samples
                .iter()
                .map(|x| (x.t, x.knee_angle.to_degrees()))
                .collect();
            series.push(Series::new(
                format!("A_s {:.0} %, F_s {:.0} %", a * 100.0, f * 100.0),
                points,
                style,
            ));
        }
    }
    let title = format!("{label} damper under deviated thigh motion (Fig. 8)");
    let plot = LinePlot {
        title: &title,
        x_label: "time from toe-off (s)",
        y_label: "knee flexion (deg)",
        series: &series,
        hlines: &[(0.0, "full extension")],
        vlines: &[(study.heel_contact(), "heel contact (unscaled)")],
    };
    plots::line_plot(&stem(out, &format!("robustness_{name}_knee")), &plot).map_err(plot_error)?;
    Ok(())
}

/// The profiles of an optimum, one panel per parameter (RMS error of the
/// re-fitted swing against the profiled value, the limit of the
/// identifiable range dashed), and its RMS map over the most correlated
/// pair with the contour of the limit and the optimum marked:
/// `profile_<key>` and `map_<key>`.
pub fn identifiability(
    out: &mut Output,
    key: &str,
    kind: DamperKind,
    id: &Identifiability,
) -> Result<(), DriverError> {
    let names = kind.parameter_names();
    let units = kind.parameter_units();
    let limit = id.rms_deg + RMS_MARGIN_DEG;
    let series: Vec<Vec<Series>> = id
        .profiles
        .iter()
        .map(|p| {
            vec![Series::new(
                "",
                p.points
                    .iter()
                    .map(|x| (x.parameters[p.index], x.rms_deg))
                    .collect(),
                LineStyle::solid().colour(plots::Colour::Palette(0)),
            )]
        })
        .collect();
    let labels: Vec<(String, String)> = id
        .profiles
        .iter()
        .map(|p| {
            (
                format!("profile of {}", names[p.index]),
                format!("{} ({})", names[p.index], units[p.index]),
            )
        })
        .collect();
    let hline = [(limit, "optimum + 0.1 deg")];
    let panels: Vec<LinePlot> = series
        .iter()
        .zip(&labels)
        .map(|(s, (title, x_label))| LinePlot {
            title,
            x_label,
            y_label: "RMS error (deg)",
            series: s,
            hlines: &hline,
            vlines: &[],
        })
        .collect();
    let title = format!(
        "{} damper: profiles (others re-fitted at each point)",
        kind.label()
    );
    plots::stacked_line_plots(&stem(out, &format!("profile_{key}")), &title, &panels)
        .map_err(plot_error)?;
    let m = &id.map;
    let (x_label, y_label) = (
        format!("{} ({})", names[m.pair.0], units[m.pair.0]),
        format!("{} ({})", names[m.pair.1], units[m.pair.1]),
    );
    let title = format!(
        "{} damper: RMS error over {} and {}",
        kind.label(),
        names[m.pair.0],
        names[m.pair.1]
    );
    let value_label = format!(
        "RMS error (deg), {} at the optimum",
        names[3 - m.pair.0 - m.pair.1]
    );
    let contour = format!("optimum + {RMS_MARGIN_DEG} deg");
    let map = Heatmap {
        title: &title,
        x_label: &x_label,
        y_label: &y_label,
        x: &m.x,
        y: &m.y,
        values: &m.rms_deg,
        value_label: &value_label,
        marked: &[],
        marked_label: "",
        contours: &[(limit, &contour)],
        marker: Some((m.optimum, "optimum")),
    };
    plots::heatmap(&stem(out, &format!("map_{key}")), &map).map_err(plot_error)?;
    Ok(())
}
