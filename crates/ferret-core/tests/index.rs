//! The incremental candidate index gives the same decisions as a scan of
//! every candidate: random percepts and reports, one engine with the
//! strategy's keys, one forced to scan (the keys hidden), the same seed.

mod common;

use common::domain;
use ferret_core::strategy::{self, CandidateView, Choice, Context, FeatureView, Pick, Stop, Ties};
use ferret_core::{
    Decision, Engine, EngineConfig, ObjectPercept, Observation, Observed, Percept, Strategy,
    TieBreak, Vec2,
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

/// The decisions of an engine with `strategy` on `steps`.
fn decisions(
    query: &str,
    strategy: Box<dyn Strategy>,
    mode: TieBreak,
    seed: u64,
    steps: &[Step],
) -> Vec<String> {
    let d = domain();
    let q = d.query(query).unwrap().clone();
    let config = EngineConfig {
        tie_break: mode,
        record_trace: false,
        ..EngineConfig::default()
    };
    let mut e: Engine = Engine::builder(d, q)
        .seed(seed)
        .config(config)
        .boxed_strategy(strategy)
        .build();
    let mut out = Vec::new();
    let mut objects = 0;
    for s in steps {
        match s {
            Step::Object(c, at, shape) => {
                objects += 1;
                let mut o = ObjectPercept::new(format!("o{objects}"), CLASSES[*c]);
                if let Some((x, y)) = at {
                    o = o.at(Vec2::new(f32::from(*x), f32::from(*y)));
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
        for name in ["paper", "paper-ordered", "ratio", "nearest"] {
            let s = || strategy::by_name(name).unwrap();
            let indexed = decisions(query, s(), mode, seed, &steps);
            let scanned = decisions(query, Box::new(Scan(s())), mode, seed, &steps);
            prop_assert_eq!(indexed, scanned, "{} on {}", name, query);
        }
    }
}
