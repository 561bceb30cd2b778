//! `ferret calibrate` end to end: logs written by `ferret eval --logs`
//! calibrate the domain, the patch checks, and bad input is refused with
//! its place named, never a panic.

use crate::common;

use common::{assert_exit, ferret, out_dir, scratch, stderr, stdout};

/// `ferret eval --logs` on 30 noisy generated worlds, then `ferret
/// calibrate` on the logs: labelled (the simulator writes the truth),
/// the fragment and the patched domain written, the patch a valid domain
/// whose mark detector is the estimate printed.
#[test]
fn eval_logs_calibrate_the_domain() {
    let dir = out_dir("calibrate-logs");
    let logs = dir.join("logs");
    let o = ferret(&[
        "eval",
        "--workloads",
        "gen-noise",
        "--strategies",
        "ratio",
        "--checks",
        "bayes",
        "--episodes",
        "30",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        "--logs",
        logs.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "eval --logs");
    let files: Vec<_> = std::fs::read_dir(logs.join("gen-noise")).unwrap().collect();
    assert_eq!(files.len(), 30, "one log per episode");
    let (fragment, patch) = (dir.join("sensors.fer"), dir.join("calibrated.fer"));
    let o = ferret(&[
        "calibrate",
        logs.to_str().unwrap(),
        "--out",
        fragment.to_str().unwrap(),
        "--patch",
        patch.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "calibrate");
    let report = stdout(&o);
    assert!(
        report.contains("labelled calibration: 30 episodes"),
        "{report}"
    );
    assert!(report.contains("look-for-mark otherwise:"), "{report}");
    let fragment = std::fs::read_to_string(&fragment).unwrap();
    assert!(fragment.contains("sensor look-for-mark {"), "{fragment}");
    let o = ferret(&["check", patch.to_str().unwrap()]);
    assert_exit(&o, 0, "the patched domain checks");
    // Unlabelled, as JSON: the same templates.
    let o = ferret(&[
        "calibrate",
        logs.to_str().unwrap(),
        "--unlabelled",
        "--bootstrap",
        "5",
        "--json",
    ]);
    assert_exit(&o, 0, "calibrate --unlabelled");
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["method"], "unlabelled");
    assert_eq!(v["episodes"], 30);
    // By default each feature read is weighed per run and fact by fact.
    let tests = v["tests"].as_array().expect("the tests, as JSON");
    assert!(!tests.is_empty(), "{v}");
    assert_eq!(v["holders"], "chosen");
    for t in tests {
        assert!(t["gain"].is_f64() && t["price"].is_f64(), "{t}");
        // Taken exactly when the feature is among those fitted per run.
        let taken = v["unique"]
            .as_array()
            .unwrap()
            .iter()
            .any(|u| u == &t["feature"]);
        assert_eq!(t["chosen"], taken, "{t} {v}");
    }
    // One marked object per world: the mark facts fitted per run.
    let o = ferret(&[
        "calibrate",
        logs.to_str().unwrap(),
        "--unlabelled",
        "--unique",
        "observed-mark",
        "--bootstrap",
        "5",
    ]);
    assert_exit(&o, 0, "calibrate --unlabelled --unique observed-mark");
    assert!(
        stdout(&o).contains("look-for-mark otherwise:"),
        "{}",
        stdout(&o)
    );
    assert!(
        stdout(&o)
            .contains("unlabelled calibration (one holder per world: observed-mark): 30 episodes"),
        "{}",
        stdout(&o)
    );
    assert!(
        !stdout(&o).contains("facts fitted one by one"),
        "{}",
        stdout(&o)
    );
    // What --unique cannot take, named.
    for (extra, want) in [
        (
            &["--unique", "observed-mark"][..],
            "these logs hold labels, so they are counted: add --unlabelled",
        ),
        (
            &["--independent"][..],
            "--independent chooses how an unlabelled calibration models the truths it cannot see; these logs hold labels",
        ),
        (
            &["--unlabelled", "--unique", "colour"][..],
            "the domain has no feature `colour`",
        ),
        (
            &["--unlabelled", "--unique", "shape"][..],
            "`shape` has 5 values: name the one a single object has, as `shape=gas-bottle`",
        ),
    ] {
        let mut args = vec!["calibrate", logs.to_str().unwrap(), "--bootstrap", "0"];
        args.extend(extra);
        let o = ferret(&args);
        assert_exit(&o, 2, &format!("{extra:?}"));
        assert!(stderr(&o).contains(want), "{extra:?}: {}", stderr(&o));
    }
}

/// Bad input: the error names the file (and line) and why; exit 2.
#[test]
fn bad_logs_are_refused_with_their_place() {
    let read = |template: &str, fact: &str, value: &str| {
        format!(
            r#"{{"event":"read","step":0,"template":"{template}","fact":"{fact}","value":{value},"distance":1.0,"passing":false}}"#
        )
    };
    let table: Vec<(&str, String, &str)> = vec![
        (
            "cal-not-json.jsonl",
            "{oops".into(),
            "cal-not-json.jsonl:1: not a JSON record",
        ),
        (
            "cal-unknown-template.jsonl",
            read("peek", "observed-mark(a, a/l1)", "\"true\""),
            "cal-unknown-template.jsonl:1: the domain has no template `peek`",
        ),
        (
            "cal-wrong-template.jsonl",
            read("shape-of", "observed-mark(a, a/l1)", "\"true\""),
            "`observed-mark` is read by `look-for-mark`, not by `shape-of`",
        ),
        (
            "cal-bad-value.jsonl",
            format!("\n{}", read("shape-of", "shape(a)", "\"teapot\"")),
            "cal-bad-value.jsonl:2: `teapot` is not a value of `shape`",
        ),
        (
            "cal-no-reading.jsonl",
            r#"{"event":"decided","step":1}"#.into(),
            "no reading in the logs",
        ),
    ];
    for (name, text, want) in table {
        let path = scratch(name, &text);
        let o = ferret(&["calibrate", &path]);
        assert_exit(&o, 2, name);
        assert!(stderr(&o).contains(want), "{name}: {}", stderr(&o));
    }
    let o = ferret(&["calibrate", "no/such/dir"]);
    assert_exit(&o, 2, "a missing log");
    assert!(
        stderr(&o).contains("cannot read no/such/dir"),
        "{}",
        stderr(&o)
    );
    let empty = out_dir("calibrate-empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = ferret(&["calibrate", empty.to_str().unwrap()]);
    assert_exit(&o, 2, "an empty directory");
    assert!(stderr(&o).contains("no `.jsonl` log in"), "{}", stderr(&o));
    // Labels ask for counting; one labelled fact of a never-read sensor is
    // still a calibration (of what was read).
    let unlabelled_only = scratch(
        "cal-unlabelled.jsonl",
        &read("look-for-mark", "observed-mark(a, a/l1)", "\"true\""),
    );
    let o = ferret(&["calibrate", &unlabelled_only, "--bootstrap", "0"]);
    assert_exit(&o, 0, "a log without labels is calibrated unlabelled");
    assert!(
        stdout(&o).contains("unlabelled calibration: 1 episode,"),
        "{}",
        stdout(&o)
    );
    // Without --unique, calibrate weighs one holder per world against
    // independent facts, and one reading cannot favour it.
    assert!(
        stdout(&o).contains("\n  observed-mark: ") && stdout(&o).contains(": independent facts\n"),
        "{}",
        stdout(&o)
    );
    // With --independent it does not, and the report says what that
    // cannot see.
    let o = ferret(&[
        "calibrate",
        &unlabelled_only,
        "--bootstrap",
        "0",
        "--independent",
    ]);
    assert_exit(&o, 0, "--independent");
    assert!(
        stdout(&o)
            .contains("facts fitted one by one, as asked: where a search stops once it finds"),
        "{}",
        stdout(&o)
    );
    assert!(!stdout(&o).contains("observed-mark:"), "{}", stdout(&o));
    let o = ferret(&[
        "calibrate",
        &unlabelled_only,
        "--independent",
        "--unique",
        "observed-mark",
    ]);
    assert_exit(&o, 2, "--independent with --unique");
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}

/// A directory that links to itself is read once: the search for logs
/// ends, and the log in it is read once.
#[cfg(unix)]
#[test]
fn a_link_loop_in_the_logs_is_read_once() {
    let dir = out_dir("calibrate-loop");
    std::fs::create_dir_all(&dir).unwrap();
    let read = r#"{"event":"read","step":0,"template":"look-for-mark","fact":"observed-mark(a, a/l1)","value":"true","distance":1.0,"passing":false}"#;
    std::fs::write(dir.join("run.jsonl"), read).unwrap();
    std::os::unix::fs::symlink(&dir, dir.join("again")).unwrap();
    let o = ferret(&["calibrate", dir.to_str().unwrap(), "--bootstrap", "0"]);
    assert_exit(&o, 0, "a link loop");
    assert!(
        stdout(&o).contains("1 episode, 1 reading"),
        "{}",
        stdout(&o)
    );
}
