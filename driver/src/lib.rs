//! # swingknee: the driver
//!
//! Identifies and evaluates prosthetic-knee damper designs by stepping the
//! SwingKnee FMU, so that what is optimised is exactly what users import
//! elsewhere. It owns the FMU import (`fmu`, on the `fmi` crate), parallel
//! evaluation (`evaluator`, rayon with one instance per thread), differential
//! evolution (`de`), the fit, evaluate and robustness studies, the figures
//! (`figures`, drawn by the swingknee-plots crate) and the reports. The study's evidence has one module
//! per job: `widen` (bounds that do not bind), `agreement` (multi-seed
//! fits), `identifiability` (profiles, correlation, RMS map), `budget` with
//! `reference` and `natural_spline` (the error budget), `thresholds` (how
//! the robustness verdict moves with its thresholds), `verdict`, `analysis`
//! (runs them all), `sections` and `markdown` (render), `record` (the typed
//! `fit.json`), `context` (what the subcommands share). The physics stays in
//! `swingknee-model`, of which the driver only uses the pure metric code and
//! the gait data.

pub mod agreement;
pub mod analysis;
pub mod budget;
pub mod case;
pub mod cli;
pub mod commands;
pub mod context;
pub mod de;
pub mod error;
pub mod evaluator;
pub mod explore;
pub mod figures;
pub mod fit;
pub mod fmu;
pub mod gait;
pub mod identifiability;
pub mod markdown;
pub mod natural_spline;
pub mod output;
pub mod record;
pub mod reference;
pub mod report;
pub mod request;
pub mod robustness;
pub mod runner;
pub mod sections;
pub mod strides;
pub mod study;
pub mod thresholds;
pub mod verdict;
pub mod widen;

pub use error::DriverError;
