//! Value parsers of the options the subcommands share, so that a bad value
//! is refused by clap with a sentence saying what is expected.

/// A seed: a whole number from 0 to `u64::MAX`. Used with
/// `allow_negative_numbers`, so that `--seed -1` reaches this parser and is
/// told what a seed is, instead of being taken for an unknown flag.
pub fn seed(text: &str) -> Result<u64, String> {
    text.parse().map_err(|_| {
        format!(
            "the seed must be a non-negative integer (0 to {}), not `{text}`",
            u64::MAX
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_whole_numbers_from_zero() {
        let max = u64::MAX.to_string();
        let over = "18446744073709551616"; // u64::MAX + 1
        for (text, want) in [
            ("0", Some(0)),
            ("2", Some(2)),
            (max.as_str(), Some(u64::MAX)),
        ] {
            assert_eq!(seed(text).ok(), want, "{text}");
        }
        for text in ["-1", "-0.5", "1.5", "", "seven", "+-1", over] {
            let e = seed(text).unwrap_err();
            assert!(e.contains("non-negative integer"), "{text}: {e}");
            assert!(e.ends_with(&format!("not `{text}`")), "{text}: {e}");
        }
    }
}
