//! The incremental candidate index gives the same decisions as a scan of
//! every candidate: random percepts and reports, one engine with the
//! strategy's keys, one forced to scan (the keys hidden), the same seed.

use crate::common;

use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use common::domain;
use ferret_core::strategy::{self, CandidateView, Choice, Context, FeatureView, Pick, Stop, Ties};
use ferret_core::{
    Decision, Engine, EngineConfig, ObjectPercept, Observation, Observed, PathCosts, Percept,
    Place, Strategy, TieBreak, Vec2,
};
use proptest::prelude::*;

/// Delegates everything but the keys: the engine must scan.
struct Scan(Box<dyn Strategy>);

impl Strategy for Scan {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        self.0.score(choice)
    }
    fn name(&self) -> &str {
        self.0.name()
    }
    fn best_candidate(&mut self, c: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        self.0.best_candidate(c, ties)
    }
    fn best_feature(
        &mut self,
        c: &CandidateView<'_>,
        f: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        self.0.best_feature(c, f, ties)
    }
    fn best_sub_feature(
        &mut self,
        c: &CandidateView<'_>,
        p: &FeatureView<'_>,
        s: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        self.0.best_sub_feature(c, p, s, ties)
    }
    fn stop(&mut self, c: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        self.0.stop(c, ctx)
    }
}

const CLASSES: [&str; 3] = ["gas-bottle", "box", "cup"];
const SHAPES: [&str; 4] = ["gas-bottle", "box", "cup", "garbage-can"];
const SMELLS: [&str; 3] = ["ethanol", "garbage", "none"];

/// One step of a random episode.
#[derive(Clone, Debug)]
enum Step {
    /// Perceive a new object (class, optional position, optional shape).
    Object(usize, Option<(i8, i8)>, Option<usize>),
    /// Move the robot.
    Robot(i8, i8),
    /// Decide, and report the check with this answer (0: u; else a value).
    Decide(u8),
    /// The world's path costs from where the robot stands to every placed
    /// object and observation location: the straight line times this many
    /// quarters (below 4 they undercut it, as costs to the cell beside an
    /// object or in another unit may).
    Paths(u8),
}

fn step() -> impl Strategy2<Value = Step> {
    prop_oneof![
        (
            0..3usize,
            proptest::option::of((-9i8..9, -9i8..9)),
            proptest::option::of(0..4usize)
        )
            .prop_map(|(c, at, s)| Step::Object(c, at, s)),
        (-9i8..9, -9i8..9).prop_map(|(x, y)| Step::Robot(x, y)),
        (0u8..8).prop_map(Step::Decide),
        (0u8..8).prop_map(Step::Decide),
        (0u8..8).prop_map(Step::Decide),
    ]
}

use proptest::strategy::Strategy as Strategy2;

fn answer(check: &ferret_core::Check, a: u8) -> Percept {
    let args: Vec<&str> = check.args.iter().map(String::as_str).collect();
    let value = match (a, check.simple_feature.as_str()) {
        (0, _) => Observed::Undecided,
        (a, "shape") => Observed::Value(SHAPES[a as usize % 4].to_owned()),
        (a, "smell") => Observed::Value(SMELLS[a as usize % 3].to_owned()),
        (a, _) => Observed::bool(a % 2 == 0),
    };
    Observation::new(&check.simple_feature, &args, value).into()
}

/// Noisy sensors for the common domain's templates: readings stay soft,
/// candidates get set aside, the index must follow.
const SENSORS: &str = "
sensor look-for-mark { tpr: 0.85, fpr: 0.01 };
sensor shape-of { tpr: 0.9, fpr: 0.02 };
sensor smell-of { tpr: 0.9, fpr: 0.05, undecided: 0.1 };
";

