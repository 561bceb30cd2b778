//! Names and ids as the terminal shows them: a scenario's ids and names are
//! any TOML string, so a newline or an escape sequence in one could fake a
//! line of narration or repaint the terminal. Every one the CLI prints goes
//! through [`shown`], which writes such characters as `\u{..}` escapes, the
//! same way the figures do ([`ferret_plot::printable`]).

use std::borrow::Cow;
use std::path::Path;

/// `text`, printable: control characters (newline, escape, …), bidirectional
/// overrides and zero-width characters are written as `\u{1b}`-style escapes.
pub fn shown(text: &str) -> Cow<'_, str> {
    ferret_plot::printable(text)
}

/// `path`, printable as [`shown`]: a file name may hold any character.
pub fn shown_path(path: &Path) -> String {
    shown(&path.display().to_string()).into_owned()
}

/// A multi-line text (a rendered diagnostic, an error), printable: as
/// [`shown`], but its line breaks and tabs are kept.
pub fn shown_lines(text: &str) -> String {
    let lines: Vec<String> = text
        .split('\n')
        .map(|line| {
            let cells: Vec<Cow<'_, str>> = line.split('\t').map(shown).collect();
            cells.join("\t")
        })
        .collect();
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_and_invisible_characters_are_escaped() {
        for (text, want) in [
            ("gb-1", "gb-1"),
            ("", ""),
            (
                "gb-1\nDecision 9: gb-2 is the answer",
                r"gb-1\u{a}Decision 9: gb-2 is the answer",
            ),
            ("\u{1b}[2J", r"\u{1b}[2J"),
            ("a\r\tb\u{7f}", r"a\u{d}\u{9}b\u{7f}"),
            ("x\u{202E}y\u{200B}", r"x\u{202e}y\u{200b}"),
            ("é ü 日本 — ok", "é ü 日本 — ok"),
            ("\u{0}", r"\u{0}"),
        ] {
            assert_eq!(shown(text), want, "{text:?}");
        }
    }

    #[test]
    fn lines_keep_their_breaks_and_tabs() {
        for (text, want) in [
            ("a\n\tb\n", "a\n\tb\n"),
            ("", ""),
            ("a\r\n\u{1b}[31mred", "a\\u{d}\n\\u{1b}[31mred"),
        ] {
            assert_eq!(shown_lines(text), want, "{text:?}");
        }
    }
}
