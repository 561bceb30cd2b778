//! An episode is a pure function of (scenario, seed): nothing a scenario
//! caches across episodes, clones or threads may change a trace.

use ferret_sim::{EpisodeOptions, Scenario, load, run_episode};

use crate::common;
use common::BLOCKED_VIEWPOINTS;

fn scenario() -> Scenario {
    load(BLOCKED_VIEWPOINTS, "blocked-viewpoints.toml").expect("loads")
}

fn trace(s: &Scenario, seed: u64) -> String {
    run_episode(s, seed, &EpisodeOptions::default()).to_json_lines()
}

#[test]
fn a_warmed_scenario_gives_the_traces_of_a_fresh_one() {
    const SEEDS: u64 = 300;
    let warmed = scenario();
    // Warm it: every seed, in reverse order, on clones, from several threads.
    std::thread::scope(|scope| {
        for t in 0..4u64 {
            let s = warmed.clone();
            scope.spawn(move || {
                for seed in (0..SEEDS).rev().filter(|k| k % 4 == t) {
                    run_episode(&s, seed, &EpisodeOptions::fast());
                }
            });
        }
    });
    let mut differ = Vec::new();
    for seed in 0..SEEDS {
        let fresh = scenario();
        if trace(&fresh, seed) != trace(&warmed.clone(), seed) {
            differ.push(seed);
        }
    }
    assert!(differ.is_empty(), "seeds with different traces: {differ:?}");
}
