//! The generated relational series: every seed gives a valid scenario with
//! exactly one answer, the one a brute-force reading of its objects and
//! relations names, and the engine finds it.

use ferret_sim::{
    EpisodeOptions, Generator, Outcome, RelationsConfig, Scenario, generate_relations, run_episode,
    try_generate_relations,
};

/// The cups of tea on a table whose room is the kitchen, read off the
/// scenario's objects and relations directly.
fn brute_force_answers(s: &Scenario) -> Vec<String> {
    let property = |id: &str, name: &str| {
        s.object(id)
            .and_then(|o| o.properties.get(name).cloned())
            .unwrap_or_default()
    };
    let mut out: Vec<String> = s
        .relations()
        .iter()
        .filter(|r| r.name == "on")
        .filter(|r| s.object(&r.of).is_some_and(|o| o.class == "cup"))
        .filter(|r| property(&r.of, "content") == "tea")
        .filter(|r| s.object(&r.to).is_some_and(|o| o.class == "table"))
        .filter(|r| property(&r.to, "room") == "kitchen")
        .map(|r| r.of.clone())
        .collect();
    out.sort();
    out
}

#[test]
fn every_seed_has_one_answer_the_brute_force_one() {
    let config = RelationsConfig::default();
    for seed in 0..200 {
        let s = generate_relations(&config, seed);
        let answers: Vec<String> = s.answers().iter().map(|a| a.to_string()).collect();
        assert_eq!(answers.len(), 1, "seed {seed}");
        assert_eq!(answers, brute_force_answers(&s), "seed {seed}");
        // The same seed gives the same scenario.
        assert_eq!(
            generate_relations(&config, seed).objects(),
            s.objects(),
            "seed {seed}"
        );
    }
}

#[test]
fn a_cup_chance_outside_the_unit_interval_is_refused() {
    for chance in [-0.1, 1.5, f64::NAN] {
        let config = RelationsConfig {
            cup_chance: chance,
            ..RelationsConfig::default()
        };
        assert!(try_generate_relations(&config, 1).is_err(), "{chance}");
    }
}

/// Seeds 1000.. were never looked at while the series was designed.
#[test]
fn perfect_sensors_find_the_answer_on_fresh_seeds() {
    let g = Generator::Relations(RelationsConfig::default());
    for seed in 1000..1030 {
        let s = g.generate(seed);
        let r = run_episode(&s, seed, &EpisodeOptions::default());
        assert!(
            matches!(&r.outcome, Outcome::Found { correct: true, .. }),
            "seed {seed}: {:?}",
            r.outcome
        );
    }
}
