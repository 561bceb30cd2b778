//! Sector choice with where-priors: the expected find per metre,
//! P(s)·(1 − coverage(s)) / (distance + 1 m), best first. Every expected
//! sector below is worked by hand in the comments.

use crate::common;

use ferret_core::{Decision, Engine, Percept, TraceEvent, Vec2};
use ferret_lang::Domain;

/// The test domain (shape: four values, no prior: 1/4 each) with a
/// where-prior for the kitchen and queries asking for a cup, a box, a cup
/// or a box, and nothing of the shape.
fn domain(where_priors: &str) -> Domain {
    let src = format!(
        "{}\n{where_priors}
query cup = find(object(?x)):(and <shape(?x) = cup>, <marked(?x)>).
query box = find(object(?x)):(and <shape(?x) = box>, <marked(?x)>).
query cup-or-box = find(object(?x)):(and (or <shape(?x) = cup>, <shape(?x) = box>), <marked(?x)>).
",
        common::DOMAIN
    );
    Domain::parse(&src).unwrap_or_else(|e| panic!("{e:#?}"))
}

const KITCHEN: &str = "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };";

/// An engine for `query`, the robot at the origin, the kitchen at
/// `kitchen` metres (seen to `covered` in passing), and three sectors no
/// where-prior names at 2, 3 and 4 m.
fn engine(where_priors: &str, query: &str, kitchen: f32, covered: f64) -> Engine {
    let d = domain(where_priors);
    let q = d.query(query).expect("query").clone();
    let mut e = Engine::builder(d, q).seed(1).build();
    let sector = |name: &str, x: f32| Percept::Sector {
        name: name.into(),
        at: Vec2::new(x, 0.0),
    };
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        sector("hall", 2.0),
        sector("office", 3.0),
        sector("den", 4.0),
        sector("kitchen", kitchen),
        Percept::Coverage {
            sector: "kitchen".into(),
            coverage: covered,
        },
    ])
    .unwrap();
    e
}

fn first_sector(e: &mut Engine) -> String {
    match e.next_decision() {
        Decision::Explore(x) => x.sector,
        other => panic!("expected an exploration, got {other:?}"),
    }
}

/// (query, kitchen's distance, its coverage, the sector explored first).
#[test]
fn the_likelier_farther_sector_wins_only_when_the_ratio_says_so() {
    let cases = [
        // cup: kitchen .6, the three others share .4: .1333 each.
        // kitchen .6 / 9 = .0667 > hall .1333 / 3 = .0444.
        ("cup", 8.0, 0.0, "kitchen"),
        // Farther: .6 / 21 = .0286 < .0444.
        ("cup", 20.0, 0.0, "hall"),
        // Half seen already: .6 · .5 / 9 = .0333 < .0444.
        ("cup", 8.0, 0.5, "hall"),
        // box: kitchen .2 (otherwise), the others .8 / 3 = .2667 each:
        // .2 / 9 = .0222 < hall .2667 / 3 = .0889.
        ("box", 8.0, 0.0, "hall"),
        // Next door: .2 / 1.5 = .1333 > .0889.
        ("box", 0.5, 0.0, "kitchen"),
        // cup or box, the larger of each: kitchen .6, the others
        // max(.1333, .2667): .6 / 9 = .0667 < .2667 / 3 = .0889.
        ("cup-or-box", 8.0, 0.0, "hall"),
        ("cup-or-box", 5.0, 0.0, "kitchen"), // .6 / 6 = .1 > .0889
        // The shape not asked: marginal .25 · .6 + .75 · .2 = .3, the
        // others .7 / 3 = .2333: .3 / 9 = .0333 < .2333 / 3 = .0778.
        ("marked", 8.0, 0.0, "hall"),
        ("marked", 2.5, 0.0, "kitchen"), // .3 / 3.5 = .0857 > .0778
        // ethanol-container asks cup or garbage-can through `container`:
        // as cup-or-box (garbage-can is `otherwise` too).
        ("ethanol-container", 8.0, 0.0, "hall"),
        ("ethanol-container", 5.0, 0.0, "kitchen"),
    ];
    for (query, at, covered, want) in cases {
        let mut e = engine(KITCHEN, query, at, covered);
        assert_eq!(
            first_sector(&mut e),
            want,
            "{query}, kitchen at {at} m, {covered} seen"
        );
    }
}

/// Without a where-prior the same layouts are explored nearest first.
#[test]
fn without_where_priors_the_nearest_sector_is_first() {
    for (at, want) in [(8.0, "hall"), (1.0, "kitchen")] {
        let mut e = engine("", "cup", at, 0.0);
        assert_eq!(first_sector(&mut e), want);
    }
}

