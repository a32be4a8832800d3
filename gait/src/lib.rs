//! # swingknee-gait: from motion-capture markers to the swing model's inputs
//!
//! A gait lab's trial (C3D, or markers exported to CSV: noisy, several
//! strides, no events) becomes the swings the model takes, by the standard
//! processing of biomechanics (Winter 2009, chapters 2 and 3):
//!
//! 1. [`read_c3d`] / [`read_csv`]: markers in metres, laboratory axes;
//! 2. [`sagittal`]: the hip, knee, ankle, heel and toe markers ([`MarkerMap`])
//!    as (forward, up) coordinates;
//! 3. [`residual`]: the cutoff by Winter's residual analysis, unless given;
//! 4. [`filter`]: a zero-lag 2nd-order Butterworth, forward and backward;
//! 5. [`kinematics`]: thigh and shank angles (from the downward vertical,
//!    positive forward, rad), their rates, the hip's accelerations (m/s^2);
//! 6. [`events`]: toe-off and heel contact by Zeni et al. (2008), or given;
//! 7. [`swings`]: every complete swing, written in the model's gait format.
//!
//! Pure safe Rust, no FMI: the driver's `swingknee gait` command and its
//! `--data` option use [`process`].
#![forbid(unsafe_code)]

pub mod derivative;
mod error;
pub mod events;
pub mod filter;
pub mod kinematics;
pub mod markers;
pub mod read_c3d;
pub mod read_csv;
pub mod residual;
pub mod sagittal;
pub mod swings;
pub mod trial;

pub use error::GaitError;
pub use events::Events;
pub use filter::ZeroLag;
pub use kinematics::Kinematics;
pub use markers::{MarkerMap, ROLES};
pub use read_c3d::read_c3d;
pub use read_csv::{read_csv, CsvHints};
pub use sagittal::Sagittal;
pub use swings::Swing;
pub use trial::{Marker, SignedAxis, Trial, Units};

use std::path::Path;

/// Winter's Table A.1: raw digitised markers of his Appendix A walking trial
/// (cm, 69.9 Hz, 106 frames), as shipped in `data/winter_raw_markers.csv`.
pub const WINTER_RAW_MARKERS_CSV: &str = include_str!("../data/winter_raw_markers.csv");

/// The coordinates whose residual analysis sets the cutoff: forward and up of
/// the hip, knee and ankle markers (indices into [`ROLES`]), the markers whose
/// derivatives the model takes. The foot markers only time the events.
pub const CUTOFF_MARKERS: [usize; 3] = [0, 1, 2];

/// How the trial is to be processed; `Default` reads everything from the file
/// and the data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Options {
    /// Which markers are which.
    pub markers: MarkerMap,
    /// The cutoff, Hz (None: residual analysis).
    pub cutoff: Option<f64>,
    /// Units where the file does not say them.
    pub units: Option<Units>,
    /// Sampling rate, Hz, where the file does not say it.
    pub rate: Option<f64>,
    /// The vertical axis, where the file does not say it.
    pub up: Option<SignedAxis>,
    /// The walking direction (None: from the hip's travel).
    pub forward: Option<SignedAxis>,
    /// (toe-off, heel contact) frame numbers in the file's numbering (None:
    /// detected).
    pub events: Option<Vec<(usize, usize)>>,
}

/// How the cutoff was set.
#[derive(Debug, Clone, PartialEq)]
pub enum CutoffSource {
    /// Given by the user.
    Given,
    /// Winter's residual analysis: the mean of the cutoffs of each coordinate
    /// of [`CUTOFF_MARKERS`], listed as (label, Hz).
    Residual(Vec<(String, f64)>),
}

/// A processed trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Processed {
    /// Sampling rate, Hz.
    pub rate: f64,
    /// The file's number of the first frame.
    pub first_frame: usize,
    /// Every label of the file.
    pub labels: Vec<String>,
    /// The cutoff, Hz.
    pub cutoff: f64,
    /// Where it came from.
    pub cutoff_source: CutoffSource,
    /// The role markers, raw.
    pub raw: Sagittal,
    /// The role markers, filtered.
    pub filtered: Sagittal,
    /// Kinematics of the filtered markers, per frame.
    pub kinematics: Kinematics,
    /// The events (detected or given), frame indices.
    pub events: Events,
    /// Every complete swing.
    pub swings: Vec<Swing>,
}

impl Processed {
    /// The swing numbered `n` (1-based).
    pub fn swing(&self, n: usize) -> Result<&Swing, GaitError> {
        self.swings.iter().find(|s| s.number == n).ok_or_else(|| {
            GaitError::Invalid(format!(
                "--swing {n}: the trial has {} complete swing(s), numbered 1 to {}",
                self.swings.len(),
                self.swings.len()
            ))
        })
    }
}

