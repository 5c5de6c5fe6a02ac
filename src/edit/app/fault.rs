//! Where a problem lies in the pattern, and its words: the stack entry
//! and field to jump to, and the one line the status bar shows.

use super::fields::{self, Entry};
use crate::error::Problem;
use crate::pattern::Pattern;
use crate::pattern::load::Source;

/// The stack entry and the index of the field in it that a problem's key
/// names: the field whose path is the key's, else the first under it,
/// else the one the key lies under (`tiling.fabric.pieces` is the
/// tiling's `fabric.pieces`; a key that names a whole section selects its
/// first field). None for a key outside the pattern's sections.
pub fn fault_place(p: &Problem, pat: &Pattern) -> Option<(Entry, usize)> {
    use crate::error::Key;
    let (entry, rest) = match p.path.as_slice() {
        [Key::Field(r), Key::Index(i), rest @ ..] if r == "rules" && *i < pat.rules.len() => {
            (Entry::Rule(*i), rest)
        }
        [Key::Field(s), rest @ ..] => (
            match s.as_str() {
                "primitive" => Entry::Primitive,
                "tiling" => Entry::Tiling,
                "relief" => Entry::Relief,
                "print" => Entry::Print,
                _ => return None,
            },
            rest,
        ),
        _ => return None,
    };
    let dotted = rest
        .iter()
        .map(|k| match k {
            Key::Field(f) => f.clone(),
            Key::Index(i) => i.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".");
    let fields = fields::fields(entry, pat);
    let under = |a: &str, b: &str| a.strip_prefix(b).is_some_and(|t| t.starts_with('.'));
    let k = fields
        .iter()
        .position(|f| f.path == dotted)
        .or_else(|| fields.iter().position(|f| under(f.path, &dotted)))
        .or_else(|| fields.iter().position(|f| under(&dotted, f.path)))
        .unwrap_or(0);
    Some((entry, k))
}

/// A problem of an edited pattern in one line, naming the rule.
pub fn describe(p: &crate::error::Problem, pat: &Pattern) -> String {
    let d = Source::new("", "").locate(p, Some(pat));
    let mut s = String::new();
    if let Some((n, name)) = &d.rule {
        s.push_str(&format!("rule {n} ({name}): "));
    } else if let Some(crate::error::Key::Field(f)) = p.path.first() {
        s.push_str(&format!("{f}: "));
    }
    s.push_str(&d.message);
    if let Some(h) = &d.help {
        s.push_str(&format!(" — {h}"));
    }
    s
}
