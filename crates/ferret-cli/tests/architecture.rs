//! The architecture invariants that a reading of the source can hold
//! (ARCHITECTURE.md): no module of a crate imports a module that imports it,
//! the engine does no I/O and keeps no clock or global state, only the binary
//! uses `anyhow`, the engine knows nothing of who drives it, and every library
//! documents its public items.
//!
//! The module graph is read from the source text, as a reviewer reads it:
//! a file's module path comes from its place under `src/`, and an edge
//! `a -> b` is any path in `a` (a `use` or an inline path) that starts with
//! `crate::`, `super::`, `self::` or a child module's name and resolves to
//! module `b`. Names re-exported by `lib.rs` resolve to the module they come
//! from. Unit-test modules (`#[cfg(test)]` onwards) are not read.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

use crate::common;
use common::rs_files;

/// The workspace's root directory.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every library crate of the workspace (the binary crate is ferret-cli).
const LIBRARIES: [&str; 9] = [
    "ferret-lang",
    "ferret-calibrate",
    "ferret-core",
    "ferret-sim",
    "ferret-eval",
    "ferret-plot",
    "ferret-py",
    "ferret-mcap",
    "ferret-serve",
];

/// A crate's modules: module path (`engine::index`, `` for the root) to the
/// file's text, without comments and without its unit-test module.
fn modules(src: &Path) -> BTreeMap<String, String> {
    let mut files = Vec::new();
    rs_files(src, &mut files);
    files
        .into_iter()
        .map(|path| {
            let rel = path.strip_prefix(src).unwrap().with_extension("");
            let mut segs: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if matches!(
                segs.last().map(String::as_str),
                Some("mod" | "lib" | "main")
            ) {
                segs.pop();
            }
            let text = fs::read_to_string(&path).expect("a source file is readable");
            (segs.join("::"), code_of(&text))
        })
        .collect()
}

/// The text with comments, string literals and the unit-test module removed.
fn code_of(text: &str) -> String {
    let text = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => text,
    };
    stripped(text)
}

/// The text with comments and string literals removed.
fn stripped(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            '/' if chars.peek() == Some(&'*') => {
                chars.next();
                let mut prev = ' ';
                for c in chars.by_ref() {
                    if prev == '*' && c == '/' {
                        break;
                    }
                    prev = c;
                }
            }
            '"' => {
                let mut escaped = false;
                for c in chars.by_ref() {
                    if !escaped && c == '"' {
                        break;
                    }
                    escaped = !escaped && c == '\\';
                }
                out.push_str("\"\"");
            }
            // A char literal such as '{' or '"' (a lifetime has no closing quote).
            '\'' => {
                let rest: String = chars.clone().take(3).collect();
                let close = rest.char_indices().skip(1).find(|&(_, c)| c == '\'');
                match (rest.starts_with('\\'), close) {
                    (true, _) => {
                        for c in chars.by_ref() {
                            if c == '\'' {
                                break;
                            }
                        }
                    }
                    (false, Some((1, _))) => {
                        chars.next();
                        chars.next();
                    }
                    _ => out.push(c),
                }
            }
            _ => out.push(c),
        }
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Every path in `code` as its segments, `use` groups expanded
/// (`crate::{a::X, b}` gives `crate::a::X` and `crate::b`).
fn paths(code: &str) -> Vec<Vec<String>> {
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts =
            is_ident(chars[i]) && (i == 0 || !(is_ident(chars[i - 1]) || chars[i - 1] == ':'));
        if starts {
            let mut prefix = Vec::new();
            i = tree(&chars, i, &mut prefix, &mut out);
        } else {
            i += 1;
        }
    }
    out.retain(|p| p.len() > 1);
    out
}

/// Reads the use tree at `i` under `prefix`, pushing every full path; returns
/// the index after it.
fn tree(
    chars: &[char],
    mut i: usize,
    prefix: &mut Vec<String>,
    out: &mut Vec<Vec<String>>,
) -> usize {
    let depth = prefix.len();
    loop {
        let start = i;
        while i < chars.len() && is_ident(chars[i]) {
            i += 1;
        }
        if i > start {
            prefix.push(chars[start..i].iter().collect());
        }
        let sep = i + 1 < chars.len() && chars[i] == ':' && chars[i + 1] == ':';
        if !sep {
            break;
        }
        i += 2;
        if chars.get(i) == Some(&'{') {
            i += 1;
            loop {
                while chars.get(i).is_some_and(|c| c.is_whitespace() || *c == ',') {
                    i += 1;
                }
                match chars.get(i) {
                    None => break,
                    Some('}') => {
                        i += 1;
                        break;
                    }
                    Some(_) => {
                        let before = i;
                        i = tree(chars, i, prefix, out);
                        if i == before {
                            i += 1;
                        }
                    }
                }
            }
            prefix.truncate(depth);
            return i;
        }
    }
    if prefix.len() > depth {
        out.push(prefix.clone());
    }
    prefix.truncate(depth);
    i
}

