//! What Scenario::new and the loader refuse, beyond the file format.

use std::sync::Arc;

use ferret_lang::Domain;
use ferret_sim::{
    EpisodeOptions, Outcome, Part, Scenario, ScenarioErrorKind as K, ScenarioParts, builtin,
    run_episode,
};

fn parts_of(s: &Scenario) -> ScenarioParts {
    ScenarioParts {
        name: s.name().to_owned(),
        description: s.description().to_owned(),
        domain: s.domain().clone(),
        query: s.query().clone(),
        map: s.map().clone(),
        sectors: s.sectors().to_vec(),
        objects: s.objects().to_vec(),
        robot: s.robot().clone(),
        sensors: s.sensors().clone(),
        sensing: s.sensing().clone(),
        engine: s.engine_settings().clone(),
    }
}

#[test]
fn the_parts_of_a_scenario_make_it_again() {
    let s = builtin("gas-bottles").unwrap();
    let t = Scenario::new(parts_of(&s)).expect("valid");
    assert_eq!(t.objects(), s.objects());
    assert!(run_episode(&t, 1, &EpisodeOptions::fast()).success());
}

/// A query resolved in another domain is refused, not a panic in the engine.
#[test]
fn a_query_from_another_domain_is_refused() {
    let mut text = String::from("look(?o : object){ robot-actions: (look-at(?o)) }\n");
    for k in 0..30 {
        text.push_str(&format!(
            "feature f{k}(?x : object) : {{p, q, r}} by look(?x);\n"
        ));
    }
    text.push_str("query q = find(object(?x)):(<f29(?x) = r>).\n");
    let other = Domain::parse(&text).expect("checks");
    let s = builtin("gas-bottles").unwrap();
    let mut parts = parts_of(&s);
    parts.query = other.query("q").unwrap().clone();
    let e = Scenario::new(parts).expect_err("the query is not in the paper domain");
    assert_eq!((e.part, e.kind), (Part::Whole, K::Domain), "{}", e.message);
    // Its own domain with it is fine.
    let mut parts = parts_of(&s);
    parts.query = other.query("q").unwrap().clone();
    parts.domain = Arc::new(other);
    parts.sensing.clear();
    let s = Scenario::new(parts).expect("a query of its own domain");
    assert!(!matches!(
        run_episode(&s, 1, &EpisodeOptions::fast()).outcome,
        Outcome::Refused(_)
    ));
}

const ROOM: &str = r#"name = "t"
query = "marked-gas-bottle"
cell = 1.0
map = """
#######
#.....#
#.....#
#######
"""
[robot]
start = [1.5, 1.5]
[[object]]
id = "gb-1"
class = "gas-bottle"
at = [4.5, 2.5]
shape = "gas-bottle"
mark = 180
"#;

fn room(cell: &str) -> String {
    let scale: f32 = cell.parse().unwrap();
    ROOM.replace("cell = 1.0", &format!("cell = {cell}"))
        .replace("[1.5, 1.5]", &format!("[{}, {}]", 1.5 * scale, 1.5 * scale))
        .replace("[4.5, 2.5]", &format!("[{}, {}]", 4.5 * scale, 2.5 * scale))
}

/// A cell of 1e6 m overflowed the A* costs; one of 0.5 mm rounded them to 0.
#[test]
fn a_cell_size_outside_a_sane_range_is_refused_at_its_line() {
    for cell in ["1e6", "0.0005", "100.5", "0.009"] {
        let e = ferret_sim::load(&room(cell), "t.toml").expect_err(cell);
        assert_eq!((e.line, e.kind), (3, K::OutOfRange), "{cell}: {e}");
        assert!(
            e.message.contains("0.01") && e.message.contains("100"),
            "{e}"
        );
    }
    for cell in ["0.01", "1.0", "100"] {
        let s = ferret_sim::load(&room(cell), "t.toml").expect(cell);
        let r = run_episode(&s, 1, &EpisodeOptions::fast());
        // At 100 m a cell the bottle is beyond the camera's 8 m: not found.
        assert!(
            !matches!(r.outcome, Outcome::Refused(_)),
            "cell {cell}: {:?}",
            r.outcome
        );
        assert_eq!(r.success(), cell != "100", "cell {cell}: {:?}", r.outcome);
    }
}

/// A sensing rule of the wrong type was accepted, and the episode ended
/// Refused: the mark detector and camera-equals answer true or false.
#[test]
fn a_sensing_rule_of_the_wrong_type_is_refused() {
    for rule in [
        "shape = { sensor = \"mark\" }",
        "shape = { sensor = \"camera-equals\", property = \"shape\", value = \"cup\" }",
        "empty = { sensor = \"mark\" }",
    ] {
        let text = format!("{ROOM}[sensing]\n{rule}\n");
        let e = ferret_sim::load(&text, "t.toml").expect_err(rule);
        assert_eq!((e.line, e.kind), (19, K::Invalid), "{rule}: {e}");
    }
}
