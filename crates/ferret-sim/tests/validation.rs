//! What Scenario::new and the loader refuse, beyond the file format.

use std::sync::Arc;

use ferret_core::{CheckMode, Engine, EngineConfig};
use ferret_lang::Domain;
use ferret_lang::model::TargetModel;
use ferret_sim::{
    EngineSettings, EpisodeOptions, GeneratorConfig, Outcome, Part, Scenario,
    ScenarioErrorKind as K, builtin, run_episode,
};

use crate::common;
use common::{ROOM, parts_of};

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

fn room(cell: &str) -> String {
    let scale: f32 = cell.parse().unwrap();
    ROOM.replace("cell = 1.0", &format!("cell = {cell}"))
        .replace("[1.5, 1.5]", &format!("[{}, {}]", 1.5 * scale, 1.5 * scale))
        .replace("[4.5, 2.5]", &format!("[{}, {}]", 4.5 * scale, 2.5 * scale))
        .replace("[3.5, 1.5]", &format!("[{}, {}]", 3.5 * scale, 1.5 * scale))
        // The bottle's disc scales too: at 1 cm cells a 15 cm bottle would
        // not fit the 7 cm map.
        .replace("mark = 0", &format!("mark = 0\nradius = {}", 0.15 * scale))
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
        assert_eq!((e.line, e.kind), (22, K::Invalid), "{rule}: {e}");
    }
}

/// The `[engine]` keys of the noise-aware engine reach the settings.
#[test]
fn the_engine_keys_of_noise_aware_checks_load() {
    let text = format!(
        "{ROOM}[engine]\nchecks = \"perfect\"\naccept = 0.95\nreject = 0.05\nmax-readings = 4\nrepeat-correlation = 0.0\nsame-place = 1\ntarget = \"unique\"\nexplore-below = 0.2\n"
    );
    let s = ferret_sim::load(&text, "t.toml").expect("loads");
    let e = &s.engine_settings().config;
    assert_eq!(e.check_mode, CheckMode::Perfect);
    assert_eq!((e.accept, e.reject), (0.95, 0.05));
    assert_eq!(e.max_readings, 4);
    assert_eq!((e.repeat_correlation, e.same_place), (0.0, 1.0));
    assert_eq!(e.target, Some(TargetModel::Unique));
    assert_eq!(e.explore_below, 0.2);
    let c = s.engine_settings().engine_config(false);
    assert_eq!(
        (c.check_mode, c.target),
        (CheckMode::Perfect, Some(TargetModel::Unique))
    );
    // Absent keys: the engine's defaults, the domain's target model.
    let d = ferret_sim::load(ROOM, "t.toml").unwrap();
    assert_eq!(d.engine_settings(), &EngineSettings::default());
    assert_eq!(d.engine_settings().config, EngineConfig::default());
    assert_eq!(d.engine_settings().config.target, None);
}

/// Settings at and just beyond the edge of every range of the engine.
fn edge_settings() -> Vec<(&'static str, EngineSettings)> {
    let with = |f: fn(&mut EngineConfig)| {
        let mut s = EngineSettings::default();
        f(&mut s.config);
        s
    };
    vec![
        ("default", EngineSettings::default()),
        ("perfect", with(|c| c.check_mode = CheckMode::Perfect)),
        ("accept 1", with(|c| c.accept = 1.0)),
        ("accept 0.5", with(|c| c.accept = 0.5)),
        ("accept 0.5001", with(|c| c.accept = 0.5001)),
        ("accept 1.1", with(|c| c.accept = 1.1)),
        ("accept NaN", with(|c| c.accept = f64::NAN)),
        ("reject 0", with(|c| c.reject = 0.0)),
        ("reject 0.4999", with(|c| c.reject = 0.4999)),
        ("reject 0.5", with(|c| c.reject = 0.5)),
        ("reject -0.1", with(|c| c.reject = -0.1)),
        ("max-readings 0", with(|c| c.max_readings = 0)),
        ("max-readings 1", with(|c| c.max_readings = 1)),
        ("rho 0", with(|c| c.repeat_correlation = 0.0)),
        ("rho 1", with(|c| c.repeat_correlation = 1.0)),
        ("rho 1.5", with(|c| c.repeat_correlation = 1.5)),
        ("rho -0.1", with(|c| c.repeat_correlation = -0.1)),
        ("same-place 0", with(|c| c.same_place = 0.0)),
        ("same-place -1", with(|c| c.same_place = -1.0)),
        ("same-place inf", with(|c| c.same_place = f32::INFINITY)),
        ("explore-below 0", with(|c| c.explore_below = 0.0)),
        ("explore-below 1", with(|c| c.explore_below = 1.0)),
        ("explore-below 2", with(|c| c.explore_below = 2.0)),
        ("unique", with(|c| c.target = Some(TargetModel::Unique))),
        ("viewpoint-radius 0", with(|c| c.viewpoint_radius = 0.0)),
        ("max-undecided 0", with(|c| c.max_undecided = 0)),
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
