//! The paper's exploration task, extended to sectors seen in part and to
//! where-priors: which sector to explore next.

use std::collections::BTreeMap;

use ferret_lang::Domain;
use ferret_lang::model::{Expr, FeatureId, FeatureKind, Term, WherePrior};

use super::Engine;
use crate::belief::Sector;

/// The distance added to every sector's, in metres, so that a sector the
/// robot stands in is not infinitely attractive: the score is the expected
/// find per metre travelled beyond the first.
const SCORE_METRE: f32 = 1.0;

impl Engine {
    /// The sector to explore next, among those not done
    /// ([`Sector::done`]), with why it was chosen (for the trace).
    ///
    /// Without where-priors: the nearest to the robot (the first perceived
    /// when its position is unknown), the paper's exploration. A partly
    /// covered sector counts by the distance to its point, as an unvisited
    /// one. With where-priors: the best expected find per metre,
    /// P(s)·(1 − coverage(s)) / (distance + 1 m) (see
    /// [`Engine::sector_probabilities`]); ties go to the nearest, then the
    /// first. `None` when every sector is done. A distance is what driving
    /// there costs: the world's path cost when it gave one
    /// ([`crate::Percept::PathCosts`]), else the straight line.
    pub(super) fn next_sector(&self) -> Option<(u32, String)> {
        let sectors = &self.belief.sectors;
        // Why f32: the straight line is the f32 distance it always was, so
        // sector choices without path costs stay bit for bit the same.
        let distance = |i: usize| self.belief.sector_travel(i as u32) as f32;
        let open = sectors
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.done(&self.config));
        let Some(p) = self.sector_probabilities() else {
            let (i, sector) = match self.belief.robot {
                Some(_) => open.min_by(|a, b| distance(a.0).total_cmp(&distance(b.0))),
                None => open.min_by_key(|(i, _)| *i),
            }?;
            let what = sector_state(sector);
            let reason = match self.belief.robot {
                Some(_) => format!("explore the nearest {what} {}", sector.name),
                None => format!("explore {what} {}", sector.name),
            };
            return Some((i as u32, reason));
        };
        let score =
            |i: usize, s: &Sector| p[i] * (1.0 - s.coverage) / f64::from(distance(i) + SCORE_METRE);
        let scored: Vec<(usize, &Sector, f64)> = open.map(|(i, s)| (i, s, score(i, s))).collect();
        // Why min_by on the negated score: the first of equals wins, after
        // the nearest.
        let &(i, sector, best) = scored.iter().min_by(|a, b| {
            b.2.total_cmp(&a.2)
                .then(distance(a.0).total_cmp(&distance(b.0)))
        })?;
        let reason = format!(
            "explore {} {}, the likeliest find per metre: P = {:.2}, {:.1} m, {:.0} % seen (score {best:.4}, best of {})",
            sector_state(sector),
            sector.name,
            p[i],
            distance(i),
            100.0 * sector.coverage,
            scored.len()
        );
        Some((i as u32, reason))
    }

    /// P(the object sought is in sector s), for each perceived sector, from
    /// the domain's where-priors; `None` when it has none.
    ///
    /// The where-priors are conditioned on one feature (ferret-lang checks
    /// it): its value is the one the query asks for (`<shape(?x) = cup>`,
    /// looked for through the complex features the query uses); when the
    /// query asks several (an `or`), each sector takes the largest of its
    /// probabilities; when it asks none, the probability is marginalised
    /// over the feature's priors. Sectors no where-prior names share what
    /// the named ones leave, equally.
    pub(super) fn sector_probabilities(&self) -> Option<Vec<f64>> {
        let priors = self.domain.where_priors();
        if priors.is_empty() {
            return None;
        }
        let by_sector: BTreeMap<&str, &WherePrior> =
            priors.iter().map(|w| (w.sector(), w)).collect();
        let values: Vec<Option<usize>> = match priors.iter().find_map(WherePrior::on) {
            Some(on) => {
                let mut asked = Vec::new();
                asked_values(
                    &self.domain,
                    self.query.body(),
                    self.query.var(),
                    on,
                    &mut asked,
                );
                asked.sort_unstable();
                asked.dedup();
                if asked.is_empty() {
                    vec![None]
                } else {
                    asked.into_iter().map(Some).collect()
                }
            }
            None => vec![None],
        };
        let sectors = &self.belief.sectors;
        let unnamed = sectors
            .iter()
            .filter(|s| !by_sector.contains_key(s.name.as_str()))
            .count();
        let mut p = vec![0.0_f64; sectors.len()];
        for value in values {
            let named: f64 = priors.iter().map(|w| w.probability(value)).sum();
            let share = (1.0 - named).max(0.0) / unnamed.max(1) as f64;
            for (pi, s) in p.iter_mut().zip(sectors) {
                let here = by_sector
                    .get(s.name.as_str())
                    .map_or(share, |w| w.probability(value));
                *pi = pi.max(here);
            }
        }
        Some(p)
    }
}

/// "unvisited sector" or "partly covered sector (40 % seen)".
fn sector_state(sector: &Sector) -> String {
    if sector.visits == 0 {
        "unvisited sector".to_owned()
    } else {
        format!(
            "partly covered sector ({:.0} % seen)",
            100.0 * sector.coverage
        )
    }
}

/// Collects into `out` the value indices of feature `on` that `expr` asks
/// of the object `var`, through the boolean complex features it uses (a
/// valued one is not expanded: what it asks depends on its value). The
/// checker bounds the nesting, and no complex feature uses itself.
fn asked_values(domain: &Domain, expr: &Expr, var: &str, on: FeatureId, out: &mut Vec<usize>) {
    match expr {
        Expr::Junction(_, items) => {
            for e in items {
                asked_values(domain, e, var, on, out);
            }
        }
        Expr::Each(each) if each.var() != var => asked_values(domain, each.body(), var, on, out),
        Expr::Each(_) => {}
        Expr::Atom(atom) => {
            // Which parameter of the atom's feature denotes the object.
            let Some(param) = atom
                .args()
                .iter()
                .position(|a| matches!(a, Term::Var(v) if v == var))
            else {
                return;
            };
            let feature = domain.feature(atom.feature());
            match (feature.kind(), atom.value()) {
                (FeatureKind::Simple(s), Term::Symbol(value)) if atom.feature() == on => {
                    out.extend(s.value_index(value));
                }
                (FeatureKind::Complex(c), Term::Symbol(value))
                    if c.value_param().is_none() && value == ferret_lang::model::TRUE =>
                {
                    let inner = feature.params()[param].name();
                    asked_values(domain, c.body(), inner, on, out);
                }
                _ => {}
            }
        }
    }
}
