//! Bad scenarios are refused with file:line and the reason, never a panic.

use ferret_sim::{ScenarioErrorKind as K, builtin_source, load};
use proptest::prelude::*;

use crate::common;
use common::ROOM as BASE;

#[test]
fn the_base_scenario_loads() {
    let s = load(BASE, "base.toml").expect("loads");
    assert_eq!(s.answers(), ["gb-1"]);
}

#[test]
fn bad_scenarios_are_refused_with_kind_line_and_reason() {
    let domain_with_bad_template = BASE.replace(
        "query = \"marked-gas-bottle\"",
        "query = \"q\"\ndomain-source = \"\"\"\nfly(?o : object){ robot-actions: (fly-to(?o)) }\nfeature shape(?x : object) : {a, b} by fly(?x);\nquery q = find(object(?x)):(<shape(?x) = a>).\n\"\"\"",
    );
    let enclosed = BASE.replace(
        "#######\n#.....#\n#.....#\n#######",
        "#######\n#..#..#\n#..#..#\n#######",
    );
    let cases: Vec<(&str, String, K, usize, &str)> = vec![
        (
            "malformed TOML",
            BASE.replace("name = \"t\"", "name = \"t"),
            K::Toml,
            1,
            "",
        ),
        (
            "unknown field",
            BASE.replace("cell = 1.0", "cell = 1.0\ncolour = 3"),
            K::Toml,
            4,
            "unknown field `colour`",
        ),
        (
            "map row of the wrong width",
            BASE.replace("#.....#\n#######", "#....#\n#######"),
            K::Map,
            7,
            "map row 3 is 6 cells wide, the first row is 7",
        ),
        (
            "unknown map character",
            BASE.replace("#.....#\n#######", "#..?..#\n#######"),
            K::Map,
            7,
            "unknown map character `?`",
        ),
        (
            "object inside a wall",
            BASE.replace("at = [4.5, 2.5]", "at = [6.5, 2.5]"),
            K::Placement,
            18,
            "object `gb-1` at (6.5, 2.5) is inside a wall",
        ),
        (
            "object off the map",
            BASE.replace("at = [4.5, 2.5]", "at = [40.0, 2.5]"),
            K::Placement,
            18,
            "is off the map",
        ),
        (
            "start inside a wall",
            BASE.replace("start = [1.5, 1.5]", "start = [0.5, 1.5]"),
            K::Placement,
            11,
            "the robot's start at (0.5, 1.5) is inside a wall",
        ),
        (
            "unreachable sector",
            enclosed
                .replace("at = [3.5, 1.5]", "at = [4.5, 1.5]")
                .replace("at = [4.5, 2.5]", "at = [2.5, 2.5]"),
            K::Unreachable,
            14,
            "sector `room` cannot be reached from the robot's start",
        ),
        (
            "unreachable object",
            enclosed.replace("at = [3.5, 1.5]", "at = [2.5, 1.5]"),
            K::Unreachable,
            18,
            "object `gb-1` cannot be approached",
        ),
        (
            "template naming an unknown primitive",
            domain_with_bad_template,
            K::UnknownPrimitive,
            4,
            "template `fly` names robot primitive `fly-to`, which the simulator does not implement",
        ),
        (
            "probability above 1",
            format!("{BASE}[sensors.camera]\nmark-miss = 1.5\n"),
            K::OutOfRange,
            22,
            "probability camera.mark-miss = 1.5 is outside [0, 1]",
        ),
        (
            "negative probability",
            format!("{BASE}[sensors.nose]\naccuracy = -0.1\n"),
            K::OutOfRange,
            22,
            "probability nose.accuracy = -0.1 is outside [0, 1]",
        ),
        (
            "unknown profile",
            format!("{BASE}[sensors]\nprofile = \"fuzzy\"\n"),
            K::Invalid,
            22,
            "unknown sensor profile `fuzzy`",
        ),
        (
            "unknown query",
            BASE.replace("query = \"marked-gas-bottle\"", "query = \"nope\""),
            K::Domain,
            2,
            "the domain has no query `nope`",
        ),
        (
            "zero cell size",
            BASE.replace("cell = 1.0", "cell = 0.0"),
            K::OutOfRange,
            3,
            "cell size 0 m is outside 0.01..=100 m",
        ),
        (
            "missing domain file",
            BASE.replace("cell = 1.0", "cell = 1.0\ndomain = \"no-such.fer\""),
            K::Domain,
            4,
            "cannot read domain",
        ),
        (
            "duplicate object",
            format!("{BASE}[[object]]\nid = \"gb-1\"\nclass = \"box\"\nat = [2.5, 2.5]\n"),
            K::Invalid,
            22,
            "object `gb-1` is declared twice",
        ),
        (
            "non-finite mark, with a radius given",
            BASE.replace("mark = 0", "radius = 0.2\nmark = nan"),
            K::OutOfRange,
            21,
            "object `gb-1` has a mark direction that is not finite",
        ),
        (
            "bad radius, with a mark given first",
            BASE.replace("mark = 0", "mark = 0\nradius = -1.0"),
            K::OutOfRange,
            21,
            "object `gb-1` has radius -1",
        ),
        (
            "zero speed",
            BASE.replace("start = [1.5, 1.5]", "start = [1.5, 1.5]\nspeed = 0.0"),
            K::OutOfRange,
            12,
            "robot speed 0 must be a positive number",
        ),
        (
            "infinite heading",
            BASE.replace("start = [1.5, 1.5]", "start = [1.5, 1.5]\nheading = inf"),
            K::OutOfRange,
            12,
            "the robot's heading must be a finite angle",
        ),
        (
            "zero engine tries",
            format!("{BASE}[engine]\nmax-undecided = 0\n"),
            K::OutOfRange,
            22,
            "max-undecided = 0 must be at least 1",
        ),
        (
            "unknown checks",
            format!("{BASE}[engine]\nchecks = \"noisy\"\n"),
            K::Invalid,
            22,
            "unknown checks = `noisy` (checks: perfect, bayes)",
        ),
        (
            "checks of the wrong type",
            format!("{BASE}[engine]\nchecks = 1\n"),
            K::Toml,
            22,
            "",
        ),
        (
            "unknown target",
            format!("{BASE}[engine]\ntarget = \"several\"\n"),
            K::Invalid,
            22,
            "unknown target = `several` (targets: independent, unique)",
        ),
        (
            "accept threshold of one half",
            format!("{BASE}[engine]\naccept = 0.5\n"),
            K::OutOfRange,
            22,
            "accept = 0.5 is outside (0.5, 1]",
        ),
        (
            "accept threshold above 1",
            format!("{BASE}[engine]\naccept = 1.01\n"),
            K::OutOfRange,
            22,
            "accept = 1.01 is outside (0.5, 1]",
        ),
        (
            "reject threshold of one half, after good settings",
            format!("{BASE}[engine]\nchecks = \"bayes\"\naccept = 0.95\nreject = 0.5\n"),
            K::OutOfRange,
            24,
            "reject = 0.5 is outside [0, 0.5)",
        ),
        (
            "negative reject threshold",
            format!("{BASE}[engine]\nreject = -0.01\n"),
            K::OutOfRange,
            22,
            "reject = -0.01 is outside [0, 0.5)",
        ),
        (
            "zero readings",
            format!("{BASE}[engine]\nmax-readings = 0\n"),
            K::OutOfRange,
            22,
            "max-readings = 0 must be at least 1",
        ),
        (
            "readings past the limit",
            format!("{BASE}[engine]\nmax-readings = 100001\n"),
            K::OutOfRange,
            22,
            "max-readings = 100001 is outside 1..=100000 (at least 1; limit MAX_ENGINE_COUNT)",
        ),
        (
            "negative decisions",
            format!("{BASE}[engine]\nmax-decisions = -1\n"),
            K::OutOfRange,
            22,
            "max-decisions = -1 is outside 1..=100000 (at least 1; limit MAX_ENGINE_COUNT)",
        ),
        (
            "zero decisions",
            format!("{BASE}[engine]\nmax-decisions = 0\n"),
            K::OutOfRange,
            22,
            "max-decisions = 0 must be at least 1",
        ),
        (
            "repeat correlation above 1",
            format!("{BASE}[engine]\nrepeat-correlation = 1.5\n"),
            K::OutOfRange,
            22,
            "repeat-correlation = 1.5 is outside [0, 1)",
        ),
        (
            "negative same-place distance",
            format!("{BASE}[engine]\nsame-place = -0.5\n"),
            K::OutOfRange,
            22,
            "same-place = -0.5 must be a non-negative number of metres",
        ),
        (
            "infinite same-place distance",
            format!("{BASE}[engine]\nsame-place = inf\n"),
            K::OutOfRange,
            22,
            "same-place = inf must be a non-negative number of metres",
        ),
        (
            "negative explore-below",
            format!("{BASE}[engine]\nexplore-below = -0.1\n"),
            K::OutOfRange,
            22,
            "explore-below = -0.1 is outside [0, 1]",
        ),
        (
            "NaN explore-below, after a good target",
            format!("{BASE}[engine]\ntarget = \"unique\"\nexplore-below = nan\n"),
            K::OutOfRange,
            23,
            "explore-below = NaN is outside [0, 1]",
        ),
    ];
    for (what, text, kind, line, message) in cases {
        let e = match load(&text, "bad.toml") {
            Ok(_) => panic!("{what}: accepted"),
            Err(e) => e,
        };
        assert_eq!(e.kind, kind, "{what}: {e}");
        assert_eq!(e.line, line, "{what}: {e}");
        assert_eq!(e.file, "bad.toml", "{what}");
        assert!(
            e.message.contains(message),
            "{what}: `{}` lacks `{message}`",
            e.message
        );
        assert!(
            e.to_string().starts_with(&format!("bad.toml:{line}: ")),
            "{what}: {e}"
        );
    }
}

fn mutate(text: &str, edits: &[(usize, u8, u8)]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for &(pos, op, b) in edits {
        if bytes.is_empty() {
            break;
        }
        let i = pos % bytes.len();
        let c = b" .#x=[]\"\n0123456789-.,{}abcz"[b as usize % 28];
        match op % 3 {
            0 => bytes[i] = c,
            1 => {
                bytes.remove(i);
            }
            _ => bytes.insert(i, c),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Random byte-level mutations of the embedded scenarios load or are
    /// refused, never panic; errors always name a line within the file.
    #[test]
    fn loading_mutated_scenarios_never_panics(
        which in 0usize..2,
        edits in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 1..6),
    ) {
        let name = ["gas-bottles", "ethanol"][which];
        let text = mutate(builtin_source(name).unwrap(), &edits);
        if let Err(e) = load(&text, "mutated.toml") {
            prop_assert!(e.line <= text.lines().count() + 1, "{e}");
        }
    }
}
