//! Result plots for the driver: line plots, stacked line plots sharing an x
//! axis, and heatmaps with a colour bar.
//!
//! Every plot is written twice, as `<stem>.png` and `<stem>.svg`, and the two
//! paths are returned. Text is rendered with the DejaVu Sans font embedded by
//! the `dejavu` crate (registered with plotters' `ab_glyph` backend as
//! `"sans-serif"`), so no system font libraries are needed.
//!
//! Nothing here panics on bad data: non-finite points are skipped, degenerate
//! ranges are widened, malformed input and I/O failures come back as
//! [`PlotError`].

use std::any::Any;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

// ---------------------------------------------------------------------------
// Rendering infrastructure
// ---------------------------------------------------------------------------

type DrawResult = Result<(), String>;

/// The chart type of line plots and heatmaps.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Something that can draw itself on any plotters backend.
trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Registers DejaVu Sans (regular and bold) once per process.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        let regular =
            plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
                .is_ok();
        let bold =
            plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold()).is_ok();
        regular && bold
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// `<stem>.png` and `<stem>.svg`, after checking that the folder exists.
fn output_paths(stem: &Path) -> Result<[PathBuf; 2], PlotError> {
    let text = stem.as_os_str().to_string_lossy();
    if stem.file_name().is_none()
        || text.ends_with('/')
        || text.ends_with(std::path::MAIN_SEPARATOR)
    {
        return Err(PlotError::InvalidStem(stem.to_path_buf()));
    }
    let dir = match stem.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(PlotError::MissingDirectory(dir.to_path_buf()));
    }
    let with_ext = |ext: &str| {
        let mut name = stem.as_os_str().to_os_string();
        name.push(".");
        name.push(ext);
        PathBuf::from(name)
    };
    Ok([with_ext("png"), with_ext("svg")])
}

fn panic_message(payload: Box<dyn Any + Send>) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        format!("plotters panicked: {s}")
    } else if let Some(s) = payload.downcast_ref::<String>() {
        format!("plotters panicked: {s}")
    } else {
        "plotters panicked".to_string()
    }
}

/// Runs `f`, turning a panic inside plotters into an error message.
fn guarded(f: impl FnOnce() -> DrawResult) -> DrawResult {
    panic::catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(panic_message(p)))
}

fn render(stem: &Path, fig: &impl Figure) -> Result<[PathBuf; 2], PlotError> {
    let [png, svg] = output_paths(stem)?;
    ensure_font()?;
    let size = fig.size();

    guarded(|| {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(err)
    })
    .map_err(|message| PlotError::Draw {
        path: png.clone(),
        message,
    })?;

    let mut text = String::new();
    guarded(|| {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(err)
    })
    .map_err(|message| PlotError::Draw {
        path: svg.clone(),
        message,
    })?;
    std::fs::write(&svg, text).map_err(|source| PlotError::Io {
        path: svg.clone(),
        source,
    })?;
    Ok([png, svg])
}

fn font(px: u32) -> TextStyle<'static> {
    (FONT, px).into_font().into()
}

fn bold_font(px: u32) -> TextStyle<'static> {
    (FONT, px, FontStyle::Bold).into_font().into()
}

fn text_width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, px: u32) -> u32 {
    area.estimate_text_size(text, &font(px))
        .map(|(w, _)| w)
        .unwrap_or_else(|_| px.saturating_mul(u32::try_from(text.len()).unwrap_or(u32::MAX)))
}

/// Shortens `text` with an ellipsis until it fits `max_w` pixels.
fn fit_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    px: u32,
    max_w: u32,
) -> String {
    if text_width(area, text, px) <= max_w {
        return text.to_string();
    }
    let mut chars: Vec<char> = text.chars().collect();
    while !chars.is_empty() {
        chars.pop();
        let candidate: String = chars.iter().collect::<String>() + "…";
        if text_width(area, &candidate, px) <= max_w {
            return candidate;
        }
    }
    String::new()
}

// ---------------------------------------------------------------------------
// Ranges, ticks and numbers
// ---------------------------------------------------------------------------

/// Running min/max of finite values.
#[derive(Debug, Clone, Copy, Default)]
struct Bounds(Option<(f64, f64)>);

