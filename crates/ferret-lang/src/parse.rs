//! Parsing source text into an [`crate::ast::File`].
//!
//! A hand-written lexer ([`lexer`]) and recursive-descent parser implement
//! the grammar of the domain-file language. The parser never panics; it
//! reports every syntax error it can find cheaply, resuming after an error
//! at the next item (after a `;`, a `}` closing a template, or at a token
//! that clearly starts a new item).

mod lexer;

use crate::ast::{
    Atom, Call, CostDecl, DomainDecl, Expr, FeatureBody, FeatureDecl, File, Item, Junction, Name,
    Number, Param, PriorBody, PriorCase, PriorDecl, Query, QueryDecl, Span, TemplateDecl, Term,
    Var,
};
use crate::diag::{Diagnostic, DiagnosticKind};
use lexer::{Tok, Token};

/// How deeply expressions may nest before the parser gives up (keeps the
/// recursion far from the stack limit on hostile input).
const MAX_DEPTH: usize = 64;

/// The words that start an item; any other identifier at the start of an
/// item starts a template.
const ITEM_KEYWORDS: [&str; 5] = ["domain", "feature", "prior", "cost", "query"];

/// Parses a whole domain file.
///
/// On success, every node of the tree carries its byte span in `src`. On
/// failure, returns at least one [`DiagnosticKind::Syntax`] diagnostic, in
/// source order.
///
/// ```
/// use ferret_lang::ast::Item;
///
/// let src = "domain kitchen;\n\
///            smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }\n\
///            query tea-cup = find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>).";
/// let file = ferret_lang::parse(src).unwrap();
/// assert_eq!(file.items.len(), 3);
/// assert!(matches!(file.items[1], Item::Template(_)));
///
/// let errors = ferret_lang::parse("cost approach = ;").unwrap_err();
/// assert_eq!(errors[0].message, "expected the cost (a number) after `=`, found `;`");
/// ```
pub fn parse(src: &str) -> Result<File, Vec<Diagnostic>> {
    let mut p = Parser::new(src);
    let mut items = Vec::new();
    while p.peek().tok != Tok::Eof {
        let start = p.pos;
        let template = p.peek().tok == Tok::Ident && !ITEM_KEYWORDS.contains(&p.text(p.peek()));
        match p.item() {
            Ok(item) => items.push(item),
            Err(Failed) => p.recover(start, template),
        }
    }
    p.finish(File { items })
}

/// Parses a query alone, such as `find(object(?x)):(<marked(?x)>)`; a trailing `.` is allowed.
///
/// ```
/// let q = ferret_lang::parse_query("find(object(?x)):(<marked(?x)>).").unwrap();
/// assert_eq!(q.class.text, "object");
/// assert_eq!(q.var.name, "x");
/// ```
pub fn parse_query(src: &str) -> Result<Query, Vec<Diagnostic>> {
    let mut p = Parser::new(src);
    let q = p.query();
    if q.is_ok() {
        if p.peek().tok == Tok::Dot {
            p.bump();
        }
        if p.peek().tok != Tok::Eof {
            let _ = p.fail::<()>("end of input", " after the query");
        }
    }
    match q {
        Ok(q) => p.finish(q),
        Err(Failed) => Err(p.into_diags()),
    }
}

/// Marker: an error was reported and pushed to the parser's diagnostics.
struct Failed;

type PResult<T> = Result<T, Failed>;

struct Parser<'s> {
    src: &'s str,
    toks: Vec<Token>,
    pos: usize,
    diags: Vec<Diagnostic>,
    /// How many of `diags` come from the lexer (they are first).
    lexical: usize,
}

impl<'s> Parser<'s> {
    fn new(src: &'s str) -> Parser<'s> {
        let mut diags = Vec::new();
        let toks = lexer::lex(src, &mut diags);
        Parser {
            src,
            toks,
            pos: 0,
            lexical: diags.len(),
            diags,
        }
    }

    fn into_diags(self) -> Vec<Diagnostic> {
        let (lexical, syntax) = self.diags.split_at(self.lexical);
        // Why: a syntax error right at or after a bad character is almost
        // always a consequence of it; showing both is noise.
        // The lexer reports in source order, with disjoint spans: only the
        // last lexical error starting at or before `d` can cover it.
        let follows_lexical = |d: &Diagnostic| {
            let n = lexical.partition_point(|l| l.span.start <= d.span.start);
            n > 0 && d.span.start <= lexical[n - 1].span.end
        };
        let mut diags: Vec<Diagnostic> = lexical.to_vec();
        diags.extend(syntax.iter().filter(|d| !follows_lexical(d)).cloned());
        diags.sort_by_key(|d| (d.span.start, d.span.end));
        diags
    }

    fn finish<T>(self, value: T) -> Result<T, Vec<Diagnostic>> {
        if self.diags.is_empty() {
            Ok(value)
        } else {
            Err(self.into_diags())
        }
    }

    // ---- token access -------------------------------------------------

    fn peek(&self) -> Token {
        self.peek_at(0)
    }

    fn peek_at(&self, n: usize) -> Token {
        let last = self.toks.len() - 1;
        self.toks[(self.pos + n).min(last)]
    }

    fn bump(&mut self) -> Token {
        let t = self.peek();
        if t.tok != Tok::Eof {
            self.pos += 1;
        }
        t
    }

    fn text(&self, t: Token) -> &'s str {
        self.src.get(t.span.start..t.span.end).unwrap_or("")
    }

