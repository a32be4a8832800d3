//! The pipeline's errors. Each message is one line that names the problem and
//! the fix, so that the driver can print it as it is.

use thiserror::Error;

/// Everything that can stop the way from markers to swings.
#[derive(Debug, Error)]
pub enum GaitError {
    /// The file cannot be read or parsed at all.
    #[error("cannot read {what}: {reason}")]
    Read {
        /// Which file, and as what.
        what: String,
        /// What went wrong.
        reason: String,
    },
    /// The file parses but lacks something it must say (a column, a rate, units).
    #[error("{0}")]
    Format(String),
    /// A marker the model needs is not in the trial.
    #[error("marker {role} ({tried}) is not in the trial (it has: {present}): map it with --markers {role}=NAME")]
    MissingMarker {
        /// The role (hip, knee, ankle, heel, toe).
        role: &'static str,
        /// The names that were looked for.
        tried: String,
        /// The names the trial has.
        present: String,
    },
    /// A needed marker has frames without a position.
    #[error("marker {role} ({name}) has a gap of {frames} frame(s) from frame {first} to {last}: fill the gap in the motion-capture software (or export a trial without it)")]
    Gap {
        /// The role.
        role: &'static str,
        /// The marker's name in the file.
        name: String,
        /// How many frames are missing in the first gap.
        frames: usize,
        /// First missing frame (file numbering).
        first: usize,
        /// Last missing frame (file numbering).
        last: usize,
    },
    /// The cutoff cannot be used at this sampling rate.
    #[error("a {cutoff:.2} Hz cutoff needs a sampling rate of at least {needed:.1} Hz but the trial has {rate:.2} Hz: give a lower --cutoff or record at a higher rate")]
    RateTooLow {
        /// The cutoff, Hz.
        cutoff: f64,
        /// The trial's rate, Hz.
        rate: f64,
        /// The lowest usable rate for this cutoff, Hz.
        needed: f64,
    },
    /// No toe-off followed by a heel contact.
    #[error("no complete swing (a toe-off followed by a heel contact) in the trial: events found {events}; record at least one whole swing, or give the events with --events TOE_OFF:HEEL_CONTACT (frames)")]
    NoSwing {
        /// The events that were found, for the user to see why.
        events: String,
    },
    /// A value given on the command line or in the file is out of range.
    #[error("{0}")]
    Invalid(String),
}
