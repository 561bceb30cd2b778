//! What can go wrong while calibrating, by kind.

use thiserror::Error;

/// Why a calibration could not be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CalibrateErrorKind {
    /// A log line is not what ferret writes (not JSON, a record without its
    /// fields).
    Log,
    /// A reading names a template, feature or value the domain does not
    /// have, or a template that does not read that feature.
    Domain,
    /// Nothing to estimate from: no reading of any template.
    NoReadings,
    /// Labelled calibration was asked for, but no reading has a label.
    NoLabels,
    /// The feature (or value) named to be held by one object per world is
    /// not in the domain, is complex, is valued with no value named, was
    /// never read, or is read from too many places.
    Unique,
    /// The domain given to patch is not valid, or would not be once patched.
    Patch,
}

/// A calibration error: its kind and what, where and why, in words.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("{message}")]
pub struct CalibrateError {
    /// The kind.
    pub kind: CalibrateErrorKind,
    /// What went wrong, naming the log and line where there is one.
    pub message: String,
}

impl CalibrateError {
    pub(crate) fn new(kind: CalibrateErrorKind, message: impl Into<String>) -> CalibrateError {
        CalibrateError {
            kind,
            message: message.into(),
        }
    }
}
