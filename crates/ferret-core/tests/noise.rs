//! Noise-aware checking: posteriors per leaf, accept / reject thresholds,
//! retries from another location, the repeated-look model, and the unique
//! target with Blackwell's renormalisation.

use crate::common;

use common::{close, p_of};
use ferret_core::{
    CheckMode, Decision, Engine, EngineConfig, EngineErrorKind, FailedKind, ObjectPercept,
    Observation, Observed, Percept, Truth, Vec2,
};
use ferret_lang::Domain;
use ferret_lang::model::TargetModel;

/// A boolean feature with prior .3 read by a .9 / .1 sensor, and the
/// paper's marked gas bottle read by the `paper-noise` mark detector.
const NOISY: &str = r#"
look(?o : object){ robot-actions: (look-at(?o)) }
shape-of(?o : object){ robot-actions: (look-at(?o)) }
look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
feature red(?x : object) by look(?x);
prior red(?x) : 0.3;
feature shape(?x : object) : {gas-bottle, box, cup, garbage-can, bottle} by shape-of(?x);
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
prior observed-mark(?x, ?l) : 0.5;
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
sensor look { tpr: 0.9, fpr: 0.1 };
sensor shape-of { tpr: 0.98, fpr: 0.005 };
sensor look-for-mark { tpr: 0.85, fpr: 0.002 };
cost move-to = 2;
cost look-at = 1;
query red = find(object(?x)):(<red(?x)>).
query marked = find(object(?x)):(<marked(?x)>).
query marked-gas-bottle = find(object(?x)):(and <shape(?x) = gas-bottle>, <marked(?x)>).
"#;

fn engine(src: &str, query: &str, config: EngineConfig) -> Engine {
    engine_by(src, query, config, "paper")
}

fn engine_by(src: &str, query: &str, config: EngineConfig, strategy: &str) -> Engine {
    let d = Domain::parse(src).expect("domain checks");
    let q = d.query(query).expect("query").clone();
    let strategy = ferret_core::strategy::by_name(strategy).expect("a strategy");
    Engine::builder(d, q)
        .seed(3)
        .config(config)
        .boxed_strategy(strategy)
        .build()
}

fn check(e: &mut Engine) -> ferret_core::Check {
    match e.next_decision() {
        Decision::Check(c) => c,
        other => panic!("expected a check, got {other:?}"),
    }
}

/// An unvisited sector to explore.
fn hall() -> Percept {
    Percept::Sector {
        name: "hall".into(),
        at: Vec2::new(5.0, 0.0),
    }
}

fn read(c: &ferret_core::Check, value: Observed) -> Percept {
    let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
    Observation::new(&c.simple_feature, &args, value).into()
}

#[test]
fn a_leaf_takes_the_bayes_posterior_of_its_reading() {
    // p = .3, TPR = .9, FPR = .1: P(f | +) = .794118 and P(f | -) = .045455
    // stay undecided at the default thresholds (.99, .03); at reject .05 the
    // negative eliminates.
    let cases = [
        (true, 0.03, 0.794118, Truth::Undecided),
        (false, 0.03, 0.045455, Truth::Undecided),
        (false, 0.05, 0.0, Truth::False),
    ];
    for (positive, reject, p, truth) in cases {
        let config = EngineConfig {
            reject,
            ..EngineConfig::default()
        };
        let mut e = engine(NOISY, "red", config);
        e.perceive([ObjectPercept::new("a", "thing").into()])
            .unwrap();
        let c = check(&mut e);
        let got = e.report(c.action, [read(&c, Observed::bool(positive))]);
        assert_eq!(got.unwrap(), Some(truth), "positive {positive}");
        assert!((p_of(&e, "a") - p).abs() < 1e-6, "{}", p_of(&e, "a"));
    }
}

