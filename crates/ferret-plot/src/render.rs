//! Backend glue shared by the figures: SVG/PNG output, error mapping,
//! markers, legends and the palette.

use std::panic::{AssertUnwindSafe, catch_unwind};

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{PlotError, PlotErrorKind};
use crate::font::{self, FAMILY};
use crate::glyphs::GlyphBackend;
use crate::label::printable;

/// The series colours, in order: the Okabe–Ito colour-blind-friendly palette
/// (blue, orange, bluish green, vermillion, reddish purple, sky blue, black,
/// yellow), as `0xRRGGBB`. Series `i` gets `PALETTE[i % PALETTE.len()]`.
pub const PALETTE: [u32; 8] = [
    0x0072B2, 0xE69F00, 0x009E73, 0xD55E00, 0xCC79A7, 0x56B4E9, 0x000000, 0xF0E442,
];

/// Smallest accepted image side, in pixels.
pub(crate) const MIN_SIDE: u32 = 120;
/// Largest accepted image side, in pixels.
pub(crate) const MAX_SIDE: u32 = 8192;

pub(crate) const TEXT: RGBColor = RGBColor(0x20, 0x20, 0x20);
pub(crate) const GRID: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);

pub(crate) fn rgb(hex: u32) -> RGBColor {
    RGBColor((hex >> 16) as u8, (hex >> 8) as u8, hex as u8)
}

pub(crate) fn palette(i: usize) -> RGBColor {
    rgb(PALETTE[i % PALETTE.len()])
}

/// A text style in the embedded font.
pub(crate) fn text(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&TEXT)
}

/// Width and height of `s` in `style`, in pixels.
pub(crate) fn text_size(s: &str, style: &TextStyle<'_>) -> Result<(u32, u32), PlotError> {
    style
        .font
        .box_size(s)
        .map_err(|e| PlotError::new(PlotErrorKind::Font, e.to_string()))
}

/// Something that can be drawn on any plotters backend.
pub(crate) trait Figure {
    /// Checks the input before any buffer is allocated.
    fn validate(&self) -> Result<(), PlotError>;
    /// Draws the figure filling `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

fn check_size(width: u32, height: u32) -> Result<(), PlotError> {
    let ok = |s: u32| (MIN_SIDE..=MAX_SIDE).contains(&s);
    if ok(width) && ok(height) {
        Ok(())
    } else {
        Err(PlotError::new(
            PlotErrorKind::InvalidSize,
            format!("{width}×{height} px: each side must be in {MIN_SIDE}..={MAX_SIDE}"),
        ))
    }
}

/// Runs `f`, turning a panic inside plotters into a [`PlotErrorKind::Render`]
/// error (a safety net: the figures validate their input first).
fn guarded<T>(f: impl FnOnce() -> Result<T, PlotError>) -> Result<T, PlotError> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| {
        Err(PlotError::new(
            PlotErrorKind::Render,
            "the drawing library panicked",
        ))
    })
}

pub(crate) fn svg<F: Figure>(fig: &F, (width, height): (u32, u32)) -> Result<String, PlotError> {
    check_size(width, height)?;
    font::ensure()?;
    fig.validate()?;
    guarded(|| {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
            fig.draw(&root)?;
            root.present().map_err(backend)?;
        }
        Ok(out)
    })
}

pub(crate) fn png<F: Figure>(fig: &F, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    check_size(width, height)?;
    font::ensure()?;
    fig.validate()?;
    guarded(|| {
        let mut buf = vec![0u8; width as usize * height as usize * 3];
        {
            let bitmap = BitMapBackend::<plotters::backend::RGBPixel>::with_buffer_and_format(
                &mut buf,
                (width, height),
            )
            .map_err(|e| PlotError::new(PlotErrorKind::Render, e.to_string()))?;
            let root = GlyphBackend::new(bitmap, font::font_ref()?).into_drawing_area();
            fig.draw(&root)?;
            root.present().map_err(backend)?;
        }
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(&buf, width, height, image::ColorType::Rgb8)
            .map_err(|e| PlotError::new(PlotErrorKind::Encode, e.to_string()))?;
        Ok(out)
    })
}

/// Maps a plotters drawing error to a [`PlotError`].
pub(crate) fn backend<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    let kind = match &e {
        DrawingAreaErrorKind::BackendError(plotters_backend::DrawingErrorKind::FontError(_)) => {
            PlotErrorKind::Font
        }
        _ => PlotErrorKind::Render,
    };
    PlotError::new(kind, e.to_string())
}

/// A point marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
}

