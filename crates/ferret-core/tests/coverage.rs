//! Coverage exploration in the engine (geometry-free): an exploration
//! reports the fraction of the sector seen, a sector is done when covered
//! to `explore_coverage`, explored `max_sector_visits` times, or when an
//! exploration saw nothing new; a partly covered one may be explored again.

use crate::common;

use common::{engine, engine_with};
use ferret_core::{
    Decision, EngineConfig, EngineErrorKind, FailedKind, ObjectPercept, Observation, Observed,
    Percept, TraceEvent, Vec2,
};

fn sector(name: &str, x: f32) -> Percept {
    Percept::Sector {
        name: name.into(),
        at: Vec2::new(x, 0.0),
    }
}

fn coverage(sector: &str, coverage: f64) -> Percept {
    Percept::Coverage {
        sector: sector.into(),
        coverage,
    }
}

/// Explores until the search ends, the robot standing at each sector's
/// point after exploring it, reporting the `k`-th exploration with
/// `reports[k]` (`None`: no coverage percept). Returns the sectors
/// explored, each with the coverage and visits its `Explore` carried, and
/// the final decision.
fn explore_all(
    config: EngineConfig,
    reports: &[Option<f64>],
) -> (Vec<(String, f64, u32)>, Decision) {
    let mut e = engine_with("marked-gas-bottle", 0, config);
    // The near sector at 2 m, the far one at 10 m.
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        sector("far", 10.0),
        sector("near", 2.0),
    ])
    .unwrap();
    let mut explored = Vec::new();
    for k in 0..100 {
        let x = match e.next_decision() {
            Decision::Explore(x) => x,
            end => return (explored, end),
        };
        explored.push((x.sector.clone(), x.coverage, x.visits));
        let mut percepts = vec![Percept::Robot { at: x.at }];
        if let Some(Some(c)) = reports.get(k) {
            percepts.push(coverage(&x.sector, *c));
        }
        e.report(x.action, percepts).unwrap();
    }
    panic!("the search did not end")
}

fn names(explored: &[(String, f64, u32)]) -> Vec<&str> {
    explored.iter().map(|(s, _, _)| s.as_str()).collect()
}

/// Which sectors are explored, in order, for the coverage each exploration
/// reports (default `explore_coverage` .95, `max_sector_visits` 8).
#[test]
fn a_partly_covered_sector_is_explored_again_and_a_covered_one_is_not() {
    let cases: &[(&[Option<f64>], &[&str])] = &[
        // No coverage reported: each sector once, nearest first (the paper).
        (&[], &["near", "far"]),
        // Fully covered at once: the same.
        (&[Some(1.0), Some(1.0)], &["near", "far"]),
        // Exactly the threshold counts as covered.
        (&[Some(0.95), None], &["near", "far"]),
        // Half seen: back to it (it is nearest: the robot stands at it);
        // then covered.
        (&[Some(0.5), Some(0.97), None], &["near", "near", "far"]),
        // Half seen, then a report without coverage ends it.
        (&[Some(0.5), None, None], &["near", "near", "far"]),
        // A return that sees nothing new ends the sector: what the robot
        // could not see, another visit would not see either.
        (&[Some(0.5), Some(0.5), None], &["near", "near", "far"]),
        (&[Some(0.0), None], &["near", "far"]),
        (&[Some(0.5), Some(0.4), None], &["near", "near", "far"]),
        // The far sector is partly covered too.
        (
            &[None, Some(0.2), Some(0.6), Some(0.99)],
            &["near", "far", "far", "far"],
        ),
    ];
    for (reports, want) in cases {
        let (explored, end) = explore_all(EngineConfig::default(), reports);
        assert_eq!(names(&explored), *want, "{reports:?}");
        assert!(
            matches!(&end, Decision::Failed(f) if f.kind == FailedKind::NoCandidate),
            "{reports:?}"
        );
    }
}

/// `Explore` says what was seen before: the coverage reported so far (0
/// before the first visit) and how many explorations were reported.
#[test]
fn an_exploration_carries_the_coverage_and_visits_so_far() {
    let (explored, _) = explore_all(EngineConfig::default(), &[Some(0.25), Some(0.5), None]);
    let want = [
        ("near".to_owned(), 0.0, 0),
        ("near".to_owned(), 0.25, 1),
        ("near".to_owned(), 0.5, 2),
        ("far".to_owned(), 0.0, 0),
    ];
    assert_eq!(explored, want);
}

/// A sector that never reaches `explore_coverage` is done after
/// `max_sector_visits` explorations: the search ends.
#[test]
fn max_sector_visits_bounds_the_explorations_of_a_sector() {
    for visits in [1, 2, 5] {
        let config = EngineConfig {
            max_sector_visits: visits,
            ..EngineConfig::default()
        };
        // Each exploration sees a little more: 1 %, 2 %, ...
        let reports: Vec<Option<f64>> = (1..50).map(|k| Some(f64::from(k) / 100.0)).collect();
        let (explored, end) = explore_all(config, &reports);
        let mut want = vec!["near"; visits as usize];
        want.extend(vec!["far"; visits as usize]);
        assert_eq!(names(&explored), want, "max {visits}");
        assert!(matches!(&end, Decision::Failed(f) if f.kind == FailedKind::NoCandidate));
    }
}

