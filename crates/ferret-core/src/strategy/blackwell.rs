//! Blackwell's rule: look where the chance of finding the target per unit
//! cost is highest.

use super::{Choice, FeatureView, Strategy};

/// `blackwell`: Blackwell's detection-per-cost rule, optimal for a unique
/// target hidden in one of several places with detection probabilities
/// d_i < 1 and look costs c_i: look where P(target there) · d_i / c_i is
/// highest, renormalise after every unsuccessful look, repeat.
///
/// Here a candidate scores its target probability
/// ([`super::CandidateView::target_probability`]) times the best
/// detection probability / step cost among its open checks (detection:
/// TPR × (1 - P(undecided)) from the template's sensor model,
/// [`FeatureView::rates`]; step cost: declared cost plus travel);
/// a feature scores its probability times the same ratio over its open
/// checks. With one check per candidate this is Blackwell's rule exactly;
/// with independent candidates the target probability is P(c).
#[derive(Clone, Copy, Debug, Default)]
pub struct Blackwell;

impl Strategy for Blackwell {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        match choice {
            Choice::Candidate(c) => c.target_probability() * detection_per_cost(&c.root()),
            Choice::Feature { feature, .. } | Choice::SubFeature { feature, .. } => {
                feature.probability() * detection_per_cost(feature)
            }
        }
    }

    fn name(&self) -> &str {
        "blackwell"
    }
}

/// The best detection probability / step cost among the open checks under
/// `f` (a free check counts as costing 1e-9).
fn detection_per_cost(f: &FeatureView<'_>) -> f64 {
    f.open_leaves()
        .iter()
        .map(|leaf| {
            // A look finds what is there when it is decided and positive.
            let detect = leaf.rates().map_or(1.0, |r| r.tpr * (1.0 - r.undecided));
            detect / leaf.step_cost().max(1e-9)
        })
        .fold(0.0, f64::max)
}
