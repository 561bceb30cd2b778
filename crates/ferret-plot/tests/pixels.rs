//! PNG tests that look at the pixels where a figure must draw. Every
//! position is worked out by hand from the figures' layout constants
//! (margins and label areas in src/chart.rs, src/bar.rs, src/map.rs) and
//! from how plotters maps a value into a plotting area of pixels
//! `[a, b)`: `a + round((b - 1 - a) · t)` across, and from the bottom row
//! `b - 1` upwards, where `t` is the value's share of the axis range.
//! Labels long enough to fill the legend's cap (2/5 of the width) make
//! the legend's width known without measuring text.

use ferret_plot::{BarChart, Cell, MapObject, MapView, PALETTE, ProbabilityChart, Role, Series};
use image::RgbImage;

/// Decodes `png`, checking its signature and size.
fn decode(png: &[u8], width: u32, height: u32) -> RgbImage {
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let img = image::load_from_memory_with_format(png, image::ImageFormat::Png)
        .expect("decodes")
        .to_rgb8();
    assert_eq!(img.dimensions(), (width, height));
    img
}

fn rgb(hex: u32) -> [u8; 3] {
    [(hex >> 16) as u8, (hex >> 8) as u8, hex as u8]
}

/// The colour of pixel `(x, y)`.
fn at(img: &RgbImage, (x, y): (i64, i64)) -> [u8; 3] {
    img.get_pixel(x as u32, y as u32).0
}

/// The pixel of value `v` on an axis `lo..hi` drawn from pixel `from`
/// (the value `lo`) to pixel `to` (the value `hi`).
fn pixel(v: f64, (lo, hi): (f64, f64), (from, to): (i64, i64)) -> i64 {
    from + ((to - from) as f64 * (v - lo) / (hi - lo)).round() as i64
}

/// A legend label wider than 2/5 of any image below, so the legend takes
/// exactly its cap.
fn long(name: &str) -> String {
    format!("{name}: a label long enough to fill the legend's whole share")
}

const AXIS: [u8; 3] = [0x60, 0x60, 0x60];

/// A 500 × 300 chart, no title: the legend takes 200 px, so the plot is
/// 300 px wide; margins left 10, right 20, top 15, bottom 10; y labels
/// 65 px, x labels 50 px. Plotting area: x in [75, 280), y in [15, 240).
/// Ranges: x 0..2 padded by 0.25 (the 4 % pad is smaller), y 0..1 padded
/// by 3 %.
#[test]
fn chart_png_draws_markers_lines_and_axes_where_the_layout_puts_them() {
    let chart = ProbabilityChart::new(
        "",
        "",
        "",
        vec![
            Series::new(long("a"), vec![(0.0, 1.0), (1.0, 0.5), (2.0, 0.0)]),
            Series::new(long("b"), vec![(0.0, 0.25), (1.0, 0.0)]),
        ],
    );
    let img = decode(&chart.png(500, 300).unwrap(), 500, 300);
    let x = |v: f64| pixel(v, (-0.25, 2.25), (75, 279));
    let y = |v: f64| pixel(v, (-0.03, 1.03), (239, 15));
    let (blue, orange) = (rgb(PALETTE[0]), rgb(PALETTE[1]));
    // Markers (a circle, a square) at the data points, the lines between.
    for (p, colour) in [
        ((0.0, 1.0), blue),
        ((1.0, 0.5), blue),
        ((2.0, 0.0), blue),
        ((0.5, 0.75), blue),
        ((1.5, 0.25), blue),
        ((0.0, 0.25), orange),
        ((1.0, 0.0), orange),
        ((0.5, 0.125), orange),
    ] {
        assert_eq!(at(&img, (x(p.0), y(p.1))), colour, "{p:?}");
    }
    // By hand: x = 0 is pixel 75 + round(204 · 0.1) = 95; y = 1 is
    // 239 - round(224 · 1.03 / 1.06) = 21.
    assert_eq!((x(0.0), y(1.0)), (95, 21));
    // Nothing drawn away from the lines.
    for p in [(1.0, 0.25), (0.25, 0.5), (2.0, 1.0)] {
        let c = at(&img, (x(p.0), y(p.1)));
        assert!(c != blue && c != orange, "{p:?}: {c:?}");
    }
    // The axes, on the label areas' edges next to the plot: the y axis in
    // the last column of the y labels (74), the x axis in the first row of
    // the x labels (240).
    for v in [0.1, 0.5, 0.9] {
        assert_eq!(at(&img, (74, y(v))), AXIS, "y axis at {v}");
    }
    for v in [0.0, 1.0, 2.0] {
        assert_eq!(at(&img, (x(v), 240)), AXIS, "x axis at {v}");
    }
}

