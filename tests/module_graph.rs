//! No module circle: in both crates, no module file uses another that, directly or through
//! others, uses it back. The layers import one way (the generator: ir → front → mechanics →
//! back; the runtime: math → machine → io → scenario), so each can be read and tested alone.
//!
//! Read from the source text: `use` trees and paths in code (`crate::a::b`, `super::b`,
//! `self::b`, or a child module's bare name) are resolved to the longest module path that has a
//! file; `mod` declarations are not uses. Comments and string literals are skipped.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path (`back::plan`, `""` for the crate root) → its file.
fn module_files(src: &Path) -> BTreeMap<String, PathBuf> {
    let mut files = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(directory) = stack.pop() {
        for entry in std::fs::read_dir(&directory).expect("a source directory").flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let relative = path.strip_prefix(src).expect("under src").with_extension("");
                // A binary's root (`main.rs`) is a crate of its own that reaches the library by
                // its public paths, not through `crate::`.
                if relative.as_os_str() == "main" {
                    continue;
                }
                let mut parts: Vec<String> = relative.iter().map(|p| p.to_string_lossy().into_owned()).collect();
                if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
                    parts.pop();
                }
                files.insert(parts.join("::"), path);
            }
        }
    }
    files
}

/// The text without comments, string literals (raw ones too) and character literals.
fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let chars: Vec<char> = text.chars().collect();
    let mut k = 0;
    while k < chars.len() {
        let word_before = k > 0 && (chars[k - 1].is_alphanumeric() || chars[k - 1] == '_');
        match (chars[k], chars.get(k + 1)) {
            ('/', Some('/')) => {
                while k < chars.len() && chars[k] != '\n' {
                    k += 1;
                }
            }
            ('/', Some('*')) => {
                while k + 1 < chars.len() && !(chars[k] == '*' && chars[k + 1] == '/') {
                    k += 1;
                }
                k += 2;
            }
            ('r', Some('"' | '#')) if !word_before => {
                // r"…", r#"…"#: the string ends at a quote followed by as many hashes.
                let mut hashes = 0;
                let mut j = k + 1;
                while chars.get(j) == Some(&'#') {
                    hashes += 1;
                    j += 1;
                }
                if chars.get(j) != Some(&'"') {
                    out.push('r');
                    k += 1;
                    continue;
                }
                j += 1;
                while j < chars.len() && !(chars[j] == '"' && (1..=hashes).all(|h| chars.get(j + h) == Some(&'#'))) {
                    j += 1;
                }
                k = j + 1 + hashes;
                out.push_str("\"\"");
            }
            ('"', _) => {
                k += 1;
                while k < chars.len() && chars[k] != '"' {
                    k += if chars[k] == '\\' { 2 } else { 1 };
                }
                k += 1;
                out.push_str("\"\"");
            }
            // A character literal ('a', '\'', '"'); a lifetime ('a) has no closing quote.
            ('\'', Some(_)) if chars.get(k + 2) == Some(&'\'') || (chars[k + 1] == '\\' && chars.get(k + 3) == Some(&'\'')) => {
                k += if chars[k + 1] == '\\' { 4 } else { 3 };
                out.push_str("' '");
            }
            (c, _) => {
                out.push(c);
                k += 1;
            }
        }
    }
    out
}

/// Every path a file names (`a::b::c` sequences of identifiers, with `use` trees expanded), each
/// with the inline modules (`mod tests { … }`) it is written in.
fn paths(code: &str) -> Vec<(Vec<String>, Vec<String>)> {
    let mut out = Vec::new();
    let tokens: Vec<String> = tokenize(code);
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0;
    let mut k = 0;
    while k < tokens.len() {
        let within = || inline.iter().map(|(name, _)| name.clone()).collect::<Vec<_>>();
        match tokens[k].as_str() {
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if inline.last().is_some_and(|(_, open)| *open == depth) {
                    inline.pop();
                }
            }
            "mod" if tokens.get(k + 2).is_some_and(|t| t == "{") => {
                inline.push((tokens[k + 1].clone(), depth));
            }
            "use" => {
                let end = tokens[k..].iter().position(|t| t == ";").map_or(tokens.len(), |e| k + e);
                let mut used = Vec::new();
                expand_tree(&tokens[k + 1..end], Vec::new(), &mut used);
                out.extend(used.into_iter().map(|path| (within(), path)));
                k = end;
                continue;
            }
            t if is_word(t) && tokens.get(k + 1).is_some_and(|n| n == "::") && (k == 0 || tokens[k - 1] != "::") => {
                let mut path = vec![t.to_owned()];
                let mut j = k + 1;
                while tokens.get(j).is_some_and(|t| t == "::") && tokens.get(j + 1).is_some_and(|t| is_word(t)) {
                    path.push(tokens[j + 1].clone());
                    j += 2;
                }
                out.push((within(), path));
                k = j;
                continue;
            }
            _ => {}
        }
        k += 1;
    }
    out
}

