//! Static checks and name resolution: [`crate::ast::File`] to [`crate::Domain`].
//!
//! [`check`] resolves every name of a parsed file (features, templates,
//! values, variables, generators), checks arities, probabilities, the
//! coverage of conditional priors and the absence of recursive complex
//! features, and fills in what the file leaves implicit (default priors,
//! `otherwise` cases, omitted atom values, the default number of generated
//! locations). It never stops at the first problem: it reports all of them.

mod args;
mod collect;
mod costs;
mod cycles;
mod expr;
mod nesting;
mod prior_body;
mod prior_cycles;
mod prior_entry;
mod prior_fill;
mod prior_report;
mod priors;
mod sensors;
mod sig;
mod util;
mod values;
mod where_priors;

use std::collections::HashMap;

use collect::{Checker, Items};
use expr::{Resolver, unbound};
use sig::{ArgKind, Scope, Sig, SigKind};
use util::{count, declared_twice, suggest};
use values::{check_pending, value_domains};

use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::limits::MAX_VALUES;
use crate::model::{self, Domain, FALSE, TRUE, TemplateId};

/// Checks a parsed file and resolves it into a [`Domain`].
///
/// Returns the domain when there is no error, and every diagnostic found
/// (warnings included) either way, ordered by position in the source.
pub fn check(file: &ast::File) -> (Option<Domain>, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let (checker, items) = collect::collect(file, &mut diags);
    let domain = checker.run(items, &mut diags);
    diags.sort_by_key(|d| (d.span.start, d.span.end));
    let ok = !diags.iter().any(Diagnostic::is_error);
    crate::diag::cap(&mut diags);
    (domain.filter(|_| ok), diags)
}

impl Domain {
    /// Parses and checks a whole domain file.
    ///
    /// On failure the error holds every diagnostic: the syntax errors, or
    /// the errors and warnings of the check.
    pub fn parse(src: &str) -> Result<Domain, Vec<Diagnostic>> {
        let file = crate::parse(src)?;
        match check(&file) {
            (Some(domain), _) => Ok(domain),
            (None, diags) => Err(diags),
        }
    }

    /// Resolves a parsed query against this domain's features, naming it `name`.
    ///
    /// The query's only free variable is its object variable; values are
    /// checked as in a domain file.
    pub fn resolve_query(
        &self,
        q: &ast::Query,
        name: &str,
    ) -> Result<model::Query, Vec<Diagnostic>> {
        let sigs: Vec<Sig> = self.features.iter().map(Sig::of).collect();
        let mut by_name = HashMap::new();
        for (i, s) in sigs.iter().enumerate() {
            by_name.entry(s.name.clone()).or_insert(i);
        }
        let mut diags = Vec::new();
        let mut r = Resolver {
            sigs: &sigs,
            by_name: &by_name,
            diags: &mut diags,
            refs: Vec::new(),
            pending: Vec::new(),
        };
        let query = resolve_query(&mut r, q, name).map(|mut q| {
            q.fingerprint = self.fingerprint;
            q
        });
        let pending = std::mem::take(&mut r.pending);
        let bodies: Vec<Option<&model::Expr>> = self
            .features
            .iter()
            .map(|f| match &f.kind {
                model::FeatureKind::Complex(c) => Some(&c.body),
                model::FeatureKind::Simple(_) => None,
            })
            .collect();
        let domains = value_domains(&sigs, &bodies);
        check_pending(&pending, &sigs, &domains, &mut diags);
        if let Some(query) = &query {
            let depth = nesting::nesting(&query.body, &nesting::feature_nesting(&bodies));
            if nesting::too_deep(depth) {
                diags.push(nesting::too_deep_error(
                    &format!("query `{name}`"),
                    depth,
                    q.span,
                ));
            } else if let Some(d) = nesting::query_size_error(query, &bodies, q.span) {
                diags.push(d);
            }
        }
        diags.sort_by_key(|d| (d.span.start, d.span.end));
        crate::diag::cap(&mut diags);
        match query {
            Some(q) if !diags.iter().any(Diagnostic::is_error) => Ok(q),
            _ => Err(diags),
        }
    }

