//! Relations between objects: `for ?y in objects(CLASS)` instantiated over
//! the objects perceived so far, grown when a new one is perceived (counted
//! in node evaluations), relation facts shared by every candidate, and
//! checks of relations naming both objects.

use crate::common;

use common::{close, snapshot};
use ferret_core::{
    ActionArg, CheckMode, Decision, Engine, EngineConfig, ObjectPercept, Observation, Observed,
    Percept, Truth,
};
use ferret_lang::Domain;
use glam::Vec2;

const DOMAIN: &str = "
look(?o : object){ robot-actions: (look-at(?o)) }
look-at-support(?o : object, ?s : object){ robot-actions: (look-at(?s);look-at(?o)) }
feature shape(?x : object) : {cup, table, shelf} by look(?x);
feature room(?x : object) : {kitchen, lounge} by look(?x);
feature on(?x : object, ?y : object) by look-at-support(?x, ?y);
cost look-at = 1;
query kitchen-cup = find(cup(?x)):(and <shape(?x) = cup>,
    (or for ?y in objects(table) : (and <on(?x, ?y)>, <room(?y) = kitchen>))).
query other-table = find(table(?x)):(or for ?y in objects(table) : <on(?y, ?x)>).
";

fn engine_for(extra: &str, query: &str, mode: CheckMode) -> Engine {
    let d = Domain::parse(&format!("{DOMAIN}{extra}")).unwrap_or_else(|e| panic!("{e:#?}"));
    let q = d.query(query).unwrap().clone();
    let config = EngineConfig {
        check_mode: mode,
        ..EngineConfig::default()
    };
    Engine::builder(d, q).seed(7).config(config).build()
}

fn object(id: &str, class: &str, x: f32) -> Percept {
    ObjectPercept::new(id, class).at(Vec2::new(x, 0.0)).into()
}

fn evaluations_of(e: &Engine) -> Vec<(String, u64)> {
    snapshot(e)
        .into_iter()
        .map(|s| (s.object, s.evaluations))
        .collect()
}

fn p(e: &Engine, id: &str) -> f64 {
    snapshot(e)
        .into_iter()
        .find(|s| s.object == id)
        .unwrap()
        .p_match
}

/// Priors: shape uniform over 3 values (1/3 for cup), `on` and `room`
/// boolean-like at 1/2. A cup's P is 1/3 · (1 − Π over tables (1 − 1/4)).
#[test]
fn a_new_table_adds_one_branch_to_every_cup_and_nothing_else() {
    let mut e = engine_for("", "kitchen-cup", CheckMode::Perfect);
    e.perceive([object("cup-1", "cup", 1.0), object("cup-2", "cup", 2.0)])
        .unwrap();
    // root, shape leaf, the generator's (empty) `or`.
    assert_eq!(
        evaluations_of(&e),
        [("cup-1".into(), 3), ("cup-2".into(), 3)]
    );
    for s in snapshot(&e) {
        // No table yet: not false (one may still be perceived), P 0, nothing to check.
        assert_eq!(s.truth, Truth::Undecided);
        assert!(close(s.p_match, 0.0) && !s.checkable, "{s:?}");
    }
    let total = e.evaluations();
    e.perceive([object("table-1", "table", 5.0)]).unwrap();
    // New: and, on leaf, room leaf; again: the `or` and the root.
    assert_eq!(
        evaluations_of(&e),
        [("cup-1".into(), 8), ("cup-2".into(), 8)]
    );
    assert_eq!(e.evaluations() - total, 10);
    for cup in ["cup-1", "cup-2"] {
        assert!(close(p(&e, cup), 1.0 / 3.0 * 0.25), "{}", p(&e, cup));
    }
    // A shelf is not a table: no tree changes.
    e.perceive([object("shelf-1", "shelf", 6.0)]).unwrap();
    assert_eq!(
        evaluations_of(&e),
        [("cup-1".into(), 8), ("cup-2".into(), 8)]
    );
    e.perceive([object("table-2", "table", 7.0)]).unwrap();
    assert_eq!(
        evaluations_of(&e),
        [("cup-1".into(), 13), ("cup-2".into(), 13)]
    );
    let expected = 1.0 / 3.0 * (1.0 - 0.75 * 0.75);
    assert!(close(p(&e, "cup-1"), expected), "{}", p(&e, "cup-1"));
    // A cup perceived after the tables gets both branches at once:
    // root, shape, or, 2 × (and, on, room).
    e.perceive([object("cup-3", "cup", 3.0)]).unwrap();
    assert_eq!(evaluations_of(&e)[2], ("cup-3".into(), 9));
    assert!(close(p(&e, "cup-3"), expected));
}

