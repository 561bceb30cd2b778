//! The evaluation harness: determinism, sharding, the Wilson interval,
//! success on perfect sensors, cost / optimum on instance families, the
//! checks axis.

use ferret_core::CheckMode;
use ferret_eval::harness::{
    self, Config, EpisodeRecord, HarnessErrorKind, Shard, Summary, Z95, wilson,
};
use ferret_lang::model::TargetModel;

fn config(workloads: &[&str], strategies: &[&str], episodes: u64) -> Config {
    Config {
        workloads: workloads.iter().map(|s| s.to_string()).collect(),
        strategies: strategies.iter().map(|s| s.to_string()).collect(),
        episodes,
        seed: 1,
        ..Config::default()
    }
}

const ALL: &[&str] = &[
    "gas-bottles",
    "ethanol",
    "gen",
    "gen-noise",
    "gen-noise-harsh",
    "depth2",
    "depth3",
    "travel",
];

#[test]
fn wilson_interval_table() {
    // (successes, n, low, high), three decimals.
    let table = [
        (8, 10, 0.490, 0.943),
        (0, 10, 0.000, 0.278),
        (10, 10, 0.722, 1.000),
        (5, 10, 0.237, 0.763),
        (1, 1, 0.207, 1.000),
        (50, 100, 0.404, 0.596),
        (95, 100, 0.888, 0.978),
    ];
    for (k, n, lo, hi) in table {
        let (l, h) = wilson(k, n, Z95);
        assert!((l - lo).abs() < 5e-4, "{k}/{n}: low {l}, want {lo}");
        assert!((h - hi).abs() < 5e-4, "{k}/{n}: high {h}, want {hi}");
    }
    assert_eq!(wilson(0, 0, Z95), (0.0, 1.0));
}

/// The workloads run only when named: generated series 2 and homes, and
/// the relational scenario and series.
const NAMED_ONLY: &[&str] = &[
    "gen2",
    "gen2-noise",
    "houses",
    "houses-noise",
    "kitchen-tea-cup",
    "relations",
    "relations-noise",
    "relations-shared",
    "relations-shared-noise",
];

#[test]
fn every_workload_and_strategy_is_known() {
    assert_eq!(harness::default_workload_names(), ALL);
    let every: Vec<&str> = ALL.iter().chain(NAMED_ONLY).copied().collect();
    assert_eq!(harness::workload_names(), every);
    for w in every {
        assert!(harness::workload(w).is_some(), "{w}");
    }
    let names = harness::strategy_names();
    for s in [
        "paper",
        "paper-ordered",
        "nearest",
        "ratio",
        "utility",
        "infogain",
        "rollout",
        "planner",
        "static-ratio",
    ] {
        assert!(names.contains(&s), "{s} in {names:?}");
    }
    for s in &names {
        let info = harness::by_name(s).unwrap();
        assert!(info.engine || info.instance.is_some(), "{s} runs somewhere");
        assert_eq!(info.instance.is_none(), *s == "utility", "{s}");
        assert_eq!(info.engine, harness::engine_strategy(s).is_some(), "{s}");
    }
}

#[test]
fn unknown_names_list_the_known_ones() {
    let e = harness::run(&config(&["gas-bottle"], &["paper"], 1)).unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::UnknownWorkload);
    assert!(e.message().contains("`gas-bottle`"), "{e}");
    assert!(
        e.message()
            .contains("gas-bottles, ethanol, gen, gen-noise, gen-noise-harsh"),
        "{e}"
    );
    let e = harness::run(&config(&["gen"], &["papr"], 1)).unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::UnknownStrategy);
    assert!(
        e.message().contains("paper, paper-ordered, nearest, ratio"),
        "{e}"
    );
}

