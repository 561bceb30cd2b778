//! `Config::engine` (`ferret eval --engine KEY=VALUE`) and
//! `Config::exploration`: settings put on top of every scenario's, with
//! the keys of a scenario file's `[engine]` table.

use ferret_core::{CheckMode, EngineConfig};
use ferret_eval::harness::{self, Config, EpisodeRecord, HarnessErrorKind};
use ferret_sim::{EpisodeOptions, Exploration, generate, run_episode};

fn config(engine: &str) -> Config {
    Config {
        workloads: vec!["gen-noise".into()],
        strategies: vec!["paper".into()],
        checks: vec![CheckMode::Bayes],
        episodes: 40,
        seed: 300,
        engine: engine.to_owned(),
        ..Config::default()
    }
}

fn outcomes(records: &[EpisodeRecord]) -> Vec<(u64, String, Option<u32>)> {
    records
        .iter()
        .map(|r| (r.seed, r.outcome.clone(), r.observations))
        .collect()
}

/// The overrides reach the engine: with issue 9's acceptance and no
/// recovery set by keys, each episode is the one a scenario run with
/// `EngineConfig::issue9()` gives (a second way to the same settings).
#[test]
fn overrides_give_the_settings_they_name() {
    let records = harness::run(&config(
        "accept-answer = 0\nrecover-floor = 1\nexact-probabilities = false\n",
    ))
    .expect("runs");
    assert_eq!(records.len(), 40);
    for r in &records {
        let scenario = generate(&ferret_sim::GeneratorConfig::paper_noise(), r.seed);
        let mut settings = scenario.engine_settings().clone();
        settings.config = EngineConfig {
            check_mode: CheckMode::Bayes,
            target: settings.config.target,
            ..EngineConfig::issue9()
        };
        let scenario = scenario.with_engine(settings).expect("valid");
        let report = run_episode(&scenario, r.seed, &EpisodeOptions::fast());
        assert_eq!(Some(report.observations), r.observations, "seed {}", r.seed);
        assert_eq!(report.outcome.name(), r.outcome, "seed {}", r.seed);
    }
    // And the defaults differ somewhere on these seeds, so the test can fail.
    let default = harness::run(&config("")).expect("runs");
    assert_ne!(outcomes(&default), outcomes(&records));
}

#[test]
fn bad_overrides_are_refused_before_any_work() {
    let table = [
        ("accept-answer = 2\n", "accept-answer"),
        ("recover-floor = 0\n", "recover-floor"),
        ("no-such-key = 1\n", "no-such-key"),
        ("checks = \"perfect\"\n", "--checks"),
        ("target = \"unique\"\n", "--target"),
        ("max-readings = -1\n", "max-readings"),
        ("adapt-sensors = -1\n", "adapt-sensors"),
        ("adapt-sensors = 1e7\n", "adapt-sensors"),
    ];
    for (engine, named) in table {
        let e = config(engine).check().expect_err(engine);
        assert_eq!(e.kind(), HarnessErrorKind::BadSetting, "{engine}");
        assert!(e.kind().is_bad_input());
        assert!(e.to_string().contains(named), "{engine}: {e}");
    }
    for (pairs, says) in [
        (&["accept-answer"][..], "KEY=VALUE"),
        (&["accept=0.99\nreject=0.1"][..], "not a number"),
        (&["[x]=1"][..], "not a setting's name"),
        (&["accept=0.9", "accept=0.5"][..], "`accept` is given twice"),
        (&["checks=bayes"][..], "--checks"),
        (&["target=unique"][..], "--target"),
        (&["accept-answer="][..], "not a number"),
        (
            &["exact-probabilities=yes"][..],
            "not a number, `true` or `false`",
        ),
    ] {
        let pairs: Vec<String> = pairs.iter().map(|p| p.to_string()).collect();
        let e = harness::engine_assignments(&pairs).expect_err(says);
        assert_eq!(e.kind(), HarnessErrorKind::BadSetting);
        assert!(e.to_string().contains(says), "{pairs:?}: {e}");
    }
    assert_eq!(
        harness::engine_assignments(&["accept-answer=0.5".into(), " reject = 0.01".into()])
            .expect("pairs"),
        "accept-answer = 0.5\nreject = 0.01\n"
    );
    // A switch, read by the scenario's [engine] parser.
    assert_eq!(
        harness::engine_assignments(&["exact-probabilities=false".into()]).expect("a switch"),
        "exact-probabilities = false\n"
    );
    config("exact-probabilities = false\n")
        .check()
        .expect("exact-probabilities is a setting");
}

/// Point exploration chosen by the sweep is the scenario's point mode.
#[test]
fn exploration_mode_reaches_the_world() {
    let mut c = config("");
    c.workloads = vec!["houses".into()];
    c.checks = vec![CheckMode::Perfect];
    c.episodes = 12;
    c.exploration = Some(Exploration::Point);
    let point = harness::run(&c).expect("runs");
    c.exploration = Some(Exploration::Coverage);
    let coverage = harness::run(&c).expect("runs");
    c.exploration = None;
    let default = harness::run(&c).expect("runs");
    assert_eq!(outcomes(&coverage), outcomes(&default));
    assert_ne!(outcomes(&point), outcomes(&coverage));
}

/// Records carry the sweep's settings beyond checks and target, and shards
/// of sweeps with different `--engine` or `--exploration` are not merged
/// into one row; without either the records are as before (no field).
#[test]
fn shards_of_different_settings_are_not_merged() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("settings-shards");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut shards = Vec::new();
    for (i, (engine, exploration)) in [
        ("accept-answer = 0\n", None),
        ("", Some(Exploration::Point)),
        ("", None),
    ]
    .into_iter()
    .enumerate()
    {
        let mut c = config(engine);
        c.episodes = 4;
        c.exploration = exploration;
        c.shard = Some(format!("{i}/3").parse().unwrap());
        let records = harness::run(&c).expect("runs");
        let path = harness::write_records(&dir.join(format!("shard-{i}.jsonl")), &records)
            .expect("written");
        shards.push((records, path));
    }
    assert_eq!(shards[0].0[0].settings, "accept-answer = 0");
    assert_eq!(shards[1].0[0].settings, "exploration = point");
    assert_eq!(shards[2].0[0].settings, "");
    assert!(!harness::to_json_lines(&shards[2].0).contains("settings"));
    for (a, b, says) in [
        (0, 1, "`accept-answer = 0` and with `exploration = point`"),
        (
            0,
            2,
            "`accept-answer = 0` and with the scenarios' own settings",
        ),
    ] {
        let e = harness::read_shards(&[shards[a].1.clone(), shards[b].1.clone()])
            .expect_err("different sweeps");
        assert_eq!(e.kind(), HarnessErrorKind::Shard);
        assert!(e.to_string().contains(says), "{e}");
    }
}
