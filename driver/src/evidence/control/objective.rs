//! How far a swing is from acceptable: the controllers' fitting objective,
//! a smooth stand-in for the count of acceptable grid points (which a search
//! cannot follow: it is flat between flips).
//!
//! Each of the three rules of [`Acceptance`] contributes its shortfall, in
//! units that weigh them alike: 10 ms of lateness at full extension, 5 deg of
//! peak flexion outside the band, 0.5 rad/s of impact speed above the limit
//! each cost 1. The rules are tightened by a margin (5 ms, 1 deg, 0.2 rad/s),
//! so that a fitted controller does not sit on a limit, where the smallest
//! change of the gait flips the verdict. A swing that never extends costs
//! [`NO_EXTENSION`]. A small tracking term (1e-3 per degree of RMS error
//! against the normal knee) orders controllers that meet every rule.

use swingknee_model::SwingMetrics;

use crate::evidence::robustness::Acceptance;

/// The cost of a swing that does not reach full extension in the simulated
/// time (the lateness of one extending 10 ms after the end, at least).
pub const NO_EXTENSION: f64 = 10.0;

/// Margins inside the rules: (lateness s, flexion deg, impact rad/s).
const MARGINS: (f64, f64, f64) = (0.005, 1.0, 0.2);

/// The units in which the shortfalls are counted: (s, deg, rad/s).
const UNITS: (f64, f64, f64) = (0.01, 5.0, 0.5);

/// Weight of the RMS knee-angle error, per degree.
const TRACKING: f64 = 1e-3;

/// The shortfall of `m` (a gait whose heel contact is at `heel_contact` s)
/// from `acceptance`'s rules tightened by the margins, plus the tracking
/// term; 0 only for a perfect swing, finite (a NaN metric counts as no
/// extension).
pub fn shortfall(m: &SwingMetrics, heel_contact: f64, acceptance: &Acceptance) -> f64 {
    let (late_margin, flexion_margin, impact_margin) = MARGINS;
    let deadline = heel_contact - acceptance.heel_contact_margin - late_margin;
    let flexion = m.max_flexion.to_degrees();
    let late = match (m.swing_duration, m.shank_velocity_at_extension) {
        (Some(t), Some(v)) if t.is_finite() && v.is_finite() && flexion.is_finite() => {
            (t - deadline).max(0.0) / UNITS.0
        }
        _ => return NO_EXTENSION + TRACKING * finite(m.rms_error.to_degrees()),
    };
    let (low, high) = acceptance.flexion_band;
    let outside = (low + flexion_margin - flexion)
        .max(flexion - (high - flexion_margin))
        .max(0.0);
    let impact = m.shank_velocity_at_extension.map_or(0.0, f64::abs);
    let fast = (impact - (acceptance.max_impact_velocity - impact_margin)).max(0.0);
    late + outside / UNITS.1 + fast / UNITS.2 + TRACKING * finite(m.rms_error.to_degrees())
}

/// A NaN or infinite error (a failed metric) as a large finite one.
fn finite(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        NO_EXTENSION
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(duration: Option<f64>, flexion_deg: f64, impact: f64) -> SwingMetrics {
        SwingMetrics {
            max_flexion: flexion_deg.to_radians(),
            time_of_max_flexion: 0.1,
            swing_duration: duration,
            shank_velocity_at_0_3_s: Some(1.0),
            shank_velocity_at_extension: duration.map(|_| -impact),
            peak_stop_force: 0.0,
            rms_error: 0.0,
            mean_abs_error: 0.0,
            objective: 0.0,
        }
    }

    #[test]
    fn each_rule_costs_its_shortfall_beyond_the_margin() {
        let rules = Acceptance::default();
        let hc = 0.3861;
        assert_eq!(shortfall(&metrics(Some(0.3), 60.0, 4.0), hc, &rules), 0.0);
        // 10 ms after heel contact: 15 ms past the deadline 5 ms before it.
        let late = shortfall(&metrics(Some(hc + 0.010), 60.0, 4.0), hc, &rules);
        assert!((late - 1.5).abs() < 1e-9, "{late}");
        // 80 deg: 6 deg above 74.
        let high = shortfall(&metrics(Some(0.3), 80.0, 4.0), hc, &rules);
        assert!((high - 1.2).abs() < 1e-12, "{high}");
        let low = shortfall(&metrics(Some(0.3), 44.0, 4.0), hc, &rules);
        assert!((low - 0.4).abs() < 1e-12, "{low}");
        // 6.3 rad/s: 0.5 above 5.8.
        let fast = shortfall(&metrics(Some(0.3), 60.0, 6.3), hc, &rules);
        assert!((fast - 1.0).abs() < 1e-12, "{fast}");
        assert_eq!(
            shortfall(&metrics(None, 60.0, 0.0), hc, &rules),
            NO_EXTENSION
        );
        // A NaN in any metric the rules read counts as no extension.
        for spoil in [
            |m: &mut SwingMetrics| m.max_flexion = f64::NAN,
            |m: &mut SwingMetrics| m.swing_duration = Some(f64::NAN),
            |m: &mut SwingMetrics| m.shank_velocity_at_extension = Some(f64::NAN),
        ] {
            let mut bad = metrics(Some(0.3), 60.0, 4.0);
            spoil(&mut bad);
            assert_eq!(shortfall(&bad, hc, &rules), NO_EXTENSION);
        }
        // The tracking term comes on top of no extension too.
        let mut lost = metrics(None, 60.0, 0.0);
        lost.rms_error = 2f64.to_radians();
        let cost = shortfall(&lost, hc, &rules);
        assert!((cost - (NO_EXTENSION + 2e-3)).abs() < 1e-12, "{cost}");
        // The rules' own margin before heel contact moves the deadline.
        let early = Acceptance {
            heel_contact_margin: 0.01,
            ..rules
        };
        let cost = shortfall(&metrics(Some(hc - 0.010), 60.0, 4.0), hc, &early);
        assert!(
            (cost - 0.5).abs() < 1e-9,
            "5 ms past a deadline 15 ms before: {cost}"
        );
    }

    #[test]
    fn an_acceptable_swing_inside_the_margins_costs_only_its_tracking() {
        let mut m = metrics(Some(0.3), 60.0, 4.0);
        m.rms_error = 2f64.to_radians();
        let cost = shortfall(&m, 0.3861, &Acceptance::default());
        assert!((cost - 2e-3).abs() < 1e-15, "{cost}");
    }
}
