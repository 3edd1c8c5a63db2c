//! Rules about the source tree itself, checked on every `cargo test`: where `unsafe` may appear,
//! that no two source files import each other in a circle (unless the circle is justified in a
//! module doc), that every folder says its job, and that the tracer's root stays small.
//!
//! The checks read `src/` and `docs/` as text; they need nothing outside the repository.
//!
//! **Import circles.** A file *imports* another when a path written in it (a `use` tree, or an
//! inline `crate::…`, `super::…`, `self::…` or child-module path) names an item that the other
//! file defines: the path is resolved through the module tree as far as it names modules, and the
//! file of the deepest module reached is the target. Declaring `mod child;` is not an import, and
//! neither is a parent's `pub use child::…` re-export (that is the parent's interface, not a use
//! of the child's code). A circle (a strongly connected set of two or more files) is allowed only
//! when one of its files says why in its module doc, in a line starting `Import circle:`.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rel(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .to_string_lossy()
        .replace('\\', "/")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// A small Rust lexer: comments and literals removed, identifiers and punctuation kept.

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    /// `::`
    Path,
    Punct(char),
}

/// The file's tokens, with comments, strings, characters and numbers dropped (lifetimes too).
fn lex(src: &str) -> Vec<Tok> {
    let b = src.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i];
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'/' && b.get(i + 1) == Some(&b'*') {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c == b'"' {
            i = skip_string(b, i + 1);
        } else if (c == b'r' || c == b'b')
            && (b.get(i + 1) == Some(&b'"')
                || b.get(i + 1) == Some(&b'#')
                || (c == b'b' && b.get(i + 1) == Some(&b'r')))
            && !prev_is_ident(b, i)
        {
            // r"..", r#".."#, b"..", br#".."#
            let mut j = i + 1;
            if b[j] == b'r' {
                j += 1;
            }
            let mut hashes = 0;
            while b.get(j) == Some(&b'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&b'"') {
                // an identifier such as `r` or `b` followed by something else
                i = lex_ident(b, i, &mut out);
                continue;
            }
            i = if c == b'b' && b[i + 1] == b'"' {
                skip_string(b, j + 1) // b"..": escapes as in a string
            } else {
                skip_raw(b, j + 1, hashes)
            };
        } else if c == b'\'' {
            // a char literal ('x', '\n', '\u{..}') or a lifetime ('a)
            if b.get(i + 1) == Some(&b'\\') {
                let mut j = i + 2;
                while j < b.len() && b[j] != b'\'' {
                    j += 1;
                }
                i = j + 1;
            } else if b.get(i + 2) == Some(&b'\'') {
                i += 3;
            } else {
                // lifetime or a multi-byte char: skip the quote and the identifier/char after it
                let s = &src[i + 1..];
                let ch = s.chars().next().map_or(1, char::len_utf8);
                if s[ch..].starts_with('\'') {
                    i += 1 + ch + 1;
                } else {
                    i += 1;
                    while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                        i += 1;
                    }
                }
            }
        } else if c.is_ascii_digit() {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.') {
                if b[i] == b'.' && b.get(i + 1) == Some(&b'.') {
                    break;
                }
                i += 1;
            }
        } else if c.is_ascii_alphabetic() || c == b'_' {
            i = lex_ident(b, i, &mut out);
        } else if c == b':' && b.get(i + 1) == Some(&b':') {
            out.push(Tok::Path);
            i += 2;
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else {
            out.push(Tok::Punct(c as char));
            i += 1;
        }
    }
    out
}

fn prev_is_ident(b: &[u8], i: usize) -> bool {
    i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')
}

fn lex_ident(b: &[u8], mut i: usize, out: &mut Vec<Tok>) -> usize {
    let start = i;
    while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
        i += 1;
    }
    let word = std::str::from_utf8(&b[start..i]).unwrap();
    let word = word.strip_prefix("r#").unwrap_or(word);
    out.push(Tok::Ident(word.to_string()));
    i
}

fn skip_string(b: &[u8], mut i: usize) -> usize {
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    i
}

fn skip_raw(b: &[u8], mut i: usize, hashes: usize) -> usize {
    while i < b.len() {
        if b[i] == b'"'
            && b[i + 1..]
                .iter()
                .take(hashes)
                .filter(|&&c| c == b'#')
                .count()
                == hashes
        {
            return i + 1 + hashes;
        }
        i += 1;
    }
    i
}

// ---------------------------------------------------------------------------------------------
// The module tree.

