//! The strategy of a run that names none: the paper's rule in the paper's
//! two scenarios, the measured default in every other built-in one, and a
//! scenario file may ask for either (`default-strategy`).

use ferret_core::strategy::default_choice;
use ferret_sim::{builtin, builtin_names, override_engine};

#[test]
fn the_paper_scenarios_keep_the_papers_rule_and_the_others_take_the_measured_one() {
    let mut seen = 0;
    for name in builtin_names() {
        let s = builtin(name).unwrap();
        let choice = default_choice(s.domain(), &s.engine_settings().config);
        let want = match name {
            "gas-bottles" | "ethanol" => "paper",
            _ => "lookahead",
        };
        assert_eq!(choice.name, want, "{name}");
        // The engine built without a strategy is the one named.
        let engine = s.engine_builder(0, false).build();
        assert_eq!(engine.strategy_name(), want, "{name}");
        assert_eq!(engine.default_choice(), Some(&choice), "{name}");
        seen += 1;
    }
    assert!(seen >= 3);
    // Either may be asked for; anything else is refused, naming both.
    let s = builtin("gas-bottles").unwrap();
    let measured =
        override_engine(s.engine_settings(), "default-strategy = \"measured\"", "x").unwrap();
    assert_eq!(
        default_choice(s.domain(), &measured.config).name,
        "lookahead"
    );
    let e = override_engine(s.engine_settings(), "default-strategy = \"best\"", "x").unwrap_err();
    assert!(
        e.message
            .contains("unknown default-strategy = `best` (default strategies: measured, paper)"),
        "{}",
        e.message
    );
}
