//! Rendering diagnostics with ariadne, and as JSON.
//!
//! Both forms clamp spans to the source text, so a diagnostic whose span
//! runs past the end of `src` (or into the middle of a UTF-8 character)
//! still renders, pointing at the nearest valid position.

use crate::ast::Span;
use crate::diag::{Diagnostic, Severity};
use ariadne::{Config, IndexType, Label, Report, ReportKind, Source};
use serde_json::json;
use std::ops::Range;

/// The 1-based line and column of byte `offset` in `src`; the column counts
/// characters, not bytes. An offset past the end is taken as the end, and an
/// offset inside a UTF-8 character as that character's start.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = floor_boundary(src, offset);
    let before = &src[..offset];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// The largest char boundary of `src` at or before `offset`.
fn floor_boundary(src: &str, offset: usize) -> usize {
    let mut i = offset.min(src.len());
    while !src.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The smallest char boundary of `src` at or after `offset` (at most its length).
fn ceil_boundary(src: &str, offset: usize) -> usize {
    let mut i = offset.min(src.len());
    while !src.is_char_boundary(i) {
        i += 1;
    }
    i
}

/// `span` made valid for `src`: inside it, on char boundaries, start <= end.
/// A span starting at the very end of a text that ends with a line break is
/// moved onto that line break, so that it shows at the end of the last line
/// (as ariadne shows it) rather than on an empty line after it.
fn clamp(src: &str, span: Span) -> Range<usize> {
    let mut start = floor_boundary(src, span.start);
    if start == src.len() && src.ends_with('\n') {
        start -= 1;
    }
    let end = ceil_boundary(src, span.end.max(start));
    start..end
}

/// Whether `c` would not show as itself on a terminal: control characters,
/// line and paragraph separators, zero-width and direction marks, the
/// byte-order mark, and white space other than a plain space.
fn invisible(c: char) -> bool {
    c.is_control()
        || (c.is_whitespace() && c != ' ')
        || matches!(c, '\u{ad}' | '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2060}'..='\u{2064}' | '\u{feff}')
}

/// `c` as a message shows it: `` `c` `` when it is visible, else its escape
/// (`'\u{200b}'`), so that an invisible character is named, not printed.
pub(crate) fn shown_char(c: char) -> String {
    if invisible(c) {
        format!("'{}'", c.escape_unicode())
    } else {
        format!("`{c}`")
    }
}

/// `text` with every invisible character escaped (`\u{7}`): a message may
/// quote the source, and a raw control character could fake a line of
/// output or hide what is wrong.
fn escaped(text: &str) -> String {
    if !text.chars().any(|c| invisible(c) && c != '\n') {
        return text.to_string();
    }
    text.chars()
        .map(|c| {
            if invisible(c) && c != '\n' {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn severity_word(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

/// A source text made ready to show many diagnostics: its lines are
/// indexed once, so each diagnostic costs the lines it shows rather than a
/// pass over the whole text (`ferret check` on a 1 MB file with 100
/// diagnostics: 0.29 s rendering each on its own, 0.06 s with one index).
///
/// ```
/// use ferret_lang::{SourceText, parse};
/// let src = "feature )(;";
/// let diags = parse(src).unwrap_err();
/// let text = SourceText::new("f.fer", src);
/// assert!(text.render(&diags[0]).starts_with("f.fer:1:9: error[syntax]: expected a feature name"));
/// assert_eq!(text.to_json(&diags[0])["column"], 9);
/// ```
pub struct SourceText<'a> {
    name: &'a str,
    text: &'a str,
    /// ariadne's index of the lines, built once.
    lines: Source<&'a str>,
    /// The byte offset at which each line starts (the first is 0).
    line_starts: Vec<usize>,
}

impl<'a> SourceText<'a> {
    /// Indexes `text`, shown under `name` in every rendering.
    pub fn new(name: &'a str, text: &'a str) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        SourceText {
            name,
            text,
            lines: Source::from(text),
            line_starts,
        }
    }

    /// As [`line_col`], by a search in the line index.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = floor_boundary(self.text, offset);
        let line = self.line_starts.partition_point(|&s| s <= offset);
        let start = self.line_starts[line - 1];
        (line, self.text[start..offset].chars().count() + 1)
    }

    /// The diagnostic for a terminal, without colour.
    ///
    /// The first line is `file:line:col: severity[code]: message`; then comes
    /// ariadne's view of the source (byte spans) with the offending line, a
    /// label on the primary span, the secondary labels and the help line.
    pub fn render(&self, d: &Diagnostic) -> String {
        let (name, src) = (self.name, self.text);
        let primary = clamp(src, d.span);
        let (line, col) = self.line_col(primary.start);
        let message = escaped(&d.message);
        let mut out = format!(
            "{name}:{line}:{col}: {}[{}]: {message}\n",
            severity_word(d.severity),
            d.kind.code(),
        );
        let kind = match d.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
        };
        let config = Config::default()
            .with_color(false)
            .with_index_type(IndexType::Byte);
        let mut report = Report::build(kind, (name, primary.clone()))
            .with_config(config)
            .with_code(d.kind.code())
            .with_message(&message)
            .with_label(Label::new((name, primary)).with_message(&message));
        for (span, note) in &d.labels {
            report = report
                .with_label(Label::new((name, clamp(src, *span))).with_message(escaped(note)));
        }
        if let Some(help) = &d.help {
            report = report.with_help(escaped(help));
        }
        let mut buf = Vec::new();
        if report.finish().write((name, &self.lines), &mut buf).is_ok() {
            let text = String::from_utf8_lossy(&buf);
            // Why: ariadne's own header repeats the message without the
            // location; our first line replaces it.
            let body = text.split_once('\n').map_or("", |(_, rest)| rest);
            out.push_str(body);
        }
        out
    }

    /// The diagnostic as JSON, as printed by `ferret check --json`:
    /// `{"file", "line", "column", "end_line", "end_column", "severity",
    /// "code", "message", "labels": [{"line", "column", "message"}], "help"}`.
    /// Lines and columns are 1-based, columns in characters; `help` is
    /// `null` when there is none.
    pub fn to_json(&self, d: &Diagnostic) -> serde_json::Value {
        let primary = clamp(self.text, d.span);
        let (line, column) = self.line_col(primary.start);
        let (end_line, end_column) = self.line_col(primary.end);
        let labels: Vec<serde_json::Value> = d
            .labels
            .iter()
            .map(|(span, note)| {
                let (line, column) = self.line_col(clamp(self.text, *span).start);
                json!({ "line": line, "column": column, "message": note })
            })
            .collect();
        json!({
            "file": self.name,
            "line": line,
            "column": column,
            "end_line": end_line,
            "end_column": end_column,
            "severity": severity_word(d.severity),
            "code": d.kind.code(),
            "message": d.message,
            "labels": labels,
            "help": d.help,
        })
    }
}

impl Diagnostic {
    /// Renders the diagnostic for a terminal, without colour, as
    /// [`SourceText::render`] does; to show several diagnostics of one
    /// text, make one [`SourceText`] and render each with it.
    pub fn render(&self, file_name: &str, src: &str) -> String {
        SourceText::new(file_name, src).render(self)
    }

    /// The diagnostic as JSON, as [`SourceText::to_json`] gives it.
    pub fn to_json(&self, file_name: &str, src: &str) -> serde_json::Value {
        SourceText::new(file_name, src).to_json(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_lines_and_characters() {
        let src = "ab\ncé☕d\n\nx";
        let cases = [
            (0, (1, 1)),
            (1, (1, 2)),
            (2, (1, 3)),
            (3, (2, 1)),
            (4, (2, 2)),
            (6, (2, 3)), // after `é` (2 bytes)
            (9, (2, 4)), // after `☕` (3 bytes)
            (7, (2, 3)), // inside `☕`: its start
            (11, (3, 1)),
            (12, (4, 1)),
            (13, (4, 2)), // the end
            (99, (4, 2)), // past the end
        ];
        for (offset, expected) in cases {
            assert_eq!(line_col(src, offset), expected, "offset {offset}");
        }
        assert_eq!(line_col("", 5), (1, 1));
    }

    /// The indexed search agrees with the scan at every offset, inside
    /// characters and past the end included.
    #[test]
    fn source_text_finds_the_same_line_and_column_as_the_scan() {
        for src in ["", "\n", "ab\ncé☕d\n\nx", "\n\né\r\n☕\n", "x\n\n"] {
            let text = SourceText::new("t.fer", src);
            for offset in 0..src.len() + 3 {
                assert_eq!(
                    text.line_col(offset),
                    line_col(src, offset),
                    "{src:?} at {offset}"
                );
            }
        }
    }

    #[test]
    fn clamp_keeps_spans_inside_the_text() {
        let s = |a, b| Span::new(a, b);
        assert_eq!(clamp("abc", s(1, 2)), 1..2);
        assert_eq!(clamp("abc", s(2, 1)), 2..2);
        assert_eq!(clamp("abc", s(7, 9)), 3..3);
        assert_eq!(clamp("abc\n", s(4, 4)), 3..4);
        assert_eq!(clamp("é", s(1, 1)), 0..2);
        assert_eq!(clamp("", s(1, 1)), 0..0);
    }
}