/// One source file: its module path (`crate::a::b`, or `bin::cli::x` for the binary) and text.
#[derive(Debug)]
struct Source {
    file: PathBuf,
    module: Vec<String>,
    tokens: Vec<Tok>,
    doc: String,
}

fn module_doc(text: &str) -> String {
    text.lines()
        .take_while(|l| l.trim_start().starts_with("//!") || l.trim().is_empty())
        .filter(|l| l.trim_start().starts_with("//!"))
        .map(|l| l.trim_start().trim_start_matches("//!").trim())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every file reachable from `root_file` through `mod` declarations, with its module path.
fn module_tree(root_file: &Path, crate_name: &str, out: &mut Vec<Source>) {
    let mut todo = vec![(root_file.to_path_buf(), vec![crate_name.to_string()])];
    while let Some((file, module)) = todo.pop() {
        let text = fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let tokens = lex(&text);
        let dir = file.parent().unwrap().to_path_buf();
        let name = file.file_stem().unwrap().to_string_lossy().to_string();
        let owns_dir = matches!(name.as_str(), "mod" | "lib" | "main");
        // `#[path = "..."]` attributes are in the raw text (the lexer drops strings).
        let paths = path_attributes(&text);
        let mut depth = 0usize;
        let mut k = 0;
        while k < tokens.len() {
            match &tokens[k] {
                Tok::Punct('{') => depth += 1,
                Tok::Punct('}') => depth = depth.saturating_sub(1),
                Tok::Ident(w) if w == "mod" && depth == 0 => {
                    if let (Some(Tok::Ident(child)), Some(Tok::Punct(';'))) =
                        (tokens.get(k + 1), tokens.get(k + 2))
                    {
                        let child_file = if let Some(p) = paths.get(child) {
                            dir.join(p)
                        } else {
                            let base = if owns_dir {
                                dir.clone()
                            } else {
                                dir.join(&name)
                            };
                            let flat = base.join(format!("{child}.rs"));
                            if flat.exists() {
                                flat
                            } else {
                                base.join(child).join("mod.rs")
                            }
                        };
                        let mut m = module.clone();
                        m.push(child.clone());
                        todo.push((child_file, m));
                    }
                }
                _ => {}
            }
            k += 1;
        }
        out.push(Source {
            file,
            module,
            tokens,
            doc: module_doc(&text),
        });
    }
}

/// `#[path = "x.rs"] mod name;` pairs of a file (name → path).
fn path_attributes(text: &str) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    let mut pending: Option<String> = None;
    for line in text.lines() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix("#[path") {
            if let Some(start) = rest.find('"') {
                let rest = &rest[start + 1..];
                if let Some(end) = rest.find('"') {
                    pending = Some(rest[..end].to_string());
                }
            }
        } else if let Some(p) = pending.take() {
            let words: Vec<&str> = t
                .split(|c: char| c.is_whitespace() || c == ';')
                .filter(|w| !w.is_empty())
                .collect();
            if let Some(i) = words.iter().position(|w| *w == "mod") {
                if let Some(name) = words.get(i + 1) {
                    map.insert(name.to_string(), p);
                }
            } else if t.starts_with("#[") {
                pending = Some(p);
            }
        }
    }
    map
}

/// The inline modules (`mod x { … }`) of a file, as module paths, and for each token index the
/// module path it sits in.
fn positions(src: &Source) -> Vec<Vec<String>> {
    let mut stack: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut at = Vec::with_capacity(src.tokens.len());
    let t = &src.tokens;
    let mut pending_inline: Option<String> = None;
    for (k, tok) in t.iter().enumerate() {
        match tok {
            Tok::Ident(w) if w == "mod" => {
                if let (Some(Tok::Ident(name)), Some(Tok::Punct('{'))) =
                    (t.get(k + 1), t.get(k + 2))
                {
                    pending_inline = Some(name.clone());
                }
            }
            Tok::Punct('{') => {
                depth += 1;
                if let Some(name) = pending_inline.take() {
                    stack.push((name, depth));
                }
            }
            Tok::Punct('}') => {
                if stack.last().is_some_and(|(_, d)| *d == depth) {
                    stack.pop();
                }
                depth = depth.saturating_sub(1);
            }
            _ => {}
        }
        let mut m = src.module.clone();
        m.extend(stack.iter().map(|(n, _)| n.clone()));
        at.push(m);
    }
    at
}

