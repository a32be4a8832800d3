//! `fit --data TRIAL --swing all`: one fit per swing of a trial, and how much
//! the fitted parameters vary from stride to stride.

use serde_json::{json, Value};

use crate::fitting::fit::Fit;

/// Mean, sample standard deviation, min and max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1; 0 for one value).
    pub sd: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Spread {
    /// Of `values` (at least one).
    pub fn of(values: &[f64]) -> Self {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Self {
            mean,
            sd: var.sqrt(),
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// Per swing (label, its fits of the same dampers in the same order): a
/// Markdown table of every fitted parameter and its spread, and the JSON.
pub fn table(swings: &[(String, Vec<Fit>)]) -> (String, Value) {
    let mut text = String::from(
        "| Damper | Parameter | Per swing | Mean | SD | Min | Max |\n|---|---|---|---|---|---|---|\n",
    );
    let mut items = Vec::new();
    let Some((_, first)) = swings.first() else {
        return (text, json!({ "swings": [] }));
    };
    for (d, fit) in first.iter().enumerate() {
        let kind = fit.options.kind;
        for (p, name) in kind.parameter_names().iter().enumerate() {
            let values: Vec<f64> = swings
                .iter()
                .map(|(_, fits)| fits[d].best.case.damper.values()[p])
                .collect();
            let s = Spread::of(&values);
            text += &format!(
                "| {} | {name} | {} | {:.4} | {:.4} | {:.4} | {:.4} |\n",
                kind.label(),
                values
                    .iter()
                    .map(|v| format!("{v:.4}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                s.mean,
                s.sd,
                s.min,
                s.max
            );
            items.push(json!({
                "damper": kind, "parameter": name, "per_swing": values,
                "mean": s.mean, "sd": s.sd, "min": s.min, "max": s.max,
            }));
        }
    }
    let per_swing: Vec<Value> = swings
        .iter()
        .map(|(label, fits)| {
            json!({ "swing": label, "fits": fits.iter().map(crate::report::tables::fit_json).collect::<Vec<_>>() })
        })
        .collect();
    (text, json!({ "swings": per_swing, "spread": items }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_of_known_values() {
        let s = Spread::of(&[1.0, 2.0, 3.0, 6.0]);
        assert_eq!((s.mean, s.min, s.max), (3.0, 1.0, 6.0));
        // Sample variance: (4 + 1 + 0 + 9) / 3.
        assert!((s.sd - (14.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(Spread::of(&[5.0]).sd, 0.0);
    }
}