/// The decisions of an engine with `strategy` on `steps`; `noisy` adds
/// the sensor models, two unvisited sectors and a unique target.
fn decisions(
    query: &str,
    strategy: Box<dyn Strategy>,
    mode: TieBreak,
    seed: u64,
    steps: &[Step],
    noisy: bool,
) -> Vec<String> {
    let d = if noisy {
        ferret_lang::Domain::parse(&format!("{}{SENSORS}", common::DOMAIN)).unwrap()
    } else {
        domain()
    };
    let q = d.query(query).unwrap().clone();
    let config = EngineConfig {
        tie_break: mode,
        record_trace: false,
        target: noisy.then_some(ferret_lang::model::TargetModel::Unique),
        ..EngineConfig::default()
    };
    let mut e: Engine = Engine::builder(d, q)
        .seed(seed)
        .config(config)
        .boxed_strategy(strategy)
        .build();
    let mut out = Vec::new();
    let mut objects = 0;
    let mut placed: Vec<(String, Vec2)> = Vec::new();
    if noisy {
        let sector = |name: &str, x: f32| Percept::Sector {
            name: name.into(),
            at: Vec2::new(x, 0.0),
        };
        e.perceive([sector("hall", 5.0), sector("lab", -5.0)])
            .unwrap();
    }
    for s in steps {
        match s {
            Step::Object(c, at, shape) => {
                objects += 1;
                let mut o = ObjectPercept::new(format!("o{objects}"), CLASSES[*c]);
                if let Some((x, y)) = at {
                    let at = Vec2::new(f32::from(*x), f32::from(*y));
                    o = o.at(at);
                    placed.push((format!("o{objects}"), at));
                }
                if let Some(s) = shape {
                    o = o.with("shape", SHAPES[*s]);
                }
                e.perceive([o.into()]).unwrap();
            }
            Step::Robot(x, y) => e
                .perceive([Percept::Robot {
                    at: Vec2::new(f32::from(*x), f32::from(*y)),
                }])
                .unwrap(),
            Step::Paths(quarters) => {
                let Some(robot) = e.robot() else { continue };
                let factor = f64::from(*quarters) / 4.0;
                let line = |at: Vec2| factor * f64::from(robot.distance(at));
                let mut to = Vec::new();
                for (id, at) in &placed {
                    to.push((Place::Object(id.clone()), line(*at)));
                    for (name, at) in e.viewpoints(id) {
                        if let Some(at) = at {
                            to.push((Place::Location(name), line(at)));
                        }
                    }
                }
                e.perceive([Percept::PathCosts(PathCosts { from: robot, to })])
                    .unwrap();
            }
            Step::Decide(a) => {
                let decision = e.next_decision();
                out.push(format!("{decision:?}"));
                match decision {
                    Decision::Check(c) => {
                        e.report(c.action, [answer(&c, *a)]).unwrap();
                    }
                    Decision::Explore(x) => {
                        e.report(x.action, []).unwrap();
                    }
                    _ => {}
                }
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn the_index_decides_as_the_scan(
        steps in proptest::collection::vec(step(), 1..40),
        seed in 0u64..1000,
        first in any::<bool>(),
        q in 0..3usize,
    ) {
        let query = ["marked", "marked-gas-bottle", "ethanol-container"][q];
        let mode = if first { TieBreak::First } else { TieBreak::Random };
        for noisy in [false, true] {
            for name in ["paper", "paper-ordered", "ratio", "lookahead", "nearest", "blackwell"] {
                let s = || strategy::by_name(name).unwrap();
                let indexed = decisions(query, s(), mode, seed, &steps, noisy);
                let scanned = decisions(query, Box::new(Scan(s())), mode, seed, &steps, noisy);
                prop_assert_eq!(indexed, scanned, "{} on {} (noisy {})", name, query, noisy);
            }
        }
    }
}

/// Counts the scans: `best_candidate` calls.
struct Counting {
    keys: bool,
    scans: Arc<AtomicU32>,
}

impl Strategy for Counting {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        ferret_core::Probability.score(choice)
    }
    fn best_candidate(&mut self, c: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        self.scans.fetch_add(1, Ordering::Relaxed);
        ties.best(&c.iter().map(|c| c.probability()).collect::<Vec<_>>())
    }
    fn candidate_key(&mut self, c: &CandidateView<'_>) -> Option<f64> {
        self.keys.then(|| c.probability())
    }
}

#[test]
fn with_keys_no_decision_scans() {
    // Without keys every one of the 6 decisions scans once; with them none does.
    for (keys, scans_expected) in [(true, 0), (false, 6)] {
        let scans = Arc::new(AtomicU32::new(0));
        let d = domain();
        let q = d.query("marked").unwrap().clone();
        let strategy = Counting {
            keys,
            scans: scans.clone(),
        };
        let mut e = Engine::builder(d, q).strategy(strategy).build();
        let objects = (0..5).map(|i| ObjectPercept::new(format!("b{i}"), "box").into());
        e.perceive(objects).unwrap();
        for _ in 0..6 {
            let Decision::Check(c) = e.next_decision() else {
                panic!("a check")
            };
            e.report(c.action, [answer(&c, 1)]).unwrap();
        }
        assert_eq!(
            scans.load(Ordering::Relaxed),
            scans_expected,
            "keys: {keys}"
        );
    }
}

#[test]
fn every_strategy_is_seed_deterministic() {
    let steps: Vec<Step> = (0..6)
        .map(|i| Step::Object(i % 3, Some((i as i8, 1)), None))
        .chain([Step::Robot(0, 0)])
        .chain((0..20u8).map(|a| Step::Decide(a % 8)))
        .collect();
    for name in strategy::NAMES {
        for query in ["marked", "ethanol-container"] {
            let run = |seed| {
                let s = strategy::by_name(name).unwrap();
                decisions(query, s, TieBreak::Random, seed, &steps, false)
            };
            assert_eq!(run(7), run(7), "{name} on {query}");
        }
    }
}

/// With travel, `ratio` and `nearest` give bounds: on 1 000 placed objects
/// (enough for the engine's grid of cells; many at the same spot, so
/// scores tie) with the robot moving between decisions, the decisions
/// are the scan's, seed for seed and under both tie rules, and a decision
/// scores far fewer candidates than there are.
#[test]
fn with_bounds_the_decisions_are_the_scans_and_few_are_scored() {
    bounded_decisions_are_the_scans(false);
}

/// The same with the world's path costs, from a quarter of the straight
/// line to all of it: costs that undercut the line widen the bounds
/// (`PathTable::slack`) and the decisions stay the scan's.
#[test]
fn with_path_costs_below_the_line_the_bounds_still_decide_as_the_scan() {
    bounded_decisions_are_the_scans(true);
}

fn bounded_decisions_are_the_scans(paths: bool) {
    let mut x: u64 = 12345;
    let mut next = move |n: u64| {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 33) % n
    };
    let mut steps = vec![Step::Robot(0, 0)];
    for _ in 0..1000 {
        let at = (next(36) as i8 - 18, next(36) as i8 - 18);
        steps.push(Step::Object(next(3) as usize, Some(at), None));
    }
    for _ in 0..40 {
        if next(3) == 0 {
            steps.push(Step::Robot(next(36) as i8 - 18, next(36) as i8 - 18));
            if paths {
                // Costs from a third of the line to the line itself.
                steps.push(Step::Paths(1 + next(4) as u8));
            }
        }
        // Mostly "no" (odd answers), so that the search goes on.
        let answer = match next(20) {
            0 => 0,
            1 => 2,
            k => (2 * k + 1) as u8,
        };
        steps.push(Step::Decide(answer));
    }
    for name in ["ratio", "nearest"] {
        for mode in [TieBreak::First, TieBreak::Random] {
            for query in ["marked", "marked-gas-bottle"] {
                let sizes = Arc::new(std::sync::Mutex::new(Vec::new()));
                let s = || strategy::by_name(name).unwrap();
                let bounded = Box::new(Threshold(s(), None, sizes.clone()));
                let got = decisions(query, bounded, mode, 3, &steps, false);
                let scanned = decisions(query, Box::new(Scan(s())), mode, 3, &steps, false);
                assert_eq!(got, scanned, "{name} on {query} ({mode:?})");
                let sizes = sizes.lock().unwrap();
                let most = sizes.iter().map(|&(n, _)| n).max().unwrap_or(0);
                assert!(
                    !sizes.is_empty() && most < 300,
                    "{name} on {query}: scored at most {most} of ~1000 per call"
                );
            }
        }
    }
}

/// Delegates everything, bounds included, with its own threshold for them
/// (`None`: the strategy's), and records each `best_candidate` call's size
/// and whether it was bounded.
struct Threshold(
    Box<dyn Strategy>,
    Option<usize>,
    Arc<std::sync::Mutex<Vec<(usize, bool)>>>,
);

impl Strategy for Threshold {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        self.0.score(choice)
    }
    fn best_candidate(&mut self, c: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        let bounded = c.first().is_some_and(|v| v.context().bounded());
        self.2.lock().unwrap().push((c.len(), bounded));
        self.0.best_candidate(c, ties)
    }
    fn best_feature(
        &mut self,
        c: &CandidateView<'_>,
        f: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        self.0.best_feature(c, f, ties)
    }
    fn best_sub_feature(
        &mut self,
        c: &CandidateView<'_>,
        p: &FeatureView<'_>,
        s: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        self.0.best_sub_feature(c, p, s, ties)
    }
    fn candidate_key(&mut self, c: &CandidateView<'_>) -> Option<f64> {
        self.0.candidate_key(c)
    }
    fn candidate_bound(&mut self, c: &CandidateView<'_>) -> Option<strategy::TravelBound> {
        self.0.candidate_bound(c)
    }
    fn bound_from(&self) -> usize {
        self.1.unwrap_or_else(|| self.0.bound_from())
    }
}

