//! Rendering tests: SVG content, bad input, determinism (PNG pixels: pixels.rs).

use ferret_plot::{
    BarChart, Cell, Label, MapObject, MapView, PlotErrorKind, ProbabilityChart, Role, Series,
    Viewpoint, YRange,
};

fn chart() -> ProbabilityChart {
    ProbabilityChart::new(
        "Marked gas bottle",
        "observation",
        "probability",
        vec![
            Series::new("gb-1", vec![(0.0, 1.0), (1.0, 0.5), (2.0, 0.0)]),
            Series::new("gb-2", vec![(1.0, 0.25), (2.0, 0.0)]),
            Series::new("gb-3", vec![(1.0, 0.25), (2.0, 1.0)]),
        ],
    )
}

fn map() -> MapView {
    let mut cells = vec![vec![Cell::Free; 10]; 8];
    cells[0] = vec![Cell::Wall; 10];
    cells[7] = vec![Cell::Wall; 10];
    cells[3][4] = Cell::Furniture;
    cells[3][5] = Cell::Furniture;
    MapView {
        width_m: 5.0,
        height_m: 4.0,
        cell: 0.5,
        cells,
        sectors: vec![Label {
            name: "kitchen".into(),
            at: (1.0, 3.0),
        }],
        objects: vec![
            MapObject {
                id: "gb-1".into(),
                at: (1.0, 1.5),
                radius: 0.2,
                mark: None,
                role: Role::Eliminated,
            },
            MapObject {
                id: "gb-2".into(),
                at: (3.5, 2.5),
                radius: 0.2,
                mark: Some(1.0),
                role: Role::Found,
            },
            MapObject {
                id: "cup-7".into(),
                at: (4.0, 1.0),
                radius: 0.1,
                mark: None,
                role: Role::Other,
            },
        ],
        viewpoints: vec![
            Viewpoint {
                at: (1.5, 1.5),
                object: "gb-1".into(),
                checked: true,
            },
            Viewpoint {
                at: (3.0, 2.0),
                object: "gb-2".into(),
                checked: false,
            },
        ],
        path: vec![(0.5, 0.8), (1.5, 1.5), (3.0, 2.0)],
        start: (0.5, 0.8),
        title: "Search run".into(),
    }
}

fn bars() -> BarChart {
    BarChart {
        title: "Strategies".into(),
        y_label: "mean".into(),
        groups: vec!["observations".into(), "path (m)".into()],
        series: vec![
            ("greedy".into(), vec![4.0, 10.5]),
            ("random".into(), vec![6.0, f64::NAN]),
        ],
    }
}

/// Texts of the SVG's `<text>` elements.
fn texts(svg: &str) -> Vec<&str> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim())
        })
        .collect()
}

fn count(svg: &str, tag: &str) -> usize {
    svg.matches(&format!("<{tag} ")).count()
}

#[test]
fn chart_svg_has_series_legend_and_axes() {
    let svg = chart().svg().unwrap();
    assert!(svg.starts_with("<svg"));
    let t = texts(&svg);
    for s in [
        "gb-1",
        "gb-2",
        "gb-3",
        "Marked gas bottle",
        "observation",
        "probability",
    ] {
        assert_eq!(t.iter().filter(|x| **x == s).count(), 1, "{s} in {t:?}");
    }
    // Integer x ticks only, y from 0 to 1.
    for tick in ["0", "1", "2", "0.00", "1.00"] {
        assert!(t.contains(&tick), "tick {tick} in {t:?}");
    }
    assert!(!t.contains(&"0.5"), "no fractional x tick");
    // gb-1 has circle markers: 3 points + 1 legend entry.
    assert_eq!(count(&svg, "circle"), 4);
    // gb-3 has triangles: 2 points + legend.
    assert_eq!(count(&svg, "polygon"), 3);
    // One colour per series, from the palette.
    for c in ["#0072B2", "#E69F00", "#009E73"] {
        assert!(svg.contains(c), "colour {c}");
    }
}

