//! Calibration: the confidence the engine reported with its answers, in
//! bins, against the fraction of those answers that were right. A
//! well-calibrated engine is right in about the share it claims; a wrong
//! answer given at 0.999 is the worst kind.

use ferret_plot::BarChart;
use serde::{Deserialize, Serialize};

use super::record::{EpisodeRecord, sort_records};
use super::summary::{Z95, csv_field, wilson};

/// The bins' lower ends; each bin runs to the next one, the last to 1.
pub const CALIBRATION_BINS: [f64; 6] = [0.0, 0.5, 0.9, 0.99, 0.999, 0.9999];

/// The answers of one (workload, strategy, checks) whose confidence fell
/// in one bin.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationRow {
    /// The workload.
    pub workload: String,
    /// The strategy.
    pub strategy: String,
    /// `perfect` or `bayes`.
    pub checks: String,
    /// The bin's lower end (inclusive).
    pub low: f64,
    /// Its upper end (exclusive, except 1 for the last bin).
    pub high: f64,
    /// Answers with a confidence in the bin.
    pub answers: u64,
    /// Of those, the right ones.
    pub right: u64,
    /// `right / answers`.
    pub fraction_right: f64,
    /// Its 95 % Wilson interval, lower end.
    pub right_low: f64,
    /// Its upper end.
    pub right_high: f64,
    /// The mean confidence of the bin's answers.
    pub mean_confidence: f64,
}

/// The calibration table of `records`: one row per (workload, strategy,
/// checks, bin) holding at least one answer, in record order. Records
/// without a confidence (no answer, or instances) are left out.
pub fn calibration(records: &[EpisodeRecord]) -> Vec<CalibrationRow> {
    let mut sorted = records.to_vec();
    sort_records(&mut sorted);
    let mut rows: Vec<(CalibrationRow, f64)> = vec![];
    for r in &sorted {
        let Some(c) = r.confidence else { continue };
        let bin = CALIBRATION_BINS
            .iter()
            .rposition(|&low| c >= low)
            .unwrap_or(0);
        let low = CALIBRATION_BINS[bin];
        let high = CALIBRATION_BINS.get(bin + 1).copied().unwrap_or(1.0);
        let right = r.success;
        let same = |row: &CalibrationRow| {
            row.workload == r.workload
                && row.strategy == r.strategy
                && row.checks == r.checks
                && row.low == low
        };
        match rows.iter_mut().find(|(row, _)| same(row)) {
            Some((row, sum)) => {
                row.answers += 1;
                row.right += u64::from(right);
                *sum += c;
            }
            None => rows.push((
                CalibrationRow {
                    workload: r.workload.clone(),
                    strategy: r.strategy.clone(),
                    checks: r.checks.clone(),
                    low,
                    high,
                    answers: 1,
                    right: u64::from(right),
                    fraction_right: 0.0,
                    right_low: 0.0,
                    right_high: 0.0,
                    mean_confidence: 0.0,
                },
                c,
            )),
        }
    }
    let mut out: Vec<CalibrationRow> = rows
        .into_iter()
        .map(|(mut row, sum)| {
            let n = row.answers as f64;
            row.fraction_right = row.right as f64 / n;
            (row.right_low, row.right_high) = wilson(row.right, row.answers, Z95);
            row.mean_confidence = sum / n;
            row
        })
        .collect();
    out.sort_by(|a, b| {
        (&a.workload, &a.strategy, &a.checks)
            .cmp(&(&b.workload, &b.strategy, &b.checks))
            .then(a.low.total_cmp(&b.low))
    });
    out
}

/// The calibration table as CSV.
pub fn calibration_csv(rows: &[CalibrationRow]) -> String {
    let mut s = String::from(
        "workload,strategy,checks,low,high,answers,right,fraction_right,right_low,right_high,mean_confidence\n",
    );
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            csv_field(&r.workload),
            csv_field(&r.strategy),
            csv_field(&r.checks),
            r.low,
            r.high,
            r.answers,
            r.right,
            r.fraction_right,
            r.right_low,
            r.right_high,
            r.mean_confidence
        ));
    }
    s
}

/// The calibration chart: one group per confidence bin, and for each
/// (workload, strategy, checks) two bars, the mean confidence claimed and
/// the share of answers that were right, in percent (a bin without answers
/// leaves its bars out). `None` when no answer carried a confidence.
pub fn calibration_chart(rows: &[CalibrationRow]) -> Option<BarChart> {
    if rows.is_empty() {
        return None;
    }
    let label = |low: f64| {
        // The last bin holds 1 itself.
        match CALIBRATION_BINS.iter().find(|&&b| b > low) {
            Some(high) => format!("[{low}, {high})"),
            None => format!("[{low}, 1]"),
        }
    };
    let groups: Vec<String> = CALIBRATION_BINS
        .iter()
        .filter(|&&low| rows.iter().any(|r| r.low == low))
        .map(|&low| label(low))
        .collect();
    let mut keys: Vec<(&str, &str, &str)> = vec![];
    for r in rows {
        let key = (r.workload.as_str(), r.strategy.as_str(), r.checks.as_str());
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    let mut series = vec![];
    for (w, s, c) in keys {
        let of = |value: &dyn Fn(&CalibrationRow) -> f64| -> Vec<f64> {
            groups
                .iter()
                .map(|g| {
                    rows.iter()
                        .find(|r| {
                            r.workload == w
                                && r.strategy == s
                                && r.checks == c
                                && label(r.low) == *g
                        })
                        .map_or(f64::NAN, |r| 100.0 * value(r))
                })
                .collect()
        };
        series.push((
            format!("{w} {s} ({c}): claimed"),
            of(&|r| r.mean_confidence),
        ));
        series.push((format!("{w} {s} ({c}): right"), of(&|r| r.fraction_right)));
    }
    Some(BarChart {
        title: "Calibration: the answers' confidence against how often they were right".into(),
        y_label: "% (claimed: mean confidence; right: share of answers)".into(),
        groups,
        series,
    })
}
