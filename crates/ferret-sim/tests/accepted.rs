//! An answer the strategy accepts unverified ends the episode as
//! `Outcome::Accepted`, kept apart from `Found` (whose answer every check
//! confirmed), right or wrong by ground truth.

use ferret_core::strategy::{CandidateView, Choice, Context, Stop};
use ferret_core::{Probability, Strategy};
use ferret_sim::{EpisodeOptions, Outcome, load, run_episode_with};

use crate::common;
use common::ROOM;

/// Accepts the first checkable candidate at the first decision.
struct AcceptFirst;

impl Strategy for AcceptFirst {
    fn score(&mut self, _: &Choice<'_, '_>) -> f64 {
        0.0
    }

    fn stop(&mut self, _: &[CandidateView<'_>], _: Context<'_>) -> Option<Stop> {
        Some(Stop::Accept(0))
    }
}

/// `ROOM` with an unmarked gas bottle declared (hence perceived) before
/// the marked one: a wrong answer to accept.
fn with_decoy() -> String {
    ROOM.replacen(
        "[[object]]",
        "[[object]]\nid = \"gb-0\"\nclass = \"gas-bottle\"\nat = [2.5, 2.5]\nshape = \"gas-bottle\"\n[[object]]",
        1,
    )
}

#[test]
fn an_unverified_answer_is_accepted_not_found() {
    let cases = [
        (ROOM.to_owned(), "gb-1", true, "accepted"),
        (with_decoy(), "gb-0", false, "accepted-wrong"),
    ];
    for (text, object, correct, name) in cases {
        let s = load(&text, "t.toml").expect("loads");
        let r = run_episode_with(&s, 1, &EpisodeOptions::fast(), Box::new(AcceptFirst));
        assert_eq!(
            r.outcome,
            Outcome::Accepted {
                object: object.into(),
                correct
            },
            "{name}"
        );
        assert_eq!(r.outcome.name(), name);
        assert_eq!(r.outcome.answer(), Some(object));
        assert_eq!(r.success(), correct, "{name}");
        // Accepted at once: no check was made.
        assert_eq!(r.observations, 0, "{name}");
    }
}

/// The same scenario with the paper's engine verifies its answer: `Found`.
#[test]
fn a_verified_answer_is_found() {
    let s = load(&with_decoy(), "t.toml").expect("loads");
    let r = run_episode_with(&s, 1, &EpisodeOptions::fast(), Box::new(Probability));
    assert_eq!(
        r.outcome,
        Outcome::Found {
            object: "gb-1".into(),
            correct: true
        }
    );
    assert_eq!((r.outcome.name(), r.success()), ("found", true));
    assert!(r.observations >= 1);
}