#[test]
fn chart_skips_non_finite_points_and_rejects_empty() {
    let mut c = chart();
    c.series[0].points.push((f64::NAN, 0.5));
    c.series[0].points.push((3.0, f64::INFINITY));
    let svg = c.svg().unwrap();
    assert_eq!(count(&svg, "circle"), 4, "NaN/inf points skipped");
    assert!(c.png(300, 200).is_ok());

    let empty = ProbabilityChart::new("t", "x", "y", vec![]);
    assert_eq!(empty.svg().unwrap_err().kind(), PlotErrorKind::Empty);
    assert_eq!(
        empty.png(300, 200).unwrap_err().kind(),
        PlotErrorKind::Empty
    );

    let no_points = ProbabilityChart::new(
        "t",
        "x",
        "y",
        vec![
            Series::new("a", vec![]),
            Series::new("b", vec![(f64::NAN, f64::NAN)]),
        ],
    );
    assert_eq!(no_points.svg().unwrap_err().kind(), PlotErrorKind::Empty);

    // A single point is drawable.
    let one = ProbabilityChart::new("", "", "", vec![Series::new("a", vec![(3.0, 0.4)])]);
    assert!(one.svg().is_ok());
    assert!(one.png(200, 150).is_ok());
}

#[test]
fn chart_y_range_options() {
    let narrow = ProbabilityChart::new(
        "",
        "",
        "",
        vec![Series::new("a", vec![(0.0, 0.3), (1.0, 0.5)])],
    );
    assert!(texts(&narrow.svg().unwrap()).contains(&"1.00"));
    let auto = narrow.with_y_range(YRange::Auto).svg().unwrap();
    assert!(!texts(&auto).contains(&"1.00"));
    assert!(texts(&auto).contains(&"0.40"));
    let fixed = chart()
        .with_y_range(YRange::Fixed { min: 0.2, max: 0.6 })
        .svg()
        .unwrap();
    assert!(texts(&fixed).contains(&"0.40"));
    for bad in [
        YRange::Fixed { min: 1.0, max: 0.0 },
        YRange::Fixed {
            min: f64::NAN,
            max: 1.0,
        },
    ] {
        let e = chart().with_y_range(bad).svg().unwrap_err();
        assert_eq!(e.kind(), PlotErrorKind::InvalidData);
    }
}

#[test]
fn bad_sizes_are_errors() {
    for (w, h) in [(0, 0), (10, 10), (100_000, 300)] {
        assert_eq!(
            chart().png(w, h).unwrap_err().kind(),
            PlotErrorKind::InvalidSize
        );
        assert_eq!(
            map().png(w, h).unwrap_err().kind(),
            PlotErrorKind::InvalidSize
        );
    }
    assert_eq!(
        chart().svg_sized(5, 5).unwrap_err().kind(),
        PlotErrorKind::InvalidSize
    );
    // Smallest accepted size renders without panicking.
    assert!(chart().png(120, 120).is_ok());
    assert!(bars().png(120, 120).is_ok());
}

#[test]
fn map_svg_has_objects_sectors_and_legend() {
    let svg = map().svg().unwrap();
    let t = texts(&svg);
    for s in [
        "gb-1",
        "gb-2",
        "cup-7",
        "kitchen",
        "Search run",
        "wall",
        "furniture",
        "found",
        "eliminated",
        "other object",
        "observed from",
        "planned view",
        "path",
        "start",
        "mark direction",
    ] {
        assert_eq!(t.iter().filter(|x| **x == s).count(), 1, "{s} in {t:?}");
    }
    // No candidate in this map, so no candidate legend entry.
    assert!(!t.contains(&"candidate"));
    // The path is one polyline in the path colour.
    assert!(svg.contains("#D55E00"));
    // Found object in green, with a halo.
    assert!(svg.contains("#009E73"));
}