#[test]
fn a_relation_fact_is_one_fact_read_by_every_candidate() {
    let mut e = engine_for("", "kitchen-cup", CheckMode::Perfect);
    e.perceive([
        object("cup-1", "cup", 1.0),
        object("cup-2", "cup", 2.0),
        object("table-1", "table", 5.0),
        object("table-2", "table", 6.0),
    ])
    .unwrap();
    let before = evaluations_of(&e);
    // The room of table-1 informs both cups: leaf, and, or, root each.
    let room: Percept =
        Observation::new("room", &["table-1"], Observed::Value("lounge".into())).into();
    e.perceive([room]).unwrap();
    for ((_, b), (_, a)) in before.iter().zip(evaluations_of(&e)) {
        assert_eq!(a - b, 4);
    }
    for cup in ["cup-1", "cup-2"] {
        assert!(close(p(&e, cup), 1.0 / 3.0 * 0.25), "{}", p(&e, cup));
    }
    // on(cup-1, table-2) is cup-1's alone.
    let before = evaluations_of(&e);
    let on: Percept = Observation::new("on", &["cup-1", "table-2"], Observed::bool(false)).into();
    e.perceive([on]).unwrap();
    let after = evaluations_of(&e);
    assert_eq!(after[0].1 - before[0].1, 4);
    assert_eq!(after[1].1, before[1].1);
    // cup-1: every table ruled out, yet more may come: undecided at P 0.
    let s = &snapshot(&e)[0];
    assert_eq!(s.truth, Truth::Undecided);
    assert!(close(s.p_match, 0.0) && !s.checkable);
    // A third table gives it something to check again.
    e.perceive([object("table-3", "table", 7.0)]).unwrap();
    let s = &snapshot(&e)[0];
    assert!(s.checkable && close(s.p_match, 1.0 / 3.0 * 0.25), "{s:?}");
}

/// Ground truth: cup-1 on table-2 (kitchen), cup-2 on table-1 (lounge),
/// cup-3 a shelf's. Every check is answered from it; under perfect checks
/// and under Bayes (perfect sensors) the answer is cup-1, and every check of
/// `on` names the cup and its support in its robot actions.
#[test]
fn the_cup_on_the_kitchen_table_is_found_and_relation_checks_name_both_objects() {
    for mode in [CheckMode::Perfect, CheckMode::Bayes] {
        let mut e = engine_for("", "kitchen-cup", mode);
        let truth = |feature: &str, args: &[String]| -> String {
            let a: Vec<&str> = args.iter().map(String::as_str).collect();
            match (feature, a.as_slice()) {
                ("shape", [o]) => o.split('-').next().unwrap().to_string(),
                ("room", ["table-2"]) => "kitchen".into(),
                ("room", _) => "lounge".into(),
                ("on", ["cup-1", "table-2"] | ["cup-2", "table-1"]) => "true".into(),
                ("on", _) => "false".into(),
                other => panic!("unexpected check {other:?}"),
            }
        };
        e.perceive([
            object("cup-3", "cup", 1.0),
            object("cup-2", "cup", 2.0),
            object("table-1", "table", 5.0),
            object("shelf-1", "shelf", 5.5),
        ])
        .unwrap();
        let mut relation_checks = 0;
        let mut explored = false;
        let answer = loop {
            match e.next_decision() {
                Decision::Check(c) => {
                    if c.simple_feature == "on" {
                        relation_checks += 1;
                        let names: Vec<String> = c
                            .robot_actions
                            .iter()
                            .flat_map(|a| &a.args)
                            .map(|a| match a {
                                ActionArg::Object { id, .. } => id.clone(),
                                other => panic!("{other:?}"),
                            })
                            .collect();
                        assert_eq!(names, [c.args[1].clone(), c.args[0].clone()]);
                    }
                    let v = truth(&c.simple_feature, &c.args);
                    e.report(c.action, [c.answer(v.as_str())]).unwrap();
                }
                Decision::Explore(x) => {
                    assert!(!explored, "explores once");
                    explored = true;
                    e.report(
                        x.action,
                        [object("cup-1", "cup", 8.0), object("table-2", "table", 8.5)],
                    )
                    .unwrap();
                }
                Decision::Found(f) => break f.object,
                other => panic!("{mode:?}: {other:?}"),
            }
            if !explored && e.evaluations() > 0 && snapshot(&e).iter().all(|s| !s.checkable) {
                // Nothing left to check among what is seen: a room to explore.
                e.perceive([Percept::Sector {
                    name: "kitchen".into(),
                    at: Vec2::new(8.0, 0.0),
                }])
                .unwrap();
            }
        };
        assert_eq!(answer, "cup-1", "{mode:?}");
        assert!(relation_checks >= 2, "{mode:?}: {relation_checks}");
    }
}