/// The paths written in a file: each as (module it is written in, segments, is a `pub use`).
fn written_paths(src: &Source) -> Vec<(Vec<String>, Vec<String>, bool)> {
    let t = &src.tokens;
    let at = positions(src);
    let mut out = Vec::new();
    let mut k = 0;
    while k < t.len() {
        if t[k] == Tok::Ident("use".into()) {
            let public = k > 0
                && (t[k - 1] == Tok::Ident("pub".into())
                    || (t[k - 1] == Tok::Punct(')')
                        && k >= 4
                        && t[k - 4] == Tok::Ident("pub".into())));
            let end = (k..t.len())
                .find(|&j| t[j] == Tok::Punct(';'))
                .unwrap_or(t.len());
            let mut trees = Vec::new();
            use_tree(&t[k + 1..end], Vec::new(), &mut trees);
            for segs in trees {
                out.push((at[k].clone(), segs, public));
            }
            k = end;
            continue;
        }
        // an inline path: IDENT (:: IDENT)+ not preceded by `::`
        if let Tok::Ident(first) = &t[k] {
            let after_path = k > 0 && t[k - 1] == Tok::Path;
            if !after_path && t.get(k + 1) == Some(&Tok::Path) {
                let mut segs = vec![first.clone()];
                let mut j = k + 1;
                while t.get(j) == Some(&Tok::Path) {
                    match t.get(j + 1) {
                        Some(Tok::Ident(s)) => {
                            segs.push(s.clone());
                            j += 2;
                        }
                        _ => break,
                    }
                }
                out.push((at[k].clone(), segs, false));
                k = j;
                continue;
            }
        }
        k += 1;
    }
    out
}

/// Expand a `use` tree (`a::{b, c::{d, e}}`) into its paths.
fn use_tree(t: &[Tok], prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut segs = prefix;
    let mut k = 0;
    while k < t.len() {
        match &t[k] {
            Tok::Ident(w) if w == "as" => {
                k += 2;
                continue;
            }
            Tok::Ident(s) => segs.push(s.clone()),
            Tok::Punct('*') => segs.push("*".into()),
            Tok::Path => {}
            Tok::Punct('{') => {
                // split the group at top-level commas
                let mut depth = 0;
                let mut start = k + 1;
                let mut j = k;
                while j < t.len() {
                    match t[j] {
                        Tok::Punct('{') => depth += 1,
                        Tok::Punct('}') => {
                            depth -= 1;
                            if depth == 0 {
                                use_tree(&t[start..j], segs.clone(), out);
                                break;
                            }
                        }
                        Tok::Punct(',') if depth == 1 => {
                            use_tree(&t[start..j], segs.clone(), out);
                            start = j + 1;
                        }
                        _ => {}
                    }
                    j += 1;
                }
                return;
            }
            _ => {}
        }
        k += 1;
    }
    if !segs.is_empty() {
        out.push(segs);
    }
}

/// The file a path written in module `here` refers to, if it is a file of the same crate.
fn resolve(
    here: &[String],
    segs: &[String],
    modules: &BTreeMap<Vec<String>, usize>,
    crate_name: &str,
) -> Option<usize> {
    let mut m: Vec<String>;
    let mut rest = segs;
    match segs.first()?.as_str() {
        "crate" => {
            m = vec![crate_name.to_string()];
            rest = &segs[1..];
        }
        "self" => {
            m = here.to_vec();
            rest = &segs[1..];
        }
        "super" => {
            m = here.to_vec();
            while rest.first().is_some_and(|s| s == "super") {
                m.pop();
                rest = &rest[1..];
            }
            if rest.first().is_some_and(|s| s == "self") {
                rest = &rest[1..];
            }
        }
        first => {
            // a child module of the current module (or of the file's module)
            let mut child = here.to_vec();
            child.push(first.to_string());
            if modules.contains_key(&child) {
                m = here.to_vec();
            } else {
                return None;
            }
        }
    }
    // descend while the segments name modules that are files
    for s in rest {
        let mut next = m.clone();
        next.push(s.clone());
        if modules.contains_key(&next) {
            m = next;
        } else {
            break;
        }
    }
    // an inline module resolves to its file: the longest file-module prefix
    while !m.is_empty() {
        if let Some(&i) = modules.get(&m) {
            return Some(i);
        }
        m.pop();
    }
    None
}

struct Graph {
    sources: Vec<Source>,
    edges: Vec<BTreeSet<usize>>,
}

