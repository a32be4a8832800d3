//! What the subcommands share (`Context`): the study setting, the FMU
//! instances, and the fit, evaluation, robustness and writing steps built
//! on them. The commands (`commands`) run on it; `analysis`, `markdown`
//! and `explore` use it without importing `commands`.

use std::path::Path;

use std::sync::OnceLock;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use swingknee_model::ForceConvention;

use crate::case::{DamperKind, DamperParams};
use crate::de::DeConfig;
use crate::evaluator::Evaluator;
use crate::fit::{fit, Fit, FitOptions};
use crate::output::Output;
use crate::record::{BoundsSet, FitFile, FitRecord, Role};
use crate::report::{self, Row};
use crate::request::{Bounds, FitRequest, GridRequest};
use crate::robustness::{self, Acceptance, Grid};
use crate::study::{Scored, Study};
use crate::{figures, DriverError};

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

    /// Robustness grids of the given dampers.
    pub fn robustness(
        &self,
        dampers: &[DamperParams],
        grid: &GridRequest,
    ) -> Result<Vec<Grid>, DriverError> {
        let (amplitudes, frequencies) = (&grid.amplitudes, &grid.frequencies);
        let bar = self.progress(
            (dampers.len() * amplitudes.len() * frequencies.len()) as u64,
            "robustness",
        );
        let grids = dampers
            .iter()
            .map(|d| {
                let g = robustness::grid(
                    self.study,
                    self.evaluator,
                    *d,
                    self.convention,
                    amplitudes,
                    frequencies,
                    &Acceptance::default(),
                );
                bar.inc((amplitudes.len() * frequencies.len()) as u64);
                g
            })
            .collect();
        bar.finish_and_clear();
        Ok(grids)
    }

    /// Table 3 rows for scored swings, with the paper's rows beside.
    pub fn table_3(&self, rows: &[(String, &Scored)]) -> String {
        let rows: Vec<Row> = rows
            .iter()
            .map(|(label, s)| Row {
                label: label.clone(),
                metrics: &s.metrics,
                paper: Some((
                    format!("{} damper", s.case.damper.kind().label()),
                    report::paper_table_3(s.case.damper.kind()),
                )),
            })
            .collect();
        report::table_3(&self.study.normal_metrics, &rows)
    }

    /// CSVs, JSON and plots of fits.
    pub fn write_fits(&self, out: &mut Output, fits: &[Fit]) -> Result<(), DriverError> {
        for f in fits {
            out.write(
                &format!("fit_{}.csv", f.options.kind.label().to_lowercase()),
                report::trajectory_csv(&f.best.trajectory).as_bytes(),
            )?;
        }
        let records = fits
            .iter()
            .map(|f| FitRecord::of(f, BoundsSet::Table1, Role::Optimum, 0))
            .collect();
        write_fit_file(out, records)?;
        let scored: Vec<Scored> = fits.iter().map(|f| f.best.clone()).collect();
        figures::knee_and_force(out, "fit", "Fitted dampers (Fig. 6)", self.study, &scored)
    }

    /// CSVs, JSON and plots of robustness grids.
    pub fn write_grids(&self, out: &mut Output, grids: &[Grid]) -> Result<(), DriverError> {
        for g in grids {
            let name = g.damper.kind().label().to_lowercase();
            out.write(
                &format!("robustness_{name}.json"),
                format!("{:#}\n", report::grid_json(g)).as_bytes(),
            )?;
            figures::robustness(out, &name, self.study, g)?;
        }
        Ok(())
    }
}

/// Writes `fit.json` with `fits`.
pub fn write_fit_file(out: &mut Output, fits: Vec<FitRecord>) -> Result<(), DriverError> {
    let text = serde_json::to_string_pretty(&FitFile { fits })
        .map_err(|e| DriverError::Usage(format!("cannot encode fit.json: {e}")))?;
    out.write("fit.json", format!("{text}\n").as_bytes())
}

/// Fitted parameters from an earlier `fit` or `study` (missing or
/// unreadable: none): the record that stands for each damper
/// ([`FitFile::standing`]).
pub fn previous_fits(path: &Path) -> Vec<(DamperKind, [f64; 3])> {
    FitFile::read(path)
        .map(|file| file.standing())
        .unwrap_or_default()
        .into_iter()
        .map(|d| (d.kind(), d.values()))
        .collect()
}