impl Marker {
    /// The marker of series `i`: shapes cycle so that series differ by more
    /// than colour.
    pub(crate) fn nth(i: usize) -> Marker {
        [
            Marker::Circle,
            Marker::Square,
            Marker::Triangle,
            Marker::Diamond,
        ][i % 4]
    }
}

/// Draws `marker` centred on pixel `(x, y)` of `area`, `r` pixels across the
/// half-width.
pub(crate) fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    marker: Marker,
    (x, y): (i32, i32),
    r: i32,
    color: RGBColor,
    filled: bool,
) -> Result<(), PlotError> {
    let style = if filled {
        color.filled()
    } else {
        color.stroke_width(2)
    };
    let poly = |pts: Vec<(i32, i32)>| -> Result<(), PlotError> {
        if filled {
            area.draw(&Polygon::new(pts, style)).map_err(backend)
        } else {
            let mut closed = pts.clone();
            closed.push(pts[0]);
            area.draw(&PathElement::new(closed, style)).map_err(backend)
        }
    };
    match marker {
        Marker::Circle => area.draw(&Circle::new((x, y), r, style)).map_err(backend),
        Marker::Square => {
            let s = r * 9 / 10;
            area.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], style))
                .map_err(backend)
        }
        Marker::Triangle => {
            let h = r * 6 / 5;
            poly(vec![
                (x, y - h),
                (x + h, y + h * 3 / 4),
                (x - h, y + h * 3 / 4),
            ])
        }
        Marker::Diamond => {
            let h = r * 6 / 5;
            poly(vec![(x, y - h), (x + h, y), (x, y + h), (x - h, y)])
        }
    }
}

/// What a legend entry shows left of its text.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Symbol {
    /// A line segment, optionally with a marker in the middle.
    Line(RGBColor, Option<Marker>),
    /// A lone marker.
    Marker(Marker, RGBColor, bool),
    /// A filled square swatch.
    Swatch(RGBColor),
    /// A map object: fill colour, highlighted (found), crossed (eliminated).
    Object(RGBColor, bool, bool),
    /// The start of the path.
    Start,
}

pub(crate) const LEGEND_FONT: f64 = 15.0;
const LEGEND_ROW: i32 = 24;
const LEGEND_SYMBOL: i32 = 30;
const LEGEND_PAD: i32 = 10;

/// The width, in pixels, a legend with these labels needs.
pub(crate) fn legend_width(labels: &[&str]) -> Result<u32, PlotError> {
    let style = text(LEGEND_FONT);
    let mut w = 0;
    for l in labels {
        w = w.max(text_size(&printable(l), &style)?.0);
    }
    Ok(w + (LEGEND_SYMBOL + 5 * LEGEND_PAD) as u32)
}

/// The height, in pixels, a legend with `n` entries needs.
pub(crate) fn legend_height(n: usize) -> u32 {
    (n as i32 * LEGEND_ROW + LEGEND_PAD) as u32
}

/// Draws a boxed legend with its top-left corner at `(x, y)` of `area`.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    entries: &[(String, Symbol)],
) -> Result<(), PlotError> {
    if entries.is_empty() {
        return Ok(());
    }
    let labels: Vec<&str> = entries.iter().map(|(l, _)| l.as_str()).collect();
    let w = legend_width(&labels)? as i32 - 2 * LEGEND_PAD;
    let h = legend_height(entries.len()) as i32;
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))
        .map_err(backend)?;
    area.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        RGBColor(0xAA, 0xAA, 0xAA).stroke_width(1),
    ))
    .map_err(backend)?;
    let style = text(LEGEND_FONT).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (label, symbol)) in entries.iter().enumerate() {
        let cy = y + LEGEND_PAD / 2 + LEGEND_ROW / 2 + i as i32 * LEGEND_ROW;
        let sx = x + LEGEND_PAD;
        let cx = sx + LEGEND_SYMBOL / 2;
        match *symbol {
            Symbol::Line(color, marker) => {
                area.draw(&PathElement::new(
                    vec![(sx, cy), (sx + LEGEND_SYMBOL, cy)],
                    color.stroke_width(2),
                ))
                .map_err(backend)?;
                if let Some(m) = marker {
                    draw_marker(area, m, (cx, cy), 4, color, true)?;
                }
            }
            Symbol::Marker(m, color, filled) => draw_marker(area, m, (cx, cy), 5, color, filled)?,
            Symbol::Swatch(color) => {
                area.draw(&Rectangle::new(
                    [(cx - 7, cy - 7), (cx + 7, cy + 7)],
                    color.filled(),
                ))
                .map_err(backend)?;
            }
            Symbol::Object(color, found, crossed) => {
                draw_object_glyph(area, (cx, cy), 6, color, found, crossed)?;
            }
            Symbol::Start => draw_start(area, (cx, cy))?,
        }
        area.draw(&Text::new(
            printable(label).into_owned(),
            (sx + LEGEND_SYMBOL + LEGEND_PAD, cy),
            style.clone(),
        ))
        .map_err(backend)?;
    }
    Ok(())
}

