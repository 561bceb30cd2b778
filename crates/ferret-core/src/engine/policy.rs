//! Engine policies applied whatever the strategy: after an undecided look,
//! another observation location first.

use ferret_lang::model::Junction;

use crate::config::CheckMode;
use crate::strategy::{FeatureView, Pick};

/// Under [`CheckMode::Bayes`], inside an `or` (such as the observation
/// locations of `marked`): when the strategy's pick was tried and came back
/// undecided every time, a sibling never checked goes first, the first
/// declared. The engine applies it to every strategy's sub-feature choice.
pub(super) fn another_location(
    parent: &FeatureView<'_>,
    subs: &[FeatureView<'_>],
    pick: Pick,
) -> Pick {
    let bayes = parent.ctx.check_mode == CheckMode::Bayes;
    let chosen = subs.get(pick.index);
    if !bayes
        || parent.junction() != Some(Junction::Or)
        // Only a pick never read but tried: undecided every time.
        || chosen.is_none_or(|c| c.undecided_tries() == 0 || c.times_checked() > c.undecided_tries())
    {
        return pick;
    }
    match subs.iter().position(|s| s.times_checked() == 0) {
        Some(index) => Pick {
            index,
            tied: 1,
            ..pick
        },
        None => pick,
    }
}