fn is_word(t: &str) -> bool {
    t.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
}

fn tokenize(code: &str) -> Vec<String> {
    let mut tokens = Vec::new();
    let chars: Vec<char> = code.chars().collect();
    let mut k = 0;
    while k < chars.len() {
        let c = chars[k];
        if c.is_alphanumeric() || c == '_' {
            let start = k;
            while k < chars.len() && (chars[k].is_alphanumeric() || chars[k] == '_') {
                k += 1;
            }
            tokens.push(chars[start..k].iter().collect());
        } else if c == ':' && chars.get(k + 1) == Some(&':') {
            tokens.push("::".to_owned());
            k += 2;
        } else {
            if !c.is_whitespace() {
                tokens.push(c.to_string());
            }
            k += 1;
        }
    }
    tokens
}

/// The paths of one `use` tree: `a::{b, c::{d, e}}` → `a::b`, `a::c::d`, `a::c::e`.
fn expand_tree(tokens: &[String], prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut path = prefix;
    let mut k = 0;
    while k < tokens.len() {
        let t = &tokens[k];
        if t == "{" {
            // Split the braces' contents at top-level commas.
            let mut depth = 0;
            let mut start = k + 1;
            for j in k..tokens.len() {
                match tokens[j].as_str() {
                    "{" => depth += 1,
                    "}" => {
                        depth -= 1;
                        if depth == 0 {
                            expand_tree(&tokens[start..j], path.clone(), out);
                            return;
                        }
                    }
                    "," if depth == 1 => {
                        expand_tree(&tokens[start..j], path.clone(), out);
                        start = j + 1;
                    }
                    _ => {}
                }
            }
            return;
        }
        if t == "as" {
            break;
        }
        if is_word(t) {
            path.push(t.clone());
        }
        k += 1;
    }
    if !path.is_empty() {
        out.push(path);
    }
}

/// The module file a path names, seen from module `from`: the longest prefix that is a module.
fn resolve(path: &[String], from: &str, inline: &[String], files: &BTreeMap<String, PathBuf>) -> Option<String> {
    let mut here: Vec<String> = if from.is_empty() { Vec::new() } else { from.split("::").map(str::to_owned).collect() };
    here.extend(inline.iter().cloned());
    let mut absolute = match path.first().map(String::as_str) {
        Some("crate") => path[1..].to_vec(),
        Some("self") => [here.clone(), path[1..].to_vec()].concat(),
        Some("super") => {
            let mut base = here.clone();
            let mut rest = path;
            while rest.first().is_some_and(|p| p == "super") {
                base.pop();
                rest = &rest[1..];
            }
            [base, rest.to_vec()].concat()
        }
        // A bare name: a child module of this one (or, in the crate root, a top-level module).
        Some(_) => [here.clone(), path.to_vec()].concat(),
        None => return None,
    };
    while !absolute.is_empty() {
        let key = absolute.join("::");
        if files.contains_key(&key) {
            return (key != from).then_some(key);
        }
        absolute.pop();
    }
    None
}

