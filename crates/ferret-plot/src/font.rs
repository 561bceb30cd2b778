//! The embedded font, registered once with plotters' `ab_glyph` font table.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use crate::error::{PlotError, PlotErrorKind};

/// The family name every figure uses. Registering the embedded font under the
/// generic CSS name keeps SVG output readable where DejaVu is not installed.
pub(crate) const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The embedded font, parsed for direct glyph drawing.
pub(crate) fn font_ref() -> Result<ab_glyph::FontRef<'static>, PlotError> {
    ab_glyph::FontRef::try_from_slice(DEJAVU_SANS)
        .map_err(|e| PlotError::new(PlotErrorKind::Font, e.to_string()))
}

static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers the embedded font (once per process) and reports whether it is
/// usable.
pub(crate) fn ensure() -> Result<(), PlotError> {
    REGISTERED
        .get_or_init(|| {
            register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS)
                .map_err(|_| "the embedded DejaVu Sans font could not be parsed".to_string())
        })
        .clone()
        .map_err(|m| PlotError::new(PlotErrorKind::Font, m))
}
