//! Issue 10, points 2 and 3: a candidate rejected by imperfect readings is
//! taken up again before the search fails (recovery), and a satisfied tree
//! is the answer only when P(complete match) reaches `accept_answer`
//! (answer-level acceptance). Expected values are worked out by hand from
//! the sensor models, in the comments.

use ferret_core::{
    Check, Decision, Engine, EngineConfig, FailedKind, LeftWhy, ObjectPercept, Observation,
    Observed, Percept, TieBreak,
};
use ferret_lang::Domain;
use proptest::prelude::*;

/// A nose (TPR .9, a wrong smell .05 each) and the paper's marked gas
/// bottle read by the `paper-noise` camera; `sniff` is a perfect nose.
const DOMAIN: &str = r#"
smell-of(?o : object){ robot-actions: (approach(?o);smell(?o)) }
sniff(?o : object){ robot-actions: (approach(?o);smell(?o)) }
shape-of(?o : object){ robot-actions: (look-at(?o)) }
look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
feature smell(?x : object) : {ethanol, garbage, none} by smell-of(?x);
feature scent(?x : object) : {ethanol, garbage, none} by sniff(?x);
prior smell(?x) = ethanol : 0.2;
prior scent(?x) = ethanol : 0.2;
feature shape(?x : object) : {gas-bottle, box, cup, garbage-can, bottle} by shape-of(?x);
prior shape(?x) = gas-bottle : 0.7;
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
prior observed-mark(?x, ?l) : 0.5;
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
sensor smell-of { tpr: 0.9, fpr: 0.05 };
sensor shape-of { tpr: 0.98, fpr: 0.005 };
sensor look-for-mark { tpr: 0.85, fpr: 0.002 };
cost approach = 3;
cost smell = 5;
cost move-to = 2;
cost look-at = 1;
query ethanol = find(object(?x)):(<smell(?x) = ethanol>).
query ethanol-perfect = find(object(?x)):(<scent(?x) = ethanol>).
query marked-gas-bottle = find(object(?x)):(and <shape(?x) = gas-bottle>, <marked(?x)>).
"#;

/// Readings are taken nowhere in particular (no robot position), so no
/// two count as taken from the same place; ties go by perception order.
fn config() -> EngineConfig {
    EngineConfig {
        tie_break: TieBreak::First,
        repeat_correlation: 0.0,
        ..EngineConfig::default()
    }
}

fn engine(query: &str, config: EngineConfig) -> Engine {
    let d = Domain::parse(DOMAIN).expect("domain checks");
    let q = d.query(query).expect("query").clone();
    Engine::builder(d, q).seed(1).config(config).build()
}

fn read(c: &Check, value: &str) -> Percept {
    c.answer(value)
}

/// P(smell = ethanol) from prior `p` (the other two smells share 1 - p)
/// after `wrong` readings of `garbage` and `right` readings of `ethanol`:
/// likelihoods .9 for the value read, .05 for each other one.
fn ethanol(p: f64, wrong: i32, right: i32) -> f64 {
    let other = (1.0 - p) / 2.0;
    let e = p * 0.05f64.powi(wrong) * 0.9f64.powi(right);
    let g = other * 0.9f64.powi(wrong) * 0.05f64.powi(right);
    let n = other * 0.05f64.powi(wrong) * 0.05f64.powi(right);
    e / (e + g + n)
}

/// The search on three candidates smelled by the imperfect nose: `b`, the
/// right one, is checked first (P .2 against .1 for `a` and `c`, whose
/// prior a belief lowered) and reads `garbage` once, wrongly: P(ethanol)
/// = .2·.05 / (.2·.05 + .4·.9 + .4·.05) = .025641 ≤ reject, rejected. `a`
/// and `c` read `garbage` too, rightly: .011561 each. Nothing is left to
/// check and no sector to explore.
fn wrong_reading_on_the_right_candidate(config: EngineConfig) -> (Engine, Vec<String>) {
    let mut e = engine("ethanol", config);
    let mut percepts: Vec<Percept> = ["a", "b", "c"]
        .iter()
        .map(|id| ObjectPercept::new(*id, "thing").into())
        .collect();
    for id in ["a", "c"] {
        percepts.push(Percept::Belief {
            feature: "smell".into(),
            args: vec![id.into()],
            value: "ethanol".into(),
            p: 0.1,
        });
    }
    e.perceive(percepts).unwrap();
    let mut checked = Vec::new();
    for _ in 0..3 {
        let Decision::Check(c) = e.next_decision() else {
            panic!("expected a check")
        };
        checked.push(c.candidate.clone());
        e.report(c.action, [read(&c, "garbage")]).unwrap();
    }
    assert_eq!(
        checked,
        ["b", "a", "c"],
        "the likeliest first, then in order"
    );
    (e, checked)
}

