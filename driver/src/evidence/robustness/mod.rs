//! Robustness: fitted dampers held fixed while the thigh motion of Eq. (7) is
//! scaled in amplitude and frequency, and one definition of an acceptable
//! swing applied to both dampers.

use swingknee_model::{Controller, ForceConvention, SpencerDamper, SwingMetrics};

use crate::context::Context;
use crate::request::GridRequest;
use crate::simulation::case::{Control, DamperParams, Knee, SwingCase, ThighChoice};
use crate::simulation::runner::Runner;
use crate::simulation::study::{Scored, Study, STEP};
use crate::DriverError;

/// When a swing is acceptable. The paper leaves this undefined; ours:
/// 1. the knee returns to full extension at least `heel_contact_margin`
///    before heel contact (Winter's heel contact at 0.3861 s, stretched to
///    0.3861 / F_s by frequency scaling), so the foot lands on an extended
///    knee;
/// 2. peak flexion within `flexion_band` of normal (60.6 deg) — enough toe
///    clearance, no excessive heel rise;
/// 3. the shank reaches full extension at no more than
///    `max_impact_velocity` (rad/s), so a bumper can stop it without a
///    harsh terminal impact.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Acceptance {
    /// Allowed peak flexion, deg (low, high).
    pub flexion_band: (f64, f64),
    /// Largest shank angular velocity at full extension, rad/s.
    pub max_impact_velocity: f64,
    /// How long before heel contact full extension must come, s.
    pub heel_contact_margin: f64,
}

impl Default for Acceptance {
    /// Peak flexion 45 to 75 deg (normal 60.6 +/- about 15), impact at most
    /// 6 rad/s, full extension by heel contact (no margin).
    fn default() -> Self {
        Self {
            flexion_band: (45.0, 75.0),
            max_impact_velocity: 6.0,
            heel_contact_margin: 0.0,
        }
    }
}

impl Acceptance {
    /// Whether `m` is acceptable for a gait whose heel contact is at
    /// `heel_contact` s, and if not, why: the first of rules 1 to 3 that
    /// fails, in that order. Each limit is inclusive (a swing exactly at it
    /// is acceptable), and a NaN metric fails its rule rather than passing it.
    pub fn judge(&self, m: &SwingMetrics, heel_contact: f64) -> Result<(), String> {
        let flexion = m.max_flexion.to_degrees();
        // Duration and impact velocity both come from the first return to
        // full extension, so one without the other is no extension either.
        let (t, v) = match (m.swing_duration, m.shank_velocity_at_extension) {
            (Some(t), Some(v)) => (t, v),
            _ => {
                return Err(format!(
                    "no full extension by heel contact ({heel_contact:.3} s)"
                ))
            }
        };
        if t.is_nan() || t > heel_contact - self.heel_contact_margin {
            return Err(if self.heel_contact_margin > 0.0 {
                format!(
                    "full extension at {t:.3} s, less than {:.0} ms before heel contact",
                    self.heel_contact_margin * 1e3
                )
            } else {
                format!("full extension at {t:.3} s, after heel contact")
            });
        }
        if !(self.flexion_band.0..=self.flexion_band.1).contains(&flexion) {
            return Err(format!(
                "peak flexion {flexion:.1} deg outside {:.0}-{:.0} deg",
                self.flexion_band.0, self.flexion_band.1
            ));
        }
        if v.is_nan() || v.abs() > self.max_impact_velocity {
            return Err(format!(
                "impact at {:.2} rad/s > {:.1} rad/s",
                v.abs(),
                self.max_impact_velocity
            ));
        }
        Ok(())
    }
}

/// One grid point.
#[derive(Debug, Clone)]
pub struct Cell {
    /// A_s.
    pub amplitude: f64,
    /// F_s.
    pub frequency: f64,
    /// The scaled gait's heel contact, s.
    pub heel_contact: f64,
    /// The swing (None: the simulation failed, with the reason in `verdict`).
    pub scored: Option<Scored>,
    /// Ok when acceptable, else the first reason it is not.
    pub verdict: Result<(), String>,
}

