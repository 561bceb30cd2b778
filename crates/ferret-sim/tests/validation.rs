//! What Scenario::new and the loader refuse, beyond the file format.

use std::sync::Arc;

use ferret_lang::Domain;
use ferret_sim::{
    EpisodeOptions, Outcome, Part, Scenario, ScenarioErrorKind as K, ScenarioParts, builtin,
    run_episode,
};

fn parts_of(s: &Scenario) -> ScenarioParts {
    ScenarioParts {
        name: s.name().to_owned(),
        description: s.description().to_owned(),
        domain: s.domain().clone(),
        query: s.query().clone(),
        map: s.map().clone(),
        sectors: s.sectors().to_vec(),
        objects: s.objects().to_vec(),
        robot: s.robot().clone(),
        sensors: s.sensors().clone(),
        sensing: s.sensing().clone(),
        engine: s.engine_settings().clone(),
    }
}

#[test]
fn the_parts_of_a_scenario_make_it_again() {
    let s = builtin("gas-bottles").unwrap();
    let t = Scenario::new(parts_of(&s)).expect("valid");
    assert_eq!(t.objects(), s.objects());
    assert!(run_episode(&t, 1, &EpisodeOptions::fast()).success());
}

/// A query resolved in another domain is refused, not a panic in the engine.
#[test]
fn a_query_from_another_domain_is_refused() {
    let mut text = String::from("look(?o : object){ robot-actions: (look-at(?o)) }\n");
    for k in 0..30 {
        text.push_str(&format!(
            "feature f{k}(?x : object) : {{p, q, r}} by look(?x);\n"
        ));
    }
    text.push_str("query q = find(object(?x)):(<f29(?x) = r>).\n");
    let other = Domain::parse(&text).expect("checks");
    let s = builtin("gas-bottles").unwrap();
    let mut parts = parts_of(&s);
    parts.query = other.query("q").unwrap().clone();
    let e = Scenario::new(parts).expect_err("the query is not in the paper domain");
    assert_eq!((e.part, e.kind), (Part::Whole, K::Domain), "{}", e.message);
    // Its own domain with it is fine.
    let mut parts = parts_of(&s);
    parts.query = other.query("q").unwrap().clone();
    parts.domain = Arc::new(other);
    parts.sensing.clear();
    let s = Scenario::new(parts).expect("a query of its own domain");
    assert!(!matches!(
        run_episode(&s, 1, &EpisodeOptions::fast()).outcome,
        Outcome::Refused(_)
    ));
}
