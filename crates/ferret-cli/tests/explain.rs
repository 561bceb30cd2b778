//! `ferret explain` on domains the engine refuses: a clear error and exit 1,
//! never a panic, whether the refusal comes from the checker or the engine.

use crate::common;

use common::{assert_exit, ferret, scratch, stdout};

/// The templates and features the hostile queries below build on.
const MARKS: &str = "
look-for-mark(?obj : object, ?loc : location){ robot-actions: (move-to(?loc);look-at(?obj)) }
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
";

/// `f0` and then `depth` complex features, each defined by the previous one.
fn chain(depth: usize) -> String {
    let mut text = String::from(
        "shape-of(?obj : object){ robot-actions: (look-at(?obj)) }\n\
         feature shape(?x : object) : {a, b} by shape-of(?x);\n\
         feature f0(?x : object) := (or <shape(?x) = a>, <shape(?x) = b>);\n",
    );
    for i in 1..=depth {
        text += &format!(
            "feature f{i}(?x : object) := (and <f{}(?x)>, <shape(?x) = a>);\n",
            i - 1
        );
    }
    text + &format!("query q = find(object(?x)):(<f{depth}(?x)>).\n")
}

/// The header line of the first error diagnostic.
fn first_error(out: &str) -> &str {
    out.lines()
        .find(|l| l.contains("error"))
        .unwrap_or_else(|| panic!("no error in:\n{out}"))
}

/// Each domain the hostile-input run found, and words of which the error
/// must name one (the checker or the engine may word it).
#[test]
fn refused_queries_are_errors_not_panics() {
    let cases: [(&str, String, &[&str]); 4] = [
        ("chain-33.fer", chain(33), &["deep", "depth", "nest"]),
        (
            "constant-gb-1.fer",
            format!("{MARKS}query q = find(object(?x)):(<marked(gb-1)>).\n"),
            &["gb-1", "constant", "locations"],
        ),
        (
            "constant-wrong.fer",
            format!("{MARKS}query q = find(object(?x)):(<marked(wrong)>).\n"),
            &["wrong", "constant", "locations"],
        ),
        (
            "locations-of-location.fer",
            format!(
                "{MARKS}feature m2(?x : object) := (or for ?l in locations(?x) : <marked(?l)>);\n\
                 query q = find(object(?x)):(<m2(?x)>).\n"
            ),
            &["location"],
        ),
    ];
    for (name, text, words) in cases {
        let path = scratch(name, &text);
        let o = ferret(&["explain", &path]);
        assert_exit(&o, 1, name);
        let out = stdout(&o);
        let line = first_error(&out);
        assert!(line.contains(&path), "{name}: names the file: {line}");
        assert!(
            words.iter().any(|w| line.contains(w)),
            "{name}: says one of {words:?}: {line}"
        );
        assert!(!out.contains("checked, no errors"), "{name}: {out}");
    }
}

/// A chain the engine runs is explained; a file with one query the engine
/// could not run is refused whole by the checker, so even `--query` of its
/// good query is refused: what `check` refuses, `explain` refuses.
#[test]
fn a_chain_the_engine_runs_is_explained_and_a_bad_query_refuses_the_file() {
    let o = ferret(&["explain", &scratch("chain-3.fer", &chain(3))]);
    assert_exit(&o, 0, "chain of 3");
    assert!(stdout(&o).contains("query q = find(object(?x))"));

    let good = format!("{MARKS}query good = find(object(?x)):(<marked(?x)>).\n");
    let o = ferret(&["explain", &scratch("good.fer", &good), "--query", "good"]);
    assert_exit(&o, 0, "--query good");
    // 1 - (1/2)^3: three locations, each seeing the mark with P = 1/2.
    assert!(stdout(&o).contains("P(c) = 0.8750"), "{}", stdout(&o));

    let text =
        format!("{MARKS}query bad = find(object(?x)):(<marked(gb-1)>).\n") + &good[MARKS.len()..];
    let path = scratch("good-and-bad.fer", &text);
    for args in [
        vec!["explain", &path, "--query", "good"],
        vec!["explain", &path],
    ] {
        let o = ferret(&args);
        assert_exit(&o, 1, &args.join(" "));
        assert!(first_error(&stdout(&o)).contains("gb-1"), "{}", stdout(&o));
        let o = ferret(&["check", &path]);
        assert_exit(&o, 1, "check agrees");
    }
}