#[test]
fn map_bad_input_is_an_error_or_skipped() {
    assert_eq!(
        MapView::default().svg().unwrap_err().kind(),
        PlotErrorKind::Empty
    );
    for (w, h, c) in [(0.0, 4.0, 0.5), (5.0, f32::NAN, 0.5), (5.0, 4.0, -1.0)] {
        let m = MapView {
            width_m: w,
            height_m: h,
            cell: c,
            ..map()
        };
        assert_eq!(m.svg().unwrap_err().kind(), PlotErrorKind::InvalidData);
        assert_eq!(
            m.png(300, 300).unwrap_err().kind(),
            PlotErrorKind::InvalidData
        );
    }
    // An empty room renders.
    let room = MapView {
        width_m: 3.0,
        height_m: 3.0,
        cell: 0.1,
        ..MapView::default()
    };
    assert!(room.svg().is_ok());
    assert!(room.png(300, 300).is_ok());

    // Non-finite coordinates are skipped, out-of-map ones clipped, a ragged
    // or oversized grid tolerated.
    let mut m = map();
    m.objects[2].at = (f32::NAN, 1.0);
    m.objects[1].mark = Some(f32::INFINITY);
    m.objects[0].radius = f32::NAN;
    m.path.push((f32::INFINITY, 0.0));
    m.path.push((100.0, -50.0));
    m.start = (f32::NAN, f32::NAN);
    m.viewpoints[0].at = (f32::NEG_INFINITY, 0.0);
    m.cells.push(vec![Cell::Wall; 50]);
    m.cells[2].truncate(3);
    let svg = m.svg().unwrap();
    let t = texts(&svg);
    assert!(!t.contains(&"cup-7"));
    assert!(!t.contains(&"start"));
    assert!(t.contains(&"gb-1"));
    assert!(m.png(400, 300).is_ok());
}

#[test]
fn bar_chart_renders_and_validates() {
    let svg = bars().svg().unwrap();
    let t = texts(&svg);
    for s in [
        "greedy",
        "random",
        "observations",
        "path (m)",
        "mean",
        "Strategies",
    ] {
        assert!(t.contains(&s), "{s} in {t:?}");
    }
    // Values above the bars; the NaN bar is left out.
    assert!(t.contains(&"10.50") || t.contains(&"10.5"));

    let mut b = bars();
    b.series[1].1.pop();
    assert_eq!(b.svg().unwrap_err().kind(), PlotErrorKind::InvalidData);
    let empty = BarChart::default();
    assert_eq!(empty.svg().unwrap_err().kind(), PlotErrorKind::Empty);
    let all_nan = BarChart {
        groups: vec!["a".into()],
        series: vec![("s".into(), vec![f64::NAN])],
        ..BarChart::default()
    };
    assert_eq!(
        all_nan.png(300, 200).unwrap_err().kind(),
        PlotErrorKind::Empty
    );
}

#[test]
fn rendering_is_deterministic() {
    assert_eq!(chart().svg().unwrap(), chart().svg().unwrap());
    assert_eq!(
        chart().png(400, 300).unwrap(),
        chart().png(400, 300).unwrap()
    );
    assert_eq!(map().svg().unwrap(), map().svg().unwrap());
    assert_eq!(map().png(400, 300).unwrap(), map().png(400, 300).unwrap());
    assert_eq!(bars().png(400, 300).unwrap(), bars().png(400, 300).unwrap());
}

#[test]
fn text_is_escaped_in_svg() {
    let c = ProbabilityChart::new(
        "a < b & c",
        "x",
        "y",
        vec![Series::new("<gb>", vec![(0.0, 0.5)])],
    );
    let svg = c.svg().unwrap();
    assert!(svg.contains("a &lt; b &amp; c"));
    assert!(svg.contains("&lt;gb&gt;"));
}

#[test]
fn long_title_is_shortened_not_clipped() {
    let mut c = chart();
    c.title = "a very long title ".repeat(40);
    let svg = c.svg_sized(300, 200).unwrap();
    assert!(texts(&svg).iter().any(|t| t.ends_with('…')));
}

