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

/// Found, wrong and failed are counted apart, each with its 95 % Wilson
/// interval, in the row, the CSV and the table: a wrong answer is worse than
/// a failure. Intervals computed independently (Wilson's formula by hand,
/// z = 1.959964): 2 of 6 → [0.096771, 0.700007], 1 of 6 → [0.030053,
/// 0.563503].
#[test]
fn found_wrong_and_failed_are_counted_apart_with_intervals() {
    let records = [
        record(1, "found", true),
        record(2, "wrong", false),
        record(3, "accepted-wrong", false),
        record(4, "failed", false),
        record(5, "found", true),
        record(6, "accepted", true),
    ];
    let s = Summary::from_records(&records);
    let row = s.row("gen", "utility").expect("one row");
    assert_eq!((row.successes, row.wrong, row.failed), (3, 2, 1));
    let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
    assert!(close(row.wrong_rate, 2.0 / 6.0) && close(row.failed_rate, 1.0 / 6.0));
    assert!(
        close(row.wrong_low, 0.096771) && close(row.wrong_high, 0.700007),
        "{row:?}"
    );
    assert!(
        close(row.failed_low, 0.030053) && close(row.failed_high, 0.563503),
        "{row:?}"
    );
    let csv = s.to_csv();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let line: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let field = |name: &str| line[header.iter().position(|c| *c == name).expect(name)];
    assert_eq!((field("wrong"), field("failed")), ("2", "1"));
    let table = s.to_table();
    let head = table.lines().next().unwrap();
    assert!(head.contains("wrong") && head.contains("failed"), "{head}");
    let body = table.lines().nth(1).unwrap();
    assert!(body.contains("33.3%  [9.7, 70.0]"), "{body}");
    assert!(body.contains("16.7%  [3.0, 56.4]"), "{body}");
}
