//! Collection: the items of a file grouped by kind, first declarations
//! only, each later one reported as declared twice.

use std::collections::{HashMap, HashSet};

use super::util::declared_twice;
use crate::ast;
use crate::diag::Diagnostic;

/// The declarations of a file, grouped by kind, first declarations only.
#[derive(Default)]
pub(super) struct Checker<'a> {
    pub(super) templates: Vec<&'a ast::TemplateDecl>,
    pub(super) template_ids: HashMap<String, usize>,
    pub(super) features: Vec<&'a ast::FeatureDecl>,
    pub(super) feature_ids: HashMap<String, usize>,
    /// Robot actions some template performs.
    pub(super) used_actions: HashSet<String>,
    /// Templates some feature uses.
    pub(super) used_templates: HashSet<String>,
}

/// The items that are not templates or features, and the templates and
/// features declared again (still checked, for their own diagnostics).
#[derive(Default)]
pub(super) struct Items<'a> {
    pub(super) domain_decl: Option<&'a ast::DomainDecl>,
    pub(super) target: Option<&'a ast::TargetDecl>,
    pub(super) priors: Vec<&'a ast::PriorDecl>,
    pub(super) where_priors: Vec<&'a ast::WherePriorDecl>,
    pub(super) costs: Vec<&'a ast::CostDecl>,
    pub(super) queries: Vec<&'a ast::QueryDecl>,
    pub(super) sensors: Vec<&'a ast::SensorDecl>,
    pub(super) extra_templates: Vec<&'a ast::TemplateDecl>,
    pub(super) extra_features: Vec<&'a ast::FeatureDecl>,
}

/// Groups the items of `file`, reporting every name declared twice.
pub(super) fn collect<'a>(
    file: &'a ast::File,
    diags: &mut Vec<Diagnostic>,
) -> (Checker<'a>, Items<'a>) {
    let mut checker = Checker::default();
    let mut items = Items::default();

    for item in &file.items {
        match item {
            ast::Item::Domain(d) => match items.domain_decl {
                Some(first) => diags.push(declared_twice(
                    "the domain name",
                    d.name.span,
                    first.name.span,
                )),
                None => items.domain_decl = Some(d),
            },
            ast::Item::Template(t) => match checker.template_ids.get(&t.name.text) {
                Some(&first) => {
                    diags.push(declared_twice(
                        &format!("template `{}`", t.name.text),
                        t.name.span,
                        checker.templates[first].name.span,
                    ));
                    items.extra_templates.push(t);
                }
                None => {
                    checker
                        .template_ids
                        .insert(t.name.text.clone(), checker.templates.len());
                    checker.templates.push(t);
                }
            },
            ast::Item::Feature(f) => match checker.feature_ids.get(&f.name.text) {
                Some(&first) => {
                    diags.push(declared_twice(
                        &format!("feature `{}`", f.name.text),
                        f.name.span,
                        checker.features[first].name.span,
                    ));
                    items.extra_features.push(f);
                }
                None => {
                    checker
                        .feature_ids
                        .insert(f.name.text.clone(), checker.features.len());
                    checker.features.push(f);
                }
            },
            ast::Item::Prior(p) => items.priors.push(p),
            ast::Item::WherePrior(w) => items.where_priors.push(w),
            ast::Item::Cost(c) => items.costs.push(c),
            ast::Item::Query(q) => items.queries.push(q),
            ast::Item::Sensor(s) => items.sensors.push(s),
            ast::Item::Target(t) => match items.target {
                Some(first) => diags.push(
                    declared_twice("the target model", t.span, first.span).with_help(
                        "keep one `target` item: `target unique;` or `target independent;`",
                    ),
                ),
                None => items.target = Some(t),
            },
        }
    }

    (checker, items)
}
