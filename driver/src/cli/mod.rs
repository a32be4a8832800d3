//! The command line (clap): its flags, and their conversion (`convert`)
//! into the plain request types of `request`, with every value syntax
//! parsed (`parse`). A leaf: only `main` imports it, so nothing but this
//! module knows clap.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use swingknee_model::ForceConvention;

use crate::request::SwingChoice;
use crate::simulation::case::DamperKind;
use crate::DriverError;

mod convert;
mod parse;

#[cfg(test)]
use parse::{parse_bounds, parse_events, parse_overrides, parse_range, parse_window};

/// Identify and evaluate swing-phase dampers of a single-axis prosthetic knee
/// by stepping the SwingKnee FMU. Defaults reproduce the paper's study on
/// Winter's embedded walking data.
#[derive(Debug, Parser)]
#[command(name = "swingknee", version, about)]
pub struct Cli {
    /// The SwingKnee FMU to load.
    #[arg(long, global = true, default_value = "target/fmu/SwingKnee.fmu")]
    pub fmu: PathBuf,
    /// The SwingController FMU, for controlled swings (control, study;
    /// default: SwingController.fmu beside --fmu).
    #[arg(long, global = true)]
    pub controller_fmu: Option<PathBuf>,
    /// Machine-readable output (JSON) on stdout instead of tables.
    #[arg(long, global = true)]
    pub json: bool,
    /// Output folder for CSV files, plots and reports.
    #[arg(long, global = true, default_value = "out")]
    pub out: PathBuf,
    /// The gait data: a swing file with the columns of
    /// model/data/winter_swing.csv, or a motion-capture trial (C3D, or a
    /// marker CSV) processed as by `swingknee gait` (default: the embedded
    /// Winter data).
    #[arg(long, global = true)]
    pub data: Option<PathBuf>,
    /// How motion-capture trials are processed (gait, --data).
    #[command(flatten)]
    pub gait: GaitFlags,
    /// Worker threads (0: one per core).
    #[arg(long, global = true, default_value_t = 0)]
    pub threads: usize,
    /// Force convention: physical (damping dissipates) or literal (the
    /// paper's equations as printed).
    #[arg(long, global = true, value_enum, default_value_t = Convention::Physical)]
    pub convention: Convention,
    /// The window of Eq. (6) and of the error metrics, START:END in s
    /// (default 0:0.344, the paper's, or up to heel contact if the swing is
    /// shorter).
    #[arg(long, global = true)]
    pub window: Option<String>,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The force convention, as a flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Convention {
    /// Damping always dissipates energy.
    Physical,
    /// The paper's Eq. (3)-(5) as printed.
    Literal,
}

impl From<Convention> for ForceConvention {
    fn from(c: Convention) -> Self {
        match c {
            Convention::Physical => ForceConvention::Physical,
            Convention::Literal => ForceConvention::PaperLiteral,
        }
    }
}

/// Which dampers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DamperChoice {
    /// The MR damper.
    Mr,
    /// The hydraulic damper.
    Hydraulic,
    /// Both.
    Both,
}

impl DamperChoice {
    /// The kinds chosen.
    pub fn kinds(self) -> Vec<DamperKind> {
        match self {
            DamperChoice::Mr => vec![DamperKind::Mr],
            DamperChoice::Hydraulic => vec![DamperKind::Hydraulic],
            DamperChoice::Both => vec![DamperKind::Mr, DamperKind::Hydraulic],
        }
    }
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Fit damper parameters to normal gait (bounded differential evolution).
    Fit(FitArgs),
    /// Metrics and plots of given parameters (default: the paper's Table 2).
    Evaluate(EvaluateArgs),
    /// Fitted parameters held fixed while the thigh motion of Eq. (7) is
    /// scaled in amplitude and frequency.
    Robustness(RobustnessArgs),
    /// The whole study: fit both dampers, evaluate Table 2, robustness; writes
    /// the tables and plots to --out and the report to --report.
    Study(StudyArgs),
    /// Swing-phase control: the passive MR fit's damper commanded by
    /// SwingController.fmu (passive, cadence-scheduled, phase-based), each
    /// law fitted over the robustness grid and judged on it.
    Control(ControlArgs),
    /// A local web page (127.0.0.1) to move a damper's parameters and see
    /// the swing, its metrics and the verdict, simulated through the FMU.
    Explore(ExploreArgs),
    /// A motion-capture trial (C3D or marker CSV): rate, markers, cutoff,
    /// events and swings; writes each swing as a gait file, the filtered
    /// markers and a plot of raw against filtered signals to --out.
    Gait(GaitArgs),
}

