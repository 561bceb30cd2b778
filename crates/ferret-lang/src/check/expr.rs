//! Resolution of feature expressions (complex feature bodies and queries).
//!
//! The same resolver serves [`crate::check`] (features known from the file
//! being checked) and [`crate::Domain::resolve_query`] (features known from
//! an already checked domain): both describe their features as [`Sig`]s.

use std::collections::HashMap;

use super::sig::{ArgKind, OBJECTS, Pending, Scope, Sig, SigKind};
use super::util::{bound_list, count, list, suggest};
use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::model::{self, FeatureId, TRUE};

/// Resolves expressions against a set of features, collecting diagnostics.
pub(super) struct Resolver<'a> {
    pub sigs: &'a [Sig],
    pub by_name: &'a HashMap<String, usize>,
    pub diags: &'a mut Vec<Diagnostic>,
    /// Every feature reference made, with the span of the referencing name.
    pub refs: Vec<(usize, Span)>,
    /// Symbol values given to valued complex features.
    pub pending: Vec<Pending>,
}

impl Resolver<'_> {
    fn declared_here(&self, d: Diagnostic, feature: usize) -> Diagnostic {
        match self.sigs[feature].decl {
            Some(span) => d.with_label(span, "declared here"),
            None => d,
        }
    }

    /// Resolves a variable, symbol or number used as an argument.
    pub fn term(&mut self, t: &ast::Term, scope: &Scope) -> Option<model::Term> {
        match t {
            ast::Term::Var(v) => {
                if scope.binds(&v.name) {
                    Some(model::Term::Var(v.name.clone()))
                } else {
                    self.diags.push(unbound(v, &scope.all()));
                    None
                }
            }
            ast::Term::Symbol(s) => Some(model::Term::Symbol(s.text.clone())),
            ast::Term::Number(n) => Some(model::Term::Number(n.value)),
        }
    }

    /// Resolves an expression; `None` when it has an error (all reported).
    pub fn expr(&mut self, e: &ast::Expr, scope: &mut Scope) -> Option<model::Expr> {
        match e {
            ast::Expr::Atom(a) => self.atom(a, scope).map(model::Expr::Atom),
            ast::Expr::Group {
                op: None,
                items,
                span,
            } => {
                if items.len() == 1 {
                    self.expr(&items[0], scope)
                } else {
                    for item in items {
                        self.expr(item, scope);
                    }
                    self.diags.push(
                        Diagnostic::error(
                            K::Invalid,
                            *span,
                            format!(
                                "parentheses without `and` or `or` must hold exactly one expression, not {}",
                                items.len()
                            ),
                        )
                        .with_help("write `(and ...)` or `(or ...)`"),
                    );
                    None
                }
            }
            ast::Expr::Group {
                op: Some(op),
                items,
                span,
            } => {
                let mut out = Some(Vec::with_capacity(items.len()));
                for item in items {
                    let r = self.expr(item, scope);
                    out = out.zip(r).map(|(mut v, r)| {
                        v.push(r);
                        v
                    });
                }
                if items.is_empty() {
                    self.diags.push(Diagnostic::error(
                        K::Invalid,
                        *span,
                        format!(
                            "`({})` needs at least one sub-expression",
                            junction_word(*op)
                        ),
                    ));
                    return None;
                }
                out.map(|v| model::Expr::Junction(junction(*op), v))
            }
            ast::Expr::Each {
                op,
                var,
                generator,
                body,
                ..
            } => {
                let kind = if generator.name.text == OBJECTS {
                    ArgKind::Object
                } else {
                    ArgKind::Location
                };
                let generator = self.generator(generator, scope);
                let mut fresh = true;
                if scope.binds(&var.name) {
                    fresh = false;
                    self.diags.push(
                        Diagnostic::error(
                            K::Duplicate,
                            var.span,
                            format!("variable `?{}` is already bound here", var.name),
                        )
                        .with_help("choose a new name for the generated variable"),
                    );
                }
                // A rebinding is already reported: the body keeps the old
                // binding, so that it is not reported again as a wrong kind.
                if fresh {
                    scope.vars.push((var.name.clone(), kind));
                }
                let body = self.expr(body, scope);
                if fresh {
                    scope.vars.pop();
                }
                let (generator, body) = (generator?, body?);
                fresh.then(|| {
                    model::Expr::Each(model::Each {
                        junction: junction(*op),
                        var: var.name.clone(),
                        generator,
                        body: Box::new(body),
                    })
                })
            }
        }
    }

    fn atom(&mut self, a: &ast::Atom, scope: &Scope) -> Option<model::Atom> {
        let fid = self.by_name.get(&a.feature.text).copied();
        let mut args = Some(Vec::with_capacity(a.args.len()));
        for (i, t) in a.args.iter().enumerate() {
            let expected = fid.and_then(|f| self.sigs[f].params.get(i).copied());
            let r = self.argument(t, i, expected, a, scope);
            args = args.zip(r).map(|(mut v, r)| {
                v.push(r);
                v
            });
        }
        let Some(fid) = fid else {
            let help = suggest(
                &a.feature.text,
                self.sigs.iter().map(|s| s.name.as_str()),
                "feature",
            );
            let mut d = Diagnostic::error(
                K::UnknownFeature,
                a.feature.span,
                format!("unknown feature `{}`", a.feature.text),
            );
            if let Some(help) = help {
                d = d.with_help(help);
            }
            self.diags.push(d);
            return None;
        };
        self.refs.push((fid, a.feature.span));
        let sig = &self.sigs[fid];
        let mut ok = true;
        if sig.params.len() != a.args.len() {
            ok = false;
            let d = Diagnostic::error(
                K::WrongArity,
                a.feature.span,
                format!(
                    "feature `{}` takes {}, given {}",
                    sig.name,
                    count(sig.params.len(), "argument"),
                    a.args.len()
                ),
            );
            let d = self.declared_here(d, fid);
            self.diags.push(d);
        }
        let value = self.atom_value(a, fid, scope);
        match (ok, args, value) {
            (true, Some(args), Some(value)) => Some(model::Atom {
                feature: FeatureId(fid as u32),
                args,
                value,
            }),
            _ => None,
        }
    }

    /// Checks the value an atom asks for against the feature it names.
    fn atom_value(&mut self, a: &ast::Atom, fid: usize, scope: &Scope) -> Option<model::Term> {
        let sig = &self.sigs[fid];
        let name = sig.name.clone();
        match &a.value {
            None => match &sig.kind {
                SigKind::Simple {
                    values,
                    boolean: false,
                } if !values.iter().any(|v| v == TRUE) => {
                    let d = Diagnostic::error(
                        K::UnknownValue,
                        a.span,
                        format!("feature `{name}` is not boolean: say which value is asked for"),
                    )
                    .with_help(format!(
                        "write `<{name}(...) = VALUE>` with VALUE one of: {}",
                        list(values)
                    ));
                    let d = self.declared_here(d, fid);
                    self.diags.push(d);
                    None
                }
                SigKind::Complex {
                    value_param: Some(_),
                } => {
                    self.pending.push(Pending {
                        feature: fid,
                        value: TRUE.to_string(),
                        span: a.span,
                    });
                    Some(model::Term::Symbol(TRUE.to_string()))
                }
                _ => Some(model::Term::Symbol(TRUE.to_string())),
            },
            Some(ast::Term::Number(n)) => {
                self.diags.push(
                    Diagnostic::error(
                        K::Invalid,
                        n.span,
                        format!("number `{}` cannot be a feature value", n.value),
                    )
                    .with_help("feature values are identifiers such as `cup` or `true`"),
                );
                None
            }
            Some(ast::Term::Symbol(s)) => match &sig.kind {
                SigKind::Simple { values, boolean } => {
                    if values.contains(&s.text) {
                        Some(model::Term::Symbol(s.text.clone()))
                    } else {
                        let help = if *boolean {
                            format!("`{name}` is boolean: its values are `true` and `false`")
                        } else {
                            format!("`{name}` takes one of: {}", list(values))
                        };
                        let d = Diagnostic::error(
                            K::UnknownValue,
                            s.span,
                            format!("unknown value `{}` for feature `{name}`", s.text),
                        )
                        .with_help(help);
                        let d = self.declared_here(d, fid);
                        self.diags.push(d);
                        None
                    }
                }
                SigKind::Complex { value_param: None } => {
                    if s.text == TRUE {
                        Some(model::Term::Symbol(TRUE.to_string()))
                    } else {
                        let d = no_value_param(&name, s.span, &s.text);
                        let d = self.declared_here(d, fid);
                        self.diags.push(d);
                        None
                    }
                }
                SigKind::Complex {
                    value_param: Some(_),
                } => {
                    self.pending.push(Pending {
                        feature: fid,
                        value: s.text.clone(),
                        span: s.span,
                    });
                    Some(model::Term::Symbol(s.text.clone()))
                }
            },
            Some(ast::Term::Var(v)) => {
                if scope.value_param.as_deref() == Some(v.name.as_str()) {
                    if let SigKind::Complex { value_param: None } = sig.kind {
                        let d = no_value_param(&name, v.span, &format!("?{}", v.name));
                        let d = self.declared_here(d, fid);
                        self.diags.push(d);
                        None
                    } else {
                        Some(model::Term::Var(v.name.clone()))
                    }
                } else if scope.binds(&v.name) {
                    let help = match &scope.value_param {
                        Some(vp) => format!("only the value variable `?{vp}` can stand for a value"),
                        None => "only the value variable of a valued complex feature (`feature f(?x) = ?v := ...`) can stand for a value".to_string(),
                    };
                    self.diags.push(
                        Diagnostic::error(
                            K::Invalid,
                            v.span,
                            format!("variable `?{}` cannot stand for a value here", v.name),
                        )
                        .with_help(help),
                    );
                    None
                } else {
                    self.diags.push(unbound(v, &scope.all()));
                    None
                }
            }
        }
    }
}

