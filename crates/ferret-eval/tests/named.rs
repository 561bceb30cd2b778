//! The one scenario lookup of `ferret run` and `ferret.sim.run`:
//! built-ins, `WORKLOAD:SEED`, files, and the errors for anything else.

use ferret_eval::harness::{NamedScenarioError, generated_names, generated_seed, named_scenario};

#[test]
fn names_give_their_scenarios_or_say_why_not() {
    assert_eq!(named_scenario("gas-bottles").unwrap().name(), "gas-bottles");
    // A generated name is the generator's scenario of that seed.
    let s = named_scenario("gen2:5").unwrap();
    let direct = ferret_sim::generate2(&ferret_sim::GeneratorConfig::default(), 5);
    assert_eq!(s.objects(), direct.objects());
    assert!(matches!(
        named_scenario("houses:x"),
        Err(NamedScenarioError::BadSeed { .. })
    ));
    let too_big = named_scenario("houses:18446744073709551616").unwrap_err();
    assert!(
        too_big
            .to_string()
            .contains("from 0 to 18446744073709551615"),
        "{too_big}"
    );
    let unknown = named_scenario("no-such-scenario").unwrap_err();
    assert!(matches!(unknown, NamedScenarioError::Unknown { .. }));
    assert!(
        unknown.to_string().contains("houses-noise:SEED"),
        "{unknown}"
    );
    let file = named_scenario("../../domains/paper.fer").unwrap_err();
    assert!(matches!(file, NamedScenarioError::File(_)), "{file}");
}

#[test]
fn generated_names_and_seeds() {
    let names = generated_names();
    for n in [
        "gen:SEED",
        "gen-noise:SEED",
        "gen2-noise:SEED",
        "houses-noise:SEED",
    ] {
        assert!(names.iter().any(|g| g == n), "{names:?}");
    }
    assert!(!names.iter().any(|g| g.starts_with("depth2")), "{names:?}");
    assert_eq!(generated_seed("houses-noise:12"), Some(12));
    assert_eq!(generated_seed("depth2:12"), None);
    assert_eq!(generated_seed("gas-bottles"), None);
    assert_eq!(generated_seed("gen:x"), None);
}
