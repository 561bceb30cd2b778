//! Cycles among conditional priors: `prior a(?x) given b(?x) ...` and
//! `prior b(?x) given a(?x) ...` would make a feature's prior depend on
//! itself, which no network of priors can evaluate. Each cycle is refused
//! once, spelled out, with the `given` that closes each step.

use std::collections::BTreeMap;

use super::prior_entry::{Body, Entry};
use super::sig::Sig;
use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};

/// Reports every cycle of conditioning among `entries` and returns the
/// features on one.
pub(super) fn prior_cycles(
    entries: &[Entry],
    sigs: &[Sig],
    diags: &mut Vec<Diagnostic>,
) -> Vec<usize> {
    // feature -> (conditioning feature, where it is named), each edge once.
    let mut edges: BTreeMap<usize, Vec<(usize, Span)>> = BTreeMap::new();
    for e in entries {
        let (Some(Body::Given(g)), ast::PriorBody::Given { on, .. }) = (&e.body, &e.decl.body)
        else {
            continue;
        };
        for (c, src) in g.on.iter().zip(on) {
            let to = c.feature.0 as usize;
            let out = edges.entry(e.feature).or_default();
            if to != e.feature && !out.iter().any(|&(t, _)| t == to) {
                out.push((to, src.feature.span));
            }
        }
    }
    let mut color: BTreeMap<usize, u8> = BTreeMap::new();
    let mut on_cycle = Vec::new();
    let starts: Vec<usize> = edges.keys().copied().collect();
    for start in starts {
        if !color.contains_key(&start) {
            let mut stack = Vec::new();
            dfs(
                start,
                sigs,
                &edges,
                &mut color,
                &mut stack,
                &mut on_cycle,
                diags,
            );
        }
    }
    on_cycle
}

fn dfs(
    u: usize,
    sigs: &[Sig],
    edges: &BTreeMap<usize, Vec<(usize, Span)>>,
    color: &mut BTreeMap<usize, u8>,
    stack: &mut Vec<usize>,
    on_cycle: &mut Vec<usize>,
    diags: &mut Vec<Diagnostic>,
) {
    color.insert(u, 1);
    stack.push(u);
    for &(v, _) in edges.get(&u).map_or(&[][..], Vec::as_slice) {
        match color.get(&v) {
            None => dfs(v, sigs, edges, color, stack, on_cycle, diags),
            Some(1) => {
                let pos = stack.iter().position(|&x| x == v).unwrap_or(0);
                let mut cycle: Vec<usize> = stack[pos..].to_vec();
                on_cycle.extend(&cycle);
                cycle.push(v);
                let name = |i: usize| sigs.get(i).map_or("?", |s| s.name.as_str());
                let path: Vec<&str> = cycle.iter().map(|&i| name(i)).collect();
                let mut labels = Vec::new();
                for w in cycle.windows(2) {
                    if let Some(&(_, span)) = edges[&w[0]].iter().find(|(t, _)| *t == w[1]) {
                        labels.push((
                            span,
                            format!("`{}` is conditioned on `{}` here", name(w[0]), name(w[1])),
                        ));
                    }
                }
                let at = labels.first().map(|l| l.0).unwrap_or_default();
                let mut d = Diagnostic::error(
                    K::PriorCycle,
                    at,
                    format!(
                        "the prior of `{}` is conditioned on itself: {}",
                        name(v),
                        path.join(" -> ")
                    ),
                )
                .with_help("conditional priors form a network without cycles: drop one `given` of the cycle");
                for (span, text) in labels {
                    d = d.with_label(span, text);
                }
                diags.push(d);
            }
            Some(_) => {}
        }
    }
    stack.pop();
    color.insert(u, 2);
}
