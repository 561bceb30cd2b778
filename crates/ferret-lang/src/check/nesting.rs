//! How deeply queries and complex features nest once expanded, against
//! [`MAX_NESTING`] (the depth the engine can instantiate), and how large
//! their trees grow, against [`MAX_TREE_NODES`] (the tree the engine builds
//! for every candidate).

use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::limits::{MAX_NESTING, MAX_TREE_NODES};
use crate::model::{self, Expr, Generator};

/// The error for `what` (e.g. "query `q`") expanding to `nodes` tree nodes.
fn too_large_error(what: &str, nodes: u64, span: Span) -> Diagnostic {
    let nodes = if nodes == u64::MAX {
        "more than 18 quintillion".to_owned()
    } else {
        nodes.to_string()
    };
    Diagnostic::error(
        K::Limit,
        span,
        format!(
            "{what} expands to {nodes} tree nodes per candidate, past the limit of {MAX_TREE_NODES} (MAX_TREE_NODES)"
        ),
    )
    .with_help("each use of a complex feature copies its definition, and a generator copies its body once per location: use each feature fewer times, or generate fewer locations")
}

/// The number of tree nodes of `e` once expanded, as the engine builds it:
/// 1 for an atom of a simple feature (a leaf); a complex feature's atom is
/// its definition's top node, so `memo` gives its body's size. Saturating,
/// so no size overflows.
fn size(e: &Expr, memo: &[Option<u64>]) -> u64 {
    match e {
        Expr::Atom(a) => memo.get(a.feature.index()).copied().flatten().unwrap_or(1),
        Expr::Junction(_, items) => items
            .iter()
            .fold(1u64, |n, i| n.saturating_add(size(i, memo))),
        Expr::Each(each) => {
            // An objects generator grows at run time, one body per object
            // perceived: counted here for one.
            let count = match &each.generator {
                Generator::Locations { count, .. } => u64::from(*count),
                Generator::Objects { .. } => 1,
            };
            size(&each.body, memo)
                .saturating_mul(count)
                .saturating_add(1)
        }
    }
}

/// The tree size of each complex feature's body, `None` for simple
/// features and those on a cycle; linear work, in dependency order.
fn feature_sizes(bodies: &[Option<&Expr>]) -> Vec<Option<u64>> {
    in_dependency_order(bodies, size)
}

/// The error for `what` (e.g. "query `q`") nesting `depth` levels.
pub(super) fn too_deep_error(what: &str, depth: u32, span: Span) -> Diagnostic {
    Diagnostic::error(
        K::Limit,
        span,
        format!(
            "{what} nests {depth} levels deep once its complex features are expanded, past the limit of {MAX_NESTING} (MAX_NESTING)"
        ),
    )
    .with_help("each `and`/`or`, generator and use of a complex feature is one level: define the feature with fewer intermediate features")
}

/// The nesting of an atom of each complex feature (1 + the nesting of its
/// body), `None` for simple features and those on a cycle. Computed in
/// dependency order, so the work is linear and the recursion never deeper
/// than one body's syntax (itself bounded by the parser).
pub(super) fn feature_nesting(bodies: &[Option<&Expr>]) -> Vec<Option<u32>> {
    in_dependency_order(bodies, |body, memo| 1 + nesting(body, memo))
}

/// `measure` of every complex feature's body, each computed after those of
/// the features it uses (their measures in the memo); `None` for simple
/// features and those on a cycle.
fn in_dependency_order<T: Copy>(
    bodies: &[Option<&Expr>],
    measure: impl Fn(&Expr, &[Option<T>]) -> T,
) -> Vec<Option<T>> {
    let n = bodies.len();
    let mut uses: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut pending = vec![0usize; n];
    for (i, body) in bodies.iter().enumerate() {
        if let Some(body) = body {
            let mut refs = Vec::new();
            complex_refs(body, bodies, &mut refs);
            refs.sort_unstable();
            refs.dedup();
            pending[i] = refs.len();
            for r in refs {
                uses[r].push(i);
            }
        }
    }
    let mut memo: Vec<Option<T>> = vec![None; n];
    let mut ready: Vec<usize> = (0..n)
        .filter(|&i| bodies[i].is_some() && pending[i] == 0)
        .collect();
    while let Some(i) = ready.pop() {
        if let Some(body) = bodies[i] {
            memo[i] = Some(measure(body, &memo));
        }
        for &u in &uses[i] {
            pending[u] -= 1;
            if pending[u] == 0 {
                ready.push(u);
            }
        }
    }
    memo
}

