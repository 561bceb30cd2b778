//! The summary per (workload, mismatch, strategy, checks): success with its Wilson
//! interval, means, observations against the paper-faithful engine,
//! cost / optimum, timing.

use serde::{Deserialize, Serialize};

use super::record::{EpisodeRecord, sort_records};

/// The strategy of the paper-faithful row, the base of [`Row::obs_vs_paper`].
const PAPER_STRATEGY: &str = "paper";
/// The checks of the paper-faithful row.
const PAPER_CHECKS: &str = "perfect";

/// The normal quantile of a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of `successes` out of `n` at normal quantile
/// `z`; `(0, 1)` when `n` is 0.
pub fn wilson(successes: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = p + z2 / (2.0 * n);
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    (
        ((centre - half) / denom).max(0.0),
        ((centre + half) / denom).min(1.0),
    )
}

/// One (workload, mismatch, strategy, checks) row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The workload.
    pub workload: String,
    /// `scenario` or `instance`.
    pub kind: String,
    /// The strategy.
    pub strategy: String,
    /// How the engine weighed readings: `perfect` or `bayes`.
    pub checks: String,
    /// The mismatch factor: the true sensors' check error rates over the
    /// scenario's own ([`EpisodeRecord::mismatch`]); 1 (left out of the
    /// JSON) without `--mismatch`.
    #[serde(
        default = "super::mismatch::unscaled",
        skip_serializing_if = "super::mismatch::is_unscaled"
    )]
    pub mismatch: f64,
    /// How its numbers were obtained (`engine`, `reference-policy`, ...).
    pub method: String,
    /// Episodes (scenario runs, or instances).
    pub episodes: u64,
    /// Successful episodes (the right object answered, found or accepted).
    pub successes: u64,
    /// Episodes ended by an answer accepted unverified (outcome `accepted`
    /// or `accepted-wrong`), right or wrong: counted apart from those whose
    /// answer every check confirmed.
    #[serde(default)]
    pub accepted: u64,
    /// `successes / episodes`.
    pub success_rate: f64,
    /// The 95 % Wilson interval's lower end.
    pub success_low: f64,
    /// The 95 % Wilson interval's upper end.
    pub success_high: f64,
    /// Episodes that answered a wrong object (outcome `wrong` or
    /// `accepted-wrong`): worse than a failure, so counted apart.
    #[serde(default)]
    pub wrong: u64,
    /// `wrong / episodes`.
    #[serde(default)]
    pub wrong_rate: f64,
    /// The 95 % Wilson interval of `wrong_rate`, lower end.
    #[serde(default)]
    pub wrong_low: f64,
    /// Its upper end.
    #[serde(default)]
    pub wrong_high: f64,
    /// Episodes that ended without an answer (`failed`, `decision-limit`,
    /// `refused`): `episodes − successes − wrong`.
    #[serde(default)]
    pub failed: u64,
    /// `failed / episodes`.
    #[serde(default)]
    pub failed_rate: f64,
    /// The 95 % Wilson interval of `failed_rate`, lower end.
    #[serde(default)]
    pub failed_low: f64,
    /// Its upper end.
    #[serde(default)]
    pub failed_high: f64,
    /// Mean checks per episode (scenarios).
    pub mean_observations: Option<f64>,
    /// `mean_observations` over that of the paper-faithful row of the same
    /// workload and mismatch (strategy `paper`, checks `perfect`; 1 for
    /// that row);
    /// `None` (empty in CSV, null in JSON) when that row is absent or
    /// either has no observations.
    pub obs_vs_paper: Option<f64>,
    /// Mean metres driven (scenarios).
    pub mean_path_length: Option<f64>,
    /// Mean total cost: travel time plus action costs (scenarios), exact
    /// expected cost (instances).
    pub mean_total_cost: f64,
    /// Mean over instances of cost / optimum (instances; exact per instance).
    pub cost_ratio: Option<f64>,
    /// Worst cost / optimum over the instances.
    pub max_cost_ratio: Option<f64>,
    /// Instances on which the strategy was optimal (within 1e-9 relative).
    pub optimal: Option<u64>,
    /// Wall time per decision, µs (scenarios: episode wall time over the
    /// engine's decisions, simulation included). Timing.
    pub decision_us: Option<f64>,
    /// Mean wall time per episode (or exact evaluation), µs. Timing.
    pub episode_us: f64,
    /// Mean replans per episode, when the strategy reports them.
    pub planner_replans: Option<f64>,
    /// Mean planning time per episode, ms, when reported. Timing.
    pub planner_time_ms: Option<f64>,
}

