//! Writing a sweep's files, reading shard files back, and the comparison
//! plots.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use ferret_plot::BarChart;

use super::error::{HarnessError, HarnessErrorKind};
use super::record::{EpisodeRecord, from_json_lines, sort_records, to_json_lines};
use super::summary::Summary;

/// The largest shard file [`read_shards`] reads, in bytes (256 MiB): the
/// default sweep writes about 20 kB of records per episode, so a shard
/// holds over 10 000 episodes, while `/dev/zero` is refused after 256 MiB.
pub const MAX_SHARD_BYTES: usize = 256 << 20;

/// The size of the PNG plots, pixels.
pub const PNG_SIZE: (u32, u32) = (1000, 600);

fn out_err(path: &Path, e: impl std::fmt::Display) -> HarnessError {
    HarnessError::new(
        HarnessErrorKind::Output,
        format!("cannot write {}: {e}", path.display()),
    )
}

fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<PathBuf, HarnessError> {
    std::fs::write(path, bytes).map_err(|e| out_err(path, e))?;
    Ok(path.to_owned())
}

/// The shard file name of shard `index` of `count`.
pub fn shard_file_name(index: u64, count: u64) -> String {
    format!("shard-{index}-of-{count}.jsonl")
}

/// Writes `records` as JSON lines to `path`.
pub fn write_records(path: &Path, records: &[EpisodeRecord]) -> Result<PathBuf, HarnessError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| out_err(dir, e))?;
    }
    write(path, to_json_lines(records))
}

/// Reads shard files and merges them: sorted by (workload, seed,
/// mismatch, strategy, checks); a record present in two files is an error.
pub fn read_shards(paths: &[PathBuf]) -> Result<Vec<EpisodeRecord>, HarnessError> {
    let mut records = vec![];
    for p in paths {
        let text = ferret_lang::read_bounded(p, MAX_SHARD_BYTES as u64, "MAX_SHARD_BYTES")
            .map_err(|e| {
                let hint = match e {
                    ferret_lang::SourceError::TooLarge { .. } => {
                        ": split the sweep into more shards"
                    }
                    _ => "",
                };
                HarnessError::new(HarnessErrorKind::Shard, format!("{e}{hint}"))
            })?;
        let mut rs = from_json_lines(&text).map_err(|(line, e)| {
            HarnessError::new(
                HarnessErrorKind::Shard,
                format!(
                    "{}:{line}: not an episode record: {e} (a shard written by an older ferret must be run again)",
                    p.display()
                ),
            )
        })?;
        records.append(&mut rs);
    }
    if records.is_empty() {
        return Err(HarnessError::new(
            HarnessErrorKind::Shard,
            "the shard files hold no episode record".to_owned(),
        ));
    }
    sort_records(&mut records);
    let mut seen = BTreeSet::new();
    for r in &records {
        let k = super::mismatch::order(r.mismatch);
        if !seen.insert((&r.workload, r.seed, k, &r.strategy, &r.checks)) {
            return Err(HarnessError::new(
                HarnessErrorKind::Shard,
                format!(
                    "episode ({}, seed {}, mismatch {}, {}, {} checks) appears twice: overlapping shards",
                    r.workload, r.seed, r.mismatch, r.strategy, r.checks
                ),
            ));
        }
    }
    one_sweep(&records)?;
    Ok(records)
}

