//! Selection: which candidate, which feature, which sub-feature to check,
//! and whether to stop.
//!
//! The paper makes three choices at every step (Figure 1): the best
//! candidate, the best of its undecided features, and inside a complex
//! feature the best sub-feature, recursively. A [`Strategy`] makes them. Its
//! one required method scores an option; the three choices default to the
//! highest score, ties broken by [`Ties`] (at random from the engine's seed,
//! or first-declared). A strategy may override any choice to look at all
//! options together, may end the search ([`Strategy::stop`]) and may give
//! the engine a per-candidate key ([`Strategy::candidate_key`]) so that the
//! best candidate comes from an incremental index instead of a scan, or,
//! when travel makes the score depend on the robot's position, a
//! [`TravelBound`] ([`Strategy::candidate_bound`]) so that the engine
//! scores only the candidates that can still be best.
//!
//! Strategies that reason about the whole remaining search pick one leaf of
//! the residual [`Formula`] and let [`Steer`] drive the three choices to it
//! (a [`LeafChoice`]).
//!
//! The criteria shipped here, by [`NAMES`] (see [`by_name`]):
//!
//! | name | type | rule |
//! |---|---|---|
//! | `paper` | [`Probability`] | the paper's: most probable candidate, feature, sub-feature |
//! | `paper-ordered` | [`Steer`]`<`[`PaperOrdered`]`>` | the paper's candidate; inside it the depth-first order |
//! | `nearest` | [`Nearest`] | the cheapest next check, travel included |
//! | `ratio` | [`Steer`]`<`[`Ratio`]`>` | the depth-first algorithm on the residual formula |
//! | `lookahead` | [`Steer`]`<`[`Lookahead`]`>` | with travel, two checks ahead over a few, valued by `ratio` re-planned on where the robot may be, and the optimal policy once at most 10 leaves are left; else `ratio` |
//! | `utility` | [`Steer`]`<`[`Utility`]`>` | reward minus cost, with accept and give-up |
//! | `infogain` | [`Steer`]`<`[`InfoGain`]`>` | entropy reduction of the query's outcome per unit cost |
//! | `blackwell` | [`Blackwell`] | target probability × detection probability / cost (unique target) |

pub use crate::config::TieBreak;

mod blackwell;
mod bound;
mod criterion;
mod default;
mod exact;
mod formula;
mod infogain;
mod lookahead;
mod nearest;
mod paper;
mod pool;
mod ratio;
mod registry;
mod steer;
mod ties;
mod utility;
mod view;

pub use blackwell::Blackwell;
pub use bound::TravelBound;
pub use criterion::{Choice, Stop, Strategy};
pub use default::{DefaultChoice, default_choice, default_strategy, measured_default};
pub use formula::{
    Formula, FormulaCandidate, FormulaKind, FormulaNode, Leaf, MegaTest, NodeId, ratio_key,
};
pub use infogain::InfoGain;
pub use lookahead::Lookahead;
pub use nearest::Nearest;
pub use paper::{PaperOrdered, Probability};
pub use ratio::Ratio;
pub use registry::{NAMES, by_name};
pub use steer::{LeafChoice, LeafPick, Steer};
pub use ties::{Pick, TIE_TOLERANCE, Ties, best_fresh};
pub use utility::Utility;
pub use view::{CandidateView, Context, FeatureView, LeafHandle};
