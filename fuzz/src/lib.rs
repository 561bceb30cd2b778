//! What the fuzz targets share: a tally of how many inputs reached the
//! engine, printed as the fuzzer runs (docs/reliability.md quotes it).
#![deny(missing_docs)]

use std::sync::atomic::{AtomicU64, Ordering};

use ferret_core::{Decision, Engine, Observed};

/// Counts the inputs a target tried and how many of them got past loading
/// into the engine. Why: byte mutations of a structured text mostly fail
/// to load, and the fraction that does not is what a target is worth.
pub struct Tally {
    name: &'static str,
    what: &'static str,
    tried: AtomicU64,
    reached: AtomicU64,
}

impl Tally {
    /// A tally for target `name`, at zero; `what` says what a counted
    /// input did, e.g. "reached the engine".
    pub const fn new(name: &'static str, what: &'static str) -> Tally {
        Tally {
            name,
            what,
            tried: AtomicU64::new(0),
            reached: AtomicU64::new(0),
        }
    }

    /// Counts one input, `reached` when it got into the engine. Prints the
    /// totals at every power of two from 1024 on (libFuzzer exits without
    /// running destructors, so there is no "at the end").
    pub fn count(&self, reached: bool) {
        let tried = self.tried.fetch_add(1, Ordering::Relaxed) + 1;
        let hits = self
            .reached
            .fetch_add(u64::from(reached), Ordering::Relaxed)
            + u64::from(reached);
        if tried >= 1024 && tried.is_power_of_two() {
            eprintln!(
                "#ferret {}: {hits} of {tried} inputs {} ({:.1} %)",
                self.name,
                self.what,
                100.0 * hits as f64 / tried as f64
            );
        }
    }
}

/// Drives `engine` for at most `limit` decisions, answering every check
/// with the next of `answers` (cycled; undecided when there are none) and
/// every exploration with nothing. Returns the number of decisions taken
/// before a terminal one, or `None` when `limit` was reached first.
///
/// Panics if the engine refuses an undecided answer to its own check, or
/// a bare report of its own exploration: both are always valid.
pub fn drive(engine: &mut Engine, answers: &[Observed], limit: usize) -> Option<usize> {
    for step in 0..limit {
        let decision = engine.next_decision();
        let again = engine.next_decision();
        assert_eq!(decision, again, "asking twice gives the same decision");
        match decision {
            Decision::Check(check) => {
                let value = answers
                    .get(step % answers.len().max(1))
                    .cloned()
                    .unwrap_or(Observed::Undecided);
                if engine.report(check.action, [check.answer(value)]).is_err() {
                    engine
                        .report(check.action, [check.answer(Observed::Undecided)])
                        .expect("an undecided answer to the engine's own check is valid");
                }
            }
            Decision::Explore(explore) => {
                engine
                    .report(explore.action, [])
                    .expect("a bare report of the engine's own exploration is valid");
            }
            Decision::Found(_) | Decision::Failed(_) | Decision::Accepted(_) => {
                return Some(step);
            }
        }
    }
    None
}

/// Checks one reply line of `ferret serve`: a JSON-RPC 2.0 response with
/// exactly one of `result` and `error`; an error with an integer `code`, a
/// string `message` and a string `data.kind`, and never -32603 (a panic
/// caught inside the server is a bug). Returns the result, or the error
/// object.
///
/// Panics when the line breaks one of these rules.
pub fn check_reply(line: &str) -> Result<serde_json::Value, serde_json::Value> {
    let reply: serde_json::Value = serde_json::from_str(line).expect("a reply is JSON");
    assert_eq!(reply["jsonrpc"], "2.0", "{line}");
    assert!(reply.get("id").is_some(), "a reply has an id: {line}");
    match (reply.get("result"), reply.get("error")) {
        (Some(r), None) => Ok(r.clone()),
        (None, Some(e)) => {
            let code = e["code"].as_i64().expect("an integer code");
            assert_ne!(code, -32603, "an internal error (a caught panic): {line}");
            assert!(e["message"].is_string(), "{line}");
            assert!(e["data"]["kind"].is_string(), "{line}");
            Err(e.clone())
        }
        _ => panic!("exactly one of result and error: {line}"),
    }
}
