//! `lookahead` with travel, on hand-checked states: the cluster `ratio`
//! misses, the exact expected costs of both by enumeration, ties.

use ferret_core::strategy;
use ferret_core::{
    Decision, Engine, EngineConfig, ObjectPercept, Observation, Observed, Percept, TieBreak, Vec2,
};
use ferret_lang::Domain;

/// One test per object: x0, p = 0.5, cost 1, checked at the object.
const DOMAIN: &str = "\
    t0(?o : object){ robot-actions: (a0(?o)) }\n\
    feature x0(?x : object) by t0(?x);\n\
    prior x0(?x) : 0.5;\n\
    cost a0 = 1;\n\
    query one = find(object(?x)):(<x0(?x)>).";

fn engine(name: &str, tie_break: TieBreak, seed: u64) -> Engine {
    let d = Domain::parse(DOMAIN).expect("the test domain checks");
    let q = d.query("one").unwrap().clone();
    let config = EngineConfig {
        tie_break,
        ..EngineConfig::default()
    };
    Engine::builder(d, q)
        .seed(seed)
        .config(config)
        .boxed_strategy(strategy::by_name(name).unwrap())
        .build()
}

/// Runs the search over `objects` (id, position; the robot starts at the
/// origin) with each object's x0 given by `holds`, moving the robot to
/// each check's object: the objects checked, in order, and the cost
/// (travel + 1 per check).
fn run(
    name: &str,
    objects: &[(&str, Vec2)],
    holds: &[bool],
    tie_break: TieBreak,
    seed: u64,
) -> (Vec<String>, f64) {
    let mut e = engine(name, tie_break, seed);
    let mut percepts = vec![Percept::Robot { at: Vec2::ZERO }];
    percepts.extend(
        objects
            .iter()
            .map(|(id, at)| ObjectPercept::new(*id, "thing").at(*at).into()),
    );
    e.perceive(percepts).unwrap();
    let (mut robot, mut order, mut cost) = (Vec2::ZERO, Vec::new(), 0.0);
    loop {
        match e.next_decision() {
            Decision::Check(c) => {
                let i = objects.iter().position(|o| o.0 == c.candidate).unwrap();
                let at = objects[i].1;
                cost += f64::from(robot.distance(at)) + 1.0;
                robot = at;
                order.push(c.candidate.clone());
                let seen = Observation::new("x0", &[objects[i].0], Observed::bool(holds[i]));
                e.report(c.action, [Percept::Robot { at }, seen.into()])
                    .unwrap();
            }
            Decision::Found(_) | Decision::Failed(_) => return (order, cost),
            other => panic!("{other:?}"),
        }
    }
}

/// The exact expected cost: every assignment of the objects' x0, weighted.
fn expected_cost(name: &str, objects: &[(&str, Vec2)]) -> f64 {
    let n = objects.len();
    (0..1u32 << n)
        .map(|bits| {
            let holds: Vec<bool> = (0..n).map(|i| bits >> i & 1 == 1).collect();
            0.5f64.powi(n as i32) * run(name, objects, &holds, TieBreak::First, 0).1
        })
        .sum()
}

