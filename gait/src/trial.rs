//! A motion-capture trial as read from a file: marker positions in metres in
//! the laboratory's own axes, the sampling rate, and what the file said about
//! its axes. Turning it into the sagittal plane is [`crate::sagittal`]'s job.

use std::fmt;
use std::str::FromStr;

use crate::GaitError;

/// Length units of marker coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// Millimetres (the C3D default of most labs).
    Millimetre,
    /// Centimetres (Winter's Table A.1).
    Centimetre,
    /// Metres.
    Metre,
}

impl Units {
    /// Metres per unit.
    pub fn to_metres(self) -> f64 {
        match self {
            Units::Millimetre => 1e-3,
            Units::Centimetre => 1e-2,
            Units::Metre => 1.0,
        }
    }

    /// The unit's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Units::Millimetre => "mm",
            Units::Centimetre => "cm",
            Units::Metre => "m",
        }
    }
}

impl FromStr for Units {
    type Err = GaitError;
    fn from_str(s: &str) -> Result<Self, GaitError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "mm" => Ok(Units::Millimetre),
            "cm" => Ok(Units::Centimetre),
            "m" => Ok(Units::Metre),
            other => Err(GaitError::Invalid(format!(
                "unknown length unit {other:?}: use mm, cm or m"
            ))),
        }
    }
}

/// A laboratory axis with a direction, e.g. `+z` (up in most C3D labs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedAxis {
    /// 0 = x, 1 = y, 2 = z.
    pub index: usize,
    /// +1 or -1.
    pub sign: f64,
}

impl SignedAxis {
    /// `sign * p[index]`.
    pub fn of(self, p: [f64; 3]) -> f64 {
        self.sign * p[self.index]
    }
}

impl fmt::Display for SignedAxis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = if self.sign > 0.0 { '+' } else { '-' };
        write!(f, "{sign}{}", ['x', 'y', 'z'][self.index])
    }
}

impl FromStr for SignedAxis {
    type Err = GaitError;
    /// `x`, `+y`, `-Z`, ...
    fn from_str(s: &str) -> Result<Self, GaitError> {
        let t = s.trim().to_ascii_lowercase();
        let (sign, name) = match t.strip_prefix('-') {
            Some(rest) => (-1.0, rest),
            None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
        };
        let index = match name {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => {
                return Err(GaitError::Invalid(format!(
                    "axis {s:?} must be x, y or z with an optional sign, e.g. +z or -x"
                )))
            }
        };
        Ok(Self { index, sign })
    }
}

/// One marker's trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// The label in the file.
    pub name: String,
    /// Position per frame, m, laboratory axes; NaN where the marker is missing.
    pub positions: Vec<[f64; 3]>,
}

/// A whole trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Sampling rate, Hz.
    pub rate: f64,
    /// The file's number of the first frame (Winter and C3D count from 1).
    pub first_frame: usize,
    /// Every marker of the file.
    pub markers: Vec<Marker>,
    /// The vertical axis, when the file says it (C3D `POINT:Y_SCREEN`, or a
    /// 2-D CSV whose second coordinate is y).
    pub up: Option<SignedAxis>,
    /// Whether the file has only two coordinates (x forward or back, y up).
    pub planar: bool,
}

impl Trial {
    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.markers.first().map_or(0, |m| m.positions.len())
    }

    /// The marker with this label (case-insensitive).
    pub fn marker(&self, name: &str) -> Option<&Marker> {
        self.markers
            .iter()
            .find(|m| m.name.eq_ignore_ascii_case(name))
    }

    /// The labels, comma-separated (for messages).
    pub fn labels(&self) -> String {
        self.markers
            .iter()
            .map(|m| m.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_and_units_parse_or_say_why() {
        let z: SignedAxis = "+Z".parse().unwrap();
        assert_eq!((z.index, z.sign), (2, 1.0));
        let x: SignedAxis = "-x".parse().unwrap();
        assert_eq!(x.of([2.0, 3.0, 4.0]), -2.0);
        assert_eq!(x.to_string(), "-x");
        assert!("w"
            .parse::<SignedAxis>()
            .unwrap_err()
            .to_string()
            .contains("x, y or z"));
        assert_eq!("CM".parse::<Units>().unwrap().to_metres(), 1e-2);
        assert!("inch"
            .parse::<Units>()
            .unwrap_err()
            .to_string()
            .contains("mm, cm or m"));
    }
}