/// Recovery: the search comes back to `b`, the best set aside (.025641
/// against .011561), and three right readings give P = ethanol(.2, 1, 3) =
/// .99353 ≥ accept: satisfied, but below accept_answer (.998), so the leaf
/// is read once more: ethanol(.2, 1, 4) = .99964, the answer. Issue 9's
/// settings fail instead.
#[test]
fn one_wrong_reading_on_the_right_candidate_is_recovered_from() {
    assert!((ethanol(0.2, 1, 0) - 0.025641).abs() < 1e-6);
    assert!((ethanol(0.1, 1, 0) - 0.011561).abs() < 1e-6);
    let (mut e, mut checked) = wrong_reading_on_the_right_candidate(config());
    let end = loop {
        match e.next_decision() {
            Decision::Check(c) => {
                checked.push(c.candidate.clone());
                e.report(c.action, [read(&c, "ethanol")]).unwrap();
            }
            other => break other,
        }
    };
    assert_eq!(checked, ["b", "a", "c", "b", "b", "b", "b"]);
    let Decision::Found(f) = end else {
        panic!("expected the answer, got {end:?}")
    };
    assert_eq!(f.object, "b");
    assert!(
        (f.confidence - ethanol(0.2, 1, 4)).abs() < 1e-9,
        "{}",
        f.confidence
    );
    assert!(ethanol(0.2, 1, 3) < config().accept_answer && ethanol(0.2, 1, 3) >= 0.99);

    let (mut e, _) = wrong_reading_on_the_right_candidate(EngineConfig {
        tie_break: TieBreak::First,
        repeat_correlation: 0.0,
        ..EngineConfig::issue9()
    });
    assert!(matches!(e.next_decision(), Decision::Failed(f) if f.kind == FailedKind::NoCandidate));
}

/// The floor stops recovery: at recover_floor .03 every candidate left is
/// below it, and `Failed` lists them in perception order with their
/// P(complete match) and why.
#[test]
fn the_floor_stops_recovery_and_failed_lists_the_candidates_left() {
    let (mut e, _) = wrong_reading_on_the_right_candidate(EngineConfig {
        recover_floor: 0.03,
        ..config()
    });
    let Decision::Failed(f) = e.next_decision() else {
        panic!("expected a failure")
    };
    assert_eq!(f.kind, FailedKind::NoCandidate);
    let left: Vec<(&str, LeftWhy)> = f.left.iter().map(|l| (l.object.as_str(), l.why)).collect();
    assert_eq!(
        left,
        [
            ("a", LeftWhy::BelowFloor),
            ("b", LeftWhy::BelowFloor),
            ("c", LeftWhy::BelowFloor)
        ]
    );
    let want = [ethanol(0.1, 1, 0), ethanol(0.2, 1, 0), ethanol(0.1, 1, 0)];
    for (l, p) in f.left.iter().zip(want) {
        assert!((l.p - p).abs() < 1e-9, "{}: {} vs {p}", l.object, l.p);
    }
    // Asked again: the same failure, not a new search.
    assert_eq!(e.next_decision(), Decision::Failed(f));
}

/// For a unique target the floor is on a candidate's share of P(complete
/// match): exactly one object is sought, so when every one was made
/// unlikely the least unlikely is still probably it. At recover_floor .03,
/// where independent candidates all fail (above), `b`'s share is
/// .025641 / (.025641 + 2 · .011561) = .5258 and it is taken up again;
/// `a`'s and `c`'s .2371 are above the floor too, `b` goes first.
#[test]
fn under_a_unique_target_the_floor_is_on_the_share() {
    let share = ethanol(0.2, 1, 0) / (ethanol(0.2, 1, 0) + 2.0 * ethanol(0.1, 1, 0));
    assert!((share - 0.5258).abs() < 1e-4, "{share}");
    let (mut e, _) = wrong_reading_on_the_right_candidate(EngineConfig {
        recover_floor: 0.03,
        target: Some(ferret_lang::model::TargetModel::Unique),
        ..config()
    });
    let Decision::Check(c) = e.next_decision() else {
        panic!("expected recovery")
    };
    assert_eq!(c.candidate, "b");
    let why = e.trace().iter().rev().find_map(|t| match t {
        ferret_core::TraceEvent::Decided { reason, .. } => Some(reason.clone()),
        _ => None,
    });
    let why = why.expect("traced");
    assert!(
        why.contains(&format!("its share of P(complete match) = {share:.4}")),
        "{why}"
    );
}