#[test]
fn shard_parsing() {
    assert_eq!(
        "1/4".parse::<Shard>().unwrap(),
        Shard { index: 1, count: 4 }
    );
    for bad in ["4/4", "0/0", "1", "a/b", "-1/3", ""] {
        let e = bad.parse::<Shard>().unwrap_err();
        assert_eq!(e.kind(), HarnessErrorKind::BadShard, "{bad}");
    }
}

#[test]
fn merged_shards_give_the_unsharded_summary() {
    let base = config(ALL, &["paper", "nearest", "ratio"], 6);
    let whole = harness::run(&base).unwrap();
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("harness-shards");
    let _ = std::fs::remove_dir_all(&dir);
    let mut files = vec![];
    let mut total = 0;
    for i in 0..3 {
        let c = Config {
            shard: Some(Shard { index: i, count: 3 }),
            ..base.clone()
        };
        let part = harness::run(&c).unwrap();
        // 8 workloads × 6 episodes, numbered workload-major: each shard
        // holds 2 episodes of every workload; a scenario episode gives 3
        // strategies × 2 checks records, an instance episode 3.
        assert_eq!(part.len(), 5 * 2 * 6 + 3 * 2 * 3, "shard {i}");
        total += part.len();
        let path = dir.join(harness::shard_file_name(i, 3));
        harness::write_records(&path, &part).unwrap();
        files.push(path);
    }
    assert_eq!(total, whole.len());
    let merged = harness::read_shards(&files).unwrap();
    let strip = |rs: &[EpisodeRecord]| {
        rs.iter()
            .map(|r| EpisodeRecord {
                wall_us: 0.0,
                ..r.clone()
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&merged), strip(&whole));
    assert_eq!(
        Summary::from_records(&merged).without_timing(),
        Summary::from_records(&whole).without_timing()
    );
    // The same file twice overlaps.
    let e = harness::read_shards(&[files[0].clone(), files[0].clone()]).unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::Shard);
    assert!(e.message().contains("appears twice"), "{e}");
}

#[test]
fn same_seed_same_summary_whatever_the_threads() {
    let one = Config {
        threads: Some(1),
        ..config(
            &["gas-bottles", "gen-noise", "depth3"],
            &["paper", "nearest"],
            8,
        )
    };
    let two = Config {
        threads: Some(2),
        ..one.clone()
    };
    let a = Summary::from_records(&harness::run(&one).unwrap());
    let b = Summary::from_records(&harness::run(&two).unwrap());
    let c = Summary::from_records(&harness::run(&two).unwrap());
    assert_eq!(a.without_timing(), b.without_timing());
    assert_eq!(b.without_timing(), c.without_timing());
    // 2 strategies × 2 checks on each scenario workload, 2 on the instances.
    assert_eq!(a.rows.len(), 10);
    // A different seed gives a different sweep.
    let d = Summary::from_records(&harness::run(&Config { seed: 99, ..two }).unwrap());
    assert_ne!(a.without_timing(), d.without_timing());
}

#[test]
fn common_random_numbers_every_strategy_sees_every_seed() {
    let records = harness::run(&config(&["gen", "depth2"], &["paper", "nearest"], 5)).unwrap();
    for (w, checks) in [
        ("gen", &["perfect", "bayes"][..]),
        ("depth2", &["perfect"][..]),
    ] {
        for s in ["paper", "nearest"] {
            for c in checks {
                let seeds: Vec<u64> = records
                    .iter()
                    .filter(|r| r.workload == w && r.strategy == s && r.checks == *c)
                    .map(|r| r.seed)
                    .collect();
                assert_eq!(seeds, vec![1, 2, 3, 4, 5], "{w} {s} {c}");
            }
        }
    }
    // Instances are exact and checks-independent: run once, as perfect.
    assert!(
        records
            .iter()
            .filter(|r| r.workload == "depth2")
            .all(|r| r.checks == "perfect")
    );
    // Instances of one seed share one optimum across strategies.
    for seed in 1..=5 {
        let opts: Vec<f64> = records
            .iter()
            .filter(|r| r.workload == "depth2" && r.seed == seed)
            .map(|r| r.optimum.unwrap())
            .collect();
        assert_eq!(opts.len(), 2);
        assert_eq!(opts[0], opts[1]);
    }
}

