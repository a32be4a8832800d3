//! The study's verdicts under one bounds set, drawn from the numbers: which
//! damper follows normal gait more closely, which is more robust, and
//! whether either verdict is larger than what the error budget and the
//! threshold choice can move.

use crate::evidence::analysis::Optimum;
use crate::evidence::thresholds::{self, Variation};
use crate::simulation::case::DamperKind;

/// The comparison of the two dampers under one bounds set.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The damper with the smaller RMS error.
    pub tracks_better: DamperKind,
    /// RMS errors, deg: (MR, hydraulic).
    pub rms_deg: (f64, f64),
    /// The largest |re-fitted RMS change| of either damper's error budget,
    /// deg.
    pub budget_deg: f64,
    /// Acceptable grid points under the default thresholds: (MR, hydraulic).
    pub acceptable: (usize, usize),
    /// Points of each grid.
    pub grid_points: usize,
    /// The damper with more acceptable points under the default thresholds
    /// (`None`: as many).
    pub more_robust: Option<DamperKind>,
    /// Threshold settings under which MR has more acceptable points, the
    /// hydraulic more, and as many.
    pub settings: (usize, usize, usize),
    /// Whether both fits' seeds agreed within the tolerance.
    pub seeds_agree: bool,
}

/// The verdict for `pair` (MR, hydraulic), whose grids are columns `columns`
/// of `variations`.
pub fn verdict(pair: &[Optimum], variations: &[Variation], columns: (usize, usize)) -> Verdict {
    let rms = |o: &Optimum| o.fit().best.metrics.rms_error.to_degrees();
    let (mr, hy) = (&pair[0], &pair[1]);
    let rms_deg = (rms(mr), rms(hy));
    let budget_deg = pair
        .iter()
        .flat_map(|o| o.budget.effects.iter().map(|e| e.refit_change_deg.abs()))
        .fold(0.0, f64::max);
    let default = &variations[0];
    let acceptable = (default.counts[columns.0], default.counts[columns.1]);
    let more_robust = match acceptable.0.cmp(&acceptable.1) {
        std::cmp::Ordering::Greater => Some(DamperKind::Mr),
        std::cmp::Ordering::Less => Some(DamperKind::Hydraulic),
        std::cmp::Ordering::Equal => None,
    };
    Verdict {
        tracks_better: if rms_deg.0 <= rms_deg.1 {
            DamperKind::Mr
        } else {
            DamperKind::Hydraulic
        },
        rms_deg,
        budget_deg,
        acceptable,
        grid_points: mr.grid.cells.iter().flatten().count(),
        more_robust,
        settings: thresholds::verdicts(variations, columns.0, columns.1),
        seeds_agree: pair.iter().all(|o| o.agreement.agrees),
    }
}

impl Verdict {
    /// Whether the RMS gap between the dampers exceeds the budget's largest
    /// change, so no modelling choice of the budget can reverse it.
    pub fn accuracy_is_firm(&self) -> bool {
        (self.rms_deg.0 - self.rms_deg.1).abs() > 2.0 * self.budget_deg
    }
}
