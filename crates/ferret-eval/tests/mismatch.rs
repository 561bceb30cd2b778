//! The mismatch axis (`--mismatch`): the same seeds with the true sensors'
//! check error rates scaled, while the engine keeps the domain's beliefs.

use ferret_core::CheckMode;
use ferret_eval::harness::{self, Config, EpisodeRecord, HarnessErrorKind, Source, Summary};
use ferret_sim::{EpisodeOptions, TrueSensor, run_episode_with};

fn config(mismatch: &[f64], episodes: u64) -> Config {
    Config {
        workloads: vec!["gen-noise".into()],
        strategies: vec!["paper".into()],
        checks: vec![CheckMode::Bayes],
        episodes,
        seed: 400,
        mismatch: mismatch.to_vec(),
        ..Config::default()
    }
}

/// Records without their timing fields.
fn untimed(rs: &[EpisodeRecord]) -> Vec<EpisodeRecord> {
    rs.iter()
        .map(|r| EpisodeRecord {
            wall_us: 0.0,
            planner_time_us: None,
            ..r.clone()
        })
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn factor_one_records_are_those_of_a_sweep_without_mismatch() {
    let plain = harness::run(&config(&[1.0], 12)).unwrap();
    let both = harness::run(&config(&[1.0, 2.0], 12)).unwrap();
    assert_eq!(both.len(), 2 * plain.len());
    let at_one: Vec<EpisodeRecord> = both.iter().filter(|r| r.mismatch == 1.0).cloned().collect();
    assert_eq!(untimed(&at_one), untimed(&plain));
    // Byte for byte in JSON too: the factor 1 is left out of the line.
    for (a, b) in at_one.iter().zip(&plain) {
        let (a, b) = (
            EpisodeRecord {
                wall_us: 0.0,
                ..a.clone()
            },
            EpisodeRecord {
                wall_us: 0.0,
                ..b.clone()
            },
        );
        assert_eq!(a.to_json_line(), b.to_json_line());
        assert!(!a.to_json_line().contains("mismatch"));
    }
    // Sorted by (workload, seed, mismatch, ...): each seed's 1× then 2×.
    for pair in both.chunks(2) {
        assert_eq!(pair[0].seed, pair[1].seed);
        assert_eq!((pair[0].mismatch, pair[1].mismatch), (1.0, 2.0));
    }
}

#[test]
fn at_twice_the_errors_the_episode_runs_with_the_scaled_sensors() {
    let records = harness::run(&config(&[1.0, 2.0], 12)).unwrap();
    let w = harness::workload("gen-noise").unwrap();
    let Source::Generated(generator) = &w.source else {
        panic!("gen-noise is generated");
    };
    let mut differ = 0;
    for r in records.iter().filter(|r| r.mismatch == 2.0) {
        let world = generator.generate(r.seed);
        // gen-noise declares the paper-noise profile.
        assert_eq!(world.sensors(), &TrueSensor::paper_noise());
        let scaled = world
            .with_sensors(world.sensors().with_errors_scaled(2.0).unwrap())
            .unwrap();
        // Twice the paper-noise rates, derived by hand.
        let s = scaled.sensors();
        assert!(close(s.camera.mark_miss, 0.30));
        assert!(close(s.camera.mark_false_positive, 0.004));
        assert!(close(s.camera.misclassify, 0.04));
        assert!(close(s.nose.accuracy, 0.8));
        assert!(close(s.nose.undecided, 0.2));
        // The same episode, run here by hand on those sensors, is the record.
        let mut settings = scaled.engine_settings().clone();
        settings.config.check_mode = CheckMode::Bayes;
        let scaled = scaled.with_engine(settings).unwrap();
        let strategy = harness::engine_strategy("paper").unwrap();
        let report = run_episode_with(&scaled, r.seed, &EpisodeOptions::fast(), (strategy.make)());
        assert_eq!(report.outcome.name(), r.outcome, "seed {}", r.seed);
        assert_eq!(Some(report.observations), r.observations, "seed {}", r.seed);
        assert_eq!(Some(report.decisions), r.decisions, "seed {}", r.seed);
        assert_eq!(report.confidence, r.confidence, "seed {}", r.seed);
        let one = records
            .iter()
            .find(|o| o.seed == r.seed && o.mismatch == 1.0)
            .unwrap();
        differ += usize::from(one.observations != r.observations || one.outcome != r.outcome);
        assert!(r.to_json_line().contains("\"mismatch\":2.0"));
    }
    // Twice the errors change what happens on some of the 12 seeds.
    assert!(differ > 0);
}

#[test]
fn summary_rows_are_per_factor() {
    let records = harness::run(&config(&[2.0, 1.0, 1.5], 6)).unwrap();
    let summary = Summary::from_records(&records);
    let ks: Vec<f64> = summary.rows.iter().map(|r| r.mismatch).collect();
    assert_eq!(ks, [1.0, 1.5, 2.0]);
    for k in [1.0, 1.5, 2.0] {
        let row = summary.row_at("gen-noise", "paper", "bayes", k).unwrap();
        assert_eq!(row.episodes, 6);
        assert_eq!(row.successes + row.wrong + row.failed, 6);
        let mine: Vec<&EpisodeRecord> = records.iter().filter(|r| r.mismatch == k).collect();
        let obs: u32 = mine.iter().map(|r| r.observations.unwrap()).sum();
        assert_eq!(row.mean_observations, Some(f64::from(obs) / 6.0));
        let wrong = mine
            .iter()
            .filter(|r| matches!(r.outcome.as_str(), "wrong" | "accepted-wrong"))
            .count() as u64;
        assert_eq!(row.wrong, wrong);
    }
    let csv = summary.to_csv();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|&c| c == "mismatch").unwrap();
    let factors: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap())
        .collect();
    assert_eq!(factors, ["1", "1.5", "2"]);
    let table = summary.to_table();
    assert!(table.lines().next().unwrap().contains("mismatch"));
    assert!(table.contains("1.5×"));
    let json: Summary = serde_json::from_str(&summary.to_json()).unwrap();
    assert_eq!(json, summary);
    // Without the axis the text table has no mismatch column.
    let plain = Summary::from_records(&harness::run(&config(&[1.0], 2)).unwrap());
    assert!(!plain.to_table().contains("mismatch"));
    assert!(!plain.to_json().contains("mismatch"));
}