impl Bounds {
    fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.0 = Some(match self.0 {
                None => (v, v),
                Some((lo, hi)) => (lo.min(v), hi.max(v)),
            });
        }
    }

    fn merge(&mut self, other: Bounds) {
        if let Some((lo, hi)) = other.0 {
            self.add(lo);
            self.add(hi);
        }
    }

    /// The range widened by `frac` of its span on each side (degenerate
    /// ranges are widened to a sensible non-zero span).
    fn padded(self, frac: f64) -> Result<(f64, f64), String> {
        let (lo, hi) = match self.0 {
            None => return Ok((0.0, 1.0)),
            Some(b) => b,
        };
        let span = hi - lo;
        if !span.is_finite() {
            return Err(format!("data range {lo:e}..{hi:e} is too large to plot"));
        }
        let scale = lo.abs().max(hi.abs());
        let (lo, hi) = if span <= scale * 1e-9 {
            let pad = if scale > 0.0 { 0.1 * scale } else { 1.0 };
            (lo - pad, hi + pad)
        } else {
            (lo - frac * span, hi + frac * span)
        };
        if lo.is_finite() && hi.is_finite() {
            Ok((lo, hi))
        } else {
            Err("data range is too large to plot".to_string())
        }
    }
}

/// The tick positions plotters uses for `n` labels over `lo..hi`.
fn key_points(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    use plotters::coord::ranged1d::Ranged;
    RangedCoordf64::from(lo..hi).key_points(n)
}

/// How tick labels of one axis are written: fixed decimals, or scientific
/// for very large or very small values.
#[derive(Debug, Clone, Copy)]
struct TickFormat {
    decimals: usize,
    scientific: bool,
    step: f64,
}

impl TickFormat {
    fn for_ticks(ticks: &[f64]) -> Self {
        let step = ticks
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(f64::INFINITY, f64::min);
        let step = if step.is_finite() && step > 0.0 {
            step
        } else {
            ticks.first().map_or(1.0, |v| v.abs().max(1e-300))
        };
        let largest = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scientific = largest >= 1e6 || step < 1e-4;
        let decimals = if scientific {
            // Enough mantissa digits to tell neighbouring ticks apart.
            ((largest / step).log10().ceil() as usize).clamp(1, 6)
        } else {
            ((-step.log10() - 1e-9).ceil().max(0.0) as usize).min(12)
        };
        Self {
            decimals,
            scientific,
            step,
        }
    }

    fn format(&self, v: f64) -> String {
        if v.abs() < self.step * 1e-6 {
            return "0".to_string();
        }
        let d = self.decimals;
        if self.scientific {
            format!("{v:.d$e}")
        } else {
            format!("{v:.d$}")
        }
    }
}

/// Formats `v` with `digits` significant digits.
fn format_sig(v: f64, digits: i32) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let sci = (digits - 1).max(0) as usize;
    let magnitude = v.abs().log10().floor() as i32;
    let factor = 10f64.powi(digits - 1 - magnitude);
    let rounded = (v * factor).round() / factor;
    if rounded == 0.0 || !rounded.is_finite() {
        return format!("{v:.sci$e}");
    }
    let magnitude = rounded.abs().log10().floor() as i32;
    if !(-3..5).contains(&magnitude) {
        return format!("{rounded:.sci$e}");
    }
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    format!("{rounded:.decimals$}")
}

