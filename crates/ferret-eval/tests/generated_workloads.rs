//! The generated workloads of series 2 and of homes (`gen2`, `gen2-noise`,
//! `houses`, `houses-noise`): known, described, run only when named, and
//! sharded and merged as the others.

use ferret_eval::harness::{self, Config, EpisodeRecord, Kind, Source, Summary};
use ferret_sim::TrueSensor;

const NEW: &[&str] = &["gen2", "gen2-noise", "houses", "houses-noise"];

#[test]
fn the_new_workloads_are_known_described_and_not_in_the_default_run() {
    let table = [
        // (name, description, sensors)
        (
            "gen2",
            "generated scenarios (paper protocol, series 2, perfect sensors)",
            TrueSensor::perfect(),
        ),
        (
            "gen2-noise",
            "generated scenarios (paper protocol, series 2, paper-noise)",
            TrueSensor::paper_noise(),
        ),
        (
            "houses",
            "generated homes (2-6 rooms, either series, perfect sensors)",
            TrueSensor::perfect(),
        ),
        (
            "houses-noise",
            "generated homes (2-6 rooms, either series, paper-noise)",
            TrueSensor::paper_noise(),
        ),
    ];
    for (name, describe, sensors) in table {
        let w = harness::workload(name).expect(name);
        assert_eq!(w.kind(), Kind::Scenario, "{name}");
        assert_eq!(w.describe(), describe, "{name}");
        let Source::Generated(g) = &w.source else {
            panic!("{name} is not generated");
        };
        assert_eq!(g.sensors(), &sensors, "{name}");
        assert!(harness::workload_names().contains(&name), "{name}");
        assert!(!harness::default_workload_names().contains(&name), "{name}");
    }
    let gen_ = harness::workload("gen").expect("gen");
    assert_eq!(
        gen_.describe(),
        "generated scenarios (paper protocol, series 1, perfect sensors)"
    );
    assert!(
        !Config::default()
            .workloads
            .iter()
            .any(|w| NEW.contains(&w.as_str()))
    );
}

fn strip(rs: &[EpisodeRecord]) -> Vec<EpisodeRecord> {
    rs.iter()
        .map(|r| EpisodeRecord {
            wall_us: 0.0,
            ..r.clone()
        })
        .collect()
}

/// 4 workloads × 4 seeds × 1 strategy × 2 checks; two shards merged give
/// the same records as the whole run, and a second run the same again.
#[test]
fn the_new_workloads_run_shard_and_merge() {
    let base = Config {
        workloads: NEW.iter().map(|s| s.to_string()).collect(),
        strategies: vec!["paper".into()],
        episodes: 4,
        seed: 1,
        ..Config::default()
    };
    let whole = harness::run(&base).expect("runs");
    assert_eq!(whole.len(), 4 * 4 * 2);
    for w in NEW {
        let seeds: Vec<u64> = whole
            .iter()
            .filter(|r| r.workload == *w && r.checks == "perfect")
            .map(|r| r.seed)
            .collect();
        assert_eq!(seeds, vec![1, 2, 3, 4], "{w}");
    }
    assert_eq!(strip(&whole), strip(&harness::run(&base).expect("runs")));
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("generated-shards");
    let _ = std::fs::remove_dir_all(&dir);
    let mut files = vec![];
    for i in 0..2 {
        let c = Config {
            shard: Some(harness::Shard { index: i, count: 2 }),
            ..base.clone()
        };
        let part = harness::run(&c).expect("runs");
        let path = dir.join(harness::shard_file_name(i, 2));
        harness::write_records(&path, &part).expect("written");
        files.push(path);
    }
    let merged = harness::read_shards(&files).expect("merged");
    assert_eq!(strip(&merged), strip(&whole));
    assert_eq!(
        Summary::from_records(&merged).without_timing(),
        Summary::from_records(&whole).without_timing()
    );
}
