//! Bounds that do not bind: the physical limits of each damper parameter and
//! the widening of a fit's bounds until no parameter sits on a bound that is
//! not one of them.
//!
//! Physical floors: a negative damping (c_o, C), stiffness (K), free length
//! (l_o) or yield force (f_c) has no meaning, so 0 is a limit. The MR offset
//! f_o (an accumulator's push or pull) may have either sign.
//!
//! Physical ceilings, from the largest force a knee damper of this size
//! produces: a swing-phase cylinder of about 20 mm bore at a working
//! pressure of about 16 MPa gives `F_MAX = pi (0.01 m)^2 16 MPa = 5 kN`.
//! A force term may not exceed it within the knee's range of motion:
//! * |f_o| and f_c <= F_MAX (forces themselves);
//! * c_o and C <= F_MAX / 0.01 m/s = 5e5 N s/m: more damping than that
//!   reaches the cylinder's whole force at 1 cm/s, 3 % of a swing's peak
//!   damper speed, i.e. a locked knee;
//! * K <= F_MAX / 0.01 m = 5e5 N/m: the whole force within 1 cm of a
//!   stroke of about 10 cm (x runs from |b - s| = 0.152 m to b + s = 0.252 m
//!   with the paper's pins);
//! * l_o <= 0.5 m: a spring longer than the shank (about 0.43 m for the
//!   paper's subject by Winter's segment proportions) does not fit in it.
//!
//! None of these is near a fitted value; they only guarantee that widening
//! ends. A fit that reaches one is reported as sitting on a physical limit.

use crate::fitting::fit::Fit;
use crate::simulation::case::DamperKind;
use crate::DriverError;

/// Largest force of a knee damper of this size, N (module docs).
pub const F_MAX: f64 = 5.0e3;

/// The physical range of each of `kind`'s parameters, in name order (SI):
/// the floor 0 where [`DamperKind::non_negative`] says so, else the
/// negative ceiling.
pub fn physical_limits(kind: DamperKind) -> [(f64, f64); 3] {
    let damping = F_MAX / 0.01;
    let ceilings = match kind {
        DamperKind::Mr => [damping, F_MAX, F_MAX],
        DamperKind::Hydraulic => [F_MAX / 0.01, 0.5, damping],
    };
    let non_negative = kind.non_negative();
    [0, 1, 2].map(|i| {
        let floor = if non_negative[i] { 0.0 } else { -ceilings[i] };
        (floor, ceilings[i])
    })
}

/// Whether `value` sits within 0.1 % of the range from `bound` (the rule of
/// [`Fit::on_bounds`]).
fn at(value: f64, bound: f64, width: f64) -> bool {
    (value - bound).abs() < 1e-3 * width
}

/// The parameters of `fit` that sit on a bound that is not a physical limit.
pub fn binding(fit: &Fit) -> Vec<&'static str> {
    let kind = fit.options.kind;
    let limits = physical_limits(kind);
    let values = fit.best.case.damper.values();
    kind.parameter_names()
        .into_iter()
        .enumerate()
        .filter(|&(i, _)| {
            let (lo, hi) = fit.options.bounds[i];
            let width = hi - lo;
            (at(values[i], lo, width) && lo > limits[i].0)
                || (at(values[i], hi, width) && hi < limits[i].1)
        })
        .map(|(_, n)| n)
        .collect()
}

/// The bounds of the next round, or `None` when no bound of `fit` binds: a
/// binding upper bound moves out to three times the range (a geometric
/// growth, so a parameter an order of magnitude off is reached in two or
/// three rounds), a binding lower bound to the physical floor if there is
/// one, else out by twice the range; neither past its physical limit.
pub fn next_bounds(fit: &Fit) -> Option<[(f64, f64); 3]> {
    let binding = binding(fit);
    if binding.is_empty() {
        return None;
    }
    let kind = fit.options.kind;
    let limits = physical_limits(kind);
    let values = fit.best.case.damper.values();
    let mut bounds = fit.options.bounds;
    for (i, name) in kind.parameter_names().iter().enumerate() {
        if !binding.contains(name) {
            continue;
        }
        let (lo, hi) = bounds[i];
        let width = hi - lo;
        if at(values[i], lo, width) {
            bounds[i].0 = if limits[i].0 >= 0.0 {
                limits[i].0
            } else {
                (lo - 2.0 * width).max(limits[i].0)
            };
        } else {
            bounds[i].1 = (hi + 2.0 * width).min(limits[i].1);
        }
    }
    Some(bounds)
}

/// Every round of widening from `first`: `refit(bounds)` fits within the
/// given bounds. Ends when no parameter sits on a non-physical bound, which
/// the finite physical limits guarantee (each round moves at least one
/// bound to its limit or triples a range below it). The last element is the
/// final fit; the first is `first` itself.
pub fn widen(
    first: Fit,
    mut refit: impl FnMut([(f64, f64); 3]) -> Result<Fit, DriverError>,
) -> Result<Vec<Fit>, DriverError> {
    let mut rounds = vec![first];
    while let Some(bounds) = rounds.last().and_then(next_bounds) {
        rounds.push(refit(bounds)?);
    }
    Ok(rounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_1_lies_within_the_physical_limits() {
        for kind in [DamperKind::Mr, DamperKind::Hydraulic] {
            for ((lo, hi), (floor, ceiling)) in
                kind.table_1_bounds().iter().zip(physical_limits(kind))
            {
                assert!(floor <= *lo && hi <= &ceiling, "{kind:?}");
            }
        }
    }
}