#[test]
fn perfect_sensors_paper_always_succeeds() {
    let records = harness::run(&config(&["gen"], &["paper"], 40)).unwrap();
    let s = Summary::from_records(&records);
    for checks in ["perfect", "bayes"] {
        let row = s.row_with("gen", "paper", checks).unwrap();
        assert_eq!(row.episodes, 40);
        assert_eq!(row.successes, 40, "{checks}\n{}", s.to_table());
        assert_eq!(row.success_rate, 1.0);
        assert!(row.cost_ratio.is_none());
        // The mean over the records, recomputed; each successful episode
        // read at least one fact, and each reading came from a decision.
        let recs: Vec<&EpisodeRecord> = records
            .iter()
            .filter(|r| r.strategy == "paper" && r.checks == checks)
            .collect();
        let obs: Vec<u32> = recs.iter().map(|r| r.observations.unwrap()).collect();
        let mean = f64::from(obs.iter().sum::<u32>()) / 40.0;
        assert!((row.mean_observations.unwrap() - mean).abs() < 1e-12);
        for r in &recs {
            let o = r.observations.unwrap();
            assert!(o >= 1 && o <= r.decisions.unwrap(), "{r:?}");
        }
    }
    assert_eq!(s.row("gen", "paper").unwrap().checks, "perfect");
}

#[test]
fn no_strategy_beats_the_optimum_and_ratio_is_optimal_at_depth_two() {
    let names = harness::strategy_names();
    let records = harness::run(&Config {
        strategies: names.iter().map(|s| s.to_string()).collect(),
        ..config(&["depth2", "depth3", "travel"], &[], 12)
    })
    .unwrap();
    let summary = Summary::from_records(&records);
    for r in &records {
        let q = r.cost_ratio().unwrap();
        assert!(
            q >= 1.0 - 1e-9,
            "{} {} seed {}: {q}",
            r.workload,
            r.strategy,
            r.seed
        );
        assert_eq!(r.kind, "instance");
        assert!(r.success);
    }
    for r in records
        .iter()
        .filter(|r| r.workload == "depth2" && r.strategy == "ratio")
    {
        let q = r.cost_ratio().unwrap();
        assert!((q - 1.0).abs() < 1e-9, "ratio, depth2 seed {}: {q}", r.seed);
    }
    let row = summary.row("depth2", "ratio").unwrap();
    assert_eq!(row.optimal, Some(12));
    assert_eq!(row.method, "engine-bridge");
    assert_eq!(
        summary.row("depth2", "static-ratio").unwrap().method,
        "reference-policy"
    );
    for w in ["depth2", "depth3", "travel"] {
        for s in ["paper", "ratio"] {
            assert_eq!(summary.row(w, s).unwrap().episodes, 12, "{w} {s}");
        }
    }
}

#[test]
fn records_round_trip_as_json_lines() {
    let records = harness::run(&config(&["ethanol", "travel"], &["paper"], 3)).unwrap();
    let text = harness::to_json_lines(&records);
    assert_eq!(text.lines().count(), records.len());
    assert_eq!(harness::from_json_lines(&text).unwrap(), records);
    let e = harness::from_json_lines("{\"workload\": 1}\n").unwrap_err();
    assert_eq!(e.0, 1);
}

