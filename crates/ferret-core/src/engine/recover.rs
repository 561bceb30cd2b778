//! Recovery under [`crate::CheckMode::Bayes`]: a candidate rejected by
//! imperfect readings (or, through a generator over objects, left with
//! nothing to check by them) is set aside, not forgotten. When nothing is
//! checkable and no sector is left, the best of them (by its recovery
//! score, at least [`crate::EngineConfig::recover_floor`]) has its
//! rejected leaves re-opened for more readings, before the search fails.
//!
//! The score is the candidate's P(complete match) for independent
//! candidates; for a unique target it is that P's share of the sum over
//! every candidate not matched: exactly one object is sought, so when all
//! were made unlikely the least unlikely is still probably it. (A shape
//! misread once in passing leaves the target at P ≈ 0.0005, far below any
//! absolute floor; its share among the rest is what says to look again.)
//!
//! # Termination
//!
//! A leaf is re-opened only while its fact has fewer than
//! [`crate::EngineConfig::max_readings`] decided readings and fewer than
//! [`crate::EngineConfig::max_undecided`] undecided tries
//! ([`crate::tree::Tree::readable_again`]), and a re-opened leaf closes
//! again (the thresholds decide it) once either bound is reached. A
//! recovery is followed by a check of the recovered candidate, and every
//! reported check adds a decided reading or an undecided try to the fact
//! it reads. Recovery creates no fact and no candidate, so with F facts
//! at most F · (max_readings + max_undecided) checks can follow any
//! recovery or verification: once percepts stop bringing new objects and
//! sectors, the search ends.

use std::sync::Arc;

use super::Engine;
use super::pending::Chosen;
use crate::config::CheckMode;
use crate::decision::{LeftCandidate, LeftWhy};
use crate::truth::Truth;
use ferret_lang::model::TargetModel;

impl Engine {
    /// Takes up the best set-aside candidate again and chooses its check;
    /// `None` when none is above the floor with a leaf left to read.
    pub(super) fn recover(&mut self) -> Option<Chosen> {
        if self.config.check_mode != CheckMode::Bayes {
            return None;
        }
        let scores = self.recovery_scores();
        let mut order: Vec<(u32, f64)> = (0..self.candidates.len() as u32)
            .filter(|&c| set_aside(&self.candidates[c as usize].tree))
            .map(|c| (c, scores[c as usize]))
            .filter(|&(_, p)| p >= self.config.recover_floor)
            .collect();
        order.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        for (c, p) in order {
            let cand = &mut self.candidates[c as usize];
            let leaves = cand
                .tree
                .rejected_readable(&self.domain, &self.config, &self.belief);
            if leaves.is_empty() {
                continue;
            }
            let mut evaluations =
                cand.tree
                    .reopen(&leaves, true, &self.domain, &self.config, &self.belief);
            let root = cand.tree.root();
            let back = root.truth == Truth::Undecided && root.open > 0;
            if !back {
                // Another leaf keeps it eliminated for good.
                evaluations +=
                    cand.tree
                        .reopen(&leaves, false, &self.domain, &self.config, &self.belief);
            }
            cand.evaluations += evaluations;
            self.evaluations += evaluations;
            self.retally(c);
            self.index.touch(c);
            if !back {
                continue;
            }
            let id = self.belief.objects[self.candidates[c as usize].object as usize]
                .id
                .clone();
            let what = match self.target {
                TargetModel::Unique => "its share of P(complete match)",
                TargetModel::Independent => "P(complete match)",
            };
            return self.choose_check().map(|chosen| match chosen {
                Chosen::Check(check, target, reason) => {
                    let why = format!(
                        "nothing else to check and no sector left: {id}, rejected by imperfect readings, is taken up again ({what} = {p:.4} >= recover_floor {}); {reason}",
                        self.config.recover_floor
                    );
                    Chosen::Check(check, target, why)
                }
                stop => stop,
            });
        }
        None
    }

    /// Each candidate's recovery score (see the module's documentation),
    /// by candidate index: P(complete match), or its share for a unique
    /// target.
    fn recovery_scores(&self) -> Vec<f64> {
        let p: Vec<f64> = (0..self.candidates.len() as u32)
            .map(|c| self.confidence(c))
            .collect();
        match self.target {
            TargetModel::Independent => p,
            TargetModel::Unique => {
                let total: f64 = p.iter().sum();
                p.iter()
                    .map(|&q| if total > 0.0 { q / total } else { 0.0 })
                    .collect()
            }
        }
    }

    /// Every candidate that is not the answer, with its P(complete match)
    /// and why the search did not go on with it.
    pub(super) fn left_candidates(&self) -> Arc<[LeftCandidate]> {
        let scores = self.recovery_scores();
        (0..self.candidates.len() as u32)
            .filter(|&c| self.candidates[c as usize].tree.root().truth != Truth::True)
            .map(|c| {
                let cand = &self.candidates[c as usize];
                let tree = &cand.tree;
                let p = tree.match_probability(&self.domain, &self.belief);
                let why = if tree.root().truth == Truth::Undecided {
                    LeftWhy::Exhausted
                } else if self.config.check_mode == CheckMode::Perfect
                    || !tree.rejected_softly(&self.domain, &self.belief)
                {
                    LeftWhy::Decisive
                } else if scores[c as usize] < self.config.recover_floor {
                    LeftWhy::BelowFloor
                } else {
                    LeftWhy::Exhausted
                };
                LeftCandidate {
                    object: self.belief.objects[cand.object as usize].id.clone(),
                    p,
                    why,
                }
            })
            .collect()
    }
}

/// Whether a candidate was set aside: rejected, or, through a generator
/// over objects, left undecided with nothing to check (an `objects` `or`
/// whose instances were all rejected is never false, since another object
/// may still come, but its rejected leaves may be read again as a rejected
/// candidate's are).
fn set_aside(tree: &crate::tree::Tree) -> bool {
    let root = tree.root();
    root.truth == Truth::False
        || (root.truth == Truth::Undecided && root.open == 0 && !tree.watches.is_empty())
}
