//! Tests of the public plotting functions and of number formatting.

use super::axes::format_sig;
use super::*;
use std::f64::consts::PI;

/// A fresh, empty folder under the system temp dir.
fn temp_dir(name: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let dir = std::env::temp_dir().join(format!(
        "swingknee-plots-{name}-{}-{nanos}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

/// Width and height from the IHDR chunk, after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("read png");
    assert!(bytes.len() > 24, "PNG too short");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    let w = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
    let h = u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]);
    (w, h)
}

fn svg_text(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("read svg");
    assert!(!text.is_empty(), "SVG is empty");
    assert!(text.contains("<svg"), "not an SVG");
    text
}

/// Knee-angle-like curves: simulated, a dashed normal reference (with a
/// NaN gap and an infinity that must be skipped), and markers.
fn knee_series() -> Vec<Series> {
    let t: Vec<f64> = (0..=400).map(|i| f64::from(i) * 0.001).collect();
    let sim = t
        .iter()
        .map(|&t| {
            (
                t,
                35.0 * (PI * t / 0.4).sin() + 5.0 * (3.0 * PI * t / 0.4).sin(),
            )
        })
        .collect();
    let mut normal: Vec<(f64, f64)> = t
        .iter()
        .map(|&t| (t, 60.0 * (PI * t / 0.4).sin().powi(2) * (1.0 - t)))
        .collect();
    normal[150].1 = f64::NAN;
    normal[151].1 = f64::INFINITY;
    let measured = (0..=8)
        .map(|i| {
            let t = f64::from(i) * 0.05;
            (t, 33.0 * (PI * t / 0.4).sin())
        })
        .collect();
    vec![
        Series::new("simulated", sim, LineStyle::solid()),
        Series::new(
            "normal gait",
            normal,
            LineStyle::dashed().colour(Colour::Rgb(60, 60, 60)),
        ),
        Series::new("measured", measured, LineStyle::markers()),
    ]
}

fn force_series() -> Vec<Series> {
    let pts = (0..=400)
        .map(|i| {
            let t = f64::from(i) * 0.001;
            (t, 120.0 * (2.0 * PI * t / 0.4).sin() * (-3.0 * t).exp())
        })
        .collect();
    vec![Series::new("damper force", pts, LineStyle::solid())]
}

/// Centres, values and marks of a 15x15 test grid.
struct HeatData {
    x: Vec<f64>,
    y: Vec<f64>,
    values: Vec<Vec<Option<f64>>>,
    marked: Vec<Vec<bool>>,
}

fn heat_values() -> HeatData {
    let x: Vec<f64> = (0..15).map(|i| 0.5 + 0.05 * f64::from(i)).collect();
    let y: Vec<f64> = (0..15).map(|i| 0.6 + 0.05 * f64::from(i)).collect();
    let values: Vec<Vec<Option<f64>>> = y
        .iter()
        .enumerate()
        .map(|(r, &a)| {
            x.iter()
                .enumerate()
                .map(|(c, &f)| {
                    if (r + 2 * c) % 11 == 3 {
                        None
                    } else {
                        Some(2.0 + 40.0 * ((f - 0.85).powi(2) + 0.5 * (a - 1.0).powi(2)))
                    }
                })
                .collect()
        })
        .collect();
    let marked = values
        .iter()
        .map(|row| row.iter().map(|v| v.is_some_and(|v| v < 3.0)).collect())
        .collect();
    HeatData {
        x,
        y,
        values,
        marked,
    }
}

