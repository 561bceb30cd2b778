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
    config.engine.config.viewpoint_radius = -1.0;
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

/// The paper's protocol: "up to 5 candidates", uniformly 2..=5 by default,
/// and a partition wall in 80% of layouts (two rooms, two sectors). Over
/// 1000 seeds a share p has a standard error of at most 1.6 points: the
/// ranges below are about ±3 standard errors.
#[test]
fn candidate_counts_are_uniform_and_partitions_are_80_percent() {
    const SEEDS: u64 = 1000;
    let config = GeneratorConfig::default();
    let mut counts = [0u32; 9];
    let mut partitions = 0;
    for seed in 0..SEEDS {
        let s = generate(&config, seed);
        let bottles = s
            .objects()
            .iter()
            .filter(|o| o.class == "gas-bottle")
            .count();
        counts[bottles] += 1;
        partitions += u32::from(s.sectors().len() == 2);
    }
    let share = |n: u32| f64::from(n) / SEEDS as f64;
    let expected = [
        // (count, lowest share, highest share)
        (2, 0.20, 0.30),
        (3, 0.20, 0.30),
        (4, 0.20, 0.30),
        (5, 0.20, 0.30),
    ];
    for (k, lo, hi) in expected {
        let p = share(counts[k]);
        assert!(
            (lo..=hi).contains(&p),
            "{k} candidates in {p} of layouts: {counts:?}"
        );
    }
    assert_eq!(counts[0] + counts[1] + counts[6] + counts[7] + counts[8], 0);
    let p = share(partitions);
    assert!((0.76..=0.84).contains(&p), "partitions in {p} of layouts");
}
