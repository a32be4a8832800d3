//! The typed record of a fit, as `fit.json` holds it: one serde struct that
//! the writer (`fit`, `study`) and every reader (`robustness`, `explore`)
//! share, so the file's schema lives in one place.
//!
//! Units: SI in every field except the ones whose name says `_deg`
//! (degrees, for display). Bounds are `[low, high]` pairs in the order of
//! the damper's parameter names (MR: c_o N s/m, f_c N, f_o N; hydraulic:
//! K N/m, l_o m, C N s/m).
//!
//! A hand-written file needs only `damper` and `parameters` per fit (what
//! `robustness` and `explore` read); every other field has a default.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use swingknee_model::SwingMetrics;

use crate::fitting::fit::Fit;
use crate::simulation::case::{DamperKind, DamperParams};

/// The metrics of one swing, by the driver's documented JSON names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricsRecord {
    /// Peak knee flexion, deg.
    pub max_flexion_deg: f64,
    /// Toe-off to the first full extension, s (null: none).
    pub swing_duration_s: Option<f64>,
    /// Shank angular velocity at 0.3 s, rad/s (null: not simulated).
    pub shank_velocity_at_0_3_s_rad_s: Option<f64>,
    /// Shank angular velocity at full extension, rad/s (null: none).
    pub shank_velocity_at_extension_rad_s: Option<f64>,
    /// Largest extension-stop force, N.
    pub peak_stop_force_n: f64,
    /// RMS knee-angle error against normal gait over the window, deg.
    pub rms_error_deg: f64,
    /// Mean absolute knee-angle error, deg.
    pub mean_abs_error_deg: f64,
    /// The objective R of Eq. (6), rad^2 s.
    pub objective: f64,
}

impl From<&SwingMetrics> for MetricsRecord {
    fn from(m: &SwingMetrics) -> Self {
        Self {
            max_flexion_deg: m.max_flexion.to_degrees(),
            swing_duration_s: m.swing_duration,
            shank_velocity_at_0_3_s_rad_s: m.shank_velocity_at_0_3_s,
            shank_velocity_at_extension_rad_s: m.shank_velocity_at_extension,
            peak_stop_force_n: m.peak_stop_force,
            rms_error_deg: m.rms_error.to_degrees(),
            mean_abs_error_deg: m.mean_abs_error.to_degrees(),
            objective: m.objective,
        }
    }
}

/// Which bounds a fit searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundsSet {
    /// The paper's Table 1 (or --bounds over it, for `fit`).
    #[default]
    Table1,
    /// Widened until no parameter sits on a bound that is not a physical
    /// limit (`widen`).
    Widened,
}

/// What a fit was run for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// A differential-evolution run of the agreement check (one seed, one
    /// population size).
    Search,
    /// A widening round whose optimum still sat on a non-physical bound.
    WideningRound,
    /// The optimum the conclusions use: the best search of its bounds set,
    /// polished (and the one fit of `swingknee fit`).
    #[default]
    Optimum,
}

/// One fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FitRecord {
    /// The damper.
    pub damper: DamperKind,
    /// Which bounds.
    pub bounds_set: BoundsSet,
    /// What the fit was for.
    pub role: Role,
    /// Widening round (0: the starting bounds).
    pub round: usize,
    /// The fitted parameters by the FMU's variable names (SI).
    pub parameters: BTreeMap<String, f64>,
    /// Their metrics (always written; absent only in a hand-written file).
    pub metrics: Option<MetricsRecord>,
    /// Bounds searched, `[low, high]` per parameter in name order (SI).
    pub bounds: Vec<[f64; 2]>,
    /// Parameters within 0.1 % of the range from a bound.
    pub on_bounds: Vec<String>,
    /// The random seed of the search.
    pub seed: u64,
    /// Population size.
    pub population: usize,
    /// Generations run.
    pub generations: usize,
    /// Swings simulated.
    pub evaluations: usize,
    /// Wall time, s.
    pub seconds: f64,
    /// Whether the point was polished by the pattern search.
    pub polished: bool,
}

impl Default for FitRecord {
    /// An MR record with no parameters (what serde fills a hand-written
    /// record's missing fields from).
    fn default() -> Self {
        Self {
            damper: DamperKind::Mr,
            bounds_set: BoundsSet::default(),
            role: Role::default(),
            round: 0,
            parameters: BTreeMap::new(),
            metrics: None,
            bounds: Vec::new(),
            on_bounds: Vec::new(),
            seed: 0,
            population: 0,
            generations: 0,
            evaluations: 0,
            seconds: 0.0,
            polished: false,
        }
    }
}

