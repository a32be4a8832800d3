//! Marker trajectories exported to CSV, one row a frame, with named columns.
//!
//! Marker columns are `NAME_x`, `NAME_y` and optionally `NAME_z`, each with an
//! optional unit suffix (`_mm`, `_cm`, `_m`), e.g. `hip_x_cm` (Winter's Table
//! A.1 as shipped in `data/winter_raw_markers.csv`) or `RKNE_z_mm`; `.`, `:`
//! or a space may stand for `_`. A `time_s` (or `time`) column gives the rate,
//! a `frame` column the frame numbers; other columns are ignored. Empty cells
//! and `NaN` are gaps. Files with only x and y are planar: y up, x along the
//! walk.

use std::collections::BTreeMap;

use crate::trial::{Marker, SignedAxis, Trial, Units};
use crate::GaitError;

/// What the caller knows that the file may not say.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CsvHints {
    /// Units of columns without a unit suffix.
    pub units: Option<Units>,
    /// Sampling rate, Hz (overrides the time column).
    pub rate: Option<f64>,
}

/// A header that names a marker coordinate.
struct Coordinate {
    marker: String,
    axis: usize,
    units: Option<Units>,
}

fn parse_header(header: &str) -> Option<Coordinate> {
    let h = header.trim().replace(['.', ':', ' '], "_");
    let (rest, units) = match h.rsplit_once('_') {
        Some((rest, u)) if u.parse::<Units>().is_ok() && rest.contains('_') => {
            (rest.to_string(), u.parse::<Units>().ok())
        }
        _ => (h.clone(), None),
    };
    let (marker, axis) = rest.rsplit_once('_')?;
    let axis = match axis.to_ascii_lowercase().as_str() {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => return None,
    };
    if marker.is_empty() {
        return None;
    }
    Some(Coordinate {
        marker: marker.to_string(),
        axis,
        units,
    })
}

/// Reads a marker CSV; `what` names the file in messages.
pub fn read_csv(text: &str, what: &str, hints: CsvHints) -> Result<Trial, GaitError> {
    let read_error = |reason: String| GaitError::Read {
        what: format!("{what} as a marker CSV"),
        reason,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| read_error(format!("no header row ({e})")))?
        .clone();
    let find = |names: &[&str]| {
        headers
            .iter()
            .position(|h| names.iter().any(|n| h.eq_ignore_ascii_case(n)))
    };
    let time_col = find(&["time_s", "time"]);
    let frame_col = find(&["frame"]);
    let coords: Vec<(usize, Coordinate)> = headers
        .iter()
        .enumerate()
        .filter_map(|(i, h)| parse_header(h).map(|c| (i, c)))
        .collect();
    if coords.is_empty() {
        return Err(GaitError::Format(format!(
            "{what} has no marker columns: name them NAME_x, NAME_y (and NAME_z), e.g. hip_x_mm"
        )));
    }
    // Marker order: first appearance in the header.
    let mut order: Vec<String> = Vec::new();
    let mut columns: BTreeMap<(String, usize), (usize, f64)> = BTreeMap::new();
    for (i, c) in &coords {
        let scale = match c.units.or(hints.units) {
            Some(u) => u.to_metres(),
            None => {
                return Err(GaitError::Format(format!(
                    "column {:?} of {what} does not say its unit: name it like {}_{}_mm, or pass --units mm|cm|m",
                    headers.get(*i).unwrap_or(""),
                    c.marker,
                    ['x', 'y', 'z'][c.axis]
                )))
            }
        };
        if !order.iter().any(|m| m == &c.marker) {
            order.push(c.marker.clone());
        }
        columns.insert((c.marker.clone(), c.axis), (*i, scale));
    }
    let planar = !coords.iter().any(|(_, c)| c.axis == 2);
    for m in &order {
        let needed: &[usize] = if planar { &[0, 1] } else { &[0, 1, 2] };
        if let Some(&axis) = needed
            .iter()
            .find(|&&a| !columns.contains_key(&(m.clone(), a)))
        {
            return Err(GaitError::Format(format!(
                "marker {m:?} of {what} has no {} column: every marker needs {}",
                ['x', 'y', 'z'][axis],
                if planar { "x and y" } else { "x, y and z" }
            )));
        }
    }

    let mut positions: Vec<Vec<[f64; 3]>> = vec![Vec::new(); order.len()];
    let mut times = Vec::new();
    let mut first_frame = None;
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| read_error(format!("row {}: {e}", row + 2)))?;
        let number = |col: usize| -> Result<f64, GaitError> {
            let field = record.get(col).unwrap_or("");
            if field.is_empty() || field.eq_ignore_ascii_case("nan") {
                return Ok(f64::NAN);
            }
            field.parse::<f64>().map_err(|_| {
                GaitError::Format(format!(
                    "row {}, column {:?} of {what}: {field:?} is not a number",
                    row + 2,
                    headers.get(col).unwrap_or("")
                ))
            })
        };
        if let Some(c) = time_col {
            times.push(number(c)?);
        }
        if first_frame.is_none() {
            first_frame = Some(match frame_col {
                Some(c) => number(c)?,
                None => 1.0,
            });
        }
        for (k, m) in order.iter().enumerate() {
            let mut p = [0.0; 3];
            for (axis, slot) in p.iter_mut().enumerate() {
                if let Some(&(col, scale)) = columns.get(&(m.clone(), axis)) {
                    *slot = number(col)? * scale;
                }
            }
            positions[k].push(p);
        }
    }
    let frames = positions[0].len();
    if frames < 2 {
        return Err(GaitError::Format(format!(
            "{what} has {frames} frame(s): a trial needs at least one whole swing"
        )));
    }
    let rate = match hints.rate {
        Some(r) => r,
        None if time_col.is_some() => rate_from_times(&times, what)?,
        None => {
            return Err(GaitError::Format(format!(
                "{what} has no time_s column: add one, or give the sampling rate with --rate HZ"
            )))
        }
    };
    let first_frame = first_frame.unwrap_or(1.0);
    if !(first_frame.is_finite() && first_frame >= 0.0 && first_frame.fract() == 0.0) {
        return Err(GaitError::Format(format!(
            "the first frame number of {what} is {first_frame}: frame numbers must be whole"
        )));
    }
    Ok(Trial {
        rate,
        first_frame: first_frame as usize,
        markers: order
            .into_iter()
            .zip(positions)
            .map(|(name, positions)| Marker { name, positions })
            .collect(),
        up: planar.then_some(SignedAxis {
            index: 1,
            sign: 1.0,
        }),
        planar,
    })
}

