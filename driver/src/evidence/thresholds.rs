//! How the robustness verdict depends on the thresholds of "acceptable":
//! every grid re-judged (no new simulation) with each threshold moved on its
//! own, the others at their defaults, so that "more robust" is shown not to
//! be the choice of one threshold, or shown to be one.

use crate::evidence::robustness::{Acceptance, Grid};

/// One setting of the thresholds and the acceptable count of each grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Variation {
    /// What was moved, e.g. "impact <= 5.0 rad/s".
    pub label: String,
    /// The thresholds.
    pub acceptance: Acceptance,
    /// Acceptable grid points of each grid, in the order given.
    pub counts: Vec<usize>,
}

/// The settings tried: the default, then each of the three thresholds moved
/// alone (peak-flexion band narrower and wider, impact-velocity limit from 4
/// to 8 rad/s, heel-contact margin from 10 to 30 ms).
pub fn settings() -> Vec<(String, Acceptance)> {
    let base = Acceptance::default();
    let mut all = vec![("default".to_string(), base)];
    for band in [(50.0, 70.0), (40.0, 80.0)] {
        all.push((
            format!("peak flexion {:.0}-{:.0} deg", band.0, band.1),
            Acceptance {
                flexion_band: band,
                ..base
            },
        ));
    }
    for v in [4.0, 5.0, 7.0, 8.0] {
        all.push((
            format!("impact <= {v:.1} rad/s"),
            Acceptance {
                max_impact_velocity: v,
                ..base
            },
        ));
    }
    for margin in [0.01, 0.02, 0.03] {
        all.push((
            format!(
                "full extension >= {:.0} ms before heel contact",
                margin * 1e3
            ),
            Acceptance {
                heel_contact_margin: margin,
                ..base
            },
        ));
    }
    all
}

/// Acceptable points of `grid` under `acceptance` (a failed simulation is
/// never acceptable).
pub fn count(grid: &Grid, acceptance: &Acceptance) -> usize {
    grid.cells
        .iter()
        .flatten()
        .filter(|c| {
            c.scored
                .as_ref()
                .is_some_and(|s| acceptance.judge(&s.metrics, c.heel_contact).is_ok())
        })
        .count()
}

/// Every setting of [`settings`] applied to every grid.
pub fn sensitivity(grids: &[&Grid]) -> Vec<Variation> {
    settings()
        .into_iter()
        .map(|(label, acceptance)| Variation {
            counts: grids.iter().map(|g| count(g, &acceptance)).collect(),
            label,
            acceptance,
        })
        .collect()
}

/// For two grids, the settings under which the first has more acceptable
/// points, fewer, and as many: (first ahead, second ahead, ties).
pub fn verdicts(variations: &[Variation], first: usize, second: usize) -> (usize, usize, usize) {
    variations.iter().fold((0, 0, 0), |(a, b, t), v| {
        match v.counts[first].cmp(&v.counts[second]) {
            std::cmp::Ordering::Greater => (a + 1, b, t),
            std::cmp::Ordering::Less => (a, b + 1, t),
            std::cmp::Ordering::Equal => (a, b, t + 1),
        }
    })
}
