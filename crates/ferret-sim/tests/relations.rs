//! Relations between objects in the simulator: the `[[relation]]` section,
//! the `relation` sensing rule, ground truth through `objects(CLASS)`, and
//! the built-in `kitchen-tea-cup` scenario run with perfect sensors and
//! with paper-noise.

use ferret_sim::{
    EngineSettings, EpisodeOptions, Outcome, ScenarioErrorKind as K, SimEvent, TrueSensor, builtin,
    builtin_source, load, run_episode,
};

const NAME: &str = "kitchen-tea-cup";

/// `relation(of, to)`.
type Relation = (&'static str, &'static str, &'static str);

fn source() -> &'static str {
    builtin_source(NAME).expect("embedded")
}

/// The built-in scenario with `relations` instead of its own `[[relation]]`
/// entries (the section is its last before `[sensors]`).
fn with_relations(relations: &[Relation]) -> String {
    let text = source();
    let start = text.find("[[relation]]").unwrap();
    let end = text.find("[sensors]").unwrap();
    let listed: String = relations
        .iter()
        .map(|(n, a, b)| format!("[[relation]]\nname = \"{n}\"\nargs = [\"{a}\", \"{b}\"]\n\n"))
        .collect();
    format!("{}{listed}{}", &text[..start], &text[end..])
}

