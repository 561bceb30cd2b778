//! [`ProbabilityChart`]: one line per candidate against the observation number.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{PlotError, PlotErrorKind};
use crate::label::printable;
use crate::render::{self, Figure, Marker, Symbol, backend, palette, text};

/// One line of a [`ProbabilityChart`]: a candidate and its probability at each
/// observation.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// The legend text, e.g. an object id.
    pub name: String,
    /// `(x, y)` points, drawn in the given order; points with a non-finite
    /// coordinate are skipped.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series named `name` through `points`.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
        }
    }

    fn finite_points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    }
}

/// The y range of a [`ProbabilityChart`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum YRange {
    /// `[0, 1]`, widened to include any point outside it.
    #[default]
    Probability,
    /// The range of the data, padded by 5 %.
    Auto,
    /// Exactly `[min, max]` (both finite, `min < max`); points outside are
    /// clipped by the frame.
    Fixed {
        /// The bottom of the axis.
        min: f64,
        /// The top of the axis.
        max: f64,
    },
}

/// A line chart with markers: each candidate's probability against the
/// observation number (integer x ticks), one colour and marker shape per
/// series, with a legend on the right.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProbabilityChart {
    /// The title above the chart (none when empty).
    pub title: String,
    /// The x axis description.
    pub x_label: String,
    /// The y axis description.
    pub y_label: String,
    /// The lines, coloured by position in [`crate::PALETTE`].
    pub series: Vec<Series>,
    /// The y range; [`YRange::Probability`] by default.
    pub y_range: YRange,
    /// A note written across the middle of the plot, e.g. why it holds no
    /// line. With a note, a chart without any finite point still draws (its
    /// axes over `[0, 1]` and the note), so that a run with nothing to plot
    /// still gets a figure that says so; without one, such a chart is an
    /// [`PlotErrorKind::Empty`] error.
    pub note: String,
}

/// Default size of [`ProbabilityChart::svg`], in pixels.
const SVG_SIZE: (u32, u32) = (800, 500);

impl ProbabilityChart {
    /// A chart with the default y range, `[0, 1]`.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        ProbabilityChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            y_range: YRange::Probability,
            note: String::new(),
        }
    }

    /// The same chart with `note` written across the plot.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// The same chart with y range `y_range`.
    pub fn with_y_range(mut self, y_range: YRange) -> Self {
        self.y_range = y_range;
        self
    }

    /// Renders the chart as an 800 × 500 SVG document.
    pub fn svg(&self) -> Result<String, PlotError> {
        render::svg(self, SVG_SIZE)
    }

    /// Renders the chart as an SVG document of `width` × `height` pixels.
    pub fn svg_sized(&self, width: u32, height: u32) -> Result<String, PlotError> {
        render::svg(self, (width, height))
    }

    /// Renders the chart as a PNG image of `width` × `height` pixels.
    pub fn png(&self, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        render::png(self, width, height)
    }

    /// The data bounds `(x_min, x_max, y_min, y_max)` of the finite points.
    fn bounds(&self) -> Option<(f64, f64, f64, f64)> {
        let mut it = self.series.iter().flat_map(Series::finite_points);
        let (x0, y0) = it.next()?;
        Some(it.fold((x0, x0, y0, y0), |(a, b, c, d), (x, y)| {
            (a.min(x), b.max(x), c.min(y), d.max(y))
        }))
    }

    fn has_note(&self) -> bool {
        !self.note.trim().is_empty()
    }

    fn ranges(&self) -> Result<Frame, PlotError> {
        let bounds = match self.bounds() {
            Some(b) => b,
            // The unit square: the axes of a probability chart.
            None if self.has_note() => (0.0, 1.0, 0.0, 1.0),
            None => {
                return Err(PlotError::new(
                    PlotErrorKind::Empty,
                    "the chart has no finite point",
                ));
            }
        };
        let (x0, x1, y0, y1) = bounds;
        let (x0, x1) = if x1 - x0 < 1.0 {
            (x0.floor() - 0.5, x0.floor() + 1.5)
        } else {
            let pad = ((x1 - x0) * 0.04).max(0.25);
            (x0 - pad, x1 + pad)
        };
        let y = match self.y_range {
            YRange::Probability => {
                let (lo, hi) = (y0.min(0.0), y1.max(1.0));
                let pad = (hi - lo) * 0.03;
                (lo - pad, hi + pad)
            }
            YRange::Auto => {
                if y1 - y0 < 1e-12 {
                    (y0 - 0.5, y0 + 0.5)
                } else {
                    let pad = (y1 - y0) * 0.05;
                    (y0 - pad, y1 + pad)
                }
            }
            YRange::Fixed { min, max } => {
                if !(min.is_finite() && max.is_finite() && min < max) {
                    return Err(PlotError::new(
                        PlotErrorKind::InvalidData,
                        format!("y range [{min}, {max}] is not a finite, increasing interval"),
                    ));
                }
                (min, max)
            }
        };
        Ok(((x0, x1), y))
    }
}

