//! # swingknee: the driver
//!
//! Identifies and evaluates prosthetic-knee damper designs by stepping the
//! SwingKnee FMU, so that what is optimised is exactly what users import
//! elsewhere. The physics stays in `swingknee-model`, of which the driver
//! only uses the pure metric code and the gait data.
//!
//! The modules are layers; each imports only those below it:
//!
//! 1. `simulation`: the swing to study (gait data, trials), its cases, the
//!    FMU import and parallel evaluation, scoring;
//! 2. `fitting`: differential evolution, the fit, bounds that do not bind,
//!    multi-seed agreement, the typed `fit.json`;
//! 3. `context`: what the commands share (the study, the FMU instances,
//!    the fit and evaluation steps with their progress bars);
//! 4. `evidence`: the study's evidence, computed, nothing written
//!    (robustness, identifiability, error budget, thresholds, verdict, and
//!    `analysis`, which runs them all);
//! 5. `report`: tables, JSON, figures and the Markdown report;
//! 6. `explore`: the explorer's API and server;
//! 7. `commands`: one module per command, and the dispatch.
//!
//! Beside the layers: `request` (what the user asked for, as plain values;
//! it imports only `simulation`), `cli` (the command line, converted into a
//! request; only `main` imports it), `output` (files staged and put in place
//! together) and `error`, which any layer may import.

pub mod cli;
pub mod commands;
pub mod context;
pub mod error;
pub mod evidence;
pub mod explore;
pub mod fitting;
pub mod output;
pub mod report;
pub mod request;
pub mod simulation;

pub use error::DriverError;
