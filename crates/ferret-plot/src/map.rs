//! [`MapView`]: a top-down map of a search run.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{PlotError, PlotErrorKind};
use crate::label::printable;
use crate::render::{self, Figure, Marker, Symbol, backend, rgb, text};

/// One cell of the occupancy grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Cell {
    /// Open floor (not drawn).
    #[default]
    Free,
    /// A wall (dark grey).
    Wall,
    /// Furniture (tan).
    Furniture,
}

/// What an object is to the search; decides its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Role {
    /// The object found to fit the description: green, with a halo.
    Found,
    /// Still a candidate: orange.
    Candidate,
    /// A candidate ruled out: grey, crossed.
    Eliminated,
    /// Any other object: sky blue.
    #[default]
    Other,
}

/// A named place, e.g. a sector of the room, written at `at`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Label {
    /// The text.
    pub name: String,
    /// Where its centre goes, in metres.
    pub at: (f32, f32),
}

/// An object on the map.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MapObject {
    /// The id written next to it, e.g. `gb-1`.
    pub id: String,
    /// Its centre, in metres.
    pub at: (f32, f32),
    /// Its radius, in metres (drawn at least a few pixels wide).
    pub radius: f32,
    /// The direction the marked side faces, in radians counter-clockwise
    /// from +x; drawn as a short tick. `None`: no mark.
    pub mark: Option<f32>,
    /// Its role, which decides the colour.
    pub role: Role,
}

/// An observation location planned for an object.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Viewpoint {
    /// Where the robot observes from, in metres.
    pub at: (f32, f32),
    /// The id of the object it observes (a faint line joins them).
    pub object: String,
    /// Whether the observation was made (filled marker) or not (hollow).
    pub checked: bool,
}

/// A top-down map: obstacles, sector names, objects, observation locations
/// and the robot's path. Coordinates are metres with y pointing up; row 0 of
/// `cells` is the top of the map (at y = `height_m`), column 0 is at x = 0.
/// Anything with a non-finite coordinate is skipped; anything outside the map
/// is clipped.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MapView {
    /// Width of the map, in metres (finite, > 0).
    pub width_m: f32,
    /// Height of the map, in metres (finite, > 0).
    pub height_m: f32,
    /// Side of a grid cell, in metres (finite, > 0).
    pub cell: f32,
    /// The occupancy grid, rows top first; may be empty or ragged.
    pub cells: Vec<Vec<Cell>>,
    /// Sector names.
    pub sectors: Vec<Label>,
    /// The objects.
    pub objects: Vec<MapObject>,
    /// Observation locations.
    pub viewpoints: Vec<Viewpoint>,
    /// The robot's path, a polyline.
    pub path: Vec<(f32, f32)>,
    /// Where the robot started.
    pub start: (f32, f32),
    /// The title above the map (none when empty).
    pub title: String,
}

const WALL: RGBColor = RGBColor(0x3C, 0x3C, 0x3C);
const FURNITURE: RGBColor = RGBColor(0xCF, 0xB2, 0x80);
const VIEWPOINT: u32 = 0x0072B2;
const PATH: u32 = 0xD55E00;
const SECTOR: RGBColor = RGBColor(0x80, 0x80, 0x80);

fn role_color(role: Role) -> RGBColor {
    match role {
        Role::Found => rgb(0x009E73),
        Role::Candidate => rgb(0xE69F00),
        Role::Eliminated => RGBColor(0xB4, 0xB4, 0xB4),
        Role::Other => rgb(0x56B4E9),
    }
}

const MARGIN: u32 = 10;
const Y_AXIS: u32 = 45;
const X_AXIS: u32 = 35;
/// Longest side of the map itself in [`MapView::svg`], in pixels.
const SVG_MAP_SIDE: f32 = 700.0;

fn finite2((x, y): (f32, f32)) -> bool {
    x.is_finite() && y.is_finite()
}

/// Pixel geometry of a map rendered at a given size.
struct Layout {
    top: u32,
    /// Pixels per metre.
    scale: f64,
    legend: Vec<(String, Symbol)>,
    legend_w: u32,
}

