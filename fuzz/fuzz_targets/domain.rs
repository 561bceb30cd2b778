//! The domain language on arbitrary text: parse, print and parse again,
//! check, render every diagnostic (text and JSON), and run a few
//! decisions of an engine for each query of a domain that checks.
//!
//! Invariants: nothing panics; `parse(print(ast)) == ast`; a printed
//! domain checks exactly when the original does; every diagnostic renders.
#![no_main]

use ferret_core::{Engine, ObjectPercept, Observed, Percept, Vec2};
use ferret_fuzz::{Tally, drive};
use ferret_lang::{SourceText, check, parse, print};
use libfuzzer_sys::fuzz_target;

static TALLY: Tally = Tally::new("domain", "checked and reached the engine");

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    let ast = match parse(&src) {
        Ok(ast) => ast,
        Err(diags) => {
            let text = SourceText::new("fuzz.fer", &src);
            for d in &diags {
                let _ = text.render(d);
                let _ = text.to_json(d);
            }
            TALLY.count(false);
            return;
        }
    };
    let printed = print(&ast);
    let again = parse(&printed).expect("a printed tree parses");
    assert_eq!(again, ast, "parse(print(ast)) == ast");
    let (domain, diags) = check(&ast);
    let text = SourceText::new("fuzz.fer", &src);
    for d in &diags {
        let _ = text.render(d);
        let _ = text.to_json(d);
    }
    let (printed_domain, _) = check(&again);
    assert_eq!(
        domain.is_some(),
        printed_domain.is_some(),
        "the printed domain checks exactly when the original does"
    );
    let Some(domain) = domain else {
        TALLY.count(false);
        return;
    };
    TALLY.count(true);
    let domain = std::sync::Arc::new(domain);
    for query in domain.queries().iter().take(4) {
        let Ok(mut engine) = Engine::builder(domain.clone(), query.clone())
            .seed(data.len() as u64)
            .try_build()
        else {
            continue;
        };
        let percepts: Vec<Percept> = vec![
            Percept::Robot { at: Vec2::ZERO },
            Percept::Sector {
                name: "room".into(),
                at: Vec2::new(3.0, 0.0),
            },
            ObjectPercept::new("o-1", query.class())
                .at(Vec2::new(1.0, 1.0))
                .into(),
            ObjectPercept::new("o-2", "thing").into(),
        ];
        if engine.perceive(percepts).is_ok() {
            let answers = [
                Observed::bool(true),
                Observed::Undecided,
                Observed::bool(false),
            ];
            let _ = drive(&mut engine, &answers, 40);
        }
    }
});
