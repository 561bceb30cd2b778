//! Items: domain, template, feature, prior, cost, target and query declarations.

use super::lexer::{Tok, Token};
use super::{Failed, PResult, Parser, expr_span};
use crate::ast::IN_SECTOR;
use crate::ast::{
    Condition, CostDecl, DomainDecl, FeatureBody, FeatureDecl, Item, Name, Param, PriorBody,
    PriorCase, PriorDecl, Query, QueryDecl, Span, TargetDecl, TargetKind, TemplateDecl, Var,
    WherePriorDecl,
};
use crate::diag::{Diagnostic, DiagnosticKind};

/// The help of an error where an item was expected.
const ITEM_HELP: &str = "an item is `domain`, `feature`, `prior`, `cost`, `query`, `sensor`, \
    `target`, or a template `name(?x : type){ robot-actions: (...) }`";

impl Parser<'_> {
    /// `'(' VAR ':' IDENT (',' VAR ':' IDENT)* ')'`
    fn params(&mut self, owner: &str) -> PResult<Vec<Param>> {
        self.expect(Tok::LParen, "`(`", &format!(" after the name of {owner}"))?;
        let mut params = Vec::new();
        loop {
            let var = self.var(
                "a parameter such as `?x : object`",
                &format!(" in the parameters of {owner}"),
            )?;
            let shown = self.src.get(var.span.start..var.span.end).unwrap_or("");
            let ctx = format!(" after the parameter `{shown}`");
            self.expect(Tok::Colon, "`:` and a type", &ctx)?;
            let ty = self.name("a type such as `object`", &format!(" after `{shown} :`"))?;
            params.push(Param { var, ty });
            let ctx = format!(" after the parameters of {owner}");
            let pair = (Tok::Comma, Tok::RParen);
            if self.sep_or_close(pair, "`,` or `)`", &ctx, None)?.is_some() {
                return Ok(params);
            }
        }
    }

    /// `'(' VAR (',' VAR)* ')'`, or `'(' ')'` when `allow_empty`.
    fn var_args(&mut self, name: &str, allow_empty: bool) -> PResult<(Vec<Var>, Token)> {
        let open = self.expect(Tok::LParen, "`(`", &format!(" after `{name}`"))?;
        let mut vars = Vec::new();
        if self.peek().tok == Tok::RParen {
            if allow_empty {
                return Ok((vars, self.bump()));
            }
            return self.fail("a variable", &format!(" in the arguments of `{name}`"));
        }
        loop {
            vars.push(self.var("a variable", &format!(" in the arguments of `{name}`"))?);
            let ctx = format!(" after the arguments of `{name}`");
            let pair = (Tok::Comma, Tok::RParen);
            if let Some(close) = self.sep_or_close(pair, "`)`", &ctx, Some(open.span))? {
                return Ok((vars, close));
            }
        }
    }

    // ---- items --------------------------------------------------------

    pub(super) fn item(&mut self) -> PResult<Item> {
        let t = self.peek();
        if t.tok != Tok::Ident {
            let d = self.expected("an item", "").with_help(ITEM_HELP);
            self.diags.push(d);
            return Err(Failed);
        }
        match self.text(t) {
            "domain" => self.domain().map(Item::Domain),
            "feature" => self.feature().map(Item::Feature),
            "prior" if self.at_where_prior() => self.where_prior().map(Item::WherePrior),
            "prior" => self.prior().map(Item::Prior),
            "cost" => self.cost().map(Item::Cost),
            "query" => self.query_decl().map(Item::Query),
            "sensor" if self.at_sensor() => self.sensor().map(Item::Sensor),
            "target" if self.at_target() => self.target().map(Item::Target),
            _ => self.template().map(Item::Template),
        }
    }

    fn domain(&mut self) -> PResult<DomainDecl> {
        let kw = self.bump();
        let name = self.name("a domain name", " after `domain`")?;
        let semi = self.expect(Tok::Semi, "`;`", &format!(" after `domain {}`", name.text))?;
        Ok(DomainDecl {
            name,
            span: Span::new(kw.span.start, semi.span.end),
        })
    }

    fn template(&mut self) -> PResult<TemplateDecl> {
        let name = self.name("a template name", "")?;
        let owner = format!("template `{}`", name.text);
        if self.peek().tok != Tok::LParen {
            let d = self
                .expected("`(`", &format!(" after the template name `{}`", name.text))
                .with_help(ITEM_HELP);
            self.diags.push(d);
            return Err(Failed);
        }
        if name.text == "find" {
            // Why: the paper writes queries bare; in a file they need a name.
            let params = self.params(&owner);
            if let Some(d) = self.diags.last_mut().filter(|_| params.is_err()) {
                d.help = Some(
                    "in a domain file, a query is written `query NAME = find(object(?x)):(...);`"
                        .to_string(),
                );
            }
            let params = params?;
            return self.template_rest(name, params, owner);
        }
        let params = self.params(&owner)?;
        self.template_rest(name, params, owner)
    }

    /// The part of a template after its parameters.
    fn template_rest(
        &mut self,
        name: Name,
        params: Vec<Param>,
        owner: String,
    ) -> PResult<TemplateDecl> {
        let open = self.expect(
            Tok::LBrace,
            "`{`",
            &format!(" after the parameters of {owner}"),
        )?;
        self.expect_keyword("robot-actions", " after `{`")?;
        self.expect(Tok::Colon, "`:`", " after `robot-actions`")?;
        let paren = self.expect(
            Tok::LParen,
            "`(` and a list of actions",
            " after `robot-actions:`",
        )?;
        let mut actions = Vec::new();
        loop {
            let action = self.call("an action such as `approach(?x)`", &format!(" in {owner}"))?;
            let shown = action.name.text.clone();
            actions.push(action);
            let ctx = format!(" after the action `{shown}(...)`");
            let pair = (Tok::Semi, Tok::RParen);
            if self
                .sep_or_close(pair, "`;` or `)`", &ctx, Some(paren.span))?
                .is_some()
            {
                break;
            }
        }
        if self.peek().tok != Tok::RBrace {
            return self.fail_unclosed("`}`", &format!(" to close {owner}"), open.span);
        }
        let close = self.bump();
        let span = Span::new(name.span.start, close.span.end);
        Ok(TemplateDecl {
            name,
            params,
            actions,
            span,
        })
    }

    fn feature(&mut self) -> PResult<FeatureDecl> {
        let kw = self.bump();
        let name = self.name("a feature name", " after `feature`")?;
        let owner = format!("feature `{}`", name.text);
        let params = self.params(&owner)?;
        let t = self.peek();
        let body = match t.tok {
            Tok::Colon => {
                self.bump();
                self.expect(Tok::LBrace, "`{` and a list of values", " after `:`")?;
                let mut values = Vec::new();
                loop {
                    values.push(self.name("a value", &format!(" in the values of {owner}"))?);
                    let ctx = format!(" after the values of {owner}");
                    let pair = (Tok::Comma, Tok::RBrace);
                    if self.sep_or_close(pair, "`,` or `}`", &ctx, None)?.is_some() {
                        break;
                    }
                }
                self.expect_keyword("by", &format!(" after the values of {owner}"))?;
                let by = self.call("an observation-action template", " after `by`")?;
                FeatureBody::Simple {
                    values: Some(values),
                    by,
                }
            }
            Tok::Ident if self.text(t) == "by" => {
                self.bump();
                let by = self.call("an observation-action template", " after `by`")?;
                FeatureBody::Simple { values: None, by }
            }
            Tok::Eq => {
                self.bump();
                let value = self.var("the value variable, such as `?v`,", " after `=`")?;
                let shown = format!(" after `= ?{}`", value.name);
                self.expect(Tok::ColonEq, "`:=`", &shown)?;
                let expr = self.expr(0)?;
                FeatureBody::Complex {
                    value: Some(value),
                    expr,
                }
            }
            Tok::ColonEq => {
                self.bump();
                let expr = self.expr(0)?;
                FeatureBody::Complex { value: None, expr }
            }
            _ => {
                return self.fail(
                    "`:`, `by`, `=` or `:=`",
                    &format!(" after the parameters of {owner}"),
                );
            }
        };
        let semi = self.expect(Tok::Semi, "`;`", &format!(" at the end of {owner}"))?;
        Ok(FeatureDecl {
            name,
            params,
            body,
            span: Span::new(kw.span.start, semi.span.end),
        })
    }

    fn prior(&mut self) -> PResult<PriorDecl> {
        let kw = self.bump();
        let feature = self.name("a feature name", " after `prior`")?;
        let (args, close) = self.var_args(&feature.text, true)?;
        let value = if self.peek().tok == Tok::Eq {
            self.bump();
            Some(self.name("a value", &format!(" after `{} =`", feature.text))?)
        } else {
            None
        };
        let t = self.peek();
        let body = match t.tok {
            Tok::Colon => {
                if args.is_empty() {
                    self.diags.push(Diagnostic::error(
                        DiagnosticKind::Syntax,
                        close.span,
                        format!(
                            "expected a variable in the arguments of `{}`, found `)`",
                            feature.text
                        ),
                    ));
                    return Err(Failed);
                }
                self.bump();
                PriorBody::Fixed(self.number("a probability", " after `:`")?)
            }
            Tok::Ident if self.text(t) == "given" => self.given()?,
            _ => {
                let what = if value.is_some() {
                    "`:` or `given`"
                } else {
                    "`=`, `:` or `given`"
                };
                return self.fail(what, &format!(" after `prior {}(...)`", feature.text));
            }
        };
        let semi = self.expect(
            Tok::Semi,
            "`;`",
            &format!(" at the end of the prior of `{}`", feature.text),
        )?;
        Ok(PriorDecl {
            feature,
            args,
            value,
            body,
            span: Span::new(kw.span.start, semi.span.end),
        })
    }

    /// `given F(?vars), ... { v: p, ..., otherwise: p }`, at `given`; with
    /// several facts a case names one value of each: `(v1, v2): p`.
    fn given(&mut self) -> PResult<PriorBody> {
        self.bump();
        let mut on = Vec::new();
        loop {
            let what = if on.is_empty() {
                " after `given`"
            } else {
                " after `,`"
            };
            let feature = self.name("the feature the prior is conditioned on", what)?;
            let (args, _) = self.var_args(&feature.text, false)?;
            on.push(Condition { feature, args });
            if self.peek().tok != Tok::Comma {
                break;
            }
            self.bump();
        }
        let shown_on: Vec<&str> = on.iter().map(|c| c.feature.text.as_str()).collect();
        let open = self.expect(
            Tok::LBrace,
            "`{`",
            &format!(" after `given {}(...)`", shown_on.join("(...), ")),
        )?;
        let mut cases = Vec::new();
        loop {
            if self.peek().tok == Tok::RBrace && !cases.is_empty() {
                self.bump();
                break;
            }
            let (values, shown, start) = if self.peek().tok == Tok::LParen {
                let lp = self.bump();
                let mut values = Vec::new();
                loop {
                    values.push(self.name("a value", " in a case's values")?);
                    let pair = (Tok::Comma, Tok::RParen);
                    if self
                        .sep_or_close(pair, "`,` or `)`", " in a case's values", Some(lp.span))?
                        .is_some()
                    {
                        break;
                    }
                }
                let shown: Vec<&str> = values.iter().map(|v| v.text.as_str()).collect();
                let shown = format!("({})", shown.join(", "));
                (Some(values), shown, lp.span.start)
            } else {
                let label = self.name("a value or `otherwise`", " in the cases of the prior")?;
                let shown = label.text.clone();
                let start = label.span.start;
                let values = (label.text != "otherwise").then(|| vec![label]);
                (values, shown, start)
            };
            self.expect(Tok::Colon, "`:`", &format!(" after `{shown}`"))?;
            let p = self.number("a probability", &format!(" after `{shown}:`"))?;
            let span = Span::new(start, p.span.end);
            cases.push(PriorCase { values, p, span });
            let ctx = format!(" after the case `{shown}`");
            let pair = (Tok::Comma, Tok::RBrace);
            if self
                .sep_or_close(pair, "`,` or `}`", &ctx, Some(open.span))?
                .is_some()
            {
                break;
            }
        }
        Ok(PriorBody::Given { on, cases })
    }

    /// Whether the next tokens start a where-prior: `prior in-sector`.
    fn at_where_prior(&self) -> bool {
        let next = self.peek_at(1);
        next.tok == Tok::Ident && self.text(next) == IN_SECTOR
    }

    /// `prior in-sector(?x, SECTOR) : P;` or `... given F(?x) { ... };`
    fn where_prior(&mut self) -> PResult<WherePriorDecl> {
        let kw = self.bump();
        let keyword = self.bump().span;
        self.expect(Tok::LParen, "`(`", &format!(" after `{IN_SECTOR}`"))?;
        let var = self.var(
            "the object variable, e.g. `?x`",
            &format!(" in `{IN_SECTOR}(?x, SECTOR)`"),
        )?;
        self.expect(
            Tok::Comma,
            "`,` and a sector",
            &format!(" after `{IN_SECTOR}(?{}`", var.name),
        )?;
        let sector = self.name(
            "a sector name, e.g. `kitchen`",
            &format!(" in `{IN_SECTOR}(?{}, SECTOR)`", var.name),
        )?;
        let ctx = format!(" after `{IN_SECTOR}(?{}, {}`", var.name, sector.text);
        self.expect(Tok::RParen, "`)`", &ctx)?;
        let t = self.peek();
        let body = match t.tok {
            Tok::Colon => {
                self.bump();
                PriorBody::Fixed(self.number("a probability", " after `:`")?)
            }
            Tok::Ident if self.text(t) == "given" => self.given()?,
            _ => {
                return self.fail(
                    "`:` or `given`",
                    &format!(" after `prior {IN_SECTOR}(...)`"),
                );
            }
        };
        let semi = self.expect(
            Tok::Semi,
            "`;`",
            &format!(
                " at the end of the prior `{IN_SECTOR}(?{}, {})`",
                var.name, sector.text
            ),
        )?;
        Ok(WherePriorDecl {
            var,
            sector,
            body,
            keyword,
            span: Span::new(kw.span.start, semi.span.end),
        })
    }

    fn cost(&mut self) -> PResult<CostDecl> {
        let kw = self.bump();
        let action = self.name("an action name", " after `cost`")?;
        self.expect(Tok::Eq, "`=`", &format!(" after `cost {}`", action.text))?;
        let cost = self.number("the cost (a number)", " after `=`")?;
        let semi = self.expect(
            Tok::Semi,
            "`;`",
            &format!(" at the end of the cost of `{}`", action.text),
        )?;
        Ok(CostDecl {
            action,
            cost,
            span: Span::new(kw.span.start, semi.span.end),
        })
    }

    /// Whether the next tokens start a target item: `target` not followed
    /// by `(` (a template may still be called `target`:
    /// `target(?x : object){...}`).
    pub(super) fn at_target(&self) -> bool {
        self.at_keyword("target") && self.peek_at(1).tok != Tok::LParen
    }

    /// `'target' ('unique' | 'independent') ';'`
    fn target(&mut self) -> PResult<TargetDecl> {
        let kw = self.bump();
        let t = self.peek();
        let kind = match (t.tok, self.text(t)) {
            (Tok::Ident, "unique") => TargetKind::Unique,
            (Tok::Ident, "independent") => TargetKind::Independent,
            _ => {
                let d = self
                    .expected("`unique` or `independent`", " after `target`")
                    .with_help(
                        "`target unique;` says exactly one object in the world matches; \
                         `target independent;` (the default) looks for any object that matches",
                    );
                self.diags.push(d);
                return Err(Failed);
            }
        };
        let word = self.bump();
        let semi = self.expect(
            Tok::Semi,
            "`;`",
            &format!(" after `target {}`", kind.word()),
        )?;
        Ok(TargetDecl {
            kind,
            kind_span: word.span,
            span: Span::new(kw.span.start, semi.span.end),
        })
    }

    fn query_decl(&mut self) -> PResult<QueryDecl> {
        let kw = self.bump();
        let name = self.name("a query name", " after `query`")?;
        self.expect(Tok::Eq, "`=`", &format!(" after `query {}`", name.text))?;
        let query = self.query()?;
        match self.peek().tok {
            Tok::Semi | Tok::Dot => {
                let end = self.bump();
                Ok(QueryDecl {
                    name,
                    query,
                    span: Span::new(kw.span.start, end.span.end),
                })
            }
            _ => {
                let ctx = format!(" at the end of query `{}`", name.text);
                self.fail("`;` or `.`", &ctx)
            }
        }
    }

    /// `'find' '(' IDENT '(' VAR ')' ')' ':' expr`
    pub(super) fn query(&mut self) -> PResult<Query> {
        let find = self.expect_keyword("find", " at the start of a query")?;
        let open = self.expect(Tok::LParen, "`(`", " after `find`")?;
        let class = self.name("a class such as `object`", " after `find(`")?;
        let shown = class.text.clone();
        self.expect(Tok::LParen, "`(`", &format!(" after the class `{shown}`"))?;
        let var = self.var(
            "the variable naming the object sought",
            &format!(" after `{shown}(`"),
        )?;
        let ctx = format!(" after `{shown}(?{}`", var.name);
        self.expect(Tok::RParen, "`)`", &ctx)?;
        if self.peek().tok != Tok::RParen {
            let ctx = format!(" after `find({shown}(?{})`", var.name);
            return self.fail_unclosed("`)`", &ctx, open.span);
        }
        self.bump();
        let ctx = format!(" after `find({shown}(?{}))`", var.name);
        self.expect(Tok::Colon, "`:` and a description", &ctx)?;
        let body = self.expr(0)?;
        let span = Span::new(find.span.start, expr_span(&body).end);
        Ok(Query {
            class,
            var,
            body,
            span,
        })
    }
}
