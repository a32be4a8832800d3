//! The heatmap figure: axes, coloured cells, cell values, outlines of
//! marked cells, contour lines and a marked point.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{
    format_sig, key_points, y_area_width, TickFormat, MARGIN_LEFT, X_TICKS, Y_TICKS,
};
use super::contour;
use super::heat_grid::{min_max, HeatGrid};
use super::render::{err, DrawResult, Figure};
use super::text::{bold_font, font, text_width, title_strip};
use super::{
    Heatmap, AXIS_DESC_PX, CELL_TEXT_MAX_PX, CELL_TEXT_MIN_PX, HEIGHT, MAX_ANNOTATED_CELLS,
    TICK_PX, TITLE_PX, WIDTH,
};

pub(super) struct HeatFigure<'p, 'a> {
    pub(super) map: &'p Heatmap<'a>,
    pub(super) grid: HeatGrid,
}

/// Black or white, whichever reads better on `c`.
fn text_colour_for(c: RGBColor) -> RGBColor {
    let luma = 0.299 * f64::from(c.0) + 0.587 * f64::from(c.1) + 0.114 * f64::from(c.2);
    if luma > 140.0 {
        BLACK
    } else {
        WHITE
    }
}

/// Black 3 px outline with a 2 px white line inside it, in `area` pixels,
/// drawn as filled bars so that SVG viewers render it crisply too.
pub(super) fn draw_outline<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (l, t): (i32, i32),
    (r, b): (i32, i32),
) -> DrawResult {
    for (inset, width, colour) in [(0, 3, BLACK), (3, 2, WHITE)] {
        let (l, t, r, b) = (l + inset, t + inset, r - inset, b - inset);
        if r - l <= 2 * width || b - t <= 2 * width {
            break;
        }
        let bars = [
            [(l, t), (r, t + width)],
            [(l, b - width), (r, b)],
            [(l, t), (l + width, b)],
            [(r - width, t), (r, b)],
        ];
        for bar in bars {
            area.draw(&Rectangle::new(bar, colour.filled()))
                .map_err(err)?;
        }
    }
    Ok(())
}

