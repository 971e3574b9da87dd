//! The shape of the house: no import cycles among the modules of either crate. Every source file is a module
//! (`a/b.rs` and `a/b/mod.rs` are `a::b`); a module depends on another when its code outside its tests names a path
//! into it (`crate::a::b::Item`, `super::b`, `use crate::{a, b::c}`). A module's own submodules and ancestors are not
//! counted: a parent declares and re-exports its children. A cycle is a set of modules that reach each other, which
//! makes none of them understandable, testable or replaceable alone.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type Module = Vec<String>;

/// Every `.rs` file under `root` and the module it is.
fn modules(root: &Path) -> Vec<(PathBuf, Module)> {
    let mut found = Vec::new();
    let mut folders = vec![root.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).expect("a source folder") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let relative = path.strip_prefix(root).expect("under the root");
                let mut module: Module = relative
                    .with_extension("")
                    .iter()
                    .map(|part| part.to_string_lossy().into_owned())
                    .collect();
                if matches!(
                    module.last().map(String::as_str),
                    Some("mod" | "lib" | "main")
                ) {
                    module.pop();
                }
                found.push((path, module));
            }
        }
    }
    found.sort();
    found
}

/// The code of a file without its comments, its string literals and its test module.
fn code(text: &str) -> String {
    let text = text.find("#[cfg(test)]").map_or(text, |at| &text[..at]);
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
            '"' => {
                let mut escaped = false;
                for c in chars.by_ref() {
                    if escaped {
                        escaped = false;
                    } else if c == '\\' {
                        escaped = true;
                    } else if c == '"' {
                        break;
                    }
                }
                out.push_str("\"\"");
            }
            _ => out.push(c),
        }
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The paths a tree of imports at the start of `chars` names, each from `prefix`: `a::b`, `{b, c::d}`, `a::*`;
/// returns how many characters it read.
fn paths_at(chars: &[char], prefix: &[String], into: &mut Vec<Module>) -> usize {
    let skip_space = |mut i: usize| {
        while chars.get(i).is_some_and(|c| c.is_whitespace()) {
            i += 1;
        }
        i
    };
    let mut path: Module = prefix.to_vec();
    let mut i = 0;
    loop {
        if chars.get(i) == Some(&'{') {
            // A group: each entry a tree of its own from the path so far.
            i += 1;
            loop {
                i = skip_space(i);
                if chars.get(i) == Some(&'}') {
                    break;
                }
                i += paths_at(&chars[i..], &path, into);
                i = skip_space(i);
                match chars.get(i) {
                    Some(',') => i += 1,
                    _ => break,
                }
            }
            if chars.get(i) == Some(&'}') {
                i += 1;
            }
            return i;
        }
        let start = i;
        while chars.get(i).is_some_and(|&c| is_ident(c)) {
            i += 1;
        }
        if i > start {
            path.push(chars[start..i].iter().collect());
        }
        if i > start && chars.get(i) == Some(&':') && chars.get(i + 1) == Some(&':') {
            i += 2;
            continue;
        }
        into.push(path);
        return i;
    }
}

/// The paths into the crate that the code of `module` names, made absolute.
fn references(code: &str, module: &Module) -> Vec<Module> {
    let mut found = Vec::new();
    let chars: Vec<char> = code.chars().collect();
    let at = |i: usize, word: &str| {
        word.chars()
            .enumerate()
            .all(|(k, c)| chars.get(i + k) == Some(&c))
    };
    let mut i = 0;
    while i < chars.len() {
        let starts_a_path = i == 0 || !(is_ident(chars[i - 1]) || chars[i - 1] == ':');
        if starts_a_path && at(i, "crate::") {
            i += "crate::".len();
            i += paths_at(&chars[i..], &[], &mut found);
        } else if starts_a_path && at(i, "super::") {
            let mut base = module.clone();
            while at(i, "super::") {
                base.pop();
                i += "super::".len();
            }
            i += paths_at(&chars[i..], &base, &mut found);
        } else {
            i += 1;
        }
    }
    found
}