/// `a` and `b` a metre apart, 10 m away; `c` alone, 8 m the other way.
fn cluster() -> [(&'static str, Vec2); 3] {
    [
        ("a", Vec2::new(10.0, 0.0)),
        ("b", Vec2::new(10.0, 1.0)),
        ("c", Vec2::new(-8.0, 0.0)),
    ]
}

#[test]
fn lookahead_goes_to_the_cluster_that_ratio_leaves_for_later() {
    let objects = cluster();
    // ratio: c first (9 / 0.5 = 18 against a's 11 / 0.5 = 22), then a
    // (19 / 0.5 from c) and b: 9 + 0.5·(18 + 1) + 0.25·(1 + 1) = 19.
    // lookahead: a (Q = 11 + 0.5·(b then c: 2 + 0.5·(√325 + 1))), then b,
    // then c: 11 + 0.5·2 + 0.25·(√325 + 1), the least of the six orders
    // (a search over three single tests is an order).
    let none = [false; 3];
    let (order, _) = run("ratio", &objects, &none, TieBreak::First, 0);
    assert_eq!(order, ["c", "a", "b"]);
    let (order, _) = run("lookahead", &objects, &none, TieBreak::First, 0);
    assert_eq!(order, ["a", "b", "c"]);
    let ratio = expected_cost("ratio", &objects);
    let lookahead = expected_cost("lookahead", &objects);
    let want = 11.0 + 0.5 * 2.0 + 0.25 * (325f64.sqrt() + 1.0);
    assert!((ratio - 19.0).abs() < 1e-5, "ratio {ratio}");
    assert!((lookahead - want).abs() < 1e-5, "lookahead {lookahead}");
    // Brute force over the orders: no order costs less.
    let d = |i: usize, j: usize| f64::from(objects[i].1.distance(objects[j].1));
    let from0 = |i: usize| f64::from(objects[i].1.length());
    let orders = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let best = orders
        .iter()
        .map(|o| from0(o[0]) + 1.0 + 0.5 * (d(o[0], o[1]) + 1.0) + 0.25 * (d(o[1], o[2]) + 1.0))
        .fold(f64::INFINITY, f64::min);
    assert!((lookahead - best).abs() < 1e-5, "{lookahead} vs {best}");
}

#[test]
fn ties_go_to_the_first_perceived_or_to_the_seed() {
    // a and b mirror each other: every Q ties.
    let objects = [("a", Vec2::new(5.0, 0.0)), ("b", Vec2::new(-5.0, 0.0))];
    let first = |seed| run("lookahead", &objects, &[false; 2], TieBreak::First, seed).0;
    for seed in 0..4 {
        assert_eq!(first(seed), ["a", "b"]);
    }
    let drawn = |seed| run("lookahead", &objects, &[false; 2], TieBreak::Random, seed).0;
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..16 {
        assert_eq!(drawn(seed), drawn(seed), "seed {seed}");
        seen.insert(drawn(seed)[0].clone());
    }
    assert_eq!(seen.len(), 2, "both sides are drawn: {seen:?}");
}

/// Two cups and a table whose `kitchen` fact both cups' trees read, with
/// the prior of `kitchen` `pk`, the cost of reading it `ck`, the cups'
/// prior `ps` and the table at (0, `ty`): the first check of `rule`.
fn relational_first_check(rule: strategy::Lookahead, pk: f64, ck: f64, ps: f64, ty: f32) -> String {
    let src = format!(
        "look-s(?o : object){{ robot-actions: (as(?o)) }}
         look-o(?o : object, ?t : object){{ robot-actions: (ao(?o, ?t)) }}
         look-k(?t : object){{ robot-actions: (ak(?t)) }}
         cost as = 1; cost ao = 1; cost ak = {ck};
         feature cupshape(?x : object) by look-s(?x);
         feature on(?x : object, ?y : object) by look-o(?x, ?y);
         feature kitchen(?y : object) by look-k(?y);
         prior cupshape(?x) : {ps}; prior on(?x, ?y) : 0.8; prior kitchen(?y) : {pk};
         query q = find(cup(?x)):(and <cupshape(?x)>,
             (or for ?y in objects(table) : (and <on(?x, ?y)>, <kitchen(?y)>)))."
    );
    let d = Domain::parse(&src).unwrap_or_else(|e| panic!("{e:#?}"));
    let q = d.query("q").unwrap().clone();
    let config = EngineConfig {
        check_mode: ferret_core::CheckMode::Perfect,
        tie_break: TieBreak::First,
        ..EngineConfig::default()
    };
    let mut e = Engine::builder(d, q)
        .config(config)
        .strategy(strategy::Steer::new(rule))
        .build();
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        ObjectPercept::new("c1", "cup")
            .at(Vec2::new(2.0, 0.0))
            .into(),
        ObjectPercept::new("c2", "cup")
            .at(Vec2::new(-2.0, 0.0))
            .into(),
        ObjectPercept::new("t", "table")
            .at(Vec2::new(0.0, ty))
            .into(),
    ])
    .unwrap();
    match e.next_decision() {
        Decision::Check(c) => format!("{}: {}", c.candidate, c.leaf),
        other => panic!("expected a check, got {other:?}"),
    }
}

