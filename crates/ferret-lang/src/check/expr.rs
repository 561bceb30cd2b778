//! Resolution of feature expressions (complex feature bodies and queries).
//!
//! The same resolver serves [`crate::check`] (features known from the file
//! being checked) and [`crate::Domain::resolve_query`] (features known from
//! an already checked domain): both describe their features as [`Sig`]s.

use std::collections::{BTreeSet, HashMap};

use super::util::{bound_list, count, list, suggest};
use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::limits::MAX_LOCATIONS;
use crate::model::{self, DEFAULT_LOCATIONS, FeatureId, TRUE};

/// What the engine binds a variable to, from a parameter's type: a
/// `location` is an observation location, any other type an object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ArgKind {
    Object,
    Location,
}

impl ArgKind {
    /// The kind of a parameter declared with type `ty`.
    pub fn of_type(ty: &str) -> ArgKind {
        if ty == "location" {
            ArgKind::Location
        } else {
            ArgKind::Object
        }
    }

    fn word(self) -> &'static str {
        match self {
            ArgKind::Object => "an object",
            ArgKind::Location => "a location",
        }
    }
}

/// What an expression needs to know about a feature.
pub(super) struct Sig {
    pub name: String,
    /// The kind of each parameter, in order.
    pub params: Vec<ArgKind>,
    pub kind: SigKind,
    /// Where the feature's name is declared, when known.
    pub decl: Option<Span>,
}

/// Simple (with its values) or complex (with or without a value parameter).
pub(super) enum SigKind {
    Simple { values: Vec<String>, boolean: bool },
    Complex { value_param: Option<String> },
}

impl Sig {
    /// The signature of a feature of a checked domain.
    pub fn of(f: &model::Feature) -> Sig {
        let kind = match &f.kind {
            model::FeatureKind::Simple(s) => SigKind::Simple {
                values: s.values.clone(),
                boolean: s.boolean,
            },
            model::FeatureKind::Complex(c) => SigKind::Complex {
                value_param: c.value_param.clone(),
            },
        };
        Sig {
            name: f.name.clone(),
            params: f.params.iter().map(|p| ArgKind::of_type(&p.ty)).collect(),
            kind,
            decl: None,
        }
    }
}

/// The value variable of a complex feature used as an argument.
fn value_var_as_arg(v: &ast::Var) -> Diagnostic {
    Diagnostic::error(
        K::WrongType,
        v.span,
        format!(
            "`?{}` is the feature's value variable: it can only be a value (`= ?{}`), not an argument",
            v.name, v.name
        ),
    )
    .with_help("an argument is the object or a location the feature is about, e.g. `?x`")
}

/// A symbol value asked of a valued complex feature; checked once the
/// values each valued complex feature accepts are known ([`value_domains`]).
pub(super) struct Pending {
    pub feature: usize,
    pub value: String,
    pub span: Span,
}

/// The variables bound at a point of an expression.
pub(super) struct Scope {
    /// Bound variables with their kinds, in binding order (parameters, then
    /// generator variables).
    pub vars: Vec<(String, ArgKind)>,
    /// The value variable of the complex feature being defined, if any.
    pub value_param: Option<String>,
}

impl Scope {
    fn all(&self) -> Vec<String> {
        let mut all: Vec<String> = self.vars.iter().map(|(v, _)| v.clone()).collect();
        all.extend(self.value_param.iter().cloned());
        all
    }

    fn binds(&self, v: &str) -> bool {
        self.kind(v).is_some() || self.value_param.as_deref() == Some(v)
    }

