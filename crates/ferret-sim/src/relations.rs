//! Relations between objects in the ground truth (`[[relation]]`: a cup on
//! a table, tea in a pot, a bottle next to a box): which hold, validated
//! against the scenario's objects.

use std::collections::BTreeSet;

use crate::error::{Invalid, Part, ScenarioErrorKind as K, invalid};
use crate::names::name_problem;
use crate::spec::{RelationSpec, ScenarioParts};

/// The most relations a scenario may list.
pub const MAX_RELATIONS: usize = 4096;

/// Every relation names a relation and two different objects of the
/// scenario, once.
pub(crate) fn check_relations(p: &ScenarioParts) -> Result<(), Invalid> {
    if p.relations.len() > MAX_RELATIONS {
        return Err(invalid(
            Part::Relation(MAX_RELATIONS),
            K::Limit,
            format!(
                "the scenario lists {} relations, more than the limit MAX_RELATIONS = {MAX_RELATIONS}",
                p.relations.len()
            ),
        ));
    }
    let mut seen = BTreeSet::new();
    for (i, r) in p.relations.iter().enumerate() {
        if let Some(why) = name_problem(&r.name) {
            return Err(invalid(
                Part::Relation(i),
                K::Invalid,
                format!("relation name {:?} {why}", r.name),
            ));
        }
        for id in [&r.of, &r.to] {
            if !p.objects.iter().any(|o| o.id == *id) {
                return Err(invalid(
                    Part::Relation(i),
                    K::Invalid,
                    format!(
                        "relation `{}({}, {})` names object `{id}`, which the scenario does not declare",
                        r.name, r.of, r.to
                    ),
                ));
            }
        }
        if r.of == r.to {
            return Err(invalid(
                Part::Relation(i),
                K::Invalid,
                format!(
                    "relation `{}({}, {})` relates an object to itself: name two objects",
                    r.name, r.of, r.to
                ),
            ));
        }
        if !seen.insert(r) {
            return Err(invalid(
                Part::Relation(i),
                K::Invalid,
                format!("relation `{}({}, {})` is listed twice", r.name, r.of, r.to),
            ));
        }
    }
    Ok(())
}

/// Whether `relation(of, to)` holds; for a `symmetric` relation, listed
/// either way round.
pub(crate) fn holds(
    relations: &[RelationSpec],
    relation: &str,
    symmetric: bool,
    of: &str,
    to: &str,
) -> bool {
    relations.iter().any(|r| {
        r.name == relation
            && ((r.of == of && r.to == to) || (symmetric && r.of == to && r.to == of))
    })
}
