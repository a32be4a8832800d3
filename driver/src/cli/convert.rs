//! The parsed command line into the plain request types, every value
//! syntax parsed on the way.

use crate::evidence::robustness::scales;
use crate::request::{
    CommandRequest, ControlBudget, ControlRequest, DamperOverrides, EvaluateRequest,
    ExploreRequest, FitRequest, GaitRequest, GridRequest, Request, RobustnessRequest, Setting,
    StudyRequest, TrialRequest,
};
use crate::simulation::case::DamperKind;
use crate::DriverError;

use super::parse::{parse_bounds, parse_overrides, parse_range, parse_window};
use super::{
    Cli, Command, ControlArgs, ControlBudgetArgs, DamperArgs, FitArgs, GaitFlags, GridArgs,
};
use crate::fitting::de::MIN_POPULATION;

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
                control: args.control.budget()?,
            }),
            Command::Control(args) => CommandRequest::Control(args.request()?),
            Command::Explore(args) => CommandRequest::Explore(ExploreRequest { port: args.port }),
            Command::Gait(args) => CommandRequest::Gait(GaitRequest {
                file: args.file.clone(),
            }),
        };
        let controller_fmu = self.controller_fmu.clone().unwrap_or_else(|| {
            self.fmu
                .parent()
                .unwrap_or(std::path::Path::new("."))
                .join("SwingController.fmu")
        });
        let setting = Setting {
            trial: self.gait.request()?,
            window: self.window.as_deref().map(parse_window).transpose()?,
            controller_fmu,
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

impl ControlArgs {
    /// The control study asked for.
    fn request(&self) -> Result<ControlRequest, DriverError> {
        Ok(ControlRequest {
            mr: parse_overrides(DamperKind::Mr, self.mr.as_deref().unwrap_or(""))?,
            grid: self.grid.request()?,
            budget: self.budget.budget()?,
        })
    }
}

impl ControlBudgetArgs {
    /// The budget of --control-seeds, --control-population and
    /// --control-generations.
    fn budget(&self) -> Result<ControlBudget, DriverError> {
        let seeds = self
            .control_seeds
            .split(',')
            .map(|t| {
                t.trim().parse::<u64>().map_err(|_| {
                    DriverError::Usage(format!(
                        "--control-seeds {:?}: give seeds as whole numbers separated by commas, e.g. 1,2,3",
                        self.control_seeds
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        if self.control_population < MIN_POPULATION {
            return Err(DriverError::Usage(format!(
                "--control-population {} is too small: at least {MIN_POPULATION}",
                self.control_population
            )));
        }
        Ok(ControlBudget {
            population: self.control_population,
            generations: self.control_generations,
            seeds,
        })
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