/// The summary of a run: one [`Row`] per (workload, mismatch, strategy,
/// checks), in report order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The rows.
    pub rows: Vec<Row>,
}

/// The CSV columns, in order (`mismatch` last, so that the columns of a
/// sweep without `--mismatch` keep the places they had before it).
pub const CSV_COLUMNS: &[&str] = &[
    "workload",
    "kind",
    "strategy",
    "checks",
    "method",
    "episodes",
    "successes",
    "accepted",
    "success_rate",
    "success_low",
    "success_high",
    "wrong",
    "wrong_rate",
    "wrong_low",
    "wrong_high",
    "failed",
    "failed_rate",
    "failed_low",
    "failed_high",
    "mean_observations",
    "obs_vs_paper",
    "mean_path_length",
    "mean_total_cost",
    "cost_ratio",
    "max_cost_ratio",
    "optimal",
    "decision_us",
    "episode_us",
    "planner_replans",
    "planner_time_ms",
    "mismatch",
];

/// The report key of a row: (workload, mismatch, strategy, checks), each
/// with its position in report order (the factor's: its bits).
type GroupKey = (usize, String, u64, usize, String, usize, String);

/// (report key, kind, method, sums) of one (workload, mismatch, strategy,
/// checks).
type Group = (GroupKey, String, String, Acc);

#[derive(Default)]
struct Acc {
    n: u64,
    successes: u64,
    wrong: u64,
    failed: u64,
    accepted: u64,
    obs: (f64, u64),
    path: (f64, u64),
    cost: f64,
    ratio: (f64, u64),
    max_ratio: Option<f64>,
    optimal: u64,
    decisions: u64,
    wall: f64,
    replans: (f64, u64),
    plan_time: (f64, u64),
}

fn mean((sum, n): (f64, u64)) -> Option<f64> {
    (n > 0).then(|| sum / n as f64)
}

