//! Match odds: P/(1-P) of a candidate's root, and their sum over all
//! candidates, from which a unique target's probabilities are shares.

use crate::truth::Truth;

/// The candidates' match odds summed, for a unique target: certain
/// candidates (infinite odds) are counted apart so that they never swamp the
/// finite odds of the others.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OddsTally {
    /// The sum of the finite odds.
    pub sum: f64,
    /// How many candidates are certain.
    pub certain: u32,
}

impl OddsTally {
    /// The probability that the candidate with match odds `odds` is the
    /// target: `odds / sum`, or an equal share among the certain ones.
    pub fn share(&self, odds: f64) -> f64 {
        if self.certain > 0 {
            if odds.is_infinite() {
                1.0 / f64::from(self.certain)
            } else {
                0.0
            }
        } else if self.sum > 0.0 {
            (odds / self.sum).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Takes `odds` into the tally (`sign` +1) or out of it (-1).
    pub(crate) fn add(&mut self, odds: f64, sign: f64) {
        if odds.is_infinite() {
            self.certain = if sign > 0.0 {
                self.certain + 1
            } else {
                self.certain.saturating_sub(1)
            };
        } else {
            self.sum += sign * odds;
        }
    }
}

/// The match odds P/(1-P) of a candidate's root: 0 eliminated, infinite
/// when certain (matched, or P = 1).
pub(crate) fn match_odds(p: f64, truth: Truth) -> f64 {
    match truth {
        Truth::False => 0.0,
        Truth::True => f64::INFINITY,
        Truth::Undecided if p >= 1.0 => f64::INFINITY,
        Truth::Undecided => p.max(0.0) / (1.0 - p),
    }
}
