//! [`BarChart`]: grouped bars, e.g. one group per metric and one bar per
//! strategy.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{PlotError, PlotErrorKind};
use crate::label::printable;
use crate::render::{self, Figure, Symbol, backend, palette, text};

/// A grouped bar chart: for each group (x category), one bar per series,
/// coloured by position in [`crate::PALETTE`], with a legend on the right and
/// each bar's value written above it when there is room.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BarChart {
    /// The title above the chart (none when empty).
    pub title: String,
    /// The y axis description.
    pub y_label: String,
    /// The x categories, left to right.
    pub groups: Vec<String>,
    /// `(name, values)`: one value per group; a non-finite value leaves its
    /// bar out.
    pub series: Vec<(String, Vec<f64>)>,
}

/// Default size of [`BarChart::svg`], in pixels.
const SVG_SIZE: (u32, u32) = (800, 500);

impl BarChart {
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

    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.series
            .iter()
            .flat_map(|(_, v)| v.iter().copied())
            .filter(|v| v.is_finite())
    }

    fn y_range(&self) -> (f64, f64) {
        let lo = self.values().fold(0.0f64, f64::min);
        let hi = self.values().fold(0.0f64, f64::max);
        if hi - lo < 1e-12 {
            return (0.0, 1.0);
        }
        let pad = (hi - lo) * 0.1;
        (
            if lo < 0.0 { lo - pad } else { 0.0 },
            if hi > 0.0 { hi + pad } else { 0.0 },
        )
    }
}

impl Figure for BarChart {
    fn validate(&self) -> Result<(), PlotError> {
        if self.groups.is_empty() || self.series.is_empty() {
            return Err(PlotError::new(
                PlotErrorKind::Empty,
                "the bar chart has no group or no series",
            ));
        }
        if let Some((name, v)) = self
            .series
            .iter()
            .find(|(_, v)| v.len() != self.groups.len())
        {
            return Err(PlotError::new(
                PlotErrorKind::InvalidData,
                format!(
                    "series {name:?} has {} values for {} groups",
                    v.len(),
                    self.groups.len()
                ),
            ));
        }
        if self.values().next().is_none() {
            return Err(PlotError::new(
                PlotErrorKind::Empty,
                "the bar chart has no finite value",
            ));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (y0, y1) = self.y_range();
        root.fill(&WHITE).map_err(backend)?;
        let top = render::draw_title(root, &self.title)?;
        let (w, h) = root.dim_in_pixel();

        let entries: Vec<(String, Symbol)> = self
            .series
            .iter()
            .enumerate()
            .map(|(i, (name, _))| (name.clone(), Symbol::Swatch(palette(i))))
            .collect();
        let labels: Vec<&str> = entries.iter().map(|(l, _)| l.as_str()).collect();
        let legend_w = render::legend_width(&labels)?.min(w * 2 / 5);
        let plot_w = w.saturating_sub(legend_w);
        let plot = root
            .clone()
            .shrink((0, top), (plot_w, h.saturating_sub(top as u32)));

        let n = self.groups.len();
        let centres: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
        let groups: Vec<String> = self
            .groups
            .iter()
            .map(|g| printable(g).into_owned())
            .collect();
        let group_label = move |x: &f64| {
            let i = (x - 0.5).round();
            if i >= 0.0 {
                groups.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(&plot)
            .margin_left(10)
            .margin_right(20)
            .margin_top(if top == 0 { 15 } else { 5 })
            .margin_bottom(10)
            .x_label_area_size(40)
            .y_label_area_size(65)
            .build_cartesian_2d(
                render::Axis::new(0.0, n as f64, centres),
                render::Axis::new(y0, y1, render::ticks(y0, y1, 10, false)),
            )
            .map_err(backend)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(render::GRID)
            .light_line_style(TRANSPARENT)
            .axis_style(RGBColor(0x60, 0x60, 0x60))
            .label_style(text(15.0))
            .axis_desc_style(text(17.0))
            .y_desc(printable(&self.y_label))
            .x_label_formatter(&group_label)
            .y_label_formatter(&|y| render::fmt_value(*y))
            .draw()
            .map_err(backend)?;

        let k = self.series.len() as f64;
        let bar = 0.8 / k;
        let (rx, ry) = root.get_base_pixel();
        let value_style = text(12.0).pos(Pos::new(HPos::Center, VPos::Bottom));
        for (s, (name, values)) in self.series.iter().enumerate() {
            let color = palette(s);
            for (g, v) in values.iter().enumerate() {
                if !v.is_finite() {
                    continue;
                }
                let x0 = g as f64 + 0.1 + s as f64 * bar;
                let x1 = x0 + bar;
                let v = v.clamp(y0, y1);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, 0.0), (x1, v)],
                        color.filled(),
                    )))
                    .map_err(backend)?
                    .label(name.clone());
                let a = chart.backend_coord(&(x0, v));
                let b = chart.backend_coord(&(x1, v));
                let label = render::fmt_value(v);
                let (tw, _) = render::text_size(&label, &value_style)?;
                if (b.0 - a.0) as u32 >= tw + 2 {
                    let y = if v >= 0.0 { a.1 - 2 } else { a.1 + 14 };
                    root.draw(&Text::new(
                        label,
                        ((a.0 + b.0) / 2 - rx, y - ry),
                        value_style.clone(),
                    ))
                    .map_err(backend)?;
                }
            }
        }

        let (px, _) = plot.get_base_pixel();
        render::draw_legend(root, (px - rx + plot_w as i32, top + 15), &entries)?;
        Ok(())
    }
}