/// Splits a polyline at non-finite points.
fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut current = Vec::new();
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            current.push((x, y));
        } else if !current.is_empty() {
            runs.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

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

// ---------------------------------------------------------------------------
// Shared layout pieces
// ---------------------------------------------------------------------------

const X_TICKS: usize = 10;
const Y_TICKS: usize = 8;
const MARGIN_LEFT: u32 = 15;
const MARGIN_RIGHT: u32 = 30;
const LEGEND_ROW_H: i32 = 30;
const LEGEND_SAMPLE_W: i32 = 44;

/// Draws `text` centred in a strip at the top of `area` and returns the rest.
fn title_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: TextStyle,
    px: u32,
) -> Result<DrawingArea<DB, Shift>, String> {
    if text.is_empty() {
        return Ok(area.clone());
    }
    let strip_h = px + 18;
    let (strip, rest) = area.split_vertically(strip_h);
    let (w, _) = strip.dim_in_pixel();
    let text = fit_text(&strip, text, px, w.saturating_sub(20));
    strip
        .draw(&Text::new(
            text,
            ((w / 2) as i32, (strip_h / 2 + 2) as i32),
            style.pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(err)?;
    Ok(rest)
}

/// Width of the y label area: tick labels, tick marks and the axis label.
fn y_area_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    has_desc: bool,
) -> u32 {
    let ticks = key_points(lo, hi, Y_TICKS);
    let fmt = TickFormat::for_ticks(&ticks);
    let widest = ticks
        .iter()
        .map(|&v| text_width(area, &fmt.format(v), TICK_PX))
        .max()
        .unwrap_or(0);
    let desc = if has_desc { AXIS_DESC_PX + 16 } else { 0 };
    widest + 22 + desc
}

fn series_style(s: &Series, index: usize) -> (RGBColor, ShapeStyle) {
    let colour = s.style.rgb(index);
    let style = ShapeStyle {
        color: colour.to_rgba(),
        filled: false,
        stroke_width: s.style.width.max(1),
    };
    (colour, style)
}

/// One legend entry, positioned.
struct LegendItem {
    index: usize,
    label: String,
    x: i32,
    row: i32,
}

/// Lays out the labelled series left to right in rows no wider than `width`.
fn legend_layout<DB: DrawingBackend>(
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

fn legend_height(items: &[LegendItem]) -> u32 {
    items
        .iter()
        .map(|i| i.row + 1)
        .max()
        .map_or(0, |rows| (rows * LEGEND_ROW_H + 6) as u32)
}

/// Draws a legend laid out by [`legend_layout`]; `x0` is the left edge.
fn draw_legend<DB: DrawingBackend>(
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

// ---------------------------------------------------------------------------
// Line plots
// ---------------------------------------------------------------------------

struct LineFigure<'p, 'a> {
    plot: &'p LinePlot<'a>,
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

struct StackedFigure<'p, 'a> {
    title: &'p str,
    panels: &'p [LinePlot<'a>],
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
        self.draw_reference_labels(&chart)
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

    /// Labels of the reference lines, drawn over the data on translucent
    /// boxes, each at the candidate position that covers the fewest curve
    /// pixels (and no other label).
    fn draw_reference_labels<DB: DrawingBackend>(&self, chart: &Chart<DB>) -> DrawResult {
        let plot = self.plot;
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

// ---------------------------------------------------------------------------
// Heatmap
// ---------------------------------------------------------------------------

/// Validated heatmap geometry.
struct HeatGrid {
    x_edges: Vec<f64>,
    y_edges: Vec<f64>,
    /// Colour scale range (min, max) of the finite values, if any.
    value_range: Option<(f64, f64)>,
    any_missing: bool,
    any_marked: bool,
}

impl HeatGrid {
    fn new(map: &Heatmap) -> Result<Self, PlotError> {
        let bad = PlotError::InvalidInput;
        let x_edges = cell_edges(map.x).map_err(|m| bad(format!("x: {m}")))?;
        let y_edges = cell_edges(map.y).map_err(|m| bad(format!("y: {m}")))?;
        if map.values.len() != map.y.len() {
            return Err(bad(format!(
                "values has {} rows but y has {} centres",
                map.values.len(),
                map.y.len()
            )));
        }
        if let Some((r, row)) = map
            .values
            .iter()
            .enumerate()
            .find(|(_, row)| row.len() != map.x.len())
        {
            return Err(bad(format!(
                "values row {r} has {} columns but x has {} centres",
                row.len(),
                map.x.len()
            )));
        }
        if !map.marked.is_empty()
            && (map.marked.len() != map.y.len()
                || map.marked.iter().any(|row| row.len() != map.x.len()))
        {
            return Err(bad(format!(
                "marked must be empty or {} rows of {} columns",
                map.y.len(),
                map.x.len()
            )));
        }
        let mut b = Bounds::default();
        let mut any_missing = false;
        for v in map.values.iter().flatten() {
            match v {
                Some(v) if v.is_finite() => b.add(*v),
                _ => any_missing = true,
            }
        }
        let value_range = match b.0 {
            None => None,
            Some((lo, hi)) if hi > lo && (hi - lo).is_finite() => Some((lo, hi)),
            Some(_) => Some(b.padded(0.0).map_err(bad)?),
        };
        Ok(Self {
            x_edges,
            y_edges,
            value_range,
            any_missing,
            any_marked: map.marked.iter().flatten().any(|&m| m),
        })
    }

    fn colour(&self, v: Option<f64>) -> RGBColor {
        match (v, self.value_range) {
            (Some(v), Some((lo, hi))) if v.is_finite() => {
                ViridisRGB::get_color_normalized(v, lo, hi)
            }
            _ => MISSING_COLOUR,
        }
    }
}

/// Cell edges around strictly monotonic centres (half-way between
/// neighbours, extrapolated by half a step at both ends).
fn cell_edges(centres: &[f64]) -> Result<Vec<f64>, String> {
    if centres.is_empty() {
        return Err("no cell centres".into());
    }
    if centres.iter().any(|c| !c.is_finite()) {
        return Err("cell centres must be finite".into());
    }
    if let [c] = centres {
        let half = if *c == 0.0 { 0.5 } else { 0.05 * c.abs() };
        return Ok(vec![c - half, c + half]);
    }
    let increasing = centres.windows(2).all(|w| w[1] > w[0]);
    let decreasing = centres.windows(2).all(|w| w[1] < w[0]);
    if !(increasing || decreasing) {
        return Err("cell centres must be strictly increasing or decreasing".into());
    }
    let n = centres.len();
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(centres[0] - (centres[1] - centres[0]) / 2.0);
    edges.extend(centres.windows(2).map(|w| w[0] + (w[1] - w[0]) / 2.0));
    edges.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
    if edges.iter().all(|e| e.is_finite()) {
        Ok(edges)
    } else {
        Err("cell centres span too large a range".into())
    }
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &e| {
            (lo.min(e), hi.max(e))
        })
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
fn draw_outline<DB: DrawingBackend>(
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

const BAR_LEFT: i32 = 20;
const BAR_W: i32 = 36;
const SWATCH_W: i32 = 30;

struct HeatFigure<'p, 'a> {
    map: &'p Heatmap<'a>,
    grid: HeatGrid,
}

impl HeatFigure<'_, '_> {
    fn bar_ticks(&self) -> (Vec<f64>, TickFormat) {
        let (lo, hi) = self.grid.value_range.unwrap_or((0.0, 1.0));
        let ticks = key_points(lo, hi, Y_TICKS);
        let fmt = TickFormat::for_ticks(&ticks);
        (ticks, fmt)
    }

    fn legend_entries(&self) -> Vec<&str> {
        let mut entries = Vec::new();
        if self.grid.any_missing {
            entries.push("not computed");
        }
        if self.grid.any_marked {
            entries.push(self.map.marked_label);
        }
        entries
    }

    /// Width of the right-hand column holding colour bar and legend.
    fn side_width<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> u32 {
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
            .map(|t| (BAR_LEFT + SWATCH_W + 10) as u32 + text_width(root, t, LEGEND_PX) + 16)
            .max()
            .unwrap_or(0);
        bar.max(legend).min(WIDTH / 3)
    }

    /// Colour bar and the legend for grey and outlined cells, next to the
    /// plot area spanning `plot_y` (root pixels).
    fn draw_side<DB: DrawingBackend>(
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

    /// Swatches for grey and outlined cells, the first centred at `y`.
    fn draw_cell_legend<DB: DrawingBackend>(
        &self,
        side: &DrawingArea<DB, Shift>,
        entries: &[&str],
        mut y: i32,
    ) -> DrawResult {
        let (side_w, _) = side.dim_in_pixel();
        let text_max = side_w.saturating_sub((BAR_LEFT + SWATCH_W + 10 + 8) as u32);
        for (i, entry) in entries.iter().enumerate() {
            let (a, b) = ((BAR_LEFT, y - 12), (BAR_LEFT + SWATCH_W, y + 12));
            if self.grid.any_missing && i == 0 {
                side.draw(&Rectangle::new([a, b], MISSING_COLOUR.filled()))
                    .map_err(err)?;
            } else {
                let fill = ViridisRGB::get_color(0.5f64).filled();
                side.draw(&Rectangle::new([a, b], fill)).map_err(err)?;
                draw_outline(side, a, b)?;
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

        self.draw_side(&side, chart.plotting_area().get_pixel_range().1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A fresh, empty folder under the system temp dir.
    fn temp_dir(name: &str) -> PathBuf {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "swingknee-plots-{name}-{}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        dir
    }

    /// Width and height from the IHDR chunk, after checking the signature.
    fn png_size(path: &Path) -> (u32, u32) {
        let bytes = std::fs::read(path).expect("read png");
        assert!(bytes.len() > 24, "PNG too short");
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
        let w = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
        let h = u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]);
        (w, h)
    }

    fn svg_text(path: &Path) -> String {
        let text = std::fs::read_to_string(path).expect("read svg");
        assert!(!text.is_empty(), "SVG is empty");
        assert!(text.contains("<svg"), "not an SVG");
        text
    }

    /// Knee-angle-like curves: simulated, a dashed normal reference (with a
    /// NaN gap and an infinity that must be skipped), and markers.
    fn knee_series() -> Vec<Series> {
        let t: Vec<f64> = (0..=400).map(|i| f64::from(i) * 0.001).collect();
        let sim = t
            .iter()
            .map(|&t| {
                (
                    t,
                    35.0 * (PI * t / 0.4).sin() + 5.0 * (3.0 * PI * t / 0.4).sin(),
                )
            })
            .collect();
        let mut normal: Vec<(f64, f64)> = t
            .iter()
            .map(|&t| (t, 60.0 * (PI * t / 0.4).sin().powi(2) * (1.0 - t)))
            .collect();
        normal[150].1 = f64::NAN;
        normal[151].1 = f64::INFINITY;
        let measured = (0..=8)
            .map(|i| {
                let t = f64::from(i) * 0.05;
                (t, 33.0 * (PI * t / 0.4).sin())
            })
            .collect();
        vec![
            Series::new("simulated", sim, LineStyle::solid()),
            Series::new(
                "normal gait",
                normal,
                LineStyle::dashed().colour(Colour::Rgb(60, 60, 60)),
            ),
            Series::new("measured", measured, LineStyle::markers()),
        ]
    }

    fn force_series() -> Vec<Series> {
        let pts = (0..=400)
            .map(|i| {
                let t = f64::from(i) * 0.001;
                (t, 120.0 * (2.0 * PI * t / 0.4).sin() * (-3.0 * t).exp())
            })
            .collect();
        vec![Series::new("damper force", pts, LineStyle::solid())]
    }

    /// Centres, values and marks of a 15x15 test grid.
    struct HeatData {
        x: Vec<f64>,
        y: Vec<f64>,
        values: Vec<Vec<Option<f64>>>,
        marked: Vec<Vec<bool>>,
    }

    fn heat_values() -> HeatData {
        let x: Vec<f64> = (0..15).map(|i| 0.5 + 0.05 * f64::from(i)).collect();
        let y: Vec<f64> = (0..15).map(|i| 0.6 + 0.05 * f64::from(i)).collect();
        let values: Vec<Vec<Option<f64>>> = y
            .iter()
            .enumerate()
            .map(|(r, &a)| {
                x.iter()
                    .enumerate()
                    .map(|(c, &f)| {
                        if (r + 2 * c) % 11 == 3 {
                            None
                        } else {
                            Some(2.0 + 40.0 * ((f - 0.85).powi(2) + 0.5 * (a - 1.0).powi(2)))
                        }
                    })
                    .collect()
            })
            .collect();
        let marked = values
            .iter()
            .map(|row| row.iter().map(|v| v.is_some_and(|v| v < 3.0)).collect())
            .collect();
        HeatData {
            x,
            y,
            values,
            marked,
        }
    }

    #[test]
    fn line_plot_writes_png_and_svg() {
        let dir = temp_dir("line");
        let series = knee_series();
        let plot = LinePlot {
            title: "Knee angle, swing phase",
            x_label: "time (s)",
            y_label: "knee flexion (deg)",
            series: &series,
            hlines: &[(0.0, "full extension")],
            vlines: &[(0.33, "heel contact"), (0.4, "window end")],
        };
        let [png, svg] = line_plot(&dir.join("knee"), &plot).expect("line plot");
        assert_eq!(png, dir.join("knee.png"));
        assert_eq!(svg, dir.join("knee.svg"));
        assert_eq!(png_size(&png), (WIDTH, HEIGHT));
        let text = svg_text(&svg);
        for needle in [
            "Knee angle, swing phase",
            "simulated",
            "normal gait",
            "measured",
            "time (s)",
            "knee flexion (deg)",
            "heel contact",
        ] {
            assert!(text.contains(needle), "SVG lacks {needle:?}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn stacked_plot_writes_png_and_svg() {
        let dir = temp_dir("stacked");
        let knee = knee_series();
        let force = force_series();
        let vlines = [(0.33, "heel contact")];
        let panels = [
            LinePlot {
                title: "Knee angle",
                x_label: "time (s)",
                y_label: "knee flexion (deg)",
                series: &knee,
                hlines: &[(0.0, "full extension")],
                vlines: &vlines,
            },
            LinePlot {
                title: "Damper force",
                x_label: "time (s)",
                y_label: "force (N)",
                series: &force,
                hlines: &[],
                vlines: &vlines,
            },
        ];
        let [png, svg] =
            stacked_line_plots(&dir.join("stacked"), "Swing phase, fitted damper", &panels)
                .expect("stacked plot");
        assert_eq!(png_size(&png), stacked_size(2));
        let text = svg_text(&svg);
        for needle in [
            "Swing phase, fitted damper",
            "Knee angle",
            "Damper force",
            "simulated",
            "damper force",
            "force (N)",
        ] {
            assert!(text.contains(needle), "SVG lacks {needle:?}");
        }
        // Three panels make a taller image.
        let three = [panels[0], panels[1], panels[0]];
        let [png3, _] = stacked_line_plots(&dir.join("three"), "", &three).expect("3 panels");
        assert_eq!(
            png_size(&png3),
            (WIDTH, STACKED_EXTRA_HEIGHT + 3 * STACKED_PANEL_HEIGHT)
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn heatmap_writes_png_and_svg() {
        let dir = temp_dir("heat");
        let HeatData {
            x,
            y,
            values,
            marked,
        } = heat_values();
        let map = Heatmap {
            title: "RMS knee angle error",
            x_label: "frequency scale (-)",
            y_label: "amplitude scale (-)",
            x: &x,
            y: &y,
            values: &values,
            value_label: "RMS error (deg)",
            marked: &marked,
            marked_label: "acceptable",
        };
        let [png, svg] = heatmap(&dir.join("heat"), &map).expect("heatmap");
        assert_eq!(png_size(&png), (WIDTH, HEIGHT));
        let text = svg_text(&svg);
        for needle in [
            "RMS knee angle error",
            "RMS error (deg)",
            "acceptable",
            "not computed",
            "frequency scale (-)",
        ] {
            assert!(text.contains(needle), "SVG lacks {needle:?}");
        }
        // A cell value with 3 significant digits is written in the grid.
        let v = values[0][0].expect("cell (0, 0) has a value");
        assert!(text.contains(&format_sig(v, 3)));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn missing_directory_is_an_error_naming_it() {
        let dir = temp_dir("missing").join("does-not-exist");
        let series = force_series();
        let plot = LinePlot {
            title: "t",
            x_label: "x",
            y_label: "y",
            series: &series,
            hlines: &[],
            vlines: &[],
        };
        let e = line_plot(&dir.join("plot"), &plot).expect_err("must fail");
        assert!(matches!(&e, PlotError::MissingDirectory(p) if *p == dir));
        assert!(e.to_string().contains("does-not-exist"), "{e}");
        let panels = [plot];
        assert!(stacked_line_plots(&dir.join("s"), "t", &panels).is_err());
        std::fs::remove_dir_all(dir.parent().unwrap_or(&dir)).ok();
    }

    #[test]
    fn unwritable_target_is_an_error_not_a_panic() {
        // A directory where the PNG should go: writing fails even as root.
        let dir = temp_dir("unwritable");
        std::fs::create_dir(dir.join("blocked.png")).expect("mkdir");
        let series = force_series();
        let plot = LinePlot {
            title: "t",
            x_label: "x",
            y_label: "y",
            series: &series,
            hlines: &[],
            vlines: &[],
        };
        let e = line_plot(&dir.join("blocked"), &plot).expect_err("must fail");
        assert!(e.to_string().contains("blocked.png"), "{e}");
        // Same for the SVG.
        std::fs::create_dir(dir.join("svgblocked.svg")).expect("mkdir");
        let e = line_plot(&dir.join("svgblocked"), &plot).expect_err("must fail");
        assert!(matches!(&e, PlotError::Io { path, .. } if path.ends_with("svgblocked.svg")));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn degenerate_inputs_do_not_panic() {
        let dir = temp_dir("degenerate");
        let series = [
            Series::new("empty", vec![], LineStyle::solid()),
            Series::new(
                "all nan",
                vec![(f64::NAN, 1.0), (2.0, f64::INFINITY)],
                LineStyle::dashed(),
            ),
            Series::new("single", vec![(1.0, 1.0)], LineStyle::solid()),
            Series::new(
                "",
                vec![(1.0, 1.0), (1.0, 1.0)],
                LineStyle::solid().width(0),
            ),
        ];
        let plot = LinePlot {
            title: "",
            x_label: "",
            y_label: "",
            series: &series,
            hlines: &[(f64::NAN, "nan line")],
            vlines: &[(f64::INFINITY, "inf line")],
        };
        line_plot(&dir.join("degenerate"), &plot).expect("degenerate line plot");
        let empty = LinePlot {
            series: &[],
            ..plot
        };
        line_plot(&dir.join("empty"), &empty).expect("empty line plot");
        assert!(matches!(
            stacked_line_plots(&dir.join("none"), "t", &[]),
            Err(PlotError::InvalidInput(_))
        ));
        let too_many = vec![plot; MAX_PANELS + 1];
        assert!(matches!(
            stacked_line_plots(&dir.join("many"), "t", &too_many),
            Err(PlotError::InvalidInput(_))
        ));
        let huge = [Series::new(
            "huge",
            vec![(0.0, -f64::MAX), (1.0, f64::MAX)],
            LineStyle::solid(),
        )];
        let e = line_plot(
            &dir.join("huge"),
            &LinePlot {
                series: &huge,
                ..plot
            },
        );
        assert!(matches!(e, Err(PlotError::Draw { .. })), "{e:?}");

        // Heatmaps: all None, one cell, constant values, bad shapes.
        let all_none = vec![vec![None; 3]; 2];
        let base = Heatmap {
            title: "h",
            x_label: "x",
            y_label: "y",
            x: &[1.0, 2.0, 3.0],
            y: &[2.0, 1.0],
            values: &all_none,
            value_label: "v",
            marked: &[],
            marked_label: "m",
        };
        heatmap(&dir.join("none"), &base).expect("all-None heatmap");
        let one = vec![vec![Some(4.0)]];
        let marked_one = vec![vec![true]];
        heatmap(
            &dir.join("one"),
            &Heatmap {
                x: &[0.0],
                y: &[7.0],
                values: &one,
                marked: &marked_one,
                ..base
            },
        )
        .expect("1x1 heatmap");
        let constant = vec![vec![Some(3.0); 3]; 2];
        heatmap(
            &dir.join("const"),
            &Heatmap {
                values: &constant,
                ..base
            },
        )
        .expect("constant");
        let short_row = vec![vec![Some(1.0); 3], vec![Some(1.0); 2]];
        assert!(matches!(
            heatmap(
                &dir.join("bad"),
                &Heatmap {
                    values: &short_row,
                    ..base
                }
            ),
            Err(PlotError::InvalidInput(_))
        ));
        assert!(matches!(
            heatmap(
                &dir.join("bad"),
                &Heatmap {
                    x: &[1.0, 1.0, 2.0],
                    ..base
                }
            ),
            Err(PlotError::InvalidInput(_))
        ));
        let bad_marks = vec![vec![true; 3]];
        assert!(matches!(
            heatmap(
                &dir.join("bad"),
                &Heatmap {
                    marked: &bad_marks,
                    ..base
                }
            ),
            Err(PlotError::InvalidInput(_))
        ));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn stem_without_file_name_is_rejected() {
        let series = force_series();
        let plot = LinePlot {
            title: "t",
            x_label: "x",
            y_label: "y",
            series: &series,
            hlines: &[],
            vlines: &[],
        };
        let dir = std::env::temp_dir();
        let with_slash = PathBuf::from(format!("{}/", dir.display()));
        assert!(matches!(
            line_plot(&with_slash, &plot),
            Err(PlotError::InvalidStem(_))
        ));
        assert!(matches!(
            line_plot(&dir.join(".."), &plot),
            Err(PlotError::InvalidStem(_))
        ));
    }

    #[test]
    fn significant_digits() {
        assert_eq!(format_sig(0.0, 3), "0");
        assert_eq!(format_sig(1.23456, 3), "1.23");
        assert_eq!(format_sig(12.345, 3), "12.3");
        assert_eq!(format_sig(123.45, 3), "123");
        assert_eq!(format_sig(1234.5, 3), "1230");
        assert_eq!(format_sig(-0.012345, 3), "-0.0123");
        assert_eq!(format_sig(9.996, 3), "10.0");
        assert_eq!(format_sig(99.96, 3), "100");
        assert_eq!(format_sig(123_456.0, 3), "1.23e5");
        assert_eq!(format_sig(0.000_123_4, 3), "1.23e-4");
    }
}
