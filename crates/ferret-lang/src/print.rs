//! Printing an [`crate::ast::File`] back to source text.
//!
//! The output is canonical: one item per line, single spaces around `:`,
//! `=` and `:=`, `, ` between list elements, and templates in the paper's
//! form `name(?x : type){ robot-actions: (a(?x);b(?x)) }`. Numbers use
//! Rust's `{}` formatting of `f64`, which parses back to the same value.
//!
//! Printing a tree that [`crate::parse`] could have produced gives text that
//! parses back to an equal tree (spans aside). Trees that break the
//! invariants documented in [`crate::ast`] (an empty junction, plain
//! parentheses around several items, a name that is not an identifier, a
//! negative number, a case value spelled `otherwise`, a distance band
//! without bounds, a feature prior on a feature named `in-sector`, which
//! reads back as a where-prior) are printed as well as
//! possible but cannot round-trip.

use crate::ast::{
    Atom, BandDecl, Call, Expr, FeatureBody, File, IN_SECTOR, Item, Junction, Param, PriorBody,
    Query, RatesDecl, SensorBody, SensorDecl, Term, Var,
};
use std::fmt::Write;

/// Prints a file so that `parse(&print(&file)) == Ok(file)`.
///
/// ```
/// let src = "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }\n\
///            feature   shape(?x:object):{cup,box} by look-at(?x) ;";
/// let file = ferret_lang::parse(src).unwrap();
/// let text = ferret_lang::print(&file);
/// assert_eq!(
///     text,
///     "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }\n\
///      feature shape(?x : object) : {cup, box} by look-at(?x);\n"
/// );
/// assert_eq!(ferret_lang::parse(&text), Ok(file));
/// ```
pub fn print(file: &File) -> String {
    let mut out = String::new();
    for item in &file.items {
        print_item(&mut out, item);
        out.push('\n');
    }
    out
}

/// Prints a query in the paper's form, e.g. `find(object(?x)):(<marked(?x)>)`,
/// without a terminator; [`crate::parse_query`] reads it back.
pub fn print_query(q: &Query) -> String {
    let mut out = String::new();
    write_query(&mut out, q);
    out
}

/// Prints a feature expression, e.g. `(and <shape(?x) = cup>, <contains(?x) = tea>)`.
pub fn print_expr(e: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, e);
    out
}

fn print_item(out: &mut String, item: &Item) {
    match item {
        Item::Domain(d) => {
            let _ = write!(out, "domain {};", d.name.text);
        }
        Item::Template(t) => {
            let _ = write!(out, "{}(", t.name.text);
            write_params(out, &t.params);
            out.push_str("){ robot-actions: (");
            for (i, a) in t.actions.iter().enumerate() {
                if i > 0 {
                    out.push(';');
                }
                write_call(out, a);
            }
            out.push_str(") }");
        }
        Item::Feature(f) => {
            let _ = write!(out, "feature {}(", f.name.text);
            write_params(out, &f.params);
            out.push(')');
            match &f.body {
                FeatureBody::Simple { values, by } => {
                    if let Some(values) = values {
                        out.push_str(" : {");
                        for (i, v) in values.iter().enumerate() {
                            if i > 0 {
                                out.push_str(", ");
                            }
                            out.push_str(&v.text);
                        }
                        out.push('}');
                    }
                    out.push_str(" by ");
                    write_call(out, by);
                }
                FeatureBody::Complex { value, expr } => {
                    if let Some(v) = value {
                        out.push_str(" = ");
                        write_var(out, v);
                    }
                    out.push_str(" := ");
                    out.push_str(&print_expr(expr));
                }
            }
            out.push(';');
        }
        Item::Prior(p) => {
            let _ = write!(out, "prior {}", p.feature.text);
            write_vars(out, &p.args);
            if let Some(v) = &p.value {
                let _ = write!(out, " = {}", v.text);
            }
            write_prior_body(out, &p.body);
            out.push(';');
        }
        Item::WherePrior(w) => {
            let _ = write!(out, "prior {IN_SECTOR}(?{}, {})", w.var.name, w.sector.text);
            write_prior_body(out, &w.body);
            out.push(';');
        }
        Item::Cost(c) => {
            let _ = write!(out, "cost {} = {};", c.action.text, c.cost.value);
        }
        Item::Query(q) => {
            let _ = write!(out, "query {} = ", q.name.text);
            out.push_str(&print_query(&q.query));
            out.push(';');
        }
        Item::Sensor(s) => write_sensor(out, s),
        Item::Target(t) => {
            let _ = write!(out, "target {};", t.kind.word());
        }
    }
}