impl MapView {
    /// Renders the map as an SVG document, sized so the map's longer side
    /// is 700 pixels.
    pub fn svg(&self) -> Result<String, PlotError> {
        self.validate()?;
        let l = self.layout_parts()?;
        let (cw, ch) = self.chrome(&l);
        let s = SVG_MAP_SIDE / self.width_m.max(self.height_m);
        let w = (self.width_m * s).round() as u32 + cw;
        let h = ((self.height_m * s).round() as u32 + ch)
            .max(l.top + render::legend_height(l.legend.len()) + 2 * MARGIN);
        render::svg(self, (w.max(render::MIN_SIDE), h.max(render::MIN_SIDE)))
    }

    /// Renders the map as an SVG document of `width` × `height` pixels.
    pub fn svg_sized(&self, width: u32, height: u32) -> Result<String, PlotError> {
        render::svg(self, (width, height))
    }

    /// Renders the map as a PNG image of `width` × `height` pixels; the map
    /// keeps its aspect ratio (square cells) and is centred.
    pub fn png(&self, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        render::png(self, width, height)
    }

    fn legend_entries(&self) -> Vec<(String, Symbol)> {
        let mut e = Vec::new();
        let has = |c: Cell| self.cells.iter().flatten().any(|x| *x == c);
        if has(Cell::Wall) {
            e.push(("wall".to_string(), Symbol::Swatch(WALL)));
        }
        if has(Cell::Furniture) {
            e.push(("furniture".to_string(), Symbol::Swatch(FURNITURE)));
        }
        for (role, name) in [
            (Role::Found, "found"),
            (Role::Candidate, "candidate"),
            (Role::Eliminated, "eliminated"),
            (Role::Other, "other object"),
        ] {
            if self.objects.iter().any(|o| o.role == role) {
                e.push((
                    name.to_string(),
                    Symbol::Object(
                        role_color(role),
                        role == Role::Found,
                        role == Role::Eliminated,
                    ),
                ));
            }
        }
        if self.objects.iter().any(|o| o.mark.is_some()) {
            e.push(("mark direction".to_string(), Symbol::Line(BLACK, None)));
        }
        for (checked, name) in [(true, "observed from"), (false, "planned view")] {
            if self.viewpoints.iter().any(|v| v.checked == checked) {
                e.push((
                    name.to_string(),
                    Symbol::Marker(Marker::Diamond, rgb(VIEWPOINT), checked),
                ));
            }
        }
        if self.path.iter().filter(|p| finite2(**p)).count() >= 2 {
            e.push(("path".to_string(), Symbol::Line(rgb(PATH), None)));
        }
        if finite2(self.start) {
            e.push(("start".to_string(), Symbol::Start));
        }
        e
    }

    fn layout_parts(&self) -> Result<Layout, PlotError> {
        let legend = self.legend_entries();
        let labels: Vec<&str> = legend.iter().map(|(l, _)| l.as_str()).collect();
        let legend_w = if legend.is_empty() {
            0
        } else {
            render::legend_width(&labels)?
        };
        let top = if self.title.trim().is_empty() { 0 } else { 40 };
        Ok(Layout {
            top,
            scale: 0.0,
            legend,
            legend_w,
        })
    }

    /// Pixels around the map itself: (horizontal, vertical).
    fn chrome(&self, l: &Layout) -> (u32, u32) {
        (
            2 * MARGIN + Y_AXIS + l.legend_w + MARGIN,
            l.top + 2 * MARGIN + X_AXIS,
        )
    }

    fn layout(&self, (w, h): (u32, u32)) -> Result<Layout, PlotError> {
        let mut l = self.layout_parts()?;
        let (cw, ch) = self.chrome(&l);
        let avail_w = w.saturating_sub(cw) as f64;
        let avail_h = h.saturating_sub(ch) as f64;
        let scale = (avail_w / self.width_m as f64).min(avail_h / self.height_m as f64);
        if !(scale.is_finite() && avail_w >= 20.0 && avail_h >= 20.0) {
            return Err(PlotError::new(
                PlotErrorKind::InvalidSize,
                format!("{w}×{h} px leaves no room for the map"),
            ));
        }
        l.scale = scale;
        Ok(l)
    }
}

