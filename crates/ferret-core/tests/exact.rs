//! Exact P(candidate) under dependent leaves (issue 13): shared facts and
//! chains of conditional priors, against Eq. (2) under the paper's checks.

use crate::common;

use common::p_of;
use ferret_core::{CheckMode, Engine, EngineConfig, ObjectPercept, Observation, Observed};
use ferret_lang::Domain;

fn engine(src: &str, query: &str, config: EngineConfig) -> Engine {
    let d = Domain::parse(src).unwrap_or_else(|e| panic!("domain checks: {e:#?}"));
    let q = d.query(query).expect("query").clone();
    Engine::builder(d, q).seed(1).config(config).build()
}

fn mode(check_mode: CheckMode) -> EngineConfig {
    EngineConfig {
        check_mode,
        ..EngineConfig::default()
    }
}

const SHAPES: &str = r#"
shape-of(?o : object){ robot-actions: (look-at(?o)) }
smell-of(?o : object){ robot-actions: (smell(?o)) }
feature shape(?x : object) : {gas-bottle, box, cup, garbage-can} by shape-of(?x);
feature smell(?x : object) : {ethanol, garbage, none} by smell-of(?x);
prior smell(?x) = ethanol given shape(?x) { cup: 0.6, garbage-can: 0.2, otherwise: 0.05 };
feature container(?x : object) := (or <shape(?x) = garbage-can>, <shape(?x) = cup>);
sensor shape-of { tpr: 0.9, fpr: 0.03 };
query either = find(object(?x)):(or <shape(?x) = cup>, <shape(?x) = garbage-can>).
query twice = find(object(?x)):(and <shape(?x) = cup>, <shape(?x) = cup>).
query both = find(object(?x)):(and <shape(?x) = cup>, <shape(?x) = box>).
query ethanol-container = find(object(?x)):(and <container(?x)>, <smell(?x) = ethanol>).
"#;

/// Table: (query, Eq. (2) under Perfect, exact under Bayes), each derived
/// by hand from a uniform shape prior (1/4 each) and the smell table.
#[test]
fn shared_facts_are_exact_under_bayes_and_eq2_under_perfect() {
    let cases = [
        // 1 - (3/4)^2 = 7/16; the two values exclude each other: 1/4 + 1/4.
        ("either", 7.0 / 16.0, 0.5),
        // (1/4)^2; the same event twice: 1/4.
        ("twice", 1.0 / 16.0, 0.25),
        // (1/4)^2; two values at once: impossible.
        ("both", 1.0 / 16.0, 0.0),
        // Eq. 2: P(container) = 7/16 times P(ethanol) = .25·(.6 + .2 + .05 + .05) = .225;
        // exact: .25·.6 + .25·.2 = .2.
        ("ethanol-container", 7.0 / 16.0 * 0.225, 0.2),
    ];
    for (query, perfect, bayes) in cases {
        // `exact_probabilities` off: Bayes takes the leaves as independent,
        // which without readings is Eq. (2), the Perfect figure.
        let independent = EngineConfig {
            exact_probabilities: false,
            ..mode(CheckMode::Bayes)
        };
        for (config, want) in [
            (mode(CheckMode::Perfect), perfect),
            (mode(CheckMode::Bayes), bayes),
            (independent, perfect),
        ] {
            let (check_mode, exact) = (config.check_mode, config.exact_probabilities);
            let mut e = engine(SHAPES, query, config);
            e.perceive([ObjectPercept::new("a", "thing").into()])
                .unwrap();
            let got = p_of(&e, "a");
            assert!(
                (got - want).abs() < 1e-12,
                "{query} under {check_mode:?} (exact {exact}): {got}, want {want}"
            );
        }
    }
}

