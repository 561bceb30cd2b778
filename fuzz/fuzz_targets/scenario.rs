//! The scenario loader on arbitrary text (byte mutations of the scenario
//! files in the repository): load, and when it loads, run a short episode.
//!
//! Invariants: nothing panics; an episode of a loaded scenario ends (the
//! decision bound is 30) without the engine refusing the world's report.
#![no_main]

use ferret_fuzz::Tally;
use ferret_sim::{EpisodeOptions, Outcome, load, run_episode};
use libfuzzer_sys::fuzz_target;

static TALLY: Tally = Tally::new("scenario", "loaded and reached the engine");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        TALLY.count(false);
        return;
    };
    // A name in a directory that does not exist: a `domain = "..."` path
    // cannot reach the fuzzing machine's files.
    let scenario = match load(text, "/nonexistent-ferret-fuzz/fuzz.toml") {
        Ok(s) => s,
        Err(e) => {
            let _ = e.to_string();
            TALLY.count(false);
            return;
        }
    };
    TALLY.count(true);
    let options = EpisodeOptions {
        record: true,
        max_decisions: Some(30),
        ..EpisodeOptions::default()
    };
    let report = run_episode(&scenario, data.len() as u64, &options);
    assert!(
        !matches!(report.outcome, Outcome::Refused(_)),
        "the engine refused the world's report: {:?}",
        report.outcome
    );
    let _ = report.to_json_lines();
});
