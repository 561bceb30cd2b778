//! Sensor declarations: `sensor TEMPLATE { tpr: P, fpr: P, undecided: P };`
//! and their distance bands.

use super::lexer::{Tok, Token};
use super::{Failed, PResult, Parser};
use crate::ast::{
    BandDecl, BoundDecl, Number, RatesDecl, SensorBody, SensorCase, SensorDecl, Span,
};
use crate::diag::{Diagnostic, DiagnosticKind};

/// The fields of a rates block.
const FIELDS: [&str; 3] = ["tpr", "fpr", "undecided"];

/// A comparison between a distance and a bound.
#[derive(Clone, Copy, PartialEq)]
enum Cmp {
    Lt,
    Le,
    Gt,
    Ge,
}

impl Parser<'_> {
    /// Whether the next tokens start a sensor item: `sensor NAME` (a
    /// template may still be called `sensor`: `sensor(?x : object){...}`).
    pub(super) fn at_sensor(&self) -> bool {
        self.at_keyword("sensor") && self.peek_at(1).tok == Tok::Ident
    }

    pub(super) fn sensor(&mut self) -> PResult<SensorDecl> {
        let kw = self.bump();
        let template = self.name("a template name", " after `sensor`")?;
        let owner = format!("sensor `{}`", template.text);
        let open = self.expect(
            Tok::LBrace,
            "`{`",
            &format!(" after `sensor {}`", template.text),
        )?;
        let t = self.peek();
        let body = match (t.tok, self.text(t)) {
            (Tok::Ident, "when" | "otherwise") => {
                SensorBody::Bands(self.sensor_cases(&owner, open)?)
            }
            (Tok::Ident, f) if FIELDS.contains(&f) => {
                SensorBody::Fixed(self.rates_fields(&owner, open)?)
            }
            _ => {
                let d = self
                    .expected(
                        "`tpr`, `fpr`, `undecided`, `when` or `otherwise`",
                        &format!(" in {owner}"),
                    )
                    .with_help("write the rates, e.g. `{ tpr: 0.9, fpr: 0.05, undecided: 0.1 }`");
                self.diags.push(d);
                return Err(Failed);
            }
        };
        let semi = self.expect(Tok::Semi, "`;`", &format!(" at the end of {owner}"))?;
        Ok(SensorDecl {
            template,
            body,
            span: Span::new(kw.span.start, semi.span.end),
        })
    }

    /// `case (',' case)* [','] '}'`, the opening `{` already read.
    fn sensor_cases(&mut self, owner: &str, open: Token) -> PResult<Vec<SensorCase>> {
        let mut cases = Vec::new();
        loop {
            if self.peek().tok == Tok::RBrace && !cases.is_empty() {
                self.bump();
                return Ok(cases);
            }
            let start = self.peek().span.start;
            let band = if self.at_keyword("otherwise") {
                self.bump();
                None
            } else {
                self.expect_keyword("when", &format!(" or `otherwise` in the cases of {owner}"))?;
                Some(self.band()?)
            };
            let shown = if band.is_some() {
                "the band"
            } else {
                "`otherwise`"
            };
            let inner =
                self.expect(Tok::LBrace, "`{` and the rates", &format!(" after {shown}"))?;
            let rates = self.rates_fields(owner, inner)?;
            let span = Span::new(start, rates.span.end);
            cases.push(SensorCase { band, rates, span });
            let ctx = format!(" after a case of {owner}");
            let pair = (Tok::Comma, Tok::RBrace);
            if self
                .sep_or_close(pair, "`,` or `}`", &ctx, Some(open.span))?
                .is_some()
            {
                return Ok(cases);
            }
        }
    }

    /// `<`, `<=`, `>` or `>=` (`=` right after the angle bracket).
    fn cmp(&mut self, context: &str) -> PResult<(Cmp, Span)> {
        let t = self.peek();
        let strict = match t.tok {
            Tok::Lt => Cmp::Lt,
            Tok::Gt => Cmp::Gt,
            _ => return self.fail("`<`, `<=`, `>` or `>=`", context),
        };
        self.bump();
        let next = self.peek();
        if next.tok == Tok::Eq && next.span.start == t.span.end {
            self.bump();
            let op = if strict == Cmp::Lt { Cmp::Le } else { Cmp::Ge };
            return Ok((op, Span::new(t.span.start, next.span.end)));
        }
        Ok((strict, t.span))
    }

    fn distance_keyword(&mut self, context: &str) -> PResult<Token> {
        if self.at_keyword("distance") {
            return Ok(self.bump());
        }
        let d = self.expected("`distance`", context).with_help(
            "a band is written e.g. `distance <= 0.6`, `distance > 2` or `0.6 < distance <= 2`",
        );
        self.diags.push(d);
        Err(Failed)
    }

    /// `distance CMP N` or `N (<|<=) distance [(<|<=) N]`.
    fn band(&mut self) -> PResult<BandDecl> {
        if let Tok::Number(_) = self.peek().tok {
            let lower = self.number("a distance in metres", " after `when`")?;
            let start = lower.span.start;
            let (op, op_span) = self.cmp(&format!(" after `when {}`", lower.value))?;
            if matches!(op, Cmp::Gt | Cmp::Ge) {
                return self.bad_order(op_span, "`<` or `<=`");
            }
            self.distance_keyword(" in the band")?;
            let lower = Some(BoundDecl {
                metres: lower,
                inclusive: op == Cmp::Le,
            });
            let mut end = self.toks[self.pos - 1].span.end;
            let upper = if matches!(self.peek().tok, Tok::Lt | Tok::Gt) {
                let (op, op_span) = self.cmp(" after `distance`")?;
                if matches!(op, Cmp::Gt | Cmp::Ge) {
                    return self.bad_order(op_span, "`<` or `<=`");
                }
                let n = self.number("a distance in metres", " after the comparison")?;
                end = n.span.end;
                Some(BoundDecl {
                    metres: n,
                    inclusive: op == Cmp::Le,
                })
            } else {
                None
            };
            return Ok(BandDecl {
                lower,
                upper,
                span: Span::new(start, end),
            });
        }
        let kw = self.distance_keyword(" after `when`")?;
        let (op, _) = self.cmp(" after `distance`")?;
        let n: Number = self.number("a distance in metres", " after the comparison")?;
        let span = Span::new(kw.span.start, n.span.end);
        let bound = BoundDecl {
            metres: n,
            inclusive: matches!(op, Cmp::Le | Cmp::Ge),
        };
        let (lower, upper) = match op {
            Cmp::Lt | Cmp::Le => (None, Some(bound)),
            Cmp::Gt | Cmp::Ge => (Some(bound), None),
        };
        Ok(BandDecl { lower, upper, span })
    }

    fn bad_order<T>(&mut self, at: Span, what: &str) -> PResult<T> {
        let found = self.src.get(at.start..at.end).unwrap_or("");
        self.diags.push(
            Diagnostic::error(
                DiagnosticKind::Syntax,
                at,
                format!("expected {what} in a band with two bounds, found `{found}`"),
            )
            .with_help("write the smaller distance first, e.g. `0.6 < distance <= 2`"),
        );
        Err(Failed)
    }

    /// `field ':' NUMBER (',' field ':' NUMBER)* [','] '}'`, the `{` already read.
    fn rates_fields(&mut self, owner: &str, open: Token) -> PResult<RatesDecl> {
        let mut got: [Option<(Number, Span)>; 3] = [None, None, None];
        let close = loop {
            if self.peek().tok == Tok::RBrace && got.iter().any(Option::is_some) {
                break self.bump();
            }
            let t = self.peek();
            let field = if t.tok == Tok::Ident {
                FIELDS.iter().position(|f| *f == self.text(t))
            } else {
                None
            };
            let Some(i) = field else {
                let d = self
                    .expected(
                        "`tpr`, `fpr` or `undecided`",
                        &format!(" in the rates of {owner}"),
                    )
                    .with_help(
                        "the rates are `tpr` (true-positive rate), `fpr` (false-positive rate) \
                         and `undecided` (probability of no reading)",
                    );
                self.diags.push(d);
                return Err(Failed);
            };
            let key = self.bump();
            let name = FIELDS[i];
            self.expect(Tok::Colon, "`:`", &format!(" after `{name}`"))?;
            let p = self.number("a probability", &format!(" after `{name}:`"))?;
            if let Some((_, first)) = &got[i] {
                self.diags.push(
                    Diagnostic::error(
                        DiagnosticKind::Syntax,
                        key.span,
                        format!("`{name}` is given twice in the rates of {owner}"),
                    )
                    .with_label(*first, "first given here"),
                );
                return Err(Failed);
            }
            got[i] = Some((p, key.span));
            let ctx = format!(" after `{name}: ...`");
            let pair = (Tok::Comma, Tok::RBrace);
            if let Some(close) = self.sep_or_close(pair, "`,` or `}`", &ctx, Some(open.span))? {
                break close;
            }
        };
        let span = Span::new(open.span.start, close.span.end);
        let [tpr, fpr, undecided] = got;
        for (missing, field, what) in [
            (
                tpr.is_none(),
                "tpr",
                "the probability of a positive reading when the feature holds",
            ),
            (
                fpr.is_none(),
                "fpr",
                "the probability of a positive reading when it does not",
            ),
        ] {
            if missing {
                self.diags.push(
                    Diagnostic::error(
                        DiagnosticKind::Syntax,
                        span,
                        format!("the rates of {owner} do not give `{field}`"),
                    )
                    .with_help(format!("add `{field}: P`, {what}")),
                );
                return Err(Failed);
            }
        }
        let (Some((tpr, _)), Some((fpr, _))) = (tpr, fpr) else {
            return Err(Failed);
        };
        Ok(RatesDecl {
            tpr,
            fpr,
            undecided: undecided.map(|(n, _)| n),
            span,
        })
    }
}
