//! [`polish`]: the bounded compass (pattern) search that refines a point.

use super::{
    evaluate_batch, finite_or_inf, index_of_min, Bounds, DeError, DeResult, POLISH_INITIAL_STEP,
};

/// Refines `start` (whose objective value is `start_value`) by a bounded
/// compass (pattern) search.
///
/// Each poll round evaluates, in one `evaluate` call (so it parallelises), the
/// up to `2 * dim` compass points `x ± step * range_j * e_j` and, after a
/// successful round, one *pattern* point (below). Every moved coordinate is
/// clamped to its bounds, and a point that the clamp leaves at `x` is skipped,
/// so no candidate ever leaves the box. If the best point of the round is
/// strictly better than `x`, the search moves there and keeps the step;
/// otherwise the step is halved and the pattern forgotten. The step starts at
/// [`POLISH_INITIAL_STEP`] (10% of each range) and the search ends when it
/// falls below `min_step` (a fraction of each range, in `(0, 1]`) or when
/// `max_evaluations` candidates have been evaluated; the last round is cut
/// short, if need be, to stay within the budget (the pattern point goes
/// first). As in [`minimize`], `NaN` counts as `+inf`.
///
/// The pattern point is `x + d + d'`, where `d` is the move just made and `d'`
/// the one before it (if that round also succeeded), in the spirit of Hooke
/// and Jeeves. Two alternating axis moves along a diagonal valley add up to a
/// diagonal step, and a pattern move that succeeds grows the next one, so the
/// search accelerates along narrow curved valleys where plain compass search
/// crawls: on 2-D Rosenbrock from 0.22 away it gets within 1e-8 of the minimum
/// in about 1,400 evaluations, where plain compass search was still 2e-3 away
/// after 20,000. It costs one extra evaluation per round.
///
/// Compass search needs no gradient and no line search, which suits a
/// simulated objective whose derivatives are unavailable or unreliable, and it
/// never returns a point worse than `start`.
pub fn polish(
    bounds: &Bounds,
    start: &[f64],
    start_value: f64,
    min_step: f64,
    max_evaluations: usize,
    mut evaluate: impl FnMut(&[Vec<f64>]) -> Vec<f64>,
) -> Result<DeResult, DeError> {
    bounds.validate()?;
    if start.len() != bounds.dim() {
        return Err(DeError::BadStart(format!(
            "start has {} components for {} dimensions",
            start.len(),
            bounds.dim()
        )));
    }
    if let Some(j) = start
        .iter()
        .zip(&bounds.0)
        .position(|(&v, &(lower, upper))| !(lower <= v && v <= upper))
    {
        return Err(DeError::BadStart(format!(
            "component {j} ({}) is not within its bounds {:?}",
            start[j], bounds.0[j]
        )));
    }
    if !(min_step > 0.0 && min_step <= 1.0) {
        return Err(DeError::BadConfig(format!(
            "polish min_step {min_step} must lie in (0, 1]"
        )));
    }

    let mut unit = bounds.unscale(start);
    let mut best = start.to_vec();
    let mut best_value = finite_or_inf(start_value);
    let mut step = POLISH_INITIAL_STEP;
    // Displacements (unit coordinates) of the last successful round and of
    // the pattern point to try next.
    let mut last_move: Option<Vec<f64>> = None;
    let mut pattern: Option<Vec<f64>> = None;
    let mut evaluations = 0;
    let mut rounds = 0;
    let mut converged = false;

    loop {
        if step < min_step {
            converged = true;
            break;
        }
        let remaining = max_evaluations - evaluations;
        if remaining == 0 {
            break;
        }
        let mut polls = Vec::with_capacity(2 * unit.len() + 1);
        if let Some(shift) = &pattern {
            let poll = add_clamped(&unit, shift);
            if poll != unit {
                polls.push(poll);
            }
        }
        for j in 0..unit.len() {
            for delta in [step, -step] {
                let moved = (unit[j] + delta).clamp(0.0, 1.0);
                if moved != unit[j] {
                    let mut poll = unit.clone();
                    poll[j] = moved;
                    polls.push(poll);
                }
            }
        }
        polls.truncate(remaining);
        if polls.is_empty() {
            // The step is below the resolution of the coordinates.
            step *= 0.5;
            continue;
        }
        let mut points: Vec<Vec<f64>> = polls.iter().map(|u| bounds.scale(u)).collect();
        let values = evaluate_batch(&mut evaluate, &points)?;
        evaluations += points.len();
        rounds += 1;

        let k = index_of_min(&values);
        if values[k] < best_value {
            let moved = polls.swap_remove(k);
            let shift: Vec<f64> = moved.iter().zip(&unit).map(|(a, b)| a - b).collect();
            pattern = Some(match &last_move {
                Some(previous) => shift.iter().zip(previous).map(|(a, b)| a + b).collect(),
                None => shift.clone(),
            });
            last_move = Some(shift);
            unit = moved;
            best = points.swap_remove(k);
            best_value = values[k];
        } else {
            step *= 0.5;
            last_move = None;
            pattern = None;
        }
    }

    Ok(DeResult {
        best,
        best_value,
        evaluations,
        generations: rounds,
        converged,
    })
}

/// `u + shift`, clamped to the unit hypercube.
fn add_clamped(u: &[f64], shift: &[f64]) -> Vec<f64> {
    u.iter()
        .zip(shift)
        .map(|(a, b)| (a + b).clamp(0.0, 1.0))
        .collect()
}
