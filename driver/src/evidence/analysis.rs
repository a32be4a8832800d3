//! The study's computations, from fits to verdicts, with nothing written:
//! for each damper and each bounds set (the paper's Table 1, then bounds
//! widened until none binds), the multi-seed fit and its polished optimum,
//! the identifiability of that optimum, its error budget and its robustness
//! grid; then the threshold sensitivity of the robustness verdict.
//! `markdown` renders the result, `commands::study` writes the files.

use crate::context::Context;
use crate::evidence::budget::{self, Budget};
use crate::evidence::identifiability::{self, Identifiability};
use crate::evidence::robustness::{self, Grid};
use crate::evidence::thresholds::{self, Variation};
use crate::fitting::agreement::{self, Agreement};
use crate::fitting::fit::{self, Fit};
use crate::fitting::record::{BoundsSet, FitRecord, Role};
use crate::fitting::widen;
use crate::request::{Bounds, StudyRequest};
use crate::simulation::case::{DamperKind, DamperParams};
use crate::DriverError;

/// One damper under one bounds set.
#[derive(Debug, Clone)]
pub struct Optimum {
    /// Which bounds.
    pub set: BoundsSet,
    /// Fits of the widening before the final bounds (empty for Table 1),
    /// each one whose optimum still sat on a non-physical bound.
    pub rounds: Vec<Fit>,
    /// The multi-seed fit on the final bounds and its polished optimum.
    pub agreement: Agreement,
    /// Whether this is the same optimum as the Table 1 one (no Table 1 bound
    /// bound, so nothing was widened).
    pub same_as_table_1: bool,
    /// Profiles, correlation and RMS map around the optimum.
    pub identifiability: Identifiability,
    /// The error budget at the optimum.
    pub budget: Budget,
    /// The robustness grid at the optimum.
    pub grid: Grid,
}

impl Optimum {
    /// The optimum the conclusions use.
    pub fn fit(&self) -> &Fit {
        &self.agreement.optimum
    }

    /// File-name key of its figures: "mr", "hydraulic_wide", ...
    pub fn key(&self) -> String {
        let kind = self.fit().options.kind.label().to_lowercase();
        match self.set {
            BoundsSet::Table1 => kind,
            BoundsSet::Widened => format!("{kind}_wide"),
        }
    }
}

/// Everything the study computed.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Under Table 1's bounds: MR, hydraulic.
    pub table_1: Vec<Optimum>,
    /// Under bounds that do not bind: MR, hydraulic.
    pub widened: Vec<Optimum>,
    /// Acceptable counts of the grids of `table_1` then `widened` under
    /// each threshold setting.
    pub thresholds: Vec<Variation>,
}

impl Analysis {
    /// The optima with their own results (a widened optimum that is the
    /// Table 1 one is left out).
    pub fn distinct(&self) -> Vec<&Optimum> {
        self.table_1
            .iter()
            .chain(self.widened.iter().filter(|o| !o.same_as_table_1))
            .collect()
    }

    /// Every fit the study made, as `fit.json` records, Table 1 first.
    pub fn records(&self) -> Vec<FitRecord> {
        let mut all = Vec::new();
        for o in self.table_1.iter().chain(&self.widened) {
            if o.same_as_table_1 {
                continue;
            }
            for (i, f) in o.rounds.iter().enumerate() {
                all.push(FitRecord::of(f, o.set, Role::WideningRound, i));
            }
            let round = o.rounds.len();
            for f in &o.agreement.runs {
                all.push(FitRecord::of(f, o.set, Role::Search, round));
            }
            all.push(FitRecord::of(o.fit(), o.set, Role::Optimum, round));
        }
        all
    }
}

/// The multi-seed fit of `kind` within `bounds`; `made`, a fit already made
/// within them, stands in for the run of the same seed and population.
fn agree(
    context: &Context,
    kind: DamperKind,
    bounds: Bounds,
    args: &StudyRequest,
    made: Option<Fit>,
) -> Result<Agreement, DriverError> {
    let population = args
        .fit
        .population
        .unwrap_or(crate::fitting::de::DeConfig::for_dim(3).population);
    let made = made.filter(|f| f.options.bounds == bounds);
    agreement::check(
        &agreement::plan(args.fit.seed, args.seeds, population),
        |seed, population| match &made {
            Some(f) if f.options.de.seed == seed && f.options.de.population == population => {
                Ok(f.clone())
            }
            _ => context.fit_one(kind, bounds, &args.fit.with_run(seed, population)),
        },
        |best| fit::polish(context.study, context.evaluator, best),
    )
}

