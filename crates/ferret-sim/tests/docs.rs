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

/// The where-prior example, with the sector misspelt in the domain: the
/// scenario is refused, naming the sector and those it declares (a typo
/// would otherwise give the kitchen's probability to no sector).
#[test]
fn a_where_prior_of_an_undeclared_sector_is_refused() {
    let block = toml_blocks(DOC)
        .into_iter()
        .find(|b| b.contains("prior in-sector(?x, kitchen)"))
        .expect("the where-prior example");
    assert!(load(&block, "kitchen.toml").is_ok());
    let typo = block.replace("in-sector(?x, kitchen)", "in-sector(?x, kitchn)");
    let e = load(&typo, "kitchn.toml").expect_err("kitchn is no sector");
    assert_eq!(e.kind, ferret_sim::ScenarioErrorKind::Domain, "{e}");
    assert!(
        e.message.contains("`kitchn`") && e.message.contains("office, kitchen"),
        "{e}"
    );
}