#[test]
fn thresholds_decide_leaves() {
    // (readings of `red`, accept, reject) -> the candidate's truth.
    // Two positives: odds .3/.7 · 81 = 34.7, P = .9720.
    let cases: [(&[bool], f64, f64, Truth); 8] = [
        (&[true], 0.95, 0.05, Truth::Undecided),
        (&[true], 0.75, 0.05, Truth::True),
        (&[true, true], 0.95, 0.05, Truth::True),
        (&[true, true], 0.98, 0.05, Truth::Undecided),
        (&[false], 0.95, 0.01, Truth::Undecided),
        (&[true, false], 0.95, 0.25, Truth::Undecided),
        (&[false], 0.95, 0.05, Truth::False),
        (&[false, false], 0.95, 0.01, Truth::False),
    ];
    for (readings, accept, reject, want) in cases {
        let config = EngineConfig {
            accept,
            reject,
            // Each reading from its own place: independent evidence.
            same_place: 0.0,
            ..EngineConfig::default()
        };
        let mut e = engine(NOISY, "red", config);
        e.perceive([ObjectPercept::new("a", "thing").into()])
            .unwrap();
        for (k, &r) in readings.iter().enumerate() {
            let at = Vec2::new(k as f32 * 10.0, 0.0);
            let c = check(&mut e);
            e.report(
                c.action,
                [Percept::Robot { at }, read(&c, Observed::bool(r))],
            )
            .unwrap();
        }
        let truth = e.candidates().next().unwrap().truth;
        assert_eq!(truth, want, "{readings:?} accept {accept} reject {reject}");
    }
}

/// Each setting out of its range is refused when the engine is built, the
/// error naming that setting (the field [`EngineConfig::problem`] names).
#[test]
fn thresholds_are_checked_when_the_engine_is_built() {
    let d = EngineConfig::default;
    let bad: Vec<(&str, EngineConfig)> = vec![
        ("accept", EngineConfig { accept: 0.5, ..d() }),
        ("reject", EngineConfig { reject: 0.5, ..d() }),
        (
            "max_readings",
            EngineConfig {
                max_readings: 0,
                ..d()
            },
        ),
        (
            "repeat_correlation",
            EngineConfig {
                repeat_correlation: 1.5,
                ..d()
            },
        ),
        (
            "same_place",
            EngineConfig {
                same_place: f32::NAN,
                ..d()
            },
        ),
        (
            "accept",
            EngineConfig {
                accept: f64::NAN,
                ..d()
            },
        ),
        (
            "repeat_correlation",
            EngineConfig {
                repeat_correlation: 1.0,
                ..d()
            },
        ),
        (
            "explore_below",
            EngineConfig {
                explore_below: 1.5,
                ..d()
            },
        ),
    ];
    for (field, config) in bad {
        assert_eq!(config.problem().map(|p| p.field), Some(field), "{config:?}");
        let domain = Domain::parse(NOISY).unwrap();
        let q = domain.query("red").unwrap().clone();
        let Err(err) = Engine::builder(domain, q)
            .config(config.clone())
            .try_build()
        else {
            panic!("{config:?} accepted")
        };
        assert_eq!(err.kind(), EngineErrorKind::InvalidConfig, "{field}");
        assert!(err.to_string().starts_with(&format!("{field} = ")), "{err}");
    }
    assert_eq!(d().problem(), None, "the defaults are in range");
}

/// The paper's rule drops a candidate whose mark was not seen from any of
/// its 3 locations; with the mark detector's 15 % misses a single negative
/// leaves the location at P = .1307 and the candidate in play.
#[test]
fn no_candidate_is_eliminated_by_a_single_negative_from_an_unreliable_sensor() {
    // (checks, candidate's truth after 3 negatives, one per location).
    let cases = [
        (CheckMode::Perfect, Truth::False),
        (CheckMode::Bayes, Truth::Undecided),
    ];
    for (checks, want) in cases {
        let config = EngineConfig {
            check_mode: checks,
            ..EngineConfig::default()
        };
        let mut e = engine(NOISY, "marked", config);
        e.perceive([ObjectPercept::new("gb", "gas-bottle").at(Vec2::ZERO).into()])
            .unwrap();
        let mut seen = Vec::new();
        for _ in 0..3 {
            let c = check(&mut e);
            assert!(!seen.contains(&c.args[1]), "{checks:?}: a location twice");
            seen.push(c.args[1].clone());
            e.report(c.action, [read(&c, Observed::bool(false))])
                .unwrap();
            // A single negative never eliminates under the noisy model.
            if checks == CheckMode::Bayes {
                assert_eq!(e.candidates().next().unwrap().truth, Truth::Undecided);
            }
        }
        assert_eq!(e.candidates().next().unwrap().truth, want, "{checks:?}");
        if checks == CheckMode::Bayes {
            // 1 - (1 - .1307)^3 = .3430: still the best (only) candidate.
            let leaf = 0.15 * 0.5 / (0.15 * 0.5 + 0.998 * 0.5);
            let p = 1.0 - (1.0 - leaf) * (1.0 - leaf) * (1.0 - leaf);
            assert!((p_of(&e, "gb") - p).abs() < 1e-9, "{}", p_of(&e, "gb"));
            assert!(matches!(e.next_decision(), Decision::Check(_)));
        } else {
            assert!(
                matches!(e.next_decision(), Decision::Failed(f) if f.kind == FailedKind::NoCandidate)
            );
        }
    }
}

