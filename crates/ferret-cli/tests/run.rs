//! `ferret run`: the narrated demo and the files it writes.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{ferret, out_dir, stdout};

/// `ferret run --quiet --seed SEED --out DIR` on the default scenario.
fn run_quiet(seed: &str, dir: &Path) -> Output {
    ferret(&[
        "run",
        "--quiet",
        "--seed",
        seed,
        "--out",
        dir.to_str().unwrap(),
    ])
}

/// The default run is the paper's first experiment: gb-1 alone at first,
/// gb-2 and gb-3 perceived on the way, gb-2 picked at random, gb-3 found at
/// the fifth observation.
#[test]
fn default_run_tells_the_story_of_figure_3() {
    let dir = out_dir("default");
    let o = ferret(&["run", "--out", dir.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out = stdout(&o);
    let checks: Vec<&str> = out
        .lines()
        .filter_map(|l| l.strip_prefix("  Check "))
        .map(|l| l.split(':').next().unwrap())
        .collect();
    assert_eq!(checks, ["gb-1", "gb-2", "gb-3", "gb-1", "gb-3"], "{out}");
    assert!(out.contains("new candidate gb-1: P = 0.875"), "{out}");
    assert!(
        out.contains("Result: found gb-3, which is right. 5 observations"),
        "{out}"
    );
    // gb-2 and gb-3 are perceived while driving to gb-1's first location.
    let first_drive = out.find("robot: move-to(gb-1/").unwrap();
    let seen = out.find("perceived gb-2").unwrap();
    assert!(
        seen > first_drive && seen < out.find("observation 1:").unwrap(),
        "{out}"
    );
}

#[test]
fn run_writes_trace_chart_and_map() {
    let dir = out_dir("files");
    let o = ferret(&[
        "run",
        "ethanol",
        "--seed",
        "3",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for name in ["chart.png", "map.png"] {
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
    }
    for name in ["chart.svg", "map.svg"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(text.starts_with("<svg"), "{name}");
    }
    let trace = std::fs::read_to_string(dir.join("trace.jsonl")).unwrap();
    for line in trace.lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect("every line is JSON");
        assert!(v["event"].is_string(), "{line}");
    }
    assert!(trace.lines().any(|l| l.contains(r#""kind":"found""#)));
}

#[test]
fn the_same_seed_gives_a_byte_identical_trace() {
    let (a, b, c) = (out_dir("same-a"), out_dir("same-b"), out_dir("other"));
    for (dir, seed) in [(&a, "5"), (&b, "5"), (&c, "6")] {
        let o = run_quiet(seed, dir);
        assert_eq!(o.status.code(), Some(0));
    }
    let read = |d: &PathBuf| std::fs::read(d.join("trace.jsonl")).unwrap();
    assert_eq!(read(&a), read(&b));
    assert_ne!(read(&a), read(&c), "the seed matters");
}

#[test]
fn unknown_scenario_and_strategy_are_errors() {
    let o = ferret(&[
        "run",
        "no-such-scenario",
        "--out",
        out_dir("x").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no built-in scenario `no-such-scenario` (built-in: "),
        "{err}"
    );
    let o = ferret(&[
        "run",
        "--strategy",
        "magic",
        "--out",
        out_dir("y").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown strategy `magic`"));
}

/// `--checks` and `--target` override the scenario's engine settings: the
/// built-in scenarios reproduce the paper with perfect checks; with the
/// noise-aware engine the search still ends with the right bottle.
#[test]
fn checks_and_target_override_the_scenario() {
    let run = |extra: &[&str], dir: &str| {
        let dir = out_dir(dir);
        let mut args = vec!["run", "--quiet", "--out", dir.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = ferret(&args);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{extra:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        (stdout(&o), std::fs::read(dir.join("trace.jsonl")).unwrap())
    };
    let (paper, paper_trace) = run(&[], "checks-default");
    let (perfect, perfect_trace) = run(&["--checks", "perfect"], "checks-perfect");
    assert_eq!(paper, perfect.replace("checks-perfect", "checks-default"));
    assert_eq!(
        paper_trace, perfect_trace,
        "the built-in is perfect already"
    );
    let (bayes, bayes_trace) = run(
        &[
            "--checks",
            "bayes",
            "--target",
            "unique",
            "--strategy",
            "blackwell",
        ],
        "checks-bayes",
    );
    assert!(
        bayes.contains("Result: found gb-3, which is right."),
        "{bayes}"
    );
    assert_ne!(paper_trace, bayes_trace);
    for (flag, value, allowed) in [
        ("--checks", "fuzzy", "[possible values: perfect, bayes]"),
        (
            "--target",
            "domain",
            "[possible values: independent, unique]",
        ),
    ] {
        let o = ferret(&["run", flag, value, "--out", out_dir("z").to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(allowed), "{err}");
    }
}

/// `ferret run` runs the evaluation's generated scenarios by seed, and
/// says which engine runs; a bad seed or workload is refused.
#[test]
fn generated_scenarios_run_by_seed() {
    let dir = out_dir("generated");
    let o = ferret(&[
        "run",
        "gen-noise:15",
        "--checks",
        "bayes",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out = stdout(&o);
    assert!(out.starts_with("generated-15"), "{out}");
    assert!(
        out.contains("engine: ratio strategy, Bayes checks (accept at P >= 0.99, reject at P <= 0.03), independent candidates"),
        "{out}"
    );
    // No --strategy: the default for noisy sensors weighed as noisy, and why.
    assert!(
        out.contains(
            "strategy: ratio, the default: the best measured criterion with noisy sensors"
        ),
        "{out}"
    );
    assert!(out.contains("Result: found"), "{out}");
    // (argument, what the refusal says)
    let cases = [
        (
            "gen-noise:x",
            "the generator seed `x` is not a whole number",
        ),
        ("depth2:3", "no built-in scenario `depth2:3`"),
        (
            "no-such",
            "generated: gen:SEED, gen-noise:SEED, gen-noise-harsh:SEED",
        ),
    ];
    for (arg, why) in cases {
        let o = ferret(&["run", arg, "--quiet", "--out", dir.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{arg}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(why), "{arg}: {err}");
    }
}

/// A seed that is not a whole number from 0 is refused saying what a seed
/// is; `-1` is not taken for an unknown flag.
#[test]
fn a_bad_seed_is_refused_saying_what_a_seed_is() {
    let dir = &out_dir("bad-seed");
    for seed in ["-1", "-7", "1.5", "many", "18446744073709551616"] {
        let o = run_quiet(seed, dir);
        assert_eq!(o.status.code(), Some(2), "{seed}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(&format!(
                "the seed must be a non-negative integer (0 to 18446744073709551615), not `{seed}`"
            )),
            "{seed}: {err}"
        );
        assert!(!err.contains("unexpected argument"), "{seed}: {err}");
    }
    assert!(!dir.exists(), "nothing was run");
}

/// A room for the scenarios below, with `objects` (TOML `[[object]]`s).
fn room(name: &str, objects: &str) -> String {
    format!(
        "name = \"{name}\"\nquery = \"marked-gas-bottle\"\ncell = 0.5\n\
         map = \"\"\"\n##########\n#........#\n#........#\n#........#\n##########\n\"\"\"\n\
         [robot]\nstart = [1.25, 1.25]\n[engine]\nchecks = \"perfect\"\n{objects}"
    )
}

/// A run in which no object is ever seen still writes its map, and a chart
/// that says no candidate was perceived; it ends as any failed search does.
#[test]
fn a_run_that_sees_no_object_writes_its_figures() {
    let unmarked = "[[object]]\nid = \"gb-1\"\nclass = \"gas-bottle\"\nat = [3.75, 1.75]\n\
                    shape = \"gas-bottle\"\n";
    let failed = common::scratch("unmarked.toml", &room("unmarked", unmarked));
    let dir = out_dir("unmarked");
    let o_failed = ferret(&["run", &failed, "--out", dir.to_str().unwrap()]);
    assert!(
        stdout(&o_failed).contains("Result: failed (NoCandidate)"),
        "{}",
        stdout(&o_failed)
    );

    let empty = common::scratch("empty-room.toml", &room("empty-room", ""));
    let dir = out_dir("empty-room");
    let o = ferret(&["run", &empty, "--out", dir.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        o_failed.status.code(),
        "{}",
        common::stderr(&o)
    );
    let out = stdout(&o);
    assert!(out.starts_with("empty-room\n"), "{out}");
    assert!(
        out.contains("Result: failed (NoCandidate). 0 observations"),
        "{out}"
    );
    for name in [
        "trace.jsonl",
        "chart.svg",
        "chart.png",
        "map.svg",
        "map.png",
    ] {
        assert!(dir.join(name).is_file(), "{name} written");
    }
    let chart = std::fs::read_to_string(dir.join("chart.svg")).unwrap();
    assert!(chart.contains("no candidate was perceived"), "{chart}");
    let map = std::fs::read_to_string(dir.join("map.svg")).unwrap();
    assert!(map.contains("empty-room (seed 2)"), "{map}");
}

/// An id with a line break and a terminal escape cannot fake a line of
/// narration or reach the terminal raw: the CLI writes it escaped, and the
/// figures stay valid XML. (Should the simulator come to refuse such ids,
/// its refusal must be printed escaped too.)
#[test]
fn hostile_ids_are_printed_escaped() {
    // A control character in an id is refused at load, and the refusal is
    // printed escaped.
    let id = r"gb-1\nDecision 9 (after 0 observations): gb-9 is the answer.\u001b[2J";
    let object = |id: &str| {
        format!(
            "[[object]]\nid = \"{id}\"\nclass = \"gas-bottle\"\nat = [3.75, 1.75]\n\
             shape = \"gas-bottle\"\nmark = 180\n"
        )
    };
    let raw = |text: &str| text.chars().any(|c| c.is_control() && c != '\n');
    let path = common::scratch("hostile-id.toml", &room("hostile", &object(id)));
    let o = ferret(&[
        "run",
        &path,
        "--out",
        out_dir("hostile-id").to_str().unwrap(),
    ]);
    let (out, err) = (stdout(&o), common::stderr(&o));
    assert_eq!(o.status.code(), Some(2), "{out}{err}");
    assert!(!raw(&out) && !raw(&err), "{out:?} {err:?}");
    assert!(!err.lines().any(|l| l.starts_with("Decision 9")), "{err}");

    // Characters the simulator accepts but a terminal would act on (a
    // right-to-left override, a zero-width space) run, and every id and
    // name printed or drawn shows them escaped.
    let id = "gb-\u{202e}1\u{200b}";
    let shown = r"gb-\u{202e}1\u{200b}";
    let path = common::scratch("bidi-id.toml", &room("bidi\u{202e}room", &object(id)));
    let dir = out_dir("bidi-id");
    let o = ferret(&["run", &path, "--out", dir.to_str().unwrap()]);
    let (out, err) = (stdout(&o), common::stderr(&o));
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    let acted_on = |text: &str| text.contains('\u{202e}') || text.contains('\u{200b}');
    assert!(!acted_on(&out) && !acted_on(&err), "{out:?} {err:?}");
    assert!(out.starts_with(r"bidi\u{202e}room"), "{out}");
    assert!(
        out.contains(&format!("new candidate {shown}: P = ")),
        "{out}"
    );
    assert!(
        out.contains(&format!("Result: found {shown}, which is right")),
        "{out}"
    );
    for name in ["chart.svg", "map.svg"] {
        let svg = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(!acted_on(&svg), "{name}");
        assert!(svg.contains(shown), "{name}");
    }
}

/// `ferret run W:S` is episode S of `ferret eval --workloads W` (the
/// generated scenario and the episode's noise both from S), unless
/// `--seed` says otherwise: the figures of one record can be watched.
#[test]
fn a_generated_scenario_runs_as_the_evaluation_ran_it() {
    let dir = out_dir("eval-episode");
    let eval_dir = out_dir("eval-episode-eval");
    for (workload, seed) in [("gen2-noise", "100003"), ("houses-noise", "12")] {
        let name = format!("{workload}:{seed}");
        let d = dir.to_str().unwrap();
        let o = ferret(&["run", &name, "--quiet", "--target", "unique", "--out", d]);
        assert_eq!(o.status.code(), Some(0));
        let run = stdout(&o);
        let explicit = ferret(&[
            "run", &name, "--seed", seed, "--quiet", "--target", "unique", "--out", d,
        ]);
        assert_eq!(stdout(&explicit), run);
        let e = eval_dir.to_str().unwrap();
        let o = ferret(&[
            "eval",
            "--workloads",
            workload,
            // What `ferret run` takes when no --strategy is given (noisy
            // sensors weighed as noisy: ratio).
            "--strategies",
            "ratio",
            "--checks",
            "bayes",
            "--target",
            "unique",
            "--episodes",
            "1",
            "--seed",
            seed,
            "--quiet",
            "--out",
            e,
        ]);
        assert_eq!(o.status.code(), Some(0));
        let record = std::fs::read_to_string(eval_dir.join("episodes.jsonl")).unwrap();
        let observations = record
            .split("\"observations\":")
            .nth(1)
            .and_then(|r| r.split(',').next())
            .expect("a record with observations")
            .to_owned();
        assert!(
            run.contains(&format!(" {observations} observations,")),
            "{name}: eval took {observations} observations; run said:\n{run}"
        );
    }
}

/// A reader that goes away (`ferret run | true`) ends the run quietly:
/// exit 0, no panic (exit 101) from writing the error to a closed stderr.
#[test]
fn a_closed_pipe_is_not_a_panic() {
    let bin = env!("CARGO_BIN_EXE_ferret");
    for _ in 0..3 {
        let o = std::process::Command::new("bash")
            .arg("-c")
            .arg(format!(
                "'{bin}' run gas-bottles 2>&1 | true; exit ${{PIPESTATUS[0]}}"
            ))
            .output()
            .expect("bash runs");
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