#[test]
fn outputs_are_written() {
    let records =
        harness::run(&config(&["gas-bottles", "depth2"], &["paper", "ratio"], 3)).unwrap();
    let summary = Summary::from_records(&records);
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("harness-out");
    let _ = std::fs::remove_dir_all(&dir);
    let written = harness::write_outputs(&dir, &records, &summary).unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "summary.csv",
            "summary.json",
            "episodes.jsonl",
            "calibration.csv",
            "success.svg",
            "success.png",
            "cost-ratio.svg",
            "cost-ratio.png",
            "calibration.svg",
            "calibration.png"
        ]
    );
    let csv = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), harness::CSV_COLUMNS.join(","));
    assert_eq!(csv.lines().count(), 1 + summary.rows.len());
    let json: Summary =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json.rows.len(), summary.rows.len());
    let png = std::fs::read(dir.join("success.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.join("cost-ratio.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("ratio"));
}

#[test]
fn the_planner_reports_replans_and_the_others_do_not() {
    let records = harness::run(&config(
        &["gas-bottles", "depth2"],
        &["paper", "planner"],
        3,
    ))
    .unwrap();
    let summary = Summary::from_records(&records);
    // On an instance the candidates never change and the bridge's engines
    // share one plan: exactly one replan per episode.
    assert_eq!(
        summary.row("depth2", "planner").unwrap().planner_replans,
        Some(1.0)
    );
    // In a scenario it replans at some decisions, at least the first.
    for r in records
        .iter()
        .filter(|r| r.workload == "gas-bottles" && r.strategy == "planner")
    {
        let k = r.planner_replans.unwrap();
        assert!(k >= 1 && k <= u64::from(r.decisions.unwrap()), "{r:?}");
    }
    for w in ["gas-bottles", "depth2"] {
        let p = summary.row(w, "planner").unwrap();
        assert!(p.planner_time_ms.is_some(), "{w}");
        let q = summary.row(w, "paper").unwrap();
        assert_eq!(q.planner_replans, None, "{w}");
    }
    // Scenario rows record the engine; static-ratio has no engine counterpart.
    let r = harness::run(&config(&["ethanol"], &["static-ratio", "paper"], 2)).unwrap();
    assert!(
        r.iter()
            .all(|r| r.strategy == "paper" && r.method == "engine")
    );
}

/// Under paper-noise the (strategy, checks) pairs run on the same 20 seeds:
/// a bayes row and a perfect row, each row's observations against the
/// paper-faithful row's.
#[test]
fn gen_noise_has_a_bayes_row_and_a_perfect_row() {
    let records = harness::run(&config(&["gen-noise"], &["paper", "blackwell"], 20)).unwrap();
    assert_eq!(records.len(), 80);
    let summary = Summary::from_records(&records);
    let rows: Vec<(&str, &str)> = summary
        .rows
        .iter()
        .map(|r| (r.strategy.as_str(), r.checks.as_str()))
        .collect();
    assert_eq!(
        rows,
        [
            ("paper", "perfect"),
            ("paper", "bayes"),
            ("blackwell", "perfect"),
            ("blackwell", "bayes")
        ],
        "{}",
        summary.to_table()
    );
    let paper = summary.row_with("gen-noise", "paper", "perfect").unwrap();
    let bayes = summary.row_with("gen-noise", "paper", "bayes").unwrap();
    assert_eq!((paper.episodes, bayes.episodes), (20, 20));
    assert_eq!(paper.obs_vs_paper, Some(1.0));
    let ratio = bayes.mean_observations.unwrap() / paper.mean_observations.unwrap();
    assert_eq!(bayes.obs_vs_paper, Some(ratio));
    for (i, r) in records.iter().enumerate() {
        assert_eq!(r.seed, 1 + i as u64 / 4, "common random numbers");
    }
    let table = summary.to_table();
    assert!(
        table.contains("checks") && table.contains("obs/paper"),
        "{table}"
    );
    assert!(table.contains("paper      bayes"), "{table}");
    let csv = summary.to_csv();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let line: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(line[col("checks")], "bayes");
    assert_eq!(line[col("obs_vs_paper")], format!("{ratio}"));
    let json: Summary = serde_json::from_str(&summary.to_json()).unwrap();
    assert_eq!(json.rows[1].checks, "bayes");
    assert_eq!(json.rows[1].obs_vs_paper, Some(ratio));
}

