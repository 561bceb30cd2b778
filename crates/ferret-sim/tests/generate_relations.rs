//! The generated relational series: every seed gives a valid scenario with
//! exactly one answer, the one a brute-force reading of its objects and
//! relations names, and the engine finds it.

use ferret_sim::{
    EpisodeOptions, Generator, Outcome, RelationsConfig, RelationsQuery, Scenario,
    generate_relations, run_episode, try_generate_relations,
};

/// The cups holding one of `contents` on a table whose room is the
/// kitchen, read off the scenario's objects and relations directly.
fn brute_force_answers_of(s: &Scenario, contents: &[&str]) -> Vec<String> {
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
        .filter(|r| contents.contains(&property(&r.of, "content").as_str()))
        .filter(|r| s.object(&r.to).is_some_and(|o| o.class == "table"))
        .filter(|r| property(&r.to, "room") == "kitchen")
        .map(|r| r.of.clone())
        .collect();
    out.sort();
    out
}

/// The cups of tea on a kitchen table.
fn brute_force_answers(s: &Scenario) -> Vec<String> {
    brute_force_answers_of(s, &["tea"])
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

/// The hot-drink series: one cup of tea or coffee on a kitchen table, both
/// contents drawn for it, its query's two content leaves reading one fact.
#[test]
fn the_hot_drink_series_has_one_answer_of_either_content() {
    let config = RelationsConfig::default().asking(RelationsQuery::HotDrink);
    let mut contents = std::collections::BTreeSet::new();
    for seed in 0..200 {
        let s = generate_relations(&config, seed);
        assert_eq!(s.name(), format!("relations-shared-{seed}"));
        let answers: Vec<String> = s.answers().iter().map(|a| a.to_string()).collect();
        assert_eq!(answers.len(), 1, "seed {seed}");
        assert_eq!(
            answers,
            brute_force_answers_of(&s, &["tea", "coffee"]),
            "seed {seed}"
        );
        let answer = s.object(&answers[0]).expect("the answer is an object");
        contents.insert(answer.properties["content"].clone());
    }
    assert_eq!(
        contents.into_iter().collect::<Vec<_>>(),
        ["coffee", "tea"],
        "both contents answer in some seed"
    );
    let s = generate_relations(&config, 0);
    assert_eq!(s.query().name(), "kitchen-hot-drink");
    let content = s
        .domain()
        .feature_id("content")
        .expect("the domain has content");
    let text = format!("{:?}", s.query().body());
    let atom = format!("feature: {content:?}, args: [Var(\"x\")]");
    assert_eq!(text.matches(&atom).count(), 2, "{text}");
}

/// Asking the hot drink changes the query and the contents only: the same
/// seed places the same furniture and cups.
#[test]
fn the_hot_drink_series_places_what_the_tea_cup_series_places() {
    let tea = RelationsConfig::default();
    let hot = tea.clone().asking(RelationsQuery::HotDrink);
    for seed in 0..50 {
        let (a, b) = (
            generate_relations(&tea, seed),
            generate_relations(&hot, seed),
        );
        let at = |s: &Scenario| -> Vec<(String, String)> {
            s.objects()
                .iter()
                .map(|o| (o.id.clone(), o.class.clone()))
                .collect()
        };
        assert_eq!(at(&a), at(&b), "seed {seed}");
        assert_eq!(a.relations(), b.relations(), "seed {seed}");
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
