//! The README's example, verbatim, so that it cannot rot.

#[test]
fn readme_example() {
    use ferret_core::{Decision, Engine, ObjectPercept};
    use ferret_lang::Domain;

    let domain = Domain::parse(include_str!("../../../domains/paper.fer")).expect("checks");
    let query = domain.query("marked").unwrap().clone();
    let mut engine = Engine::builder(domain, query).seed(7).build();

    engine
        .perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    while let Decision::Check(check) = engine.next_decision() {
        // Execute check.robot_actions on the robot, then report what was seen:
        // the check answers itself (true / false, a value, or Observed::Undecided).
        let seen = check.args[1] == "gb-1/l2";
        engine.report(check.action, [check.answer(seen)]).unwrap();
    }
    assert!(matches!(engine.next_decision(), Decision::Found(f) if f.object == "gb-1"));
}

/// The README's Rust block and this test's body must stay the same text.
#[test]
fn readme_block_matches_this_test() {
    let readme = include_str!("../../../README.md");
    let start = readme.find("```rust\n").expect("README has a rust block") + "```rust\n".len();
    let block = &readme[start..start + readme[start..].find("```").unwrap()];
    // Compare without whitespace: rustfmt may wrap the test's lines.
    let squash = |s: &str| s.split_whitespace().collect::<String>();
    let this = squash(include_str!("readme.rs"));
    for line in block.lines().filter(|l| !l.trim().is_empty()) {
        let line = line.replace(
            "include_str!(\"domains/paper.fer\")",
            "include_str!(\"../../../domains/paper.fer\")",
        );
        assert!(
            this.contains(&squash(&line)),
            "README line not in the test: {line}"
        );
    }
}