/// The `pub use` statements of `code` (they hand names on: they are not
/// imports), and the code without them.
fn split_reexports(code: &str) -> (Vec<&str>, String) {
    let mut reexports = Vec::new();
    let mut rest = String::with_capacity(code.len());
    for stmt in code.split_inclusive(';') {
        let trimmed = stmt.trim_start();
        let body = ["pub use ", "pub(crate) use ", "pub(super) use "]
            .iter()
            .find_map(|p| trimmed.strip_prefix(p));
        match body {
            Some(body) => reexports.push(body),
            None => rest.push_str(stmt),
        }
    }
    (reexports, rest)
}

fn split_path(m: &str) -> Vec<String> {
    if m.is_empty() {
        Vec::new()
    } else {
        m.split("::").map(str::to_owned).collect()
    }
}

/// `path` as written in module `here`, made absolute (from the crate
/// root); `None` for a path into another crate.
fn absolute(
    path: &[String],
    here: &[String],
    known: &BTreeSet<Vec<String>>,
) -> Option<Vec<String>> {
    match path[0].as_str() {
        "crate" => Some(path[1..].to_vec()),
        "super" => {
            let up = path.iter().take_while(|s| *s == "super").count();
            let keep = here.len().checked_sub(up)?;
            Some(here[..keep].iter().chain(&path[up..]).cloned().collect())
        }
        "self" => Some(here.iter().chain(&path[1..]).cloned().collect()),
        first => {
            let mut child = here.to_vec();
            child.push(first.to_owned());
            known
                .contains(&child)
                .then(|| here.iter().chain(path).cloned().collect())
        }
    }
}

/// The module graph of a crate: module -> the modules it refers to. A name
/// that a module re-exports stands for the module it comes from.
fn graph(mods: &BTreeMap<String, String>) -> BTreeMap<String, BTreeSet<String>> {
    let known: BTreeSet<Vec<String>> = mods.keys().map(|m| split_path(m)).collect();
    // (module, name) -> the absolute path the name comes from.
    let mut exported: BTreeMap<(Vec<String>, String), Vec<String>> = BTreeMap::new();
    let mut code_of_module = BTreeMap::new();
    for (module, code) in mods {
        let here = split_path(module);
        let (reexports, rest) = split_reexports(code);
        for body in reexports {
            for path in paths(body) {
                if let Some(abs) = absolute(&path, &here, &known) {
                    exported.insert((here.clone(), path.last().unwrap().clone()), abs);
                }
            }
        }
        code_of_module.insert(module.clone(), rest);
    }
    let resolve = |mut abs: Vec<String>| -> Option<String> {
        // Follow re-exports (a bounded number of hops: they cannot loop in
        // a crate that compiles, but a reader should not trust that).
        for _ in 0..8 {
            let n = (0..=abs.len()).rev().find(|&n| known.contains(&abs[..n]))?;
            match abs
                .get(n)
                .and_then(|name| exported.get(&(abs[..n].to_vec(), name.clone())))
            {
                Some(from) => {
                    let mut next = from.clone();
                    next.extend(abs[n + 1..].iter().cloned());
                    abs = next;
                }
                None => return Some(abs[..n].join("::")),
            }
        }
        None
    };
    let mut g = BTreeMap::new();
    for (module, code) in &code_of_module {
        let here = split_path(module);
        let mut edges = BTreeSet::new();
        for path in paths(code) {
            if let Some(target) = absolute(&path, &here, &known).and_then(&resolve)
                && target != *module
                && !target.is_empty()
            {
                edges.insert(target);
            }
        }
        g.insert(module.clone(), edges);
    }
    g
}

