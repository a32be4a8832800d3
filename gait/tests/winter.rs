//! The pipeline on Winter's raw markers (Table A.1) against his own processing
//! of them (Tables A.2 to A.4, `data/winter_gait.csv`) and his event labels.
//!
//! Tolerances. Winter's tables are rounded to 0.1 deg, 0.1 m/s^2 and 0.1 mm,
//! so agreement to about half those steps is the best possible. Swing 2
//! (frames 70-97) lies inside the record: at Winter's 6 Hz it is reproduced
//! to the tables' rounding. At the cutoff our residual analysis picks (6.5 Hz)
//! it differs by what half a hertz more lets through. Swing 1 starts at the
//! record's first frame, where Winter had data (or padding) that the table
//! does not show: its first 3 frames carry the filter's end transient and are
//! compared only loosely, the rest to a few tenths of a degree.

use std::f64::consts::PI;

use swingknee_gait::{process, read_csv, CsvHints, CutoffSource, Options, Processed};
use swingknee_model::GaitTable;

const WINTER_GAIT: &str = include_str!("../data/winter_gait.csv");

/// A column of winter_gait.csv (106 frames).
fn winter(column: &str) -> Vec<f64> {
    let mut r = csv::Reader::from_reader(WINTER_GAIT.as_bytes());
    let i = r
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == column)
        .unwrap();
    r.records()
        .map(|rec| rec.unwrap()[i].parse().unwrap())
        .collect()
}

fn run(cutoff: Option<f64>) -> Processed {
    let trial = read_csv(
        swingknee_gait::WINTER_RAW_MARKERS_CSV,
        "Table A.1",
        CsvHints::default(),
    )
    .unwrap();
    process(
        &trial,
        &Options {
            cutoff,
            ..Options::default()
        },
    )
    .unwrap()
}

/// Largest |a - b| * scale over frames `first..=last` (Winter's numbering).
fn max_diff(a: &[f64], b: &[f64], first: usize, last: usize, scale: f64) -> f64 {
    (first - 1..last)
        .map(|i| ((a[i] - b[i]) * scale).abs())
        .fold(0.0, f64::max)
}

/// [thigh deg, knee deg, shank omega rad/s, hip ax, hip ay m/s^2] worst
/// differences over the frames.
fn differences(p: &Processed, first: usize, last: usize) -> [f64; 5] {
    let k = &p.kinematics;
    let deg = 180.0 / PI;
    [
        max_diff(&k.thigh, &winter("thigh_angle_rad"), first, last, deg),
        max_diff(&k.knee, &winter("knee_flex_rad"), first, last, deg),
        max_diff(
            &k.shank_omega,
            &winter("shank_omega_rad_s"),
            first,
            last,
            1.0,
        ),
        max_diff(&k.hip_ax, &winter("hip_ax_m_s2"), first, last, 1.0),
        max_diff(&k.hip_ay, &winter("hip_ay_m_s2"), first, last, 1.0),
    ]
}

fn assert_within(what: &str, got: [f64; 5], limits: [f64; 5]) {
    println!(
        "{what}: thigh {:.3} deg, knee {:.3} deg, shank omega {:.3} rad/s, hip ax {:.3}, ay {:.3} m/s^2",
        got[0], got[1], got[2], got[3], got[4]
    );
    for (i, name) in ["thigh", "knee", "shank omega", "hip ax", "hip ay"]
        .iter()
        .enumerate()
    {
        assert!(
            got[i] < limits[i],
            "{what}: {name} differs by {} (limit {})",
            got[i],
            limits[i]
        );
    }
}

#[test]
fn events_are_winters_labels() {
    // Winter: toe-off frames 1 and 70, heel contact 28 and 97 (force plate).
    let p = run(None);
    let frames = |v: &[usize]| v.iter().map(|i| i + 1).collect::<Vec<_>>();
    assert_eq!(frames(&p.events.toe_offs), [1, 70]);
    assert_eq!(frames(&p.events.heel_contacts), [28, 97]);
    assert_eq!(p.swings.len(), 2);
    for s in &p.swings {
        // 27 intervals at 69.95 Hz.
        assert!((s.duration - 27.0 / p.rate).abs() < 1e-12);
        assert_eq!(s.table.time.len(), 28);
    }
}

#[test]
fn residual_analysis_lands_near_winters_cutoff() {
    let p = run(None);
    let CutoffSource::Residual(each) = &p.cutoff_source else {
        panic!("the cutoff was not chosen by residual analysis");
    };
    println!("cutoff {} Hz from {each:?}", p.cutoff);
    // Winter filtered this trial at 6 Hz; the analysis is a judgment of where
    // noise begins, so 1 Hz either way is agreement.
    assert!((p.cutoff - 6.0).abs() <= 1.0, "{}", p.cutoff);
    assert_eq!(each.len(), 6);
}

#[test]
fn at_winters_6_hz_swing_2_is_winters_to_rounding() {
    let p = run(Some(6.0));
    assert_within(
        "6 Hz, frames 70-97",
        differences(&p, 70, 97),
        [0.15, 0.3, 0.1, 0.2, 0.2],
    );
    assert_within(
        "6 Hz, frames 4-28",
        differences(&p, 4, 28),
        [0.5, 0.6, 0.3, 1.5, 1.5],
    );
    assert_within(
        "6 Hz, frames 1-3",
        differences(&p, 1, 3),
        [0.6, 1.0, 1.5, 2.5, 4.0],
    );
}

#[test]
fn at_the_residual_cutoff_both_swings_agree() {
    let p = run(None);
    assert_within(
        "residual cutoff, frames 70-97",
        differences(&p, 70, 97),
        [0.2, 0.5, 0.3, 1.0, 1.0],
    );
    assert_within(
        "residual cutoff, frames 4-28",
        differences(&p, 4, 28),
        [0.5, 0.5, 0.3, 1.0, 1.0],
    );
}

#[test]
fn a_swing_file_reads_back_as_the_same_table() {
    let p = run(None);
    for s in &p.swings {
        let text = s.to_csv(p.first_frame);
        assert!(text.starts_with(&format!(
            "frame,{}",
            swingknee_model::gait_data::REQUIRED_COLUMNS.join(",")
        )));
        assert_eq!(GaitTable::from_csv(&text).unwrap(), s.table);
    }
}

#[test]
fn the_toe_off_state_is_winters_inside_the_record_only() {
    // The shank's state at toe-off starts every simulation. Inside the
    // record (frame 70) it is Winter's to his rounding; at the record's first
    // frame the filter's end padding and one-sided differences cannot see
    // what came before, and the velocity is far off.
    let p = run(None);
    let (angle, omega) = (winter("shank_angle_rad"), winter("shank_omega_rad_s"));
    let off = |s: usize| {
        let state = p.swings[s].table.toe_off_state();
        let i = p.swings[s].toe_off;
        (
            (state.shank_angle - angle[i]).abs().to_degrees(),
            (state.shank_angular_velocity - omega[i]).abs(),
        )
    };
    let (a1, w1) = off(0);
    let (a2, w2) = off(1);
    println!("toe-off shank state vs Winter: swing 1 {a1:.3} deg, {w1:.3} rad/s; swing 2 {a2:.3} deg, {w2:.3} rad/s");
    assert!(a2 < 0.2 && w2 < 0.1, "swing 2: {a2} deg, {w2} rad/s");
    assert!(w1 > 0.5 && w1 < 1.2, "swing 1: {w1} rad/s");
}