/// A lower `explore_coverage` accepts less.
#[test]
fn explore_coverage_sets_what_counts_as_covered() {
    let config = EngineConfig {
        explore_coverage: 0.4,
        ..EngineConfig::default()
    };
    let (explored, _) = explore_all(config, &[Some(0.3), Some(0.4), Some(0.39), Some(0.41)]);
    assert_eq!(names(&explored), ["near", "near", "far", "far"]);
}

/// Coverage reported outside an exploration (seen while driving) counts
/// too: a sector covered in passing is never explored.
#[test]
fn coverage_perceived_in_passing_counts() {
    let mut e = engine("marked-gas-bottle", 0);
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        sector("far", 10.0),
        sector("near", 2.0),
        coverage("near", 0.96),
    ])
    .unwrap();
    let Decision::Explore(x) = e.next_decision() else {
        panic!("expected an exploration")
    };
    assert_eq!((x.sector.as_str(), x.coverage, x.visits), ("far", 0.0, 0));
}

/// The trace's `Explored` event carries the coverage: as reported, else 1.
#[test]
fn the_trace_records_the_coverage_reached() {
    let mut e = engine("marked-gas-bottle", 0);
    e.perceive([Percept::Robot { at: Vec2::ZERO }, sector("near", 2.0)])
        .unwrap();
    for report in [Some(0.5), None] {
        let Decision::Explore(x) = e.next_decision() else {
            panic!("expected an exploration")
        };
        let percepts: Vec<Percept> = report.map(|c| coverage("near", c)).into_iter().collect();
        e.report(x.action, percepts).unwrap();
    }
    let seen: Vec<f64> = e
        .trace()
        .iter()
        .filter_map(|t| match t {
            TraceEvent::Explored { coverage, .. } => Some(*coverage),
            _ => None,
        })
        .collect();
    assert_eq!(seen, [0.5, 1.0]);
    let line = e
        .trace()
        .iter()
        .find(|t| matches!(t, TraceEvent::Explored { .. }))
        .unwrap()
        .to_json_line();
    assert!(line.contains(r#""sector":"near""#), "{line}");
    assert!(line.contains(r#""coverage":0.5"#), "{line}");
}

/// Soft elimination waits for a sector not done: a candidate read
/// negative everywhere waits while the only sector is partly covered, and
/// comes back once it is covered.
#[test]
fn a_set_aside_candidate_waits_for_a_partly_covered_sector() {
    // The test domain's mark detector with the paper's noise, so that a
    // reading can set the candidate aside.
    let src = format!(
        "{}\nsensor look-for-mark {{ tpr: 0.85, fpr: 0.002 }};\n",
        common::DOMAIN.replace("query marked =", "query marked-q =")
    );
    let d = ferret_lang::Domain::parse(&src).expect("domain checks");
    let q = d.query("marked-q").unwrap().clone();
    let mut e = ferret_core::Engine::builder(d, q).seed(1).build();
    e.perceive([
        sector("hall", 5.0),
        ObjectPercept::new("gb", "gas-bottle").at(Vec2::ZERO).into(),
    ])
    .unwrap();
    for _ in 0..3 {
        let Decision::Check(c) = e.next_decision() else {
            panic!("expected a check")
        };
        let read = Observation::new(
            "observed-mark",
            &[&c.args[0], &c.args[1]],
            Observed::bool(false),
        );
        e.report(c.action, [read.into()]).unwrap();
    }
    for (report, sector_next) in [(0.5, true), (0.99, false)] {
        let d = e.next_decision();
        let Decision::Explore(x) = d else {
            panic!("expected an exploration, got {d:?}")
        };
        assert_eq!(x.sector, "hall");
        e.report(x.action, [coverage("hall", report)]).unwrap();
        let next = e.next_decision();
        assert_eq!(
            matches!(next, Decision::Explore(_)),
            sector_next,
            "{next:?}"
        );
    }
    assert!(matches!(e.next_decision(), Decision::Check(c) if c.candidate == "gb"));
}

/// Both new settings are validated when the engine is built.
#[test]
fn coverage_settings_are_checked() {
    let d = EngineConfig::default;
    let bad = [
        (
            "explore_coverage",
            EngineConfig {
                explore_coverage: 0.0,
                ..d()
            },
        ),
        (
            "explore_coverage",
            EngineConfig {
                explore_coverage: 1.5,
                ..d()
            },
        ),
        (
            "explore_coverage",
            EngineConfig {
                explore_coverage: f64::NAN,
                ..d()
            },
        ),
        (
            "max_sector_visits",
            EngineConfig {
                max_sector_visits: 0,
                ..d()
            },
        ),
    ];
    for (field, config) in bad {
        assert_eq!(config.problem().map(|p| p.field), Some(field), "{config:?}");
        let domain = common::domain();
        let q = domain.query("marked").unwrap().clone();
        let Err(err) = ferret_core::Engine::builder(domain, q)
            .config(config.clone())
            .try_build()
        else {
            panic!("{config:?} accepted")
        };
        assert_eq!(err.kind(), EngineErrorKind::InvalidConfig);
        assert!(err.to_string().starts_with(&format!("{field} = ")), "{err}");
    }
    let fine = EngineConfig {
        explore_coverage: 1.0,
        max_sector_visits: 1,
        ..d()
    };
    assert_eq!(fine.problem(), None);
}