    fn at_keyword(&self, kw: &str) -> bool {
        let t = self.peek();
        t.tok == Tok::Ident && self.text(t) == kw
    }

    /// How a token is shown in "found ..." messages.
    fn describe(&self, t: Token) -> String {
        match t.tok {
            Tok::Eof => "end of input".to_string(),
            _ => format!("`{}`", self.text(t)),
        }
    }

    // ---- errors -------------------------------------------------------

    /// Reports "expected {what}{context}, found {next token}" at the next token.
    fn fail<T>(&mut self, what: &str, context: &str) -> PResult<T> {
        let d = self.expected(what, context);
        self.diags.push(d);
        Err(Failed)
    }

    fn expected(&self, what: &str, context: &str) -> Diagnostic {
        let t = self.peek();
        Diagnostic::error(
            DiagnosticKind::Syntax,
            t.span,
            format!("expected {what}{context}, found {}", self.describe(t)),
        )
    }

    /// Like [`Parser::fail`], with a label on the delimiter left open.
    fn fail_unclosed<T>(&mut self, what: &str, context: &str, open: Span) -> PResult<T> {
        let d = self.expected(what, context).with_label(open, "opened here");
        self.diags.push(d);
        Err(Failed)
    }

    fn expect(&mut self, tok: Tok, what: &str, context: &str) -> PResult<Token> {
        if self.peek().tok == tok {
            Ok(self.bump())
        } else {
            self.fail(what, context)
        }
    }

    fn expect_keyword(&mut self, kw: &str, context: &str) -> PResult<Token> {
        if self.at_keyword(kw) {
            Ok(self.bump())
        } else {
            self.fail(&format!("`{kw}`"), context)
        }
    }

    /// Skips the rest of a broken item: up to and including the next `;`
    /// or `.` (a `}` for a template), or up to a token that starts an item.
    fn recover(&mut self, item_start: usize, template: bool) {
        if self.pos == item_start {
            self.bump();
        }
        loop {
            let t = self.peek();
            match t.tok {
                Tok::Eof => return,
                Tok::Semi | Tok::Dot if !template => {
                    self.bump();
                    return;
                }
                Tok::RBrace if template => {
                    self.bump();
                    return;
                }
                Tok::Ident if self.starts_item() => return,
                _ => {
                    self.bump();
                }
            }
        }
    }

    /// Whether the next tokens clearly start an item: a keyword followed by
    /// a name, or `name(?var :` (a template).
    fn starts_item(&self) -> bool {
        let t = self.peek();
        if t.tok != Tok::Ident {
            return false;
        }
        if ITEM_KEYWORDS.contains(&self.text(t)) {
            return self.peek_at(1).tok == Tok::Ident;
        }
        self.peek_at(1).tok == Tok::LParen
            && self.peek_at(2).tok == Tok::Var
            && self.peek_at(3).tok == Tok::Colon
    }

    // ---- leaves -------------------------------------------------------

    fn name(&mut self, what: &str, context: &str) -> PResult<Name> {
        let t = self.expect(Tok::Ident, what, context)?;
        Ok(Name {
            text: self.text(t).to_string(),
            span: t.span,
        })
    }

    fn var(&mut self, what: &str, context: &str) -> PResult<Var> {
        let t = self.expect(Tok::Var, what, context)?;
        Ok(self.var_of(t))
    }

    fn var_of(&self, t: Token) -> Var {
        Var {
            name: self.text(t).get(1..).unwrap_or("").to_string(),
            span: t.span,
        }
    }

    fn number(&mut self, what: &str, context: &str) -> PResult<Number> {
        match self.peek().tok {
            Tok::Number(value) => {
                let t = self.bump();
                Ok(Number {
                    value,
                    span: t.span,
                })
            }
            _ => self.fail(what, context),
        }
    }