/// The trace says why: the probability, the distance, what was seen.
#[test]
fn the_reason_gives_the_probability_and_the_distance() {
    let mut e = engine(KITCHEN, "cup", 8.0, 0.0);
    first_sector(&mut e);
    let reason = e
        .trace()
        .iter()
        .rev()
        .find_map(|t| match t {
            TraceEvent::Decided { reason, .. } => Some(reason.clone()),
            _ => None,
        })
        .unwrap();
    assert!(
        reason.contains("kitchen, the likeliest find per metre: P = 0.60, 8.0 m, 0 % seen"),
        "{reason}"
    );
    assert!(reason.contains("best of 4"), "{reason}");
}

/// A sector the where-priors leave nothing to is still explored, last (the
/// priors may be wrong); equal scores go to the nearest. Every sector is
/// reported covered: the order is the order of the scores.
#[test]
fn every_sector_is_explored_in_the_end() {
    // kitchen 1, the others 0: kitchen first, then by distance.
    let mut e = engine("prior in-sector(?x, kitchen) : 1;", "cup", 8.0, 0.0);
    let mut order = Vec::new();
    while let Decision::Explore(x) = e.next_decision() {
        order.push(x.sector.clone());
        e.report(x.action, [Percept::Robot { at: Vec2::ZERO }])
            .unwrap();
    }
    assert_eq!(order, ["kitchen", "hall", "office", "den"]);
}

/// An engine for the `cup` query over `n` sectors `s0`, `s1`, ... on a line
/// (and one no where-prior names, `far`), with the where-priors `priors`.
fn line_of_sectors(priors: &str, n: usize) -> Engine {
    let d = domain(priors);
    let q = d.query("cup").expect("query").clone();
    let mut e = Engine::builder(d, q).seed(1).build();
    let mut percepts = vec![Percept::Robot { at: Vec2::ZERO }];
    for i in 0..n {
        percepts.push(Percept::Sector {
            name: format!("s{i}"),
            at: Vec2::new(1.0 + i as f32, 0.0),
        });
    }
    percepts.push(Percept::Sector {
        name: "far".into(),
        at: Vec2::new(100.0, 0.0),
    });
    e.perceive(percepts).unwrap();
    e
}

/// Explores until the search ends, each exploration reported without
/// coverage; the sectors in the order explored.
fn explore_to_the_end(e: &mut Engine) -> Vec<String> {
    let mut order = Vec::new();
    while let Decision::Explore(x) = e.next_decision() {
        order.push(x.sector.clone());
        e.report(x.action, []).unwrap();
        assert!(order.len() <= 10_000, "the search does not end");
    }
    order
}

/// What the checker accepts the engine runs: the most where-priors the
/// checker takes, summing to 1 up to its rounding tolerance (the sector no
/// where-prior names gets nothing, and is explored last all the same).
#[test]
fn the_most_where_priors_the_checker_accepts_run() {
    let n = ferret_lang::MAX_WHERE_PRIORS;
    let priors: String = (0..n)
        .map(|i| format!("prior in-sector(?x, s{i}) : 0.001;\n"))
        .collect();
    let mut e = line_of_sectors(&priors, 40);
    let order = explore_to_the_end(&mut e);
    // Equal P: nearest first, then `far`, the unnamed one.
    let mut want: Vec<String> = (0..40).map(|i| format!("s{i}")).collect();
    want.push("far".into());
    assert_eq!(order, want);
}

proptest::proptest! {
    /// Whatever where-priors the checker accepts, the engine explores every
    /// perceived sector exactly once (reports without coverage) and ends.
    #[test]
    fn accepted_where_priors_explore_every_sector_once(
        ps in proptest::collection::vec((0u32..=100, 0u32..=100), 0..6),
    ) {
        let total: u32 = ps.iter().map(|(a, b)| a.max(b)).sum();
        let scale = f64::from(total.max(100));
        let priors: String = ps
            .iter()
            .enumerate()
            .map(|(i, (cup, other))| {
                format!(
                    "prior in-sector(?x, s{i}) given shape(?x) {{ cup: {}, otherwise: {} }};\n",
                    f64::from(*cup) / scale,
                    f64::from(*other) / scale
                )
            })
            .collect();
        let mut e = line_of_sectors(&priors, 6);
        let mut order = explore_to_the_end(&mut e);
        order.sort();
        let mut want: Vec<String> = (0..6).map(|i| format!("s{i}")).collect();
        want.push("far".into());
        want.sort();
        proptest::prop_assert_eq!(order, want);
    }
}
