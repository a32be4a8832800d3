//! Contour lines of a heatmap's values: marching squares from the
//! `contour` crate (a port of d3-contour), in data coordinates.
//!
//! The crate closes each ring around the cells whose value is at least the
//! level and treats samples as pixel centres (sample `i` at `i + 0.5`); the
//! values are negated here so that a ring encloses the region at or *below*
//! the level, which is what a map of an error shows.

use contour::ContourBuilder;

use super::Heatmap;

/// Polylines of `level` over `map`'s values, in data coordinates (x, y);
/// empty when the grid has fewer than two centres along an axis. Missing
/// and non-finite values count as above every level.
pub(super) fn lines(map: &Heatmap, level: f64) -> Vec<Vec<(f64, f64)>> {
    let (x, y) = (map.x, map.y);
    if x.len() < 2 || y.len() < 2 || !level.is_finite() {
        return Vec::new();
    }
    let values: Vec<f64> = map
        .values
        .iter()
        .flatten()
        .map(|v| match v {
            Some(v) if v.is_finite() => -v,
            _ => f64::MIN,
        })
        .collect();
    let (dx, dy) = (x[1] - x[0], y[1] - y[0]);
    let builder = ContourBuilder::new(x.len(), y.len(), true)
        .x_origin(x[0] - 0.5 * dx)
        .y_origin(y[0] - 0.5 * dy)
        .x_step(dx)
        .y_step(dy);
    let Ok(found) = builder.lines(&values, &[-level]) else {
        return Vec::new();
    };
    found
        .iter()
        .flat_map(|line| line.geometry().0.iter())
        .map(|ring| ring.0.iter().map(|p| (p.x, p.y)).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The level-1 contour of r = sqrt(x^2 + y^2) on a fine grid is the unit
    /// circle: every vertex lies on it to within the interpolation error.
    #[test]
    fn a_cone_gives_the_unit_circle() {
        let c: Vec<f64> = (0..41).map(|i| -2.0 + 0.1 * i as f64).collect();
        let values: Vec<Vec<Option<f64>>> = c
            .iter()
            .map(|&y| c.iter().map(|&x| Some(f64::hypot(x, y))).collect())
            .collect();
        let map = Heatmap {
            title: "",
            x_label: "",
            y_label: "",
            x: &c,
            y: &c,
            values: &values,
            value_label: "",
            marked: &[],
            marked_label: "",
            contours: &[],
            marker: None,
        };
        let rings = lines(&map, 1.0);
        assert_eq!(rings.len(), 1, "one closed ring");
        let ring = &rings[0];
        assert!(ring.len() > 40, "{} vertices", ring.len());
        assert_eq!(ring.first(), ring.last(), "closed");
        for &(x, y) in ring {
            let r = f64::hypot(x, y);
            assert!((r - 1.0).abs() < 5e-3, "vertex ({x}, {y}) at r = {r}");
        }
        // A level below every value has no contour; one above every value
        // encloses the whole grid (the ring runs along its edge).
        assert!(lines(&map, -1.0).is_empty());
        let all = lines(&map, 10.0);
        assert_eq!(all.len(), 1);
        let max_x = all[0].iter().map(|p| p.0).fold(f64::MIN, f64::max);
        assert!((max_x - 2.0).abs() <= 0.05 + 1e-9, "{max_x}");
    }
}