/// What one negative reading does under the bundled paper domain's
/// declared sensors at the default thresholds: the unreliable mark detector
/// and nose keep a likely candidate in play, and so does a misread shape of
/// the likely gas bottle; a reliable reading of an unlikely value decides.
#[test]
fn paper_domain_sensors_on_one_negative() {
    let d = Domain::parse(include_str!("../../../domains/paper.fer")).unwrap();
    let reject = EngineConfig::default().reject;
    // (template, prior of the wanted value, P(f | -), eliminated?)
    let cases = [
        ("look-for-mark", 0.5, 0.130662, false),
        ("smell-of", 0.6, 0.136364, false), // a cup smelling of ethanol
        ("smell-of", 0.2, 0.025641, true),  // a garbage can smelling of ethanol
        ("content-of", 0.4, 0.064516, false),
        ("shape-of", 0.7, 0.044800, false), // a gas bottle misread
        ("shape-of", 0.075, 0.001627, true), // a cup read as something else
    ];
    for (template, prior, want, eliminated) in cases {
        let id = d.template_id(template).unwrap();
        let p = d.sensor(id).at(None).posterior_negative(prior);
        assert!((p - want).abs() < 1e-6, "{template} at {prior}: {p}");
        assert_eq!(p <= reject, eliminated, "{template} at {prior}");
    }
}

#[test]
fn an_undecided_check_is_retried_from_another_location() {
    for &name in ferret_core::strategy::NAMES {
        let mut e = engine_by(NOISY, "marked", EngineConfig::default(), name);
        e.perceive([
            Percept::Robot { at: Vec2::ZERO },
            ObjectPercept::new("gb", "gas-bottle")
                .at(Vec2::new(3.0, 0.0))
                .into(),
        ])
        .unwrap();
        let mut tried = Vec::new();
        for _ in 0..3 {
            let c = check(&mut e);
            tried.push(c.args[1].clone());
            // The robot stays where the undecided look left it.
            let at = e.viewpoints("gb").into_iter().find(|v| v.0 == c.args[1]);
            let at = at.and_then(|v| v.1).unwrap();
            e.report(
                c.action,
                [Percept::Robot { at }, read(&c, Observed::Undecided)],
            )
            .unwrap();
        }
        tried.sort();
        assert_eq!(
            tried,
            ["gb/l1", "gb/l2", "gb/l3"],
            "{name}: every location before any twice"
        );
    }
}

/// Without sensor models no reading is soft, so no candidate is set
/// aside: a likely feature read true leaves an unlikely one to check, and
/// the paper checks it rather than explore.
#[test]
fn a_perfect_reading_never_sets_a_candidate_aside() {
    let src = r#"
        look(?o : object){ robot-actions: (look-at(?o)) }
        feature a(?x : object) by look(?x);
        feature b(?x : object) by look(?x);
        prior a(?x) : 0.5;
        prior b(?x) : 0.05;
        query ab = find(object(?x)):(and <a(?x)>, <b(?x)>).
    "#;
    for checks in [CheckMode::Perfect, CheckMode::Bayes] {
        let config = EngineConfig {
            check_mode: checks,
            ..EngineConfig::default()
        };
        let mut e = engine(src, "ab", config);
        e.perceive([hall(), ObjectPercept::new("o", "thing").into()])
            .unwrap();
        let c = check(&mut e);
        assert_eq!(c.simple_feature, "a", "{checks:?}");
        e.report(c.action, [read(&c, Observed::bool(true))])
            .unwrap();
        assert!(p_of(&e, "o") < 0.1);
        let c = check(&mut e);
        assert_eq!(c.simple_feature, "b", "{checks:?}: checks b, not explore");
    }
}

