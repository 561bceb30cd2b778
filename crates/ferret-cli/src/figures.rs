//! The figures of an episode: each candidate's probability against the
//! observation number (the paper's Figure 3, right) and a map of the run.

use std::collections::BTreeMap;

use ferret_core::trace::DecisionRecord;
use ferret_core::{TraceEvent, Truth};
use ferret_plot::{Cell, Label, MapObject, MapView, ProbabilityChart, Role, Series, Viewpoint};
use ferret_sim::map::Cell as SimCell;
use ferret_sim::{EpisodeReport, Scenario};

/// P(c) of every candidate at every decision, by observation number.
pub fn probability_chart(scenario: &Scenario, report: &EpisodeReport) -> ProbabilityChart {
    let mut series: Vec<Series> = Vec::new();
    for event in report.trace() {
        let TraceEvent::Decided {
            observation,
            candidates,
            ..
        } = event
        else {
            continue;
        };
        for c in candidates {
            let point = (f64::from(*observation), c.p);
            match series.iter_mut().find(|s| s.name == c.object) {
                // One point per observation number: the latest wins.
                Some(s) if s.points.last().is_some_and(|p| p.0 == point.0) => {
                    if let Some(last) = s.points.last_mut() {
                        *last = point;
                    }
                }
                Some(s) => s.points.push(point),
                None => series.push(Series {
                    name: c.object.clone(),
                    points: vec![point],
                }),
            }
        }
    }
    let empty = series.is_empty();
    let chart = ProbabilityChart::new(
        format!("{}: P(c) of each candidate", scenario.name()),
        "observation".to_owned(),
        "P(c)".to_owned(),
        series,
    );
    if empty {
        chart.with_note(NO_CANDIDATE)
    } else {
        chart
    }
}

/// What the chart of a run in which no candidate was perceived says.
pub const NO_CANDIDATE: &str = "no candidate was perceived";

/// The map: obstacles, sectors, objects by their fate, observation
/// locations (filled when checked), the robot's path.
pub fn map_view(scenario: &Scenario, report: &EpisodeReport) -> MapView {
    let grid = scenario.map();
    let cells = (0..grid.height())
        .rev()
        .map(|y| {
            (0..grid.width())
                .map(|x| match grid.get(x, y) {
                    Some(SimCell::Wall) => Cell::Wall,
                    Some(SimCell::Furniture) => Cell::Furniture,
                    _ => Cell::Free,
                })
                .collect()
        })
        .collect();
    let fate = fates(report);
    let found = report.outcome.answer();
    let objects = scenario
        .objects()
        .iter()
        .map(|o| MapObject {
            id: o.id.clone(),
            at: (o.at.x, o.at.y),
            radius: o.radius,
            mark: o.mark,
            role: if found == Some(o.id.as_str()) {
                Role::Found
            } else {
                match fate.get(o.id.as_str()) {
                    Some(Truth::False) => Role::Eliminated,
                    Some(_) => Role::Candidate,
                    None => Role::Other,
                }
            },
        })
        .collect();
    let checked = checked_locations(report);
    let viewpoints = report
        .viewpoints
        .iter()
        .flat_map(|(object, vs)| {
            vs.iter().filter_map(|(name, at)| {
                at.map(|at| Viewpoint {
                    at: (at.x, at.y),
                    object: object.clone(),
                    checked: checked.contains(name.as_str()),
                })
            })
        })
        .collect();
    let size = grid.size();
    let start = scenario.robot().start;
    MapView {
        width_m: size.x,
        height_m: size.y,
        cell: grid.cell_size(),
        cells,
        sectors: scenario
            .sectors()
            .iter()
            .map(|s| Label {
                name: s.name.clone(),
                at: (s.at.x, s.at.y),
            })
            .collect(),
        objects,
        viewpoints,
        path: report.trajectory.iter().map(|p| (p.x, p.y)).collect(),
        start: (start.x, start.y),
        title: format!("{} (seed {})", scenario.name(), report.seed),
    }
}

/// The last known truth of every candidate.
fn fates(report: &EpisodeReport) -> BTreeMap<&str, Truth> {
    let mut fate = BTreeMap::new();
    for event in report.trace() {
        match event {
            TraceEvent::Decided { candidates, .. } => {
                for c in candidates {
                    fate.insert(c.object.as_str(), c.truth);
                }
            }
            TraceEvent::Checked {
                candidate, truth, ..
            } => {
                fate.insert(candidate.as_str(), *truth);
            }
            _ => {}
        }
    }
    fate
}

/// The location arguments of every check decided.
fn checked_locations(report: &EpisodeReport) -> std::collections::BTreeSet<&str> {
    report
        .trace()
        .filter_map(|event| match event {
            TraceEvent::Decided {
                decision: DecisionRecord::Check { args, .. },
                ..
            } => Some(args),
            _ => None,
        })
        .flat_map(|args| args.iter().skip(1).map(String::as_str))
        .collect()
}
