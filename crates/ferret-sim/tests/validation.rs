//! What Scenario::new and the loader refuse, beyond the file format.

use std::sync::Arc;

use ferret_core::{CheckMode, Engine, EngineConfig};
use ferret_lang::Domain;
use ferret_lang::model::TargetModel;
use ferret_sim::{
    EngineSettings, EpisodeOptions, GeneratorConfig, Outcome, Part, Scenario,
    ScenarioErrorKind as K, ScenarioParts, builtin, run_episode,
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

/// The `[engine]` keys of the noise-aware engine reach the settings.
#[test]
fn the_engine_keys_of_noise_aware_checks_load() {
    let text = format!(
        "{ROOM}[engine]\nchecks = \"perfect\"\naccept = 0.95\nreject = 0.05\nmax-readings = 4\nrepeat-correlation = 0.0\nsame-place = 1\ntarget = \"unique\"\nexplore-below = 0.2\n"
    );
    let s = ferret_sim::load(&text, "t.toml").expect("loads");
    let e = s.engine_settings();
    assert_eq!(e.checks, CheckMode::Perfect);
    assert_eq!((e.accept, e.reject), (0.95, 0.05));
    assert_eq!(e.max_readings, 4);
    assert_eq!((e.repeat_correlation, e.same_place), (0.0, 1.0));
    assert_eq!(e.target, Some(TargetModel::Unique));
    assert_eq!(e.explore_below, 0.2);
    let c = e.engine_config(false);
    assert_eq!(
        (c.check_mode, c.target),
        (CheckMode::Perfect, Some(TargetModel::Unique))
    );
    // Absent keys: the engine's defaults, the domain's target model.
    let d = ferret_sim::load(ROOM, "t.toml").unwrap();
    assert_eq!(d.engine_settings(), &EngineSettings::default());
    assert_eq!(
        d.engine_settings().checks,
        EngineConfig::default().check_mode
    );
    assert_eq!(d.engine_settings().target, None);
}

/// Settings at and just beyond the edge of every range of the engine.
fn edge_settings() -> Vec<(&'static str, EngineSettings)> {
    let d = EngineSettings::default;
    vec![
        ("default", d()),
        (
            "perfect",
            EngineSettings {
                checks: CheckMode::Perfect,
                ..d()
            },
        ),
        ("accept 1", EngineSettings { accept: 1.0, ..d() }),
        ("accept 0.5", EngineSettings { accept: 0.5, ..d() }),
        (
            "accept 0.5001",
            EngineSettings {
                accept: 0.5001,
                ..d()
            },
        ),
        ("accept 1.1", EngineSettings { accept: 1.1, ..d() }),
        (
            "accept NaN",
            EngineSettings {
                accept: f64::NAN,
                ..d()
            },
        ),
        ("reject 0", EngineSettings { reject: 0.0, ..d() }),
        (
            "reject 0.4999",
            EngineSettings {
                reject: 0.4999,
                ..d()
            },
        ),
        ("reject 0.5", EngineSettings { reject: 0.5, ..d() }),
        (
            "reject -0.1",
            EngineSettings {
                reject: -0.1,
                ..d()
            },
        ),
        (
            "max-readings 0",
            EngineSettings {
                max_readings: 0,
                ..d()
            },
        ),
        (
            "max-readings 1",
            EngineSettings {
                max_readings: 1,
                ..d()
            },
        ),
        (
            "rho 0",
            EngineSettings {
                repeat_correlation: 0.0,
                ..d()
            },
        ),
        (
            "rho 1",
            EngineSettings {
                repeat_correlation: 1.0,
                ..d()
            },
        ),
        (
            "rho 1.5",
            EngineSettings {
                repeat_correlation: 1.5,
                ..d()
            },
        ),
        (
            "rho -0.1",
            EngineSettings {
                repeat_correlation: -0.1,
                ..d()
            },
        ),
        (
            "same-place 0",
            EngineSettings {
                same_place: 0.0,
                ..d()
            },
        ),
        (
            "same-place -1",
            EngineSettings {
                same_place: -1.0,
                ..d()
            },
        ),
        (
            "same-place inf",
            EngineSettings {
                same_place: f32::INFINITY,
                ..d()
            },
        ),
        (
            "explore-below 0",
            EngineSettings {
                explore_below: 0.0,
                ..d()
            },
        ),
        (
            "explore-below 1",
            EngineSettings {
                explore_below: 1.0,
                ..d()
            },
        ),
        (
            "explore-below 2",
            EngineSettings {
                explore_below: 2.0,
                ..d()
            },
        ),
        (
            "unique",
            EngineSettings {
                target: Some(TargetModel::Unique),
                ..d()
            },
        ),
        (
            "viewpoint 0",
            EngineSettings {
                viewpoint_radius: 0.0,
                ..d()
            },
        ),
        (
            "max-undecided 0",
            EngineSettings {
                max_undecided: 0,
                ..d()
            },
        ),
    ]
}

/// `with_engine` and the generator refuse what the engine would refuse,
/// with a message naming the setting and its range, instead of a panic
/// when the episode builds the engine; they accept what it accepts.
#[test]
fn bad_engine_settings_are_refused_as_the_engine_refuses_them() {
    let s = builtin("gas-bottles").unwrap();
    for (what, settings) in edge_settings() {
        let core = Engine::builder(s.domain().clone(), s.query().clone())
            .config(settings.engine_config(false))
            .try_build();
        let ours = s.with_engine(settings.clone());
        assert_eq!(ours.is_ok(), core.is_ok(), "{what}: {:?}", ours.err());
        let generated = ferret_sim::try_generate(
            &GeneratorConfig {
                engine: settings,
                ..GeneratorConfig::default()
            },
            1,
        );
        assert_eq!(generated.is_ok(), core.is_ok(), "{what}");
        match ours {
            Ok(t) => {
                let r = run_episode(&t, 1, &EpisodeOptions::fast());
                assert!(!matches!(r.outcome, Outcome::Refused(_)), "{what}");
            }
            Err(e) => {
                assert_eq!((e.part, e.kind), (Part::Engine, K::OutOfRange), "{what}");
                let key = what.split(' ').next().unwrap();
                let key = if key == "rho" {
                    "repeat-correlation"
                } else {
                    key
                };
                assert!(e.message.contains(key), "{what}: {}", e.message);
                assert_eq!(generated.unwrap_err().message, e.message, "{what}");
            }
        }
    }
}