/// A robustness grid for one damper.
#[derive(Debug, Clone)]
pub struct Grid {
    /// The damper, held fixed (a controlled damper's field-off damper).
    pub damper: DamperParams,
    /// The controller of a commanded MR damper, at unit cadence (a
    /// scheduled law takes each column's frequency scale as its cadence).
    pub control: Option<Control>,
    /// The Spencer damper that acted instead of `damper`, if any.
    pub spencer: Option<SpencerDamper>,
    /// Amplitude scales (rows).
    pub amplitudes: Vec<f64>,
    /// Frequency scales (columns).
    pub frequencies: Vec<f64>,
    /// cells[row][column].
    pub cells: Vec<Vec<Cell>>,
}

impl Grid {
    /// "MR" or "hydraulic", the Spencer model's, or the controller's law
    /// with "MR".
    pub fn label(&self) -> &'static str {
        match self.control.map(|c| c.law) {
            None if self.spencer.is_some() => "MR, Spencer model",
            None => self.damper.kind().label(),
            Some(Controller::Passive(_)) => "MR, passive command",
            Some(Controller::Scheduled { .. }) => "MR, cadence-scheduled",
            Some(Controller::Phase(_)) => "MR, phase-controlled",
        }
    }

    /// How many cells are acceptable.
    pub fn acceptable(&self) -> usize {
        self.cells
            .iter()
            .flatten()
            .filter(|c| c.verdict.is_ok())
            .count()
    }

    /// The cell at the given scales, if on the grid.
    pub fn at(&self, amplitude: f64, frequency: f64) -> Option<&Cell> {
        let r = self
            .amplitudes
            .iter()
            .position(|a| (a - amplitude).abs() < 1e-9)?;
        let c = self
            .frequencies
            .iter()
            .position(|f| (f - frequency).abs() < 1e-9)?;
        Some(&self.cells[r][c])
    }

    /// The smallest scale from which every larger scale up to 1 is
    /// acceptable, along the other factor held at 1 (the paper's "acceptable
    /// at 70 % or more"): (amplitude, frequency).
    pub fn acceptable_from(&self) -> (Option<f64>, Option<f64>) {
        let from = |values: &[f64], ok: &dyn Fn(f64) -> bool| {
            let mut from = None;
            for &v in values.iter().rev().filter(|v| **v <= 1.0 + 1e-9) {
                if !ok(v) {
                    break;
                }
                from = Some(v);
            }
            from
        };
        let ok = |a: f64, f: f64| self.at(a, f).is_some_and(|c| c.verdict.is_ok());
        (
            from(&self.amplitudes, &|a| ok(a, 1.0)),
            from(&self.frequencies, &|f| ok(1.0, f)),
        )
    }
}

/// The grid `lo, lo + step, ..., hi` (inclusive, rounded to 1e-9).
pub fn scales(lo: f64, hi: f64, step: f64) -> Result<Vec<f64>, DriverError> {
    if !(lo > 0.0 && hi >= lo && step > 0.0 && lo.is_finite() && hi.is_finite()) {
        return Err(DriverError::Usage(format!(
            "scale range {lo}:{hi}:{step} must have 0 < low <= high and a positive step"
        )));
    }
    let n = ((hi - lo) / step + 1e-9).floor() as usize;
    Ok((0..=n)
        .map(|i| ((lo + i as f64 * step) * 1e9).round() / 1e9)
        .collect())
}