/// A cycle of the graph, if there is one, as the modules around it.
fn cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_owned(), 1);
        stack.push(n.to_owned());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == m).unwrap();
                    let mut c = stack[at..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(m, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_owned(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n).copied().unwrap_or(0) == 0
            && let Some(c) = visit(n, g, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

fn synthetic(files: &[(&str, &str)]) -> BTreeMap<String, BTreeSet<String>> {
    let mods = files
        .iter()
        .map(|(m, text)| (m.to_string(), code_of(text)))
        .collect();
    graph(&mods)
}

#[test]
fn the_reader_sees_every_kind_of_import_and_finds_cycles() {
    // An import through a use group, through super, through a root
    // re-export and through a child module's name; comments and strings
    // are not imports.
    let g = synthetic(&[
        ("", "mod engine; mod strategy; pub use engine::Engine;"),
        (
            "engine",
            "mod index; use index::Slot; use crate::{strategy::Pick, trace};",
        ),
        (
            "engine::index",
            "use super::super::strategy::Ties; // crate::trace\n",
        ),
        (
            "strategy",
            "fn f() -> crate::Engine { \"crate::engine::index\" }",
        ),
        ("trace", ""),
    ]);
    let edges = |m: &str| edges_of(&g, m);
    assert_eq!(edges("engine"), ["engine::index", "strategy", "trace"]);
    assert_eq!(edges("engine::index"), ["strategy"]);
    assert_eq!(edges("strategy"), ["engine"]);
    assert_eq!(
        cycle(&g).expect("engine -> engine::index -> strategy -> engine"),
        ["engine", "engine::index", "strategy", "engine"]
    );
    let acyclic = synthetic(&[("", "mod a; mod b;"), ("a", "use crate::b::X;"), ("b", "")]);
    assert_eq!(cycle(&acyclic), None);

    // A module face hands names on: `strategy` re-exports its children, who
    // import the trait through it, and that is no cycle; a registry in the
    // face that builds a child is one.
    let face = [
        ("", "mod strategy;"),
        (
            "strategy",
            "mod criterion; mod paper; pub use criterion::Strategy; pub use paper::Probability;",
        ),
        ("strategy::criterion", "pub trait Strategy {}"),
        (
            "strategy::paper",
            "use super::Strategy; pub struct Probability;",
        ),
    ];
    let g = synthetic(&face);
    assert_eq!(edges_of(&g, "strategy::paper"), ["strategy::criterion"]);
    assert!(edges_of(&g, "strategy").is_empty());
    assert_eq!(cycle(&g), None);
    // The trait defined in the face itself, beside a registry that builds
    // a child: the child imports the face, the face imports the child.
    let mut registry = face;
    registry[1].1 = "mod paper; pub trait Strategy {} \
                     fn by_name() -> Box<dyn Strategy> { Box::new(paper::Probability) }";
    assert_eq!(
        cycle(&synthetic(&registry)),
        Some(vec![
            "strategy".to_owned(),
            "strategy::paper".to_owned(),
            "strategy".to_owned()
        ])
    );
}

fn edges_of(g: &BTreeMap<String, BTreeSet<String>>, m: &str) -> Vec<String> {
    g[m].iter().cloned().collect()
}

/// Architecture invariant: no module imports a module that imports it.
#[test]
fn no_module_imports_a_module_that_imports_it() {
    let mut cycles = Vec::new();
    for krate in LIBRARIES.iter().chain(&["ferret-cli"]) {
        let g = graph(&modules(&root().join("crates").join(krate).join("src")));
        assert!(g.len() > 1, "{krate}: the reader found no modules");
        if let Some(c) = cycle(&g) {
            cycles.push(format!("{krate}: {}", c.join(" -> ")));
        }
    }
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
}

/// Architecture invariant: ferret-core does no I/O, reads no clock and holds
/// no global state; its maps do not depend on hash order.
#[test]
fn the_engine_is_pure() {
    const FORBIDDEN: [&str; 16] = [
        "std::fs",
        "std::io",
        "std::net",
        "std::process",
        "std::env",
        "std::time",
        "std::thread",
        "Instant",
        "SystemTime",
        "thread_local!",
        "static mut",
        "HashMap",
        "HashSet",
        "thread_rng",
        "OnceLock",
        "println!",
    ];
    let mods = modules(&root().join("crates/ferret-core/src"));
    for (module, code) in &mods {
        for word in FORBIDDEN {
            assert!(!code.contains(word), "ferret-core `{module}` uses `{word}`");
        }
        assert!(
            !code.contains("rand::rng("),
            "ferret-core `{module}` draws from an unseeded RNG"
        );
    }
}

fn dependencies(krate: &str) -> Vec<String> {
    let manifest = fs::read_to_string(root().join("crates").join(krate).join("Cargo.toml"))
        .expect("the manifest is readable");
    let mut deps = Vec::new();
    let mut in_deps = false;
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
        } else if in_deps && let Some((name, _)) = line.split_once(['=', '.']) {
            deps.push(name.trim().to_owned());
        }
    }
    deps
}

/// Architecture invariants: library crates return typed errors, only the
/// binary uses `anyhow`; the engine knows nothing of who drives it; the
/// plotting crate knows nothing of the others.
#[test]
fn dependencies_run_one_way() {
    for krate in LIBRARIES {
        let deps = dependencies(krate);
        assert!(
            !deps.is_empty() || krate == "ferret-lang",
            "{krate}: no dependency read"
        );
        assert!(
            !deps.contains(&"anyhow".to_owned()),
            "{krate} depends on anyhow"
        );
    }
    assert!(dependencies("ferret-cli").contains(&"anyhow".to_owned()));
    let core = dependencies("ferret-core");
    assert!(core.contains(&"ferret-lang".to_owned()));
    for above in [
        "ferret-sim",
        "ferret-eval",
        "ferret-plot",
        "ferret-cli",
        "ferret-py",
    ] {
        assert!(
            !core.contains(&above.to_owned()),
            "ferret-core depends on {above}"
        );
    }
    // Calibration reads logs and writes domain text: of ferret's crates it
    // needs only the language, whoever wrote the logs.
    let calibrate = dependencies("ferret-calibrate");
    assert!(
        calibrate
            .iter()
            .all(|d| !d.starts_with("ferret-") || d == "ferret-lang"),
        "ferret-calibrate: {calibrate:?}"
    );
    let plot = dependencies("ferret-plot");
    assert!(
        plot.iter().all(|d| !d.starts_with("ferret-")),
        "ferret-plot: {plot:?}"
    );
}

/// Every library denies undocumented public items.
#[test]
fn every_library_documents_its_public_items() {
    for krate in LIBRARIES {
        let lib = fs::read_to_string(root().join("crates").join(krate).join("src/lib.rs"))
            .expect("lib.rs is readable");
        assert!(lib.contains("#![deny(missing_docs)]"), "{krate}");
    }
}

/// Tests never assert timings: no test reads the clock (bounds on work are
/// counted; times are criterion benchmarks).
#[test]
fn no_test_reads_the_clock() {
    fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = fs::read_dir(dir) else {
            return;
        };
        for entry in entries {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                rs_files(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let mut read = 0;
    for krate in LIBRARIES.iter().chain(&["ferret-cli"]) {
        let base = root().join("crates").join(krate);
        let mut files = Vec::new();
        rs_files(&base.join("tests"), &mut files);
        rs_files(&base.join("src"), &mut files);
        for path in files {
            let text = fs::read_to_string(&path).expect("a source file is readable");
            // In a library file only its unit tests count.
            let tests = if path.starts_with(base.join("src")) {
                match text.find("#[cfg(test)]") {
                    Some(i) => &text[i..],
                    None => continue,
                }
            } else {
                &text
            };
            let code = stripped(tests);
            read += 1;
            for clock in ["Instant", ".elapsed(", "SystemTime"] {
                assert!(
                    !code.contains(clock),
                    "{} reads the clock: `{clock}`",
                    path.display()
                );
            }
        }
    }
    assert!(read > 50, "only {read} test files read");
}

/// Each crate's integration tests are one binary (`autotests = false` and
/// one `[[test]]` target, `tests/integration.rs`, in its Cargo.toml): a file
/// under `tests/` that the root does not declare as a module would never be
/// compiled or run, so every one must be declared.
#[test]
fn every_test_file_is_a_module_of_its_crates_test_binary() {
    let mut crates = 0;
    for krate in LIBRARIES.iter().chain(&["ferret-cli"]) {
        let base = root().join("crates").join(krate);
        let Ok(entries) = fs::read_dir(base.join("tests")) else {
            continue;
        };
        let manifest = fs::read_to_string(base.join("Cargo.toml")).expect("the manifest");
        assert!(
            manifest.lines().any(|l| l.trim() == "autotests = false")
                && manifest.contains("path = \"tests/integration.rs\""),
            "{krate}: its tests are not the one binary tests/integration.rs"
        );
        let crate_root =
            fs::read_to_string(base.join("tests/integration.rs")).expect("tests/integration.rs");
        let declared: BTreeSet<&str> = crate_root
            .lines()
            .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';'))
            .collect();
        for entry in entries {
            let path = entry.expect("a directory entry").path();
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            let module = if path.is_dir() {
                path.join("mod.rs").exists()
            } else {
                path.extension().is_some_and(|e| e == "rs") && name != "integration"
            };
            assert!(
                !module || declared.contains(name.as_str()),
                "{krate}: tests/integration.rs does not declare `mod {name};`, so {} never runs",
                path.display()
            );
        }
        crates += 1;
    }
    assert!(crates >= 9, "only {crates} crates with integration tests");
}
