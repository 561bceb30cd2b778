//! The diagnostics the checks of priors share: a probability out of
//! range, an unknown feature, and the label at a feature's declaration.

use super::sig::Sig;
use super::util::suggest;
use crate::ast;
use crate::diag::{Diagnostic, DiagnosticKind as K};

/// Whether `n` is a probability; says why not.
pub(super) fn check_p(n: &ast::Number, diags: &mut Vec<Diagnostic>) -> bool {
    if (0.0..=1.0).contains(&n.value) {
        true
    } else {
        diags.push(
            Diagnostic::error(
                K::ProbabilityOutOfRange,
                n.span,
                format!("probability {} is outside [0, 1]", n.value),
            )
            .with_help("a probability is a number from 0 to 1, such as 0.25"),
        );
        false
    }
}

pub(super) fn unknown_feature(name: &ast::Name, sigs: &[Sig]) -> Diagnostic {
    let mut d = Diagnostic::error(
        K::UnknownFeature,
        name.span,
        format!("unknown feature `{}`", name.text),
    );
    if let Some(help) = suggest(&name.text, sigs.iter().map(|s| s.name.as_str()), "feature") {
        d = d.with_help(help);
    }
    d
}

pub(super) fn with_decl(d: Diagnostic, sig: &Sig) -> Diagnostic {
    match sig.decl {
        Some(span) => d.with_label(span, "declared here"),
        None => d,
    }
}