/// The shards come from one sweep: one target model per workload, and the
/// same (mismatch, strategy, checks) rows on every seed of a workload, so
/// that every row of the summary compares the same episodes.
fn one_sweep(records: &[EpisodeRecord]) -> Result<(), HarnessError> {
    type Rows<'a> = BTreeSet<(u64, &'a str, &'a str)>;
    let mut target: BTreeMap<&str, (&str, &str)> = BTreeMap::new();
    let mut rows: BTreeMap<(&str, u64), Rows<'_>> = BTreeMap::new();
    let shown = |s: &str| {
        if s.is_empty() {
            "the scenarios' own settings".to_owned()
        } else {
            format!("`{s}`")
        }
    };
    for r in records {
        let (t, settings) = *target
            .entry(&r.workload)
            .or_insert((&r.target, &r.settings));
        if t != r.target {
            return Err(HarnessError::new(
                HarnessErrorKind::Shard,
                format!(
                    "workload {} was run with the {} and the {} target model: shards of different sweeps",
                    r.workload, t, r.target
                ),
            ));
        }
        if settings != r.settings {
            return Err(HarnessError::new(
                HarnessErrorKind::Shard,
                format!(
                    "workload {} was run with {} and with {}: shards of different sweeps (--engine or --exploration differ)",
                    r.workload,
                    shown(settings),
                    shown(&r.settings)
                ),
            ));
        }
        rows.entry((&r.workload, r.seed)).or_default().insert((
            super::mismatch::order(r.mismatch),
            &r.strategy,
            &r.checks,
        ));
    }
    let mut first: BTreeMap<&str, (u64, &Rows<'_>)> = BTreeMap::new();
    for ((workload, seed), set) in &rows {
        let (seed0, set0) = *first.entry(workload).or_insert((*seed, set));
        if set0 != set {
            let show = |s: &Rows<'_>| {
                s.iter()
                    .map(|&(k, st, c)| {
                        let k = f64::from_bits(k);
                        if super::mismatch::is_unscaled(&k) {
                            format!("{st}/{c}")
                        } else {
                            format!("{st}/{c}/{k}×")
                        }
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            return Err(HarnessError::new(
                HarnessErrorKind::Shard,
                format!(
                    "workload {workload}: seed {seed0} has [{}] but seed {seed} has [{}]: shards of different sweeps (strategies, checks or mismatch factors differ)",
                    show(set0),
                    show(set)
                ),
            ));
        }
    }
    Ok(())
}

/// The comparison plots of a summary: success rate per (strategy, checks)
/// per scenario workload, and mean cost / optimum per strategy per
/// instance family. A chart with nothing to show is left out.
pub fn charts(summary: &Summary) -> Vec<(&'static str, BarChart)> {
    let mut out = vec![];
    let scenario = |r: &&super::summary::Row| r.kind == "scenario";
    let instance = |r: &&super::summary::Row| r.cost_ratio.is_some();
    if let Some(c) = chart(
        summary,
        scenario,
        |r| r.success_rate * 100.0,
        "Success rate per strategy (simulator workloads)",
        "success (%)",
    ) {
        out.push(("success", c));
    }
    if let Some(c) = chart(
        summary,
        instance,
        |r| r.cost_ratio.unwrap_or(f64::NAN),
        "Mean expected cost / optimum per strategy (instance families)",
        "cost / optimum",
    ) {
        out.push(("cost-ratio", c));
    }
    out
}

fn chart(
    summary: &Summary,
    keep: impl Fn(&&super::summary::Row) -> bool,
    value: impl Fn(&super::summary::Row) -> f64,
    title: &str,
    y_label: &str,
) -> Option<BarChart> {
    let rows: Vec<_> = summary.rows.iter().filter(keep).collect();
    let mut groups: Vec<String> = vec![];
    // One series per (strategy, checks), in report order.
    let mut series_keys: Vec<(&str, &str)> = vec![];
    for r in &rows {
        if !groups.contains(&r.workload) {
            groups.push(r.workload.clone());
        }
        let key = (r.strategy.as_str(), r.checks.as_str());
        if !series_keys.contains(&key) {
            series_keys.push(key);
        }
    }
    if groups.is_empty() {
        return None;
    }
    series_keys.sort_by_key(|&(s, c)| (super::registry::order(s), s, super::checks::order(c)));
    // Name the checks only when the chart shows more than one kind.
    let several = series_keys.iter().any(|k| k.1 != series_keys[0].1);
    let series = series_keys
        .iter()
        .map(|&(s, c)| {
            let values = groups
                .iter()
                .map(|g| {
                    rows.iter()
                        .find(|r| &r.workload == g && r.strategy == s && r.checks == c)
                        .map_or(f64::NAN, |r| value(r))
                })
                .collect();
            let name = if several {
                format!("{s} ({c})")
            } else {
                s.to_owned()
            };
            (name, values)
        })
        .collect();
    Some(BarChart {
        title: title.to_owned(),
        y_label: y_label.to_owned(),
        groups,
        series,
    })
}

/// Writes `summary.csv`, `summary.json`, `episodes.jsonl`, `calibration.csv`
/// (the answers' confidence against how often they were right) and the plots
/// (`success.svg/png`, `cost-ratio.svg/png`, `calibration.svg/png`) into `dir`; returns the
/// paths written.
pub fn write_outputs(
    dir: &Path,
    records: &[EpisodeRecord],
    summary: &Summary,
) -> Result<Vec<PathBuf>, HarnessError> {
    std::fs::create_dir_all(dir).map_err(|e| out_err(dir, e))?;
    let mut written = vec![
        write(&dir.join("summary.csv"), summary.to_csv())?,
        write(&dir.join("summary.json"), summary.to_json() + "\n")?,
        write(&dir.join("episodes.jsonl"), to_json_lines(records))?,
    ];
    let calibration = super::calibration::calibration(records);
    written.push(write(
        &dir.join("calibration.csv"),
        super::calibration::calibration_csv(&calibration),
    )?);
    let mut charts = charts(summary);
    charts.extend(super::calibration::calibration_chart(&calibration).map(|c| ("calibration", c)));
    for (name, c) in charts {
        let svg = dir.join(format!("{name}.svg"));
        let text = c
            .svg_sized(PNG_SIZE.0, PNG_SIZE.1)
            .map_err(|e| out_err(&svg, e))?;
        written.push(write(&svg, text)?);
        let png = dir.join(format!("{name}.png"));
        let bytes = c
            .png(PNG_SIZE.0, PNG_SIZE.1)
            .map_err(|e| out_err(&png, e))?;
        written.push(write(&png, bytes)?);
    }
    Ok(written)
}