/// A noisy reading enters the joint once: after reading `cup` with a .9 /
/// .03 sensor, P(shape = v) ∝ (1/4)·lik(v), lik = .9 for cup, .03 for the
/// three others; `either` is P(cup) + P(garbage-can) = (.9 + .03) / .99.
#[test]
fn a_reading_updates_the_joint_not_each_leaf() {
    let mut e = engine(SHAPES, "either", mode(CheckMode::Bayes));
    e.perceive([
        ObjectPercept::new("a", "thing").into(),
        Observation::new("shape", &["a"], Observed::from("cup")).into(),
    ])
    .unwrap();
    let want = (0.9 + 0.03) / (0.9 + 3.0 * 0.03);
    let got = p_of(&e, "a");
    assert!((got - want).abs() < 1e-12, "{got} vs {want}");
}

/// Past the enumeration cap (2^16 joint assignments) P(candidate) is Eq. (2)
/// again, as docs/language.md states: 17 boolean facts each read by two
/// leaves make 2^17 assignments. Each fact has prior 1/2, so exact is
/// (1/2)^n and Eq. (2) (1/4)^n; 16 facts (2^16 assignments) are still exact.
#[test]
fn past_the_cap_the_leaves_are_taken_as_independent() {
    for (n, want) in [(16, 0.5f64.powi(16)), (17, 0.25f64.powi(17))] {
        let mut src = String::from("t(?o : object){ robot-actions: (look-at(?o)) }\n");
        let mut leaves = Vec::new();
        for k in 0..n {
            src.push_str(&format!("feature f{k}(?x : object) by t(?x);\n"));
            leaves.push(format!("<f{k}(?x)>, <f{k}(?x)>"));
        }
        src.push_str(&format!(
            "query q = find(object(?x)):(and {}).\n",
            leaves.join(", ")
        ));
        let mut e = engine(&src, "q", mode(CheckMode::Bayes));
        e.perceive([ObjectPercept::new("a", "thing").into()])
            .unwrap();
        let got = p_of(&e, "a");
        assert!(
            (got / want - 1.0).abs() < 1e-9,
            "{n} facts: {got} vs {want}"
        );
    }
}

/// A chain and a prior on two facts: `content` is conditioned on `shape`,
/// and `smell` on both. Uniform shapes; `coffee` takes what `tea` and
/// `ethanol` leave for each shape (.8, .8, .2, .4).
const CHAIN: &str = r#"
shape-of(?o : object){ robot-actions: (look-at(?o)) }
look-into(?o : object){ robot-actions: (look-at(?o)) }
smell-of(?o : object){ robot-actions: (smell(?o)) }
feature shape(?x : object) : {gas-bottle, box, cup, garbage-can} by shape-of(?x);
feature content(?x : object) : {tea, coffee, ethanol} by look-into(?x);
feature smell(?x : object) : {ethanol, none} by smell-of(?x);
prior content(?x) = tea given shape(?x) { cup: 0.7, otherwise: 0.1 };
prior content(?x) = ethanol given shape(?x) { garbage-can: 0.5, otherwise: 0.1 };
prior smell(?x) = ethanol given content(?x), shape(?x) {
    (ethanol, garbage-can): 0.9, (ethanol, cup): 0.8, otherwise: 0.1
};
sensor look-into { tpr: 0.9, fpr: 0.05 };
query sniff = find(object(?x)):(<smell(?x) = ethanol>).
query cup-sniff = find(object(?x)):(and <shape(?x) = cup>, <smell(?x) = ethanol>).
"#;

