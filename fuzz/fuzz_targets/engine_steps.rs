//! The engine's step API on the paper domain, driven by an `Arbitrary`
//! sequence of calls: percepts (robot, sectors, coverage, path costs, objects,
//! observations, beliefs; known names and raw ones, finite and non-finite
//! numbers), `next_decision`, and reports under the pending action id, a
//! nearby one or any, with arbitrary answers. Then the search is driven to
//! its end.
//!
//! Invariants: nothing panics; a refused call leaves the state unchanged
//! (candidates, pending decision, trace, counters, robot); every
//! probability stays in [0, 1]; asking twice gives the same decision; the
//! decision loop ends within the bound that `max_readings`,
//! `max_undecided` and `max_sector_visits` put on it.
#![no_main]

use std::collections::BTreeSet;
use std::sync::{Arc, OnceLock};

use arbitrary::Arbitrary;
use ferret_core::{
    ActionId, CheckMode, Engine, EngineConfig, ObjectPercept, Observation, Observed, Percept,
    Place, Vec2, strategy,
};
use ferret_fuzz::{Tally, drive};
use ferret_lang::Domain;
use ferret_lang::model::TargetModel;
use libfuzzer_sys::fuzz_target;

static TALLY: Tally = Tally::new("engine_steps", "made a candidate");

const FEATURES: &[&str] = &[
    "shape",
    "observed-mark",
    "smell",
    "empty",
    "content",
    "marked",
    "container",
];
const VALUES: &[&str] = &[
    "true",
    "false",
    "gas-bottle",
    "box",
    "cup",
    "garbage-can",
    "bottle",
    "ethanol",
    "garbage",
    "none",
    "tea",
    "coffee",
    "water",
];
/// Observation locations per object at most (ours or the engine's).
const MAX_VIEWPOINTS: usize = 6;
/// Simple features of one object in the paper domain, observed marks aside.
const OBJECT_FACTS: usize = 4;

#[derive(Arbitrary, Debug)]
struct Input {
    query: u8,
    bayes: bool,
    unique: Option<bool>,
    /// Sensor adaptation's weight of the declared rates (0: off).
    adapt: u8,
    strategy: u8,
    seed: u64,
    ops: Vec<Op>,
    answers: Vec<Val>,
}

#[derive(Arbitrary, Debug)]
enum Op {
    Perceive(Vec<P>),
    Next,
    Report {
        action: Act,
        percepts: Vec<P>,
        answer: Option<Val>,
    },
}

#[derive(Arbitrary, Debug)]
enum Act {
    Pending,
    Near(i8),
    Raw(u32),
}

#[derive(Arbitrary, Debug)]
enum P {
    Robot(Pt),
    Sector(Name, Pt),
    Coverage(Name, f64),
    PathCosts(Pt, Vec<(u8, Name, f64)>),
    Legs(Vec<((u8, Name), (u8, Name), f64)>),
    Object {
        id: Name,
        class: u8,
        at: Option<Pt>,
        properties: Vec<(u8, Val)>,
        viewpoints: Option<Vec<Pt>>,
    },
    Observation {
        feature: u8,
        object: Name,
        location: Option<u8>,
        value: Val,
    },
    Belief {
        feature: u8,
        object: Name,
        location: Option<u8>,
        value: Val,
        p: f64,
    },
}

#[derive(Arbitrary, Debug)]
enum Pt {
    Small(i8, i8),
    Raw(f32, f32),
}

#[derive(Arbitrary, Debug)]
enum Name {
    Known(u8),
    Raw(String),
}

#[derive(Arbitrary, Debug)]
enum Val {
    Known(u8),
    Undecided,
    Raw(String),
}

impl Pt {
    fn vec(&self) -> Vec2 {
        match *self {
            Pt::Small(x, y) => Vec2::new(f32::from(x) / 4.0, f32::from(y) / 4.0),
            Pt::Raw(x, y) => Vec2::new(x, y),
        }
    }
}

