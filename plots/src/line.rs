//! Line plots and stacked line plots: the figures and their panels.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::axes::{key_points, y_area_width, Bounds, TickFormat, MARGIN_LEFT, X_TICKS, Y_TICKS};
use super::labels::draw_reference_labels;
use super::legend::{draw_legend, legend_height, legend_layout, series_style};
use super::polyline::finite_runs;
use super::render::{err, Chart, DrawResult, Figure};
use super::text::{bold_font, font, title_strip};
use super::{
    stacked_size, LinePlot, Stroke, AXIS_DESC_PX, HEIGHT, PANEL_TITLE_PX, REF_COLOUR, TICK_PX,
    TITLE_PX, WIDTH,
};

const MARGIN_RIGHT: u32 = 30;

fn plot_bounds(plot: &LinePlot) -> (Bounds, Bounds) {
    let mut xb = Bounds::default();
    let mut yb = Bounds::default();
    for s in plot.series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() {
                xb.add(x);
                yb.add(y);
            }
        }
    }
    for &(y, _) in plot.hlines {
        yb.add(y);
    }
    for &(x, _) in plot.vlines {
        xb.add(x);
    }
    (xb, yb)
}

pub(super) struct LineFigure<'p, 'a> {
    pub(super) plot: &'p LinePlot<'a>,
}

impl Figure for LineFigure<'_, '_> {
    fn size(&self) -> (u32, u32) {
        (WIDTH, HEIGHT)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(err)?;
        let (xb, yb) = plot_bounds(self.plot);
        let x_range = xb.padded(0.02)?;
        let y_area = y_area_width(root, yb.padded(0.06)?, !self.plot.y_label.is_empty());
        Panel {
            plot: self.plot,
            x_range,
            y_area,
            show_x_desc: true,
            title_px: TITLE_PX,
            title_bold: true,
        }
        .draw(root)
    }
}

pub(super) struct StackedFigure<'p, 'a> {
    pub(super) title: &'p str,
    pub(super) panels: &'p [LinePlot<'a>],
}

impl Figure for StackedFigure<'_, '_> {
    fn size(&self) -> (u32, u32) {
        stacked_size(self.panels.len())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(err)?;
        let body = title_strip(root, self.title, bold_font(TITLE_PX), TITLE_PX)?;
        let mut xb = Bounds::default();
        let mut y_area = 0;
        for p in self.panels {
            let (pxb, pyb) = plot_bounds(p);
            xb.merge(pxb);
            y_area = y_area.max(y_area_width(root, pyb.padded(0.06)?, !p.y_label.is_empty()));
        }
        let x_range = xb.padded(0.02)?;
        let areas = body.split_evenly((self.panels.len(), 1));
        let last = self.panels.len() - 1;
        for (i, (plot, area)) in self.panels.iter().zip(&areas).enumerate() {
            Panel {
                plot,
                x_range,
                y_area,
                show_x_desc: i == last,
                title_px: PANEL_TITLE_PX,
                title_bold: false,
            }
            .draw(area)?;
        }
        Ok(())
    }
}

struct Panel<'p, 'a> {
    plot: &'p LinePlot<'a>,
    x_range: (f64, f64),
    y_area: u32,
    show_x_desc: bool,
    title_px: u32,
    title_bold: bool,
}

impl Panel<'_, '_> {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult {
        let plot = self.plot;
        let title_style = if self.title_bold {
            bold_font(self.title_px)
        } else {
            font(self.title_px)
        };
        let body = title_strip(area, plot.title, title_style, self.title_px)?;

        // Legend strip above the plot area, aligned with its left edge.
        let (w, _) = body.dim_in_pixel();
        let legend_x0 = (MARGIN_LEFT + self.y_area) as i32;
        let legend_w = w.saturating_sub(MARGIN_LEFT + self.y_area + MARGIN_RIGHT);
        let items = legend_layout(&body, plot.series, legend_w);
        let (legend_area, chart_area) = body.split_vertically(legend_height(&items));
        draw_legend(&legend_area, plot.series, &items, legend_x0)?;

