//! The paper's Active-Inference and Check-Feature choices: best candidate,
//! best feature, best sub-feature, the instantiated action; exploration.

use std::fmt::Write;

use ferret_lang::model::Term;

use super::Engine;
use super::index::Slot;
use super::pending::{Chosen, Target};
use super::policy::another_location;
use crate::belief::{ArgKey, simple};
use crate::config::TieBreak;
use crate::decision::{
    Accepted, ActionArg, ActionId, Check, Decision, Explore, Failed, FailedKind, LeftWhy,
    RobotAction,
};
use crate::strategy::{CandidateView, Context, FeatureView, Pick, Stop, Ties};
use crate::tree::NodeKind;
use crate::truth::Truth;

impl Engine {
    /// Recomputes the index keys of the candidates touched since the last
    /// decision (all of them after a rebuild request).
    fn refresh_index(&mut self) {
        let ctx = Context {
            domain: &self.domain,
            belief: &self.belief,
            leaf_costs: &self.leaf_costs,
            decision: self.decisions,
            check_mode: self.config.check_mode,
            sensor_margin: self.config.sensor_margin,
            unique_odds: self.unique_odds(),
            bounded: false,
        };
        let unvisited = self.belief.unexplored(&self.config);
        for c in self.index.take_stale(self.candidates.len()) {
            let cand = &self.candidates[c as usize];
            let root = cand.tree.root();
            let slot = if root.truth == Truth::Undecided
                && root.open > 0
                && !cand.set_aside(&self.belief, &self.config, unvisited)
            {
                let view = CandidateView {
                    ctx,
                    tree: &cand.tree,
                    object: cand.object,
                    index: c,
                };
                match self.strategy.candidate_key(&view) {
                    Some(k) => Slot::Key(k),
                    None if self.belief.robot.is_some() => {
                        match self.strategy.candidate_bound(&view) {
                            Some(b) => Slot::Bounded(b),
                            None => Slot::Keyless,
                        }
                    }
                    None => Slot::Keyless,
                }
            } else {
                Slot::Out
            };
            self.index.set(c, slot);
        }
    }

