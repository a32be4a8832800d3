//! Normal gait: Winter's walking trial (Appendix A, first right swing), shipped
//! with the crate (`data/winter_swing.csv`, provenance in `data/PROVENANCE.md`),
//! or any file with the same columns.

use crate::spline::CubicSpline;
use crate::thigh::SampledThigh;
use crate::{ModelError, ShankState};

/// `data/winter_swing.csv`: toe-off (frame 1) to heel contact (frame 28).
pub const WINTER_SWING_CSV: &str = include_str!("../data/winter_swing.csv");

/// Winter's stride, heel contact to heel contact (frames 28 to 97), s.
pub const WINTER_STRIDE_PERIOD: f64 = 69.0 * 0.0143;

/// The columns a gait file must have (others are ignored).
pub const REQUIRED_COLUMNS: [&str; 6] = [
    "time_from_toe_off_s",
    "thigh_angle_rad",
    "hip_ax_m_s2",
    "hip_ay_m_s2",
    "shank_angle_rad",
    "shank_omega_rad_s",
];

/// A swing's samples: time from toe-off (s), segment angles (rad, from the
/// downward vertical, positive forward), shank angular velocity (rad/s) and hip
/// accelerations (m/s^2, y up).
#[derive(Debug, Clone, PartialEq)]
pub struct GaitTable {
    /// Time from toe-off, s, strictly increasing.
    pub time: Vec<f64>,
    /// Thigh angle, rad.
    pub thigh_angle: Vec<f64>,
    /// Hip horizontal acceleration, m/s^2.
    pub hip_acceleration_x: Vec<f64>,
    /// Hip vertical acceleration, m/s^2.
    pub hip_acceleration_y: Vec<f64>,
    /// Shank angle, rad.
    pub shank_angle: Vec<f64>,
    /// Shank angular velocity (tabulated), rad/s.
    pub shank_angular_velocity: Vec<f64>,
}

impl GaitTable {
    /// Winter's first right swing, as shipped.
    pub fn winter() -> Self {
        Self::from_csv(WINTER_SWING_CSV).expect("the embedded Winter data parses")
    }

    /// Parses a CSV with (at least) [`REQUIRED_COLUMNS`]; every value must be a
    /// finite number and time must increase strictly.
    pub fn from_csv(text: &str) -> Result<Self, ModelError> {
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let headers = reader
            .headers()
            .map_err(|e| ModelError::BadSamples(format!("cannot read the header row: {e}")))?
            .clone();
        let mut index = [0usize; 6];
        for (slot, name) in index.iter_mut().zip(REQUIRED_COLUMNS) {
            *slot = headers
                .iter()
                .position(|h| h.trim() == name)
                .ok_or_else(|| {
                    ModelError::BadSamples(format!(
                        "missing column '{name}' (needed: {})",
                        REQUIRED_COLUMNS.join(", ")
                    ))
                })?;
        }
        let mut columns: [Vec<f64>; 6] = Default::default();
        for (row, record) in reader.records().enumerate() {
            let record =
                record.map_err(|e| ModelError::BadSamples(format!("row {}: {e}", row + 2)))?;
            for (col, &i) in index.iter().enumerate() {
                let field = record.get(i).unwrap_or("").trim();
                let value: f64 = field.parse().map_err(|_| {
                    ModelError::BadSamples(format!(
                        "row {}, column '{}': '{field}' is not a number",
                        row + 2,
                        REQUIRED_COLUMNS[col]
                    ))
                })?;
                if !value.is_finite() {
                    return Err(ModelError::BadSamples(format!(
                        "row {}, column '{}': {value} is not finite",
                        row + 2,
                        REQUIRED_COLUMNS[col]
                    )));
                }
                columns[col].push(value);
            }
        }
        let [time, thigh_angle, hip_acceleration_x, hip_acceleration_y, shank_angle, shank_angular_velocity] =
            columns;
        let table = Self {
            time,
            thigh_angle,
            hip_acceleration_x,
            hip_acceleration_y,
            shank_angle,
            shank_angular_velocity,
        };
        // Surface ordering and size problems now rather than at first use.
        table.thigh()?;
        Ok(table)
    }

