//! Placement of reference-line labels where they cover the fewest curve
//! pixels and no other label.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::polyline::finite_runs;
use super::render::{err, Chart, DrawResult};
use super::text::font;
use super::{LinePlot, Series, Stroke, REF_COLOUR, REF_LABEL_PX};

/// Labels of the reference lines, drawn over the data on translucent
/// boxes, each at the candidate position that covers the fewest curve
/// pixels (and no other label).
pub(super) fn draw_reference_labels<DB: DrawingBackend>(
    chart: &Chart<DB>,
    plot: &LinePlot,
) -> DrawResult {
    if plot
        .hlines
        .iter()
        .chain(plot.vlines)
        .all(|(_, l)| l.is_empty())
    {
        return Ok(());
    }
    let area = chart.plotting_area().strip_coord_spec();
    let (base_x, base_y) = area.get_base_pixel();
    let (pw, ph) = area.dim_in_pixel();
    let (pw, ph) = (pw as i32, ph as i32);
    let to_px = |p: &(f64, f64)| {
        let (x, y) = chart.backend_coord(p);
        (x - base_x, y - base_y)
    };
    let mut placer = LabelPlacer {
        obstacles: curve_pixels(plot.series, to_px),
        taken: Vec::new(),
        size: (pw, ph),
    };
    let pad = 6;
    for &(y, label) in plot
        .hlines
        .iter()
        .filter(|(y, l)| y.is_finite() && !l.is_empty())
    {
        let (bw, bh) = label_box_size(&area, label)?;
        let (_, py) = to_px(&(0.0, y));
        let above = py - pad - bh;
        let below = py + pad;
        // Right end, left end, then along the line; above before below.
        let mut xs = vec![pw - pad - bw, pad];
        xs.extend((1..8).map(|k| k * (pw - bw) / 8));
        let candidates: Vec<LabelBox> = xs
            .iter()
            .flat_map(|&x| [(x, above), (x, below)])
            .map(|(x, y)| LabelBox::new(x, y, bw, bh))
            .collect();
        if let Some(b) = placer.choose(&candidates) {
            draw_label_box(&area, b, label)?;
        }
    }
    for &(x, label) in plot
        .vlines
        .iter()
        .filter(|(x, l)| x.is_finite() && !l.is_empty())
    {
        let (bw, bh) = label_box_size(&area, label)?;
        let (px, _) = to_px(&(x, 0.0));
        let right = px + pad;
        let left = px - pad - bw;
        // From the top down; right of the line before left of it.
        let candidates: Vec<LabelBox> = (0..)
            .map(|k| pad + k * (bh + 4))
            .take_while(|&y| y + bh <= ph)
            .flat_map(|y| [(right, y), (left, y)])
            .map(|(x, y)| LabelBox::new(x, y, bw, bh))
            .collect();
        if let Some(b) = placer.choose(&candidates) {
            draw_label_box(&area, b, label)?;
        }
    }
    Ok(())
}

/// A label rectangle in plotting-area pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LabelBox {
    left: i32,
    top: i32,
    right: i32,
    bottom: i32,
}

impl LabelBox {
    fn new(left: i32, top: i32, w: i32, h: i32) -> Self {
        Self {
            left,
            top,
            right: left + w,
            bottom: top + h,
        }
    }

    fn contains(&self, (x, y): (i32, i32), slack: i32) -> bool {
        x >= self.left - slack
            && x <= self.right + slack
            && y >= self.top - slack
            && y <= self.bottom + slack
    }

    fn overlaps(&self, o: &LabelBox) -> bool {
        self.left < o.right && o.left < self.right && self.top < o.bottom && o.top < self.bottom
    }
}

/// Chooses label positions that avoid the curves and each other.
struct LabelPlacer {
    obstacles: Vec<(i32, i32)>,
    taken: Vec<LabelBox>,
    size: (i32, i32),
}

impl LabelPlacer {
    /// The first candidate with the lowest cost; `None` if none fits.
    fn choose(&mut self, candidates: &[LabelBox]) -> Option<LabelBox> {
        let (w, h) = self.size;
        let mut best: Option<(usize, LabelBox)> = None;
        for &b in candidates {
            if b.left < 0 || b.top < 0 || b.right > w || b.bottom > h {
                continue;
            }
            let hits = self.obstacles.iter().filter(|&&p| b.contains(p, 3)).count();
            let clashes = self.taken.iter().filter(|t| t.overlaps(&b)).count();
            let cost = hits + 100_000 * clashes;
            if best.is_none_or(|(c, _)| cost < c) {
                best = Some((cost, b));
            }
            if cost == 0 {
                break;
            }
        }
        let (_, b) = best?;
        self.taken.push(b);
        Some(b)
    }
}

/// Pixels along every drawn curve, sampled about every 3 px.
fn curve_pixels(series: &[Series], to_px: impl Fn(&(f64, f64)) -> (i32, i32)) -> Vec<(i32, i32)> {
    let mut out = Vec::new();
    for s in series {
        for run in finite_runs(&s.points) {
            let px: Vec<(i32, i32)> = run.iter().map(&to_px).collect();
            if let Some(&first) = px.first() {
                out.push(first);
            }
            if s.style.stroke == Stroke::Markers {
                out.extend(px.iter().skip(1));
                continue;
            }
            for w in px.windows(2) {
                let ((ax, ay), (bx, by)) = (w[0], w[1]);
                let steps = ((bx - ax).abs().max((by - ay).abs()) / 3).clamp(1, 10_000);
                for k in 1..=steps {
                    out.push((ax + (bx - ax) * k / steps, ay + (by - ay) * k / steps));
                }
            }
        }
    }
    out
}

/// Size of the translucent box around a reference-line label.
fn label_box_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
) -> Result<(i32, i32), String> {
    let (tw, th) = area
        .estimate_text_size(label, &font(REF_LABEL_PX))
        .map_err(err)?;
    Ok((tw as i32 + 8, th as i32 + 9))
}

fn draw_label_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    b: LabelBox,
    label: &str,
) -> DrawResult {
    area.draw(&Rectangle::new(
        [(b.left, b.top), (b.right, b.bottom)],
        WHITE.mix(0.85).filled(),
    ))
    .map_err(err)?;
    area.draw(&Text::new(
        label.to_string(),
        (b.left + 4, b.top + 4),
        font(REF_LABEL_PX)
            .color(&REF_COLOUR)
            .pos(Pos::new(HPos::Left, VPos::Top)),
    ))
    .map_err(err)
}