#[test]
fn instances_ignore_the_factors() {
    let c = Config {
        workloads: vec!["depth2".into()],
        strategies: vec!["ratio".into()],
        mismatch: vec![1.0, 2.0],
        episodes: 3,
        ..Config::default()
    };
    let records = harness::run(&c).unwrap();
    assert_eq!(records.len(), 3);
    assert!(records.iter().all(|r| r.mismatch == 1.0));
}

#[test]
fn shards_at_several_factors_merge_into_the_whole_sweep() {
    let dir = std::env::temp_dir().join(format!("ferret-mismatch-{}", std::process::id()));
    let whole = harness::run(&config(&[1.0, 2.0], 6)).unwrap();
    let mut paths = vec![];
    for i in 0..2 {
        let c = Config {
            shard: Some(harness::Shard { index: i, count: 2 }),
            ..config(&[1.0, 2.0], 6)
        };
        let p = dir.join(harness::shard_file_name(i, 2));
        harness::write_records(&p, &harness::run(&c).unwrap()).unwrap();
        paths.push(p);
    }
    let merged = harness::read_shards(&paths).unwrap();
    assert_eq!(untimed(&merged), untimed(&whole));
    // The same shard twice overlaps, naming the factor.
    let e = harness::read_shards(&[paths[0].clone(), paths[0].clone()]).unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::Shard);
    // A shard at 1× and one at 2× alone are different sweeps' rows.
    let one = dir.join("one.jsonl");
    let two = dir.join("two.jsonl");
    let rs = harness::run(&config(&[1.0], 2)).unwrap();
    harness::write_records(&one, &rs).unwrap();
    let rs: Vec<EpisodeRecord> = harness::run(&config(&[2.0], 4))
        .unwrap()
        .into_iter()
        .filter(|r| r.seed >= 402)
        .collect();
    harness::write_records(&two, &rs).unwrap();
    let e = harness::read_shards(&[one, two]).unwrap_err();
    assert!(e.message().contains("mismatch"), "{}", e.message());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_old_record_without_a_factor_reads_as_one() {
    let r = &harness::run(&config(&[1.0], 1)).unwrap()[0];
    let line = r.to_json_line();
    assert!(!line.contains("mismatch"));
    assert_eq!(EpisodeRecord::from_json_line(&line).unwrap().mismatch, 1.0);
}

#[test]
fn a_factor_out_of_range_is_refused_before_any_work() {
    for k in [-1.0, 10.5, f64::NAN] {
        let e = harness::run(&config(&[k], 1)).unwrap_err();
        assert_eq!(e.kind(), HarnessErrorKind::BadMismatch, "{k}");
    }
    let e = harness::run(&config(&[], 1)).unwrap_err();
    assert_eq!(e.kind(), HarnessErrorKind::Empty);
}