/// A chart with a note draws without any point: axes over [0, 1], the
/// note, and a legend only for the series there are; a blank note does not
/// count.
#[test]
fn a_note_draws_a_chart_with_nothing_to_plot() {
    for (series, legend) in [
        (vec![], false),
        (vec![Series::new("a", vec![(f64::NAN, 0.5)])], true),
    ] {
        let c = ProbabilityChart::new("run", "observation", "P(c)", series)
            .with_note("no candidate was perceived");
        let svg = c.svg().unwrap();
        let t = texts(&svg);
        for s in ["no candidate was perceived", "0.00", "1.00", "0", "1"] {
            assert!(t.contains(&s), "{s} in {t:?}");
        }
        assert_eq!(t.contains(&"a"), legend, "{t:?}");
        assert!(c.png(300, 200).is_ok());
        let blank = c.with_note(" ");
        assert_eq!(blank.svg().unwrap_err().kind(), PlotErrorKind::Empty);
    }
}

/// An id a hostile scenario could give: markup, quotes, a newline, a
/// terminal escape, a bidirectional override and a NUL.
const HOSTILE: &str = "<gb a=\"1\">&x;\n\u{1b}[2J\u{202E}\u{0}'";
/// How every figure writes it: XML-escaped, control characters as `\u{..}`.
const HOSTILE_SVG: &str = r"&lt;gb a=&quot;1&quot;&gt;&amp;x;\u{a}\u{1b}[2J\u{202e}\u{0}&apos;";

/// Asserts that `svg` holds only characters XML 1.0 allows and that the
/// body of every `<text>` is markup-free, with `&` only opening an entity.
fn assert_xml_safe(svg: &str) {
    let allowed = |c: char| {
        matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}')
            || c >= '\u{10000}'
    };
    if let Some(c) = svg.chars().find(|c| !allowed(*c)) {
        panic!("{c:?} is not an XML character");
    }
    for body in texts(svg) {
        assert!(!body.contains('<') && !body.contains('>'), "{body}");
        for (i, _) in body.match_indices('&') {
            let entity = ["&lt;", "&gt;", "&amp;", "&quot;", "&apos;"];
            assert!(entity.iter().any(|e| body[i..].starts_with(e)), "{body}");
        }
    }
}

/// Every text a caller gives a figure (title, axis labels, series, groups,
/// sectors, ids, notes) is written escaped into the SVG and renders as PNG.
#[test]
fn hostile_text_is_escaped_in_every_figure() {
    let chart = ProbabilityChart::new(
        HOSTILE,
        HOSTILE,
        HOSTILE,
        vec![Series::new(HOSTILE, vec![(0.0, 0.5), (1.0, 1.0)])],
    );
    let note = ProbabilityChart::new("", "", "", vec![]).with_note(HOSTILE);
    let mut m = map();
    m.title = HOSTILE.into();
    m.sectors[0].name = HOSTILE.into();
    m.objects[0].id = HOSTILE.into();
    let b = BarChart {
        title: HOSTILE.into(),
        y_label: HOSTILE.into(),
        groups: vec![HOSTILE.into()],
        series: vec![(HOSTILE.into(), vec![1.0])],
    };
    // (figure, SVG, how many texts hold the hostile string: title, axis
    // labels, legend, ...)
    let cases = [
        ("chart", chart.svg().unwrap(), 4, chart.png(400, 300)),
        ("note", note.svg().unwrap(), 1, note.png(400, 300)),
        ("map", m.svg().unwrap(), 3, m.png(400, 300)),
        ("bars", b.svg().unwrap(), 4, b.png(400, 300)),
    ];
    for (name, svg, n, png) in cases {
        assert_xml_safe(&svg);
        let hostile = texts(&svg)
            .into_iter()
            .filter(|t| *t == HOSTILE_SVG)
            .count();
        assert_eq!(hostile, n, "{name}: {:?}", texts(&svg));
        assert!(png.is_ok(), "{name}: {png:?}");
    }
}