/// The swing of grid point (`a`, `f`): Eq. (7) scaled, from Winter's
/// toe-off to the scaled heel contact (at least the metric window's end),
/// the knee's controller, if any, at cadence `f`.
pub fn grid_case(
    study: &Study,
    knee: Knee,
    convention: ForceConvention,
    a: f64,
    f: f64,
) -> SwingCase {
    SwingCase {
        damper: knee.damper,
        convention,
        thigh: ThighChoice::Harmonic {
            amplitude: a,
            frequency: f,
        },
        initial: study.gait.toe_off_state(),
        t_end: (study.heel_contact() / f).max(study.window.end),
        step: STEP,
        control: knee.control.map(|c| Control {
            law: c.law.at_cadence(f),
            ..c
        }),
        spencer: knee.spencer,
    }
}

/// Robustness grids of the given dampers, with a progress bar.
pub fn grids(context: &Context, dampers: &[DamperParams], scales: &GridRequest) -> Vec<Grid> {
    let (amplitudes, frequencies) = (&scales.amplitudes, &scales.frequencies);
    let bar = context.progress(
        (dampers.len() * amplitudes.len() * frequencies.len()) as u64,
        "robustness",
    );
    let grids = dampers
        .iter()
        .map(|d| {
            let g = grid(
                context.study,
                context.evaluator,
                *d,
                context.convention,
                amplitudes,
                frequencies,
                &Acceptance::default(),
            );
            bar.inc((amplitudes.len() * frequencies.len()) as u64);
            g
        })
        .collect();
    bar.finish_and_clear();
    grids
}

/// Simulates the damper over the amplitude x frequency grid of Eq. (7).
pub fn grid(
    study: &Study,
    runner: &dyn Runner,
    damper: DamperParams,
    convention: ForceConvention,
    amplitudes: &[f64],
    frequencies: &[f64],
    acceptance: &Acceptance,
) -> Grid {
    let scales = Scales {
        amplitudes,
        frequencies,
    };
    grid_of(
        study,
        runner,
        Knee::passive(damper),
        convention,
        scales,
        acceptance,
    )
}

/// The scales of a grid: its rows and its columns.
#[derive(Debug, Clone, Copy)]
pub struct Scales<'a> {
    /// Amplitude scales (rows).
    pub amplitudes: &'a [f64],
    /// Frequency scales (columns).
    pub frequencies: &'a [f64],
}

/// [`grid`] for a damper under `control`, if any: a scheduled law gets each
/// column's frequency scale as its cadence (the cadence the knee measured
/// over the last stride).
pub fn grid_of(
    study: &Study,
    runner: &dyn Runner,
    knee: Knee,
    convention: ForceConvention,
    scales: Scales,
    acceptance: &Acceptance,
) -> Grid {
    let Scales {
        amplitudes,
        frequencies,
    } = scales;
    let mut cases = Vec::new();
    for &a in amplitudes {
        for &f in frequencies {
            cases.push(grid_case(study, knee, convention, a, f));
        }
    }
    let mut results = study.score(runner, cases).into_iter();
    let cells = amplitudes
        .iter()
        .map(|&a| {
            frequencies
                .iter()
                .map(|&f| {
                    let heel_contact = study.heel_contact() / f;
                    match results.next() {
                        Some(Ok(scored)) => Cell {
                            amplitude: a,
                            frequency: f,
                            heel_contact,
                            verdict: acceptance.judge(&scored.metrics, heel_contact),
                            scored: Some(scored),
                        },
                        Some(Err(e)) => Cell {
                            amplitude: a,
                            frequency: f,
                            heel_contact,
                            scored: None,
                            verdict: Err(e.to_string()),
                        },
                        None => Cell {
                            amplitude: a,
                            frequency: f,
                            heel_contact,
                            scored: None,
                            verdict: Err("not simulated".into()),
                        },
                    }
                })
                .collect()
        })
        .collect();
    Grid {
        damper: knee.damper,
        control: knee.control,
        spencer: knee.spencer,
        amplitudes: amplitudes.to_vec(),
        frequencies: frequencies.to_vec(),
        cells,
    }
}

#[cfg(test)]
mod tests;
