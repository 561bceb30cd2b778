//! `ferret run` and `ferret eval` on the generators of series 2 and of
//! homes: `gen2-noise:15`, `houses:7`, `--workloads houses-noise`.

use crate::common;

use common::{assert_exit, ferret, out_dir, stderr, stdout};

#[test]
fn ferret_run_takes_series_2_and_homes_by_seed() {
    let dir = out_dir("generated-new");
    // (argument, the scenario's name the output starts with)
    let cases = [
        ("gen2-noise:15", "gen2-15"),
        ("gen2:3", "gen2-3"),
        ("houses:7", "houses-s"),
        ("houses-noise:7", "houses-s"),
    ];
    for (arg, name) in cases {
        let o = ferret(&["run", arg, "--quiet", "--out", dir.to_str().unwrap()]);
        assert_exit(&o, 0, arg);
        let out = stdout(&o);
        assert!(out.starts_with(name), "{arg}: {out}");
        assert!(out.contains("Result:"), "{arg}: {out}");
    }
    let o = ferret(&["run", "houses:x", "--quiet", "--out", dir.to_str().unwrap()]);
    assert_exit(&o, 2, "houses:x");
    let err = stderr(&o);
    assert!(
        err.contains("the generator seed `x` is not a whole number"),
        "{err}"
    );
}

#[test]
fn ferret_eval_runs_the_homes_when_named() {
    let dir = out_dir("eval-houses");
    let o = ferret(&[
        "eval",
        "--workloads",
        "houses-noise",
        "--strategies",
        "paper",
        "--episodes",
        "20",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "eval houses-noise");
    let jsonl = std::fs::read_to_string(dir.join("episodes.jsonl")).expect("episodes.jsonl");
    // 20 seeds × 1 strategy × 2 checks.
    assert_eq!(jsonl.lines().count(), 40);
    assert!(
        jsonl
            .lines()
            .all(|l| l.contains("\"workload\":\"houses-noise\""))
    );
}
