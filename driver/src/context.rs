//! What the commands share (`Context`): the study setting, the FMU
//! instances, and the fit and evaluation steps built on them, with their
//! progress bars. A layer of its own, above `simulation` and `fitting`:
//! `evidence`, `report`, `explore` and `commands` run on it, and it
//! imports none of them.

use std::sync::OnceLock;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use swingknee_model::ForceConvention;

use crate::fitting::de::DeConfig;
use crate::fitting::fit::{fit, Fit, FitOptions};
use crate::request::{Bounds, FitRequest};
use crate::simulation::case::{DamperKind, DamperParams};
use crate::simulation::evaluator::Evaluator;
use crate::simulation::study::{Scored, Study};
use crate::DriverError;

/// The terminal's progress bars: one set for the process, so that fits
/// running side by side (`agreement::check`) each keep a line of their own.
fn bars() -> &'static MultiProgress {
    static BARS: OnceLock<MultiProgress> = OnceLock::new();
    BARS.get_or_init(MultiProgress::new)
}

/// What the subcommands share.
pub struct Context<'a> {
    /// Data, reference, scoring.
    pub study: &'a Study,
    /// The FMU instances.
    pub evaluator: &'a Evaluator,
    /// The force convention.
    pub convention: ForceConvention,
    /// Whether stdout is JSON (then no progress bars).
    pub json: bool,
}

impl Context<'_> {
    /// Fits the dampers of `args`.
    pub fn fit_all(&self, args: &FitRequest) -> Result<Vec<Fit>, DriverError> {
        args.dampers
            .iter()
            .map(|&(kind, bounds)| self.fit_one(kind, bounds, args))
            .collect()
    }

    /// Fits one damper within `bounds`.
    pub fn fit_one(
        &self,
        kind: DamperKind,
        bounds: Bounds,
        args: &FitRequest,
    ) -> Result<Fit, DriverError> {
        let mut de = DeConfig::for_dim(3);
        de.seed = args.seed;
        if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
            return Err(DriverError::Usage(format!(
                "--tolerance {} must be a finite number >= 0 (0 runs every generation)",
                args.tolerance
            )));
        }
        de.tolerance = (args.tolerance > 0.0).then_some(args.tolerance);
        if let Some(p) = args.population {
            de.population = p;
        }
        de.generations = args.generations;
        if let Some(budget) = args.budget {
            if budget < 2 * de.population {
                return Err(DriverError::Usage(format!(
                    "--budget {budget} is too small: at least two generations of {} swings are needed",
                    de.population
                )));
            }
            de.generations = de.generations.min(budget / de.population - 1);
        }
        let options = FitOptions {
            kind,
            bounds,
            convention: self.convention,
            de,
            polish: args.polish,
        };
        let total = (options.de.population * (options.de.generations + 1)) as u64;
        let bar = self.progress(total, &format!("fit {}", kind.label()));
        let result = fit(self.study, self.evaluator, &options, |evaluations, best| {
            bar.set_position(evaluations as u64);
            bar.set_message(format!("best R = {best:.4e} rad^2 s"));
        });
        bar.finish_and_clear();
        result
    }

    /// A progress bar on stderr (hidden with --json or when not a terminal).
    pub fn progress(&self, total: u64, what: &str) -> ProgressBar {
        if self.json {
            return ProgressBar::hidden();
        }
        let bar = bars().add(ProgressBar::new(total));
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} swings {elapsed} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_prefix(what.to_string());
        bar
    }

    /// Simulates and scores given parameters over the measured thigh motion.
    pub fn evaluate(&self, dampers: &[DamperParams]) -> Result<Vec<Scored>, DriverError> {
        self.evaluate_with(dampers, self.convention)
    }

    /// The same with an explicit convention.
    pub fn evaluate_with(
        &self,
        dampers: &[DamperParams],
        convention: ForceConvention,
    ) -> Result<Vec<Scored>, DriverError> {
        let cases = dampers
            .iter()
            .map(|d| self.study.case(*d, convention))
            .collect();
        self.study
            .score(self.evaluator, cases)
            .into_iter()
            .collect()
    }
}
