//! Typed errors.

use std::fmt;

/// What went wrong, broadly; see [`PlotError::kind`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PlotErrorKind {
    /// Nothing to draw: no series, no finite point, no group, …
    Empty,
    /// Input that cannot be drawn: a non-positive map size, a series whose
    /// length does not match the groups, an inverted y range, …
    InvalidData,
    /// The requested image size is too small or too large.
    InvalidSize,
    /// The embedded font could not be registered or used.
    Font,
    /// The drawing backend failed.
    Render,
    /// The PNG encoder failed.
    Encode,
}

impl fmt::Display for PlotErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PlotErrorKind::Empty => "nothing to draw",
            PlotErrorKind::InvalidData => "invalid data",
            PlotErrorKind::InvalidSize => "invalid image size",
            PlotErrorKind::Font => "font error",
            PlotErrorKind::Render => "rendering failed",
            PlotErrorKind::Encode => "PNG encoding failed",
        })
    }
}

/// An error while rendering a figure.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{kind}: {message}")]
pub struct PlotError {
    kind: PlotErrorKind,
    message: String,
}

impl PlotError {
    pub(crate) fn new(kind: PlotErrorKind, message: impl Into<String>) -> Self {
        PlotError {
            kind,
            message: message.into(),
        }
    }

    /// The broad kind of the error.
    pub fn kind(&self) -> PlotErrorKind {
        self.kind
    }

    /// A human-readable detail.
    pub fn message(&self) -> &str {
        &self.message
    }
}