/// `bound_from`: below it the engine scans every candidate (the calls see
/// them all, never bounded); from it on it uses the bounds (few, bounded).
/// The decisions are the scan's either way.
#[test]
fn bounds_are_used_from_the_strategys_threshold_on() {
    let mut steps = vec![Step::Robot(0, 0)];
    for k in 0..400i32 {
        let at = ((k % 37 - 18) as i8, (k / 37 * 3 - 15) as i8);
        steps.push(Step::Object(0, Some(at), None));
    }
    for k in 0..12u8 {
        steps.push(Step::Decide(2 * k + 1));
    }
    let scanned = decisions(
        "marked",
        Box::new(Scan(strategy::by_name("ratio").unwrap())),
        TieBreak::First,
        5,
        &steps,
        false,
    );
    for (from, bounded) in [(401, false), (1000, false), (300, true), (10, true)] {
        let calls = Arc::new(std::sync::Mutex::new(Vec::new()));
        let s = Threshold(
            strategy::by_name("ratio").unwrap(),
            Some(from),
            calls.clone(),
        );
        let got = decisions("marked", Box::new(s), TieBreak::First, 5, &steps, false);
        assert_eq!(got, scanned, "bound_from {from}");
        let calls = calls.lock().unwrap();
        assert!(!calls.is_empty());
        for &(size, b) in calls.iter() {
            assert_eq!(b, bounded, "bound_from {from}: bounded");
            if bounded {
                assert!(size < 100, "bound_from {from}: {size} scored");
            } else {
                assert!(size >= 390, "bound_from {from}: {size} of 400 seen");
            }
        }
    }
}

/// At scale (400 placed candidates, above its `bound_from` of 128)
/// `lookahead` takes `ratio`'s bounds and `ratio`'s choice among the
/// candidates they leave: its decisions are `ratio`'s, under both tie
/// rules, and the scan's.
#[test]
fn lookahead_at_scale_decides_as_ratio() {
    let mut steps = vec![Step::Robot(0, 0)];
    for k in 0..400i32 {
        let at = ((k % 37 - 18) as i8, (k / 37 * 3 - 15) as i8);
        steps.push(Step::Object((k % 3) as usize, Some(at), None));
    }
    for k in 0..16u8 {
        if k % 5 == 4 {
            steps.push(Step::Robot(k as i8 - 8, 3));
        }
        steps.push(Step::Decide(2 * k + 1));
    }
    for mode in [TieBreak::First, TieBreak::Random] {
        for query in ["marked", "marked-gas-bottle"] {
            let run = |name: &str| {
                let s = strategy::by_name(name).unwrap();
                decisions(query, s, mode, 9, &steps, false)
            };
            assert_eq!(run("lookahead"), run("ratio"), "{query} ({mode:?})");
        }
    }
}