#[test]
fn line_plot_writes_png_and_svg() {
    let dir = temp_dir("line");
    let series = knee_series();
    let plot = LinePlot {
        title: "Knee angle, swing phase",
        x_label: "time (s)",
        y_label: "knee flexion (deg)",
        series: &series,
        hlines: &[(0.0, "full extension")],
        vlines: &[(0.33, "heel contact"), (0.4, "window end")],
    };
    let [png, svg] = line_plot(&dir.join("knee"), &plot).expect("line plot");
    assert_eq!(png, dir.join("knee.png"));
    assert_eq!(svg, dir.join("knee.svg"));
    assert_eq!(png_size(&png), (WIDTH, HEIGHT));
    let text = svg_text(&svg);
    for needle in [
        "Knee angle, swing phase",
        "simulated",
        "normal gait",
        "measured",
        "time (s)",
        "knee flexion (deg)",
        "heel contact",
    ] {
        assert!(text.contains(needle), "SVG lacks {needle:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stacked_plot_writes_png_and_svg() {
    let dir = temp_dir("stacked");
    let knee = knee_series();
    let force = force_series();
    let vlines = [(0.33, "heel contact")];
    let panels = [
        LinePlot {
            title: "Knee angle",
            x_label: "time (s)",
            y_label: "knee flexion (deg)",
            series: &knee,
            hlines: &[(0.0, "full extension")],
            vlines: &vlines,
        },
        LinePlot {
            title: "Damper force",
            x_label: "time (s)",
            y_label: "force (N)",
            series: &force,
            hlines: &[],
            vlines: &vlines,
        },
    ];
    let [png, svg] =
        stacked_line_plots(&dir.join("stacked"), "Swing phase, fitted damper", &panels)
            .expect("stacked plot");
    assert_eq!(png_size(&png), stacked_size(2));
    let text = svg_text(&svg);
    for needle in [
        "Swing phase, fitted damper",
        "Knee angle",
        "Damper force",
        "simulated",
        "damper force",
        "force (N)",
    ] {
        assert!(text.contains(needle), "SVG lacks {needle:?}");
    }
    // Three panels make a taller image.
    let three = [panels[0], panels[1], panels[0]];
    let [png3, _] = stacked_line_plots(&dir.join("three"), "", &three).expect("3 panels");
    assert_eq!(
        png_size(&png3),
        (WIDTH, STACKED_EXTRA_HEIGHT + 3 * STACKED_PANEL_HEIGHT)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn heatmap_writes_png_and_svg() {
    let dir = temp_dir("heat");
    let HeatData {
        x,
        y,
        values,
        marked,
    } = heat_values();
    let map = Heatmap {
        title: "RMS knee angle error",
        x_label: "frequency scale (-)",
        y_label: "amplitude scale (-)",
        x: &x,
        y: &y,
        values: &values,
        value_label: "RMS error (deg)",
        marked: &marked,
        marked_label: "acceptable",
        contours: &[(values[0][0].unwrap_or(1.0), "level of cell (0, 0)")],
        marker: Some(((x[0], y[0]), "the first cell")),
    };
    let [png, svg] = heatmap(&dir.join("heat"), &map).expect("heatmap");
    assert_eq!(png_size(&png), (WIDTH, HEIGHT));
    let text = svg_text(&svg);
    for needle in [
        "RMS knee angle error",
        "RMS error (deg)",
        "acceptable",
        "not computed",
        "frequency scale (-)",
        "level of cell (0, 0)",
        "the first cell",
    ] {
        assert!(text.contains(needle), "SVG lacks {needle:?}");
    }
    // A cell value with 3 significant digits is written in the grid.
    let v = values[0][0].expect("cell (0, 0) has a value");
    assert!(text.contains(&format_sig(v, 3)));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn missing_directory_is_an_error_naming_it() {
    let dir = temp_dir("missing").join("does-not-exist");
    let series = force_series();
    let plot = LinePlot {
        title: "t",
        x_label: "x",
        y_label: "y",
        series: &series,
        hlines: &[],
        vlines: &[],
    };
    let e = line_plot(&dir.join("plot"), &plot).expect_err("must fail");
    assert!(matches!(&e, PlotError::MissingDirectory(p) if *p == dir));
    assert!(e.to_string().contains("does-not-exist"), "{e}");
    let panels = [plot];
    assert!(stacked_line_plots(&dir.join("s"), "t", &panels).is_err());
    std::fs::remove_dir_all(dir.parent().unwrap_or(&dir)).ok();
}

#[test]
fn unwritable_target_is_an_error_not_a_panic() {
    // A directory where the PNG should go: writing fails even as root.
    let dir = temp_dir("unwritable");
    std::fs::create_dir(dir.join("blocked.png")).expect("mkdir");
    let series = force_series();
    let plot = LinePlot {
        title: "t",
        x_label: "x",
        y_label: "y",
        series: &series,
        hlines: &[],
        vlines: &[],
    };
    let e = line_plot(&dir.join("blocked"), &plot).expect_err("must fail");
    assert!(e.to_string().contains("blocked.png"), "{e}");
    // Same for the SVG.
    std::fs::create_dir(dir.join("svgblocked.svg")).expect("mkdir");
    let e = line_plot(&dir.join("svgblocked"), &plot).expect_err("must fail");
    assert!(matches!(&e, PlotError::Io { path, .. } if path.ends_with("svgblocked.svg")));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn degenerate_inputs_do_not_panic() {
    let dir = temp_dir("degenerate");
    let series = [
        Series::new("empty", vec![], LineStyle::solid()),
        Series::new(
            "all nan",
            vec![(f64::NAN, 1.0), (2.0, f64::INFINITY)],
            LineStyle::dashed(),
        ),
        Series::new("single", vec![(1.0, 1.0)], LineStyle::solid()),
        Series::new(
            "",
            vec![(1.0, 1.0), (1.0, 1.0)],
            LineStyle::solid().width(0),
        ),
    ];
    let plot = LinePlot {
        title: "",
        x_label: "",
        y_label: "",
        series: &series,
        hlines: &[(f64::NAN, "nan line")],
        vlines: &[(f64::INFINITY, "inf line")],
    };
    line_plot(&dir.join("degenerate"), &plot).expect("degenerate line plot");
    let empty = LinePlot {
        series: &[],
        ..plot
    };
    line_plot(&dir.join("empty"), &empty).expect("empty line plot");
    assert!(matches!(
        stacked_line_plots(&dir.join("none"), "t", &[]),
        Err(PlotError::InvalidInput(_))
    ));
    let too_many = vec![plot; MAX_PANELS + 1];
    assert!(matches!(
        stacked_line_plots(&dir.join("many"), "t", &too_many),
        Err(PlotError::InvalidInput(_))
    ));
    let huge = [Series::new(
        "huge",
        vec![(0.0, -f64::MAX), (1.0, f64::MAX)],
        LineStyle::solid(),
    )];
    let e = line_plot(
        &dir.join("huge"),
        &LinePlot {
            series: &huge,
            ..plot
        },
    );
    assert!(matches!(e, Err(PlotError::Draw { .. })), "{e:?}");

    // Heatmaps: all None, one cell, constant values, bad shapes.
    let all_none = vec![vec![None; 3]; 2];
    let base = Heatmap {
        title: "h",
        x_label: "x",
        y_label: "y",
        x: &[1.0, 2.0, 3.0],
        y: &[2.0, 1.0],
        values: &all_none,
        value_label: "v",
        marked: &[],
        marked_label: "m",
        contours: &[],
        marker: None,
    };
    heatmap(&dir.join("none"), &base).expect("all-None heatmap");
    let one = vec![vec![Some(4.0)]];
    let marked_one = vec![vec![true]];
    heatmap(
        &dir.join("one"),
        &Heatmap {
            x: &[0.0],
            y: &[7.0],
            values: &one,
            marked: &marked_one,
            ..base
        },
    )
    .expect("1x1 heatmap");
    let constant = vec![vec![Some(3.0); 3]; 2];
    heatmap(
        &dir.join("const"),
        &Heatmap {
            values: &constant,
            ..base
        },
    )
    .expect("constant");
    // Contours at, below and above a constant, and on a single cell, draw
    // nothing or the grid's edge, never fail.
    for level in [2.0, 3.0, 4.0, f64::NAN] {
        for (x, y, values) in [
            (&[1.0, 2.0, 3.0][..], &[2.0, 1.0][..], &constant),
            (&[0.0][..], &[7.0][..], &one),
        ] {
            heatmap(
                &dir.join("contours"),
                &Heatmap {
                    x,
                    y,
                    values,
                    contours: &[(level, "c")],
                    marker: Some(((x[0], y[0]), "p")),
                    ..base
                },
            )
            .expect("contours of a constant");
        }
    }
    let short_row = vec![vec![Some(1.0); 3], vec![Some(1.0); 2]];
    assert!(matches!(
        heatmap(
            &dir.join("bad"),
            &Heatmap {
                values: &short_row,
                ..base
            }
        ),
        Err(PlotError::InvalidInput(_))
    ));
    assert!(matches!(
        heatmap(
            &dir.join("bad"),
            &Heatmap {
                x: &[1.0, 1.0, 2.0],
                ..base
            }
        ),
        Err(PlotError::InvalidInput(_))
    ));
    let bad_marks = vec![vec![true; 3]];
    assert!(matches!(
        heatmap(
            &dir.join("bad"),
            &Heatmap {
                marked: &bad_marks,
                ..base
            }
        ),
        Err(PlotError::InvalidInput(_))
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stem_without_file_name_is_rejected() {
    let series = force_series();
    let plot = LinePlot {
        title: "t",
        x_label: "x",
        y_label: "y",
        series: &series,
        hlines: &[],
        vlines: &[],
    };
    let dir = std::env::temp_dir();
    let with_slash = PathBuf::from(format!("{}/", dir.display()));
    assert!(matches!(
        line_plot(&with_slash, &plot),
        Err(PlotError::InvalidStem(_))
    ));
    assert!(matches!(
        line_plot(&dir.join(".."), &plot),
        Err(PlotError::InvalidStem(_))
    ));
}

#[test]
fn significant_digits() {
    assert_eq!(format_sig(0.0, 3), "0");
    assert_eq!(format_sig(1.23456, 3), "1.23");
    assert_eq!(format_sig(12.345, 3), "12.3");
    assert_eq!(format_sig(123.45, 3), "123");
    assert_eq!(format_sig(1234.5, 3), "1230");
    assert_eq!(format_sig(-0.012345, 3), "-0.0123");
    assert_eq!(format_sig(9.996, 3), "10.0");
    assert_eq!(format_sig(99.96, 3), "100");
    assert_eq!(format_sig(123_456.0, 3), "1.23e5");
    assert_eq!(format_sig(0.000_123_4, 3), "1.23e-4");
}