/// Each module's dependencies on the other modules of the crate under `root`.
fn graph(root: &Path) -> BTreeMap<Module, BTreeSet<Module>> {
    let files = modules(root);
    let known: BTreeSet<Module> = files.iter().map(|(_, m)| m.clone()).collect();
    let mut graph: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (path, module) in &files {
        let text = std::fs::read_to_string(path).expect("a source file");
        let edges = graph.entry(module.clone()).or_default();
        for reference in references(&code(&text), module) {
            let Some(target) = (1..=reference.len())
                .rev()
                .map(|n| reference[..n].to_vec())
                .find(|prefix| known.contains(prefix))
            else {
                continue;
            };
            let related = target.starts_with(module) || module.starts_with(&target);
            if !related {
                edges.insert(target);
            }
        }
    }
    graph
}

/// A cycle of the graph, if it has one: the modules along it, the first again at the end.
fn cycle(graph: &BTreeMap<Module, BTreeSet<Module>>) -> Option<Vec<Module>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        Open,
        Done,
    }
    fn visit(
        node: &Module,
        graph: &BTreeMap<Module, BTreeSet<Module>>,
        marks: &mut BTreeMap<Module, Mark>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        marks.insert(node.clone(), Mark::Open);
        stack.push(node.clone());
        for next in graph.get(node).into_iter().flatten() {
            match marks.get(next) {
                Some(Mark::Open) => {
                    let from = stack.iter().position(|m| m == next).expect("on the stack");
                    let mut found = stack[from..].to_vec();
                    found.push(next.clone());
                    return Some(found);
                }
                Some(Mark::Done) => {}
                None => {
                    if let Some(found) = visit(next, graph, marks, stack) {
                        return Some(found);
                    }
                }
            }
        }
        stack.pop();
        marks.insert(node.clone(), Mark::Done);
        None
    }
    let mut marks = BTreeMap::new();
    for node in graph.keys() {
        if !marks.contains_key(node)
            && let Some(found) = visit(node, graph, &mut marks, &mut Vec::new())
        {
            return Some(found);
        }
    }
    None
}

fn assert_acyclic(root: &Path) {
    let graph = graph(root);
    assert!(
        graph.len() > 10,
        "{} modules found under {}",
        graph.len(),
        root.display()
    );
    if let Some(found) = cycle(&graph) {
        let names: Vec<String> = found
            .iter()
            .map(|m| format!("crate::{}", m.join("::")))
            .collect();
        panic!(
            "an import cycle under {}: {}",
            root.display(),
            names.join(" -> ")
        );
    }
}

#[test]
fn the_core_has_no_import_cycle() {
    assert_acyclic(&Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/beamsep-core/src"));
}

#[test]
fn the_binary_crate_has_no_import_cycle() {
    assert_acyclic(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
}

/// The checker finds a cycle where there is one: two modules that name each other, and three in a ring; and none
/// for a module that names its own child or parent.
#[test]
fn the_checker_finds_cycles() {
    let module = |path: &str| path.split("::").map(String::from).collect::<Module>();
    let refs = |text: &str, at: &str| -> BTreeSet<Module> {
        references(&code(text), &module(at)).into_iter().collect()
    };
    assert_eq!(
        refs("use crate::{a::{b, c::D}, e};\nuse super::f::G;", "x::y"),
        [
            module("a::b"),
            module("a::c::D"),
            module("e"),
            module("x::f::G")
        ]
        .into_iter()
        .collect()
    );
    assert!(refs("// crate::a\nlet s = \"crate::b\";", "x").is_empty());
    let graph_of = |edges: &[(&str, &str)]| {
        let mut graph: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
        for (from, to) in edges {
            graph.entry(module(from)).or_default().insert(module(to));
            graph.entry(module(to)).or_default();
        }
        graph
    };
    assert!(cycle(&graph_of(&[("a", "b"), ("b", "a")])).is_some());
    assert!(cycle(&graph_of(&[("a", "b"), ("b", "c"), ("c", "a")])).is_some());
    assert!(cycle(&graph_of(&[("a", "b"), ("b", "c"), ("a", "c")])).is_none());
}
