//! Recovery under [`crate::CheckMode::Bayes`]: a candidate rejected by
//! imperfect readings is set aside, not forgotten. When nothing is
//! checkable and no sector is left, the best of them (by P(complete
//! match), at least [`crate::EngineConfig::recover_floor`]) has its
//! rejected leaves re-opened for more readings, before the search fails.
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

impl Engine {
    /// Takes up the best set-aside candidate again and chooses its check;
    /// `None` when none is above the floor with a leaf left to read.
    pub(super) fn recover(&mut self) -> Option<Chosen> {
        if self.config.check_mode != CheckMode::Bayes {
            return None;
        }
        let mut order: Vec<(u32, f64)> = (0..self.candidates.len() as u32)
            .filter(|&c| self.candidates[c as usize].tree.root().truth == Truth::False)
            .map(|c| (c, self.confidence(c)))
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
            return self.choose_check().map(|chosen| match chosen {
                Chosen::Check(check, target, reason) => {
                    let why = format!(
                        "nothing else to check and no sector left: {id}, rejected by imperfect readings, is taken up again (P(complete match) = {p:.4} >= recover_floor {}); {reason}",
                        self.config.recover_floor
                    );
                    Chosen::Check(check, target, why)
                }
                stop => stop,
            });
        }
        None
    }

    /// Every candidate that is not the answer, with its P(complete match)
    /// and why the search did not go on with it.
    pub(super) fn left_candidates(&self) -> Arc<[LeftCandidate]> {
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
                } else if p < self.config.recover_floor {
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