impl Summary {
    /// Aggregates records (in any order: they are sorted by (workload,
    /// seed, mismatch, strategy, checks) first, so the sums do not depend
    /// on the order records were computed in).
    pub fn from_records(records: &[EpisodeRecord]) -> Summary {
        let mut sorted: Vec<EpisodeRecord> = records.to_vec();
        sort_records(&mut sorted);
        // Group per (workload, mismatch, strategy, checks), in report order.
        let mut groups: Vec<Group> = vec![];
        for r in &sorted {
            let key = (
                super::workload::order(&r.workload),
                r.workload.clone(),
                super::mismatch::order(r.mismatch),
                super::registry::order(&r.strategy),
                r.strategy.clone(),
                super::checks::order(&r.checks),
                r.checks.clone(),
            );
            let i = match groups.iter().position(|g| g.0 == key) {
                Some(i) => i,
                None => {
                    groups.push((key, r.kind.clone(), r.method.clone(), Acc::default()));
                    groups.len() - 1
                }
            };
            let a = &mut groups[i].3;
            a.n += 1;
            a.successes += u64::from(r.success);
            a.accepted += u64::from(r.outcome.starts_with("accepted"));
            // Each episode is exactly one of right, wrong or failed.
            let wrong = matches!(r.outcome.as_str(), "wrong" | "accepted-wrong");
            a.wrong += u64::from(wrong);
            a.failed += u64::from(!r.success && !wrong);
            if let Some(o) = r.observations {
                a.obs.0 += f64::from(o);
                a.obs.1 += 1;
            }
            if let Some(p) = r.path_length {
                a.path.0 += p;
                a.path.1 += 1;
            }
            a.cost += r.total_cost;
            if let Some(q) = r.cost_ratio() {
                a.ratio.0 += q;
                a.ratio.1 += 1;
                a.max_ratio = Some(a.max_ratio.map_or(q, |m: f64| m.max(q)));
                a.optimal += u64::from(q <= 1.0 + 1e-9);
            }
            a.decisions += u64::from(r.decisions.unwrap_or(0));
            a.wall += r.wall_us;
            if let Some(k) = r.planner_replans {
                a.replans.0 += k as f64;
                a.replans.1 += 1;
            }
            if let Some(t) = r.planner_time_us {
                a.plan_time.0 += t / 1000.0;
                a.plan_time.1 += 1;
            }
        }
        groups.sort_by(|a, b| a.0.cmp(&b.0));
        let mut rows: Vec<Row> = groups
            .into_iter()
            .map(
                |((_, workload, k, _, strategy, _, checks), kind, method, a)| {
                    let (lo, hi) = wilson(a.successes, a.n, Z95);
                    let failed = a.failed;
                    let (wrong_low, wrong_high) = wilson(a.wrong, a.n, Z95);
                    let (failed_low, failed_high) = wilson(failed, a.n, Z95);
                    let n = a.n as f64;
                    Row {
                        workload,
                        kind,
                        strategy,
                        checks,
                        mismatch: f64::from_bits(k),
                        method,
                        episodes: a.n,
                        successes: a.successes,
                        accepted: a.accepted,
                        success_rate: a.successes as f64 / n,
                        success_low: lo,
                        success_high: hi,
                        wrong: a.wrong,
                        wrong_rate: a.wrong as f64 / n,
                        wrong_low,
                        wrong_high,
                        failed,
                        failed_rate: failed as f64 / n,
                        failed_low,
                        failed_high,
                        mean_observations: mean(a.obs),
                        obs_vs_paper: None,
                        mean_path_length: mean(a.path),
                        mean_total_cost: a.cost / n,
                        cost_ratio: mean(a.ratio),
                        max_cost_ratio: a.max_ratio,
                        optimal: (a.ratio.1 > 0).then_some(a.optimal),
                        decision_us: (a.decisions > 0).then(|| a.wall / a.decisions as f64),
                        episode_us: a.wall / n,
                        planner_replans: mean(a.replans),
                        planner_time_ms: mean(a.plan_time),
                    }
                },
            )
            .collect();
        let paper: Vec<(String, f64, Option<f64>)> = rows
            .iter()
            .filter(|r| r.strategy == PAPER_STRATEGY && r.checks == PAPER_CHECKS)
            .map(|r| (r.workload.clone(), r.mismatch, r.mean_observations))
            .collect();
        for r in &mut rows {
            let base = paper
                .iter()
                .find(|(w, k, _)| *w == r.workload && *k == r.mismatch)
                .and_then(|(_, _, obs)| *obs);
            r.obs_vs_paper = match (r.mean_observations, base) {
                (Some(obs), Some(base)) if base > 0.0 => Some(obs / base),
                _ => None,
            };
        }
        Summary { rows }
    }

    /// The summary with every timing field cleared: what two runs of the
    /// same sweep agree on exactly.
    pub fn without_timing(&self) -> Summary {
        let rows = self
            .rows
            .iter()
            .map(|r| Row {
                decision_us: None,
                episode_us: 0.0,
                planner_time_ms: None,
                ..r.clone()
            })
            .collect();
        Summary { rows }
    }

    /// The first row of (workload, strategy) in report order: the
    /// `perfect` one when both checks ran ([`Summary::row_with`] names
    /// the checks).
    pub fn row(&self, workload: &str, strategy: &str) -> Option<&Row> {
        self.rows
            .iter()
            .find(|r| r.workload == workload && r.strategy == strategy)
    }

    /// The first row of (workload, strategy, checks) in report order: the
    /// lowest mismatch factor's ([`Summary::row_at`] names the factor).
    pub fn row_with(&self, workload: &str, strategy: &str, checks: &str) -> Option<&Row> {
        self.rows
            .iter()
            .find(|r| r.workload == workload && r.strategy == strategy && r.checks == checks)
    }

    /// The row of (workload, strategy, checks) at mismatch factor `k`.
    pub fn row_at(&self, workload: &str, strategy: &str, checks: &str, k: f64) -> Option<&Row> {
        self.rows.iter().find(|r| {
            r.workload == workload
                && r.strategy == strategy
                && r.checks == checks
                && r.mismatch == k
        })
    }

