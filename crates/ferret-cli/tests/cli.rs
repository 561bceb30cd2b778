//! The `ferret` binary, end to end: exit codes and output.

use crate::common;

use std::path::PathBuf;
use std::process::Command;

use common::{ferret, scratch, stderr, stdout};

#[test]
fn check_accepts_the_paper_domain() {
    let o = ferret(&["check", "domains/paper.fer"]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    assert_eq!(stdout(&o), "domains/paper.fer: ok\n");
}

const BAD: &str = "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
feature smell(?x : object) : {ethanol, none} by smell-of(?x);
prior smell(?x) = ethanol : 1.5;
query q = find(object(?x)):(<colour(?x) = red>).
";

#[test]
fn check_reports_errors_with_file_line_col_and_exits_1() {
    let path = scratch("bad.fer", BAD);
    let o = ferret(&["check", &path]);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o).replace(&path, "bad.fer");
    assert!(
        out.contains("bad.fer:3:29: error[probability-out-of-range]"),
        "{out}"
    );
    assert!(
        out.contains("bad.fer:4:30: error[unknown-feature]"),
        "{out}"
    );
    insta::assert_snapshot!(out);
}

#[test]
fn check_json_is_machine_readable() {
    let path = scratch("bad-json.fer", BAD);
    let o = ferret(&["check", "--json", &path, "domains/paper.fer"]);
    assert_eq!(o.status.code(), Some(1));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(doc["errors"], 2);
    assert_eq!(doc["files"].as_array().unwrap().len(), 2);
    let first = &doc["files"][0]["diagnostics"][0];
    assert_eq!(first["line"], 3);
    assert_eq!(first["code"], "probability-out-of-range");
    assert_eq!(doc["files"][1]["diagnostics"].as_array().unwrap().len(), 0);
}

#[test]
fn syntax_errors_exit_1_too() {
    let path = scratch("syntax.fer", "feature shape(?x : object) by;\n");
    let o = ferret(&["check", &path]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("error[syntax]"), "{}", stdout(&o));
}

#[test]
fn missing_file_is_an_error_exit_2() {
    let o = ferret(&["check", "no/such/file.fer"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot read no/such/file.fer"), "{err}");
}

#[test]
fn explain_without_a_file_explains_the_bundled_paper_domain() {
    let o = ferret(&["explain"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    assert!(
        out.starts_with("domains/paper.fer: checked, no errors"),
        "{out}"
    );
    for q in [
        "marked",
        "marked-gas-bottle",
        "ethanol-container",
        "tea-cup",
    ] {
        assert!(
            out.contains(&format!("query {q} = find(object(?x))")),
            "{q} missing:\n{out}"
        );
    }
    // Example 2's arithmetic for an object with 3 locations: 1 - (1/2)^3.
    assert!(out.contains("P(c) = 0.8750"), "{out}");
}

/// `cargo run --release` with no arguments: the gas-bottles demo, written
/// to ./ferret-out.
#[test]
fn no_arguments_runs_the_gas_bottles_demo() {
    let cwd = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("no-args");
    let _ = std::fs::remove_dir_all(&cwd);
    std::fs::create_dir_all(&cwd).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_ferret"))
        .current_dir(&cwd)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout(&o).starts_with("gas-bottles: "), "{}", stdout(&o));
    assert!(cwd.join("ferret-out/trace.jsonl").exists());
}

#[test]
fn explain_rejects_an_unknown_query() {
    let o = ferret(&["explain", "--query", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("has no query `nope`"));
}

/// A file that cannot be read does not hide the others' diagnostics: every
/// readable file is reported, then the command fails (exit 2) naming each
/// unreadable one.
#[test]
fn check_reports_every_readable_file_before_an_unreadable_one() {
    let bad = scratch("bad-among-missing.fer", BAD);
    let o = ferret(&[
        "check",
        "domains/paper.fer",
        "no/such/first.fer",
        &bad,
        "no/such/second.fer",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("domains/paper.fer: ok"), "{out}");
    assert!(
        out.contains(&format!("{bad}:3:29: error[probability-out-of-range]")),
        "{out}"
    );
    assert!(
        out.contains("2 error(s), 0 warning(s) in 2 file(s)"),
        "{out}"
    );
    let err = stderr(&o);
    for missing in ["no/such/first.fer", "no/such/second.fer"] {
        assert!(err.contains(&format!("cannot read {missing}")), "{err}");
    }

    let o = ferret(&["check", "--json", "domains/paper.fer", "no/such/file.fer"]);
    assert_eq!(o.status.code(), Some(2));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(doc["files"][0]["file"], "domains/paper.fer");
    assert_eq!(doc["unreadable"][0]["file"], "no/such/file.fer");
}

/// An endless or oversized file is refused at the limit, naming it, by
/// every command that reads a domain.
#[cfg(unix)]
#[test]
fn a_domain_file_past_the_size_limit_is_refused() {
    let big = scratch("big.fer", &"// padding\n".repeat(100_000));
    for args in [
        ["check", "/dev/zero"],
        ["explain", "/dev/zero"],
        ["check", big.as_str()],
    ] {
        let o = ferret(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert!(
            err.contains(&format!(
                "cannot read {}: it is larger than the limit MAX_SOURCE_BYTES = 1048576 bytes",
                args[1]
            )),
            "{args:?}: {err}"
        );
    }
}

/// The binary shows the examples (crates/ferret-cli/src/help.rs, whose
/// tests parse each one) under every form of help.
#[test]
fn help_shows_examples() {
    for args in [
        &["--help"][..],
        &["-h"],
        &["run", "--help"],
        &["help", "check"],
        &["eval", "merge", "--help"],
    ] {
        let o = ferret(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(
            stdout(&o).contains("\nExamples:\n  ferret"),
            "{args:?}: {}",
            stdout(&o)
        );
    }
}

/// An error quoting what the user gave (here a file name with a terminal
/// escape and a line break) is printed escaped, its own lines kept.
#[test]
fn errors_are_printed_escaped() {
    let o = ferret(&["check", "no\u{1b}[2J\nfile.fer", "no/such/file.fer"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains(r"cannot read no\u{1b}[2J\u{a}file.fer: "),
        "{err}"
    );
    assert!(!err.contains('\u{1b}'), "{err:?}");
    assert_eq!(
        err.lines().count(),
        3,
        "a heading and one line a file: {err}"
    );
}
