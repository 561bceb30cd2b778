//! Every `toml` block of docs/scenarios.md is a scenario that loads and runs.

use ferret_sim::{EpisodeOptions, load, run_episode};

const DOC: &str = include_str!("../../../docs/scenarios.md");

fn toml_blocks(doc: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in doc.lines() {
        match (&mut current, line.trim_end()) {
            (None, "```toml") => current = Some(String::new()),
            (Some(b), "```") => {
                blocks.push(std::mem::take(b));
                current = None;
            }
            (Some(b), l) => {
                b.push_str(l);
                b.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

#[test]
fn every_toml_block_of_the_doc_loads_and_runs() {
    let blocks = toml_blocks(DOC);
    assert!(blocks.len() >= 3, "found {} blocks", blocks.len());
    for (i, b) in blocks.iter().enumerate() {
        let s = match load(b, &format!("docs/scenarios.md block {}", i + 1)) {
            Ok(s) => s,
            Err(e) => panic!("block {}: {e}\n{b}", i + 1),
        };
        let r = run_episode(&s, 1, &EpisodeOptions::default());
        assert!(!r.events.is_empty(), "block {}", i + 1);
    }
}