/// A perfect reading stays decisive: the perfect nose's wrong `garbage`
/// eliminates for good, and the failure says so.
#[test]
fn a_perfect_reading_is_never_reopened() {
    let mut e = engine("ethanol-perfect", config());
    e.perceive([ObjectPercept::new("b", "thing").into()])
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!("expected a check")
    };
    e.report(c.action, [read(&c, "garbage")]).unwrap();
    let Decision::Failed(f) = e.next_decision() else {
        panic!("expected a failure")
    };
    assert_eq!(f.left.len(), 1);
    assert_eq!((f.left[0].p, f.left[0].why), (0.0, LeftWhy::Decisive));
}

/// A box perceived in passing as a gas bottle, with a mark: its shape
/// leaf is .7·.98 / (.7·.98 + .3·.005) = .997818 and one mark seen .85 /
/// .852 = .997653 (the two other locations at .5), so P(complete match) =
/// .997818 · (1 − .002347 · .25) = .997232: issue 9 answers at once (a
/// wrong answer). At accept_answer .9975 (the first tuning) the engine
/// reads the least certain leaf, the mark, again instead of answering (a
/// look for a mark reads no shape: the simulator reads properties in
/// passing only when it first detects an object); the mark seen twice (.999994) leaves P(match) = .997817, and it answers, wrongly.
/// At the default, .998, that is not enough: the engine reads the shape
/// itself, the box reads `box`, and after three such readings the
/// candidate is eliminated: no wrong answer.
#[test]
fn a_passively_misread_shape_is_verified_before_the_answer() {
    let shape: f64 = 0.7 * 0.98 / (0.7 * 0.98 + 0.3 * 0.005);
    let mark = 0.85 / 0.852;
    let p = shape * (1.0 - (1.0 - mark) * 0.25);
    assert!((p - 0.997232).abs() < 1e-6, "{p}");
    let twice = mark * mark / (mark * mark + (1.0 - mark) * (1.0 - mark));
    let p_twice = shape * (1.0 - (1.0 - twice) * 0.25);
    assert!((p_twice - 0.997817).abs() < 1e-6, "{p_twice}");
    let issue9 = EngineConfig {
        tie_break: TieBreak::First,
        repeat_correlation: 0.0,
        ..EngineConfig::issue9()
    };
    let first_tuning = EngineConfig {
        accept_answer: 0.9975,
        ..config()
    };
    assert_eq!(config().accept_answer, 0.998);
    let cases: [(EngineConfig, &[&str], Option<f64>); 3] = [
        (issue9, &["look-for-mark"], Some(p)),
        (
            first_tuning,
            &["look-for-mark", "look-for-mark"],
            Some(p_twice),
        ),
        (
            config(),
            &[
                "look-for-mark",
                "look-for-mark",
                "shape-of",
                "shape-of",
                "shape-of",
            ],
            None,
        ),
    ];
    for (config, want, answer) in cases {
        let mut e = engine("marked-gas-bottle", config);
        e.perceive([ObjectPercept::new("x", "thing")
            .with("shape", "gas-bottle")
            .into()])
            .unwrap();
        let mut templates = Vec::new();
        let end = loop {
            match e.next_decision() {
                Decision::Check(c) => {
                    templates.push(c.template.clone());
                    let value = if c.simple_feature == "shape" {
                        "box"
                    } else {
                        "true"
                    };
                    e.report(c.action, [read(&c, value)]).unwrap();
                }
                other => break other,
            }
        };
        assert_eq!(templates, want);
        match answer {
            Some(p) => assert!(
                matches!(&end, Decision::Found(f) if (f.confidence - p).abs() < 1e-9),
                "{end:?}"
            ),
            None => assert!(matches!(end, Decision::Failed(_)), "{end:?}"),
        }
    }
}

