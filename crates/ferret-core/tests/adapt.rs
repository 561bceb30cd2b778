//! Sensor adaptation within a search (`EngineConfig::adapt_sensors`): a
//! reading that other readings contradicted makes the sensor trusted less
//! for what follows; without such a contradiction nothing changes.

use crate::common;

use common::p_of;
use ferret_core::{Engine, EngineConfig, ObjectPercept, Observation, Observed, Percept};
use ferret_lang::Domain;

const DOMAIN: &str = r#"
look(?o : object){ robot-actions: (look-at(?o)) }
feature marked(?x : object) by look(?x);
prior marked(?x) : 0.5;
sensor look { tpr: 0.85, fpr: 0.002 };
query marked = find(object(?x)):(<marked(?x)>).
"#;

fn engine(adapt: f64) -> Engine {
    let d = Domain::parse(DOMAIN).unwrap();
    let q = d.query("marked").unwrap().clone();
    let config = EngineConfig {
        adapt_sensors: adapt,
        ..EngineConfig::default()
    };
    let mut e = Engine::builder(d, q).seed(1).config(config).build();
    let objects = ["a", "b", "c"].map(|o| Percept::from(ObjectPercept::new(o, "thing")));
    e.perceive(objects).unwrap();
    e
}

fn read(e: &mut Engine, object: &str, value: bool) {
    e.perceive([Observation::new("marked", &[object], Observed::bool(value)).into()])
        .unwrap();
}

/// `a` read −, −, −, +. After the third negative each negative is settled
/// by the other two (P(marked) = .5 · .15² / (.5 · .15² + .5 · .998²) =
/// .0221 ≤ reject): three true negatives. Then, without the positive, the
/// three negatives leave .0034 ≤ reject: the positive was a false positive
/// (and without one negative the rest, −, −, +, leave .9057: nothing more
/// counts). With the declared rates worth 5 readings,
/// fpr = (5 · .002 + 1) / (5 + 4) = .112222, and one positive of `b` gives
/// .85 / (.85 + .112222) = .883372, undecided, instead of
/// .85 / (.85 + .002) = .997653, which is past `accept` (.99): `b`'s leaf
/// is decided and its P is 1.
#[test]
fn a_contradicted_positive_makes_the_next_one_count_for_less() {
    let table = [(0.0, 1.0), (5.0, 0.85 / (0.85 + 1.01 / 9.0))];
    for (adapt, want) in table {
        let mut e = engine(adapt);
        for v in [false, false, false, true] {
            read(&mut e, "a", v);
        }
        read(&mut e, "b", true);
        let got = p_of(&e, "b");
        assert!(
            (got - want).abs() < 1e-9,
            "adapt {adapt}: {got} against {want}"
        );
    }
}

/// Readings that agree (each fact read once, or confirmed by itself) teach
/// nothing: the same posteriors with and without adaptation.
#[test]
fn agreeing_readings_change_nothing() {
    let mut plain = engine(0.0);
    let mut adapting = engine(20.0);
    for e in [&mut plain, &mut adapting] {
        read(e, "a", false);
        read(e, "b", true);
        read(e, "c", false);
        read(e, "c", false);
    }
    for o in ["a", "b", "c"] {
        assert_eq!(p_of(&plain, o), p_of(&adapting, o), "{o}");
    }
}