    /// The paper's Active-Inference steps 2–4 and Check-Feature's descent:
    /// best candidate, best feature, best sub-feature down to a simple one;
    /// or the strategy's decision to stop. `None`: nothing is checkable.
    ///
    /// The best candidate comes from the index when every checkable
    /// candidate has a key, above the strategy's
    /// [`crate::Strategy::scan_up_to`] candidates; otherwise every
    /// candidate is scanned.
    pub(super) fn choose_check(&mut self) -> Option<Chosen> {
        self.refresh_index();
        // The bounds decide only from the strategy's threshold on (a
        // lookahead scans below it).
        let bound_from = self.strategy.bound_from();
        let bounded = self.belief.robot.is_some()
            && !self.index.complete()
            && self.index.bounded()
            && self.index.indexed() >= bound_from;
        // The index decides above the strategy's `scan_up_to` (a
        // strategy may weigh few candidates together); empty, it decides
        // that nothing is checkable without a scan.
        let indexed = self.index.complete()
            && (self.index.len() > self.strategy.scan_up_to() || self.index.len() == 0);
        let ctx = Context {
            domain: &self.domain,
            belief: &self.belief,
            leaf_costs: &self.leaf_costs,
            decision: self.decisions,
            check_mode: self.config.check_mode,
            sensor_margin: self.config.sensor_margin,
            unique_odds: self.unique_odds(),
            // The strategy is handed part of the candidates: the index's
            // best, or those the bounds leave.
            bounded: bounded || indexed,
        };
        let mode = self.config.tie_break;
        let traced = self.config.record_trace;
        let mut ties = Ties {
            rng: &mut self.rng,
            mode,
        };
        let strategy = &mut self.strategy;
        // Why only when traced: mass simulation runs with the trace off.
        let mut reason = String::new();
        let mut note = |what: &str, label: &str, pick: &Pick, options: usize| {
            if traced {
                let sep = if reason.is_empty() { "" } else { "; " };
                let _ = write!(reason, "{sep}{what} {label}");
                explain(&mut reason, pick, options, mode);
            }
        };
        let view_of = |c: u32| {
            let cand = &self.candidates[c as usize];
            CandidateView {
                ctx,
                tree: &cand.tree,
                object: cand.object,
                index: c,
            }
        };
        let (cand, pick, options) = if indexed {
            let (c, score, tied) = self.index.best(&mut ties)?;
            let pick = Pick {
                index: 0,
                score,
                tied,
            };
            (view_of(c), pick, self.index.len())
        } else if let Some(robot) = self.belief.robot
            && bounded
        {
            // Only the candidates whose bound reaches a score already
            // found can be best or tie for it: first the score of a
            // likely best one (ties by order, so that the engine's
            // generator is not drawn), then the choice among those.
            let options = self.index.indexed();
            let likely = |c: u32| {
                let mut by_order = Ties {
                    rng: &mut *ties.rng,
                    mode: TieBreak::First,
                };
                strategy.best_candidate(&[view_of(c)], &mut by_order).score
            };
            // Below the tie tolerance and the bounds' rounding.
            let cut = |found: f64| {
                let cut = found - 1e-9 * found.abs().max(1.0);
                if cut.is_nan() { f64::NEG_INFINITY } else { cut }
            };
            let views: Vec<CandidateView<'_>> = self
                .index
                .reaching(robot, self.belief.undercut(robot), likely, cut)
                .into_iter()
                .map(view_of)
                .collect();
            if views.is_empty() {
                return None;
            }
            let pick = clamp(strategy.best_candidate(&views, &mut ties), views.len());
            (views[pick.index], pick, options)
        } else {
            let unvisited = self.belief.unexplored(&self.config);
            let views: Vec<CandidateView<'_>> = (0..self.candidates.len() as u32)
                .map(view_of)
                .filter(|v| v.tree.root().truth == Truth::Undecided && v.tree.root().open > 0)
                .filter(|v| {
                    !self.candidates[v.index as usize].set_aside(
                        &self.belief,
                        &self.config,
                        unvisited,
                    )
                })
                .collect();
            if views.is_empty() {
                return None;
            }
            if let Some(stop) = strategy.stop(&views, ctx) {
                let name = strategy.name();
                return Some(match stop {
                    Stop::Accept(i) => {
                        let v = views[i.min(views.len() - 1)];
                        let reason = format!(
                            "{name}: accept {} unverified (P = {:.4}): checking further is not worth it",
                            v.object(),
                            v.target_probability()
                        );
                        let accepted = Accepted {
                            object: v.object().to_owned(),
                            confidence: v.target_probability(),
                        };
                        Chosen::Stop(Decision::Accepted(accepted), reason)
                    }
                    Stop::GiveUp => {
                        let reason = format!(
                            "{name}: give up: no check is worth its cost and no candidate is probable enough to accept"
                        );
                        Chosen::Stop(Decision::Failed(Failed::new(FailedKind::GaveUp)), reason)
                    }
                });
            }
            let pick = clamp(strategy.best_candidate(&views, &mut ties), views.len());
            (views[pick.index], pick, views.len())
        };
        note("candidate", cand.object(), &pick, options);
        let features = cand.root().open_children();
        let fpick = clamp(
            strategy.best_feature(&cand, &features, &mut ties),
            features.len(),
        );
        let top: FeatureView<'_> = *features.get(fpick.index)?;
        note("feature", top.label(), &fpick, features.len());
        let mut node = top;
        let mut path = vec![node.label().to_owned()];
        while node.junction().is_some() {
            let subs = node.open_children();
            let pick = clamp(
                strategy.best_sub_feature(&cand, &node, &subs, &mut ties),
                subs.len(),
            );
            // Whatever the strategy, an undecided look sends the robot to
            // another location first (under Bayes checks).
            let spick = another_location(&node, &subs, pick);
            node = *subs.get(spick.index)?;
            path.push(node.label().to_owned());
            let what = if spick.index == pick.index {
                "sub-feature"
            } else {
                "after an undecided look, another location:"
            };
            note(what, node.label(), &spick, subs.len());
        }
        if traced {
            reason.insert_str(0, ": ");
            reason.insert_str(0, strategy.name());
        }
        let NodeKind::Leaf { fact, .. } = cand.tree.nodes[node.node as usize].kind else {
            return None;
        };
        let candidate = cand.index;
        let (object, feature, leaf) = (cand.object().to_owned(), top.label().to_owned(), node.node);
        let check = self.instantiate(fact, &object, &feature, path);
        let target = Target::Leaf {
            candidate,
            node: leaf,
            fact,
        };
        Some(Chosen::Check(check, target, reason))
    }