/// The nesting of `e`: 0 for an atom of a simple feature; `memo` gives that
/// of each complex feature's atom.
pub(super) fn nesting(e: &Expr, memo: &[Option<u32>]) -> u32 {
    match e {
        Expr::Atom(a) => memo.get(a.feature.index()).copied().flatten().unwrap_or(0),
        Expr::Junction(_, items) => 1 + items.iter().map(|i| nesting(i, memo)).max().unwrap_or(0),
        Expr::Each(each) => 1 + nesting(&each.body, memo),
    }
}

/// Whether an expression of nesting `depth` is past the limit.
pub(super) fn too_deep(depth: u32) -> bool {
    depth > MAX_NESTING
}

fn complex_refs(e: &Expr, bodies: &[Option<&Expr>], out: &mut Vec<usize>) {
    match e {
        Expr::Atom(a) => {
            if bodies.get(a.feature.index()).is_some_and(Option::is_some) {
                out.push(a.feature.index());
            }
        }
        Expr::Junction(_, items) => items.iter().for_each(|i| complex_refs(i, bodies, out)),
        Expr::Each(each) => complex_refs(&each.body, bodies, out),
    }
}

/// Reports every query, and every complex feature whose own use, nests
/// past [`crate::limits::MAX_NESTING`]; of a chain of features only the
/// first to cross the limit.
pub(super) fn report(
    features: &[&ast::FeatureDecl],
    bodies: &[Option<&model::Expr>],
    edges: &[Vec<(usize, Span)>],
    queries: &[&ast::QueryDecl],
    model_queries: &[Option<model::Query>],
    diags: &mut Vec<Diagnostic>,
) {
    let depths = feature_nesting(bodies);
    let over = |d: Option<u32>| d.is_some_and(too_deep);
    for (i, f) in features.iter().enumerate() {
        if over(depths[i]) && !edges[i].iter().any(|(t, _)| over(depths[*t])) {
            diags.push(too_deep_error(
                &format!("a use of feature `{}`", f.name.text),
                depths[i].unwrap_or_default(),
                f.name.span,
            ));
        }
    }
    let sizes = feature_sizes(bodies);
    let large = |s: Option<u64>| s.is_some_and(|s| s.saturating_add(1) > MAX_TREE_NODES);
    for (i, f) in features.iter().enumerate() {
        // Deep chains are reported as too deep, once.
        if large(sizes[i]) && !over(depths[i]) && !edges[i].iter().any(|(t, _)| large(sizes[*t])) {
            diags.push(too_large_error(
                &format!("a use of feature `{}`", f.name.text),
                sizes[i].unwrap_or_default().saturating_add(1),
                f.name.span,
            ));
        }
    }
    for (decl, q) in queries.iter().zip(model_queries) {
        if let Some(q) = q {
            let what = format!("query `{}`", decl.name.text);
            let depth = nesting(&q.body, &depths);
            if too_deep(depth) {
                diags.push(too_deep_error(&what, depth, decl.name.span));
            } else if let Some(d) = query_too_large(q, &sizes, decl.name.span) {
                diags.push(d);
            }
        }
    }
}

/// The error for query `q` when its tree, with its complex features and
/// generators expanded, is past [`MAX_TREE_NODES`].
pub(super) fn query_too_large(
    q: &model::Query,
    sizes: &[Option<u64>],
    span: Span,
) -> Option<Diagnostic> {
    // One more node: the candidate's root, above the query's body.
    let nodes = size(&q.body, sizes).saturating_add(1);
    (nodes > MAX_TREE_NODES).then(|| too_large_error(&format!("query `{}`", q.name), nodes, span))
}

/// [`query_too_large`] for a query checked on its own against a domain.
pub(super) fn query_size_error(
    q: &model::Query,
    bodies: &[Option<&Expr>],
    span: Span,
) -> Option<Diagnostic> {
    query_too_large(q, &feature_sizes(bodies), span)
}
