//! Shared fixtures: a small domain in the paper's terms and a scripted world.

use ferret_core::{Check, Decision, Engine, EngineConfig, Percept, Truth};
use ferret_lang::Domain;

/// The two experiment series of the paper, in the domain language.
pub const DOMAIN: &str = r#"
domain test;
shape-of(?o : object){ robot-actions: (look-at(?o)) }
look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }

feature shape(?x : object) : {gas-bottle, box, cup, garbage-can} by shape-of(?x);
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
feature smell(?x : object) : {ethanol, garbage, none} by smell-of(?x);
feature container(?x : object) := (or <shape(?x) = garbage-can>, <shape(?x) = cup>);

prior observed-mark(?x, ?l) : 0.5;
prior smell(?x) = ethanol given shape(?x) { cup: 0.7, garbage-can: 0.3, otherwise: 0.05 };

cost move-to = 2;
cost look-at = 1;
cost approach = 3;
cost smell = 5;

query marked = find(object(?x)):(<marked(?x)>).
query marked-gas-bottle = find(object(?x)):(and <shape(?x) = gas-bottle>, <marked(?x)>).
query ethanol-container = find(object(?x)):(and <container(?x)>, <smell(?x) = ethanol>).
"#;

pub fn domain() -> Domain {
    match Domain::parse(DOMAIN) {
        Ok(d) => d,
        Err(diags) => panic!("test domain does not check: {diags:#?}"),
    }
}

pub fn engine(query: &str, seed: u64) -> Engine {
    engine_with(query, seed, EngineConfig::default())
}

/// An engine with the paper's rule (`Probability`), which these tests
/// were written for, whatever the default strategy.
pub fn engine_with(query: &str, seed: u64, config: EngineConfig) -> Engine {
    let d = domain();
    let q = d.query(query).expect("query exists").clone();
    Engine::builder(d, q)
        .seed(seed)
        .config(config)
        .strategy(ferret_core::Probability)
        .build()
}

/// Drives `engine` until the search ends, answering each check with the
/// percepts `world` returns, and explorations with `explore`. Returns the
/// final decision and the checks made, in order.
pub fn drive(
    engine: &mut Engine,
    mut world: impl FnMut(&Check) -> Vec<Percept>,
    mut explore: impl FnMut(&str) -> Vec<Percept>,
    limit: usize,
) -> (Decision, Vec<Check>) {
    let mut checks = Vec::new();
    for _ in 0..limit {
        match engine.next_decision() {
            Decision::Check(c) => {
                let percepts = world(&c);
                engine.report(c.action, percepts).expect("report accepted");
                checks.push(c);
            }
            Decision::Explore(e) => {
                let percepts = explore(&e.sector);
                engine.report(e.action, percepts).expect("report accepted");
            }
            done => return (done, checks),
        }
    }
    panic!("the search did not end within {limit} decisions");
}

pub fn p_of(engine: &Engine, object: &str) -> f64 {
    engine
        .candidates()
        .find(|c| c.object == object)
        .unwrap_or_else(|| panic!("{object} is not a candidate"))
        .target_share
}

pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

/// A candidate's state, owned: to compare before and after a call.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub object: String,
    pub p: f64,
    pub p_match: f64,
    pub truth: Truth,
    pub checkable: bool,
    pub evaluations: u64,
}

/// Every candidate's state, owned.
pub fn snapshot(engine: &Engine) -> Vec<Snapshot> {
    engine
        .candidates()
        .map(|c| Snapshot {
            object: c.object.to_owned(),
            p: c.target_share,
            p_match: c.p_match,
            truth: c.truth,
            checkable: c.checkable,
            evaluations: c.evaluations,
        })
        .collect()
}
