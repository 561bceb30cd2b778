//! Limits of `ferret eval` and `ferret solve` on the command line: refused
//! before any work, with the option or the limit named.

use std::path::PathBuf;
use std::process::{Command, Output};

fn ferret(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ferret"))
        .args(args)
        .output()
        .expect("ferret runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn eval_refuses_numbers_out_of_range_with_exit_1() {
    let cases: &[(&[&str], &str)] = &[
        // `--tests 65` used to panic in the generator.
        (&["--workloads", "depth2", "--tests", "65"], "--tests 65"),
        (
            &["--workloads", "depth2", "--tests", "17"],
            "FAMILY_MAX_TESTS",
        ),
        (&["--workloads", "depth2", "--tests", "0"], "--tests 0"),
        (
            &["--workloads", "depth2", "--episodes", "0"],
            "--episodes 0",
        ),
        (&["--workloads", "depth2", "--threads", "0"], "--threads 0"),
    ];
    for (args, needle) in cases {
        let mut all = vec!["eval", "--quiet", "--out", "limits-never-written"];
        all.extend_from_slice(args);
        let o = ferret(&all);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(e.contains(needle), "{args:?}: {e}");
        assert!(o.stdout.is_empty(), "{args:?}: no work done");
    }
}

#[test]
fn solve_refuses_what_the_optimum_cannot_do_and_runaway_files() {
    // An OR of 24 tests: 2^24 states, past MAX_SOLVE_STATES (it used to run for minutes).
    let tests: Vec<String> = (0..24)
        .map(|i| format!(r#""x{i}": {{"p": 0.5, "cost": 1}}"#))
        .collect();
    let leaves: Vec<String> = (0..24).map(|i| format!(r#"{{"test": "x{i}"}}"#)).collect();
    let json = format!(
        r#"{{"tests": {{{}}}, "candidates": [{{"name": "K", "feature": {{"or": [{}]}}}}]}}"#,
        tests.join(", "),
        leaves.join(", ")
    );
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("limits-24.json");
    std::fs::write(&path, json).unwrap();
    let o = ferret(&["solve", path.to_str().unwrap()]);
    let e = stderr(&o);
    assert_ne!(o.status.code(), Some(0), "{e}");
    assert!(
        e.contains("MAX_SOLVE_STATES") && e.contains("22 used tests"),
        "{e}"
    );
    if std::path::Path::new("/dev/zero").exists() {
        let o = ferret(&["solve", "/dev/zero"]);
        let e = stderr(&o);
        assert_ne!(o.status.code(), Some(0), "{e}");
        assert!(e.contains("MAX_JSON_BYTES"), "{e}");
    }
}

#[test]
fn eval_help_states_the_ranges_the_harness_holds() {
    use ferret_eval::harness::{FAMILY_MAX_TESTS, MAX_EPISODES, MAX_THREADS};
    let o = ferret(&["eval", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    for max in [MAX_EPISODES as usize, FAMILY_MAX_TESTS, MAX_THREADS] {
        assert!(help.contains(&format!("1 to {max}")), "{max}:\n{help}");
    }
}
