//! Every example in docs/language.md is checked: ```fer blocks are accepted
//! without any diagnostic, ```fer-error blocks are rejected (with the error
//! code named on their first line, `// error: <code>`).

use ferret_lang::{Diagnostic, check, parse};

const DOC: &str = include_str!("../../../docs/language.md");

/// A fenced block: its info string, its body and the line it starts on.
struct Block {
    info: String,
    body: String,
    line: usize,
}

fn blocks(doc: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut current: Option<Block> = None;
    for (i, line) in doc.lines().enumerate() {
        let trimmed = line.trim_start();
        match &mut current {
            None => {
                if let Some(info) = trimmed.strip_prefix("```") {
                    current = Some(Block {
                        info: info.trim().to_string(),
                        body: String::new(),
                        line: i + 1,
                    });
                }
            }
            Some(b) => {
                if trimmed.starts_with("```") {
                    out.push(current.take().unwrap());
                } else {
                    b.body.push_str(line);
                    b.body.push('\n');
                }
            }
        }
    }
    assert!(current.is_none(), "unterminated code block");
    out
}

fn describe(src: &str, diags: &[Diagnostic]) -> String {
    diags
        .iter()
        .map(|d| d.render("language.md", src))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn fer_blocks_check_clean() {
    let fer: Vec<Block> = blocks(DOC)
        .into_iter()
        .filter(|b| b.info == "fer")
        .collect();
    assert!(fer.len() >= 8, "only {} fer blocks", fer.len());
    for b in &fer {
        let file = parse(&b.body).unwrap_or_else(|d| {
            panic!(
                "block at line {} does not parse:\n{}",
                b.line,
                describe(&b.body, &d)
            )
        });
        let (domain, diags) = check(&file);
        assert!(
            diags.is_empty(),
            "block at line {} has diagnostics:\n{}",
            b.line,
            describe(&b.body, &diags)
        );
        assert!(domain.is_some());
    }
}

#[test]
fn fer_error_blocks_are_rejected_with_the_named_code() {
    let bad: Vec<Block> = blocks(DOC)
        .into_iter()
        .filter(|b| b.info == "fer-error")
        .collect();
    assert!(bad.len() >= 4, "only {} fer-error blocks", bad.len());
    for b in &bad {
        let errors: Vec<Diagnostic> = match parse(&b.body) {
            Err(d) => d,
            Ok(file) => check(&file).1,
        }
        .into_iter()
        .filter(Diagnostic::is_error)
        .collect();
        assert!(!errors.is_empty(), "block at line {} has no error", b.line);
        let first = b.body.lines().next().unwrap_or("");
        if let Some(code) = first.trim().strip_prefix("// error:") {
            let code = code.trim();
            assert!(
                errors.iter().any(|d| d.kind.code() == code),
                "block at line {} should report `{code}`, got:\n{}",
                b.line,
                describe(&b.body, &errors)
            );
        }
    }
}

#[test]
fn every_fenced_block_is_tested_or_plain_text() {
    for b in blocks(DOC) {
        assert!(
            ["fer", "fer-error", "text"].contains(&b.info.as_str()),
            "block at line {} is marked `{}`: use fer, fer-error or text",
            b.line,
            b.info
        );
    }
}

#[test]
fn the_check_table_names_every_code() {
    for code in [
        "syntax",
        "unknown-feature",
        "unknown-template",
        "unknown-value",
        "unknown-generator",
        "wrong-arity",
        "unbound-variable",
        "probability-out-of-range",
        "uncovered-case",
        "recursive-feature",
        "prior-cycle",
        "duplicate",
        "invalid",
        "unused",
        "overlapping-bands",
        "uncovered-distance",
        "uninformative-sensor",
    ] {
        assert!(
            DOC.contains(&format!("| `{code}`")),
            "code {code} not documented"
        );
    }
}