/// Table: (query, reading of `content`, check mode, P), by hand.
/// P(smell = ethanol | shape) = .1, .1, .17, .5 (e.g. a cup: .7·.1 + .2·.1 +
/// .1·.8), so `sniff` is .87 / 4 under either mode (one leaf: exact either
/// way). `cup-sniff` is .25·.17 exactly, and .25·.2175 by Eq. (2). Reading
/// `ethanol` with a .9 / .05 sensor weighs each (shape, content) by
/// P(content | shape)·lik: Σ w = .88, Σ w·P(ethanol) = .511. A perfect
/// reading makes P(shape | ethanol) = (.1, .1, .1, .5) / .8, so
/// .125·.1·2 + .125·.8 + .625·.9 = .6875.
#[test]
fn chains_and_several_conditioning_facts_are_exact() {
    let cases = [
        ("sniff", None, CheckMode::Bayes, 0.87 / 4.0),
        ("sniff", None, CheckMode::Perfect, 0.87 / 4.0),
        ("cup-sniff", None, CheckMode::Bayes, 0.25 * 0.17),
        ("cup-sniff", None, CheckMode::Perfect, 0.25 * 0.2175),
        ("sniff", Some("ethanol"), CheckMode::Bayes, 0.511 / 0.88),
        ("sniff", Some("ethanol"), CheckMode::Perfect, 0.6875),
    ];
    for (query, reading, check_mode, want) in cases {
        let mut e = engine(CHAIN, query, mode(check_mode));
        e.perceive([ObjectPercept::new("a", "thing").into()])
            .unwrap();
        if let Some(v) = reading {
            e.perceive([Observation::new("content", &["a"], Observed::from(v)).into()])
                .unwrap();
        }
        let got = p_of(&e, "a");
        assert!(
            (got - want).abs() < 1e-12,
            "{query} {reading:?} {check_mode:?}: {got}, want {want}"
        );
    }
}

/// What a strategy reads below the root (issue 13, point 3): the feature
/// `container` of `ethanol-container` and the residual formula's nodes and
/// mega-test. By hand, from the uniform shape prior and the smell table:
/// under Bayes P(container) = 1/4 + 1/4 = 1/2 and the root .2 (above);
/// under Perfect Eq. (2): 7/16 and 7/16 · .225.
#[test]
fn features_and_the_residual_formula_read_the_exact_probabilities() {
    use std::sync::{Arc, Mutex};

    use ferret_core::strategy::{CandidateView, Formula, Pick, Strategy, Ties};

    /// Records (P(container), formula root P, its OR's P, the root's
    /// mega-test P) at the choice of a candidate.
    struct Reader(Arc<Mutex<Vec<f64>>>);
    impl Strategy for Reader {
        fn score(&mut self, _: &ferret_core::strategy::Choice<'_, '_>) -> f64 {
            0.0
        }
        fn best_candidate(&mut self, cs: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
            let container = cs[0]
                .root()
                .open_children()
                .into_iter()
                .find(|f| f.label().starts_with("container"))
                .expect("container is a feature");
            let f = Formula::from_candidates(cs);
            let root = f.candidates()[0].root;
            let or = f.children(root)[0];
            let mega = f.mega_test(root, &|_| 1.0);
            *self.0.lock().unwrap() = vec![
                container.probability(),
                f.node(root).p,
                f.node(or).p,
                mega.p,
            ];
            ties.best(&[0.0])
        }
    }

    let eq2 = 7.0 / 16.0;
    for (check_mode, want) in [
        (CheckMode::Bayes, [0.5, 0.2, 0.5, 0.2]),
        (CheckMode::Perfect, [eq2, eq2 * 0.225, eq2, eq2 * 0.225]),
    ] {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let d = Domain::parse(SHAPES).unwrap();
        let q = d.query("ethanol-container").unwrap().clone();
        let mut e = Engine::builder(d, q)
            .seed(1)
            .config(mode(check_mode))
            .strategy(Reader(seen.clone()))
            .build();
        e.perceive([ObjectPercept::new("a", "thing").into()])
            .unwrap();
        e.next_decision();
        let got = seen.lock().unwrap().clone();
        assert_eq!(got.len(), 4, "{check_mode:?}: the strategy was asked");
        for (k, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                (g - w).abs() < 1e-12,
                "{check_mode:?} item {k}: {g}, want {w}"
            );
        }
    }
}
