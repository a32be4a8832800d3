//! The Spencer damper beside the Bingham fit: how much of the study's
//! conclusion rests on the Bingham law, the crudest MR model.
//!
//! Each Bingham damper is given Spencer et al. (1997)'s low-velocity and
//! hysteretic behaviour without changing what it does at speed: the Spencer
//! damper with their identified shape (gamma, beta, A, n and the ratios of
//! c1, k0 and k1 to c0) whose large-stroke-rate asymptote is the Bingham
//! damper at full extension ([`SpencerDamper::matching`]). Two dampers: the
//! Table 1 MR fit, and the same with the largest yield force the data allow
//! (the top of f_c's identifiability profile, section 4), where the
//! hysteresis has a force to act with. For each, the two models' swings on
//! normal gait, their robustness grids and the adaptive integrator's work
//! on the swing (the Spencer damper's stiff hysteresis costs steps).

use swingknee_model::geometry::damper_length;
use swingknee_model::{
    simulate_with_work, Damper, LegParams, MrDamper, SpencerDamper, SwingConfig, Work,
};

use crate::context::Context;
use crate::evidence::robustness::{grid_of, Acceptance, Grid, Scales};
use crate::request::GridRequest;
use crate::simulation::case::{DamperParams, Knee};
use crate::simulation::study::Scored;
use crate::DriverError;

/// One Bingham damper and its Spencer counterpart, each run alike.
#[derive(Debug, Clone)]
pub struct Pair {
    /// What the Bingham damper is.
    pub label: String,
    /// The Bingham damper.
    pub bingham: DamperParams,
    /// The Spencer damper with its asymptote.
    pub spencer: SpencerDamper,
    /// Normal gait: Bingham, Spencer.
    pub normal: [Scored; 2],
    /// The robustness grids: Bingham, Spencer.
    pub grids: [Grid; 2],
    /// The model's adaptive integrator on normal gait: Bingham, Spencer.
    pub work: [Work; 2],
}

/// What the comparison found.
#[derive(Debug, Clone)]
pub struct SpencerStudy {
    /// The length the asymptotes are matched at (full extension), m.
    pub length: f64,
    /// The pairs.
    pub pairs: Vec<Pair>,
}

/// Compares the MR fit `fit` and the fit with the yield force `yield_force`
/// (if above the fit's) with their Spencer dampers, on normal gait and over
/// `scales`.
pub fn run(
    context: &Context,
    fit: DamperParams,
    yield_force: f64,
    scales: &GridRequest,
) -> Result<SpencerStudy, DriverError> {
    let DamperParams::Mr { c_o, f_c, f_o } = fit else {
        return Err(DriverError::Usage(
            "the Spencer comparison takes an MR fit".into(),
        ));
    };
    let length = damper_length(&LegParams::PAPER, 0.0);
    let mut dampers = vec![("the Table 1 MR fit".to_string(), fit)];
    if yield_force > f_c {
        dampers.push((
            format!("the fit with f_c = {yield_force:.2} N, the largest the data allow"),
            DamperParams::Mr {
                c_o,
                f_c: yield_force,
                f_o,
            },
        ));
    }
    let pairs = dampers
        .into_iter()
        .map(|(label, bingham)| pair(context, label, bingham, length, scales))
        .collect::<Result<_, _>>()?;
    Ok(SpencerStudy { length, pairs })
}

/// The Spencer damper matching `bingham` at `length`.
pub fn matched(bingham: DamperParams, length: f64) -> SpencerDamper {
    let [c_o, f_c, f_o] = bingham.values();
    SpencerDamper::matching(
        &SpencerDamper::SPENCER_1997,
        &MrDamper { c_o, f_c, f_o },
        length,
    )
}

fn pair(
    context: &Context,
    label: String,
    bingham: DamperParams,
    length: f64,
    scales: &GridRequest,
) -> Result<Pair, DriverError> {
    let study = context.study;
    let spencer = matched(bingham, length);
    let knees = [
        Knee::passive(bingham),
        Knee {
            spencer: Some(spencer),
            ..Knee::passive(bingham)
        },
    ];
    let cases = knees
        .iter()
        .map(|k| {
            let mut case = study.case(k.damper, context.convention);
            case.spencer = k.spencer;
            case
        })
        .collect();
    let mut scored = study.score(context.evaluator, cases).into_iter();
    let mut next = || scored.next().expect("two cases were scored");
    let normal = [next()?, next()?];
    let grids = knees.map(|k| {
        grid_of(
            study,
            context.evaluator,
            k,
            context.convention,
            Scales {
                amplitudes: &scales.amplitudes,
                frequencies: &scales.frequencies,
            },
            &Acceptance::default(),
        )
    });
    let thigh = study.gait.thigh()?;
    let work = |damper: Damper| -> Result<Work, DriverError> {
        let config = SwingConfig {
            damper,
            convention: context.convention,
            ..SwingConfig::default()
        };
        let (_, work) = simulate_with_work(
            &config,
            &thigh,
            study.gait.toe_off_state(),
            study.heel_contact(),
            crate::simulation::study::STEP,
        )?;
        Ok(work)
    };
    Ok(Pair {
        label,
        bingham,
        spencer,
        normal,
        grids,
        work: [work(bingham.to_model())?, work(Damper::Spencer(spencer))?],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_matched_damper_s_asymptote_is_the_bingham_damper() {
        let fit = DamperParams::Mr {
            c_o: 923.4,
            f_c: 42.97,
            f_o: -97.04,
        };
        let length = damper_length(&LegParams::PAPER, 0.0);
        let a = matched(fit, length).asymptote(length);
        for (ours, theirs) in [(a.c_o, 923.4), (a.f_c, 42.97), (a.f_o, -97.04)] {
            assert!((ours - theirs).abs() < 1e-9, "{ours} against {theirs}");
        }
    }
}
