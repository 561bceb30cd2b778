//! `ferret eval` end to end: bad names, the files written, shards and merge.

use std::path::PathBuf;
use std::process::{Command, Output};

fn ferret(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ferret"))
        .args(args)
        .output()
        .expect("ferret runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch directory under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn unknown_workload_lists_the_known_ones() {
    let o = ferret(&["eval", "--workloads", "gas-bottles,kitchen", "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("unknown workload `kitchen`"), "{e}");
    assert!(
        e.contains("gas-bottles, ethanol, gen, gen-noise, gen-noise-harsh, depth2, depth3, travel"),
        "{e}"
    );
    assert!(stdout(&o).is_empty());
}

#[test]
fn unknown_strategy_lists_the_known_ones() {
    let o = ferret(&["eval", "--strategies", "paper,greedy", "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("unknown strategy `greedy`"), "{e}");
    assert!(e.contains("paper, paper-ordered, nearest, ratio"), "{e}");
}

#[test]
fn bad_shard_is_refused() {
    let o = ferret(&["eval", "--shard", "3/3", "--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("bad shard `3/3`"), "{}", stderr(&o));
}

#[test]
fn eval_writes_its_files_and_prints_the_table() {
    let dir = scratch("eval-files");
    let out = dir.display().to_string();
    let o = ferret(&[
        "eval",
        "--workloads",
        "gas-bottles,depth2",
        "--strategies",
        "paper,ratio",
        "--episodes",
        "4",
        "--out",
        &out,
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.starts_with("workload"), "{s}");
    // gas-bottles: 2 strategies × 2 checks × 4 seeds; depth2: 2 × 4, once.
    for needle in [
        "gas-bottles  paper     perfect",
        "gas-bottles  paper     bayes",
        "depth2       ratio     perfect",
        "engine-bridge",
        "obs/paper",
        "24 episode records",
    ] {
        assert!(s.contains(needle), "{needle} in\n{s}");
    }
    for f in [
        "summary.csv",
        "summary.json",
        "episodes.jsonl",
        "success.svg",
        "success.png",
        "cost-ratio.svg",
        "cost-ratio.png",
    ] {
        let p = dir.join(f);
        assert!(
            std::fs::metadata(&p).map(|m| m.len() > 0).unwrap_or(false),
            "{f}"
        );
    }
    let jsonl = std::fs::read_to_string(dir.join("episodes.jsonl")).unwrap();
    assert_eq!(jsonl.lines().count(), 24);
    assert!(jsonl.lines().all(|l| l.contains(r#""checks":"#)), "{jsonl}");
    let csv = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7, "{csv}");
    assert!(
        csv.starts_with("workload,kind,strategy,checks,method,"),
        "{csv}"
    );
    assert!(csv.contains(",obs_vs_paper,"), "{csv}");
    // No progress bar when stderr is not a terminal.
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn shards_merge_into_the_unsharded_summary() {
    let dir = scratch("eval-shards");
    let base = [
        "eval",
        "--workloads",
        "ethanol,gen-noise,depth3",
        "--strategies",
        "paper,nearest",
        "--episodes",
        "5",
        "--seed",
        "3",
        "--quiet",
    ];
    let whole = dir.join("whole").display().to_string();
    let mut args = base.to_vec();
    args.extend(["--out", &whole]);
    assert_eq!(ferret(&args).status.code(), Some(0));
    let shards = dir.join("shards").display().to_string();
    for i in 0..2 {
        let shard = format!("{i}/2");
        let mut args = base.to_vec();
        args.extend(["--shard", &shard, "--out", &shards]);
        let o = ferret(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stdout(&o).contains(&format!("shard-{i}-of-2.jsonl")));
    }
    let merged = dir.join("merged").display().to_string();
    let s0 = dir.join("shards/shard-0-of-2.jsonl").display().to_string();
    let s1 = dir.join("shards/shard-1-of-2.jsonl").display().to_string();
    let o = ferret(&["eval", "merge", &s0, &s1, "--out", &merged]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("50 episode records from 2 files"),
        "{}",
        stdout(&o)
    );
    // Equal apart from the timing columns.
    let untimed = |dir: &str| {
        let text = std::fs::read_to_string(PathBuf::from(dir).join("summary.json")).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        for row in v["rows"].as_array_mut().unwrap() {
            for k in ["decision_us", "episode_us", "planner_time_ms"] {
                row.as_object_mut().unwrap().remove(k);
            }
        }
        v
    };
    assert_eq!(untimed(&merged), untimed(&whole));
    // Overlapping shards are refused.
    let o = ferret(&["eval", "merge", &s0, &s0, "--out", &merged]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("appears twice"), "{}", stderr(&o));
}

#[test]
fn checks_and_target_choose_the_engine() {
    let dir = scratch("eval-checks");
    let out = dir.display().to_string();
    let o = ferret(&[
        "eval",
        "--workloads",
        "gen-noise,depth2",
        "--strategies",
        "paper",
        "--checks",
        "bayes",
        "--target",
        "unique",
        "--episodes",
        "3",
        "--out",
        &out,
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("gen-noise  paper     bayes"), "{s}");
    assert!(s.contains("depth2     paper     perfect"), "{s}");
    assert!(!s.contains("gen-noise  paper     perfect"), "{s}");
    assert!(s.contains("6 episode records"), "{s}");
    // Merging keeps the field.
    let merged = dir.join("merged").display().to_string();
    let episodes = dir.join("episodes.jsonl").display().to_string();
    let o = ferret(&["eval", "merge", &episodes, "--out", &merged]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("gen-noise  paper     bayes"),
        "{}",
        stdout(&o)
    );
    let jsonl = std::fs::read_to_string(dir.join("merged/episodes.jsonl")).unwrap();
    assert_eq!(
        jsonl
            .lines()
            .filter(|l| l.contains(r#""checks":"bayes""#))
            .count(),
        3
    );
}

#[test]
fn bad_checks_and_target_are_refused() {
    for args in [
        &["eval", "--checks", "perfect,fuzzy", "--quiet"][..],
        &["eval", "--target", "several", "--quiet"][..],
    ] {
        let o = ferret(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert!(e.contains("invalid value"), "{e}");
        assert!(
            e.contains("[possible values: perfect, bayes]")
                || e.contains("[possible values: independent, unique, domain]"),
            "{e}"
        );
        assert!(stdout(&o).is_empty());
    }
}

/// `--scenario` runs a user's scenario files (a file or a directory of
/// them) as workloads named by their paths. A copy of a built-in scenario
/// gives, seed for seed, the built-in workload's figures (the same
/// episodes, reached by another path); a bad file is refused with its
/// line before any work, and an empty directory is refused.
#[test]
fn scenario_files_are_workloads() {
    let dir = scratch("eval-scenario-files");
    let files = dir.join("files");
    std::fs::create_dir_all(&files).unwrap();
    for name in ["gas-bottles", "ethanol"] {
        let text = ferret_sim::builtin_source(name).unwrap();
        std::fs::write(files.join(format!("{name}.toml")), text).unwrap();
    }
    std::fs::write(files.join("notes.txt"), "not a scenario").unwrap();
    let run = |source: &[&str], out: &str| {
        let mut args = vec!["eval"];
        args.extend_from_slice(source);
        args.extend([
            "--strategies",
            "paper,ratio",
            "--episodes",
            "6",
            "--seed",
            "4",
            "--quiet",
            "--out",
            out,
        ]);
        let o = ferret(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = std::fs::read_to_string(PathBuf::from(out).join("summary.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["rows"].as_array().unwrap().clone()
    };
    let files_dir = files.display().to_string();
    let from_files = run(
        &["--scenario", &files_dir],
        &dir.join("a").display().to_string(),
    );
    let builtin = run(
        &["--workloads", "gas-bottles,ethanol"],
        &dir.join("b").display().to_string(),
    );
    // Two files (the .txt is skipped) × two strategies × two checks.
    assert_eq!(from_files.len(), 8);
    let key = |row: &serde_json::Value| {
        let mut row = row.as_object().unwrap().clone();
        for k in [
            "decision_us",
            "episode_us",
            "planner_time_ms",
            "obs_vs_paper",
        ] {
            row.remove(k);
        }
        let w = row.remove("workload").unwrap();
        let w = w.as_str().unwrap();
        let stem = std::path::Path::new(w)
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap()
            .to_owned();
        (stem, row)
    };
    let mut a: Vec<_> = from_files.iter().map(key).collect();
    let mut b: Vec<_> = builtin.iter().map(key).collect();
    a.sort_by(|x, y| format!("{x:?}").cmp(&format!("{y:?}")));
    b.sort_by(|x, y| format!("{x:?}").cmp(&format!("{y:?}")));
    assert_eq!(a, b);
    assert!(
        from_files[0]["workload"]
            .as_str()
            .unwrap()
            .ends_with(".toml")
    );

    // A bad file: refused with its line, exit 1, nothing run.
    let bad = dir.join("bad.toml");
    let text = ferret_sim::builtin_source("gas-bottles").unwrap().replacen(
        "shape = \"gas-bottle\"",
        "shape = \"gas-botle\"",
        1,
    );
    std::fs::write(&bad, text).unwrap();
    let bad = bad.display().to_string();
    let o = ferret(&[
        "eval",
        "--scenario",
        &bad,
        "--quiet",
        "--out",
        &dir.join("c").display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("{bad}:")), "{}", stderr(&o));
    assert!(stderr(&o).contains("gas-botle"), "{}", stderr(&o));
    // An empty directory.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = ferret(&[
        "eval",
        "--scenario",
        &empty.display().to_string(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds no .toml scenario file"),
        "{}",
        stderr(&o)
    );
}

/// `--engine KEY=VALUE` puts scenario-file `[engine]` keys on top of every
/// scenario's settings: bad ones are refused before any work (exit 1,
/// naming the key or the expected form), good ones change the figures.
#[test]
fn engine_overrides_are_checked_and_applied() {
    for (pair, says) in [
        ("accept-answer", "KEY=VALUE"),
        ("no-such-key=1", "no-such-key"),
        ("recover-floor=0", "recover-floor"),
        ("checks=\"perfect\"", "--checks"),
    ] {
        let o = ferret(&[
            "eval",
            "--workloads",
            "gen-noise",
            "--engine",
            pair,
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(1), "{pair}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{pair}: {}", stderr(&o));
        assert!(stdout(&o).is_empty(), "{pair}");
    }
    let run = |engine: &[&str]| {
        let out = scratch(&format!("engine-overrides-{}", engine.len()));
        let mut args = vec![
            "eval",
            "--workloads",
            "gen-noise",
            "--strategies",
            "paper",
            "--checks",
            "bayes",
            "--episodes",
            "60",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ];
        for e in engine {
            args.extend(["--engine", e]);
        }
        let o = ferret(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        std::fs::read_to_string(out.join("summary.csv")).expect("summary written")
    };
    // Issue 9's engine answers at once: fewer observations, so another table.
    assert_ne!(
        run(&[]),
        run(&["accept-answer=0", "recover-floor=1", "max-readings=6"])
    );
}

/// `ferret run` takes the same overrides and the exploration mode.
#[test]
fn run_takes_engine_overrides_and_the_exploration_mode() {
    let out = scratch("run-engine");
    let o = ferret(&[
        "run",
        "houses:3",
        "--seed",
        "3",
        "--engine",
        "accept-answer=0.999",
        "--exploration",
        "point",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("Result:"), "{}", stdout(&o));
    // As any setting `ferret run` refuses (a bad --seed, an unknown
    // scenario): exit 2, naming the key and its range.
    let o = ferret(&["run", "houses:3", "--engine", "reject=0.7", "--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("reject"), "{}", stderr(&o));
}

/// `--mismatch`: a bad list is refused before any work, naming the value
/// and why; a good one gives a row per factor, the mismatch column and,
/// at factor 1, the same records as a sweep without it.
#[test]
fn mismatch_factors_are_checked_and_give_a_row_each() {
    let bad: &[(&str, &str)] = &[
        ("0.5,x", "`x` is not a number"),
        ("", "--mismatch is empty"),
        ("-1", "`-1` is outside [0, 10]"),
        ("11", "`11` is outside [0, 10]"),
        ("1,2,2", "`2` is given twice"),
    ];
    for (list, why) in bad {
        let o = ferret(&[
            "eval",
            "--workloads",
            "gen-noise",
            "--mismatch",
            list,
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(1), "{list}: {}", stderr(&o));
        assert!(stderr(&o).contains(why), "{list}: {}", stderr(&o));
        assert!(stdout(&o).is_empty());
    }
    let dir = scratch("eval-mismatch");
    let common = [
        "eval",
        "--workloads",
        "gen-noise",
        "--strategies",
        "paper",
        "--checks",
        "bayes",
        "--episodes",
        "3",
        "--quiet",
    ];
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name).display().to_string();
        let mut args: Vec<&str> = common.to_vec();
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", &out]);
        let o = ferret(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        (
            stdout(&o),
            std::fs::read_to_string(dir.join(name).join("episodes.jsonl")).unwrap(),
        )
    };
    let (table, both) = run("both", &["--mismatch", "1,2"]);
    assert!(
        table.lines().next().unwrap().contains("mismatch"),
        "{table}"
    );
    assert!(table.contains("2×"), "{table}");
    let (plain_table, plain) = run("plain", &[]);
    // (The output directory's name holds the word: the header only.)
    let header = plain_table.lines().next().unwrap();
    assert!(!header.contains("mismatch"), "{plain_table}");
    let csv = std::fs::read_to_string(dir.join("both").join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2, "{csv}");
    let strip = |line: &str| {
        let mut v: serde_json::Value = serde_json::from_str(line).unwrap();
        v["wall_us"] = 0.into();
        v
    };
    let at_one: Vec<_> = both
        .lines()
        .filter(|l| !l.contains("\"mismatch\""))
        .map(strip)
        .collect();
    let plain: Vec<_> = plain.lines().map(strip).collect();
    assert_eq!(at_one, plain);
    assert_eq!(
        both.lines()
            .filter(|l| l.contains("\"mismatch\":2.0"))
            .count(),
        3
    );
}