    /// Parses a query alone, such as `find(object(?x)):(<marked(?x)>)`, and
    /// resolves it against this domain; the query is named `"query"`.
    pub fn parse_query(&self, src: &str) -> Result<model::Query, Vec<Diagnostic>> {
        let q = crate::parse_query(src)?;
        self.resolve_query(&q, "query")
    }
}

fn resolve_query(r: &mut Resolver<'_>, q: &ast::Query, name: &str) -> Option<model::Query> {
    let mut scope = Scope {
        vars: vec![(q.var.name.clone(), ArgKind::Object)],
        value_param: None,
    };
    let body = r.expr(&q.body, &mut scope)?;
    Some(model::Query {
        name: name.to_string(),
        class: q.class.text.clone(),
        var: q.var.name.clone(),
        body,
        // Stamped by the domain that mints the query.
        fingerprint: 0,
    })
}

fn first_declared(d: Diagnostic, first: Span) -> Diagnostic {
    d.with_label(first, "first declared here")
}

/// Checks that parameters exist and are distinct; `what` is e.g. "template `t`".
fn check_params(
    params: &[ast::Param],
    name: &ast::Name,
    what: &str,
    diags: &mut Vec<Diagnostic>,
) -> bool {
    let mut ok = true;
    if params.is_empty() {
        ok = false;
        diags.push(
            Diagnostic::error(K::Invalid, name.span, format!("{what} has no parameters"))
                .with_help("the first parameter is the object it is about, e.g. `(?x : object)`"),
        );
    }
    for (i, p) in params.iter().enumerate() {
        if let Some(first) = params[..i].iter().find(|o| o.var.name == p.var.name) {
            ok = false;
            diags.push(declared_twice(
                &format!("parameter `?{}`", p.var.name),
                p.var.span,
                first.var.span,
            ));
        }
    }
    ok
}

fn model_params(params: &[ast::Param]) -> Vec<model::Param> {
    params
        .iter()
        .map(|p| model::Param {
            name: p.var.name.clone(),
            ty: p.ty.text.clone(),
        })
        .collect()
}

