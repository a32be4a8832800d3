//! Cutting a trial into swings (toe-off to the next heel contact) and writing
//! each in the model's gait-file format.

use std::fmt::Write;

use swingknee_model::gait_data::REQUIRED_COLUMNS;
use swingknee_model::GaitTable;

use crate::events::Events;
use crate::kinematics::Kinematics;
use crate::GaitError;

/// Fewest frames of a swing (toe-off and heel contact included): what the
/// model's not-a-knot splines need.
pub const MIN_FRAMES: usize = 4;

/// One swing of the trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Swing {
    /// 1, 2, ... in the order of the trial.
    pub number: usize,
    /// Toe-off, frame index (0-based).
    pub toe_off: usize,
    /// Heel contact, frame index (0-based).
    pub heel_contact: usize,
    /// Toe-off to heel contact, s.
    pub duration: f64,
    /// The model's inputs over the swing (time from toe-off).
    pub table: GaitTable,
    /// Thigh angular velocity, rad/s, per sample (not a model input; kept
    /// for the file and the checks).
    pub thigh_omega: Vec<f64>,
    /// Knee flexion, rad, per sample.
    pub knee: Vec<f64>,
}

/// The pairs (toe-off, next heel contact) with no other toe-off between.
pub fn pairs(events: &Events) -> Vec<(usize, usize)> {
    events
        .toe_offs
        .iter()
        .enumerate()
        .filter_map(|(k, &to)| {
            let hc = *events.heel_contacts.iter().find(|&&hc| hc > to)?;
            let next_to = events.toe_offs.get(k + 1).copied().unwrap_or(usize::MAX);
            (hc < next_to).then_some((to, hc))
        })
        .collect()
}

/// Every complete swing of `pairs`; `events` lists the events found, for
/// the message when there is none.
pub fn cut(
    pairs: &[(usize, usize)],
    k: &Kinematics,
    rate: f64,
    events: &str,
) -> Result<Vec<Swing>, GaitError> {
    let swings: Vec<Swing> = pairs
        .iter()
        .filter(|(to, hc)| hc + 1 - to >= MIN_FRAMES && *hc < k.thigh.len())
        .enumerate()
        .map(|(i, &(to, hc))| {
            let range = to..=hc;
            let table = GaitTable {
                time: range.clone().map(|j| (j - to) as f64 / rate).collect(),
                thigh_angle: k.thigh[range.clone()].to_vec(),
                hip_acceleration_x: k.hip_ax[range.clone()].to_vec(),
                hip_acceleration_y: k.hip_ay[range.clone()].to_vec(),
                shank_angle: k.shank[range.clone()].to_vec(),
                shank_angular_velocity: k.shank_omega[range.clone()].to_vec(),
            };
            Swing {
                number: i + 1,
                toe_off: to,
                heel_contact: hc,
                duration: (hc - to) as f64 / rate,
                table,
                thigh_omega: k.thigh_omega[range.clone()].to_vec(),
                knee: k.knee[range].to_vec(),
            }
        })
        .collect();
    if swings.is_empty() {
        return Err(GaitError::NoSwing {
            events: events.to_string(),
        });
    }
    Ok(swings)
}

impl Swing {
    /// The swing as a gait file: `frame` (the trial file's numbering),
    /// the columns the model reads ([`REQUIRED_COLUMNS`]), then
    /// `thigh_omega_rad_s`, `knee_flex_rad` and `knee_flex_deg` for the
    /// reader. Numbers are written in Rust's shortest round-trip form.
    pub fn to_csv(&self, first_frame: usize) -> String {
        let t = &self.table;
        let mut out = format!(
            "frame,{},thigh_omega_rad_s,knee_flex_rad,knee_flex_deg\n",
            REQUIRED_COLUMNS.join(",")
        );
        for i in 0..t.time.len() {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{}",
                first_frame + self.toe_off + i,
                t.time[i],
                t.thigh_angle[i],
                t.hip_acceleration_x[i],
                t.hip_acceleration_y[i],
                t.shank_angle[i],
                t.shank_angular_velocity[i],
                self.thigh_omega[i],
                self.knee[i],
                self.knee[i].to_degrees()
            );
        }
        out
    }
}