    /// The paper's `instantiate-action`: binds the simple feature's template.
    pub(super) fn instantiate(
        &mut self,
        fact: u32,
        candidate: &str,
        feature: &str,
        path: Vec<String>,
    ) -> Check {
        let key = &self.belief.facts[fact as usize].key;
        let s = simple(&self.domain, key.feature);
        let f = self.domain.feature(key.feature);
        let template = self.domain.template(s.template());
        let bind = |t: &Term, params: &[(String, ActionArg)]| -> ActionArg {
            match t {
                Term::Var(v) => params
                    .iter()
                    .find(|(n, _)| n == v)
                    .map(|(_, a)| a.clone())
                    .unwrap_or_else(|| ActionArg::Symbol(v.clone())),
                Term::Symbol(s) => ActionArg::Symbol(s.clone()),
                Term::Number(x) => ActionArg::Number(*x),
            }
        };
        let feature_params: Vec<(String, ActionArg)> = f
            .params()
            .iter()
            .zip(&key.args)
            .map(|(p, a)| (p.name().to_string(), self.action_arg(a)))
            .collect();
        let template_params: Vec<(String, ActionArg)> = template
            .params()
            .iter()
            .zip(s.template_args())
            .map(|(p, t)| (p.name().to_string(), bind(t, &feature_params)))
            .collect();
        let robot_actions: Vec<RobotAction> = template
            .actions()
            .iter()
            .map(|a| RobotAction {
                name: a.name().to_string(),
                args: a.args().iter().map(|t| bind(t, &template_params)).collect(),
            })
            .collect();
        let args: Vec<String> = key.args.iter().map(|a| self.belief.arg_name(a)).collect();
        let known = &self.belief.facts[fact as usize];
        let readings = known.evidence.iter().flat_map(|e| &e.readings);
        let tried_from = readings
            .filter_map(|r| r.at)
            .chain(known.tried_at.iter().copied())
            .collect();
        let leaf = path.last().cloned().unwrap_or_default();
        let action = ActionId(self.next_action);
        self.next_action += 1;
        Check {
            action,
            candidate: candidate.to_owned(),
            feature: feature.to_owned(),
            path,
            leaf,
            simple_feature: f.name().to_string(),
            args,
            template: template.name().to_string(),
            cost: robot_actions
                .iter()
                .map(|a| self.domain.cost(&a.name))
                .sum(),
            robot_actions,
            tried_from,
        }
    }

    pub(super) fn action_arg(&self, a: &ArgKey) -> ActionArg {
        match a {
            ArgKey::Location { .. } => ActionArg::Location {
                name: self.belief.arg_name(a),
                at: self.belief.arg_position(a),
            },
            ArgKey::Name(_) if self.belief.arg_object(a).is_some() => ActionArg::Object {
                id: self.belief.arg_name(a),
                at: self.belief.arg_position(a),
            },
            ArgKey::Name(_) => ActionArg::Symbol(self.belief.arg_name(a)),
        }
    }

    /// No candidate can be checked: the paper's exploration task, or failure.
    pub(super) fn explore_or_fail(&mut self) -> (Decision, Option<Target>, String) {
        if let Some((i, choice)) = self.next_sector() {
            let action = ActionId(self.next_action);
            self.next_action += 1;
            let aside = self
                .candidates
                .iter()
                .any(|c| c.tree.root().truth == Truth::Undecided && c.tree.root().open > 0);
            let why = if aside {
                "every candidate left was made less likely by its readings and waits until the sectors are explored (soft elimination)"
            } else {
                "no checkable candidate"
            };
            let reason = format!("{why}: {choice}");
            let sector = &self.belief.sectors[i as usize];
            let decision = Decision::Explore(Explore {
                action,
                sector: sector.name.clone(),
                at: sector.at,
                coverage: sector.coverage,
                visits: sector.visits,
            });
            return (decision, Some(Target::Sector(i)), reason);
        }
        // No sector left: recovery (Bayes) before failing.
        if let Some(chosen) = self.recover() {
            return match chosen {
                Chosen::Check(check, target, reason) => {
                    (Decision::Check(check), Some(target), reason)
                }
                Chosen::Stop(decision, reason) => (decision, None, reason),
            };
        }
        let left = self.left_candidates();
        let undecidable = self
            .candidates
            .iter()
            .any(|c| c.tree.root().truth == Truth::Undecided);
        let (kind, mut reason) = if undecidable {
            let reason = "every remaining candidate has only features that stayed undecided, and no sector is left";
            (FailedKind::Undecidable, reason.to_owned())
        } else {
            let reason = "no candidate is left and every sector was visited";
            (FailedKind::NoCandidate, reason.to_owned())
        };
        if self.config.record_trace && !left.is_empty() {
            reason.push_str("; left:");
            for l in left.iter() {
                let why = match l.why {
                    LeftWhy::Decisive => "eliminated for certain",
                    LeftWhy::BelowFloor => "below recover_floor",
                    LeftWhy::Exhausted => "no reading left",
                };
                let _ = write!(reason, " {} (P = {:.4}, {why})", l.object, l.p);
            }
        }
        (Decision::Failed(Failed { kind, left }), None, reason)
    }
}

/// Appends why `pick` won to `out`, written in place: traced decisions
/// stay cheap.
fn explain(out: &mut String, pick: &Pick, options: usize, mode: TieBreak) {
    let _ = write!(out, " (score {:.4}", pick.score);
    if options > 1 {
        let _ = write!(out, ", best of {options}");
    }
    if pick.tied > 1 {
        let how = match mode {
            TieBreak::Random => "at random",
            TieBreak::First => "by order",
        };
        let _ = write!(out, ", tie among {} broken {how}", pick.tied);
    }
    out.push(')');
}

/// A strategy's pick, kept inside the options it was given.
fn clamp(mut pick: Pick, options: usize) -> Pick {
    pick.index = pick.index.min(options.saturating_sub(1));
    pick
}
