//! Cycles among complex features: a feature defined in terms of itself,
//! directly or through others, is refused with the cycle spelled out.

use std::collections::HashSet;

use crate::ast::Span;
use crate::diag::{Diagnostic, DiagnosticKind as K};

use super::sig::Sig;

/// Reports every cycle among complex features.
pub(super) fn cycles(sigs: &[Sig], edges: &[Vec<(usize, Span)>], diags: &mut Vec<Diagnostic>) {
    let n = edges.len();
    let mut color = vec![0u8; n];
    let mut stack = Vec::new();
    for start in 0..n {
        if color[start] == 0 {
            dfs(start, sigs, edges, &mut color, &mut stack, diags);
        }
    }

    fn dfs(
        u: usize,
        sigs: &[Sig],
        edges: &[Vec<(usize, Span)>],
        color: &mut [u8],
        stack: &mut Vec<usize>,
        diags: &mut Vec<Diagnostic>,
    ) {
        color[u] = 1;
        stack.push(u);
        let mut seen = HashSet::new();
        for &(v, _) in &edges[u] {
            if v >= edges.len() || !seen.insert(v) {
                continue;
            }
            match color[v] {
                0 => dfs(v, sigs, edges, color, stack, diags),
                1 => {
                    let pos = stack.iter().position(|&x| x == v).unwrap_or(0);
                    let mut cycle: Vec<usize> = stack[pos..].to_vec();
                    cycle.push(v);
                    let path: Vec<&str> = cycle.iter().map(|&i| sigs[i].name.as_str()).collect();
                    let mut d = Diagnostic::error(
                        K::RecursiveFeature,
                        sigs[v].decl.unwrap_or_default(),
                        format!(
                            "complex feature `{}` is defined in terms of itself: {}",
                            sigs[v].name,
                            path.join(" -> ")
                        ),
                    )
                    .with_help("a complex feature must bottom out in simple features");
                    for w in cycle.windows(2) {
                        if let Some(&(_, span)) = edges[w[0]].iter().find(|(t, _)| *t == w[1]) {
                            d = d.with_label(
                                span,
                                format!("`{}` uses `{}` here", sigs[w[0]].name, sigs[w[1]].name),
                            );
                        }
                    }
                    diags.push(d);
                }
                _ => {}
            }
        }
        stack.pop();
        color[u] = 2;
    }
}
