//! Series styles and the legend strip above a line plot.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::render::{err, DrawResult};
use super::text::{fit_text, font, text_width};
use super::{Series, Stroke, LEGEND_PX};

const LEGEND_ROW_H: i32 = 30;
const LEGEND_SAMPLE_W: i32 = 44;

pub(super) fn series_style(s: &Series, index: usize) -> (RGBColor, ShapeStyle) {
    let colour = s.style.rgb(index);
    let style = ShapeStyle {
        color: colour.to_rgba(),
        filled: false,
        stroke_width: s.style.width.max(1),
    };
    (colour, style)
}

/// One legend entry, positioned.
pub(super) struct LegendItem {
    index: usize,
    label: String,
    x: i32,
    row: i32,
}

/// Lays out the labelled series left to right in rows no wider than `width`.
pub(super) fn legend_layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    width: u32,
) -> Vec<LegendItem> {
    let mut items = Vec::new();
    let (mut x, mut row) = (0i32, 0i32);
    let width = width as i32;
    let text_max = (width - LEGEND_SAMPLE_W - 10).max(0) as u32;
    for (index, s) in series.iter().enumerate() {
        if s.label.is_empty() {
            continue;
        }
        let label = fit_text(area, &s.label, LEGEND_PX, text_max);
        let w = LEGEND_SAMPLE_W + 10 + text_width(area, &label, LEGEND_PX) as i32;
        if x > 0 && x + w > width {
            x = 0;
            row += 1;
        }
        items.push(LegendItem {
            index,
            label,
            x,
            row,
        });
        x += w + 34;
    }
    items
}

pub(super) fn legend_height(items: &[LegendItem]) -> u32 {
    items
        .iter()
        .map(|i| i.row + 1)
        .max()
        .map_or(0, |rows| (rows * LEGEND_ROW_H + 6) as u32)
}

/// Draws a legend laid out by [`legend_layout`]; `x0` is the left edge.
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    items: &[LegendItem],
    x0: i32,
) -> DrawResult {
    for item in items {
        let s = &series[item.index];
        let (colour, style) = series_style(s, item.index);
        let x = x0 + item.x;
        let y = item.row * LEGEND_ROW_H + LEGEND_ROW_H / 2;
        match s.style.stroke {
            Stroke::Solid => area
                .draw(&PathElement::new(
                    vec![(x, y), (x + LEGEND_SAMPLE_W, y)],
                    style,
                ))
                .map_err(err)?,
            Stroke::Dashed => {
                for k in 0..3 {
                    let a = x + k * 17;
                    area.draw(&PathElement::new(vec![(a, y), (a + 10, y)], style))
                        .map_err(err)?;
                }
            }
            Stroke::Markers => {
                let r = s.style.width.max(1) as i32;
                for k in 0..3 {
                    area.draw(&Circle::new((x + 6 + k * 16, y), r, colour.filled()))
                        .map_err(err)?;
                }
            }
        }
        area.draw(&Text::new(
            item.label.clone(),
            (x + LEGEND_SAMPLE_W + 10, y),
            font(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
    }
    Ok(())
}
