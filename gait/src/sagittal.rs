//! The sagittal plane: every needed marker as (forward, up) coordinates, m.
//!
//! Up is the file's vertical axis (C3D `POINT:Y_SCREEN`, y of a 2-D CSV) or
//! `--up`; forward is `--forward`, else the horizontal laboratory axis along
//! which the hip marker travels farthest, signed in the direction of travel.
//! Angles measured in this plane from the downward vertical toward forward
//! are the model's, whichever side the leg is on.

use crate::markers::{MarkerMap, ROLES};
use crate::trial::{SignedAxis, Trial};
use crate::GaitError;

/// Least hip travel, m, for the walking direction to be found from it.
pub const MIN_TRAVEL: f64 = 0.2;

/// The five markers of [`ROLES`] in the sagittal plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Sagittal {
    /// The file's labels of the roles.
    pub names: [String; 5],
    /// Per role, forward coordinate per frame, m.
    pub forward: [Vec<f64>; 5],
    /// Per role, upward coordinate per frame, m.
    pub up: [Vec<f64>; 5],
    /// The laboratory axis taken as forward.
    pub forward_axis: SignedAxis,
    /// The laboratory axis taken as up.
    pub up_axis: SignedAxis,
}

/// Projects the trial's role markers; refuses gaps.
pub fn project(
    trial: &Trial,
    map: &MarkerMap,
    forward: Option<SignedAxis>,
    up: Option<SignedAxis>,
) -> Result<Sagittal, GaitError> {
    let markers = map.resolve(trial)?;
    for (role, m) in ROLES.iter().zip(markers) {
        if let Some(first) = m
            .positions
            .iter()
            .position(|p| p.iter().any(|v| !v.is_finite()))
        {
            let frames = m.positions[first..]
                .iter()
                .take_while(|p| p.iter().any(|v| !v.is_finite()))
                .count();
            return Err(GaitError::Gap {
                role,
                name: m.name.clone(),
                frames,
                first: trial.first_frame + first,
                last: trial.first_frame + first + frames - 1,
            });
        }
    }
    let up_axis = match up.or(trial.up) {
        Some(a) => a,
        None if trial.planar => SignedAxis {
            index: 1,
            sign: 1.0,
        },
        None => SignedAxis {
            index: 2,
            sign: 1.0,
        },
    };
    let forward_axis = match forward {
        Some(a) if a.index == up_axis.index => {
            return Err(GaitError::Invalid(format!(
                "--forward {a} is the vertical axis {up_axis}: give a horizontal one"
            )))
        }
        Some(a) => a,
        None => walking_direction(&markers[0].positions, up_axis, trial.planar)?,
    };
    let per_role = |axis: SignedAxis| {
        let v: Vec<Vec<f64>> = markers
            .iter()
            .map(|m| m.positions.iter().map(|&p| axis.of(p)).collect())
            .collect();
        [
            v[0].clone(),
            v[1].clone(),
            v[2].clone(),
            v[3].clone(),
            v[4].clone(),
        ]
    };
    Ok(Sagittal {
        names: markers.map(|m| m.name.clone()),
        forward: per_role(forward_axis),
        up: per_role(up_axis),
        forward_axis,
        up_axis,
    })
}

fn walking_direction(
    hip: &[[f64; 3]],
    up: SignedAxis,
    planar: bool,
) -> Result<SignedAxis, GaitError> {
    let (first, last) = (hip[0], hip[hip.len() - 1]);
    let horizontal: Vec<usize> = (0..if planar { 2 } else { 3 })
        .filter(|&i| i != up.index)
        .collect();
    let &index = horizontal
        .iter()
        .max_by(|&&a, &&b| {
            (last[a] - first[a])
                .abs()
                .total_cmp(&(last[b] - first[b]).abs())
        })
        .expect("a horizontal axis");
    let travel = last[index] - first[index];
    if travel.abs() < MIN_TRAVEL {
        return Err(GaitError::Invalid(format!(
            "the hip marker travels only {:.3} m, too little to tell the walking direction (treadmill?): give it with --forward AXIS, e.g. --forward +x",
            travel.abs()
        )));
    }
    Ok(SignedAxis {
        index,
        sign: travel.signum(),
    })
}
