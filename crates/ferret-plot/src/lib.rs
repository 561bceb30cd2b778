//! Charts and maps of ferret searches, rendered to SVG and PNG with an
//! embedded font (DejaVu Sans), so no system font library is needed.
//!
//! The principal type is [`ProbabilityChart`]: the probability of each
//! candidate object against the observation number, as in the right panel of
//! Figure 3 of the paper. The others are:
//!
//! - [`MapView`]: a top-down map of a run — obstacles ([`Cell`]), sector
//!   names ([`Label`]), objects ([`MapObject`], coloured by [`Role`]),
//!   observation locations ([`Viewpoint`]) and the robot's path;
//! - [`BarChart`]: grouped bars, e.g. strategy × metric in an evaluation.
//!
//! Every figure takes plain data and has `svg()` (a `String`) and
//! `png(width, height)` (the bytes of a PNG file). Failures are typed
//! ([`PlotError`], with a [`PlotErrorKind`]); nothing panics on bad input.
//! Non-finite points are skipped; a figure with nothing left to draw is an
//! [`PlotErrorKind::Empty`] error, except a [`ProbabilityChart`] with a
//! note, which draws its axes and the note. Output is deterministic: the same input
//! gives the same bytes.
//!
//! ```
//! use ferret_plot::{ProbabilityChart, Series};
//!
//! let chart = ProbabilityChart::new(
//!     "Which gas bottle is marked?",
//!     "observation",
//!     "probability",
//!     vec![
//!         Series::new("gb-1", vec![(0.0, 1.0), (1.0, 0.33), (2.0, 0.0)]),
//!         Series::new("gb-3", vec![(1.0, 0.33), (2.0, 0.5), (3.0, 1.0)]),
//!     ],
//! );
//! let svg = chart.svg()?;
//! assert!(svg.starts_with("<svg"));
//! assert!(svg.contains("gb-3"));
//! # Ok::<(), ferret_plot::PlotError>(())
//! ```
#![deny(missing_docs)]

mod bar;
mod chart;
mod error;
mod font;
mod glyphs;
mod label;
mod map;
mod render;

pub use bar::BarChart;
pub use chart::{ProbabilityChart, Series, YRange};
pub use error::{PlotError, PlotErrorKind};
pub use label::printable;
pub use map::{Cell, Label, MapObject, MapView, Role, Viewpoint};
pub use render::PALETTE;
