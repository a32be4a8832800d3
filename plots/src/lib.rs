//! The figures of the SwingKnee study: line plots, stacked line plots
//! sharing an x axis, and heatmaps with a colour bar, outlined cells and
//! contour lines. A crate of its own because nothing in it knows about
//! knees: the driver turns results into these plain descriptions.
//!
//! Every plot is written twice, as `<stem>.png` and `<stem>.svg`, and the two
//! paths are returned. Text is rendered with the DejaVu Sans font embedded by
//! the `dejavu` crate (registered with plotters' `ab_glyph` backend as
//! `"sans-serif"`), so no system font libraries are needed.
//!
//! Nothing here panics on bad data: non-finite points are skipped, degenerate
//! ranges are widened, malformed input and I/O failures come back as
//! [`PlotError`].

mod axes;
mod colour_bar;
mod contour;
mod heat_grid;
mod heatmap;
mod labels;
mod legend;
mod line;
mod polyline;
mod render;
#[cfg(test)]
mod tests;
mod text;

use std::path::{Path, PathBuf};

use plotters::style::RGBColor;

use heat_grid::HeatGrid;
use heatmap::HeatFigure;
use line::{LineFigure, StackedFigure};
use render::render;

/// Width in pixels of every PNG (and of the SVG canvas).
pub const WIDTH: u32 = 1200;
/// Height in pixels of a single line plot or heatmap.
pub const HEIGHT: u32 = 800;
/// Height in pixels of one panel of a stacked plot (see [`stacked_size`]).
pub const STACKED_PANEL_HEIGHT: u32 = 380;
/// Height in pixels added to the panels of a stacked plot for its title.
pub const STACKED_EXTRA_HEIGHT: u32 = 140;
/// Most panels a stacked plot accepts.
pub const MAX_PANELS: usize = 12;

/// Font family name under which DejaVu Sans is registered.
const FONT: &str = "sans-serif";
// Font sizes are plotters sizes, which are 1.24 times the em size (the SVG
// writes `font-size = size / 1.24`): 20 here is a 16.1 px font.
const TITLE_PX: u32 = 34;
const PANEL_TITLE_PX: u32 = 28;
const AXIS_DESC_PX: u32 = 26;
const TICK_PX: u32 = 20;
const LEGEND_PX: u32 = 23;
const REF_LABEL_PX: u32 = 20;
const CELL_TEXT_MAX_PX: f64 = 21.0;
const CELL_TEXT_MIN_PX: f64 = 13.0;
/// Largest grid (per side) whose cell values are written into the cells.
const MAX_ANNOTATED_CELLS: usize = 20;

/// Colour of reference lines (`hlines`, `vlines`).
const REF_COLOUR: RGBColor = RGBColor(80, 80, 80);
/// Colour of heatmap cells without a value.
const MISSING_COLOUR: RGBColor = RGBColor(200, 200, 200);

/// Series colours: the Tableau 10 palette (matplotlib's default cycle).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Everything that can go wrong while writing a plot.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The folder the output files should go into does not exist.
    #[error("output directory {} does not exist", .0.display())]
    MissingDirectory(PathBuf),
    /// The stem has no file name (empty, `..`, or ends in a separator).
    #[error("output stem {} has no file name", .0.display())]
    InvalidStem(PathBuf),
    /// The plot description is inconsistent (e.g. heatmap dimensions).
    #[error("invalid plot input: {0}")]
    InvalidInput(String),
    /// The embedded font could not be registered with plotters.
    #[error("could not register the embedded DejaVu Sans font")]
    Font,
    /// Plotters failed while drawing or encoding a file.
    #[error("drawing {} failed: {message}", path.display())]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// What plotters reported.
        message: String,
    },
    /// Writing an output file failed.
    #[error("writing {} failed: {source}", path.display())]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
}

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stroke {
    /// A continuous line.
    #[default]
    Solid,
    /// A dashed line, e.g. for a "normal gait" reference curve.
    Dashed,
    /// Unconnected filled circles, e.g. for measured samples.
    Markers,
}

/// Colour of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colour {
    /// The palette colour of the series' position in its plot.
    #[default]
    Auto,
    /// A fixed entry of the 10-colour palette (taken modulo 10).
    Palette(usize),
    /// An explicit RGB colour.
    Rgb(u8, u8, u8),
}

/// Stroke, colour and width of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LineStyle {
    /// Solid, dashed or markers.
    pub stroke: Stroke,
    /// Line colour.
    pub colour: Colour,
    /// Line width (marker radius for [`Stroke::Markers`]) in pixels.
    pub width: u32,
}

impl Default for LineStyle {
    fn default() -> Self {
        Self {
            stroke: Stroke::Solid,
            colour: Colour::Auto,
            width: 3,
        }
    }
}

impl LineStyle {
    /// A solid 3 px line in the automatic palette colour.
    pub fn solid() -> Self {
        Self::default()
    }

    /// A dashed 3 px line in the automatic palette colour.
    pub fn dashed() -> Self {
        Self {
            stroke: Stroke::Dashed,
            ..Self::default()
        }
    }

    /// Filled circle markers (radius 4 px) in the automatic palette colour.
    pub fn markers() -> Self {
        Self {
            stroke: Stroke::Markers,
            width: 4,
            ..Self::default()
        }
    }

