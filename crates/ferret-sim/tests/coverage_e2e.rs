//! End to end: the engine comes back to a sector whose reported coverage
//! is below `explore_coverage`, so coverage exploration finds a target
//! that no sector point sees. These tests need the engine side of issue 10
//! (ferret-core sending the robot back to a partly covered sector); with
//! an engine that counts one exploration as complete they fail, as the
//! point-mode test of `coverage.rs` shows the search then does.

use ferret_sim::{EpisodeOptions, Exploration, Outcome, Scenario, load_file, run_episode};

fn occluded() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/occluded.toml");
    load_file(std::path::Path::new(path)).expect("occluded.toml loads")
}

/// Perfect sensors, the paper-faithful engine: found in every seed, after
/// more than one leg in the room.
#[test]
fn coverage_exploration_finds_the_occluded_target_in_every_seed() {
    let s = occluded();
    assert_eq!(s.exploration(), Exploration::Coverage);
    for seed in 1..=100 {
        let r = run_episode(&s, seed, &EpisodeOptions::fast());
        assert_eq!(
            r.outcome,
            Outcome::Found {
                object: "gb-3".into(),
                correct: true
            },
            "seed {seed}"
        );
        assert!(r.explorations >= 2, "seed {seed}: {}", r.explorations);
    }
}

/// The same with the default (noise-aware) engine on perfect sensors.
#[test]
fn the_noise_aware_engine_finds_it_too() {
    let s = occluded();
    let mut engine = s.engine_settings().clone();
    engine.config.check_mode = ferret_core::CheckMode::Bayes;
    let s = s.with_engine(engine).expect("valid settings");
    for seed in 1..=100 {
        let r = run_episode(&s, seed, &EpisodeOptions::fast());
        assert!(r.success(), "seed {seed}: {:?}", r.outcome);
    }
}
