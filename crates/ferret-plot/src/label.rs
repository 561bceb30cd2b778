//! Text as a figure shows it. Labels come from the caller (object ids,
//! scenario names), and XML 1.0 allows control characters in no form, not
//! even as character references, so one in an SVG `<text>` makes the file
//! unreadable; in a PNG it would be a missing glyph. Each such character is
//! written as a visible `\u{1b}`-style escape instead. (`<`, `&` and quotes
//! are escaped by the SVG backend itself.)

use std::borrow::Cow;

/// Whether `c` cannot be shown as itself: a control character, a
/// bidirectional or zero-width formatting character that would silently
/// reorder or hide the text around it, or a code point XML forbids.
fn unprintable(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{200B}'..='\u{200F}'
                | '\u{202A}'..='\u{202E}'
                | '\u{2066}'..='\u{2069}'
                | '\u{FEFF}'
                | '\u{FFFE}'
                | '\u{FFFF}'
        )
}

/// `text` as the figures write it: every control character, bidirectional
/// or zero-width formatting character and XML-forbidden code point written
/// as a visible `\u{..}` escape; borrowed when there is none. Public so that
/// a terminal can show ids the way the figures do.
///
/// ```
/// assert_eq!(ferret_plot::printable("gb-1\n\u{1b}[2J"), r"gb-1\u{a}\u{1b}[2J");
/// ```
pub fn printable(text: &str) -> Cow<'_, str> {
    if !text.contains(unprintable) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if unprintable(c) {
            out += &format!("\\u{{{:x}}}", u32::from(c));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unprintable_characters_become_visible_escapes() {
        for (text, want) in [
            ("gb-1", "gb-1"),
            ("a\nb", r"a\u{a}b"),
            ("\u{1b}[31m", r"\u{1b}[31m"),
            ("\u{0}\t\r", r"\u{0}\u{9}\u{d}"),
            ("l\u{202E}r\u{FFFF}", r"l\u{202e}r\u{ffff}"),
            ("<é & 日本>", "<é & 日本>"),
        ] {
            assert_eq!(printable(text), want, "{text:?}");
        }
        assert!(matches!(printable("plain"), Cow::Borrowed(_)));
    }
}