/// Certain and eliminated candidates do not swamp the others' share of a
/// unique target.
#[test]
fn a_unique_target_keeps_small_probabilities_exact() {
    let src = "target unique;\n".to_owned() + NOISY;
    for tiny in [1e-3, 1e-6, 1e-9] {
        let config = EngineConfig {
            reject: 0.0,
            ..EngineConfig::default()
        };
        let mut e = engine(&src, "red", config);
        let belief = |id: &str, p: f64| Percept::Belief {
            feature: "red".into(),
            args: vec![id.into()],
            value: "true".into(),
            p,
        };
        e.perceive([
            ObjectPercept::new("a", "thing").into(),
            ObjectPercept::new("b", "thing").into(),
            belief("a", 1.0),
            belief("b", tiny),
        ])
        .unwrap();
        assert!(close(p_of(&e, "a"), 1.0) && p_of(&e, "b") == 0.0, "{tiny}");
        // a turns out not to be red after all (a belief, not a reading).
        e.perceive([belief("a", 0.0)]).unwrap();
        assert!(close(p_of(&e, "b"), 1.0), "{tiny}: {}", p_of(&e, "b"));
        assert!(close(p_of(&e, "a"), 0.0));
    }
}

/// Two negatives of the mark detector: from two places they are
/// independent; from the same place the second repeats the first with
/// probability ρ and tells less.
#[test]
fn repeated_looks_from_the_same_place_are_not_independent() {
    let leaf_after = |second: Vec2| {
        let config = EngineConfig {
            reject: 0.001,
            ..EngineConfig::default()
        };
        let mut e = engine(NOISY, "red", config);
        e.perceive([ObjectPercept::new("a", "thing").at(Vec2::ZERO).into()])
            .unwrap();
        for at in [Vec2::new(1.0, 0.0), second] {
            let c = check(&mut e);
            e.report(
                c.action,
                [Percept::Robot { at }, read(&c, Observed::bool(false))],
            )
            .unwrap();
        }
        p_of(&e, "a")
    };
    let odds = |p: f64| p / (1.0 - p);
    let prior = odds(0.3);
    let lr = 0.1 / 0.9;
    let apart = leaf_after(Vec2::new(-1.0, 0.0));
    assert!((odds(apart) - prior * lr * lr).abs() < 1e-9);
    let same = leaf_after(Vec2::new(1.1, 0.0));
    let rho = EngineConfig::default().repeat_correlation;
    let repeat = (rho + (1.0 - rho) * 0.1) / (rho + (1.0 - rho) * 0.9);
    assert!((odds(same) - prior * lr * repeat).abs() < 1e-9);
    assert!(same > apart);
}

/// Without declared sensors, Bayes' rule is the paper's rule: the same
/// decisions, step by step, as the paper-faithful engine (the worlds here
/// never answer u, after which Bayes would try another location first).
#[test]
fn without_sensor_models_bayes_is_the_paper() {
    for seed in 0..40u64 {
        let run = |checks: CheckMode| {
            let config = EngineConfig {
                check_mode: checks,
                ..EngineConfig::default()
            };
            let mut e = common::engine_with("marked-gas-bottle", seed, config);
            let objects = ["a", "b", "c"].map(|id| ObjectPercept::new(id, "x").into());
            e.perceive(objects).unwrap();
            // The world: `b` is the marked gas bottle, seen from l2 only.
            let (end, checks) = common::drive(
                &mut e,
                |c| {
                    let holds = match c.simple_feature.as_str() {
                        "shape" => Observed::Value(
                            if c.candidate == "c" {
                                "box"
                            } else {
                                "gas-bottle"
                            }
                            .into(),
                        ),
                        _ => Observed::bool(c.candidate == "b" && c.args[1] == "b/l2"),
                    };
                    vec![read(c, holds)]
                },
                |_| Vec::new(),
                100,
            );
            let labels: Vec<String> = checks.iter().map(|c| c.leaf.clone()).collect();
            (end, labels, common::snapshot(&e))
        };
        assert_eq!(
            run(CheckMode::Perfect),
            run(CheckMode::Bayes),
            "seed {seed}"
        );
    }
}