/// Resolves call arguments whose variables must be among `bound`.
fn call_args(
    args: &[ast::Term],
    bound: &[String],
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<model::Term>> {
    let mut ok = true;
    let mut out = Vec::with_capacity(args.len());
    for t in args {
        match t {
            ast::Term::Var(v) if bound.contains(&v.name) => {
                out.push(model::Term::Var(v.name.clone()))
            }
            ast::Term::Var(v) => {
                ok = false;
                diags.push(unbound(v, bound));
            }
            ast::Term::Symbol(s) => out.push(model::Term::Symbol(s.text.clone())),
            ast::Term::Number(n) => out.push(model::Term::Number(n.value)),
        }
    }
    ok.then_some(out)
}

impl<'a> Checker<'a> {
    fn run(mut self, items: Items<'a>, diags: &mut Vec<Diagnostic>) -> Option<Domain> {
        let Items {
            domain_decl,
            target,
            priors,
            where_priors,
            costs,
            queries,
            sensors,
            extra_templates,
            extra_features,
        } = items;

        // Templates.
        let templates: Vec<Option<model::Template>> = self
            .templates
            .clone()
            .into_iter()
            .map(|t| self.template(t, diags))
            .collect();
        for t in extra_templates {
            self.template(t, diags);
        }

        // Feature signatures.
        let sigs: Vec<Sig> = self.features.iter().map(|f| self.sig(f, diags)).collect();
        for f in &extra_features {
            self.sig(f, diags);
        }

        // Simple features' templates, complex features' bodies.
        let mut r = Resolver {
            sigs: &sigs,
            by_name: &self.feature_ids,
            diags,
            refs: Vec::new(),
            pending: Vec::new(),
        };
        let mut kinds: Vec<Option<Kind>> = Vec::with_capacity(self.features.len());
        let mut edges: Vec<Vec<(usize, Span)>> = Vec::with_capacity(self.features.len());
        for f in self.features.iter().chain(&extra_features) {
            let kind = match &f.body {
                ast::FeatureBody::Simple { by, .. } => {
                    self.used_templates.insert(by.name.text.clone());
                    Self::simple_by(f, by, &self.template_ids, &self.templates, r.diags)
                        .map(Kind::Simple)
                }
                ast::FeatureBody::Complex { value, expr } => {
                    let mut scope = Scope {
                        vars: f
                            .params
                            .iter()
                            .map(|p| (p.var.name.clone(), ArgKind::of_type(&p.ty.text)))
                            .collect(),
                        value_param: value.as_ref().map(|v| v.name.clone()),
                    };
                    let body = r.expr(expr, &mut scope);
                    if let (Some(v), Some(body)) = (value, &body)
                        && !values::uses_value(body, &v.name)
                        && !f.params.iter().any(|p| p.var.name == v.name)
                    {
                        r.diags.push(
                            Diagnostic::error(
                                K::Invalid,
                                v.span,
                                format!(
                                    "the value variable `?{}` of `{}` is not used in its definition: the feature would hold whatever value is asked of it",
                                    v.name, f.name.text
                                ),
                            )
                            .with_help(format!(
                                "ask for it in the definition, e.g. `<g(?x) = ?{}>`, or drop `= ?{}` to make `{}` boolean",
                                v.name, v.name, f.name.text
                            )),
                        );
                    }
                    body.map(Kind::Complex)
                }
            };
            let refs = std::mem::take(&mut r.refs);
            if kinds.len() < self.features.len() {
                kinds.push(kind);
                edges.push(
                    refs.into_iter()
                        .filter(|(t, _)| matches!(sigs[*t].kind, SigKind::Complex { .. }))
                        .collect(),
                );
            }
        }

        // Queries.
        let mut query_names: HashMap<&str, Span> = HashMap::new();
        let mut model_queries = Vec::with_capacity(queries.len());
        for q in &queries {
            if let Some(first) = query_names.get(q.name.text.as_str()) {
                r.diags.push(declared_twice(
                    &format!("query `{}`", q.name.text),
                    q.name.span,
                    *first,
                ));
            } else {
                query_names.insert(&q.name.text, q.name.span);
            }
            model_queries.push(resolve_query(&mut r, &q.query, &q.name.text));
        }
        let pending = std::mem::take(&mut r.pending);

        // Values asked of valued complex features.
        let bodies: Vec<Option<&model::Expr>> = kinds
            .iter()
            .map(|k| match k {
                Some(Kind::Complex(e)) => Some(e),
                _ => None,
            })
            .collect();
        let domains = value_domains(&sigs, &bodies);
        check_pending(&pending, &sigs, &domains, diags);

        cycles::cycles(&sigs, &edges, diags);
        nesting::report(
            &self.features,
            &bodies,
            &edges,
            &queries,
            &model_queries,
            diags,
        );

        let filled = priors::resolve(&priors, &sigs, &self.feature_ids, diags);
        where_priors::reserved(&sigs, diags);
        let where_priors =
            where_priors::resolve(&where_priors, &sigs, &self.feature_ids, &filled, diags);

        let costs = costs::costs(&costs, &self.used_actions, diags);

        let mut sensor_models =
            sensors::resolve(&sensors, &self.template_ids, &self.features, diags);

        self.warn_unused_templates(diags);

        // Assemble; any error above left a `None` somewhere or a diagnostic.
        let mut templates: Vec<model::Template> = templates.into_iter().collect::<Option<_>>()?;
        for (i, t) in templates.iter_mut().enumerate() {
            t.sensor = sensor_models.remove(&i);
        }
        let features: Vec<model::Feature> = self
            .features
            .iter()
            .zip(kinds)
            .zip(filled)
            .map(|((f, kind), priors)| model_feature(f, kind?, priors))
            .collect::<Option<_>>()?;
        let mut queries: Vec<model::Query> = model_queries.into_iter().collect::<Option<_>>()?;
        let fingerprint = model::fingerprint(&features, &templates);
        for q in &mut queries {
            q.fingerprint = fingerprint;
        }
        Some(Domain {
            name: domain_decl.map(|d| d.name.text.clone()),
            templates,
            features,
            queries,
            costs,
            target: match target.map(|t| t.kind) {
                None | Some(ast::TargetKind::Independent) => model::TargetModel::Independent,
                Some(ast::TargetKind::Unique) => model::TargetModel::Unique,
            },
            where_priors,
            fingerprint,
        })
    }

    /// Warns of every template no feature uses.
    fn warn_unused_templates(&self, diags: &mut Vec<Diagnostic>) {
        for t in &self.templates {
            if !self.used_templates.contains(&t.name.text) {
                diags.push(
                    Diagnostic::warning(
                        K::Unused,
                        t.name.span,
                        format!("template `{}` is not used by any feature", t.name.text),
                    )
                    .with_help(format!(
                        "use it in a simple feature: `feature f(?x : object) by {}(?x);`",
                        t.name.text
                    )),
                );
            }
        }
    }

    fn template(
        &mut self,
        t: &ast::TemplateDecl,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<model::Template> {
        let mut ok = check_params(
            &t.params,
            &t.name,
            &format!("template `{}`", t.name.text),
            diags,
        );
        if t.actions.is_empty() {
            ok = false;
            diags.push(Diagnostic::error(
                K::Invalid,
                t.name.span,
                format!("template `{}` has no robot actions", t.name.text),
            ));
        }
        let bound: Vec<String> = t.params.iter().map(|p| p.var.name.clone()).collect();
        let mut actions = Vec::with_capacity(t.actions.len());
        for a in &t.actions {
            self.used_actions.insert(a.name.text.clone());
            match call_args(&a.args, &bound, diags) {
                Some(args) => actions.push(model::ActionPattern {
                    name: a.name.text.clone(),
                    args,
                }),
                None => ok = false,
            }
        }
        ok.then(|| model::Template {
            name: t.name.text.clone(),
            params: model_params(&t.params),
            actions,
            sensor: None,
        })
    }

    /// The feature's signature; reports problems of its head.
    fn sig(&self, f: &ast::FeatureDecl, diags: &mut Vec<Diagnostic>) -> Sig {
        check_params(
            &f.params,
            &f.name,
            &format!("feature `{}`", f.name.text),
            diags,
        );
        let kind = match &f.body {
            ast::FeatureBody::Simple { values: None, .. } => SigKind::Simple {
                values: vec![TRUE.to_string(), FALSE.to_string()],
                boolean: true,
            },
            ast::FeatureBody::Simple {
                values: Some(vs), ..
            } => {
                if vs.len() > MAX_VALUES {
                    diags.push(Diagnostic::error(
                        K::Limit,
                        f.name.span,
                        format!(
                            "feature `{}` lists {} values, past the limit of {MAX_VALUES} (MAX_VALUES)",
                            f.name.text,
                            vs.len()
                        ),
                    ));
                }
                // Why a map: a scan of the values before each one is
                // quadratic in the length of the list.
                let mut seen: HashMap<&str, Span> = HashMap::with_capacity(vs.len());
                for v in vs {
                    if let Some(&first) = seen.get(v.text.as_str()) {
                        diags.push(
                            Diagnostic::error(
                                K::Duplicate,
                                v.span,
                                format!("value `{}` is listed twice", v.text),
                            )
                            .with_label(first, "first listed here"),
                        );
                    } else {
                        seen.insert(&v.text, v.span);
                    }
                }
                if vs.is_empty() {
                    diags.push(
                        Diagnostic::error(
                            K::Invalid,
                            f.name.span,
                            format!("feature `{}` has no values", f.name.text),
                        )
                        .with_help("leave the value list out for a boolean feature"),
                    );
                }
                SigKind::Simple {
                    values: vs.iter().map(|v| v.text.clone()).collect(),
                    boolean: false,
                }
            }
            ast::FeatureBody::Complex { value, .. } => {
                if let Some(v) = value
                    && let Some(p) = f.params.iter().find(|p| p.var.name == v.name)
                {
                    diags.push(first_declared(
                        Diagnostic::error(
                            K::Duplicate,
                            v.span,
                            format!("value variable `?{}` is also a parameter", v.name),
                        )
                        .with_help("give the value variable its own name, e.g. `?v`"),
                        p.var.span,
                    ));
                }
                SigKind::Complex {
                    value_param: value.as_ref().map(|v| v.name.clone()),
                }
            }
        };
        Sig {
            name: f.name.text.clone(),
            params: f
                .params
                .iter()
                .map(|p| ArgKind::of_type(&p.ty.text))
                .collect(),
            kind,
            decl: Some(f.name.span),
        }
    }

    /// Resolves the `by` template of a simple feature.
    fn simple_by(
        f: &ast::FeatureDecl,
        by: &ast::Call,
        ids: &HashMap<String, usize>,
        templates: &[&ast::TemplateDecl],
        diags: &mut Vec<Diagnostic>,
    ) -> Option<(TemplateId, Vec<model::Term>)> {
        let bound: Vec<String> = f.params.iter().map(|p| p.var.name.clone()).collect();
        let args = call_args(&by.args, &bound, diags);
        let Some(&tid) = ids.get(&by.name.text) else {
            let mut d = Diagnostic::error(
                K::UnknownTemplate,
                by.name.span,
                format!("unknown template `{}`", by.name.text),
            );
            if let Some(help) = suggest(&by.name.text, ids.keys().map(String::as_str), "template") {
                d = d.with_help(help);
            }
            diags.push(d);
            return None;
        };
        let t = templates[tid];
        if t.params.len() != by.args.len() {
            diags.push(
                Diagnostic::error(
                    K::WrongArity,
                    by.name.span,
                    format!(
                        "template `{}` takes {}, given {}",
                        t.name.text,
                        count(t.params.len(), "argument"),
                        by.args.len()
                    ),
                )
                .with_label(t.name.span, "declared here"),
            );
            return None;
        }
        Some((TemplateId(tid as u32), args?))
    }
}

/// A feature body, resolved.
enum Kind {
    Simple((TemplateId, Vec<model::Term>)),
    Complex(model::Expr),
}

/// The checked form of feature `f`, from its resolved kind and priors;
/// `None` when its priors had an error.
fn model_feature(
    f: &ast::FeatureDecl,
    kind: Kind,
    priors: Option<Vec<model::ValuePrior>>,
) -> Option<model::Feature> {
    let kind = match (kind, &f.body) {
        (Kind::Simple((template, template_args)), ast::FeatureBody::Simple { values, .. }) => {
            let (values, boolean) = match values {
                Some(vs) => (vs.iter().map(|v| v.text.clone()).collect(), false),
                None => (vec![TRUE.to_string(), FALSE.to_string()], true),
            };
            model::FeatureKind::Simple(model::SimpleFeature {
                values,
                boolean,
                template,
                template_args,
                priors: priors?,
            })
        }
        (Kind::Complex(body), ast::FeatureBody::Complex { value, .. }) => {
            model::FeatureKind::Complex(model::ComplexFeature {
                value_param: value.as_ref().map(|v| v.name.clone()),
                body,
            })
        }
        _ => return None,
    };
    Some(model::Feature {
        name: f.name.text.clone(),
        params: model_params(&f.params),
        kind,
    })
}
