//! An episode is a pure function of (scenario, seed): nothing a scenario
//! caches across episodes, clones or threads may change a trace.

use ferret_sim::{EpisodeOptions, Scenario, load, run_episode};

/// Gas bottles 1 m above, below and 2 m beside the centre of a 5 × 3 block of furniture: observation
/// locations on the 1 m circle fall inside the block, so the robot drives
/// to the reachable cell nearest each of them.
const BLOCKED_VIEWPOINTS: &str = r#"name = "blocked-viewpoints"
query = "marked-gas-bottle"
cell = 0.5
map = """
####################
#..................#
#..................#
#..................#
#..................#
#..................#
#..................#
#......xxxxx.......#
#......xxxxx.......#
#......xxxxx.......#
#..................#
####################
"""
[robot]
start = [1.25, 4.75]
heading = 0
[[sector]]
name = "room"
at = [8.75, 2.75]
[[object]]
id = "gb-1"
class = "gas-bottle"
at = [4.75, 2.75]
shape = "gas-bottle"
[[object]]
id = "gb-2"
class = "gas-bottle"
at = [4.75, 0.75]
shape = "gas-bottle"
mark = 300
[[object]]
id = "gb-3"
class = "gas-bottle"
at = [2.75, 1.75]
shape = "gas-bottle"
[[object]]
id = "gb-4"
class = "gas-bottle"
at = [6.75, 1.75]
shape = "gas-bottle"
mark = 90
[sensors]
profile = "paper-noise"
"#;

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
