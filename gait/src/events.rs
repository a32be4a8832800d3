//! Toe-off and heel contact from the foot markers, by the coordinate-based
//! method of Zeni, Richards and Higginson (2008, Gait & Posture 27:710-714):
//! heel contact is where the heel is farthest forward of the pelvis, toe-off
//! where the toe is farthest behind it (forward coordinates, filtered). The
//! pelvis is represented by the hip marker (Winter's trial has no sacral
//! marker; in a 2-D sagittal view any pelvic point gives the same times).
//!
//! An extremum is a frame that is the largest (or smallest) within
//! [`HALF_WINDOW`] s on either side. At the first or last frame the side
//! outside the record is unknown: the frame is kept only if the signal leaves
//! it like a parabola from its vertex, i.e. the first step is at most half the
//! second (a vertex more than half a frame outside the record gives more).

/// Half width of the extremum search, s: well under a stride (~1 s) and
/// above the flat spots of a filtered foot trajectory.
pub const HALF_WINDOW: f64 = 0.2;

/// Frame indices (0-based) of the events.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Events {
    /// Toe-offs, increasing.
    pub toe_offs: Vec<usize>,
    /// Heel contacts, increasing.
    pub heel_contacts: Vec<usize>,
}

/// Zeni's events from filtered forward coordinates (m) of the hip, heel and
/// toe markers sampled at `rate` Hz.
pub fn detect(hip: &[f64], heel: &[f64], toe: &[f64], rate: f64) -> Events {
    let w = ((HALF_WINDOW * rate).round() as usize).max(1);
    let heel_rel: Vec<f64> = heel.iter().zip(hip).map(|(a, b)| a - b).collect();
    let toe_rel: Vec<f64> = toe.iter().zip(hip).map(|(a, b)| b - a).collect();
    Events {
        toe_offs: maxima(&toe_rel, w),
        heel_contacts: maxima(&heel_rel, w),
    }
}

/// Frames that are the maximum within `w` frames on each side.
fn maxima(x: &[f64], w: usize) -> Vec<usize> {
    let n = x.len();
    (0..n)
        .filter(|&i| {
            let lo = i.saturating_sub(w);
            let hi = (i + w).min(n - 1);
            let top = (lo..=hi).all(|j| j == i || x[j] < x[i] || (x[j] == x[i] && j > i));
            top && (0 < i && i < n - 1 || edge_is_vertex(x, i))
        })
        .collect()
}

/// Whether the first (or last) sample is within half a frame of a vertex.
fn edge_is_vertex(x: &[f64], i: usize) -> bool {
    let n = x.len();
    if n < 3 {
        return false;
    }
    let (d1, d2) = if i == 0 {
        (x[0] - x[1], x[1] - x[2])
    } else {
        (x[n - 1] - x[n - 2], x[n - 2] - x[n - 3])
    };
    d1 >= 0.0 && d2 > 0.0 && d1 <= 0.5 * d2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maxima_inside_and_at_the_edges() {
        // -(t - c)^2 sampled at integers: vertex at c.
        let parabola = |c: f64| (0..10).map(|i| -(i as f64 - c).powi(2)).collect::<Vec<_>>();
        assert_eq!(maxima(&parabola(4.0), 3), vec![4]);
        assert_eq!(maxima(&parabola(0.0), 3), vec![0]);
        assert_eq!(maxima(&parabola(-0.4), 3), vec![0]);
        // A vertex 0.6 frame before the record is not claimed.
        assert_eq!(maxima(&parabola(-0.6), 3), Vec::<usize>::new());
        assert_eq!(maxima(&parabola(9.0), 3), vec![9]);
        // A ramp has no extremum.
        assert!(maxima(&(0..10).map(|i| i as f64).collect::<Vec<_>>(), 3).is_empty());
    }
}