impl Name {
    /// An object id (`o-0` .. `o-5`) or a sector name (`s0` .. `s2`).
    fn text(&self, prefix: &str, n: u8) -> String {
        match self {
            Name::Known(k) => format!("{prefix}{}", k % n),
            Name::Raw(s) => s.clone(),
        }
    }
}

impl Val {
    fn observed(&self) -> Observed {
        match self {
            Val::Known(k) => Observed::Value(VALUES[usize::from(*k) % VALUES.len()].to_owned()),
            Val::Undecided => Observed::Undecided,
            Val::Raw(s) => Observed::Value(s.clone()),
        }
    }

    fn text(&self) -> String {
        match self.observed() {
            Observed::Value(v) => v,
            Observed::Undecided => "u".to_owned(),
        }
    }
}

fn args(object: &Name, location: Option<u8>) -> Vec<String> {
    let id = object.text("o-", 6);
    let mut args = vec![id.clone()];
    if let Some(l) = location {
        args.push(format!("{id}/l{}", l % 8));
    }
    args
}

fn percept(p: &P) -> Percept {
    match p {
        P::Robot(at) => Percept::Robot { at: at.vec() },
        P::Sector(name, at) => Percept::Sector {
            name: name.text("s", 3),
            at: at.vec(),
        },
        P::Coverage(name, coverage) => Percept::Coverage {
            sector: name.text("s", 3),
            coverage: *coverage,
        },
        P::PathCosts(from, to) => {
            let mut costs = ferret_core::PathCosts::new(from.vec());
            for (what, name, cost) in to {
                costs = match what % 3 {
                    0 => costs.location(format!("{}/l{}", name.text("o-", 6), what % 8), *cost),
                    1 => costs.object(name.text("o-", 6), *cost),
                    _ => costs.sector(name.text("s", 3), *cost),
                };
            }
            costs.into()
        }
        P::Legs(legs) => {
            let place = |(what, name): &(u8, Name)| match what % 3 {
                0 => Place::Location(format!("{}/l{}", name.text("o-", 6), what % 8)),
                1 => Place::Object(name.text("o-", 6)),
                _ => Place::Sector(name.text("s", 3)),
            };
            let mut costs = ferret_core::PlaceCosts::new();
            for (from, to, cost) in legs {
                costs = costs.leg(place(from), place(to), *cost);
            }
            costs.into()
        }
        P::Object {
            id,
            class,
            at,
            properties,
            viewpoints,
        } => {
            let classes = ["gas-bottle", "box", "cup", "garbage-can", "thing"];
            let mut o = ObjectPercept::new(id.text("o-", 6), classes[usize::from(*class) % 5]);
            o.at = at.as_ref().map(Pt::vec);
            o.properties = properties
                .iter()
                .take(4)
                .map(|(f, v)| {
                    (
                        FEATURES[usize::from(*f) % FEATURES.len()].to_owned(),
                        v.text(),
                    )
                })
                .collect();
            o.viewpoints = viewpoints
                .as_ref()
                .map(|v| v.iter().take(MAX_VIEWPOINTS).map(Pt::vec).collect());
            o.into()
        }
        P::Observation {
            feature,
            object,
            location,
            value,
        } => Percept::Observation(Observation {
            feature: FEATURES[usize::from(*feature) % FEATURES.len()].to_owned(),
            args: args(object, *location),
            value: value.observed(),
        }),
        P::Belief {
            feature,
            object,
            location,
            value,
            p,
        } => Percept::Belief {
            feature: FEATURES[usize::from(*feature) % FEATURES.len()].to_owned(),
            args: args(object, *location),
            value: value.text(),
            p: *p,
        },
    }
}