/// When no leaf of a satisfied answer can be read again, it is the answer
/// at the confidence it has, and the trace says so: at accept_answer 1 no
/// answer is sure enough, and with max_readings 3 the smell, accepted at
/// its third reading, cannot be read a fourth time.
#[test]
fn an_answer_that_cannot_be_read_again_comes_with_its_confidence() {
    let mut e = engine(
        "ethanol",
        EngineConfig {
            max_readings: 3,
            accept_answer: 1.0,
            ..config()
        },
    );
    e.perceive([ObjectPercept::new("b", "thing").into()])
        .unwrap();
    let mut checks = 0;
    let end = loop {
        match e.next_decision() {
            Decision::Check(c) => {
                checks += 1;
                e.report(c.action, [read(&c, "ethanol")]).unwrap();
            }
            other => break other,
        }
    };
    // .818, .988 (undecided), then .18·.9² / (.18·.9² + .8·.05³) = .99931
    // (accepted); the budget of 3 readings is spent.
    assert_eq!(checks, 3);
    let Decision::Found(f) = end else {
        panic!("{end:?}")
    };
    assert!((f.confidence - ethanol(0.2, 0, 3)).abs() < 1e-9);
    let traced = e.trace().iter().any(|t| {
        matches!(t, ferret_core::TraceEvent::Decided { reason, .. } if reason.contains("no leaf of the answer can be read again"))
    });
    assert!(traced, "the trace says why the answer is not surer");
    // The trace's `found` record carries the same confidence.
    let recorded = e.trace().iter().find_map(|t| match t {
        ferret_core::TraceEvent::Decided {
            decision: ferret_core::trace::DecisionRecord::Found { confidence, .. },
            ..
        } => Some(*confidence),
        _ => None,
    });
    assert_eq!(recorded, Some(f.confidence));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Whatever the readings (any value, undecided ones included, and
    /// passive shape percepts in between), the search ends within the bound
    /// of the termination proof: facts · (max_readings + max_undecided)
    /// checks.
    #[test]
    fn the_search_always_ends(
        objects in 1usize..4,
        readings in proptest::collection::vec(0u8..8, 200),
        marked in any::<bool>(),
    ) {
        let (query, facts_per_object) = if marked {
            ("marked-gas-bottle", 4)
        } else {
            ("ethanol", 1)
        };
        let config = config();
        let bound = objects * facts_per_object
            * (config.max_readings + config.max_undecided) as usize;
        let mut e = engine(query, config);
        let ids: Vec<String> = (0..objects).map(|i| format!("o{i}")).collect();
        e.perceive(ids.iter().map(|id| ObjectPercept::new(id, "thing").with("shape", "gas-bottle").into()))
            .unwrap();
        let mut checks = 0;
        let mut next = readings.iter().cycle();
        loop {
            match e.next_decision() {
                Decision::Check(c) => {
                    checks += 1;
                    prop_assert!(checks <= bound, "{checks} checks > {bound}");
                    let r = *next.next().unwrap();
                    let value: Observed = match (c.simple_feature.as_str(), r) {
                        (_, 0) => Observed::Undecided,
                        ("observed-mark", r) => Observed::bool(r % 2 == 0),
                        ("shape", r) => ["gas-bottle", "box", "cup"][r as usize % 3].into(),
                        (_, r) => ["ethanol", "garbage", "none"][r as usize % 3].into(),
                    };
                    let mut percepts = vec![Observation::new(&c.simple_feature, &c.args.iter().map(String::as_str).collect::<Vec<_>>(), value).into()];
                    if r == 7 {
                        percepts.push(ObjectPercept::new(&c.candidate, "thing").with("shape", "box").into());
                    }
                    e.report(c.action, percepts).unwrap();
                }
                d => {
                    prop_assert!(d.is_terminal(), "{d:?}");
                    break;
                }
            }
        }
    }
}

/// The two settings are validated: a probability for `accept_answer`
/// (0 answers at once), one above 0 for `recover_floor` (1 never recovers).
#[test]
fn the_new_settings_are_validated() {
    let cases = [
        (0.0, 1.0, None),
        (1.0, 0.01, None),
        (1.5, 0.01, Some("accept_answer")),
        (-0.1, 0.01, Some("accept_answer")),
        (0.9975, 0.0, Some("recover_floor")),
        (0.9975, 1.01, Some("recover_floor")),
        (f64::NAN, 0.01, Some("accept_answer")),
    ];
    for (accept_answer, recover_floor, want) in cases {
        let c = EngineConfig {
            accept_answer,
            recover_floor,
            ..EngineConfig::default()
        };
        assert_eq!(
            c.problem().map(|p| p.field),
            want,
            "{accept_answer} {recover_floor}"
        );
    }
    assert_eq!(EngineConfig::issue9().problem(), None);
}