/// Draws an object disc of radius `r` pixels: filled, outlined, with a halo
/// when `found` and a cross when `crossed`.
pub(crate) fn draw_object_glyph<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    r: i32,
    color: RGBColor,
    found: bool,
    crossed: bool,
) -> Result<(), PlotError> {
    if found {
        area.draw(&Circle::new((x, y), r + 5, color.mix(0.45).filled()))
            .map_err(backend)?;
    }
    area.draw(&Circle::new((x, y), r, color.filled()))
        .map_err(backend)?;
    let outline = if found {
        BLACK.stroke_width(2)
    } else {
        RGBColor(0x40, 0x40, 0x40).stroke_width(1)
    };
    area.draw(&Circle::new((x, y), r, outline))
        .map_err(backend)?;
    if crossed {
        let d = (r * 7 / 10).max(2);
        let s = RGBColor(0x50, 0x50, 0x50).stroke_width(2);
        area.draw(&PathElement::new(vec![(x - d, y - d), (x + d, y + d)], s))
            .map_err(backend)?;
        area.draw(&PathElement::new(vec![(x - d, y + d), (x + d, y - d)], s))
            .map_err(backend)?;
    }
    Ok(())
}

/// The start-of-path marker: a black square with a white centre.
pub(crate) fn draw_start<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
) -> Result<(), PlotError> {
    area.draw(&Rectangle::new(
        [(x - 7, y - 7), (x + 7, y + 7)],
        BLACK.filled(),
    ))
    .map_err(backend)?;
    area.draw(&Rectangle::new(
        [(x - 3, y - 3), (x + 3, y + 3)],
        WHITE.filled(),
    ))
    .map_err(backend)
}

/// Draws the title centred at the top of `root` and returns the height it
/// took (0 when `title` is empty).
pub(crate) fn draw_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<i32, PlotError> {
    if title.trim().is_empty() {
        return Ok(0);
    }
    let title = &printable(title);
    let (w, _) = root.dim_in_pixel();
    let room = w.saturating_sub(20);
    // Shrink the font to fit, then cut the title with an ellipsis.
    let mut size = 22.0;
    while size > 12.0 && text_size(title, &text(size))?.0 > room {
        size -= 1.0;
    }
    let mut chars: Vec<char> = title.chars().take(300).collect();
    let mut shown: String = chars.iter().collect();
    while !chars.is_empty() && text_size(&shown, &text(size))?.0 > room {
        chars.pop();
        shown = chars.iter().collect::<String>() + "…";
    }
    let style = text(size).pos(Pos::new(HPos::Center, VPos::Top));
    root.draw(&Text::new(shown, (w as i32 / 2, 10), style))
        .map_err(backend)?;
    Ok(40)
}

/// A compact label for a value: fewer decimals for larger magnitudes.
pub(crate) fn fmt_value(v: f64) -> String {
    let a = v.abs();
    if v == v.trunc() || a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// Tick positions: multiples of a 1-2-5 step covering `[lo, hi]`, at most
/// about `max` of them. With `integer`, the step is at least 1.
pub(crate) fn ticks(lo: f64, hi: f64, max: usize, integer: bool) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo || max == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / max as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let mut step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    if integer {
        step = step.max(1.0).round();
    }
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A linear `f64` axis with explicit tick positions (bold ticks carry labels
/// and grid lines; light ticks only faint grid lines).
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    lo: f64,
    hi: f64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Axis {
    pub(crate) fn new(lo: f64, hi: f64, bold: Vec<f64>) -> Self {
        Axis {
            lo,
            hi,
            bold,
            light: Vec::new(),
        }
    }

    pub(crate) fn with_light(mut self, light: Vec<f64>) -> Self {
        self.light = light;
        self
    }
}

impl Ranged for Axis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let span = self.hi - self.lo;
        if span <= 0.0 || !v.is_finite() {
            return (limit.0 + limit.1) / 2;
        }
        let t = ((v - self.lo) / span).clamp(-4.0, 5.0);
        limit.0 + ((limit.1 - limit.0) as f64 * t).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}
