//! C3D files through the `c3dio` crate (pure Rust, no C dependency; reads
//! integer and float data of every processor type, and writes too). crates.io
//! has no other C3D reader under the names one would look for (`c3d`,
//! `ezc3d`); the Python world's ezc3d is C++ and serves here as the
//! independent writer of the round-trip test (tests/test_gait_c3d.py).
//!
//! Units come from `POINT:UNITS`, the vertical axis from `POINT:Y_SCREEN`
//! (the axis drawn upward, `+Z` in most labs); a marker whose residual word is
//! negative (the C3D mark of an invalid point) or whose coordinates are not
//! finite is a gap.

use crate::trial::{Marker, SignedAxis, Trial, Units};
use crate::GaitError;

/// Reads a C3D file's markers; `what` names the file in messages, `units`
/// is used when `POINT:UNITS` is not one of mm, cm, m.
pub fn read_c3d(bytes: &[u8], what: &str, units: Option<Units>) -> Result<Trial, GaitError> {
    let c3d = c3dio::C3d::from_bytes(bytes).map_err(|e| GaitError::Read {
        what: format!("{what} as C3D"),
        reason: format!("{e:?}"),
    })?;
    let points = &c3d.points;
    let text: String = points.units.iter().collect();
    let units = match (
        text.trim_matches(|c: char| c == '\0' || c.is_whitespace())
            .parse::<Units>(),
        units,
    ) {
        (_, Some(u)) => u,
        (Ok(u), None) => u,
        (Err(_), None) => {
            return Err(GaitError::Format(format!(
                "{what} gives POINT:UNITS {text:?}, not mm, cm or m: pass --units mm|cm|m"
            )))
        }
    };
    let scale = units.to_metres();
    let frames = points.points.rows();
    let columns = points.points.cols();
    if columns == 0 || frames < 2 {
        return Err(GaitError::Format(format!(
            "{what} has {columns} marker(s) over {frames} frame(s): it needs the leg's markers over at least one whole swing"
        )));
    }
    let markers = (0..columns)
        .map(|j| Marker {
            name: points
                .labels
                .get(j)
                .map_or_else(|| format!("marker{}", j + 1), |l| l.trim().to_string()),
            positions: (0..frames)
                .map(|i| {
                    let p = &points.points[i][j];
                    let gap = p.point.iter().any(|v| !v.is_finite())
                        || p.residual * points.scale_factor < 0.0;
                    if gap {
                        [f64::NAN; 3]
                    } else {
                        p.point.map(|v| f64::from(v) * scale)
                    }
                })
                .collect(),
        })
        .collect();
    let up = points
        .y_screen
        .and_then(|[s, a]| format!("{s}{a}").trim().parse::<SignedAxis>().ok());
    Ok(Trial {
        rate: f64::from(points.frame_rate),
        first_frame: usize::from(points.first_frame),
        markers,
        up,
        planar: false,
    })
}