/// Options of the gait command.
#[derive(Debug, Clone, Args)]
pub struct GaitArgs {
    /// The trial: a .c3d file, or a CSV of marker columns NAME_x, NAME_y
    /// (NAME_z) with a unit suffix (_mm, _cm, _m) and a time_s column.
    pub file: PathBuf,
}

/// How a motion-capture trial becomes swings (docs/own-data.md).
#[derive(Debug, Clone, Default, Args)]
pub struct GaitFlags {
    /// Which markers play which part, e.g. "hip=RGT,knee=RKNE" (roles hip,
    /// knee, ankle, heel, toe; defaults: Winter's names, then Plug-in Gait's
    /// right-side RKNE, RANK, RHEE, RTOE and anatomical RGT, RLFE, RLMAL...).
    #[arg(long, global = true)]
    pub markers: Option<String>,
    /// Low-pass cutoff in Hz (default: Winter's residual analysis).
    #[arg(long, global = true)]
    pub cutoff: Option<f64>,
    /// Which swing of the trial (1, 2, ...; default 1), or "all" (fit only:
    /// one fit per swing and the spread of the parameters).
    #[arg(long, global = true)]
    pub swing: Option<String>,
    /// Units of marker coordinates where the file does not say (mm, cm, m).
    #[arg(long, global = true)]
    pub units: Option<String>,
    /// Sampling rate in Hz where the file does not say (a CSV without time_s).
    #[arg(long, global = true)]
    pub rate: Option<f64>,
    /// The vertical laboratory axis, e.g. +z (default: from the file, else +z,
    /// or +y for a 2-D CSV).
    #[arg(long, global = true, allow_hyphen_values = true)]
    pub up: Option<String>,
    /// The walking direction, e.g. +x or -y (default: the way the hip
    /// travels).
    #[arg(long, global = true, allow_hyphen_values = true)]
    pub forward: Option<String>,
    /// Events instead of detection: TOE_OFF:HEEL_CONTACT frame pairs, e.g.
    /// "1:28,70:97".
    #[arg(long, global = true)]
    pub events: Option<String>,
}

impl GaitFlags {
    /// The pipeline's options.
    pub fn options(&self) -> Result<swingknee_gait::Options, DriverError> {
        let usage = |e: swingknee_gait::GaitError| DriverError::Usage(e.to_string());
        let axis = |text: &Option<String>| -> Result<_, DriverError> {
            text.as_deref().map(str::parse).transpose().map_err(usage)
        };
        Ok(swingknee_gait::Options {
            markers: swingknee_gait::MarkerMap::parse(self.markers.as_deref().unwrap_or(""))
                .map_err(usage)?,
            cutoff: self.cutoff,
            units: self
                .units
                .as_deref()
                .map(str::parse)
                .transpose()
                .map_err(usage)?,
            rate: match self.rate {
                Some(r) if !(r.is_finite() && r > 0.0) => {
                    return Err(DriverError::Usage(format!(
                        "--rate {r} must be a positive number of Hz"
                    )))
                }
                r => r,
            },
            up: axis(&self.up)?,
            forward: axis(&self.forward)?,
            events: self
                .events
                .as_deref()
                .map(parse::parse_events)
                .transpose()?,
        })
    }

    /// The swing(s) asked for.
    pub fn swing(&self) -> Result<SwingChoice, DriverError> {
        match self.swing.as_deref().map(str::trim) {
            None => Ok(SwingChoice::One(1)),
            Some(t) if t.eq_ignore_ascii_case("all") => Ok(SwingChoice::All),
            Some(t) => t
                .parse::<usize>()
                .ok()
                .filter(|&n| n >= 1)
                .map(SwingChoice::One)
                .ok_or_else(|| {
                    DriverError::Usage(format!(
                        "--swing {t:?} must be a swing number (1, 2, ...) or all"
                    ))
                }),
        }
    }
}

pub use crate::request::DEFAULT_FIT_TOLERANCE;

