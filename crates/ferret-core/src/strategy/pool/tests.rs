//! The pool's value on a hand-made candidate, against costs worked out by
//! hand.

use std::sync::{Arc, Mutex};

use ferret_lang::Domain;
use glam::Vec2;

use super::{Given, Pool};
use crate::strategy::{Formula, LeafChoice, LeafPick, Ratio, Steer, Ties};
use crate::{Decision, Engine, ObjectPercept, Percept};

/// One candidate `k`: (or (and f0, f1), g), each check at its own site
/// object: f0 at (0, 4), f1 at (3, 4), g at (0, 20); p = 0.5, cost 1.
const DOMAIN: &str = "\
    t0(?x : object, ?s : object){ robot-actions: (a0(?x, ?s)) }\n\
    t1(?x : object, ?s : object){ robot-actions: (a1(?x, ?s)) }\n\
    t2(?x : object, ?s : object){ robot-actions: (a2(?x, ?s)) }\n\
    cost a0 = 1; cost a1 = 1; cost a2 = 1;\n\
    feature f0(?x : object, ?s : object) by t0(?x, ?s);\n\
    feature f1(?x : object, ?s : object) by t1(?x, ?s);\n\
    feature g(?x : object, ?s : object) by t2(?x, ?s);\n\
    prior f0(?x, ?s) : 0.5; prior f1(?x, ?s) : 0.5; prior g(?x, ?s) : 0.5;\n\
    query q = find(cand(?x)):(or (and <f0(?x, s0)>, <f1(?x, s1)>), <g(?x, s2)>).";

/// What the probe reads off the pool, by formula leaf label.
type Reads = Arc<Mutex<Vec<(String, f64)>>>;

/// Values of the pool of the whole formula under a few hypotheses,
/// then defers to `ratio`.
struct Probe(Reads);

impl LeafChoice for Probe {
    fn name(&self) -> &str {
        "probe"
    }
    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let robot = formula.robot().unwrap();
        let mut pool = Pool::new(formula, &[0], robot);
        let node = |label: &str| {
            let (id, _) = formula
                .leaves()
                .find(|(_, l)| l.label.starts_with(label))
                .unwrap();
            pool.leaf_node(id).unwrap()
        };
        let (f0, f1, g) = (node("f0"), node("f1"), node("g"));
        let none = Given::default();
        let mut reads = self.0.lock().unwrap();
        reads.push(("root".into(), pool.value(0, none)));
        reads.push(("f0=0".into(), pool.value(0, none.with(f0, false))));
        reads.push(("f0=1".into(), pool.value(0, none.with(f0, true))));
        reads.push(("g=1".into(), pool.value(0, none.with(g, true))));
        let f1_open = |given: Given| if pool.relevant(f1, given) { 1.0 } else { 0.0 };
        reads.push(("f1 open | f0=0".into(), f1_open(none.with(f0, false))));
        reads.push(("f1 open | f0=1".into(), f1_open(none.with(f0, true))));
        Ratio.choose_leaf(formula, ties)
    }
}

fn reads() -> Vec<(String, f64)> {
    let d = Domain::parse(DOMAIN).expect("the test domain checks");
    let q = d.query("q").unwrap().clone();
    let out: Reads = Arc::default();
    let mut e = Engine::builder(d, q)
        .strategy(Steer::new(Probe(out.clone())))
        .build();
    let site = |id: &str, x: f32, y: f32| ObjectPercept::new(id, "site").at(Vec2::new(x, y));
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        ObjectPercept::new("k", "cand").into(),
        site("s0", 0.0, 4.0).into(),
        site("s1", 3.0, 4.0).into(),
        site("s2", 0.0, 20.0).into(),
    ])
    .unwrap();
    assert!(matches!(e.next_decision(), Decision::Check(_)));
    out.lock().unwrap().clone()
}

#[test]
fn the_value_follows_the_robot_to_each_site() {
    // By hand. From the origin, ratio plans (and f0, f1) first (C = 5 +
    // 0.5·6 = 8 over P = 0.25: 32) before g (21 / 0.5 = 42), f0 first
    // inside it (5 / 0.5 = 10 against 6 / 0.5 = 12). Runs:
    // f0 fails (0.5): 5, then g from (0, 4): 16 + 1;
    // f0 holds, f1 fails (0.25): 5, f1 from (0, 4): 3 + 1, g from
    // (3, 4): √265 + 1; both hold (0.25): 5 + 4.
    let root = 0.5 * 22.0 + 0.25 * (9.0 + 265f64.sqrt() + 1.0) + 0.25 * 9.0;
    // f0 = 0: only g, from the origin. f0 = 1: f1 (6 / 0.5 = 12) then,
    // if it fails, g from (3, 4).
    let f0_holds = 6.0 + 0.5 * (265f64.sqrt() + 1.0);
    let want = [
        ("root", root),
        ("f0=0", 21.0),
        ("f0=1", f0_holds),
        ("g=1", 0.0),
        ("f1 open | f0=0", 0.0),
        ("f1 open | f0=1", 1.0),
    ];
    let got = reads();
    assert_eq!(got.len(), want.len());
    for ((label, v), (wl, w)) in got.iter().zip(want) {
        assert_eq!(label, wl);
        // Positions are f32 in the engine.
        assert!((v - w).abs() < 1e-5, "{label}: {v} != {w}");
    }
    // ratio's mega-test measures every check from the origin: 8 +
    // 0.75·21 = 23.75, more than the policy it plans really costs.
    assert!(root < 23.75);
}
