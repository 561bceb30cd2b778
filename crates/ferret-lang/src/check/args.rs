//! Arguments and generators: what the engine binds each variable of an
//! atom to (a perceived object or one of its locations), checked so that
//! the engine never receives an argument it cannot bind.

use super::expr::{Resolver, term_span, term_text, unbound};
use super::sig::{ArgKind, OBJECTS, Scope, SigKind};
use crate::ast;
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::limits::MAX_LOCATIONS;
use crate::model::{self, DEFAULT_LOCATIONS};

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

impl Resolver<'_> {
    /// Checks `locations(?x)` / `locations(?x, N)` / `objects(CLASS)` /
    /// `objects()`.
    pub(super) fn generator(
        &mut self,
        call: &ast::Call,
        scope: &Scope,
    ) -> Option<model::Generator> {
        let mut ok = true;
        if call.name.text == OBJECTS {
            return self.objects_generator(call, scope);
        }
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
                .with_help(
                    "the generators are `locations(?x)`, `locations(?x, N)`, `objects(CLASS)` and `objects()`",
                ),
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

    /// Checks `objects(CLASS)` / `objects()`: at most one argument, a class
    /// name (`object` for every class).
    fn objects_generator(&mut self, call: &ast::Call, scope: &Scope) -> Option<model::Generator> {
        if call.args.len() > 1 {
            for arg in &call.args {
                if let ast::Term::Var(_) = arg {
                    self.term(arg, scope);
                }
            }
            self.diags.push(
                Diagnostic::error(
                    K::WrongArity,
                    call.name.span,
                    format!(
                        "generator `{OBJECTS}` takes 0 or 1 arguments, given {}",
                        call.args.len()
                    ),
                )
                .with_help(
                    "write `objects(CLASS)` for the objects of one class, `objects()` for all",
                ),
            );
            return None;
        }
        match call.args.first() {
            None => Some(model::Generator::Objects { class: None }),
            Some(ast::Term::Symbol(s)) => Some(model::Generator::Objects {
                class: (s.text != "object").then(|| s.text.clone()),
            }),
            Some(other) => {
                if let ast::Term::Var(_) = other {
                    self.term(other, scope);
                }
                self.diags.push(
                    Diagnostic::error(
                        K::WrongType,
                        term_span(other),
                        format!(
                            "`{}` is not a class: `{OBJECTS}` takes the class of the objects to go through",
                            term_text(other)
                        ),
                    )
                    .with_help("write a class name, e.g. `objects(table)`, or `objects()` for every class"),
                );
                None
            }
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
    pub(super) fn argument(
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
                .with_help("use the query's object variable, e.g. `?x`, or a variable of `for ?l in locations(?x)` or `for ?y in objects(CLASS)`"),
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
}