    fn term(&mut self, context: &str) -> PResult<Term> {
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
    fn args(&mut self, name: &str) -> PResult<(Vec<Term>, Token)> {
        self.expect(Tok::LParen, "`(`", &format!(" after `{name}`"))?;
        let mut args = Vec::new();
        if self.peek().tok == Tok::RParen {
            return Ok((args, self.bump()));
        }
        loop {
            args.push(self.term(&format!(" in the arguments of `{name}`"))?);
            match self.peek().tok {
                Tok::Comma => {
                    self.bump();
                }
                Tok::RParen => return Ok((args, self.bump())),
                _ => {
                    let mut d = self.expected("`)`", &format!(" after the arguments of `{name}`"));
                    if self.starts_term() {
                        d = d.with_help("separate arguments with `,`");
                    }
                    self.diags.push(d);
                    return Err(Failed);
                }
            }
        }
    }

    /// `IDENT '(' [term (',' term)*] ')'`
    fn call(&mut self, what: &str, context: &str) -> PResult<Call> {
        let name = self.name(what, context)?;
        let (args, close) = self.args(&name.text)?;
        let span = Span::new(name.span.start, close.span.end);
        Ok(Call { name, args, span })
    }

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
            match self.peek().tok {
                Tok::Comma => {
                    self.bump();
                }
                Tok::RParen => {
                    self.bump();
                    return Ok(params);
                }
                _ => return self.fail("`,` or `)`", &format!(" after the parameters of {owner}")),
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
            match self.peek().tok {
                Tok::Comma => {
                    self.bump();
                }
                Tok::RParen => return Ok((vars, self.bump())),
                _ => {
                    return self.fail_unclosed(
                        "`)`",
                        &format!(" after the arguments of `{name}`"),
                        open.span,
                    );
                }
            }
        }
    }

    // ---- items --------------------------------------------------------

    fn item(&mut self) -> PResult<Item> {
        let t = self.peek();
        if t.tok != Tok::Ident {
            let d = self
                .expected("an item", "")
                .with_help("an item is `domain`, `feature`, `prior`, `cost`, `query`, or a template `name(?x : type){ robot-actions: (...) }`");
            self.diags.push(d);
            return Err(Failed);
        }
        match self.text(t) {
            "domain" => self.domain().map(Item::Domain),
            "feature" => self.feature().map(Item::Feature),
            "prior" => self.prior().map(Item::Prior),
            "cost" => self.cost().map(Item::Cost),
            "query" => self.query_decl().map(Item::Query),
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
                .with_help("an item is `domain`, `feature`, `prior`, `cost`, `query`, or a template `name(?x : type){ robot-actions: (...) }`");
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
            match self.peek().tok {
                Tok::Semi => {
                    self.bump();
                }
                Tok::RParen => {
                    self.bump();
                    break;
                }
                _ => {
                    return self.fail_unclosed(
                        "`;` or `)`",
                        &format!(" after the action `{shown}(...)`"),
                        paren.span,
                    );
                }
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
                    match self.peek().tok {
                        Tok::Comma => {
                            self.bump();
                        }
                        Tok::RBrace => {
                            self.bump();
                            break;
                        }
                        _ => {
                            return self
                                .fail("`,` or `}`", &format!(" after the values of {owner}"));
                        }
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
            Tok::Ident if self.text(t) == "given" => {
                self.bump();
                let on = self.name("the feature the prior is conditioned on", " after `given`")?;
                let (on_args, _) = self.var_args(&on.text, false)?;
                let open = self.expect(
                    Tok::LBrace,
                    "`{`",
                    &format!(" after `given {}(...)`", on.text),
                )?;
                let mut cases = Vec::new();
                loop {
                    if self.peek().tok == Tok::RBrace && !cases.is_empty() {
                        self.bump();
                        break;
                    }
                    let label =
                        self.name("a value or `otherwise`", " in the cases of the prior")?;
                    let shown = label.text.clone();
                    self.expect(Tok::Colon, "`:`", &format!(" after `{shown}`"))?;
                    let p = self.number("a probability", &format!(" after `{shown}:`"))?;
                    let span = Span::new(label.span.start, p.span.end);
                    let value = if label.text == "otherwise" {
                        None
                    } else {
                        Some(label)
                    };
                    cases.push(PriorCase { value, p, span });
                    match self.peek().tok {
                        Tok::Comma => {
                            self.bump();
                        }
                        Tok::RBrace => {
                            self.bump();
                            break;
                        }
                        _ => {
                            return self.fail_unclosed(
                                "`,` or `}`",
                                &format!(" after the case `{shown}`"),
                                open.span,
                            );
                        }
                    }
                }
                PriorBody::Given { on, on_args, cases }
            }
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
    fn query(&mut self) -> PResult<Query> {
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

    // ---- expressions --------------------------------------------------

    fn expr(&mut self, depth: usize) -> PResult<Expr> {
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
            match self.peek().tok {
                Tok::Comma => {
                    self.bump();
                }
                Tok::RParen => {
                    let close = self.bump();
                    return Ok(Expr::Group {
                        op: Some(op),
                        items,
                        span: Span::new(open.span.start, close.span.end),
                    });
                }
                _ => {
                    let ctx = format!(" in `({word} ...`");
                    return self.fail_unclosed("`,` or `)`", &ctx, open.span);
                }
            }
        }
    }
}

/// The span of an expression.
pub(crate) fn expr_span(e: &Expr) -> Span {
    match e {
        Expr::Atom(a) => a.span,
        Expr::Group { span, .. } | Expr::Each { span, .. } => *span,
    }
}

fn term_span(t: &Term) -> Span {
    match t {
        Term::Var(v) => v.span,
        Term::Symbol(n) => n.span,
        Term::Number(n) => n.span,
    }
}
