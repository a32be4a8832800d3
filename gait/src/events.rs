//! Toe-off and heel contact from the foot markers.
//!
//! * **Toe-off**: Zeni, Richards and Higginson (2008, Gait & Posture
//!   27:710-714): where the toe is farthest behind the pelvis (forward
//!   coordinates, filtered). The pelvis is represented by the hip marker
//!   (Winter's trial has no sacral marker; in the sagittal plane any pelvic
//!   point gives nearly the same times).
//! * **Heel contact**: Zeni's heel criterion (the heel farthest forward of the
//!   pelvis) finds the end of the leg's reach, which comes before the contact
//!   as the heel is drawn back to land: 3 frames (43 ms) early at both of
//!   Winter's contacts. The contact itself is the impact, where the heel's
//!   vertical acceleration peaks (Hreljac and Marshall 2000, J. Biomech.
//!   33:783-786); that peak is searched within [`CONTACT_SEARCH`] s after
//!   Zeni's estimate, which keeps the search away from the large
//!   accelerations of mid-swing.
//!
//! An extremum is a frame that is the largest (or smallest) within
//! [`HALF_WINDOW`] s on either side. Within [`EDGE_FIT`] s of the record's
//! first or last frame the filtered signal cannot show one (the filter's end
//! padding, a point reflection, removes the curvature there), so there a
//! least-squares parabola is fitted to the raw signal over [`EDGE_FIT`] s and
//! its vertex, if it lies no more than half a frame outside the record, is
//! the event (Winter's first toe-off is frame 1, his record's first frame).

use crate::derivative::second;

/// Half width of the extremum search, s: well under a stride (~1 s) and
/// above the flat spots of a filtered foot trajectory.
pub const HALF_WINDOW: f64 = 0.2;

/// How long after Zeni's heel-contact estimate the impact is searched, s.
pub const CONTACT_SEARCH: f64 = 0.1;

/// The span at each end of the record where the raw signal's parabola is
/// used, s.
pub const EDGE_FIT: f64 = 0.1;

/// Frame indices (0-based) of the events.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Events {
    /// Toe-offs, increasing.
    pub toe_offs: Vec<usize>,
    /// Heel contacts, increasing.
    pub heel_contacts: Vec<usize>,
}

/// Forward coordinates (m) of the hip, heel and toe markers, and the heel's
/// height (m), per frame.
#[derive(Debug, Clone, Copy)]
pub struct Foot<'a> {
    /// Hip, forward.
    pub hip: &'a [f64],
    /// Heel, forward.
    pub heel: &'a [f64],
    /// Toe, forward.
    pub toe: &'a [f64],
    /// Heel, up.
    pub heel_up: &'a [f64],
}

/// The events of a trial sampled at `rate` Hz, from its raw and filtered
/// foot markers.
pub fn detect(raw: Foot<'_>, filtered: Foot<'_>, rate: f64) -> Events {
    let w = ((HALF_WINDOW * rate).round() as usize).max(1);
    let edge = ((EDGE_FIT * rate).round() as usize).max(3);
    let behind =
        |f: Foot<'_>| -> Vec<f64> { f.hip.iter().zip(f.toe).map(|(h, t)| h - t).collect() };
    let ahead =
        |f: Foot<'_>| -> Vec<f64> { f.heel.iter().zip(f.hip).map(|(e, h)| e - h).collect() };
    let toe_offs = maxima(&behind(filtered), &behind(raw), w, edge);
    let reach = maxima(&ahead(filtered), &ahead(raw), w, edge);
    let impact = second(filtered.heel_up, 1.0 / rate);
    let search = ((CONTACT_SEARCH * rate).round() as usize).max(1);
    let n = impact.len();
    let heel_contacts = reach
        .into_iter()
        .filter(|&r| r + search < n)
        .map(|r| {
            (r..=r + search)
                .max_by(|&a, &b| impact[a].total_cmp(&impact[b]))
                .expect("a non-empty search")
        })
        .collect();
    Events {
        toe_offs,
        heel_contacts,
    }
}

/// Maxima of `x` (filtered) within `w` frames on each side, away from the
/// ends; within `edge` frames of an end, the vertex of the parabola fitted to
/// `raw` there.
fn maxima(x: &[f64], raw: &[f64], w: usize, edge: usize) -> Vec<usize> {
    let n = x.len();
    let mut found: Vec<usize> = (edge..n.saturating_sub(edge))
        .filter(|&i| {
            let (lo, hi) = (i.saturating_sub(w), (i + w).min(n - 1));
            (lo..=hi).all(|j| j == i || x[j] < x[i] || (x[j] == x[i] && j > i))
        })
        .collect();
    if n > 2 * edge {
        if let Some(v) = vertex(&raw[..edge]) {
            if v >= -0.5 && v < edge as f64 {
                found.insert(0, v.round().max(0.0) as usize);
            }
        }
        let tail: Vec<f64> = raw[n - edge..].iter().rev().copied().collect();
        if let Some(v) = vertex(&tail) {
            if v >= -0.5 && v < edge as f64 {
                found.push(n - 1 - v.round().max(0.0) as usize);
            }
        }
    }
    found
}

/// The vertex (in samples from the first) of the least-squares parabola
/// through `y` at 0, 1, 2, ..., if it opens downward.
fn vertex(y: &[f64]) -> Option<f64> {
    // Normal equations of y = a + b i + c i^2, centred for conditioning.
    let n = y.len() as f64;
    let m = (n - 1.0) / 2.0;
    let (mut s2, mut s4, mut sy, mut siy, mut si2y) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, &v) in y.iter().enumerate() {
        let u = i as f64 - m;
        s2 += u * u;
        s4 += u.powi(4);
        sy += v;
        siy += u * v;
        si2y += u * u * v;
    }
    // Odd sums vanish about the centre.
    let b = siy / s2;
    let c = (n * si2y - s2 * sy) / (n * s4 - s2 * s2);
    (c < 0.0).then(|| m - b / (2.0 * c))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parabola(c: f64) -> Vec<f64> {
        (0..30).map(|i| -(i as f64 - c).powi(2)).collect()
    }

    #[test]
    fn maxima_inside_and_at_the_edges() {
        let p = parabola(14.0);
        assert_eq!(maxima(&p, &p, 5, 4), vec![14]);
        // At the ends, the raw parabola's vertex, if within half a frame.
        for (c, found) in [
            (0.0, vec![0]),
            (-0.4, vec![0]),
            (2.0, vec![2]),
            (-0.6, vec![]),
        ] {
            let p = parabola(c);
            assert_eq!(maxima(&p, &p, 5, 4), found, "vertex at {c}");
        }
        let p = parabola(29.3);
        assert_eq!(maxima(&p, &p, 5, 4), vec![29]);
        let ramp: Vec<f64> = (0..30).map(|i| i as f64).collect();
        assert!(maxima(&ramp, &ramp, 5, 4).is_empty());
    }

    #[test]
    fn vertex_of_a_parabola() {
        let y: Vec<f64> = (0..7)
            .map(|i| 3.0 - 0.5 * (i as f64 - 1.7).powi(2))
            .collect();
        assert!((vertex(&y).unwrap() - 1.7).abs() < 1e-12);
        assert!(vertex(&[0.0, 1.0, 4.0]).is_none());
    }
}
