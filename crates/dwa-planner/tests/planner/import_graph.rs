//! The import graph of a crate's top-level modules, read from its sources: shared by the
//! layering tests of the planner (`tests/planner/architecture.rs`) and of the app package
//! (`tests/it/architecture.rs`, which includes this file by path).
//!
//! A module's imports are the `crate::<module>` paths in its files' code (comments and the
//! test modules at the end of a file, `#[cfg(test)] mod tests`, and `tests.rs` files left
//! out).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Top-level module → the other top-level modules its production code names.
pub type Graph = BTreeMap<String, BTreeSet<String>>;

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .expect("src is readable")
        .map(|entry| entry.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|ext| ext == "rs") {
            out.push(path);
        }
    }
}

/// The production code of a file: without its comments and without the test module that
/// closes it.
pub fn production_code(text: &str) -> String {
    let mut code = String::new();
    let mut previous_was_cfg_test = false;
    for line in text.lines() {
        let trimmed = line.trim_start();
        if previous_was_cfg_test && trimmed.starts_with("mod tests") {
            break;
        }
        previous_was_cfg_test = trimmed == "#[cfg(test)]";
        if trimmed.starts_with("//") {
            continue;
        }
        let without_comment = match line.find("//") {
            // A `//` inside a string literal is rare in these files and only hides code.
            Some(at) => &line[..at],
            None => line,
        };
        code.push_str(without_comment);
        code.push('\n');
    }
    code
}

/// The identifier at the start of `text`.
fn identifier(text: &str) -> &str {
    let end = text
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// The top-level modules that `code` names as `crate::module` or inside `crate::{…}`.
pub fn named_modules(code: &str) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        let after = &rest[at + "crate::".len()..];
        let preceded_by_ident = rest[..at]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_');
        if !preceded_by_ident {
            if let Some(group) = after.strip_prefix('{') {
                // `crate::{a::X, b}`: the first segment of every item at depth one.
                let mut depth = 0usize;
                let mut item_start = true;
                for (i, c) in group.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        ',' if depth == 0 => item_start = true,
                        c if item_start && (c.is_ascii_alphabetic() || c == '_') => {
                            names.insert(identifier(&group[i..]).to_string());
                            item_start = false;
                        }
                        c if !c.is_whitespace() => item_start = false,
                        _ => {}
                    }
                }
            } else {
                names.insert(identifier(after).to_string());
            }
        }
        rest = after;
    }
    names
}

/// The import graph of the top-level modules of `src` (the crate roots `lib.rs` and
/// `main.rs` are not modules of it).
pub fn import_graph(src: &Path) -> Graph {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeSet<String> = files
        .iter()
        .filter_map(|path| {
            let relative = path.strip_prefix(src).ok()?;
            let first = relative.components().next()?.as_os_str().to_str()?;
            let name = first.strip_suffix(".rs").unwrap_or(first);
            (name != "lib" && name != "main").then(|| name.to_string())
        })
        .collect();
    let mut graph = Graph::new();
    for path in &files {
        let relative = path.strip_prefix(src).expect("under src");
        let first = relative
            .components()
            .next()
            .and_then(|c| c.as_os_str().to_str())
            .expect("a file name");
        let module = first.strip_suffix(".rs").unwrap_or(first).to_string();
        let file_name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if module == "lib" || module == "main" || file_name == "tests.rs" {
            continue;
        }
        let text = fs::read_to_string(path).expect("a readable source file");
        let entry = graph.entry(module.clone()).or_default();
        for name in named_modules(&production_code(&text)) {
            if name != module && modules.contains(&name) {
                entry.insert(name);
            }
        }
    }
    graph
}

/// A loop in `graph` as the modules along it (first = last), if there is one.
pub fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &Graph,
        done: &mut BTreeSet<String>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|n| n == node) {
            let mut cycle = path[at..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, graph, done, path) {
                return Some(cycle);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    for node in graph.keys() {
        if let Some(cycle) = visit(node, graph, &mut done, &mut Vec::new()) {
            return Some(cycle);
        }
    }
    None
}
