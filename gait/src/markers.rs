//! Which of a trial's markers plays which part: `--markers
//! hip=NAME,knee=NAME,ankle=NAME,heel=NAME,toe=NAME`.
//!
//! Without a name for a role, the first label present (case-insensitive) of
//! its defaults is used. They cover Winter's Table A.1 names (`hip`, `knee`,
//! `ankle`, `heel`, `toe`) and the right-side labels of the Plug-in Gait /
//! Helen Hayes marker set (`RKNE`, `RANK`, `RHEE`, `RTOE`) and of
//! anatomical sets (`RGT`/`RTRO` greater trochanter, `RLFE` lateral femoral
//! epicondyle, `RLMAL`/`RLM` lateral malleolus, `RCAL` calcaneus, `RMT2`/`RMT1`
//! metatarsal heads). Plug-in Gait has no trochanter marker: map `hip=` to
//! the marker (or exported virtual point, e.g. `RHJC`) that stands for the
//! hip. For the left leg, map every role to its `L...` marker.

use crate::trial::{Marker, Trial};
use crate::GaitError;

/// The five roles, in the order of [`MarkerMap::names`].
pub const ROLES: [&str; 5] = ["hip", "knee", "ankle", "heel", "toe"];

/// Default labels of each role, tried in order.
pub const DEFAULTS: [&[&str]; 5] = [
    &["hip", "RGT", "RTRO", "RGTR", "RHJC", "RHIP"],
    &["knee", "RKNE", "RLFE", "RKNEE", "RLEP"],
    &["ankle", "RANK", "RLMAL", "RLM", "RANKLE"],
    &["heel", "RHEE", "RCAL", "RHEEL"],
    &["toe", "RTOE", "RMT2", "RMT1", "RTOE2"],
];

/// Names given for the roles (None: the defaults).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MarkerMap {
    /// Per role of [`ROLES`], the label given.
    pub names: [Option<String>; 5],
}

impl MarkerMap {
    /// Parses `role=NAME,...`; roles not named keep their defaults.
    pub fn parse(text: &str) -> Result<Self, GaitError> {
        let mut map = Self::default();
        for item in text.split(',').filter(|s| !s.trim().is_empty()) {
            let bad = || {
                GaitError::Invalid(format!(
                    "--markers item {item:?} must be ROLE=NAME with ROLE one of {}",
                    ROLES.join(", ")
                ))
            };
            let (role, name) = item.split_once('=').ok_or_else(bad)?;
            let i = ROLES
                .iter()
                .position(|r| r.eq_ignore_ascii_case(role.trim()))
                .ok_or_else(bad)?;
            if name.trim().is_empty() {
                return Err(bad());
            }
            map.names[i] = Some(name.trim().to_string());
        }
        Ok(map)
    }

    /// The trial's markers for the five roles, in [`ROLES`] order.
    pub fn resolve<'a>(&self, trial: &'a Trial) -> Result<[&'a Marker; 5], GaitError> {
        let mut found = Vec::with_capacity(5);
        for (i, role) in ROLES.iter().enumerate() {
            let tried: Vec<&str> = match &self.names[i] {
                Some(n) => vec![n.as_str()],
                None => DEFAULTS[i].to_vec(),
            };
            let marker = tried.iter().find_map(|n| trial.marker(n)).ok_or_else(|| {
                GaitError::MissingMarker {
                    role,
                    tried: tried.join(" or "),
                    present: trial.labels(),
                }
            })?;
            found.push(marker);
        }
        Ok([found[0], found[1], found[2], found[3], found[4]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(names: &[&str]) -> Trial {
        Trial {
            rate: 100.0,
            first_frame: 1,
            markers: names
                .iter()
                .map(|n| Marker {
                    name: n.to_string(),
                    positions: vec![[0.0; 3]; 3],
                })
                .collect(),
            up: None,
            planar: false,
        }
    }

    #[test]
    fn defaults_fit_plug_in_gait_and_names_override() {
        let t = trial(&["LKNE", "RKNE", "RANK", "RHEE", "RTOE", "RASI"]);
        let err = MarkerMap::default().resolve(&t).unwrap_err().to_string();
        assert!(err.starts_with("marker hip (hip or RGT"), "{err}");
        assert!(err.contains("--markers hip=NAME"), "{err}");
        let map = MarkerMap::parse("hip=RASI, knee=LKNE").unwrap();
        let m = map.resolve(&t).unwrap();
        assert_eq!(
            m.map(|m| m.name.as_str()),
            ["RASI", "LKNE", "RANK", "RHEE", "RTOE"]
        );
        assert!(MarkerMap::parse("thigh=X")
            .unwrap_err()
            .to_string()
            .contains("ROLE=NAME"));
        assert!(MarkerMap::parse("hip").is_err());
    }
}