/// A relation's fact read by several candidates (the table's `kitchen`)
/// is one fact, which the exact programme would count once per leaf: it
/// is left out there, and `lookahead` decides as its two-step rule, on a
/// grid of priors, costs and layouts (with the programme let in, the two
/// differ on some of them).
#[test]
fn a_fact_shared_between_candidates_leaves_the_exact_programme_out() {
    let two_step = strategy::Lookahead {
        exact: 0,
        ..strategy::Lookahead::default()
    };
    let mut cases = 0;
    for pk in [0.1, 0.5, 0.9] {
        for ck in [0.5, 5.0, 10.0] {
            for ps in [0.3, 0.9] {
                for ty in [0.0, 3.0, 8.0] {
                    let exact =
                        relational_first_check(strategy::Lookahead::default(), pk, ck, ps, ty);
                    let two = relational_first_check(two_step, pk, ck, ps, ty);
                    assert_eq!(exact, two, "pk {pk}, ck {ck}, ps {ps}, table at y {ty}");
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 54);
}

/// Positions at the ends of `f32`: the straight lines between sites are
/// measured in `f64` (in `f32` the square of one overflows past 1.8e19,
/// every expected cost became ∞ and the tie went to the first perceived,
/// the farthest): the near object is checked first.
#[test]
fn sites_at_the_ends_of_f32_are_measured_without_overflow() {
    let mut e = engine("lookahead", TieBreak::First, 1);
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        ObjectPercept::new("far-east", "thing")
            .at(Vec2::new(f32::MAX, 0.0))
            .into(),
        ObjectPercept::new("far-west", "thing")
            .at(Vec2::new(-f32::MAX, 0.0))
            .into(),
        ObjectPercept::new("near", "thing")
            .at(Vec2::new(1.0, 0.0))
            .into(),
    ])
    .unwrap();
    match e.next_decision() {
        Decision::Check(c) => assert_eq!(c.candidate, "near"),
        other => panic!("expected a check, got {other:?}"),
    }
}

/// A strategy with `lookahead`'s choices but no keys or bounds: the
/// engine scans every candidate at every decision.
struct Scanned(Box<dyn ferret_core::Strategy>);

impl ferret_core::Strategy for Scanned {
    fn score(&mut self, choice: &ferret_core::strategy::Choice<'_, '_>) -> f64 {
        self.0.score(choice)
    }
    fn name(&self) -> &str {
        self.0.name()
    }
    fn best_candidate(
        &mut self,
        c: &[ferret_core::strategy::CandidateView<'_>],
        ties: &mut ferret_core::strategy::Ties<'_>,
    ) -> ferret_core::strategy::Pick {
        self.0.best_candidate(c, ties)
    }
    fn best_feature(
        &mut self,
        c: &ferret_core::strategy::CandidateView<'_>,
        f: &[ferret_core::strategy::FeatureView<'_>],
        ties: &mut ferret_core::strategy::Ties<'_>,
    ) -> ferret_core::strategy::Pick {
        self.0.best_feature(c, f, ties)
    }
    fn best_sub_feature(
        &mut self,
        c: &ferret_core::strategy::CandidateView<'_>,
        p: &ferret_core::strategy::FeatureView<'_>,
        s: &[ferret_core::strategy::FeatureView<'_>],
        ties: &mut ferret_core::strategy::Ties<'_>,
    ) -> ferret_core::strategy::Pick {
        self.0.best_sub_feature(c, p, s, ties)
    }
}

/// Fixed costs, depth 3 (each candidate `x0 ∧ (x1 ∨ (x2 ∧ x3))`, priors
/// by a perceived kind, costs 3, 8, 3, 1), no positions. Above
/// `scan_up_to` (10) candidates the index hands `lookahead` its best one,
/// and its choice must be the keys' (`ratio`'s), as a scan of all of them
/// gives it: the exact tail over that one candidate's 4 leaves picked
/// another leaf (the reviewer's case: `x3` of o2 where `ratio` and the
/// scan check `x0`). Every decision of the search, index against scan, on
/// 11, 12 and 20 candidates, robot known or not, perfect and Bayes checks.
#[test]
fn with_fixed_costs_above_the_scan_the_index_decides_as_the_scan() {
    use ferret_core::{CheckMode, EngineConfig, TieBreak};
    let text = "domain rv;
        t0(?o : object){ robot-actions: (a0(?o)) }
        t1(?o : object){ robot-actions: (a1(?o)) }
        t2(?o : object){ robot-actions: (a2(?o)) }
        t3(?o : object){ robot-actions: (a3(?o)) }
        tk(?o : object){ robot-actions: (ak(?o)) }
        feature kind(?x : object) : {k1, k2, k3} by tk(?x);
        feature x0(?x : object) by t0(?x);
        feature x1(?x : object) by t1(?x);
        feature x2(?x : object) by t2(?x);
        feature x3(?x : object) by t3(?x);
        feature h(?x : object) := (and <x2(?x)>, <x3(?x)>);
        feature g(?x : object) := (or <x1(?x)>, <h(?x)>);
        prior x0(?x) given kind(?x) { k1: 0.5, k2: 0.77, otherwise: 0.65 };
        prior x1(?x) given kind(?x) { k1: 0.4, k2: 0.13, otherwise: 0.05 };
        prior x2(?x) given kind(?x) { k1: 0.15, k2: 0.87, otherwise: 0.08 };
        prior x3(?x) given kind(?x) { k1: 0.29, k2: 0.7, otherwise: 0.14 };
        cost a0 = 3; cost a1 = 8; cost a2 = 3; cost a3 = 1; cost ak = 1;
        query q = find(object(?x)):(and <x0(?x)>, <g(?x)>).";
    let domain = std::sync::Arc::new(ferret_lang::Domain::parse(text).unwrap());
    let query = domain.query("q").unwrap().clone();
    let search = |scanned: bool, n: usize, robot: bool, mode: CheckMode| {
        let la = ferret_core::strategy::by_name("lookahead").unwrap();
        let strategy: Box<dyn ferret_core::Strategy> =
            if scanned { Box::new(Scanned(la)) } else { la };
        let config = EngineConfig {
            tie_break: TieBreak::First,
            check_mode: mode,
            ..EngineConfig::default()
        };
        let mut e = Engine::builder(domain.clone(), query.clone())
            .config(config)
            .boxed_strategy(strategy)
            .build();
        let mut percepts: Vec<Percept> = Vec::new();
        if robot {
            percepts.push(Percept::Robot {
                at: Vec2::new(1.0, 2.0),
            });
        }
        for i in 0..n {
            let kind = ["k1", "k2", "k3"][i % 3];
            percepts.push(
                ObjectPercept::new(format!("o{i}"), "thing")
                    .with("kind", kind)
                    .into(),
            );
        }
        e.perceive(percepts).unwrap();
        let mut seen = Vec::new();
        for step in 0..400u64 {
            match e.next_decision() {
                Decision::Check(c) => {
                    seen.push(format!("{} {:?}", c.simple_feature, c.args));
                    // A fixed world: every fourth check reads true.
                    let v = (step * 7 + c.args[0].len() as u64).is_multiple_of(4);
                    e.report(c.action, [c.answer(Observed::bool(v))]).unwrap();
                }
                other => {
                    seen.push(format!("{other:?}"));
                    break;
                }
            }
        }
        seen
    };
    let mut compared = 0;
    for n in [11, 12, 20] {
        for robot in [false, true] {
            for mode in [CheckMode::Perfect, CheckMode::Bayes] {
                let (index, scan) = (search(false, n, robot, mode), search(true, n, robot, mode));
                assert_eq!(index, scan, "{n} candidates, robot {robot}, {mode:?}");
                compared += index.len();
            }
        }
    }
    assert!(compared > 100, "{compared} decisions compared");
}