/// What a refused call must leave as it was.
fn snapshot(e: &Engine) -> String {
    let candidates: Vec<_> = e.candidates().collect();
    let viewpoints: Vec<_> = (0..6).map(|k| e.viewpoints(&format!("o-{k}"))).collect();
    format!(
        "{candidates:?}|{:?}|{}|{}|{}|{:?}|{viewpoints:?}",
        e.pending(),
        e.trace().len(),
        e.observations(),
        e.evaluations(),
        e.robot()
    )
}

fn check_probabilities(e: &Engine) {
    for c in e.candidates() {
        for p in [c.target_share, c.p_match] {
            assert!((0.0..=1.0).contains(&p), "{} has P = {p}", c.object);
        }
    }
}

fn paper() -> Arc<Domain> {
    static DOMAIN: OnceLock<Arc<Domain>> = OnceLock::new();
    DOMAIN
        .get_or_init(|| Arc::new(Domain::parse(ferret_sim::PAPER_DOMAIN).expect("paper domain")))
        .clone()
}

fuzz_target!(|input: Input| {
    let domain = paper();
    let query = domain.queries()[usize::from(input.query) % domain.queries().len()].clone();
    let config = EngineConfig {
        check_mode: if input.bayes {
            CheckMode::Bayes
        } else {
            CheckMode::Perfect
        },
        target: input.unique.map(|u| {
            if u {
                TargetModel::Unique
            } else {
                TargetModel::Independent
            }
        }),
        adapt_sensors: f64::from(input.adapt),
        ..EngineConfig::default()
    };
    let name = strategy::NAMES[usize::from(input.strategy) % strategy::NAMES.len()];
    let mut engine = Engine::builder(domain, query)
        .seed(input.seed)
        .config(config.clone())
        .boxed_strategy(strategy::by_name(name).expect("a listed strategy"))
        .build();
    let mut sectors = BTreeSet::new();
    for op in input.ops.iter().take(64) {
        match op {
            Op::Next => {
                let d = engine.next_decision();
                assert_eq!(d, engine.next_decision(), "asking twice, same decision");
            }
            Op::Perceive(ps) | Op::Report { percepts: ps, .. } => {
                let mut percepts: Vec<Percept> = ps.iter().take(8).map(percept).collect();
                let before = snapshot(&engine);
                let result = match op {
                    Op::Report { action, answer, .. } => {
                        let pending = engine.pending().and_then(|d| d.action());
                        let action = match (action, pending) {
                            (Act::Pending, Some(a)) => a,
                            (Act::Near(k), Some(a)) => {
                                ActionId(a.0.wrapping_add_signed(i32::from(*k)))
                            }
                            (Act::Raw(a), _) => ActionId(*a),
                            (Act::Pending | Act::Near(_), None) => ActionId(0),
                        };
                        if let (Some(v), Some(ferret_core::Decision::Check(c))) =
                            (answer, engine.pending())
                        {
                            percepts.push(c.answer(v.observed()));
                        }
                        engine.report(action, percepts.clone()).map(|_| ())
                    }
                    _ => engine.perceive(percepts.clone()),
                };
                match result {
                    Ok(()) => {
                        for p in &percepts {
                            if let Percept::Sector { name, .. } = p {
                                sectors.insert(name.clone());
                            }
                        }
                    }
                    Err(e) => {
                        let _ = e.to_string();
                        assert_eq!(before, snapshot(&engine), "refused ({e}) yet changed");
                    }
                }
            }
        }
        check_probabilities(&engine);
    }
    TALLY.count(engine.candidates().len() > 0);
    let answers: Vec<Observed> = input.answers.iter().take(16).map(Val::observed).collect();
    let per_fact = (config.max_readings + config.max_undecided) as usize;
    let facts = engine.candidates().len() * (OBJECT_FACTS + MAX_VIEWPOINTS.max(8));
    let bound = facts * per_fact + sectors.len() * config.max_sector_visits as usize + 16;
    let ended = drive(&mut engine, &answers, bound);
    assert!(
        ended.is_some(),
        "the search did not end within {bound} decisions"
    );
    check_probabilities(&engine);
});