fn write_sensor(out: &mut String, s: &SensorDecl) {
    let _ = write!(out, "sensor {} ", s.template.text);
    match &s.body {
        SensorBody::Fixed(r) => write_rates(out, r),
        SensorBody::Bands(cases) => {
            out.push_str("{ ");
            for (i, c) in cases.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                match &c.band {
                    Some(b) => {
                        out.push_str("when ");
                        write_band(out, b);
                        out.push(' ');
                    }
                    None => out.push_str("otherwise "),
                }
                write_rates(out, &c.rates);
            }
            out.push_str(" }");
        }
    }
    out.push(';');
}

fn write_band(out: &mut String, b: &BandDecl) {
    let le = |inclusive: bool| if inclusive { "<=" } else { "<" };
    match (&b.lower, &b.upper) {
        (Some(l), Some(u)) => {
            let _ = write!(
                out,
                "{} {} distance {} {}",
                l.metres.value,
                le(l.inclusive),
                le(u.inclusive),
                u.metres.value
            );
        }
        (None, Some(u)) => {
            let _ = write!(out, "distance {} {}", le(u.inclusive), u.metres.value);
        }
        (Some(l), None) => {
            let ge = if l.inclusive { ">=" } else { ">" };
            let _ = write!(out, "distance {ge} {}", l.metres.value);
        }
        // Why: not a tree the parser produces; print something readable.
        (None, None) => out.push_str("distance >= 0"),
    }
}

fn write_rates(out: &mut String, r: &RatesDecl) {
    let _ = write!(out, "{{ tpr: {}, fpr: {}", r.tpr.value, r.fpr.value);
    if let Some(u) = &r.undecided {
        let _ = write!(out, ", undecided: {}", u.value);
    }
    out.push_str(" }");
}

fn write_params(out: &mut String, params: &[Param]) {
    for (i, p) in params.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        write_var(out, &p.var);
        let _ = write!(out, " : {}", p.ty.text);
    }
}

fn write_vars(out: &mut String, vars: &[Var]) {
    out.push('(');
    for (i, v) in vars.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        write_var(out, v);
    }
    out.push(')');
}

fn write_var(out: &mut String, v: &Var) {
    out.push('?');
    out.push_str(&v.name);
}

fn write_term(out: &mut String, t: &Term) {
    match t {
        Term::Var(v) => write_var(out, v),
        Term::Symbol(n) => out.push_str(&n.text),
        Term::Number(n) => {
            let _ = write!(out, "{}", n.value);
        }
    }
}

fn write_args(out: &mut String, args: &[Term]) {
    out.push('(');
    for (i, t) in args.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        write_term(out, t);
    }
    out.push(')');
}

fn write_call(out: &mut String, c: &Call) {
    out.push_str(&c.name.text);
    write_args(out, &c.args);
}

fn write_query(out: &mut String, q: &Query) {
    let _ = write!(out, "find({}(", q.class.text);
    write_var(out, &q.var);
    out.push_str(")):");
    write_expr(out, &q.body);
}

fn junction(op: Junction) -> &'static str {
    match op {
        Junction::And => "and",
        Junction::Or => "or",
    }
}

fn write_atom(out: &mut String, a: &Atom) {
    let _ = write!(out, "<{}", a.feature.text);
    write_args(out, &a.args);
    if let Some(v) = &a.value {
        out.push_str(" = ");
        write_term(out, v);
    }
    out.push('>');
}

fn write_expr(out: &mut String, e: &Expr) {
    match e {
        Expr::Atom(a) => write_atom(out, a),
        Expr::Group { op, items, .. } => {
            out.push('(');
            if let Some(op) = op {
                out.push_str(junction(*op));
                out.push(' ');
            }
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_expr(out, item);
            }
            out.push(')');
        }
        Expr::Each {
            op,
            var,
            generator,
            body,
            ..
        } => {
            let _ = write!(out, "({} for ", junction(*op));
            write_var(out, var);
            out.push_str(" in ");
            write_call(out, generator);
            out.push_str(" : ");
            write_expr(out, body);
            out.push(')');
        }
    }
}

/// ` : P` or ` given F(?vars), ... { v: p, (v1, v2): p, ... }`: the right-hand side of a prior.
fn write_prior_body(out: &mut String, body: &PriorBody) {
    match body {
        PriorBody::Fixed(n) => {
            let _ = write!(out, " : {}", n.value);
        }
        PriorBody::Given { on, cases } => {
            out.push_str(" given ");
            for (i, c) in on.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                out.push_str(&c.feature.text);
                write_vars(out, &c.args);
            }
            out.push_str(" { ");
            for (i, c) in cases.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                let values: Vec<&str> =
                    c.values.iter().flatten().map(|v| v.text.as_str()).collect();
                let label = match values.as_slice() {
                    [] => "otherwise".to_owned(),
                    [one] if on.len() == 1 => (*one).to_owned(),
                    many => format!("({})", many.join(", ")),
                };
                let _ = write!(out, "{label}: {}", c.p.value);
            }
            out.push_str(" }");
        }
    }
}