/// Blackwell's search: the target is in one of three boxes with
/// probabilities (.5, .3, .2); a look in box i finds it with probability
/// (.6, .9, .8) if it is there and costs (2, 1, 1). The detection-per-cost
/// rule looks in box 2, then 3, then 1; after the first unsuccessful look
/// the posterior is (.684932, .041096, .273973).
#[test]
fn a_unique_target_renormalises_as_in_blackwell() {
    // Each box has one viewpoint; the robot stays at the origin. Costs are
    // the travel to the viewpoint (actions are free), detection the
    // sensor's band at the viewpoint's distance from the box.
    let src = r#"
        target unique;
        look(?b : object, ?l : location){ robot-actions: (move-to(?l);look-at(?b)) }
        feature seen(?b : object, ?l : location) by look(?b, ?l);
        feature here(?b : object) := (or for ?l in locations(?b, 1) : <seen(?b, ?l)>);
        sensor look { when distance <= 0.5 { tpr: 0.9, fpr: 0 },
                      when 0.5 < distance <= 1 { tpr: 0.8, fpr: 0 },
                      otherwise { tpr: 0.6, fpr: 0 } };
        query box = find(object(?x)):(<here(?x)>).
    "#;
    let config = EngineConfig {
        // Keep every box in play however unlikely.
        reject: 1e-6,
        ..EngineConfig::default()
    };
    let mut e = engine_by(src, "box", config, "blackwell");
    // (box, viewpoint, box position): cost 2, 1, 1; distance 2, .5, 1.
    let boxes = [
        ("box-1", Vec2::new(2.0, 0.0), Vec2::new(4.0, 0.0)),
        ("box-2", Vec2::new(0.0, 1.0), Vec2::new(0.0, 1.5)),
        ("box-3", Vec2::new(0.0, -1.0), Vec2::new(0.0, -2.0)),
    ];
    let mut percepts = vec![Percept::Robot { at: Vec2::ZERO }];
    for (id, view, at) in boxes {
        percepts.push(
            ObjectPercept::new(id, "box")
                .at(at)
                .viewpoints(vec![view])
                .into(),
        );
    }
    // Unique-target priors (.5, .3, .2) are odds: P(seen) = π / (1 + π).
    for ((id, ..), prior) in boxes.iter().zip([0.5, 0.3, 0.2]) {
        percepts.push(Percept::Belief {
            feature: "seen".into(),
            args: vec![(*id).into(), format!("{id}/l1")],
            value: "true".into(),
            p: prior / (1.0 + prior),
        });
    }
    e.perceive(percepts).unwrap();
    let shares = |e: &Engine| e.candidates().map(|c| c.target_share).collect::<Vec<_>>();
    let start = shares(&e);
    for (got, want) in start.iter().zip([0.5, 0.3, 0.2]) {
        assert!((got - want).abs() < 1e-12, "{start:?}");
    }
    let mut order = Vec::new();
    let posteriors = [
        [0.684932, 0.041096, 0.273973],
        [0.877193, 0.052632, 0.070175],
    ];
    for k in 0..3 {
        let c = check(&mut e);
        order.push(c.candidate.clone());
        let view = boxes.iter().find(|b| b.0 == c.candidate).unwrap().1;
        e.report(
            c.action,
            [
                Percept::Robot { at: view },
                read(&c, Observed::bool(false)),
                Percept::Robot { at: Vec2::ZERO },
            ],
        )
        .unwrap();
        if let Some(want) = posteriors.get(k) {
            let got = shares(&e);
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-6, "after look {}: {got:?}", k + 1);
            }
            assert!(close(got.iter().sum::<f64>(), 1.0));
        }
    }
    assert_eq!(order, ["box-2", "box-3", "box-1"]);
}