impl Figure for HeatFigure<'_, '_> {
    fn size(&self) -> (u32, u32) {
        (WIDTH, HEIGHT)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let map = self.map;
        let grid = &self.grid;
        root.fill(&WHITE).map_err(err)?;
        let body = title_strip(root, map.title, bold_font(TITLE_PX), TITLE_PX)?;
        let (w, _) = body.dim_in_pixel();
        let (main, side) = body.split_horizontally(w.saturating_sub(self.side_width(root)));

        let (x0, x1) = min_max(&grid.x_edges);
        let (y0, y1) = min_max(&grid.y_edges);
        let y_area = y_area_width(root, (y0, y1), !map.y_label.is_empty());
        let mut chart = ChartBuilder::on(&main)
            .margin_top(8)
            .margin_bottom(8)
            .margin_left(MARGIN_LEFT)
            .margin_right(10)
            .x_label_area_size(75)
            .y_label_area_size(y_area)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        let x_fmt = TickFormat::for_ticks(&key_points(x0, x1, X_TICKS));
        let y_fmt = TickFormat::for_ticks(&key_points(y0, y1, Y_TICKS));
        let x_label = move |v: &f64| x_fmt.format(*v);
        let y_label = move |v: &f64| y_fmt.format(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(X_TICKS)
            .y_labels(Y_TICKS)
            .x_label_formatter(&x_label)
            .y_label_formatter(&y_label)
            .label_style(font(TICK_PX))
            .axis_desc_style(font(AXIS_DESC_PX))
            .axis_style(ShapeStyle {
                color: BLACK.to_rgba(),
                filled: false,
                stroke_width: 2,
            })
            .x_desc(map.x_label)
            .y_desc(map.y_label)
            .draw()
            .map_err(err)?;

        let cells = map.values.iter().enumerate().flat_map(|(r, row)| {
            row.iter().enumerate().map(move |(c, v)| {
                Rectangle::new(
                    [
                        (grid.x_edges[c], grid.y_edges[r]),
                        (grid.x_edges[c + 1], grid.y_edges[r + 1]),
                    ],
                    grid.colour(*v).filled(),
                )
            })
        });
        chart.draw_series(cells).map_err(err)?;

        // Cell edges in root pixels.
        let px_x: Vec<i32> = grid
            .x_edges
            .iter()
            .map(|&x| chart.backend_coord(&(x, y0)).0)
            .collect();
        let px_y: Vec<i32> = grid
            .y_edges
            .iter()
            .map(|&y| chart.backend_coord(&(x0, y)).1)
            .collect();
        let min_gap = |v: &[i32]| v.windows(2).map(|w| (w[1] - w[0]).abs()).min();
        let cell_w = min_gap(&px_x).unwrap_or(0);
        let cell_h = min_gap(&px_y).unwrap_or(0);

        // Values in the cells, if the grid is small and the text legible.
        let small = map.x.len() <= MAX_ANNOTATED_CELLS && map.y.len() <= MAX_ANNOTATED_CELLS;
        if small && grid.value_range.is_some() {
            let labels: Vec<Vec<Option<String>>> = map
                .values
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|v| v.filter(|v| v.is_finite()).map(|v| format_sig(v, 3)))
                        .collect()
                })
                .collect();
            // Scale a measured reference width so the widest label fits.
            let widest = labels
                .iter()
                .flatten()
                .flatten()
                .map(|s| text_width(root, s, 20))
                .max()
                .unwrap_or(1)
                .max(1);
            let by_width = 20.0 * f64::from(cell_w - 14) / f64::from(widest);
            let by_height = f64::from(cell_h) * 0.55;
            let px = CELL_TEXT_MAX_PX.min(by_width).min(by_height);
            if px >= CELL_TEXT_MIN_PX {
                let px = px.floor() as u32;
                for (r, row) in labels.iter().enumerate() {
                    for (c, label) in row.iter().enumerate() {
                        let Some(label) = label else { continue };
                        let colour = text_colour_for(grid.colour(map.values[r][c]));
                        let centre = ((px_x[c] + px_x[c + 1]) / 2, (px_y[r] + px_y[r + 1]) / 2);
                        root.draw(&Text::new(
                            label.clone(),
                            centre,
                            font(px)
                                .color(&colour)
                                .pos(Pos::new(HPos::Center, VPos::Center)),
                        ))
                        .map_err(err)?;
                    }
                }
            }
        }

        // Marked cells: black outline with a white inner line, visible on
        // every viridis colour and on grey.
        for (r, row) in map.marked.iter().enumerate() {
            for (c, _) in row.iter().enumerate().filter(|(_, &m)| m) {
                let (ax, bx) = (px_x[c], px_x[c + 1]);
                let (ay, by) = (px_y[r], px_y[r + 1]);
                draw_outline(root, (ax.min(bx), ay.min(by)), (ax.max(bx), ay.max(by)))?;
            }
        }

        // Contours: a white line cased in black, visible on every viridis
        // colour; the marker: a white disc ringed in black.
        for &(level, _) in map.contours {
            for ring in contour::lines(map, level) {
                for (width, colour) in [(6, BLACK), (2, WHITE)] {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            ring.clone(),
                            colour.stroke_width(width),
                        )))
                        .map_err(err)?;
                }
            }
        }
        if let Some((at, _)) = map.marker {
            for (radius, colour) in [(10, BLACK), (6, WHITE)] {
                chart
                    .draw_series(std::iter::once(Circle::new(at, radius, colour.filled())))
                    .map_err(err)?;
            }
        }

        self.draw_side(&side, chart.plotting_area().get_pixel_range().1)
    }
}
