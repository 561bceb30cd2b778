//! `sensor_margin`: the engine believes its checks `m` times as
//! error-prone as declared, in the Bayes update and in what strategies
//! read; perfect checks (the paper) are untouched.

use crate::common;

use common::p_of;
use ferret_core::{
    Decision, Engine, EngineConfig, ObjectPercept, Observation, Observed, Percept, Vec2,
};
use ferret_lang::Domain;

/// `red`: prior .3 read by a .9 / .1 sensor; the paper's mark detector.
const NOISY: &str = r#"
look(?o : object){ robot-actions: (look-at(?o)) }
look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
feature red(?x : object) by look(?x);
prior red(?x) : 0.3;
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
prior observed-mark(?x, ?l) : 0.5;
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
sensor look { tpr: 0.9, fpr: 0.1 };
sensor look-for-mark { tpr: 0.85, fpr: 0.002 };
cost move-to = 2;
cost look-at = 1;
query red = find(object(?x)):(<red(?x)>).
query marked = find(object(?x)):(<marked(?x)>).
"#;

fn engine(query: &str, config: EngineConfig, strategy: &str) -> Engine {
    let d = Domain::parse(NOISY).expect("domain checks");
    let q = d.query(query).expect("query").clone();
    Engine::builder(d, q)
        .seed(3)
        .config(config)
        .boxed_strategy(ferret_core::strategy::by_name(strategy).expect("a strategy"))
        .build()
}

fn check(e: &mut Engine) -> ferret_core::Check {
    match e.next_decision() {
        Decision::Check(c) => c,
        other => panic!("expected a check, got {other:?}"),
    }
}

fn read(c: &ferret_core::Check, value: Observed) -> Percept {
    let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
    Observation::new(&c.simple_feature, &args, value).into()
}

fn margin(m: f64, base: EngineConfig) -> EngineConfig {
    EngineConfig {
        sensor_margin: m,
        ..base
    }
}

#[test]
fn the_bayes_update_uses_the_rates_with_the_margin() {
    // m = 2: tpr .9 → .8, fpr .1 → .2. P(red | +) = .8·.3 / (.8·.3 + .2·.7)
    // = .631579; P(red | -) = .2·.3 / (.2·.3 + .8·.7) = .096774. At m = 1
    // the declared rates: .794118 and .045455 (docs/noise.md).
    let cases = [
        (2.0, true, 0.24 / 0.38),
        (2.0, false, 0.06 / 0.62),
        (1.0, true, 0.794118),
        (1.0, false, 0.045455),
    ];
    for (m, positive, want) in cases {
        let mut e = engine("red", margin(m, EngineConfig::default()), "paper");
        e.perceive([ObjectPercept::new("a", "thing").into()])
            .unwrap();
        let c = check(&mut e);
        e.report(c.action, [read(&c, Observed::bool(positive))])
            .unwrap();
        assert!(
            (p_of(&e, "a") - want).abs() < 1e-6,
            "m {m}, {positive}: {}",
            p_of(&e, "a")
        );
    }
}

#[test]
fn an_answers_confidence_is_taken_at_the_believed_rates() {
    // One mark seen, m = 2: tpr .7, fpr .004; the leaf is at .7 / .704
    // (≥ accept .99, decided), the two other locations at .5: the answer
    // is a match with P = 1 − (1 − .7/.704) · .25. Perfect checks: 1.
    for (config, want) in [
        (
            margin(2.0, EngineConfig::issue9()),
            1.0 - (1.0 - 0.7 / 0.704) * 0.25,
        ),
        (
            margin(1.0, EngineConfig::issue9()),
            1.0 - (1.0 - 0.85 / 0.852) * 0.25,
        ),
        (margin(3.0, EngineConfig::paper()), 1.0),
    ] {
        let mut e = engine("marked", config, "paper");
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

/// The paper-faithful engine makes the same decisions whatever the margin:
/// the same script of readings gives the same decisions, one by one.
#[test]
fn perfect_checks_ignore_the_margin() {
    let script = [false, true, false, true, true];
    let run = |m: f64| {
        let mut e = engine("marked", margin(m, EngineConfig::paper()), "blackwell");
        e.perceive([
            ObjectPercept::new("a", "gas-bottle").at(Vec2::ZERO).into(),
            ObjectPercept::new("b", "gas-bottle")
                .at(Vec2::new(3.0, 0.0))
                .into(),
        ])
        .unwrap();
        let mut decisions = vec![];
        for &value in &script {
            let d = e.next_decision();
            decisions.push(format!("{d:?}"));
            let Decision::Check(c) = d else { break };
            e.report(c.action, [read(&c, Observed::bool(value))])
                .unwrap();
        }
        decisions.push(format!("{:?}", e.next_decision()));
        decisions
    };
    let one = run(1.0);
    assert!(one.len() > 2, "{one:?}");
    assert_eq!(run(3.0), one);
    assert_eq!(run(100.0), one);
}

#[test]
fn a_margin_out_of_range_is_refused() {
    for m in [0.5, 0.0, -1.0, 100.5, f64::NAN, f64::INFINITY] {
        let p = margin(m, EngineConfig::default())
            .problem()
            .expect("refused");
        assert_eq!(p.field, "sensor_margin", "{m}");
        assert!(p.what.contains("[1, 100]"), "{}", p.what);
    }
    for m in [1.0, 1.5, 100.0] {
        assert_eq!(margin(m, EngineConfig::default()).problem(), None, "{m}");
    }
}
