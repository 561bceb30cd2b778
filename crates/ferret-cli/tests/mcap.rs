//! `ferret run --mcap FILE`: every run form writes a session log whose
//! engine records are the trace.jsonl's engine events; an unwritable FILE is
//! an error naming it.

use crate::common;

use common::{assert_exit, ferret, out_dir, stderr};

/// The topics of a log read back, one per message, in file order.
fn topics(bytes: &[u8]) -> Vec<String> {
    mcap::MessageStream::new(bytes)
        .expect("an MCAP file")
        .map(|m| m.expect("a message").channel.topic.clone())
        .collect()
}

/// A built-in scenario, a generated one and a TOML file: each log ends with
/// the MCAP magic, holds one `/engine/records` message per engine event of
/// trace.jsonl, and one `/decisions` message per `decided` event there.
#[test]
fn every_run_form_writes_a_log() {
    let forms = [
        ("builtin", "gas-bottles"),
        ("generated", "gen-noise:15"),
        ("toml", "crates/ferret-sim/scenarios/occluded.toml"),
    ];
    for (name, scenario) in forms {
        let dir = out_dir(&format!("mcap-{name}"));
        let file = dir.join("log.mcap");
        std::fs::create_dir_all(&dir).expect("a scratch directory");
        let o = ferret(&[
            "run",
            scenario,
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--mcap",
            file.to_str().unwrap(),
        ]);
        assert_exit(&o, 0, name);
        let bytes = std::fs::read(&file).expect("the log");
        assert!(bytes.ends_with(mcap::MAGIC), "{name}: not finished");
        let trace = std::fs::read_to_string(dir.join("trace.jsonl")).expect("the trace");
        let events: Vec<String> = trace
            .lines()
            .map(|l| {
                let v: serde_json::Value = serde_json::from_str(l).expect("JSON");
                v["event"].as_str().expect("an event").to_owned()
            })
            .collect();
        let engine = ["perceived", "decided", "checked", "explored", "read"];
        let count = |t: &str| topics(&bytes).iter().filter(|x| *x == t).count();
        let engine_events = events
            .iter()
            .filter(|e| engine.contains(&e.as_str()))
            .count();
        assert_eq!(count("/engine/records"), engine_events, "{name}");
        let decided = events.iter().filter(|e| *e == "decided").count();
        assert_eq!(count("/decisions"), decided, "{name}");
        assert_eq!(count("/map"), 1, "{name}: the grid and sectors, once");
    }
}

/// A FILE in a directory that does not exist: exit 2, the file named, no panic.
#[test]
fn an_unwritable_log_is_an_error() {
    let dir = out_dir("mcap-unwritable");
    let file = dir.join("missing").join("log.mcap");
    let o = ferret(&[
        "run",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        "--mcap",
        file.to_str().unwrap(),
    ]);
    assert_exit(&o, 2, "unwritable");
    let err = stderr(&o);
    assert!(err.contains(file.to_str().unwrap()), "{err}");
    assert!(err.contains("cannot create the MCAP log"), "{err}");
}

/// Every `ferret run` command of docs/logs.md runs and writes its log (into
/// a scratch directory).
#[test]
fn the_commands_of_the_logs_doc_run() {
    let doc = include_str!("../../../docs/logs.md");
    let commands: Vec<&str> = doc
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| l.starts_with("ferret run "))
        .collect();
    assert_eq!(commands.len(), 3, "{commands:?}");
    for (i, command) in commands.iter().enumerate() {
        let dir = out_dir(&format!("mcap-doc-{i}"));
        std::fs::create_dir_all(&dir).expect("a scratch directory");
        let mut words: Vec<String> = command
            .split_whitespace()
            .skip(1)
            .map(String::from)
            .collect();
        let at = words.iter().position(|w| w == "--mcap").expect("--mcap") + 1;
        let file = dir.join(&words[at]);
        words[at] = file.display().to_string();
        if !words.iter().any(|w| w == "--quiet") {
            words.push("--quiet".into());
        }
        words.extend(["--out".into(), dir.display().to_string()]);
        let args: Vec<&str> = words.iter().map(String::as_str).collect();
        assert_exit(&ferret(&args), 0, command);
        let bytes = std::fs::read(&file).expect("the log");
        assert!(bytes.ends_with(mcap::MAGIC), "{command}");
    }
}