/// Options of the fit.
#[derive(Debug, Clone, Args)]
pub struct FitArgs {
    /// Which damper(s).
    #[arg(long, value_enum, default_value_t = DamperChoice::Both)]
    pub damper: DamperChoice,
    /// Parameter bounds, e.g. "c_o=0:1000,f_c=0:200" (others: Table 1).
    #[arg(long)]
    pub bounds: Option<String>,
    /// Random seed (the same seed gives the same result, bit for bit).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Population size (default 15 per parameter, 45).
    #[arg(long)]
    pub population: Option<usize>,
    /// Largest number of generations.
    #[arg(long, default_value_t = 200)]
    pub generations: usize,
    /// Stop once the population's objective values agree to this relative
    /// spread (std <= TOL * mean, scipy's rule); 0 runs every generation.
    #[arg(long, default_value_t = DEFAULT_FIT_TOLERANCE)]
    pub tolerance: f64,
    /// Largest number of swings to simulate (caps the generations).
    #[arg(long)]
    pub budget: Option<usize>,
    /// Polish the best point with a bounded pattern search.
    #[arg(long)]
    pub polish: bool,
}

/// Which dampers, with which parameters (evaluate and robustness).
#[derive(Debug, Clone, Args)]
pub struct DamperArgs {
    /// Which damper(s).
    #[arg(long, value_enum, default_value_t = DamperChoice::Both)]
    pub damper: DamperChoice,
    /// MR parameters "c_o=...,f_c=...,f_o=..." (default: Table 2; for
    /// robustness, the fit in --out/fit.json if there is one).
    #[arg(long)]
    pub mr: Option<String>,
    /// Hydraulic parameters "K=...,l_o=...,C=..." (default as for --mr).
    #[arg(long)]
    pub hydraulic: Option<String>,
}

/// The amplitude x frequency grid of the robustness study.
#[derive(Debug, Clone, Args)]
pub struct GridArgs {
    /// Amplitude scales LOW:HIGH:STEP.
    #[arg(long, default_value = "0.5:1.2:0.05")]
    pub amplitudes: String,
    /// Frequency scales LOW:HIGH:STEP.
    #[arg(long, default_value = "0.5:1.2:0.05")]
    pub frequencies: String,
}

/// Options of evaluate.
#[derive(Debug, Clone, Args)]
pub struct EvaluateArgs {
    /// The dampers.
    #[command(flatten)]
    pub dampers: DamperArgs,
}

/// Options of robustness.
#[derive(Debug, Clone, Args)]
pub struct RobustnessArgs {
    /// The dampers.
    #[command(flatten)]
    pub dampers: DamperArgs,
    /// The grid.
    #[command(flatten)]
    pub grid: GridArgs,
}

/// Options of the study.
#[derive(Debug, Clone, Args)]
pub struct StudyArgs {
    /// The fit's options.
    #[command(flatten)]
    pub fit: FitArgs,
    /// Where to write the Markdown report (its figures go beside it).
    #[arg(long, default_value = "docs/study.md")]
    pub report: PathBuf,
    /// The robustness grid.
    #[command(flatten)]
    pub grid: GridArgs,
    /// Seeds of every fit's agreement check (each fit is also repeated once
    /// with a population a third larger).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..))]
    pub seeds: u64,
    /// Points of each identifiability profile (and per side of its RMS map).
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u64).range(3..))]
    pub profile_points: u64,
    /// The controllers' fits (section 8).
    #[command(flatten)]
    pub control: ControlBudgetArgs,
}

/// Options of control.
#[derive(Debug, Clone, Args)]
pub struct ControlArgs {
    /// The passive MR fit the commanded damper is built on,
    /// "c_o=...,f_c=...,f_o=..." (default: the MR fit in --out/fit.json, else
    /// a fit under Table 1's bounds, made now).
    #[arg(long)]
    pub mr: Option<String>,
    /// The grid the laws are fitted over and judged on.
    #[command(flatten)]
    pub grid: GridArgs,
    /// The fits' budget.
    #[command(flatten)]
    pub budget: ControlBudgetArgs,
}

/// How much work the controllers' fits may do (control, study).
#[derive(Debug, Clone, Args)]
pub struct ControlBudgetArgs {
    /// Seeds of the phase law's fits, comma-separated.
    #[arg(long, default_value = "1,2,3")]
    pub control_seeds: String,
    /// Population of the phase law's differential evolution.
    #[arg(long, default_value_t = 30)]
    pub control_population: usize,
    /// Largest number of its generations.
    #[arg(long, default_value_t = 50)]
    pub control_generations: usize,
}

/// Options of explore.
#[derive(Debug, Clone, Args)]
pub struct ExploreArgs {
    /// TCP port on 127.0.0.1 (0: any free port; the URL is printed).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
}

#[cfg(test)]
mod tests;