fn no_value_param(name: &str, span: Span, asked: &str) -> Diagnostic {
    Diagnostic::error(
        K::Invalid,
        span,
        format!(
            "complex feature `{name}` has no value parameter, so it cannot be asked for `{asked}`"
        ),
    )
    .with_help(format!(
        "leave the value out (it means `true`), or declare `feature {name}(...) = ?v := ...`"
    ))
}

/// "variable `?y` is not bound here; bound: ?x".
pub(super) fn unbound(v: &ast::Var, bound: &[String]) -> Diagnostic {
    Diagnostic::error(
        K::UnboundVariable,
        v.span,
        format!(
            "variable `?{}` is not bound here; bound: {}",
            v.name,
            bound_list(bound)
        ),
    )
}

pub(super) fn term_span(t: &ast::Term) -> Span {
    match t {
        ast::Term::Var(v) => v.span,
        ast::Term::Symbol(s) => s.span,
        ast::Term::Number(n) => n.span,
    }
}

pub(super) fn term_text(t: &ast::Term) -> String {
    match t {
        ast::Term::Var(v) => format!("?{}", v.name),
        ast::Term::Symbol(s) => s.text.clone(),
        ast::Term::Number(n) => n.value.to_string(),
    }
}

fn junction(op: ast::Junction) -> model::Junction {
    match op {
        ast::Junction::And => model::Junction::And,
        ast::Junction::Or => model::Junction::Or,
    }
}

fn junction_word(op: ast::Junction) -> &'static str {
    match op {
        ast::Junction::And => "and",
        ast::Junction::Or => "or",
    }
}
