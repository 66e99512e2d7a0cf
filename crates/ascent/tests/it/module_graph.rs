//! No import cycle between the crate's top-level modules.
//!
//! Reads every file under `src/`, takes each `crate::<module>` path (in `use` items, grouped
//! `use crate::{a, b::C}` items, and paths written inline) outside comments and outside the
//! file's `#[cfg(test)]` tail, and builds the graph "module A uses module B" between the
//! top-level modules (`src/a.rs` or `src/a/`). A cycle in it (A uses B and B, directly or
//! not, uses A) is a layering error: the test names the modules of every cycle it finds.
//! Test modules may use anything (a unit test of `targeting` builds its mission from a
//! `Scenario`), so they are not part of the graph.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

type Graph = BTreeMap<String, BTreeSet<String>>;

/// Every `.rs` file below `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("src is readable") {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The identifier at the start of `s`.
fn identifier(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The top-level modules that `source` names in `crate::` paths, outside comments and the
/// `#[cfg(test)]` tail.
fn used_modules(source: &str) -> BTreeSet<String> {
    let mut code = String::new();
    for line in source.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("#[cfg(test)]") {
            break;
        }
        if trimmed.starts_with("//") {
            continue;
        }
        // A trailing comment is not code either.
        code.push_str(line.split("//").next().unwrap_or(""));
        code.push('\n');
    }
    let mut used = BTreeSet::new();
    for (at, _) in code.match_indices("crate::") {
        let rest = &code[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // `crate::{a::X, b, c::{D, E}}`: the first identifier of each item at depth 1.
            let mut depth = 1;
            let mut item_start = true;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => item_start = true,
                    c if item_start && depth == 1 && (c.is_alphabetic() || c == '_') => {
                        used.insert(identifier(&group[i..]).to_string());
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            let name = identifier(rest);
            if !name.is_empty() {
                used.insert(name.to_string());
            }
        }
    }
    used
}

/// The graph of `crate::` uses between the top-level modules of the crate at `src`.
fn module_graph(src: &Path) -> Graph {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeSet<String> = files
        .iter()
        .filter_map(|f| {
            let first = f.strip_prefix(src).ok()?.components().next()?;
            let name = first.as_os_str().to_str()?;
            Some(name.trim_end_matches(".rs").to_string())
        })
        .filter(|m| m != "lib")
        .collect();
    let mut graph = Graph::new();
    for file in &files {
        let relative = file.strip_prefix(src).expect("file under src");
        let first = relative.components().next().expect("a component");
        let module = first
            .as_os_str()
            .to_str()
            .expect("UTF-8 name")
            .trim_end_matches(".rs")
            .to_string();
        if module == "lib" {
            continue;
        }
        let source = fs::read_to_string(file).expect("source is readable");
        let edges = graph.entry(module.clone()).or_default();
        for used in used_modules(&source) {
            if used != module && modules.contains(&used) {
                edges.insert(used);
            }
        }
    }
    graph
}

/// The strongly connected components with more than one module (Tarjan's algorithm): each is
/// a set of modules that import each other around a cycle.
fn cycles(graph: &Graph) -> Vec<Vec<String>> {
    struct Tarjan<'a> {
        graph: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        found: Vec<Vec<String>>,
    }
    impl<'a> Tarjan<'a> {
        fn visit(&mut self, v: &'a str) {
            let i = self.index.len();
            self.index.insert(v, i);
            self.low.insert(v, i);
            self.stack.push(v);
            self.on_stack.insert(v);
            for w in self.graph.get(v).into_iter().flatten() {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let low = self.low[v].min(self.low[w]);
                    self.low.insert(v, low);
                } else if self.on_stack.contains(w) {
                    let low = self.low[v].min(self.index[w]);
                    self.low.insert(v, low);
                }
            }
            if self.low[v] == self.index[v] {
                let mut component = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(w);
                    component.push(w.to_string());
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    component.sort();
                    self.found.push(component);
                }
            }
        }
    }
    let mut tarjan = Tarjan {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in graph.keys() {
        if !tarjan.index.contains_key(v.as_str()) {
            tarjan.visit(v);
        }
    }
    tarjan.found
}

#[test]
fn the_parser_reads_plain_grouped_and_inline_paths() {
    let source = "use crate::body::Body;\n\
                  use crate::{flight::{Flight, Outcome}, orbit};\n\
                  // use crate::commented::Out;\n\
                  fn f() { crate::numeric::GAUSS_LEGENDRE_5; } // crate::trailing\n\
                  #[cfg(test)]\n\
                  mod tests { use crate::scenario::Scenario; }\n";
    let used: Vec<String> = used_modules(source).into_iter().collect();
    assert_eq!(used, ["body", "flight", "numeric", "orbit"]);
}

#[test]
fn a_cycle_is_found() {
    let mut graph = Graph::new();
    let edge = |g: &mut Graph, a: &str, b: &str| {
        g.entry(a.to_string()).or_default().insert(b.to_string());
    };
    edge(&mut graph, "a", "b");
    edge(&mut graph, "b", "c");
    edge(&mut graph, "c", "a");
    edge(&mut graph, "c", "d");
    edge(&mut graph, "d", "e");
    assert_eq!(cycles(&graph), [["a", "b", "c"]]);
}

#[test]
fn no_import_cycle_between_top_level_modules() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let graph = module_graph(&src);
    assert!(graph.len() > 10, "the crate's modules were read");
    let found = cycles(&graph);
    assert!(
        found.is_empty(),
        "modules that import each other around a cycle: {found:?}\ngraph: {graph:#?}"
    );
}