/// Without the paper-faithful row there is nothing to compare with.
#[test]
fn obs_vs_paper_is_empty_without_the_paper_faithful_row() {
    let records = harness::run(&Config {
        checks: vec![CheckMode::Bayes],
        ..config(&["gas-bottles", "depth2"], &["paper", "nearest"], 3)
    })
    .unwrap();
    let summary = Summary::from_records(&records);
    assert!(
        summary
            .row_with("gas-bottles", "paper", "perfect")
            .is_none()
    );
    for r in &summary.rows {
        assert_eq!(
            r.obs_vs_paper, None,
            "{} {} {}",
            r.workload, r.strategy, r.checks
        );
    }
    // The instance workloads still run, as perfect.
    assert!(summary.row_with("depth2", "paper", "perfect").is_some());
    let csv = summary.to_csv();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "obs_vs_paper").unwrap();
    for line in csv.lines().skip(1) {
        assert_eq!(line.split(',').nth(col), Some(""), "{line}");
    }
    assert!(summary.to_json().contains("\"obs_vs_paper\": null"));
}

#[test]
fn checks_and_target_names_parse() {
    assert_eq!(
        harness::parse_checks("perfect").unwrap(),
        CheckMode::Perfect
    );
    assert_eq!(harness::parse_checks("bayes").unwrap(), CheckMode::Bayes);
    let e = harness::parse_checks("fuzzy").unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::BadSetting);
    assert!(
        e.message().contains("`fuzzy`; known: perfect, bayes"),
        "{e}"
    );
    assert_eq!(
        harness::parse_target("unique").unwrap(),
        Some(TargetModel::Unique)
    );
    assert_eq!(
        harness::parse_target("independent").unwrap(),
        Some(TargetModel::Independent)
    );
    assert_eq!(harness::parse_target("domain").unwrap(), None);
    let e = harness::parse_target("single").unwrap_err();
    assert!(
        e.message().contains("known: independent, unique, domain"),
        "{e}"
    );
    for c in [CheckMode::Perfect, CheckMode::Bayes] {
        assert_eq!(harness::parse_checks(harness::checks_name(c)).unwrap(), c);
    }
    let e = harness::run(&Config {
        checks: vec![],
        ..config(&["gen"], &["paper"], 1)
    })
    .unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::Empty);
}

/// `target` reaches the engine: a unique target changes what the
/// noise-aware engine does on some seed, and the records stay comparable.
#[test]
fn the_target_model_reaches_the_scenario_episodes() {
    let run = |target| {
        harness::run(&Config {
            checks: vec![CheckMode::Bayes],
            target,
            ..config(&["gen-noise"], &["blackwell"], 10)
        })
        .unwrap()
    };
    let strip = |rs: Vec<EpisodeRecord>| {
        rs.into_iter()
            .map(|r| (r.seed, r.outcome, r.observations, r.decisions))
            .collect::<Vec<_>>()
    };
    let independent = strip(run(Some(TargetModel::Independent)));
    let unique = strip(run(Some(TargetModel::Unique)));
    assert_eq!(independent.len(), 10);
    assert_ne!(independent, unique);
    // `None` keeps the scenario's: the paper domain declares no target, so
    // its candidates are independent.
    assert_eq!(strip(run(None)), independent);
}