        let (_, yb) = plot_bounds(plot);
        let (x0, x1) = self.x_range;
        let (y0, y1) = yb.padded(0.06)?;
        let mut chart = ChartBuilder::on(&chart_area)
            .margin_top(8)
            .margin_bottom(8)
            .margin_left(MARGIN_LEFT)
            .margin_right(MARGIN_RIGHT)
            .x_label_area_size(if self.show_x_desc { 75 } else { 40 })
            .y_label_area_size(self.y_area)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;

        let x_fmt = TickFormat::for_ticks(&key_points(x0, x1, X_TICKS));
        let y_fmt = TickFormat::for_ticks(&key_points(y0, y1, Y_TICKS));
        let x_label = move |v: &f64| x_fmt.format(*v);
        let y_label = move |v: &f64| y_fmt.format(*v);
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(X_TICKS)
            .y_labels(Y_TICKS)
            .x_label_formatter(&x_label)
            .y_label_formatter(&y_label)
            .label_style(font(TICK_PX))
            .axis_desc_style(font(AXIS_DESC_PX))
            .bold_line_style(RGBColor(220, 220, 220))
            .max_light_lines(0)
            .axis_style(ShapeStyle {
                color: BLACK.to_rgba(),
                filled: false,
                stroke_width: 2,
            })
            .y_desc(plot.y_label);
        if self.show_x_desc {
            mesh.x_desc(plot.x_label);
        }
        mesh.draw().map_err(err)?;

        self.draw_reference_lines(&chart, (x0, x1), (y0, y1))?;

        for (i, s) in plot.series.iter().enumerate() {
            let (colour, style) = series_style(s, i);
            let width = s.style.width.max(1);
            for run in finite_runs(&s.points) {
                match s.style.stroke {
                    Stroke::Markers => {
                        let r = width as i32;
                        chart
                            .draw_series(run.iter().map(|&p| Circle::new(p, r, colour.filled())))
                            .map_err(err)?;
                    }
                    // A lone point between gaps would vanish as a line.
                    _ if run.len() == 1 => {
                        let r = width as i32 + 1;
                        chart
                            .draw_series(std::iter::once(Circle::new(run[0], r, colour.filled())))
                            .map_err(err)?;
                    }
                    Stroke::Solid => {
                        chart
                            .draw_series(std::iter::once(PathElement::new(run, style)))
                            .map_err(err)?;
                    }
                    Stroke::Dashed => {
                        let (dash, gap) = (4 * width + 4, 2 * width + 3);
                        chart
                            .draw_series(std::iter::once(DashedPathElement::new(
                                run, dash, gap, style,
                            )))
                            .map_err(err)?;
                    }
                }
            }
        }
        draw_reference_labels(&chart, plot)
    }

    /// Dashed grey reference lines, drawn under the data.
    fn draw_reference_lines<DB: DrawingBackend>(
        &self,
        chart: &Chart<DB>,
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
    ) -> DrawResult {
        let style = ShapeStyle {
            color: REF_COLOUR.to_rgba(),
            filled: false,
            stroke_width: 2,
        };
        for &(y, _) in self.plot.hlines.iter().filter(|(y, _)| y.is_finite()) {
            chart
                .plotting_area()
                .draw(&DashedPathElement::new(
                    vec![(x0, y), (x1, y)],
                    10,
                    6,
                    style,
                ))
                .map_err(err)?;
        }
        for &(x, _) in self.plot.vlines.iter().filter(|(x, _)| x.is_finite()) {
            chart
                .plotting_area()
                .draw(&DashedPathElement::new(
                    vec![(x, y0), (x, y1)],
                    10,
                    6,
                    style,
                ))
                .map_err(err)?;
        }
        Ok(())
    }
}