    /// The same style with the given colour.
    pub fn colour(self, colour: Colour) -> Self {
        Self { colour, ..self }
    }

    /// The same style with the given width in pixels.
    pub fn width(self, width: u32) -> Self {
        Self { width, ..self }
    }

    fn rgb(&self, index: usize) -> RGBColor {
        match self.colour {
            Colour::Auto => PALETTE[index % PALETTE.len()],
            Colour::Palette(i) => PALETTE[i % PALETTE.len()],
            Colour::Rgb(r, g, b) => RGBColor(r, g, b),
        }
    }
}

/// One curve of a line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label; an empty label keeps the series out of the legend.
    pub label: String,
    /// `(x, y)` points in drawing order; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// How the series is drawn.
    pub style: LineStyle,
}

impl Series {
    /// A series with the given label, points and style.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: LineStyle) -> Self {
        Self {
            label: label.into(),
            points,
            style,
        }
    }
}

/// A line plot (or one panel of a stacked plot).
#[derive(Debug, Clone, Copy)]
pub struct LinePlot<'a> {
    /// Plot title (panel title in a stacked plot).
    pub title: &'a str,
    /// X axis label with unit, e.g. `"time (s)"`.
    pub x_label: &'a str,
    /// Y axis label with unit, e.g. `"knee angle (deg)"`.
    pub y_label: &'a str,
    /// The curves.
    pub series: &'a [Series],
    /// Horizontal reference lines `(y, label)`, e.g. `(0.0, "full extension")`.
    pub hlines: &'a [(f64, &'a str)],
    /// Vertical reference lines `(x, label)`, e.g. `(0.42, "heel contact")`.
    pub vlines: &'a [(f64, &'a str)],
}

/// A heatmap over a regular or irregular grid of cell centres.
#[derive(Debug, Clone, Copy)]
pub struct Heatmap<'a> {
    /// Plot title.
    pub title: &'a str,
    /// X axis label with unit.
    pub x_label: &'a str,
    /// Y axis label with unit.
    pub y_label: &'a str,
    /// Column centres, strictly increasing or strictly decreasing.
    pub x: &'a [f64],
    /// Row centres, strictly increasing or strictly decreasing.
    pub y: &'a [f64],
    /// `values[row][col]`; `None` (or a non-finite value) is drawn grey.
    pub values: &'a [Vec<Option<f64>>],
    /// Colour bar label with unit.
    pub value_label: &'a str,
    /// `marked[row][col]`: cells to outline; an empty slice marks nothing.
    pub marked: &'a [Vec<bool>],
    /// Legend text for outlined cells, e.g. `"acceptable"`.
    pub marked_label: &'a str,
    /// Contour lines drawn over the cells, each around the region at or
    /// below its level: (level, legend text). Empty: none.
    pub contours: &'a [(f64, &'a str)],
    /// A point to mark, in data coordinates, and its legend text.
    pub marker: Option<((f64, f64), &'a str)>,
}

/// Writes `<stem>.png` (1200x800) and `<stem>.svg` with one line plot and
/// returns the two paths (PNG first).
///
/// The folder of `stem` must exist. Axis ranges cover all finite points and
/// the reference lines, plus a small margin. The legend sits in a strip above
/// the plot area, so it never hides a curve; reference-line labels go where
/// they cover the fewest curve pixels.
pub fn line_plot(stem: &Path, plot: &LinePlot) -> Result<[PathBuf; 2], PlotError> {
    render(stem, &LineFigure { plot })
}

/// Writes `<stem>.png` and `<stem>.svg` with `panels` stacked top to bottom,
/// all sharing one x range (e.g. knee angle above, damper force below), and
/// returns the two paths (PNG first).
///
/// The image is [`stacked_size`] pixels: 1200 wide, 900 high for two panels.
/// Only the bottom panel shows the x axis label; all show x tick labels.
/// Between 1 and [`MAX_PANELS`] panels are accepted.
pub fn stacked_line_plots(
    stem: &Path,
    title: &str,
    panels: &[LinePlot],
) -> Result<[PathBuf; 2], PlotError> {
    if panels.is_empty() || panels.len() > MAX_PANELS {
        return Err(PlotError::InvalidInput(format!(
            "a stacked plot needs 1 to {MAX_PANELS} panels, got {}",
            panels.len()
        )));
    }
    render(stem, &StackedFigure { title, panels })
}

/// Pixel size of a stacked plot with `panels` panels.
pub fn stacked_size(panels: usize) -> (u32, u32) {
    let n = u32::try_from(panels).unwrap_or(u32::MAX);
    let height = n
        .saturating_mul(STACKED_PANEL_HEIGHT)
        .saturating_add(STACKED_EXTRA_HEIGHT)
        .max(HEIGHT);
    (WIDTH, height)
}

/// Writes `<stem>.png` (1200x800) and `<stem>.svg` with a heatmap and a
/// viridis colour bar, and returns the two paths (PNG first).
///
/// Cells without a value are grey; marked cells get a black-and-white
/// outline. For grids up to 20x20 the values are written into the cells with
/// 3 significant digits (when the cells are large enough for legible text).
pub fn heatmap(stem: &Path, map: &Heatmap) -> Result<[PathBuf; 2], PlotError> {
    let grid = HeatGrid::new(map)?;
    render(stem, &HeatFigure { map, grid })
}