/// A 500 × 300 bar chart, no title: legend 200 px, plot 300 px; margins as
/// the chart's, x labels 40 px: plotting area x in [75, 280), y in
/// [15, 250). Groups 0..2; values up to 10 padded by 10 %: y 0..11. Two
/// series: bars 0.4 wide from g + 0.1 + 0.4 s.
#[test]
fn bar_png_draws_each_bar_to_its_value() {
    let bars = BarChart {
        title: String::new(),
        y_label: String::new(),
        groups: vec!["g0".into(), "g1".into()],
        series: vec![(long("s0"), vec![4.0, 10.0]), (long("s1"), vec![6.0, 2.0])],
    };
    let img = decode(&bars.png(500, 300).unwrap(), 500, 300);
    let x = |v: f64| pixel(v, (0.0, 2.0), (75, 279));
    let y = |v: f64| pixel(v, (0.0, 11.0), (249, 15));
    // (left edge, series, value): the middle of each bar is its colour;
    // above the bar (clear of its value label) it is not.
    for (left, s, value) in [(0.1, 0, 4.0), (0.5, 1, 6.0), (1.1, 0, 10.0), (1.5, 1, 2.0)] {
        let colour = rgb(PALETTE[s]);
        let middle = left + 0.2;
        for v in [value * 0.1, value / 2.0, value * 0.9] {
            assert_eq!(at(&img, (x(middle), y(v))), colour, "bar {left} at {v}");
        }
        assert_ne!(
            at(&img, (x(middle), y(value + 1.0))),
            colour,
            "above {left}"
        );
        // Beside the bar, in the gap between the groups' bars: not it.
        if left < 1.0 {
            assert_ne!(at(&img, (x(0.05), y(value / 2.0))), colour);
        }
    }
}

/// A 5 m × 4 m map, no title, in 900 × 300 px: wide enough that the height
/// sets the scale, (300 - 55) / 4 = 61.25 px/m, so the map is 245 px high
/// and round(5 · 61.25) = 306 px wide. Vertically (margin 10, x labels 35)
/// its plotting area is [10, 255); across, it starts 10 + 45 px into the
/// chart, whose left edge depends on the legend, so it is read off the
/// wall along the top row; everything else is by hand.
#[test]
fn map_png_draws_walls_and_objects_at_their_metres() {
    let mut cells = vec![vec![Cell::Free; 10]; 8];
    cells[0] = vec![Cell::Wall; 10];
    let object = |at, role| MapObject {
        id: "o".into(),
        at,
        radius: 0.2,
        mark: None,
        role,
    };
    let map = MapView {
        width_m: 5.0,
        height_m: 4.0,
        cell: 0.5,
        cells,
        objects: vec![
            object((1.0, 1.0), Role::Found),
            object((4.0, 2.5), Role::Other),
            object((2.5, 2.0), Role::Candidate),
        ],
        start: (f32::NAN, f32::NAN),
        ..MapView::default()
    };
    let img = decode(&map.png(900, 300).unwrap(), 900, 300);
    let y = |v: f64| pixel(v, (0.0, 4.0), (254, 10));
    let wall = [0x3C, 0x3C, 0x3C];
    // The top row of cells is wall from y = 3.5 m to 4 m: pixels 40 to 10.
    let row = y(3.75);
    let first = (0..900)
        .find(|x| at(&img, (*x, row)) == wall)
        .expect("a wall");
    // The map frame is the column just left of the first wall pixel; the
    // wall runs to the frame's right side, 305 px further (306 px wide).
    let left = first - 1;
    assert_eq!(at(&img, (left, row)), AXIS);
    let last = (first..900)
        .take_while(|x| at(&img, (*x, row)) == wall)
        .last();
    assert_eq!(last, Some(left + 304));
    assert_eq!(at(&img, (left + 305, row)), AXIS);
    // Under the wall row, free floor.
    assert_ne!(at(&img, (left + 100, y(3.25))), wall);
    let x = |v: f64| pixel(v, (0.0, 5.0), (left, left + 305));
    for ((px, py), colour) in [
        ((1.0, 1.0), 0x009E73),
        ((4.0, 2.5), 0x56B4E9),
        ((2.5, 2.0), 0xE69F00),
    ] {
        // The disc: radius 0.2 m = round(12.25) = 12 px; inside at 8 px.
        for (dx, dy) in [(0, 0), (8, 0), (-8, 0), (0, 8), (0, -8)] {
            let p = (x(px) + dx, y(py) + dy);
            assert_eq!(at(&img, p), rgb(colour), "object at {px},{py} +{dx},{dy}");
        }
    }
}
