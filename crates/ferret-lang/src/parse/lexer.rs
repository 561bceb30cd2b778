//! The lexer: source text to tokens with byte spans.
//!
//! Lexical errors never stop lexing: a bad character is reported and
//! skipped, so the parser still sees the rest of the file.

use crate::ast::Span;
use crate::diag::{Diagnostic, DiagnosticKind};
use crate::limits::MAX_IDENTIFIER_BYTES;
use crate::render::shown_char;

/// The UTF-8 byte-order mark some editors put at the start of a file.
const BOM: char = '\u{feff}';

/// The kind of a token. Keywords are contextual, so they lex as identifiers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Tok {
    /// `[A-Za-z][A-Za-z0-9_-]*`
    Ident,
    /// `?` followed by an identifier.
    Var,
    /// `[0-9]+(.[0-9]+)?`, with its value.
    Number(f64),
    LParen,
    RParen,
    LBrace,
    RBrace,
    Lt,
    Gt,
    Comma,
    Semi,
    Colon,
    ColonEq,
    Dot,
    Eq,
    /// The end of the input; always the last token, placed right after the
    /// last real token.
    Eof,
}

/// A token and where it was written.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Token {
    pub(crate) tok: Tok,
    pub(crate) span: Span,
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic()
}

fn is_ident_continue(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_' || b == b'-'
}

/// Splits `src` into tokens, ending with [`Tok::Eof`]; lexical errors go to `diags`.
pub(crate) fn lex(src: &str, diags: &mut Vec<Diagnostic>) -> Vec<Token> {
    let bytes = src.as_bytes();
    let mut toks = Vec::new();
    // A byte-order mark at the start says only "this is UTF-8": skipped.
    let mut i = if src.starts_with(BOM) {
        BOM.len_utf8()
    } else {
        0
    };
    let push = |toks: &mut Vec<Token>, tok, start, end| {
        toks.push(Token {
            tok,
            span: Span::new(start, end),
        })
    };
    while i < bytes.len() {
        let b = bytes[i];
        let start = i;
        match b {
            b' ' | b'\t' | b'\n' | b'\r' | b'\x0c' => i += 1,
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => match src[i + 2..].find("*/") {
                Some(k) => i = i + 2 + k + 2,
                None => {
                    diags.push(
                        Diagnostic::error(
                            DiagnosticKind::Syntax,
                            Span::new(start, start + 2),
                            "unterminated block comment",
                        )
                        .with_help("close the comment with `*/`"),
                    );
                    i = bytes.len();
                }
            },
            b'?' => {
                i += 1;
                if i < bytes.len() && is_ident_start(bytes[i]) {
                    while i < bytes.len() && is_ident_continue(bytes[i]) {
                        i += 1;
                    }
                    check_length(start + 1, i, diags);
                    push(&mut toks, Tok::Var, start, i);
                } else {
                    diags.push(
                        Diagnostic::error(
                            DiagnosticKind::Syntax,
                            Span::new(start, start + 1),
                            "expected a variable name after `?`",
                        )
                        .with_help("variables are written `?name`, e.g. `?x`"),
                    );
                    // Why: a variable token (named "") spares the parser a
                    // second error at the same place.
                    push(&mut toks, Tok::Var, start, i);
                }
            }
            _ if is_ident_start(b) => {
                while i < bytes.len() && is_ident_continue(bytes[i]) {
                    i += 1;
                }
                check_length(start, i, diags);
                push(&mut toks, Tok::Ident, start, i);
            }
            _ if b.is_ascii_digit() => {
                while i < bytes.len() && bytes[i].is_ascii_digit() {
                    i += 1;
                }
                if bytes.get(i) == Some(&b'.') && bytes.get(i + 1).is_some_and(u8::is_ascii_digit) {
                    i += 1;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                let text = &src[start..i];
                match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => push(&mut toks, Tok::Number(v), start, i),
                    _ => {
                        diags.push(Diagnostic::error(
                            DiagnosticKind::Syntax,
                            Span::new(start, i),
                            format!("number `{text}` is too large"),
                        ));
                        // Why: keep a token so the parser does not report a second error here.
                        push(&mut toks, Tok::Number(0.0), start, i);
                    }
                }
            }
            b':' if bytes.get(i + 1) == Some(&b'=') => {
                i += 2;
                push(&mut toks, Tok::ColonEq, start, i);
            }
            b'(' | b')' | b'{' | b'}' | b'<' | b'>' | b',' | b';' | b':' | b'.' | b'=' => {
                let tok = match b {
                    b'(' => Tok::LParen,
                    b')' => Tok::RParen,
                    b'{' => Tok::LBrace,
                    b'}' => Tok::RBrace,
                    b'<' => Tok::Lt,
                    b'>' => Tok::Gt,
                    b',' => Tok::Comma,
                    b';' => Tok::Semi,
                    b':' => Tok::Colon,
                    b'.' => Tok::Dot,
                    _ => Tok::Eq,
                };
                i += 1;
                push(&mut toks, tok, start, i);
            }
            _ => {
                // Why: step over a whole UTF-8 character, never into the middle of one.
                let c = src[i..].chars().next().unwrap_or('\u{fffd}');
                i += c.len_utf8().max(1);
                let message = if c == BOM {
                    "unexpected byte-order mark (U+FEFF): it may only start the file".to_string()
                } else {
                    format!("unexpected character {}", shown_char(c))
                };
                diags.push(Diagnostic::error(
                    DiagnosticKind::Syntax,
                    Span::new(start, i),
                    message,
                ));
            }
        }
    }
    // Why: "found end of input" is best shown right after the last token,
    // not lines below it after trailing blank lines and comments.
    let end = toks.last().map_or(0, |t| t.span.end);
    push(&mut toks, Tok::Eof, end, end);
    toks
}

/// Refuses a name of `start..end` longer than [`MAX_IDENTIFIER_BYTES`]: the
/// checker compares a misspelled name with every known one.
fn check_length(start: usize, end: usize, diags: &mut Vec<Diagnostic>) {
    if end - start > MAX_IDENTIFIER_BYTES {
        diags.push(Diagnostic::error(
            DiagnosticKind::Limit,
            Span::new(start, end),
            format!(
                "a name of {} bytes is past the limit of {MAX_IDENTIFIER_BYTES} (MAX_IDENTIFIER_BYTES)",
                end - start
            ),
        ));
    }
}
