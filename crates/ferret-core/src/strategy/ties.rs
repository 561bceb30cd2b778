//! Tie-breaking: the best of a list of scores, equal scores within a
//! relative tolerance tied, ties broken from the engine's seed or by order.

use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use super::view::FeatureView;
use crate::config::{CheckMode, TieBreak};

/// The outcome of one choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pick {
    /// Index of the chosen option.
    pub index: usize,
    /// Its score.
    pub score: f64,
    /// How many options shared the best score (1: no tie).
    pub tied: usize,
}

/// Breaks ties; handed to strategies by the engine.
pub struct Ties<'r> {
    pub(crate) rng: &'r mut ChaCha8Rng,
    pub(crate) mode: TieBreak,
}

/// Scores within this fraction of the best score's magnitude (or within
/// this much absolutely, below a magnitude of 1) count as tied: the sums
/// and products behind two equal scores may differ in their last bits.
pub const TIE_TOLERANCE: f64 = 1e-12;

/// NaN counts as the worst score.
fn clean(s: f64) -> f64 {
    if s.is_nan() { f64::NEG_INFINITY } else { s }
}

/// The best of `scores`, NaN counting as -∞ (-∞ when empty).
fn best_score(scores: &[f64]) -> f64 {
    scores
        .iter()
        .copied()
        .map(clean)
        .fold(f64::NEG_INFINITY, f64::max)
}

impl Ties<'_> {
    /// The best of `scores` (NaN counts as the worst); scores within
    /// [`TIE_TOLERANCE`] of it are tied ([`Ties::is_tied`]). `scores` must
    /// not be empty.
    pub fn best(&mut self, scores: &[f64]) -> Pick {
        let max = best_score(scores);
        let tied: Vec<usize> = (0..scores.len())
            .filter(|&i| Ties::is_tied(max, scores[i]))
            .collect();
        let index = match tied.len() {
            0 => 0,
            n => tied[self.among(n)],
        };
        Pick {
            index,
            score: scores.get(index).copied().unwrap_or(f64::NEG_INFINITY),
            tied: tied.len().max(1),
        }
    }

    /// Which of `n` tied options (in declaration order) to take: the first
    /// under [`TieBreak::First`] or when `n` is 1, else one drawn from the
    /// engine's generator. The engine's index and [`Ties::best`] share it,
    /// so the same ties draw the same numbers.
    pub fn among(&mut self, n: usize) -> usize {
        match (self.mode, n) {
            (TieBreak::First, _) | (_, 0 | 1) => 0,
            (TieBreak::Random, n) => self.rng.random_range(0..n),
        }
    }

    /// How ties are broken.
    pub fn mode(&self) -> TieBreak {
        self.mode
    }

    /// Whether score `s` ties the best score `max`: equal, or below it by
    /// at most [`TIE_TOLERANCE`] × max(|max|, 1); NaN counts as -∞, and
    /// an infinite best ties only itself.
    pub fn is_tied(max: f64, s: f64) -> bool {
        let (max, s) = (clean(max), clean(s));
        let eps = if max.is_finite() {
            TIE_TOLERANCE * max.abs().max(1.0)
        } else {
            0.0
        };
        s == max || (max - s) <= eps
    }
}

/// The best of `scores`; under [`CheckMode::Bayes`], among equal best scores,
/// the features checked least often: after an undecided check, another
/// observation location (a sibling leaf) before the same one again. (Under
/// [`CheckMode::Perfect`] ties are broken as the paper's engine breaks them.)
pub fn best_fresh(scores: &[f64], features: &[FeatureView<'_>], ties: &mut Ties<'_>) -> Pick {
    if features
        .first()
        .is_none_or(|f| f.ctx.check_mode == CheckMode::Perfect)
    {
        return ties.best(scores);
    }
    let max = best_score(scores);
    let tied: Vec<usize> = (0..scores.len())
        .filter(|&i| Ties::is_tied(max, scores[i]))
        .collect();
    let checks = |i: usize| features.get(i).map_or(0, FeatureView::times_checked);
    let fewest = tied.iter().map(|&i| checks(i)).min().unwrap_or(0);
    if tied.iter().all(|&i| checks(i) == fewest) {
        return ties.best(scores);
    }
    let fresh: Vec<f64> = (0..scores.len())
        .map(|i| {
            if tied.contains(&i) && checks(i) > fewest {
                f64::NEG_INFINITY
            } else {
                scores[i]
            }
        })
        .collect();
    let mut pick = ties.best(&fresh);
    pick.score = scores.get(pick.index).copied().unwrap_or(pick.score);
    pick
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    /// How many of `scores` tie for the best, by hand from the tolerance.
    #[test]
    fn scores_within_the_tolerance_tie() {
        let t = TIE_TOLERANCE;
        let table: &[(&[f64], usize)] = &[
            (&[1.0, 1.0], 2),
            (&[1.0, 1.0 - 0.5 * t], 2),
            (&[1.0, 1.0 - 2.0 * t], 1),
            // Relative above magnitude 1: 1e6 · 1e-12 = 1e-6.
            (&[1e6, 1e6 - 0.5e-6], 2),
            (&[1e6, 1e6 - 2e-6], 1),
            // Absolute below it.
            (&[0.0, 0.5 * t], 2),
            (&[0.0, 2.0 * t], 1),
            (&[f64::NAN, 3.0, 3.0], 2),
            (&[f64::INFINITY, f64::MAX], 1),
            (&[f64::NAN, f64::NAN], 2),
        ];
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(0);
        for &(scores, want) in table {
            let mut ties = Ties {
                rng: &mut rng,
                mode: TieBreak::First,
            };
            let pick = ties.best(scores);
            assert_eq!(pick.tied, want, "{scores:?}");
            let max = best_score(scores);
            let by_is_tied = scores.iter().filter(|&&s| Ties::is_tied(max, s)).count();
            assert_eq!(by_is_tied, want, "{scores:?}");
        }
    }
}
