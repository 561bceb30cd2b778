//! Action costs: one per robot action, non-negative, and a warning for a
//! cost of an action no template performs.

use std::collections::{BTreeMap, HashMap, HashSet};

use super::util::{closest, declared_twice};
use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::limits::MAX_ACTION_COST;

/// The declared cost of each robot action.
pub(super) fn costs(
    costs: &[&ast::CostDecl],
    used_actions: &HashSet<String>,
    diags: &mut Vec<Diagnostic>,
) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    let mut first: HashMap<&str, Span> = HashMap::new();
    for c in costs {
        if let Some(f) = first.get(c.action.text.as_str()) {
            diags.push(declared_twice(
                &format!("cost of `{}`", c.action.text),
                c.action.span,
                *f,
            ));
            continue;
        }
        first.insert(&c.action.text, c.action.span);
        if c.cost.value > MAX_ACTION_COST {
            diags.push(
                Diagnostic::error(
                    K::Limit,
                    c.cost.span,
                    format!(
                        "the cost of `{}` is {}, past the limit of {MAX_ACTION_COST:e} (MAX_ACTION_COST)",
                        c.action.text, c.cost.value
                    ),
                )
                .with_help("costs are relative: scale them all down"),
            );
            continue;
        }
        if !used_actions.contains(&c.action.text) {
            let mut actions: Vec<&str> = used_actions.iter().map(String::as_str).collect();
            actions.sort_unstable();
            let mut d = Diagnostic::warning(
                K::Unused,
                c.action.span,
                format!(
                    "no template uses robot action `{}`, so its cost is never paid",
                    c.action.text
                ),
            );
            d = d.with_help(match closest(&c.action.text, actions.iter().copied()) {
                Some(name) => format!("did you mean `{name}`?"),
                None if actions.is_empty() => "no template performs any robot action".to_string(),
                None => format!("the templates perform: {}", actions.join(", ")),
            });
            diags.push(d);
        }
        out.insert(c.action.text.clone(), c.cost.value);
    }
    out
}