/// The rate of evenly spaced times, Hz. Times may be rounded (Winter's are to
/// the millisecond at 14.3 ms a frame), so each must lie within a quarter
/// frame of the even grid; a dropped or repeated frame does not.
fn rate_from_times(times: &[f64], what: &str) -> Result<f64, GaitError> {
    let n = times.len();
    let dt = (times[n - 1] - times[0]) / (n - 1) as f64;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(GaitError::Format(format!(
            "the time_s column of {what} does not increase: fix it, or give --rate HZ"
        )));
    }
    if let Some(i) = (0..n).find(|&i| (times[i] - times[0] - i as f64 * dt).abs() > 0.25 * dt) {
        return Err(GaitError::Format(format!(
            "the time_s column of {what} is not evenly spaced at row {} ({} s): export the trial without dropped frames, or give --rate HZ",
            i + 2,
            times[i]
        )));
    }
    Ok(1.0 / dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn winter_table_a1_reads_in_metres() {
        let t = read_csv(crate::WINTER_RAW_MARKERS_CSV, "winter", CsvHints::default()).unwrap();
        assert_eq!(t.frames(), 106);
        assert!(t.planar);
        assert_eq!(t.first_frame, 1);
        // 105 intervals over Winter's time column's 1.501 s (ms-rounded).
        assert!((t.rate - 105.0 / 1.501).abs() < 1e-9, "{}", t.rate);
        let hip = t.marker("hip").unwrap().positions[0];
        assert!((hip[0] - 0.4494).abs() < 1e-15 && (hip[1] - 0.7858).abs() < 1e-15);
        assert_eq!(hip[2], 0.0);
        assert_eq!(t.markers.len(), 8);
    }

    #[test]
    fn units_rate_and_gaps() {
        let text = "frame,time,a_x,a_y,a_z\n5,0.00,1,2,3\n6,0.01,,2,3\n7,0.02,1,2,3\n";
        let err = read_csv(text, "f", CsvHints::default()).unwrap_err();
        assert!(err.to_string().contains("--units"), "{err}");
        let t = read_csv(
            text,
            "f",
            CsvHints {
                units: Some(Units::Millimetre),
                rate: None,
            },
        )
        .unwrap();
        assert_eq!(t.first_frame, 5);
        assert!((t.rate - 100.0).abs() < 1e-9);
        assert!(!t.planar && t.up.is_none());
        assert!(t.markers[0].positions[1][0].is_nan());
        assert_eq!(t.markers[0].positions[2], [1e-3, 2e-3, 3e-3]);
        let uneven = "time_s,a_x_m,a_y_m\n0,0,0\n0.01,0,0\n0.03,0,0\n0.04,0,0\n0.05,0,0\n";
        assert!(read_csv(uneven, "f", CsvHints::default())
            .unwrap_err()
            .to_string()
            .contains("not evenly spaced at row 4"));
        let no_time = "a_x_m,a_y_m\n0,0\n0,0\n";
        assert!(read_csv(no_time, "f", CsvHints::default())
            .unwrap_err()
            .to_string()
            .contains("--rate"));
        let half = "time_s,a_x_m,a_y_m,b_x_m\n0,0,0,0\n1,0,0,0\n";
        assert!(read_csv(half, "f", CsvHints::default())
            .unwrap_err()
            .to_string()
            .contains("\"b\" of f has no y column"));
    }
}