/// Shards of different sweeps never merge: another target model, or other
/// checks on some seeds, are refused with the reason.
#[test]
fn shards_of_different_sweeps_are_refused() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("harness-sweeps");
    let _ = std::fs::remove_dir_all(&dir);
    let base = Config {
        workloads: vec!["gen-noise".into()],
        ..config(ALL, &["paper"], 4)
    };
    let shard = |name: &str, i: u64, c: Config| {
        let c = Config {
            shard: Some(Shard { index: i, count: 2 }),
            ..c
        };
        let path = dir.join(name);
        harness::write_records(&path, &harness::run(&c).unwrap()).unwrap();
        path
    };
    let unique = Config {
        target: Some(TargetModel::Unique),
        ..base.clone()
    };
    let bayes_only = Config {
        checks: vec![CheckMode::Bayes],
        ..base.clone()
    };
    // (second shard's sweep, what the refusal says)
    let cases = [
        (unique, "target model"),
        (bayes_only, "strategies, checks or mismatch factors differ"),
    ];
    let first = shard("a.jsonl", 0, base.clone());
    for (k, (other, why)) in cases.into_iter().enumerate() {
        let second = shard(&format!("b{k}.jsonl"), 1, other);
        let e = harness::read_shards(&[first.clone(), second]).unwrap_err();
        assert_eq!(e.kind(), HarnessErrorKind::Shard);
        assert!(e.message().contains(why), "{e}");
    }
    // The matching second shard merges.
    let second = shard("c.jsonl", 1, base);
    assert_eq!(harness::read_shards(&[first, second]).unwrap().len(), 4 * 2);
}

#[test]
fn settings_out_of_range_are_refused_naming_the_option_and_the_limit() {
    use harness::{FAMILY_MAX_TESTS, MAX_EPISODES, MAX_THREADS, Setting};
    let base = || config(&["depth2"], &["ratio"], 1);
    let cases: Vec<(Config, Setting, &str)> = vec![
        (
            Config {
                episodes: 0,
                ..base()
            },
            Setting::Episodes,
            "--episodes 0",
        ),
        (
            Config {
                episodes: MAX_EPISODES + 1,
                ..base()
            },
            Setting::Episodes,
            "MAX_EPISODES",
        ),
        (
            Config {
                threads: Some(0),
                ..base()
            },
            Setting::Threads,
            "--threads 0",
        ),
        (
            Config {
                threads: Some(MAX_THREADS + 1),
                ..base()
            },
            Setting::Threads,
            "MAX_THREADS",
        ),
        (
            Config {
                family_tests: 0,
                ..base()
            },
            Setting::FamilyTests,
            "--tests 0",
        ),
        // 65 used to panic in the generator.
        (
            Config {
                family_tests: 65,
                ..base()
            },
            Setting::FamilyTests,
            "--tests 65",
        ),
        (
            Config {
                family_tests: FAMILY_MAX_TESTS + 1,
                ..base()
            },
            Setting::FamilyTests,
            "FAMILY_MAX_TESTS",
        ),
    ];
    for (c, setting, needle) in cases {
        for e in [c.check().unwrap_err(), harness::run(&c).unwrap_err()] {
            assert_eq!(e.kind(), HarnessErrorKind::OutOfRange(setting), "{e}");
            assert!(e.message().contains(needle), "{needle}: {e}");
        }
    }
    // At the limit the family runs, and its instances have that many tests.
    let c = Config {
        family_tests: FAMILY_MAX_TESTS,
        ..config(&["depth2"], &["static-ratio"], 1)
    };
    c.check().unwrap();
    let family = match harness::workload_with("depth2", FAMILY_MAX_TESTS)
        .unwrap()
        .source
    {
        harness::Source::Family(f) => f,
        _ => unreachable!("depth2 is a family"),
    };
    assert_eq!(
        harness::draw_instance(&family, 1).unwrap().tests().len(),
        FAMILY_MAX_TESTS
    );
    // A bad name is refused by the same check.
    let c = config(&["depth9"], &["ratio"], 1);
    assert_eq!(
        c.check().unwrap_err().kind(),
        HarnessErrorKind::UnknownWorkload
    );
}

#[test]
fn a_shard_file_past_the_byte_limit_is_refused() {
    if !std::path::Path::new("/dev/zero").exists() {
        return;
    }
    let e = harness::read_shards(&["/dev/zero".into()]).unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::Shard);
    assert!(e.message().contains("MAX_SHARD_BYTES"), "{e}");
}