    /// The summary as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("summaries serialise")
    }

    /// The summary as CSV ([`CSV_COLUMNS`]; empty fields for absent values).
    pub fn to_csv(&self) -> String {
        let mut s = CSV_COLUMNS.join(",");
        s.push('\n');
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
        for r in &self.rows {
            let fields = [
                csv_field(&r.workload),
                csv_field(&r.kind),
                csv_field(&r.strategy),
                csv_field(&r.checks),
                csv_field(&r.method),
                r.episodes.to_string(),
                r.successes.to_string(),
                r.accepted.to_string(),
                format!("{}", r.success_rate),
                format!("{}", r.success_low),
                format!("{}", r.success_high),
                r.wrong.to_string(),
                format!("{}", r.wrong_rate),
                format!("{}", r.wrong_low),
                format!("{}", r.wrong_high),
                r.failed.to_string(),
                format!("{}", r.failed_rate),
                format!("{}", r.failed_low),
                format!("{}", r.failed_high),
                opt(r.mean_observations),
                opt(r.obs_vs_paper),
                opt(r.mean_path_length),
                format!("{}", r.mean_total_cost),
                opt(r.cost_ratio),
                opt(r.max_cost_ratio),
                r.optimal.map_or(String::new(), |v| v.to_string()),
                opt(r.decision_us),
                format!("{}", r.episode_us),
                opt(r.planner_replans),
                opt(r.planner_time_ms),
                format!("{}", r.mismatch),
            ];
            s.push_str(&fields.join(","));
            s.push('\n');
        }
        s
    }

    /// The summary as an aligned text table; with a `mismatch` column
    /// after `checks` when a row's factor is not 1.
    pub fn to_table(&self) -> String {
        let header = [
            "workload",
            "strategy",
            "checks",
            "method",
            "n",
            "success",
            "95% CI",
            "wrong",
            "95% CI",
            "failed",
            "95% CI",
            "accepted",
            "obs",
            "obs/paper",
            "path m",
            "cost",
            "cost/opt",
            "max",
            "optimal",
            "µs/step",
            "µs/ep",
            "replans",
            "plan ms",
        ];
        let dash = || "–".to_string();
        let opt = |v: Option<f64>, p: usize| v.map_or_else(dash, |v| format!("{v:.p$}"));
        let mismatch = self
            .rows
            .iter()
            .any(|r| !super::mismatch::is_unscaled(&r.mismatch));
        let mut lines: Vec<Vec<String>> = vec![header.iter().map(|s| s.to_string()).collect()];
        for r in &self.rows {
            lines.push(vec![
                r.workload.clone(),
                r.strategy.clone(),
                r.checks.clone(),
                r.method.clone(),
                r.episodes.to_string(),
                format!("{:.1}%", 100.0 * r.success_rate),
                interval(r.success_low, r.success_high),
                format!("{:.1}%", 100.0 * r.wrong_rate),
                interval(r.wrong_low, r.wrong_high),
                format!("{:.1}%", 100.0 * r.failed_rate),
                interval(r.failed_low, r.failed_high),
                r.accepted.to_string(),
                opt(r.mean_observations, 2),
                opt(r.obs_vs_paper, 3),
                opt(r.mean_path_length, 1),
                format!("{:.2}", r.mean_total_cost),
                opt(r.cost_ratio, 4),
                opt(r.max_cost_ratio, 4),
                r.optimal
                    .map_or_else(dash, |k| format!("{k}/{}", r.episodes)),
                opt(r.decision_us, 1),
                format!("{:.1}", r.episode_us),
                opt(r.planner_replans, 2),
                opt(r.planner_time_ms, 3),
            ]);
        }
        // Left-aligned: workload, strategy, checks (and mismatch), method.
        let mut left = 4;
        if mismatch {
            lines[0].insert(3, "mismatch".to_owned());
            for (l, r) in lines[1..].iter_mut().zip(&self.rows) {
                l.insert(3, format!("{}×", r.mismatch));
            }
            left = 5;
        }
        let cols = lines[0].len();
        let width: Vec<usize> = (0..cols)
            .map(|c| {
                lines
                    .iter()
                    .map(|l| l[c].chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut s = String::new();
        for l in &lines {
            let cells: Vec<String> = l
                .iter()
                .enumerate()
                .map(|(c, v)| {
                    let pad = width[c] - v.chars().count();
                    if c < left {
                        format!("{v}{}", " ".repeat(pad))
                    } else {
                        format!("{}{v}", " ".repeat(pad))
                    }
                })
                .collect();
            s.push_str(cells.join("  ").trim_end());
            s.push('\n');
        }
        s
    }
}

/// A 95 % interval in percent, as the table shows it.
fn interval(low: f64, high: f64) -> String {
    format!("[{:.1}, {:.1}]", 100.0 * low, 100.0 * high)
}

pub(super) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}