impl FitRecord {
    /// The record of `fit`.
    pub fn of(fit: &Fit, bounds_set: BoundsSet, role: Role, round: usize) -> Self {
        let damper = fit.best.case.damper;
        Self {
            damper: damper.kind(),
            bounds_set,
            role,
            round,
            parameters: parameters(&damper),
            metrics: Some((&fit.best.metrics).into()),
            bounds: fit
                .options
                .bounds
                .iter()
                .map(|&(lo, hi)| [lo, hi])
                .collect(),
            on_bounds: fit.on_bounds.iter().map(|s| s.to_string()).collect(),
            seed: fit.options.de.seed,
            population: fit.options.de.population,
            generations: fit.generations,
            evaluations: fit.evaluations,
            seconds: fit.seconds,
            polished: fit.options.polish,
        }
    }

    /// The damper these parameters describe, if every name is there.
    pub fn damper_params(&self) -> Option<DamperParams> {
        let names = self.damper.parameter_names();
        let mut values = [0.0; 3];
        for (v, n) in values.iter_mut().zip(names) {
            *v = *self.parameters.get(n)?;
        }
        Some(DamperParams::new(self.damper, values))
    }
}

/// Parameters by the FMU's variable names.
pub fn parameters(d: &DamperParams) -> BTreeMap<String, f64> {
    d.kind()
        .parameter_names()
        .iter()
        .zip(d.values())
        .map(|(n, v)| (n.to_string(), v))
        .collect()
}

/// The whole `fit.json`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FitFile {
    /// Every fit, in the order they were made.
    pub fits: Vec<FitRecord>,
}

impl FitFile {
    /// Reads `path`; missing or unreadable: `None`.
    pub fn read(path: &Path) -> Option<Self> {
        let text = std::fs::read_to_string(path).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// For each damper, the parameters that stand for it: the first record
    /// marked [`Role::Optimum`] (the study writes its Table 1 optimum first),
    /// else its first record.
    pub fn standing(&self) -> Vec<DamperParams> {
        [DamperKind::Mr, DamperKind::Hydraulic]
            .iter()
            .filter_map(|&kind| {
                let of_kind = || self.fits.iter().filter(move |f| f.damper == kind);
                of_kind()
                    .find(|f| f.role == Role::Optimum)
                    .or_else(|| of_kind().next())
                    .and_then(FitRecord::damper_params)
            })
            .collect()
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_reads_back_what_was_written() {
        let record = FitRecord {
            damper: DamperKind::Hydraulic,
            bounds_set: BoundsSet::Widened,
            role: Role::Optimum,
            round: 3,
            parameters: parameters(&DamperParams::new(
                DamperKind::Hydraulic,
                [4630.0, 0.188, 773.0],
            )),
            metrics: Some(MetricsRecord {
                max_flexion_deg: 60.0,
                swing_duration_s: Some(0.34),
                shank_velocity_at_0_3_s_rad_s: None,
                shank_velocity_at_extension_rad_s: Some(-2.0),
                peak_stop_force_n: 10.0,
                rms_error_deg: 0.2,
                mean_abs_error_deg: 0.1,
                objective: 1e-5,
            }),
            bounds: vec![[0.0, 2e4], [0.0, 0.416], [0.0, 2000.0]],
            on_bounds: vec![],
            seed: 1,
            population: 45,
            generations: 200,
            evaluations: 9046,
            seconds: 1.0,
            polished: true,
        };
        let search = FitRecord {
            role: Role::Search,
            parameters: parameters(&DamperParams::new(DamperKind::Hydraulic, [1.0, 2.0, 3.0])),
            ..record.clone()
        };
        let file = FitFile {
            fits: vec![search.clone(), record.clone()],
        };
        let text = serde_json::to_string(&file).unwrap();
        let back: FitFile = serde_json::from_str(&text).unwrap();
        assert_eq!(back, file);
        // The optimum stands for the damper, not the earlier search.
        assert_eq!(
            back.standing(),
            vec![DamperParams::new(
                DamperKind::Hydraulic,
                [4630.0, 0.188, 773.0]
            )]
        );
        assert!(text.contains("\"bounds_set\":\"widened\""));
        // A hand-written file with parameters only.
        let hand: FitFile = serde_json::from_str(
            r#"{"fits": [{"damper": "mr", "parameters": {"c_o": 500.0, "f_c": 1.5, "f_o": -90.0}}]}"#,
        )
        .unwrap();
        assert_eq!(
            hand.standing(),
            vec![DamperParams::new(DamperKind::Mr, [500.0, 1.5, -90.0])]
        );
    }
}
