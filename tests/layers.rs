//! The modules import each other in one direction only: every arrow
//! between the folders (the top-level modules of `src/`) runs down the
//! floors declared in `FLOORS`, and no cycle joins the modules of one
//! folder. Read from the source: every `crate::…` and
//! `super::…` path outside comments and tests is an arrow from the file's
//! module to the deepest module the path names. A module's own children
//! and its parent do not count (a folder's `mod.rs` and the files that
//! implement its types go together).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Graph = BTreeMap<String, BTreeSet<String>>;

/// Module path (`slice::plan`) → file text, for every file of `src/`
/// but the binary's `main.rs` and the crate root.
fn modules(dir: &Path, prefix: &[String], out: &mut BTreeMap<String, String>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_stem().unwrap().to_string_lossy().to_string();
        if p.is_dir() {
            let mut pre = prefix.to_vec();
            pre.push(name);
            modules(&p, &pre, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            let mut path = prefix.to_vec();
            if name != "mod" {
                path.push(name.clone());
            }
            if path.is_empty() || path == ["main"] || path == ["lib"] {
                continue;
            }
            out.insert(path.join("::"), std::fs::read_to_string(&p).unwrap());
        }
    }
}

/// The code of a file without its comments and its test module.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every path a `use` or an expression names from `crate::` or `super::`,
/// with `{…}` groups expanded, as absolute module paths.
fn paths(me: &str, is_dir: bool, text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    for (root, base) in [
        ("crate::", String::new()),
        ("super::", {
            let mut parts: Vec<&str> = me.split("::").collect();
            if !is_dir {
                parts.pop();
            }
            parts.join("::")
        }),
    ] {
        let mut from = 0;
        while let Some(i) = text[from..].find(root) {
            let at = from + i;
            from = at + root.len();
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
                continue;
            }
            expand(&base, &text[from..], &mut out);
        }
    }
    out
}

/// The paths of one `a::b::{c, d::e}` after its root, each joined to `base`.
fn expand(base: &str, rest: &str, out: &mut Vec<String>) {
    let mut path = base.to_string();
    let mut chars = rest.char_indices().peekable();
    let mut word = String::new();
    while let Some((i, c)) = chars.next() {
        if c.is_alphanumeric() || c == '_' {
            word.push(c);
            continue;
        }
        if !word.is_empty() {
            if !path.is_empty() {
                path.push_str("::");
            }
            path.push_str(&word);
            word.clear();
        }
        if c == ':' && rest[i..].starts_with("::{") {
            // a group: each item, split at the top-level commas
            let body = &rest[i + 3..];
            let (mut depth, mut start) = (0, 0);
            for (j, d) in body.char_indices() {
                match d {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        expand(&path, &body[start..j], out);
                        return;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        expand(&path, &body[start..j], out);
                        start = j + 1;
                    }
                    _ => {}
                }
            }
            return;
        }
        if c == ':' && rest[i..].starts_with("::") {
            chars.next();
            continue;
        }
        if c.is_whitespace() && word.is_empty() && path == base {
            continue;
        }
        if c == '{' && word.is_empty() && path == base {
            // a group straight after the root (`crate::{a, b::c}`)
            let mut group = String::from("::");
            group.push_str(&rest[i..]);
            return expand(base, &group, out);
        }
        break;
    }
    if !word.is_empty() {
        if !path.is_empty() {
            path.push_str("::");
        }
        path.push_str(&word);
    }
    out.push(path);
}

/// The deepest module of `mods` that `path` lies in.
fn module_of<'a>(mods: &'a BTreeMap<String, String>, path: &str) -> Option<&'a str> {
    let parts: Vec<&str> = path.split("::").collect();
    (1..=parts.len()).rev().find_map(|k| {
        mods.get_key_value(&parts[..k].join("::"))
            .map(|(m, _)| m.as_str())
    })
}