/// The candidate is never related to itself: table-1's tree goes through
/// table-2 only.
#[test]
fn the_candidate_is_left_out_of_its_own_class() {
    let mut e = engine_for("", "other-table", CheckMode::Perfect);
    e.perceive([
        object("table-1", "table", 1.0),
        object("table-2", "table", 2.0),
    ])
    .unwrap();
    // table-1: root, or, then grown by table-2 (leaf; or, root again);
    // table-2: root, or, leaf for table-1.
    assert_eq!(
        evaluations_of(&e),
        [("table-1".into(), 5), ("table-2".into(), 3)]
    );
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    assert_ne!(c.args[0], c.args[1], "{c:?}");
}

/// `prior on(?x, ?y) given shape(?y)`: the support's shape sets P(on).
#[test]
fn a_relation_prior_given_the_supports_shape() {
    let extra = "prior on(?x, ?y) given shape(?y) { table: 0.8, otherwise: 0.1 };";
    let mut e = engine_for(extra, "kitchen-cup", CheckMode::Perfect);
    let cup: Percept = ObjectPercept::new("cup-1", "cup")
        .with("shape", "cup")
        .into();
    e.perceive([cup, object("table-1", "table", 1.0)]).unwrap();
    // shape(table-1) unknown: P(on) = (0.1 + 0.8 + 0.1) / 3; room 1/2.
    assert!(close(p(&e, "cup-1"), 1.0 / 3.0 * 0.5), "{}", p(&e, "cup-1"));
    let shape: Percept =
        Observation::new("shape", &["table-1"], Observed::Value("table".into())).into();
    e.perceive([shape]).unwrap();
    assert!(close(p(&e, "cup-1"), 0.8 * 0.5), "{}", p(&e, "cup-1"));
}

/// Under Bayes a relation misread once leaves the cup's `objects` `or`
/// undecided with nothing to check (never false: another table may come);
/// with no sector left it is recovered like a rejected candidate, and the
/// relation read again, instead of the search failing.
#[test]
fn a_cup_whose_only_table_was_misread_is_recovered() {
    let extra = "sensor look-at-support { tpr: 0.98, fpr: 0.02 };";
    let mut e = engine_for(extra, "kitchen-cup", CheckMode::Bayes);
    let cup: Percept = ObjectPercept::new("cup-1", "cup")
        .with("shape", "cup")
        .into();
    let table: Percept = ObjectPercept::new("table-1", "table")
        .with("room", "kitchen")
        .into();
    let on: Percept = Observation::new("on", &["cup-1", "table-1"], Observed::bool(false)).into();
    e.perceive([cup, table, on]).unwrap();
    // P(on | one "false" reading) = 0.5·0.02 / (0.5·0.02 + 0.5·0.98) = 0.02,
    // below the reject threshold 0.03, above the recovery floor 0.01.
    let s = &snapshot(&e)[0];
    assert_eq!(s.truth, Truth::Undecided);
    assert!(!s.checkable, "{s:?}");
    let Decision::Check(c) = e.next_decision() else {
        panic!("recovered, not failed")
    };
    assert_eq!(c.leaf, "on(cup-1, table-1)");
}

/// A fact of the candidate in every instance of a generator
/// (`shape(?x)` inside the `or` over tables) is one fact shared by the grown
/// branches: under Bayes P is exact over it, re-decided as the tree grows,
/// under Perfect Eq. (2). By hand, with P(shape = cup) = 1/3 and P(on) = 1/2
/// per table: exact, P(cup) · (1 − (1/2)^k) = 1/6 then 1/4 for k = 1, 2
/// tables; Eq. (2), 1 − (1 − 1/6)^k = 1/6 then 11/36.
#[test]
fn a_fact_shared_by_grown_branches_is_exact_under_bayes() {
    let extra = "query cup-on-a-table = find(object(?x)):(or for ?y in objects(table) : (and <on(?x, ?y)>, <shape(?x) = cup>)).";
    for (mode, one, two) in [
        (CheckMode::Bayes, 1.0 / 6.0, 1.0 / 4.0),
        (CheckMode::Perfect, 1.0 / 6.0, 11.0 / 36.0),
    ] {
        let mut e = engine_for(extra, "cup-on-a-table", mode);
        e.perceive([object("cup-1", "cup", 1.0), object("table-1", "table", 5.0)])
            .unwrap();
        assert!(close(p(&e, "cup-1"), one), "{mode:?}: {}", p(&e, "cup-1"));
        e.perceive([object("table-2", "table", 6.0)]).unwrap();
        assert!(close(p(&e, "cup-1"), two), "{mode:?}: {}", p(&e, "cup-1"));
    }
}