/// By hand: the query holds for a cup of tea on a table whose room is the
/// kitchen. Tea: cup-1, cup-3, cup-4; kitchen tables: table-1, table-2.
#[test]
fn ground_truth_follows_the_relations_listed() {
    let cases: &[(&[Relation], &[&str])] = &[
        // The built-in list: cup-3 is on a shelf, cup-4 in the lounge.
        (
            &[
                ("on", "cup-1", "table-1"),
                ("on", "cup-2", "table-2"),
                ("on", "cup-3", "shelf-1"),
                ("on", "cup-4", "table-3"),
            ],
            &["cup-1"],
        ),
        // cup-3 moved onto a kitchen table; cup-2 (coffee) stays out.
        (
            &[
                ("on", "cup-1", "table-1"),
                ("on", "cup-3", "table-2"),
                ("on", "cup-2", "table-1"),
            ],
            &["cup-1", "cup-3"],
        ),
        // No relation at all: no answer.
        (&[], &[]),
        // The other way round is another relation: a table on a cup is not a cup on a table.
        (&[("on", "table-1", "cup-1")], &[]),
        // A relation of another name does not count.
        (&[("under", "cup-1", "table-1")], &[]),
    ];
    for (relations, answers) in cases {
        let s = load(&with_relations(relations), "t.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.answers(), *answers, "{relations:?}");
    }
    assert_eq!(builtin(NAME).unwrap().answers(), ["cup-1"]);
}

#[test]
fn perfect_sensors_find_the_cup_on_the_kitchen_table_every_seed() {
    let s = builtin(NAME).unwrap();
    let options = EpisodeOptions {
        record: true,
        ..Default::default()
    };
    for seed in 0..20 {
        let r = run_episode(&s, seed, &options);
        assert_eq!(
            r.outcome,
            Outcome::Found {
                object: "cup-1".into(),
                correct: true
            },
            "seed {seed}"
        );
        // Some relation was read, and read right.
        let relation_reads: Vec<_> = r
            .sim_events()
            .filter_map(|e| match e {
                SimEvent::Reading {
                    feature,
                    args,
                    value,
                    ..
                } if feature == "on" => Some((args.clone(), value.clone())),
                _ => None,
            })
            .collect();
        assert!(!relation_reads.is_empty(), "seed {seed}");
        for (args, value) in relation_reads {
            let truth = [
                ("cup-1", "table-1"),
                ("cup-2", "table-2"),
                ("cup-4", "table-3"),
            ]
            .iter()
            .any(|(a, b)| args == [*a, *b]);
            assert_eq!(
                value.as_deref(),
                Some(if truth { "true" } else { "false" }),
                "{args:?}"
            );
        }
    }
}

/// With paper-noise (2 % of camera readings wrong, relations included,
/// detections missed) and the noise-aware engine: never a wrong answer,
/// and the cup found on at least 95 % of the seeds.
#[test]
fn paper_noise_finds_it_and_never_answers_a_distractor() {
    let s = builtin(NAME)
        .unwrap()
        .with_sensors(TrueSensor::paper_noise())
        .unwrap()
        .with_engine(EngineSettings::default())
        .unwrap();
    let seeds = 40;
    let mut found = 0;
    for seed in 0..seeds {
        let r = run_episode(&s, seed, &EpisodeOptions::default());
        match &r.outcome {
            Outcome::Found { object, correct } | Outcome::Accepted { object, correct } => {
                assert!(*correct, "seed {seed}: answered {object}");
                found += 1;
            }
            _ => {}
        }
    }
    assert!(found * 100 >= seeds * 95, "found {found} of {seeds}");
}

/// `next-to` is symmetric when its sensing rule says so: listed once, it
/// holds both ways.
#[test]
fn a_symmetric_relation_holds_both_ways() {
    let domain = r#"domain-source = """
look(?o : object){ robot-actions: (look-at(?o)) }
beside(?o : object, ?p : object){ robot-actions: (look-at(?p);look-at(?o)) }
feature shape(?x : object) : {cup, box} by look(?x);
feature next-to(?x : object, ?y : object) by beside(?x, ?y);
query q = find(cup(?x)):(or for ?y in objects(box) : <next-to(?x, ?y)>).
"""
"#;
    let room = |sensing: &str| {
        format!(
            r#"name = "n"
query = "q"
cell = 0.5
map = """
########
#......#
#......#
########
"""
{domain}
[robot]
start = [0.75, 0.75]

[[object]]
id = "cup-1"
class = "cup"
at = [2.25, 0.75]
shape = "cup"

[[object]]
id = "box-1"
class = "box"
at = [2.75, 1.25]
shape = "box"

[[relation]]
name = "next-to"
args = ["box-1", "cup-1"]
{sensing}"#
        )
    };
    let one_way = load(&room(""), "n.toml").unwrap();
    assert!(one_way.answers().is_empty());
    let both = load(
        &room("\n[sensing]\nnext-to = { sensor = \"relation\", symmetric = true }\n"),
        "n.toml",
    )
    .unwrap();
    assert_eq!(both.answers(), ["cup-1"]);
    for seed in 0..5 {
        let r = run_episode(&both, seed, &EpisodeOptions::default());
        assert!(r.success(), "seed {seed}: {:?}", r.outcome);
    }
}

/// Bad relations are refused at their line, with the reason.
#[test]
fn bad_relations_are_refused_at_their_line() {
    let base = with_relations(&[]);
    let cases: &[(&str, K, &str)] = &[
        (
            "[[relation]]\nname = \"on\"\nargs = [\"cup-1\", \"table-9\"]\n",
            K::Invalid,
            "names object `table-9`, which the scenario does not declare",
        ),
        (
            "[[relation]]\nname = \"on\"\nargs = [\"cup-1\", \"cup-1\"]\n",
            K::Invalid,
            "relates an object to itself",
        ),
        (
            "[[relation]]\nname = \"on\"\nargs = [\"cup-1\"]\n",
            K::Invalid,
            "relates two objects, given 1 ids",
        ),
        (
            "[[relation]]\nname = \"on\"\nargs = [\"cup-1\", \"table-1\"]\n\n[[relation]]\nname = \"on\"\nargs = [\"cup-1\", \"table-1\"]\n",
            K::Invalid,
            "is listed twice",
        ),
        (
            "[[relation]]\nname = \"\"\nargs = [\"cup-1\", \"table-1\"]\n",
            K::Invalid,
            "relation name \"\"",
        ),
    ];
    let at = base.find("[sensors]").unwrap();
    let first_line = base[..at].lines().count() + 1;
    for (entry, kind, message) in cases {
        let text = format!("{}{entry}\n{}", &base[..at], &base[at..]);
        let e = load(&text, "t.toml").expect_err(entry);
        assert_eq!(e.kind, *kind, "{entry}: {e}");
        assert!(e.message.contains(message), "{entry}: {e}");
        // The line of the entry's `name` or `args`.
        let entry_lines = first_line..first_line + entry.lines().count();
        assert!(
            entry_lines.contains(&e.line),
            "{entry}: line {} not in {entry_lines:?}",
            e.line
        );
    }
}

/// A `relation` rule reads a boolean feature of two objects.
#[test]
fn a_relation_rule_on_a_feature_that_relates_nothing_is_refused() {
    let text = format!(
        "{}\n[sensing]\nroom = {{ sensor = \"relation\" }}\n",
        source()
    );
    let e = load(&text, "t.toml").expect_err("room is not a relation");
    assert_eq!(e.kind, K::Invalid);
    assert!(
        e.message
            .contains("sensing rule for `room`: `relation` answers true or false"),
        "{e}"
    );
}

/// Every registered strategy runs the relational scenario to the right
/// cup with perfect sensors (the residual formula and the views see the
/// growing trees as they are).
#[test]
fn every_strategy_finds_the_cup_on_the_kitchen_table() {
    let s = builtin(NAME).unwrap();
    for name in ferret_core::strategy::NAMES {
        for seed in 0..5 {
            let strategy = ferret_core::strategy::by_name(name).unwrap();
            let r = ferret_sim::run_episode_with(&s, seed, &EpisodeOptions::default(), strategy);
            assert!(r.success(), "{name} seed {seed}: {:?}", r.outcome);
        }
    }
}