#[test]
fn the_target_model_comes_from_the_domain_or_the_settings() {
    let src = "target unique;\n".to_owned() + NOISY;
    let cases = [
        (NOISY, None, 0.3, 0.3),
        (src.as_str(), None, 0.5, 0.5),
        (NOISY, Some(TargetModel::Unique), 0.5, 0.5),
        (src.as_str(), Some(TargetModel::Independent), 0.3, 0.3),
    ];
    for (domain, target, want_a, want_b) in cases {
        let config = EngineConfig {
            target,
            ..EngineConfig::default()
        };
        let mut e = engine(domain, "red", config);
        e.perceive([
            ObjectPercept::new("a", "thing").into(),
            ObjectPercept::new("b", "thing").into(),
        ])
        .unwrap();
        assert!(
            close(p_of(&e, "a"), want_a),
            "{target:?}: {}",
            p_of(&e, "a")
        );
        assert!(close(p_of(&e, "b"), want_b));
        assert!(e.candidates().all(|c| close(c.p_match, 0.3)));
    }
}

/// Soft elimination: a candidate read negative from every location waits
/// while a sector is unvisited (the robot explores), and comes back once
/// every sector is visited.
#[test]
fn a_candidate_read_everywhere_waits_for_the_unvisited_sectors() {
    let mut e = engine(NOISY, "marked", EngineConfig::default());
    e.perceive([
        hall(),
        ObjectPercept::new("gb", "gas-bottle").at(Vec2::ZERO).into(),
    ])
    .unwrap();
    for _ in 0..3 {
        let c = check(&mut e);
        e.report(c.action, [read(&c, Observed::bool(false))])
            .unwrap();
    }
    assert_eq!(e.candidates().next().unwrap().truth, Truth::Undecided);
    let Decision::Explore(x) = e.next_decision() else {
        panic!("expected exploration, got {:?}", e.next_decision())
    };
    assert_eq!(x.sector, "hall");
    e.report(x.action, []).unwrap();
    // Nothing new in the hall: back to the candidate, a second look.
    let c = check(&mut e);
    assert_eq!(c.candidate, "gb");
}

/// A candidate whose readings made it unlikely (P(c) < explore_below)
/// waits too; one never read does not, whatever its prior.
#[test]
fn an_unlikely_candidate_waits_but_an_unread_one_does_not() {
    // A low reject threshold keeps the box in play: P(c) = .005 · .875.
    let config = EngineConfig {
        reject: 0.001,
        ..EngineConfig::default()
    };
    // (shape read, explore first?)
    let cases = [("box", true), ("gas-bottle", false)];
    for (shape, explores) in cases {
        let mut e = engine(NOISY, "marked-gas-bottle", config.clone());
        e.perceive([
            hall(),
            ObjectPercept::new("o", "thing").with("shape", shape).into(),
        ])
        .unwrap();
        assert_eq!(
            e.candidates().next().unwrap().truth,
            Truth::Undecided,
            "{shape}"
        );
        let d = e.next_decision();
        assert_eq!(
            matches!(d, Decision::Explore(_)),
            explores,
            "{shape}: {d:?}"
        );
    }
    // Never read: P(c) = .2 · .875 is below explore_below = .5, but only
    // readings set a candidate aside.
    let config = EngineConfig {
        explore_below: 0.5,
        ..EngineConfig::default()
    };
    let mut e = engine(NOISY, "marked-gas-bottle", config);
    e.perceive([hall(), ObjectPercept::new("o", "thing").into()])
        .unwrap();
    assert!(matches!(e.next_decision(), Decision::Check(_)));
}