fn import_graph() -> Graph {
    let mut sources = Vec::new();
    module_tree(&root().join("src/lib.rs"), "crate", &mut sources);
    let lib = sources.len();
    module_tree(&root().join("src/main.rs"), "bin", &mut sources);
    let modules: BTreeMap<Vec<String>, usize> = sources
        .iter()
        .enumerate()
        .map(|(i, s)| (s.module.clone(), i))
        .collect();
    let mut edges = vec![BTreeSet::new(); sources.len()];
    for (i, src) in sources.iter().enumerate() {
        let crate_name = if i < lib { "crate" } else { "bin" };
        for (here, segs, public) in written_paths(src) {
            let Some(j) = resolve(&here, &segs, &modules, crate_name) else {
                continue;
            };
            if j == i {
                continue;
            }
            let target = &sources[j].module;
            let is_descendant = target.len() > src.module.len() && target.starts_with(&src.module);
            if public && is_descendant {
                continue; // a re-export: the module's interface
            }
            edges[i].insert(j);
        }
    }
    Graph { sources, edges }
}

/// Tarjan's strongly connected components (iterative).
fn components(edges: &[BTreeSet<usize>]) -> Vec<Vec<usize>> {
    let n = edges.len();
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut next = 0;
    let mut out = Vec::new();
    for start in 0..n {
        if index[start] != usize::MAX {
            continue;
        }
        let mut work: Vec<(usize, Vec<usize>)> =
            vec![(start, edges[start].iter().copied().collect())];
        index[start] = next;
        low[start] = next;
        next += 1;
        stack.push(start);
        on_stack[start] = true;
        while let Some(top) = work.last_mut() {
            let v = top.0;
            if let Some(w) = top.1.pop() {
                if index[w] == usize::MAX {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    work.push((w, edges[w].iter().copied().collect()));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                work.pop();
                if let Some((u, _)) = work.last() {
                    low[*u] = low[*u].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut comp = Vec::new();
                    loop {
                        let w = stack.pop().unwrap();
                        on_stack[w] = false;
                        comp.push(w);
                        if w == v {
                            break;
                        }
                    }
                    if comp.len() > 1 {
                        comp.sort();
                        out.push(comp);
                    }
                }
            }
        }
    }
    out
}

#[test]
fn no_unjustified_import_circles() {
    let g = import_graph();
    assert!(
        g.sources.len() > 100,
        "the module tree was not found: {} files",
        g.sources.len()
    );
    let mut failures = Vec::new();
    for comp in components(&g.edges) {
        let justified = comp.iter().any(|&i| {
            g.sources[i]
                .doc
                .lines()
                .any(|l| l.trim_start().starts_with("Import circle:"))
        });
        if !justified {
            let names: Vec<String> = comp
                .iter()
                .map(|&i| {
                    let inside: Vec<String> = g.edges[i]
                        .iter()
                        .filter(|j| comp.contains(j))
                        .map(|&j| rel(&g.sources[j].file))
                        .collect();
                    format!("{} -> [{}]", rel(&g.sources[i].file), inside.join(", "))
                })
                .collect();
            failures.push(names.join("\n    "));
        }
    }
    assert!(
        failures.is_empty(),
        "files that import each other in a circle, with no `Import circle:` line in a module doc \
         saying why:\n  {}",
        failures.join("\n  ")
    );
}

/// The checker itself finds what it must: a child using its parent's item while the parent uses
/// the child's, through `use` trees, inline paths, `super`, and an inline test module.
#[test]
fn import_checker_finds_circles_and_ignores_reexports() {
    let parent = lex("mod child; pub use child::Exported; fn f() { child::helper(); }");
    let toks = lex("use super::{Thing, other::{A, B as C}}; mod tests { use super::*; }");
    let mut trees = Vec::new();
    let end = toks.iter().position(|t| *t == Tok::Punct(';')).unwrap();
    use_tree(&toks[1..end], Vec::new(), &mut trees);
    assert_eq!(
        trees,
        vec![
            vec!["super".to_string(), "Thing".into()],
            vec!["super".into(), "other".into(), "A".into()],
            vec!["super".into(), "other".into(), "B".into()],
        ]
    );
    let p = Source {
        file: "p.rs".into(),
        module: vec!["crate".into(), "p".into()],
        tokens: parent,
        doc: String::new(),
    };
    let c = Source {
        file: "c.rs".into(),
        module: vec!["crate".into(), "p".into(), "child".into()],
        tokens: toks,
        doc: String::new(),
    };
    let modules: BTreeMap<Vec<String>, usize> =
        [(p.module.clone(), 0), (c.module.clone(), 1)].into();
    let from_parent: Vec<_> = written_paths(&p)
        .into_iter()
        .filter_map(|(here, segs, public)| {
            resolve(&here, &segs, &modules, "crate").map(|j| (j, public))
        })
        .collect();
    // `pub use child::Exported` (a re-export) and `child::helper()` (a use) both resolve to the
    // child; only the second is an import.
    assert_eq!(from_parent, vec![(1, true), (1, false)]);
    let from_child: Vec<_> = written_paths(&c)
        .into_iter()
        .filter_map(|(here, segs, _)| resolve(&here, &segs, &modules, "crate"))
        .collect();
    // `super::Thing` is the parent; `super::*` inside the inline `mod tests` is the child itself.
    assert_eq!(from_child, vec![0, 0, 0, 1]);
    let edges = vec![BTreeSet::from([1]), BTreeSet::from([0])];
    assert_eq!(components(&edges), vec![vec![0, 1]]);
    let edges = vec![BTreeSet::from([1]), BTreeSet::new()];
    assert!(components(&edges).is_empty());
}

#[test]
fn lexer_drops_comments_strings_and_lifetimes() {
    let toks = lex(r####"a::b // c::d
        /* e::f /* nested */ g::h */ "i::j" r#"k::l"# 'm' '\n' 'n x::y b"z::w""####);
    let idents: Vec<String> = toks
        .iter()
        .filter_map(|t| match t {
            Tok::Ident(s) => Some(s.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(idents, ["a", "b", "x", "y"]);
}

// ---------------------------------------------------------------------------------------------

/// The files `src/lib.rs` allows `unsafe` in: the lines of its module comment after
/// "`unsafe` is allowed only in:", one `- src/...rs` per line.
fn unsafe_allow_list() -> BTreeSet<String> {
    let text = fs::read_to_string(root().join("src/lib.rs")).unwrap();
    let mut list = BTreeSet::new();
    let mut inside = false;
    for line in text.lines() {
        let t = line
            .trim_start_matches("//!")
            .trim_start_matches("//")
            .trim();
        if t.contains("`unsafe` is allowed only in:") {
            inside = true;
            continue;
        }
        if inside {
            match t.strip_prefix("- `").and_then(|r| r.split('`').next()) {
                Some(path) => {
                    list.insert(path.to_string());
                }
                None => break,
            }
        }
    }
    list
}

#[test]
fn unsafe_appears_only_where_lib_rs_allows_it() {
    let allowed = unsafe_allow_list();
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    let mut found = BTreeSet::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        let toks = lex(&text);
        let uses_unsafe = toks.iter().enumerate().any(|(k, t)| {
            *t == Tok::Ident("unsafe".into())
                // `#![deny(unsafe_code)]` is an identifier `unsafe_code`, so only the keyword
                // counts; and `allow(unsafe_code)` is how a module opts in.
                || (*t == Tok::Ident("unsafe_code".into())
                    && toks.get(k.wrapping_sub(2)) == Some(&Tok::Ident("allow".into())))
        });
        if uses_unsafe {
            found.insert(rel(file));
        }
    }
    let outside: Vec<_> = found.difference(&allowed).collect();
    assert!(
        outside.is_empty(),
        "`unsafe` outside the list in src/lib.rs: {outside:?}"
    );
    let stale: Vec<_> = allowed.difference(&found).collect();
    assert!(
        stale.is_empty(),
        "listed in src/lib.rs but has no `unsafe`: {stale:?}"
    );
    let lib = fs::read_to_string(root().join("src/lib.rs")).unwrap();
    assert!(
        lib.contains("#![deny(unsafe_code)]"),
        "src/lib.rs must deny unsafe_code"
    );
}

#[test]
fn every_folder_and_file_says_its_job_first() {
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    let mut missing = Vec::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        let first = text.lines().next().unwrap_or("");
        let ok = first.starts_with("//! ") && first.len() > 20;
        if !ok {
            missing.push(rel(file));
        }
    }
    assert!(
        missing.is_empty(),
        "files whose first line is not a module doc saying their job: {missing:?}"
    );
}

#[test]
fn the_tracer_root_holds_at_most_eight_files() {
    let mut root_files: Vec<String> = fs::read_dir(root().join("src/trace"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "rs"))
        .map(|p| rel(&p))
        .collect();
    root_files.sort();
    assert!(
        root_files.len() <= 8,
        "{} files at the root of src/trace (at most 8): {root_files:?}",
        root_files.len()
    );
}

#[test]
fn architecture_lines_are_readable() {
    let text = fs::read_to_string(root().join("docs/ARCHITECTURE.md")).unwrap();
    let long: Vec<(usize, usize)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.chars().count() > 300)
        .map(|(i, l)| (i + 1, l.chars().count()))
        .collect();
    assert!(
        long.is_empty(),
        "docs/ARCHITECTURE.md lines over 300 characters (line, length): {long:?}"
    );
}
