//! Swing-phase control on the robustness grid: the study's commanded MR
//! damper, its controllers fitted against many gaits at once ([`fit`],
//! [`objective`]), and their grids beside the passive dampers'.
//!
//! **The commanded damper** ([`Commanded`]) is the passive MR fit's with its
//! viscous coefficient handed to the field: field off, c_o = 0 (the fit's
//! yield force and offset kept); full field adds Table 1's whole c_o range,
//! 1000 N s/m (`field_c_o`), with the default saturation and 10 ms lag. The
//! fit has its yield force on Table 1's lower bound, so the field gets no
//! yield-force gain. Every passive damper with that f_c and f_o is then one
//! constant command, the fit itself included ([`Commanded::command_for`]):
//! a controller can do no worse than the passive fit unless its law does.
//!
//! **The controllers**: the passive command that reproduces the fit (a
//! check: its grid is the passive fit's); the cadence schedule, a command per
//! knot fitted on the grid's column at that frequency scale; the phase law,
//! fitted on the training points, every other amplitude and frequency scale
//! of the grid, and judged on the whole grid, most of whose points it never
//! saw.

pub mod fit;
pub mod objective;

use swingknee_model::{CadenceSchedule, Controller, MrField};

use crate::context::Context;
use crate::evidence::robustness::{grid_of, Acceptance, Grid, Scales};
use crate::fitting::de::DeConfig;
use crate::request::{ControlBudget, GridRequest};
use crate::simulation::case::{Control, DamperParams, Knee};
use crate::DriverError;
use fit::{Knot, PhaseRun};

/// Table 1's c_o range, which the field spans, N s/m.
pub const FIELD_C_O: f64 = 1000.0;

/// The cadences of the schedule's knots: the grid's slowest and fastest
/// frequency scales and two between.
pub const KNOTS: [f64; 4] = [0.5, 0.75, 1.0, 1.2];

/// The study's commanded MR damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Commanded {
    /// The damper with the field off.
    pub off: DamperParams,
    /// How the field changes it.
    pub field: MrField,
}

impl Commanded {
    /// The commanded damper built on the passive MR fit `fit`.
    pub fn on(fit: DamperParams) -> Result<Self, DriverError> {
        let DamperParams::Mr { f_c, f_o, .. } = fit else {
            return Err(DriverError::Usage(
                "controllers command an MR damper: give an MR fit".into(),
            ));
        };
        Ok(Self {
            off: DamperParams::Mr { c_o: 0.0, f_c, f_o },
            // No yield-force gain (OFF's 0), the default shape and lag.
            field: MrField {
                c_o_gain: FIELD_C_O,
                ..MrField::OFF
            },
        })
    }

    /// The held command whose field gives the viscous coefficient `c_o`
    /// (0 to [`FIELD_C_O`] N s/m): the inverse of the field's map.
    pub fn command_for(&self, c_o: f64) -> f64 {
        let k = self.field.saturation;
        let share = (c_o / self.field.c_o_gain).clamp(0.0, 1.0);
        ((share * k.tanh()).atanh() / k).clamp(0.0, 1.0)
    }

    /// `law` commanding this damper.
    pub fn control(&self, law: Controller) -> Control {
        Control {
            field: self.field,
            law,
        }
    }
}

/// What the control study found.
#[derive(Debug, Clone)]
pub struct ControlStudy {
    /// The commanded damper.
    pub commanded: Commanded,
    /// The passive fit's c_o, and the command that gives it.
    pub passive: (f64, f64),
    /// The fitted schedule and its knots.
    pub schedule: (CadenceSchedule, Vec<Knot>),
    /// The phase law's runs, best first.
    pub phase: Vec<PhaseRun>,
    /// Each run's acceptable cells on the whole grid.
    pub phase_acceptable: Vec<usize>,
    /// The training points of the phase law (amplitude, frequency).
    pub training: Vec<(f64, f64)>,
    /// The grids: passive command, schedule, phase law.
    pub grids: Vec<Grid>,
}

/// Every other scale of `scales`, and the last.
fn every_other(scales: &[f64]) -> Vec<f64> {
    let mut kept: Vec<f64> = scales.iter().step_by(2).copied().collect();
    if let Some(&last) = scales.last() {
        if kept.last() != Some(&last) {
            kept.push(last);
        }
    }
    kept
}

/// Fits the controllers of the damper commanded on the passive MR fit `fit`
/// and runs their grids over `scales`.
pub fn run(
    context: &Context,
    fit: DamperParams,
    scales: &GridRequest,
    budget: &ControlBudget,
) -> Result<ControlStudy, DriverError> {
    let commanded = Commanded::on(fit)?;
    let c_o = fit.values()[0];
    let u = commanded.command_for(c_o);
    let schedule = fit::fit_schedule(context, &commanded, KNOTS, &scales.amplitudes)?;
    let training: Vec<(f64, f64)> = every_other(&scales.amplitudes)
        .iter()
        .flat_map(|&a| {
            every_other(&scales.frequencies)
                .into_iter()
                .map(move |f| (a, f))
        })
        .collect();
    let mut de = DeConfig::for_dim(5);
    de.population = budget.population;
    de.generations = budget.generations;
    let phase = fit::fit_phase(context, &commanded, &training, &de, &budget.seeds)?;
    let laws = [
        Controller::Passive(u),
        Controller::Scheduled {
            schedule: schedule.0,
            cadence: 1.0,
        },
        Controller::Phase(phase[0].gains),
    ];
    let grid = |law: Controller| {
        grid_of(
            context.study,
            context.evaluator,
            Knee {
                control: Some(commanded.control(law)),
                ..Knee::passive(commanded.off)
            },
            context.convention,
            Scales {
                amplitudes: &scales.amplitudes,
                frequencies: &scales.frequencies,
            },
            &Acceptance::default(),
        )
    };
    let grids: Vec<Grid> = laws.iter().map(|&law| grid(law)).collect();
    let phase_acceptable = std::iter::once(grids[2].acceptable())
        .chain(
            phase[1..]
                .iter()
                .map(|r| grid(Controller::Phase(r.gains)).acceptable()),
        )
        .collect();
    Ok(ControlStudy {
        commanded,
        passive: (c_o, u),
        schedule,
        phase,
        phase_acceptable,
        training,
        grids,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_passive_command_gives_the_fits_c_o() {
        let fit = DamperParams::Mr {
            c_o: 923.4,
            f_c: 0.0,
            f_o: -97.04,
        };
        let c = Commanded::on(fit).unwrap();
        for c_o in [0.0, 1.0, 500.0, 923.4, 1000.0] {
            let u = c.command_for(c_o);
            let d = c.field.damper(swingknee_model::MrDamper::TABLE_2, u);
            let raised = d.c_o - swingknee_model::MrDamper::TABLE_2.c_o;
            assert!((raised - c_o).abs() < 1e-9, "{c_o}: {raised}");
        }
        assert!(Commanded::on(DamperParams::Hydraulic {
            k: 1.0,
            l_o: 0.2,
            c: 1.0
        })
        .is_err());
    }

    #[test]
    fn the_training_points_are_every_other_scale_and_the_ends() {
        let scales: Vec<f64> = (0..15).map(|i| 0.5 + 0.05 * i as f64).collect();
        let kept = every_other(&scales);
        assert_eq!(kept.len(), 8);
        assert_eq!(kept[0], 0.5);
        assert_eq!(*kept.last().unwrap(), scales[14]);
        assert_eq!(
            every_other(&scales[..4]),
            vec![scales[0], scales[2], scales[3]]
        );
    }
}
