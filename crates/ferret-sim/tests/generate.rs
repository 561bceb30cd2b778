//! The random generator: refusals, the distribution of what it draws, speed.

use ferret_sim::{GeneratorConfig, Part, ScenarioErrorKind, generate, try_generate};

#[test]
fn an_invalid_config_is_refused_not_replaced_by_another_world() {
    let mut config = GeneratorConfig::default();
    config.sensors.camera.mark_miss = 2.0;
    let e = try_generate(&config, 1).expect_err("a probability of 2 is refused");
    assert_eq!(e.part, Part::Sensor("camera.mark-miss"));
    assert_eq!(e.kind, ScenarioErrorKind::OutOfRange);

    let mut config = GeneratorConfig::default();
    config.engine.viewpoint_radius = -1.0;
    let e = try_generate(&config, 1).expect_err("a negative radius is refused");
    assert_eq!(e.part, Part::Engine);
}

#[test]
fn a_layout_that_never_fits_is_an_error() {
    let config = GeneratorConfig {
        min_candidates: 8,
        max_candidates: 8,
        width: 16,
        height: 12,
        ..GeneratorConfig::default()
    };
    let e = try_generate(&config, 3).expect_err("8 clear zones do not fit in 8 m × 6 m");
    assert!(e.message.contains("fit"), "{}", e.message);
}

#[test]
#[should_panic(expected = "camera.mark-miss")]
fn generate_panics_on_an_invalid_config_naming_it() {
    let mut config = GeneratorConfig::default();
    config.sensors.camera.mark_miss = 2.0;
    let _ = generate(&config, 1);
}

#[test]
fn generate_returns_the_generated_scenario() {
    let config = GeneratorConfig::default();
    for seed in 0..20 {
        let s = generate(&config, seed);
        assert_eq!(s.name(), format!("generated-{seed}"));
        assert_eq!(
            try_generate(&config, seed).expect("valid").objects(),
            s.objects()
        );
    }
}
