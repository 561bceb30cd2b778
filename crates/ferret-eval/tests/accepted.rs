//! Summaries count the episodes ended by an answer accepted unverified apart
//! from those found (`accepted` column), while `successes` counts every
//! right answer.

use ferret_eval::harness::{EpisodeRecord, Summary};

fn record(seed: u64, outcome: &str, success: bool) -> EpisodeRecord {
    EpisodeRecord {
        workload: "gen".into(),
        kind: "scenario".into(),
        seed,
        strategy: "utility".into(),
        checks: "bayes".into(),
        target: "independent".into(),
        method: "engine".into(),
        success,
        outcome: outcome.into(),
        decisions: Some(1),
        observations: Some(0),
        path_length: Some(0.0),
        total_cost: 1.0,
        optimum: None,
        wall_us: 0.0,
        planner_replans: None,
        planner_time_us: None,
    }
}

#[test]
fn accepted_answers_are_counted_apart_from_found_ones() {
    let records = [
        record(1, "found", true),
        record(2, "accepted", true),
        record(3, "accepted-wrong", false),
        record(4, "wrong", false),
        record(5, "failed", false),
        record(6, "accepted", true),
    ];
    let s = Summary::from_records(&records);
    let row = s.row("gen", "utility").expect("one row");
    // By hand: right answers are seeds 1, 2, 6; accepted ones 2, 3, 6.
    assert_eq!((row.episodes, row.successes, row.accepted), (6, 3, 3));
    let csv = s.to_csv();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let line: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|c| *c == "accepted")
        .expect("column");
    assert_eq!(line[col], "3");
    assert!(s.to_table().lines().next().unwrap().contains("accepted"));
}
