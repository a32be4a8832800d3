//! What the user asked for, as plain values: the command line (`cli`, the
//! only module that knows clap) converts into these, and the commands take
//! them. Every string of the command line is parsed by then, so a command
//! never sees flag syntax.

use std::path::PathBuf;

use swingknee_model::{ForceConvention, Window};

use crate::simulation::case::{DamperKind, DamperParams};
pub use crate::simulation::gait::SwingChoice;

/// One run of `swingknee`: the setting every command shares and the command.
#[derive(Debug, Clone)]
pub struct Request {
    /// What every command shares.
    pub setting: Setting,
    /// The command and its options.
    pub command: CommandRequest,
}

/// The options every command shares.
#[derive(Debug, Clone)]
pub struct Setting {
    /// The SwingKnee FMU to load.
    pub fmu: PathBuf,
    /// The SwingController FMU, for controlled swings.
    pub controller_fmu: PathBuf,
    /// Machine-readable output (JSON) on stdout instead of tables.
    pub json: bool,
    /// Output folder for CSV files, plots and reports.
    pub out: PathBuf,
    /// The gait data (None: the embedded Winter data).
    pub data: Option<PathBuf>,
    /// How a motion-capture trial becomes swings.
    pub trial: TrialRequest,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// The force convention.
    pub convention: ForceConvention,
    /// The window of Eq. (6) (None: the paper's, cut at heel contact).
    pub window: Option<Window>,
}

/// How a motion-capture trial is processed and which swing(s) of it.
#[derive(Debug, Clone, Default)]
pub struct TrialRequest {
    /// The pipeline's options.
    pub options: swingknee_gait::Options,
    /// The swing(s) named by `--swing` (None: not given, the first).
    pub swing: Option<SwingChoice>,
}

/// The commands.
#[derive(Debug, Clone)]
pub enum CommandRequest {
    /// Fit damper parameters to normal gait.
    Fit(FitRequest),
    /// Metrics and plots of given parameters.
    Evaluate(EvaluateRequest),
    /// Fixed parameters over scaled thigh motion.
    Robustness(RobustnessRequest),
    /// The whole study and its report.
    Study(StudyRequest),
    /// Swing-phase control over the robustness grid.
    Control(ControlRequest),
    /// The local web page.
    Explore(ExploreRequest),
    /// A motion-capture trial's report and swings.
    Gait(GaitRequest),
}

/// Default `--tolerance`. Stopped there, the study's seeds agree in R to a
/// few parts in 1e7 before the polish (out/fit.json), far inside the 1 %
/// agreement test, at 64 to 175 generations instead of the 200 of every
/// run without it; the polish takes the best point the rest of the way.
/// Looser is coarser: at 1e-3 (scipy's default is 1e-2) a fit to Winter's
/// swing stopped with R still 4e-5 (MR) to 3e-4 (hydraulic) above its
/// minimum, relatively (`swingknee fit --seed 2 --tolerance 1e-3`).
pub const DEFAULT_FIT_TOLERANCE: f64 = 1e-6;

/// Parameter bounds of one damper, (low, high) per parameter.
pub type Bounds = [(f64, f64); 3];

/// How to fit, and which dampers within which bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FitRequest {
    /// The dampers to fit, each with its bounds.
    pub dampers: Vec<(DamperKind, Bounds)>,
    /// Random seed (the same seed gives the same result, bit for bit).
    pub seed: u64,
    /// Population size (None: the optimiser's default).
    pub population: Option<usize>,
    /// Largest number of generations.
    pub generations: usize,
    /// Relative spread at which to stop (0: every generation).
    pub tolerance: f64,
    /// Largest number of swings to simulate.
    pub budget: Option<usize>,
    /// Polish the best point with a bounded pattern search.
    pub polish: bool,
}

impl FitRequest {
    /// The bounds of `kind`, if it is one of the dampers to fit.
    pub fn bounds(&self, kind: DamperKind) -> Option<Bounds> {
        self.dampers
            .iter()
            .find(|(k, _)| *k == kind)
            .map(|(_, b)| *b)
    }

    /// The same fit with another seed and population.
    pub fn with_run(&self, seed: u64, population: usize) -> FitRequest {
        FitRequest {
            seed,
            population: Some(population),
            ..self.clone()
        }
    }
}

/// A damper with the parameters the user gave; the others are filled in
/// from a default the command chooses (Table 2, or an earlier fit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperOverrides {
    /// Which damper.
    pub kind: DamperKind,
    /// The given values, in the order of `DamperKind::parameter_names`.
    pub values: [Option<f64>; 3],
}

impl DamperOverrides {
    /// The parameters: the given values, the rest from `defaults`.
    pub fn over(&self, defaults: [f64; 3]) -> DamperParams {
        let mut values = defaults;
        for (v, given) in values.iter_mut().zip(self.values) {
            if let Some(g) = given {
                *v = g;
            }
        }
        DamperParams::new(self.kind, values)
    }
}

/// The control study: the passive MR fit's parameters given (the rest: the
/// last fit in --out, else a fit now), the grid, the fits' budget.
#[derive(Debug, Clone)]
pub struct ControlRequest {
    /// The MR parameters given.
    pub mr: DamperOverrides,
    /// The grid.
    pub grid: GridRequest,
    /// The fits' budget.
    pub budget: ControlBudget,
}

/// The dampers to evaluate.
#[derive(Debug, Clone)]
pub struct EvaluateRequest {
    /// Which dampers, with the parameters given (the rest: Table 2).
    pub dampers: Vec<DamperOverrides>,
}

/// The amplitude x frequency scales of the robustness grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRequest {
    /// Amplitude scales.
    pub amplitudes: Vec<f64>,
    /// Frequency scales.
    pub frequencies: Vec<f64>,
}

/// The dampers and the grid of the robustness study.
#[derive(Debug, Clone)]
pub struct RobustnessRequest {
    /// Which dampers, with the parameters given (the rest: the last fit,
    /// else Table 2).
    pub dampers: Vec<DamperOverrides>,
    /// The grid.
    pub grid: GridRequest,
}

/// The whole study.
#[derive(Debug, Clone)]
pub struct StudyRequest {
    /// The fit's options, with both dampers.
    pub fit: FitRequest,
    /// Where to write the Markdown report (its figures go beside it).
    pub report: PathBuf,
    /// The robustness grid.
    pub grid: GridRequest,
    /// Seeds of every fit's agreement check.
    pub seeds: usize,
    /// Points of each identifiability profile (and per side of its RMS map).
    pub profile_points: usize,
    /// The controllers' fits.
    pub control: ControlBudget,
}

/// How much work the controllers' fits may do: the phase law's
/// differential evolution, run from each seed.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlBudget {
    /// Population.
    pub population: usize,
    /// Largest number of generations.
    pub generations: usize,
    /// Seeds, one fit each.
    pub seeds: Vec<u64>,
}

impl Default for ControlBudget {
    /// 6 members per dimension of the phase law's five (30), up to 50
    /// generations; seeds 1, 2, 3.
    fn default() -> Self {
        Self {
            population: 30,
            generations: 50,
            seeds: vec![1, 2, 3],
        }
    }
}

/// The explorer's server.
#[derive(Debug, Clone, Copy)]
pub struct ExploreRequest {
    /// TCP port on 127.0.0.1 (0: any free port).
    pub port: u16,
}

/// The gait command.
#[derive(Debug, Clone)]
pub struct GaitRequest {
    /// The trial.
    pub file: PathBuf,
}
