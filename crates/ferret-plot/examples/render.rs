//! Renders an example chart, map and bar chart to a directory (default
//! `/tmp`): `cargo run -p ferret-plot --example render -- /tmp`.

use std::path::PathBuf;

use ferret_plot::{
    BarChart, Cell, Label, MapObject, MapView, ProbabilityChart, Role, Series, Viewpoint,
};

fn chart() -> ProbabilityChart {
    ProbabilityChart::new(
        "Probability of each gas bottle being the marked one",
        "observation",
        "probability",
        vec![
            Series::new(
                "gb-1",
                vec![
                    (0.0, 1.0),
                    (1.0, 0.6),
                    (2.0, 0.33),
                    (3.0, 0.2),
                    (4.0, 0.25),
                    (5.0, 0.0),
                ],
            ),
            Series::new(
                "gb-2",
                vec![(1.0, 0.2), (2.0, 0.33), (3.0, 0.4), (4.0, 0.0), (5.0, 0.0)],
            ),
            Series::new(
                "gb-3",
                vec![(1.0, 0.2), (2.0, 0.33), (3.0, 0.4), (4.0, 0.75), (5.0, 1.0)],
            ),
        ],
    )
}

fn map() -> MapView {
    let (cols, rows) = (40, 30);
    let mut cells = vec![vec![Cell::Free; cols]; rows];
    for (r, row) in cells.iter_mut().enumerate() {
        for (c, cell) in row.iter_mut().enumerate() {
            if r == 0
                || c == 0
                || r == rows - 1
                || c == cols - 1
                || (c == 20 && !(12..18).contains(&r))
            {
                *cell = Cell::Wall;
            } else if (3..6).contains(&r) && (4..10).contains(&c)
                || (22..26).contains(&r) && (30..37).contains(&c)
            {
                *cell = Cell::Furniture;
            }
        }
    }
    let obj = |id: &str, at, mark, role| MapObject {
        id: id.into(),
        at,
        radius: 0.15,
        mark,
        role,
    };
    let vp = |at, object: &str, checked| Viewpoint {
        at,
        object: object.into(),
        checked,
    };
    MapView {
        width_m: 8.0,
        height_m: 6.0,
        cell: 0.2,
        cells,
        sectors: vec![
            Label {
                name: "kitchen".into(),
                at: (2.0, 4.2),
            },
            Label {
                name: "lab".into(),
                at: (6.0, 3.0),
            },
        ],
        objects: vec![
            obj("gb-1", (2.5, 2.0), None, Role::Eliminated),
            obj("gb-2", (5.5, 4.5), None, Role::Eliminated),
            obj(
                "gb-3",
                (6.5, 1.5),
                Some(std::f32::consts::FRAC_PI_4),
                Role::Found,
            ),
            obj("cup-1", (1.2, 1.0), None, Role::Other),
            obj("gb-4", (3.2, 5.0), None, Role::Candidate),
        ],
        viewpoints: vec![
            vp((2.5, 3.0), "gb-1", true),
            vp((3.4, 2.0), "gb-1", false),
            vp((1.6, 2.0), "gb-1", false),
            vp((5.5, 3.6), "gb-2", true),
            vp((7.2, 2.2), "gb-3", true),
            vp((6.5, 0.6), "gb-3", false),
        ],
        path: vec![
            (1.0, 3.0),
            (2.5, 3.0),
            (4.0, 3.0),
            (5.5, 3.6),
            (6.5, 3.0),
            (7.2, 2.2),
        ],
        start: (1.0, 3.0),
        title: "Looking for a marked gas bottle".into(),
    }
}

fn bars() -> BarChart {
    BarChart {
        title: "Strategies compared".into(),
        y_label: "mean".into(),
        groups: vec![
            "observations".into(),
            "path length (m)".into(),
            "success rate".into(),
        ],
        series: vec![
            ("greedy".into(), vec![5.2, 12.4, 0.8]),
            ("random".into(), vec![7.9, 18.1, 0.65]),
            ("nearest".into(), vec![6.1, 9.7, 0.72]),
        ],
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "/tmp".into()));
    std::fs::write(dir.join("ferret-chart.png"), chart().png(800, 500)?)?;
    std::fs::write(dir.join("ferret-chart.svg"), chart().svg()?)?;
    std::fs::write(dir.join("ferret-map.png"), map().png(1000, 700)?)?;
    std::fs::write(dir.join("ferret-map.svg"), map().svg()?)?;
    std::fs::write(dir.join("ferret-bars.png"), bars().png(800, 500)?)?;
    std::fs::write(dir.join("ferret-chart-small.png"), chart().png(420, 280)?)?;
    println!(
        "wrote ferret-{{chart,map,bars}}.{{png,svg}}, ferret-chart-small.png to {}",
        dir.display()
    );
    Ok(())
}
