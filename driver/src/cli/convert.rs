//! The parsed command line into the plain request types, every value
//! syntax parsed on the way.

use crate::evidence::robustness::scales;
use crate::request::{
    CommandRequest, DamperOverrides, EvaluateRequest, ExploreRequest, FitRequest, GaitRequest,
    GridRequest, Request, RobustnessRequest, Setting, StudyRequest, TrialRequest,
};
use crate::simulation::case::DamperKind;
use crate::DriverError;

use super::parse::{parse_bounds, parse_overrides, parse_range, parse_window};
use super::{Cli, Command, DamperArgs, FitArgs, GaitFlags, GridArgs};

impl Cli {
    /// The request the command line makes; the error is the one line to
    /// print.
    pub fn into_request(self) -> Result<Request, DriverError> {
        let command = match &self.command {
            Command::Fit(args) => CommandRequest::Fit(args.request(&args.damper.kinds())?),
            Command::Evaluate(args) => CommandRequest::Evaluate(EvaluateRequest {
                dampers: args.dampers.overrides()?,
            }),
            Command::Robustness(args) => CommandRequest::Robustness(RobustnessRequest {
                dampers: args.dampers.overrides()?,
                grid: args.grid.request()?,
            }),
            Command::Study(args) => CommandRequest::Study(StudyRequest {
                // The study fits both dampers whatever --damper says.
                fit: args.fit.request(&[DamperKind::Mr, DamperKind::Hydraulic])?,
                report: args.report.clone(),
                grid: args.grid.request()?,
                seeds: args.seeds as usize,
                profile_points: args.profile_points as usize,
            }),
            Command::Explore(args) => CommandRequest::Explore(ExploreRequest { port: args.port }),
            Command::Gait(args) => CommandRequest::Gait(GaitRequest {
                file: args.file.clone(),
            }),
        };
        let setting = Setting {
            trial: self.gait.request()?,
            window: self.window.as_deref().map(parse_window).transpose()?,
            fmu: self.fmu,
            json: self.json,
            out: self.out,
            data: self.data,
            threads: self.threads,
            convention: self.convention.into(),
        };
        Ok(Request { setting, command })
    }
}

impl GaitFlags {
    /// The trial's options and the swing asked for.
    fn request(&self) -> Result<TrialRequest, DriverError> {
        Ok(TrialRequest {
            options: self.options()?,
            swing: self.swing.is_some().then(|| self.swing()).transpose()?,
        })
    }
}

impl FitArgs {
    /// The fit of `kinds`, each within its bounds of --bounds.
    fn request(&self, kinds: &[DamperKind]) -> Result<FitRequest, DriverError> {
        Ok(FitRequest {
            dampers: kinds
                .iter()
                .map(|&kind| Ok((kind, parse_bounds(kind, self.bounds.as_deref())?)))
                .collect::<Result<_, DriverError>>()?,
            seed: self.seed,
            population: self.population,
            generations: self.generations,
            tolerance: self.tolerance,
            budget: self.budget,
            polish: self.polish,
        })
    }
}

impl DamperArgs {
    /// The chosen dampers with the values of --mr / --hydraulic.
    fn overrides(&self) -> Result<Vec<DamperOverrides>, DriverError> {
        self.damper
            .kinds()
            .into_iter()
            .map(|kind| {
                let text = match kind {
                    DamperKind::Mr => self.mr.as_deref(),
                    DamperKind::Hydraulic => self.hydraulic.as_deref(),
                };
                parse_overrides(kind, text.unwrap_or(""))
            })
            .collect()
    }
}

impl GridArgs {
    /// The scales of --amplitudes and --frequencies.
    fn request(&self) -> Result<GridRequest, DriverError> {
        let scales_of = |flag: &str, text: &str| {
            let (lo, hi, step) = parse_range(flag, text)?;
            scales(lo, hi, step)
        };
        Ok(GridRequest {
            amplitudes: scales_of("--amplitudes", &self.amplitudes)?,
            frequencies: scales_of("--frequencies", &self.frequencies)?,
        })
    }
}
