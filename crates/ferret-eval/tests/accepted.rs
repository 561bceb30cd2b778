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
        settings: String::new(),
        mismatch: 1.0,
        success,
        outcome: outcome.into(),
        confidence: None,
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

/// The calibration table on hand-made records: each answer's confidence
/// in its bin, against how many in the bin were right (Wilson intervals by
/// hand: 1 of 2 → [0.094531, 0.905469], 0 of 1 → [0, 0.793451]); records
/// without a confidence (no answer) are left out.
#[test]
fn the_calibration_table_bins_confidence_against_right_answers() {
    use ferret_eval::harness::{CALIBRATION_BINS, calibration, calibration_csv};
    let with = |seed, outcome: &str, success, confidence| EpisodeRecord {
        confidence,
        ..record(seed, outcome, success)
    };
    let records = [
        with(1, "wrong", false, Some(0.3)),
        with(2, "found", true, Some(0.95)),
        with(3, "wrong", false, Some(0.95)),
        with(4, "found", true, Some(0.995)),
        with(5, "found", true, Some(0.9995)),
        with(6, "found", true, Some(1.0)),
        with(7, "failed", false, None),
    ];
    assert_eq!(CALIBRATION_BINS, [0.0, 0.5, 0.9, 0.99, 0.999, 0.9999]);
    let rows = calibration(&records);
    let got: Vec<(f64, f64, u64, u64)> = rows
        .iter()
        .map(|r| (r.low, r.high, r.answers, r.right))
        .collect();
    assert_eq!(
        got,
        [
            (0.0, 0.5, 1, 0),
            (0.9, 0.99, 2, 1),
            (0.99, 0.999, 1, 1),
            (0.999, 0.9999, 1, 1),
            (0.9999, 1.0, 1, 1),
        ]
    );
    let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
    assert!(close(rows[1].mean_confidence, 0.95) && close(rows[1].fraction_right, 0.5));
    assert!(close(rows[1].right_low, 0.094531) && close(rows[1].right_high, 0.905469));
    assert!(close(rows[0].right_low, 0.0) && close(rows[0].right_high, 0.793451));
    // The chart: a group per bin that holds answers, and the claimed and
    // right bars of the one (workload, strategy, checks), in percent.
    let chart = ferret_eval::harness::calibration_chart(&rows).expect("answers");
    assert_eq!(
        chart.groups,
        [
            "[0, 0.5)",
            "[0.9, 0.99)",
            "[0.99, 0.999)",
            "[0.999, 0.9999)",
            "[0.9999, 1]"
        ]
    );
    let names: Vec<&str> = chart.series.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        ["gen utility (bayes): claimed", "gen utility (bayes): right"]
    );
    let claimed = &chart.series[0].1;
    let right = &chart.series[1].1;
    let want_claimed = [30.0, 95.0, 99.5, 99.95, 100.0];
    let want_right = [0.0, 50.0, 100.0, 100.0, 100.0];
    for i in 0..5 {
        assert!(
            close(claimed[i], want_claimed[i]) && close(right[i], want_right[i]),
            "bin {i}"
        );
    }
    assert_eq!(ferret_eval::harness::calibration_chart(&[]), None);
    let csv = calibration_csv(&rows);
    assert_eq!(csv.lines().count(), 1 + 5);
    assert!(
        csv.lines()
            .nth(2)
            .unwrap()
            .starts_with("gen,utility,bayes,0.9,0.99,2,1,0.5,")
    );
}
