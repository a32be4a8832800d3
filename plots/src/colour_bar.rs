//! The column right of a heatmap: the viridis colour bar with its ticks and
//! label, and the legend for grey and outlined cells, contours and the
//! marked point.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{key_points, TickFormat, Y_TICKS};
use super::heatmap::{draw_outline, HeatFigure};
use super::render::{err, DrawResult};
use super::text::{fit_text, font, text_width};
use super::{AXIS_DESC_PX, LEGEND_PX, MISSING_COLOUR, TICK_PX, WIDTH};

/// How a legend entry is drawn.
#[derive(Clone, Copy)]
enum Swatch {
    /// A grey cell.
    Missing,
    /// An outlined cell.
    Outline,
    /// A contour line.
    Line,
    /// The marked point.
    Marker,
}

const BAR_LEFT: i32 = 20;
const BAR_W: i32 = 36;
const SWATCH_W: i32 = 30;

impl HeatFigure<'_, '_> {
    fn bar_ticks(&self) -> (Vec<f64>, TickFormat) {
        let (lo, hi) = self.grid.value_range.unwrap_or((0.0, 1.0));
        let ticks = key_points(lo, hi, Y_TICKS);
        let fmt = TickFormat::for_ticks(&ticks);
        (ticks, fmt)
    }

    fn legend_entries(&self) -> Vec<(Swatch, &str)> {
        let mut entries = Vec::new();
        if self.grid.any_missing {
            entries.push((Swatch::Missing, "not computed"));
        }
        if self.grid.any_marked {
            entries.push((Swatch::Outline, self.map.marked_label));
        }
        for &(_, label) in self.map.contours {
            entries.push((Swatch::Line, label));
        }
        if let Some((_, label)) = self.map.marker {
            entries.push((Swatch::Marker, label));
        }
        entries
    }

    /// Width of the right-hand column holding colour bar and legend.
    pub(super) fn side_width<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> u32 {
        let (ticks, fmt) = self.bar_ticks();
        let labels = ticks
            .iter()
            .map(|&v| text_width(root, &fmt.format(v), TICK_PX))
            .max()
            .unwrap_or(0);
        let bar = if self.grid.value_range.is_some() {
            (BAR_LEFT + BAR_W + 12) as u32 + labels + 14 + AXIS_DESC_PX + 16
        } else {
            0
        };
        let legend = self
            .legend_entries()
            .iter()
            .map(|(_, t)| (BAR_LEFT + SWATCH_W + 10) as u32 + text_width(root, t, LEGEND_PX) + 16)
            .max()
            .unwrap_or(0);
        bar.max(legend).min(WIDTH / 3)
    }

    /// Colour bar and the legend for grey and outlined cells, next to the
    /// plot area spanning `plot_y` (root pixels).
    pub(super) fn draw_side<DB: DrawingBackend>(
        &self,
        side: &DrawingArea<DB, Shift>,
        plot_y: std::ops::Range<i32>,
    ) -> DrawResult {
        let (_, side_y) = side.get_pixel_range();
        let entries = self.legend_entries();
        let legend_h = entries.len() as i32 * 36;
        let top = (plot_y.start - side_y.start).max(0);
        let plot_bottom = plot_y.end - side_y.start;
        let bottom = (plot_bottom - legend_h - if legend_h > 0 { 24 } else { 0 }).max(top + 60);
        // Without any value there is no scale to show, only the legend.
        if let Some(range) = self.grid.value_range {
            self.draw_colour_bar(side, (top, bottom), range)?;
        }
        self.draw_cell_legend(side, &entries, bottom + 24 + 18)
    }

    /// The viridis bar from `top` (highest value) to `bottom`, with ticks,
    /// tick labels and the value label.
    fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        side: &DrawingArea<DB, Shift>,
        (top, bottom): (i32, i32),
        (vlo, vhi): (f64, f64),
    ) -> DrawResult {
        let height = f64::from(bottom - top);
        for py in top..bottom {
            let v = vlo + (vhi - vlo) * f64::from(bottom - py) / height;
            side.draw(&Rectangle::new(
                [(BAR_LEFT, py), (BAR_LEFT + BAR_W, py + 1)],
                ViridisRGB::get_color_normalized(v, vlo, vhi).filled(),
            ))
            .map_err(err)?;
        }
        side.draw(&Rectangle::new(
            [(BAR_LEFT, top), (BAR_LEFT + BAR_W, bottom)],
            BLACK,
        ))
        .map_err(err)?;

        let (ticks, fmt) = self.bar_ticks();
        let tick_x = BAR_LEFT + BAR_W;
        let mut widest = 0;
        for &v in &ticks {
            let py = bottom - ((v - vlo) / (vhi - vlo) * height).round() as i32;
            side.draw(&PathElement::new(
                vec![(tick_x, py), (tick_x + 7, py)],
                BLACK.stroke_width(2),
            ))
            .map_err(err)?;
            let label = fmt.format(v);
            widest = widest.max(text_width(side, &label, TICK_PX) as i32);
            side.draw(&Text::new(
                label,
                (tick_x + 12, py),
                font(TICK_PX).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
        }

        // Reads bottom to top, like the y axis label.
        let desc_x = tick_x + 12 + widest + 14 + AXIS_DESC_PX as i32 / 2;
        let bar_len = (bottom - top - 10).max(0) as u32;
        let desc = fit_text(side, self.map.value_label, AXIS_DESC_PX, bar_len);
        side.draw(&Text::new(
            desc,
            (desc_x, (top + bottom) / 2),
            font(AXIS_DESC_PX)
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(err)
    }

    /// Swatches for grey and outlined cells, contour lines and the marked
    /// point, the first centred at `y`.
    fn draw_cell_legend<DB: DrawingBackend>(
        &self,
        side: &DrawingArea<DB, Shift>,
        entries: &[(Swatch, &str)],
        mut y: i32,
    ) -> DrawResult {
        let (side_w, _) = side.dim_in_pixel();
        let text_max = side_w.saturating_sub((BAR_LEFT + SWATCH_W + 10 + 8) as u32);
        for (swatch, entry) in entries {
            let (a, b) = ((BAR_LEFT, y - 12), (BAR_LEFT + SWATCH_W, y + 12));
            let fill = ViridisRGB::get_color(0.5f64).filled();
            match swatch {
                Swatch::Missing => {
                    side.draw(&Rectangle::new([a, b], MISSING_COLOUR.filled()))
                        .map_err(err)?;
                }
                Swatch::Outline => {
                    side.draw(&Rectangle::new([a, b], fill)).map_err(err)?;
                    draw_outline(side, a, b)?;
                }
                Swatch::Line => {
                    side.draw(&Rectangle::new([a, b], fill)).map_err(err)?;
                    for (width, colour) in [(6, BLACK), (2, WHITE)] {
                        side.draw(&PathElement::new(
                            vec![(a.0 + 2, y), (b.0 - 2, y)],
                            colour.stroke_width(width),
                        ))
                        .map_err(err)?;
                    }
                }
                Swatch::Marker => {
                    side.draw(&Rectangle::new([a, b], fill)).map_err(err)?;
                    let centre = ((a.0 + b.0) / 2, y);
                    for (radius, colour) in [(10, BLACK), (6, WHITE)] {
                        side.draw(&Circle::new(centre, radius, colour.filled()))
                            .map_err(err)?;
                    }
                }
            }
            let label = fit_text(side, entry, LEGEND_PX, text_max);
            side.draw(&Text::new(
                label,
                (BAR_LEFT + SWATCH_W + 10, y),
                font(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
            y += 36;
        }
        Ok(())
    }
}
