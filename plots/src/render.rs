//! Rendering infrastructure: the [`Figure`] trait, font registration, output
//! paths, the panic guard, and writing a figure as PNG and SVG.

use std::any::Any;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{PlotError, FONT};

pub(super) type DrawResult = Result<(), String>;

/// The chart type of line plots and heatmaps.
pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Something that can draw itself on any plotters backend.
pub(super) trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

pub(super) fn err<E: std::fmt::Display>(e: E) -> String {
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

pub(super) fn render(stem: &Path, fig: &impl Figure) -> Result<[PathBuf; 2], PlotError> {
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