/// Whether a file is C3D: by its extension, else by the C3D header's key
/// byte (0x50 at offset 1).
pub fn is_c3d(path: &Path, bytes: &[u8]) -> bool {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("c3d") => true,
        Some(e) if e.eq_ignore_ascii_case("csv") => false,
        _ => bytes.get(1) == Some(&0x50),
    }
}

/// Reads a C3D or marker CSV file.
pub fn read_trial(path: &Path, options: &Options) -> Result<Trial, GaitError> {
    let what = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| GaitError::Read {
        what: what.clone(),
        reason: e.to_string(),
    })?;
    if is_c3d(path, &bytes) {
        let mut trial = read_c3d(&bytes, &what, options.units)?;
        if let Some(rate) = options.rate {
            trial.rate = rate;
        }
        Ok(trial)
    } else {
        let text = String::from_utf8(bytes).map_err(|_| GaitError::Read {
            what: what.clone(),
            reason: "it is neither C3D nor UTF-8 text".into(),
        })?;
        read_csv(
            &text,
            &what,
            CsvHints {
                units: options.units,
                rate: options.rate,
            },
        )
    }
}

/// The whole pipeline on a trial.
pub fn process(trial: &Trial, options: &Options) -> Result<Processed, GaitError> {
    let raw = sagittal::project(trial, &options.markers, options.forward, options.up)?;
    let rate = trial.rate;
    let frames = trial.frames();
    if frames < filter::MIN_SAMPLES {
        return Err(GaitError::Format(format!(
            "the trial has {frames} frames; the filter needs at least {}: record a longer trial",
            filter::MIN_SAMPLES
        )));
    }
    let (cutoff, cutoff_source) = match options.cutoff {
        Some(c) => (c, CutoffSource::Given),
        None => {
            let mut each = Vec::new();
            for &m in &CUTOFF_MARKERS {
                for (axis, signal) in [("forward", &raw.forward[m]), ("up", &raw.up[m])] {
                    let r = residual::residual_analysis(signal, rate)?;
                    each.push((format!("{} {axis}", raw.names[m]), r.cutoff));
                }
            }
            let mean = each.iter().map(|(_, c)| c).sum::<f64>() / each.len() as f64;
            ((mean * 10.0).round() / 10.0, CutoffSource::Residual(each))
        }
    };
    let filter = ZeroLag::new(cutoff, rate)?;
    let filtered = Sagittal {
        forward: raw.forward.clone().map(|x| filter.apply(&x)),
        up: raw.up.clone().map(|x| filter.apply(&x)),
        ..raw.clone()
    };
    let kinematics = kinematics::kinematics(&filtered, rate);
    let (events, pairs) = match &options.events {
        Some(given) => {
            let index = |frame: usize| -> Result<usize, GaitError> {
                frame
                    .checked_sub(trial.first_frame)
                    .filter(|&i| i < frames)
                    .ok_or_else(|| {
                        GaitError::Invalid(format!(
                            "--events frame {frame} is outside the trial's frames {} to {}",
                            trial.first_frame,
                            trial.first_frame + frames - 1
                        ))
                    })
            };
            let mut pairs = Vec::new();
            for &(to, hc) in given {
                if hc <= to {
                    return Err(GaitError::Invalid(format!(
                        "--events {to}:{hc}: heel contact must come after toe-off"
                    )));
                }
                pairs.push((index(to)?, index(hc)?));
            }
            let events = Events {
                toe_offs: pairs.iter().map(|p| p.0).collect(),
                heel_contacts: pairs.iter().map(|p| p.1).collect(),
            };
            (events, pairs)
        }
        None => {
            let events = events::detect(foot(&raw), foot(&filtered), rate);
            let pairs = swings::pairs(&events);
            (events, pairs)
        }
    };
    let described = describe_events(&events, trial.first_frame);
    let swings = swings::cut(&pairs, &kinematics, rate, &described)?;
    Ok(Processed {
        rate,
        first_frame: trial.first_frame,
        labels: trial.markers.iter().map(|m| m.name.clone()).collect(),
        cutoff,
        cutoff_source,
        raw,
        filtered,
        kinematics,
        events,
        swings,
    })
}

fn foot(s: &Sagittal) -> events::Foot<'_> {
    events::Foot {
        hip: &s.forward[0],
        heel: &s.forward[3],
        toe: &s.forward[4],
        heel_up: &s.up[3],
    }
}

/// "toe-off at frames 1, 70; heel contact at frames 28, 97" (file numbering).
pub fn describe_events(events: &Events, first_frame: usize) -> String {
    let list = |v: &[usize]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.iter()
                .map(|i| (i + first_frame).to_string())
                .collect::<Vec<_>>()
                .join(", ")
        }
    };
    format!(
        "toe-off at frames {}; heel contact at frames {}",
        list(&events.toe_offs),
        list(&events.heel_contacts)
    )
}
