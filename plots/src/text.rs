//! Fonts, text measuring and fitting, and title strips.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::render::err;
use super::FONT;

pub(super) fn font(px: u32) -> TextStyle<'static> {
    (FONT, px).into_font().into()
}

pub(super) fn bold_font(px: u32) -> TextStyle<'static> {
    (FONT, px, FontStyle::Bold).into_font().into()
}

pub(super) fn text_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    px: u32,
) -> u32 {
    area.estimate_text_size(text, &font(px))
        .map(|(w, _)| w)
        .unwrap_or_else(|_| px.saturating_mul(u32::try_from(text.len()).unwrap_or(u32::MAX)))
}

/// Shortens `text` with an ellipsis until it fits `max_w` pixels.
pub(super) fn fit_text<DB: DrawingBackend>(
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

/// Draws `text` centred in a strip at the top of `area` and returns the rest.
pub(super) fn title_strip<DB: DrawingBackend>(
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