/// The circles of one crate: each a set of module files that use each other round.
fn circles(src: &Path) -> Vec<(Vec<String>, Vec<String>)> {
    let files = module_files(src);
    let mut edges: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for (module, file) in &files {
        let code = code_only(&std::fs::read_to_string(file).expect("a source file"));
        for (inline, path) in paths(&code) {
            if let Some(target) = resolve(&path, module, &inline, &files) {
                let name = path.last().cloned().unwrap_or_default();
                edges.entry(module.clone()).or_default().entry(target).or_default().insert(name);
            }
        }
    }
    // Strongly connected components (Tarjan's algorithm), recursion over at most a few dozen files.
    struct Search<'e> {
        edges: &'e BTreeMap<String, BTreeMap<String, BTreeSet<String>>>,
        index: BTreeMap<String, usize>,
        low: BTreeMap<String, usize>,
        stack: Vec<String>,
        on_stack: BTreeSet<String>,
        components: Vec<Vec<String>>,
    }
    impl Search<'_> {
        fn visit(&mut self, v: &str) {
            let k = self.index.len();
            self.index.insert(v.to_owned(), k);
            self.low.insert(v.to_owned(), k);
            self.stack.push(v.to_owned());
            self.on_stack.insert(v.to_owned());
            let targets: Vec<String> = self.edges.get(v).map(|t| t.keys().cloned().collect()).unwrap_or_default();
            for w in targets {
                if !self.index.contains_key(&w) {
                    self.visit(&w);
                    let low = self.low[v].min(self.low[&w]);
                    self.low.insert(v.to_owned(), low);
                } else if self.on_stack.contains(&w) {
                    let low = self.low[v].min(self.index[&w]);
                    self.low.insert(v.to_owned(), low);
                }
            }
            if self.low[v] == self.index[v] {
                let mut component = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(&w);
                    let done = w == v;
                    component.push(w);
                    if done {
                        break;
                    }
                }
                if component.len() > 1 {
                    component.sort();
                    self.components.push(component);
                }
            }
        }
    }
    let mut search =
        Search { edges: &edges, index: BTreeMap::new(), low: BTreeMap::new(), stack: Vec::new(), on_stack: BTreeSet::new(), components: Vec::new() };
    for module in files.keys() {
        if !search.index.contains_key(module) {
            search.visit(module);
        }
    }
    search
        .components
        .into_iter()
        .map(|component| {
            let ties = component
                .iter()
                .flat_map(|a| {
                    let targets = edges.get(a).cloned().unwrap_or_default();
                    let component = &component;
                    targets
                        .into_iter()
                        .filter(move |(b, _)| component.contains(b))
                        .map(move |(b, names)| format!("{a} -> {b}: {}", names.into_iter().collect::<Vec<_>>().join(", ")))
                })
                .collect();
            (component, ties)
        })
        .collect()
}

#[test]
fn no_module_uses_one_that_uses_it_back() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut report = String::new();
    for src in ["src", "codegen/src"] {
        for (component, ties) in circles(&root.join(src)) {
            report.push_str(&format!("circle in {src}: {}\n  {}\n", component.join(", "), ties.join("\n  ")));
        }
    }
    assert!(report.is_empty(), "{report}");
}

#[test]
fn a_circle_is_found_and_named() {
    // The check itself: two modules that use each other are one circle, tied by the names used.
    let directory = std::env::temp_dir().join(format!("gangway-module-graph-{}", std::process::id()));
    std::fs::create_dir_all(directory.join("outer")).expect("a scratch directory");
    std::fs::write(directory.join("lib.rs"), "pub mod outer;\npub mod apart;\n").expect("written");
    std::fs::write(directory.join("outer/mod.rs"), "pub mod inner;\nuse inner::Thing; // a comment: crate::apart::Nothing\n")
        .expect("written");
    std::fs::write(
        directory.join("outer/inner.rs"),
        "pub struct Thing;\nfn f() { let _ = super::helper(); let _ = \"crate::apart\"; }\nmod tests { use super::Thing; }\n",
    )
        .expect("written");
    std::fs::write(
        directory.join("apart.rs"),
        "use crate::outer::inner::Thing;\nconst Q: char = '\"'; const R: &str = r#\"crate::outer \"quoted\" \"#;\nmod tests { use super::*; }\n",
    )
    .expect("written");
    // A binary's root uses the library by its public paths: no edge.
    std::fs::write(directory.join("main.rs"), "use crate::outer::inner::Thing;\n").expect("written");
    let found = circles(&directory);
    std::fs::remove_dir_all(&directory).ok();
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].0, vec!["outer".to_owned(), "outer::inner".to_owned()]);
    assert!(found[0].1.iter().any(|t| t == "outer -> outer::inner: Thing"), "{:?}", found[0].1);
    assert!(found[0].1.iter().any(|t| t == "outer::inner -> outer: helper"), "{:?}", found[0].1);
}