impl Figure for MapView {
    fn validate(&self) -> Result<(), PlotError> {
        let nothing = self.cells.is_empty()
            && self.sectors.is_empty()
            && self.objects.is_empty()
            && self.viewpoints.is_empty()
            && self.path.is_empty();
        if nothing && self.width_m == 0.0 && self.height_m == 0.0 {
            return Err(PlotError::new(PlotErrorKind::Empty, "the map is empty"));
        }
        for (name, v) in [
            ("width_m", self.width_m),
            ("height_m", self.height_m),
            ("cell", self.cell),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(PlotError::new(
                    PlotErrorKind::InvalidData,
                    format!("{name} = {v}: must be finite and positive"),
                ));
            }
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (w, h) = root.dim_in_pixel();
        let l = self.layout((w, h))?;
        let (wm, hm) = (self.width_m as f64, self.height_m as f64);
        root.fill(&WHITE).map_err(backend)?;
        let top = render::draw_title(root, &self.title)? as u32;

        // Centre map + legend horizontally, map vertically.
        let (cw, ch) = self.chrome(&l);
        let map_w = (wm * l.scale).round() as u32;
        let map_h = (hm * l.scale).round() as u32;
        let left = (w - (map_w + cw)) / 2;
        let chart_w = map_w + 2 * MARGIN + Y_AXIS;
        let chart_h = map_h + 2 * MARGIN + X_AXIS;
        let chart_top = top + (h - (map_h + ch)) / 2;
        let area = root.clone().shrink((left, chart_top), (chart_w, chart_h));

        let step = render::ticks(0.0, wm.max(hm), 10, false)
            .get(1)
            .copied()
            .unwrap_or(1.0);
        let fmt = move |v: &f64| {
            if step >= 1.0 {
                format!("{v:.0}")
            } else {
                format!("{v:.1}")
            }
        };
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .x_label_area_size(X_AXIS)
            .y_label_area_size(Y_AXIS)
            .build_cartesian_2d(
                render::Axis::new(0.0, wm, render::ticks(0.0, wm, 10, false)),
                render::Axis::new(0.0, hm, render::ticks(0.0, hm, 10, false)),
            )
            .map_err(backend)?;
        chart
            .configure_mesh()
            .bold_line_style(GRID_LINE)
            .light_line_style(TRANSPARENT)
            .axis_style(RGBColor(0x60, 0x60, 0x60))
            .label_style(text(13.0))
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .draw()
            .map_err(backend)?;

        let (rx, ry) = root.get_base_pixel();
        let px = |(x, y): (f64, f64)| {
            let c = chart.backend_coord(&(x.clamp(0.0, wm), y.clamp(0.0, hm)));
            (c.0 - rx, c.1 - ry)
        };
        let pxf = |p: (f32, f32)| px((p.0 as f64, p.1 as f64));

        // Obstacles, merged into horizontal runs.
        let cell = self.cell as f64;
        for (r, row) in self.cells.iter().enumerate() {
            let y1 = hm - r as f64 * cell;
            let y0 = y1 - cell;
            if y1 <= 0.0 {
                break;
            }
            let mut c = 0;
            while c < row.len() {
                let kind = row[c];
                let start = c;
                while c < row.len() && row[c] == kind {
                    c += 1;
                }
                let color = match kind {
                    Cell::Free => continue,
                    Cell::Wall => WALL,
                    Cell::Furniture => FURNITURE,
                };
                let x0 = start as f64 * cell;
                if x0 >= wm {
                    continue;
                }
                let x1 = c as f64 * cell;
                root.draw(&Rectangle::new(
                    [px((x0, y1)), px((x1, y0))],
                    color.filled(),
                ))
                .map_err(backend)?;
            }
        }

        // Map frame.
        root.draw(&Rectangle::new(
            [px((0.0, hm)), px((wm, 0.0))],
            RGBColor(0x60, 0x60, 0x60).stroke_width(1),
        ))
        .map_err(backend)?;

        // Sector names.
        let sector_style = text(17.0)
            .color(&SECTOR)
            .pos(Pos::new(HPos::Center, VPos::Center));
        for s in self.sectors.iter().filter(|s| finite2(s.at)) {
            let name = printable(&s.name).into_owned();
            root.draw(&Text::new(name, pxf(s.at), sector_style.clone()))
                .map_err(backend)?;
        }

        // Sight lines from observation locations to their objects.
        let vp_color = rgb(VIEWPOINT);
        for v in self.viewpoints.iter().filter(|v| finite2(v.at)) {
            if let Some(o) = self
                .objects
                .iter()
                .find(|o| o.id == v.object && finite2(o.at))
            {
                root.draw(&PathElement::new(
                    vec![pxf(v.at), pxf(o.at)],
                    vp_color.mix(0.25).stroke_width(1),
                ))
                .map_err(backend)?;
            }
        }

        // The path.
        let path: Vec<(i32, i32)> = self
            .path
            .iter()
            .copied()
            .filter(|p| finite2(*p))
            .map(pxf)
            .collect();
        if path.len() >= 2 {
            root.draw(&PathElement::new(path, rgb(PATH).stroke_width(3)))
                .map_err(backend)?;
        }

        // Observation locations.
        for v in self.viewpoints.iter().filter(|v| finite2(v.at)) {
            render::draw_marker(root, Marker::Diamond, pxf(v.at), 5, vp_color, v.checked)?;
        }

        // Objects, then their ids on top of everything else.
        let radius_px = |o: &MapObject| {
            let r = if o.radius.is_finite() {
                o.radius as f64
            } else {
                0.0
            };
            ((r * l.scale).round() as i32).clamp(5, 200)
        };
        for o in self.objects.iter().filter(|o| finite2(o.at)) {
            let c = pxf(o.at);
            let r = radius_px(o);
            render::draw_object_glyph(
                root,
                c,
                r,
                role_color(o.role),
                o.role == Role::Found,
                o.role == Role::Eliminated,
            )?;
            if let Some(a) = o.mark.filter(|a| a.is_finite()) {
                let (dx, dy) = ((a as f64).cos(), -(a as f64).sin());
                let inner = r as f64 * 0.5;
                let outer = r as f64 + (r as f64 * 0.7).max(9.0);
                let at = |d: f64| (c.0 + (dx * d).round() as i32, c.1 + (dy * d).round() as i32);
                root.draw(&PathElement::new(
                    vec![at(inner), at(outer)],
                    BLACK.stroke_width(3),
                ))
                .map_err(backend)?;
            }
        }
        let (_, map_top) = px((0.0, hm));
        for o in self.objects.iter().filter(|o| finite2(o.at)) {
            let c = pxf(o.at);
            let r = radius_px(o) + if o.role == Role::Found { 4 } else { 0 };
            let size = if o.role == Role::Found { 16.0 } else { 14.0 };
            let above = c.1 - r - 3;
            let (y, v) = if above - 16 < map_top {
                (c.1 + r + 3, VPos::Top)
            } else {
                (above, VPos::Bottom)
            };
            let style = text(size).pos(Pos::new(HPos::Center, v));
            root.draw(&Text::new(printable(&o.id).into_owned(), (c.0, y), style))
                .map_err(backend)?;
        }

        if finite2(self.start) {
            render::draw_start(root, pxf(self.start))?;
        }

        let legend_x = left + chart_w + MARGIN;
        render::draw_legend(
            root,
            (legend_x as i32, (chart_top + MARGIN) as i32),
            &l.legend,
        )?;
        Ok(())
    }
}

const GRID_LINE: RGBColor = RGBColor(0xEE, 0xEE, 0xEE);
