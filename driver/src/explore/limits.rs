//! How far the explorer lets each input go: the damper parameters (Table 1
//! widened) and the amplitude and frequency scales of the thigh motion.

use crate::simulation::case::DamperKind;

/// How far the server lets a parameter go: Table 1's range widened this many
/// times about its centre (lower bounds of non-negative parameters stay 0).
pub const WIDEN_LIMIT: f64 = 64.0;

/// The range accepted for the amplitude and frequency scale factors.
pub const SCALE_LIMITS: (f64, f64) = (0.1, 3.0);

/// `range` widened `factor` times about its centre, floored at 0 when
/// `floor` (the page's "widen" button does the same).
pub fn widen((lo, hi): (f64, f64), factor: f64, floor: bool) -> (f64, f64) {
    let centre = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo) * factor;
    let lo = centre - half;
    (if floor { lo.max(0.0) } else { lo }, centre + half)
}

/// The values the server accepts for each parameter of `kind`.
pub fn limits(kind: DamperKind) -> [(f64, f64); 3] {
    let bounds = kind.table_1_bounds();
    let floor = kind.non_negative();
    [0, 1, 2].map(|i| widen(bounds[i], WIDEN_LIMIT, floor[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_widen_table_1() {
        assert_eq!(widen((0.0, 1000.0), 2.0, true), (0.0, 1500.0));
        assert_eq!(widen((-300.0, 250.0), 2.0, false), (-575.0, 525.0));
        let l = limits(DamperKind::Hydraulic);
        assert_eq!(l[0].0, 0.0);
        assert!(l[0].1 > 1500.0);
    }

    /// Every corner of the explorer's box is a damper the FMU accepts (the
    /// model's physical ceilings lie beyond it).
    #[test]
    fn the_explorers_box_is_within_the_models_ceilings() {
        use crate::simulation::case::DamperParams;
        for kind in [DamperKind::Mr, DamperKind::Hydraulic] {
            let l = limits(kind);
            for corner in 0..8 {
                let p = [0, 1, 2].map(|i| if corner >> i & 1 == 0 { l[i].0 } else { l[i].1 });
                let damper = DamperParams::new(kind, p).to_model();
                assert!(damper.validate().is_ok(), "{kind:?} {p:?}");
            }
        }
    }
}