/// A cycle of the graph, if it has one.
fn cycle(g: &Graph) -> Option<Vec<String>> {
    fn visit(
        g: &Graph,
        n: &str,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m.as_str()) {
                Some(1) => {
                    let i = stack.iter().position(|x| x == m).unwrap_or(0);
                    let mut c = stack[i..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(g, m, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if !state.contains_key(n.as_str())
            && let Some(c) = visit(g, n, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

/// The arrows between folders, and between the modules of each folder.
fn graphs() -> (Graph, Graph) {
    let mut mods = BTreeMap::new();
    modules(Path::new("src"), &[], &mut mods);
    let dirs: BTreeSet<String> = mods
        .keys()
        .filter(|m| mods.keys().any(|n| n.starts_with(&format!("{m}::"))))
        .cloned()
        .collect();
    let (mut folders, mut siblings) = (Graph::new(), Graph::new());
    for (me, text) in &mods {
        for p in paths(me, dirs.contains(me), &code(text)) {
            let Some(to) = module_of(&mods, &p) else {
                continue;
            };
            let (a, b) = (me.split("::").next(), to.split("::").next());
            if a != b {
                folders
                    .entry(a.unwrap_or("").into())
                    .or_default()
                    .insert(b.unwrap_or("").into());
                continue;
            }
            // within a folder: the children of the deepest common parent
            let (x, y): (Vec<&str>, Vec<&str>) =
                (me.split("::").collect(), to.split("::").collect());
            let k = x.iter().zip(&y).take_while(|(p, q)| p == q).count();
            if k < x.len() && k < y.len() {
                siblings
                    .entry(x[..=k].join("::"))
                    .or_default()
                    .insert(y[..=k].join("::"));
            }
        }
    }
    (folders, siblings)
}

#[test]
fn no_folder_imports_one_that_imports_it() {
    let (folders, _) = graphs();
    // the parse sees the arrows it must: the design value is used by the
    // checks, the slicer reads the printer profiles
    assert!(folders["check"].contains("design"), "{folders:?}");
    assert!(folders["slice"].contains("profile"), "{folders:?}");
    if let Some(c) = cycle(&folders) {
        panic!("an import cycle between folders: {}", c.join(" → "));
    }
}

#[test]
fn no_module_imports_a_sibling_that_imports_it() {
    let (_, siblings) = graphs();
    assert!(
        siblings["slice::gcode"].contains("slice::plan"),
        "{siblings:?}"
    );
    if let Some(c) = cycle(&siblings) {
        panic!("an import cycle inside a folder: {}", c.join(" → "));
    }
}

#[test]
fn the_cycle_finder_finds_a_cycle() {
    let mut g = Graph::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        g.entry(a.into()).or_default().insert(b.into());
    }
    assert_eq!(cycle(&g).map(|c| c.len()), Some(4));
    g.get_mut("c").unwrap().remove("a");
    assert_eq!(cycle(&g), None);
    // and the path reader expands groups and `super`
    let mut out = Vec::new();
    expand("", "geom::{clip, poly::{BBox, Polygon}};", &mut out);
    assert_eq!(
        out,
        ["geom::clip", "geom::poly::BBox", "geom::poly::Polygon"]
    );
    assert_eq!(
        paths("slice::plan", false, "use super::paths::x;"),
        ["slice::paths::x"]
    );
    // a group straight after the root
    assert_eq!(
        paths("sweep::run", false, "use crate::{design, pipeline::mesh};"),
        ["design", "pipeline::mesh"]
    );
}

/// The folders by floor, lowest first: a folder may import only folders
/// on floors below its own, never one on its own floor (a sideways arrow)
/// or above. A new folder takes its floor here.
const FLOORS: &[&[&str]] = &[
    &["units", "error", "testing"],
    &["geom", "files", "output"],
    &["pattern", "mesh"],
    &["grammar", "profile"],
    &["paint"],
    &["tiling"],
    &["design", "relief"],
    &["measure"],
    &["export", "check", "render"],
    &["slice", "host"],
    &["pipeline"],
    &["sweep", "edit"],
    &["cli"],
];

#[test]
fn every_import_runs_down_the_declared_floors() {
    let (folders, _) = graphs();
    let floor = |f: &str| FLOORS.iter().position(|fl| fl.contains(&f));
    let mut wrong = Vec::new();
    for (a, tos) in &folders {
        let Some(fa) = floor(a) else {
            wrong.push(format!("{a} has no floor in FLOORS"));
            continue;
        };
        for b in tos {
            match floor(b) {
                None => wrong.push(format!("{b} has no floor in FLOORS")),
                Some(fb) if fb >= fa => wrong.push(format!(
                    "{a} (floor {fa}) imports {b} (floor {fb}): {}",
                    if fb == fa { "sideways" } else { "upwards" }
                )),
                _ => {}
            }
        }
    }
    wrong.sort();
    wrong.dedup();
    assert!(wrong.is_empty(), "{folders:#?}\n{}", wrong.join("\n"));
}