impl Figure for ProbabilityChart {
    fn validate(&self) -> Result<(), PlotError> {
        if self.series.is_empty() && !self.has_note() {
            return Err(PlotError::new(
                PlotErrorKind::Empty,
                "the chart has no series",
            ));
        }
        self.ranges().map(|_| ())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let ((x0, x1), (y0, y1)) = self.ranges()?;
        root.fill(&WHITE).map_err(backend)?;
        let top = render::draw_title(root, &self.title)?;
        let (w, h) = root.dim_in_pixel();

        let entries: Vec<(String, Symbol)> = self
            .series
            .iter()
            .enumerate()
            .map(|(i, s)| {
                (
                    s.name.clone(),
                    Symbol::Line(palette(i), Some(Marker::nth(i))),
                )
            })
            .collect();
        let labels: Vec<&str> = entries.iter().map(|(l, _)| l.as_str()).collect();
        let legend_w = if entries.is_empty() {
            0
        } else {
            render::legend_width(&labels)?.min(w * 2 / 5)
        };
        let plot_w = w.saturating_sub(legend_w);
        let plot = root
            .clone()
            .shrink((0, top), (plot_w, h.saturating_sub(top as u32)));

        let x_ticks = render::ticks(x0, x1, 12, true);
        let y_ticks = render::ticks(y0, y1, 10, false);
        let y_minor = render::ticks(y0, y1, 40, false);
        let mut chart = ChartBuilder::on(&plot)
            .margin_left(10)
            .margin_right(20)
            .margin_top(if top == 0 { 15 } else { 5 })
            .margin_bottom(10)
            .x_label_area_size(50)
            .y_label_area_size(65)
            .build_cartesian_2d(
                render::Axis::new(x0, x1, x_ticks),
                render::Axis::new(y0, y1, y_ticks).with_light(y_minor),
            )
            .map_err(backend)?;
        chart
            .configure_mesh()
            .bold_line_style(render::GRID)
            .light_line_style(render::GRID.mix(0.35))
            .axis_style(RGBColor(0x60, 0x60, 0x60))
            .label_style(text(15.0))
            .axis_desc_style(text(17.0))
            .x_desc(printable(&self.x_label))
            .y_desc(printable(&self.y_label))
            .x_label_formatter(&|x| format!("{}", x.round() as i64))
            .y_label_formatter(&|y| {
                let s = format!("{y:.2}");
                if s == "-0.00" { "0.00".into() } else { s }
            })
            .draw()
            .map_err(backend)?;

        let (rx, ry) = root.get_base_pixel();
        let frame = ((x0, x1), (y0, y1));
        for (i, s) in self.series.iter().enumerate() {
            let color = palette(i);
            let pts: Vec<(f64, f64)> = s.finite_points().collect();
            for run in clipped_runs(&pts, frame) {
                chart
                    .draw_series(LineSeries::new(run, color.stroke_width(2)))
                    .map_err(backend)?;
            }
            // Markers in pixel space, so every shape has the same size.
            for p in pts.iter().filter(|p| inside(**p, frame)) {
                let c = chart.backend_coord(p);
                render::draw_marker(root, Marker::nth(i), (c.0 - rx, c.1 - ry), 5, color, true)?;
            }
        }

        if self.has_note() {
            let c = chart.backend_coord(&((x0 + x1) / 2.0, (y0 + y1) / 2.0));
            let style = text(17.0).pos(Pos::new(HPos::Center, VPos::Center));
            let note = printable(&self.note).into_owned();
            root.draw(&Text::new(note, (c.0 - rx, c.1 - ry), style))
                .map_err(backend)?;
        }

        let (px, _) = plot.get_base_pixel();
        render::draw_legend(root, (px - rx + plot_w as i32, top + 15), &entries)?;
        Ok(())
    }
}

type Frame = ((f64, f64), (f64, f64));

fn inside((x, y): (f64, f64), ((x0, x1), (y0, y1)): Frame) -> bool {
    (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
}

/// Clips segment `a`–`b` to the frame (Liang–Barsky).
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    ((x0, x1), (y0, y1)): Frame,
) -> Option<[(f64, f64); 2]> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| {
        let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
        [at(t0), at(t1)]
    })
}

/// The parts of the polyline through `pts` inside the frame, as polylines.
fn clipped_runs(pts: &[(f64, f64)], frame: Frame) -> Vec<Vec<(f64, f64)>> {
    if pts.iter().all(|p| inside(*p, frame)) {
        return if pts.len() >= 2 {
            vec![pts.to_vec()]
        } else {
            Vec::new()
        };
    }
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    for w in pts.windows(2) {
        let Some([a, b]) = clip_segment(w[0], w[1], frame) else {
            continue;
        };
        match runs.last_mut() {
            Some(run) if run.last() == Some(&a) => run.push(b),
            _ => runs.push(vec![a, b]),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_inside_and_cuts_crossings() {
        let frame = ((0.0, 10.0), (0.0, 1.0));
        assert_eq!(clipped_runs(&[(0.0, 0.5), (1.0, 0.5)], frame).len(), 1);
        let runs = clipped_runs(&[(0.0, 0.5), (2.0, 1.5), (4.0, 0.5)], frame);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(0.0, 0.5), (1.0, 1.0)]);
        assert_eq!(runs[1], vec![(3.0, 1.0), (4.0, 0.5)]);
        assert!(clipped_runs(&[(0.0, 2.0), (1.0, 3.0)], frame).is_empty());
    }
}