/// R (rad^2 s) and RMS (deg) of each parameter vector of `kind`.
fn scorer<'a>(
    context: &'a Context,
    kind: DamperKind,
) -> impl Fn(&[[f64; 3]]) -> Vec<Option<(f64, f64)>> + 'a {
    move |points: &[[f64; 3]]| {
        let cases = points
            .iter()
            .map(|p| {
                context
                    .study
                    .case(DamperParams::new(kind, *p), context.convention)
            })
            .collect();
        context
            .study
            .score(context.evaluator, cases)
            .into_iter()
            .map(|r| {
                r.ok()
                    .map(|s| (s.metrics.objective, s.metrics.rms_error.to_degrees()))
            })
            .collect()
    }
}

/// Identifiability, budget and grid of an agreed optimum.
fn complete(
    context: &Context,
    args: &StudyRequest,
    set: BoundsSet,
    rounds: Vec<Fit>,
    agreement: Agreement,
) -> Result<Optimum, DriverError> {
    let fit = &agreement.optimum;
    let kind = fit.options.kind;
    let score = scorer(context, kind);
    let identifiability = identifiability::analyse(
        &score,
        &fit.options.bounds,
        fit.best.case.damper.values(),
        fit.best.metrics.rms_error.to_degrees(),
        args.profile_points,
    );
    let budget = budget::budget(
        context.study,
        fit.best.case.damper,
        &fit.options.bounds,
        context.convention,
    )?;
    let grid = robustness::grids(context, &[fit.best.case.damper], &args.grid)
        .pop()
        .ok_or_else(|| DriverError::Usage("the robustness grid is empty".into()))?;
    Ok(Optimum {
        set,
        rounds,
        agreement,
        same_as_table_1: false,
        identifiability,
        budget,
        grid,
    })
}

/// Both bounds sets of one damper.
fn damper(
    context: &Context,
    args: &StudyRequest,
    kind: DamperKind,
) -> Result<(Optimum, Optimum), DriverError> {
    let bounds = args
        .fit
        .bounds(kind)
        .ok_or_else(|| DriverError::Usage(format!("no bounds for the {} damper", kind.label())))?;
    let first = agree(context, kind, bounds, args, None)?;
    let table_1 = complete(context, args, BoundsSet::Table1, Vec::new(), first)?;
    if widen::next_bounds(table_1.fit()).is_none() {
        let same = Optimum {
            set: BoundsSet::Widened,
            same_as_table_1: true,
            ..table_1.clone()
        };
        return Ok((table_1, same));
    }
    // Widen with single fits (the seed of --seed), then check agreement on
    // the final bounds, reusing the last widening fit as its first run; if
    // that optimum binds again, widen on from it.
    let mut rounds = Vec::new();
    let mut from = table_1.fit().clone();
    loop {
        let mut steps = widen::widen(from, |b| context.fit_one(kind, b, &args.fit))?;
        let last = steps.pop().expect("widen returns at least its start");
        let final_bounds = last.options.bounds;
        // steps[0] is the start, recorded already (Table 1 or a check).
        rounds.extend(steps.into_iter().skip(1));
        let checked = agree(context, kind, final_bounds, args, Some(last))?;
        if widen::next_bounds(&checked.optimum).is_none() {
            let wide = complete(context, args, BoundsSet::Widened, rounds, checked)?;
            return Ok((table_1, wide));
        }
        rounds.extend(checked.runs);
        from = checked.optimum;
    }
}

/// Runs the whole analysis.
pub fn analyse(context: &Context, args: &StudyRequest) -> Result<Analysis, DriverError> {
    // The two dampers are independent: side by side, one's analysis fills
    // the cores while the other's fits wait between generations.
    let (mr, hydraulic) = rayon::join(
        || damper(context, args, DamperKind::Mr),
        || damper(context, args, DamperKind::Hydraulic),
    );
    let ((mr_table_1, mr_widened), (hydraulic_table_1, hydraulic_widened)) = (mr?, hydraulic?);
    let table_1 = vec![mr_table_1, hydraulic_table_1];
    let widened = vec![mr_widened, hydraulic_widened];
    let grids: Vec<&Grid> = table_1.iter().chain(&widened).map(|o| &o.grid).collect();
    let thresholds = thresholds::sensitivity(&grids);
    Ok(Analysis {
        table_1,
        widened,
        thresholds,
    })
}
