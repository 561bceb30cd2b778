//! Every scenario file shipped under `scenarios/` at the repository root
//! loads and runs one seeded episode to an end (found or failed, never
//! refused), so that a shipped file cannot rot.

use std::path::{Path, PathBuf};

use ferret_sim::{EpisodeOptions, Outcome, load_file, run_episode};

fn scenario_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_scenario_loads_and_ends() {
    let files = scenario_files();
    assert!(!files.is_empty(), "no scenario file under scenarios/");
    for path in &files {
        let s = load_file(path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!s.answers().is_empty(), "{}: no answer", path.display());
        for seed in [0, 1] {
            let r = run_episode(&s, seed, &EpisodeOptions::fast());
            assert!(
                matches!(
                    r.outcome,
                    Outcome::Found { .. } | Outcome::Accepted { .. } | Outcome::Failed(_)
                ),
                "{} seed {seed}: {:?}",
                path.display(),
                r.outcome
            );
        }
    }
}