/// Every strategy that weighs probabilities reads the posteriors: after a
/// negative from one location of the unreliable mark detector, whose
/// probability drops to P(f | -), each looks from another location next.
/// (`nearest` weighs only costs; with no robot position every location
/// costs the same to it, so it is left out rather than let a tie-break
/// pass for it.)
#[test]
fn every_strategy_uses_the_posteriors() {
    for &name in ferret_core::strategy::NAMES {
        if name == "nearest" {
            continue;
        }
        let mut e = engine_by(NOISY, "marked", EngineConfig::default(), name);
        e.perceive([ObjectPercept::new("gb", "gas-bottle").at(Vec2::ZERO).into()])
            .unwrap();
        let first = check(&mut e);
        e.report(first.action, [read(&first, Observed::bool(false))])
            .unwrap();
        let leaf = 0.15 * 0.5 / (0.15 * 0.5 + 0.998 * 0.5);
        let p = 1.0 - (1.0 - leaf) * 0.25;
        assert!(
            (p_of(&e, "gb") - p).abs() < 1e-9,
            "{name}: {}",
            p_of(&e, "gb")
        );
        let next = check(&mut e);
        assert_ne!(next.args[1], first.args[1], "{name}");
    }
}

/// A check asked again says where the fact was read or tried before, so
/// that a robot able to choose its pose can take another one.
#[test]
fn a_repeated_check_says_where_it_was_tried() {
    let mut e = engine(NOISY, "red", EngineConfig::default());
    e.perceive([ObjectPercept::new("a", "thing").at(Vec2::ZERO).into()])
        .unwrap();
    let places = [Vec2::new(1.0, 0.0), Vec2::new(0.0, 2.0)];
    let answers = [Observed::Undecided, Observed::bool(true)];
    let mut seen = Vec::new();
    for (at, value) in places.into_iter().zip(answers) {
        let c = check(&mut e);
        seen.push(c.tried_from.clone());
        e.report(c.action, [Percept::Robot { at }, read(&c, value)])
            .unwrap();
    }
    let c = check(&mut e);
    assert_eq!(seen, [vec![], vec![places[0]]]);
    // Decided readings first, then undecided tries.
    assert_eq!(c.tried_from, [places[1], places[0]]);
}

/// Undecided tries from one place list that place once: `tried_from` is
/// where not to stand again, and it grows with the places, not the tries.
#[test]
fn a_place_tried_again_is_listed_once() {
    let config = EngineConfig {
        max_undecided: 10,
        ..EngineConfig::default()
    };
    let mut e = engine(NOISY, "red", config);
    e.perceive([ObjectPercept::new("a", "thing").at(Vec2::ZERO).into()])
        .unwrap();
    let (here, there) = (Vec2::new(1.0, 0.0), Vec2::new(0.0, 2.0));
    for at in [here, here, there, here] {
        let c = check(&mut e);
        e.report(
            c.action,
            [Percept::Robot { at }, read(&c, Observed::Undecided)],
        )
        .unwrap();
    }
    assert_eq!(check(&mut e).tried_from, [here, there]);
}

/// A `Found` says how sure it is: P(complete match) with every leaf at its
/// posterior. One mark seen (TPR .85, FPR .002, prior .5) gives the leaf
/// .85 / .852 ≥ accept, so the search ends; the other two locations are
/// still at their prior, so the answer is a match with probability
/// 1 − (1 − .85/.852) · .5 · .5. The paper-faithful engine takes the
/// reading as the truth: confidence 1. (Issue 9's settings answer at
/// once; the default verifies an answer this unsure first.)
#[test]
fn found_carries_the_answers_confidence() {
    for (config, want) in [
        (EngineConfig::issue9(), 1.0 - (1.0 - 0.85 / 0.852) * 0.25),
        (EngineConfig::paper(), 1.0),
    ] {
        let mut e = engine(NOISY, "marked", config);
        e.perceive([ObjectPercept::new("gb", "gas-bottle").at(Vec2::ZERO).into()])
            .unwrap();
        let c = check(&mut e);
        e.report(c.action, [read(&c, Observed::bool(true))])
            .unwrap();
        let Decision::Found(f) = e.next_decision() else {
            panic!("expected the answer")
        };
        assert!(
            (f.confidence - want).abs() < 1e-12,
            "{} vs {want}",
            f.confidence
        );
    }
}