    /// The thigh motion of this table (not-a-knot splines).
    pub fn thigh(&self) -> Result<SampledThigh, ModelError> {
        SampledThigh::new(
            &self.time,
            &self.thigh_angle,
            &self.hip_acceleration_x,
            &self.hip_acceleration_y,
        )
    }

    /// The shank's state at the first sample (toe-off), from the tabulated angle
    /// and angular velocity, the damper at rest.
    pub fn toe_off_state(&self) -> ShankState {
        ShankState {
            t: self.time[0],
            shank_angle: self.shank_angle[0],
            shank_angular_velocity: self.shank_angular_velocity[0],
            damper: crate::DamperState::RELAXED,
        }
    }

    /// Heel contact: the last sample's time, s.
    pub fn end_time(&self) -> f64 {
        self.time[self.time.len() - 1]
    }

    /// The normal (measured) knee and shank trajectories.
    pub fn normal(&self) -> Result<NormalGait, ModelError> {
        let knee: Vec<f64> = self
            .thigh_angle
            .iter()
            .zip(&self.shank_angle)
            .map(|(t, s)| t - s)
            .collect();
        Ok(NormalGait {
            knee: CubicSpline::not_a_knot(&self.time, &knee)?,
            shank: CubicSpline::not_a_knot(&self.time, &self.shank_angle)?,
        })
    }
}

/// The measured swing that the prosthetic knee should follow: not-a-knot
/// splines of knee flexion (thigh - shank, rad) and shank angle (rad).
#[derive(Debug, Clone, PartialEq)]
pub struct NormalGait {
    knee: CubicSpline,
    shank: CubicSpline,
}

impl NormalGait {
    /// Knee flexion, rad, and its rate, rad/s.
    pub fn knee(&self, t: f64) -> [f64; 2] {
        let [v, d, _] = self.knee.evaluate(t);
        [v, d]
    }

    /// Shank angle, rad, and angular velocity, rad/s.
    pub fn shank(&self, t: f64) -> [f64; 2] {
        let [v, d, _] = self.shank.evaluate(t);
        [v, d]
    }

    /// The samples' time span, s.
    pub fn domain(&self) -> (f64, f64) {
        self.knee.domain()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn winter_table_is_the_first_swing() {
        let w = GaitTable::winter();
        assert_eq!(w.time.len(), 28);
        assert!((w.end_time() - 0.3861).abs() < 1e-9);
        assert_eq!(w.toe_off_state().shank_angle, -0.876155);
        assert_eq!(w.toe_off_state().shank_angular_velocity, -2.41);
        // The splines span the samples, toe-off to the last frame.
        assert_eq!(w.normal().unwrap().domain(), (0.0, w.end_time()));
    }

    #[test]
    fn bad_files_are_refused_with_the_reason() {
        let err = |t: &str| GaitTable::from_csv(t).unwrap_err().to_string();
        assert!(err("time_from_toe_off_s,thigh_angle_rad\n0,0\n")
            .contains("missing column 'hip_ax_m_s2'"));
        let header = REQUIRED_COLUMNS.join(",");
        let rows = "0,0,0,0,0,0\n0.1,0,0,0,0,0\n0.2,0,0,0,0,0\n0.3,0,0,0,0,0\n";
        assert!(GaitTable::from_csv(&format!("{header}\n{rows}")).is_ok());
        assert!(err(&format!("{header}\n{rows}0.4,NaN,0,0,0,0\n")).contains("not finite"));
        assert!(err(&format!("{header}\n{rows}0.25,0,0,0,0,0\n")).contains("increase strictly"));
        assert!(err(&format!("{header}\n{rows}0.4,x,0,0,0,0\n")).contains("'x' is not a number"));
    }
}
