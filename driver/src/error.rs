//! The driver's errors. Each message is one line that names the problem and
//! the fix; `main` prints it and exits non-zero.

use std::path::PathBuf;

use thiserror::Error;

/// Everything the driver can fail at.
#[derive(Debug, Error)]
pub enum DriverError {
    /// The FMU file is missing or unreadable.
    #[error("cannot read the FMU {path}: {reason} (build it with `bash scripts/build-fmu`, or pass {flag} PATH)")]
    FmuMissing {
        /// The path given.
        path: PathBuf,
        /// The flag that names it (--fmu, --controller-fmu).
        flag: &'static str,
        /// What the OS said.
        reason: String,
    },
    /// The file is not a loadable FMI 2.0 FMU.
    #[error(
        "{path} is not a usable FMI 2.0 FMU: {reason} (rebuild it with `bash scripts/build-fmu`)"
    )]
    FmuInvalid {
        /// The path given.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The FMU loads but does not have the interface of the model it
    /// should be (SwingKnee, SwingController).
    #[error("{path} is not a {model} FMU: {reason} (pass the {model}.fmu built by `bash scripts/build-fmu`)")]
    Interface {
        /// The path given.
        path: PathBuf,
        /// The model it should be.
        model: &'static str,
        /// The first mismatch.
        reason: String,
    },
    /// An FMI call failed.
    #[error("the FMU refused {call}: {message}")]
    Fmu {
        /// The FMI function.
        call: &'static str,
        /// The FMU's own message, when it logged one.
        message: String,
    },
    /// A gait data file cannot be used.
    #[error("cannot use the gait data {path}: {reason} (a swing file needs the columns of model/data/winter_swing.csv; a C3D or marker CSV trial is processed instead: docs/own-data.md)")]
    Data {
        /// The path given.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A motion-capture trial cannot be turned into swings.
    #[error("cannot use the trial {path}: {reason}")]
    Trial {
        /// The path given.
        path: PathBuf,
        /// The pipeline's one-line reason and fix.
        reason: String,
    },
    /// A command-line value that parses but makes no sense.
    #[error("{0}")]
    Usage(String),
    /// The output folder cannot be written.
    #[error("cannot write to the output folder {path}: {reason} (pass --out DIR with a writable folder)")]
    Output {
        /// The folder.
        path: PathBuf,
        /// What the OS said.
        reason: String,
    },
    /// A figure could not be drawn or written.
    #[error("cannot draw a figure: {0} (check that --out is writable and has space)")]
    Plot(String),
    /// A simulation did not complete.
    #[error("the simulation failed: {0}")]
    Model(#[from] swingknee_model::ModelError),
}