    /// The kind of the innermost binding of `v`, unless it is the value variable.
    fn kind(&self, v: &str) -> Option<ArgKind> {
        self.vars
            .iter()
            .rev()
            .find(|(b, _)| b == v)
            .map(|(_, k)| *k)
    }
}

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
                    scope.vars.push((var.name.clone(), ArgKind::Location));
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

    /// Checks `locations(?x)` / `locations(?x, N)`.
    fn generator(&mut self, call: &ast::Call, scope: &Scope) -> Option<model::Generator> {
        let mut ok = true;
        if call.name.text != "locations" {
            for arg in &call.args {
                self.term(arg, scope);
            }
            self.diags.push(
                Diagnostic::error(
                    K::UnknownGenerator,
                    call.name.span,
                    format!("unknown generator `{}`", call.name.text),
                )
                .with_help("the only generator is `locations(?x)` or `locations(?x, N)`"),
            );
            return None;
        }
        if call.args.is_empty() || call.args.len() > 2 {
            ok = false;
            self.diags.push(
                Diagnostic::error(
                    K::WrongArity,
                    call.name.span,
                    format!(
                        "generator `locations` takes 1 or 2 arguments, given {}",
                        call.args.len()
                    ),
                )
                .with_help("write `locations(?x)` or `locations(?x, N)`"),
            );
        }
        let mut around = None;
        if let Some(first) = call.args.first() {
            match first {
                ast::Term::Var(v) => match scope.kind(&v.name) {
                    Some(ArgKind::Object) => around = Some(v.name.clone()),
                    Some(ArgKind::Location) => self.diags.push(
                        Diagnostic::error(
                            K::WrongType,
                            v.span,
                            format!(
                                "`?{}` is a location: locations are generated around an object",
                                v.name
                            ),
                        )
                        .with_help("write the object's variable, e.g. `locations(?x)`"),
                    ),
                    None if scope.binds(&v.name) => self.diags.push(value_var_as_arg(v)),
                    None => self.diags.push(unbound(v, &scope.all())),
                },
                other => {
                    self.diags.push(Diagnostic::error(
                        K::Invalid,
                        term_span(other),
                        "the first argument of `locations` must be the variable of the object to look around",
                    ));
                }
            }
        }
        let mut count = DEFAULT_LOCATIONS;
        if let Some(second) = call.args.get(1) {
            match second {
                ast::Term::Number(n)
                    if n.value >= 1.0
                        && n.value.fract() == 0.0
                        && n.value > f64::from(MAX_LOCATIONS) =>
                {
                    ok = false;
                    self.diags.push(
                        Diagnostic::error(
                            K::Limit,
                            n.span,
                            format!(
                                "{} locations per object is past the limit of {MAX_LOCATIONS} (MAX_LOCATIONS)",
                                n.value
                            ),
                        )
                        .with_help("every location of every perceived object is placed and may be visited: use a few"),
                    );
                }
                ast::Term::Number(n) if n.value >= 1.0 && n.value.fract() == 0.0 => {
                    count = n.value as u32;
                }
                other => {
                    ok = false;
                    self.diags.push(
                        Diagnostic::error(
                            K::Invalid,
                            term_span(other),
                            format!(
                                "the number of locations must be a positive integer, given {}",
                                term_text(other)
                            ),
                        )
                        .with_help(format!(
                            "leave it out for the default of {DEFAULT_LOCATIONS}"
                        )),
                    );
                }
            }
        }
        for extra in call.args.iter().skip(2) {
            self.term(extra, scope);
        }
        match (ok, around) {
            (true, Some(around)) => Some(model::Generator::Locations { around, count }),
            _ => None,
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

    /// Resolves argument `position` of atom `a`, which the engine binds to
    /// `expected` (an object or a location; `None` when the feature is
    /// unknown or takes fewer arguments). The engine instantiates an atom by
    /// binding its arguments to perceived objects and their locations: the
    /// first is the object the feature is about and must be a bound
    /// variable; a symbol names an object only as a later object argument
    /// of a simple feature (`<near(?x, table-1)>`), where the engine looks
    /// the object up by name when the check is made.
    fn argument(
        &mut self,
        t: &ast::Term,
        position: usize,
        expected: Option<ArgKind>,
        a: &ast::Atom,
        scope: &Scope,
    ) -> Option<model::Term> {
        let simple = self
            .by_name
            .get(&a.feature.text)
            .is_some_and(|&f| matches!(self.sigs[f].kind, SigKind::Simple { .. }));
        let ast::Term::Var(v) = t else {
            let why = match (t, expected) {
                (ast::Term::Symbol(s), Some(ArgKind::Object)) if position > 0 && simple => {
                    return Some(model::Term::Symbol(s.text.clone()));
                }
                (ast::Term::Number(_), _) => "objects and locations are named, not numbered",
                (_, Some(ArgKind::Location)) => {
                    "a location is one generated around an object, bound by `for ?l in locations(?x)`"
                }
                _ if position == 0 => {
                    "the first argument is the object the feature is about, bound by the query"
                }
                _ => "a complex feature's arguments are bound to perceived objects",
            };
            self.diags.push(
                Diagnostic::error(
                    K::WrongType,
                    term_span(t),
                    format!(
                        "`{}` is a constant where `{}` needs a variable: {why}",
                        term_text(t),
                        a.feature.text
                    ),
                )
                .with_help("use the query's object variable, e.g. `?x`, or a variable of `for ?l in locations(?x)`"),
            );
            return None;
        };
        let Some(kind) = scope.kind(&v.name) else {
            if scope.binds(&v.name) {
                self.diags.push(value_var_as_arg(v));
            } else {
                self.diags.push(unbound(v, &scope.all()));
            }
            return None;
        };
        match expected {
            Some(want) if want != kind => {
                self.diags.push(
                    Diagnostic::error(
                        K::WrongType,
                        v.span,
                        format!(
                            "`?{}` is {}, but `{}` expects {} here",
                            v.name,
                            kind.word(),
                            a.feature.text,
                            want.word()
                        ),
                    )
                    .with_help(match want {
                        ArgKind::Object => "pass the object's variable, e.g. `?x`",
                        ArgKind::Location => {
                            "pass a location: `(or for ?l in locations(?x) : ...)` binds `?l`"
                        }
                    }),
                );
                None
            }
            _ => Some(model::Term::Var(v.name.clone())),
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

fn term_text(t: &ast::Term) -> String {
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

/// The values each valued complex feature can be asked for: the values
/// accepted by every feature its value variable is passed to, or `None` when
/// unconstrained (and for simple or boolean complex features).
pub(super) fn value_domains(
    sigs: &[Sig],
    bodies: &[Option<&model::Expr>],
) -> Vec<Option<BTreeSet<String>>> {
    let mut memo: Vec<Option<Option<BTreeSet<String>>>> = (0..sigs.len()).map(|_| None).collect();
    let mut visiting = vec![false; sigs.len()];
    for i in 0..sigs.len() {
        domain_of(i, sigs, bodies, &mut memo, &mut visiting);
    }
    memo.into_iter().map(Option::flatten).collect()
}

fn domain_of(
    i: usize,
    sigs: &[Sig],
    bodies: &[Option<&model::Expr>],
    memo: &mut Vec<Option<Option<BTreeSet<String>>>>,
    visiting: &mut Vec<bool>,
) -> Option<BTreeSet<String>> {
    if let Some(done) = &memo[i] {
        return done.clone();
    }
    if visiting[i] {
        return None;
    }
    let SigKind::Complex {
        value_param: Some(vp),
    } = &sigs[i].kind
    else {
        memo[i] = Some(None);
        return None;
    };
    let Some(body) = bodies.get(i).copied().flatten() else {
        memo[i] = Some(None);
        return None;
    };
    visiting[i] = true;
    let mut targets = Vec::new();
    value_targets(body, vp, &mut targets);
    let mut dom: Option<BTreeSet<String>> = None;
    for t in targets {
        let Some(sig) = sigs.get(t) else { continue };
        let d = match &sig.kind {
            SigKind::Simple { values, .. } => Some(values.iter().cloned().collect()),
            SigKind::Complex { .. } => domain_of(t, sigs, bodies, memo, visiting),
        };
        if let Some(d) = d {
            dom = Some(match dom {
                None => d,
                Some(prev) => prev.intersection(&d).cloned().collect(),
            });
        }
    }
    visiting[i] = false;
    memo[i] = Some(dom.clone());
    dom
}

/// The features whose atoms ask for the value variable `vp`.
fn value_targets(e: &model::Expr, vp: &str, out: &mut Vec<usize>) {
    match e {
        model::Expr::Atom(a) => {
            if matches!(&a.value, model::Term::Var(v) if v == vp) {
                out.push(a.feature.0 as usize);
            }
        }
        model::Expr::Junction(_, items) => {
            for item in items {
                value_targets(item, vp, out);
            }
        }
        model::Expr::Each(each) => value_targets(&each.body, vp, out),
    }
}

/// Reports the pending values that their valued complex feature cannot take.
pub(super) fn check_pending(
    pending: &[Pending],
    sigs: &[Sig],
    domains: &[Option<BTreeSet<String>>],
    diags: &mut Vec<Diagnostic>,
) {
    for p in pending {
        let Some(Some(dom)) = domains.get(p.feature) else {
            continue;
        };
        if dom.contains(&p.value) {
            continue;
        }
        let name = &sigs[p.feature].name;
        let help = if dom.is_empty() {
            format!("no value is accepted by every feature `{name}` passes its value to")
        } else {
            format!(
                "`{name}` passes its value on to features that take one of: {}",
                dom.iter().cloned().collect::<Vec<_>>().join(", ")
            )
        };
        let mut d = Diagnostic::error(
            K::UnknownValue,
            p.span,
            format!("unknown value `{}` for feature `{name}`", p.value),
        )
        .with_help(help);
        if let Some(decl) = sigs[p.feature].decl {
            d = d.with_label(decl, "declared here");
        }
        diags.push(d);
    }
}

/// Whether `body` asks some atom for the value variable `v`.
pub(super) fn uses_value(body: &model::Expr, v: &str) -> bool {
    match body {
        model::Expr::Atom(a) => matches!(&a.value, model::Term::Var(x) if x == v),
        model::Expr::Junction(_, items) => items.iter().any(|i| uses_value(i, v)),
        model::Expr::Each(each) => uses_value(&each.body, v),
    }
}
