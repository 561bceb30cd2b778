//! Expressions, atoms, calls and terms.

use super::lexer::{Tok, Token};
use super::{Failed, MAX_DEPTH, PResult, Parser};
use crate::ast::{Atom, Call, Expr, Junction, Name, Number, Span, Term};
use crate::diag::{Diagnostic, DiagnosticKind};

impl Parser<'_> {
    pub(super) fn term(&mut self, context: &str) -> PResult<Term> {
        let t = self.peek();
        match t.tok {
            Tok::Var => {
                self.bump();
                Ok(Term::Var(self.var_of(t)))
            }
            Tok::Ident => {
                self.bump();
                Ok(Term::Symbol(Name {
                    text: self.text(t).to_string(),
                    span: t.span,
                }))
            }
            Tok::Number(value) => {
                self.bump();
                Ok(Term::Number(Number {
                    value,
                    span: t.span,
                }))
            }
            _ => self.fail("an argument (a variable, a name or a number)", context),
        }
    }

    fn starts_term(&self) -> bool {
        matches!(self.peek().tok, Tok::Var | Tok::Ident | Tok::Number(_))
    }

    /// `'(' [term (',' term)*] ')'` after `name`; returns the terms and the
    /// closing parenthesis.
    pub(super) fn args(&mut self, name: &str) -> PResult<(Vec<Term>, Token)> {
        self.expect(Tok::LParen, "`(`", &format!(" after `{name}`"))?;
        let mut args = Vec::new();
        if self.peek().tok == Tok::RParen {
            return Ok((args, self.bump()));
        }
        loop {
            args.push(self.term(&format!(" in the arguments of `{name}`"))?);
            let ctx = format!(" after the arguments of `{name}`");
            match self.sep_or_close((Tok::Comma, Tok::RParen), "`)`", &ctx, None) {
                Ok(None) => {}
                Ok(Some(close)) => return Ok((args, close)),
                Err(Failed) => {
                    if self.starts_term()
                        && let Some(d) = self.diags.last_mut()
                    {
                        d.help = Some("separate arguments with `,`".into());
                    }
                    return Err(Failed);
                }
            }
        }
    }

    /// `IDENT '(' [term (',' term)*] ')'`
    pub(super) fn call(&mut self, what: &str, context: &str) -> PResult<Call> {
        let name = self.name(what, context)?;
        let (args, close) = self.args(&name.text)?;
        let span = Span::new(name.span.start, close.span.end);
        Ok(Call { name, args, span })
    }

    pub(super) fn expr(&mut self, depth: usize) -> PResult<Expr> {
        if depth >= MAX_DEPTH {
            let t = self.peek();
            self.diags.push(Diagnostic::error(
                DiagnosticKind::Syntax,
                t.span,
                format!("expression nested too deeply (more than {MAX_DEPTH} levels)"),
            ));
            return Err(Failed);
        }
        match self.peek().tok {
            Tok::Lt => self.atom().map(Expr::Atom),
            Tok::LParen => self.group(depth),
            _ => self.fail("an expression such as `<feature(?x)>` or `(and ...)`", ""),
        }
    }

    fn atom(&mut self) -> PResult<Atom> {
        let lt = self.bump();
        let feature = self.name("a feature name", " after `<`")?;
        let (args, _) = self.args(&feature.text)?;
        let value = if self.peek().tok == Tok::Eq {
            self.bump();
            Some(self.term(&format!(" after `<{}(...) =`", feature.text))?)
        } else {
            None
        };
        if self.peek().tok != Tok::Gt {
            let what = if value.is_some() { "`>`" } else { "`=` or `>`" };
            let ctx = match &value {
                Some(v) => format!(
                    " after the value `{}` of `{}`",
                    self.src
                        .get(term_span(v).start..term_span(v).end)
                        .unwrap_or(""),
                    feature.text
                ),
                None => format!(" after `<{}(...)`", feature.text),
            };
            return self.fail_unclosed(what, &ctx, lt.span);
        }
        let gt = self.bump();
        Ok(Atom {
            feature,
            args,
            value,
            span: Span::new(lt.span.start, gt.span.end),
        })
    }

    fn group(&mut self, depth: usize) -> PResult<Expr> {
        let open = self.bump();
        let t = self.peek();
        let op = match (t.tok, self.text(t)) {
            (Tok::Ident, "and") => Some(Junction::And),
            (Tok::Ident, "or") => Some(Junction::Or),
            _ => None,
        };
        let Some(op) = op else {
            let inner = self.expr(depth + 1)?;
            if self.peek().tok != Tok::RParen {
                let mut d = self
                    .expected("`)`", " after the expression")
                    .with_label(open.span, "opened here");
                if self.peek().tok == Tok::Comma {
                    d = d.with_help(
                        "to combine several expressions, write `(and e1, e2, ...)` or `(or e1, e2, ...)`",
                    );
                }
                self.diags.push(d);
                return Err(Failed);
            }
            let close = self.bump();
            return Ok(Expr::Group {
                op: None,
                items: vec![inner],
                span: Span::new(open.span.start, close.span.end),
            });
        };
        let op_tok = self.bump();
        let word = self.text(op_tok);
        if self.at_keyword("for") {
            self.bump();
            let var = self.var("a variable", " after `for`")?;
            self.expect_keyword("in", &format!(" after `for ?{}`", var.name))?;
            let generator = self.call(
                "a generator such as `locations(?x)`",
                &format!(" after `for ?{} in`", var.name),
            )?;
            let ctx = format!(" after the generator `{}(...)`", generator.name.text);
            self.expect(Tok::Colon, "`:`", &ctx)?;
            let body = self.expr(depth + 1)?;
            if self.peek().tok != Tok::RParen {
                let ctx = format!(" to close `({word} for ...`");
                return self.fail_unclosed("`)`", &ctx, open.span);
            }
            let close = self.bump();
            return Ok(Expr::Each {
                op,
                var,
                generator,
                body: Box::new(body),
                span: Span::new(open.span.start, close.span.end),
            });
        }
        let mut items = Vec::new();
        loop {
            items.push(self.expr(depth + 1)?);
            let ctx = format!(" in `({word} ...`");
            let pair = (Tok::Comma, Tok::RParen);
            if let Some(close) = self.sep_or_close(pair, "`,` or `)`", &ctx, Some(open.span))? {
                return Ok(Expr::Group {
                    op: Some(op),
                    items,
                    span: Span::new(open.span.start, close.span.end),
                });
            }
        }
    }
}

fn term_span(t: &Term) -> Span {
    match t {
        Term::Var(v) => v.span,
        Term::Symbol(n) => n.span,
        Term::Number(n) => n.span,
    }
}
