//! Saving a pattern into the text it was read from: only the values that
//! changed since then are written, through a format-preserving TOML
//! document, so the file's comments, key order, blank lines and spelling
//! stay as the user wrote them.
//!
//! The change is found three ways: the pattern as read (`base`), the
//! pattern now (`now`), and the file's document. Both patterns are
//! serialized the canonical way; where a value differs, the document's
//! value is replaced (its comments kept), a key that is new is added, and
//! a key that went away is removed. Values left at a default that the
//! file never spelt out are not added. The rules (`[[rules]]`) are
//! matched by content, so adding, removing or moving one keeps the
//! comments of the others with them.
//!
//! The result is read back: when it is not exactly `now` (a file that
//! spells a key another way, say), [`save_text`] says so and gives the
//! canonical text instead, for the caller to keep the old file aside.

use toml_edit::{DocumentMut, Item, Table, TableLike};

use super::Pattern;
use super::load::{parse, to_toml};
use crate::error::Result;

/// The text to save `now` as.
#[derive(Clone, Debug, PartialEq)]
pub enum Saved {
    /// `original` with only the changed values rewritten.
    Kept(String),
    /// The canonical text: the original could not be edited in place
    /// (the reason), and its comments are not in it.
    Canonical(String, String),
}

/// The text that saves `now` into `original`, the file `base` was read
/// from.
pub fn save_text(original: &str, base: &Pattern, now: &Pattern) -> Result<Saved> {
    let canonical =
        |why: &str| -> Result<Saved> { Ok(Saved::Canonical(to_toml(now)?, why.into())) };
    if base == now {
        return Ok(Saved::Kept(original.to_string()));
    }
    let Ok(mut doc) = original.parse::<DocumentMut>() else {
        return canonical("the file is not TOML that can be edited in place");
    };
    let (Some(b), Some(n)) = (as_table(base), as_table(now)) else {
        return canonical("the pattern has no TOML form");
    };
    merge_table(doc.as_table_mut(), &b, &n);
    let text = doc.to_string();
    match parse("saved", &text) {
        Ok(l) if l.pattern == *now => Ok(Saved::Kept(text)),
        _ => canonical("the file spells some values in a way that cannot be edited in place"),
    }
}

fn as_table(p: &Pattern) -> Option<toml::Table> {
    match toml::Value::try_from(p).ok()? {
        toml::Value::Table(t) => Some(t),
        _ => None,
    }
}

/// Bring `doc` from `base` to `now`, key by key.
fn merge_table(doc: &mut dyn TableLike, base: &toml::Table, now: &toml::Table) {
    for (k, nv) in now {
        let bv = base.get(k);
        if bv == Some(nv) {
            continue;
        }
        let empty = toml::Table::new();
        match (bv, nv) {
            // a table: only what changed in it (made when the file had none)
            (b, toml::Value::Table(nt)) if b.is_none_or(|b| b.is_table()) => {
                let bt = b.and_then(|b| b.as_table()).unwrap_or(&empty);
                if doc.get(k).is_none() {
                    let mut t = Table::new();
                    t.set_implicit(true);
                    doc.insert(k, Item::Table(t));
                }
                if let Some(d) = doc.get_mut(k).and_then(|i| i.as_table_like_mut()) {
                    merge_table(d, bt, nt);
                    continue;
                }
                doc.insert(k, item(k, nv));
            }
            (Some(toml::Value::Array(ba)), toml::Value::Array(na))
                if all_tables(ba) && all_tables(na) && is_table_array(doc.get(k)) =>
            {
                if let Some(Item::ArrayOfTables(d)) = doc.get_mut(k) {
                    merge_tables(d, ba, na, k);
                }
            }
            _ => set_value(doc, k, nv),
        }
    }
    let gone: Vec<String> = base
        .keys()
        .filter(|k| !now.contains_key(*k))
        .cloned()
        .collect();
    for k in gone {
        doc.remove(&k);
    }
}

/// Replace or add a plain value, keeping the comments around the old one.
fn set_value(doc: &mut dyn TableLike, k: &str, v: &toml::Value) {
    let new = item(k, v);
    match (doc.get_mut(k), new) {
        (Some(Item::Value(old)), Item::Value(mut nv)) => {
            *nv.decor_mut() = old.decor().clone();
            *old = nv;
        }
        (_, new) => {
            doc.insert(k, new);
        }
    }
}

fn all_tables(a: &[toml::Value]) -> bool {
    !a.is_empty() && a.iter().all(|v| v.is_table())
}

fn is_table_array(i: Option<&Item>) -> bool {
    matches!(i, Some(Item::ArrayOfTables(_)))
}

/// An array of tables (the rules) from `base` to `now`: the entries equal
/// in both are matched in order (a longest common subsequence); between
/// two matches, entries pair up one by one and change in place, and what
/// is left over is removed or added.
fn merge_tables(
    doc: &mut toml_edit::ArrayOfTables,
    base: &[toml::Value],
    now: &[toml::Value],
    key: &str,
) {
    if doc.len() != base.len() {
        // not the file's entries: replace them whole
        if let Item::ArrayOfTables(a) = item(key, &toml::Value::Array(now.to_vec())) {
            *doc = a;
        }
        return;
    }
    let pairs = common(base, now);
    let old: Vec<Table> = doc.iter().cloned().collect();
    let mut out = toml_edit::ArrayOfTables::new();
    let (mut i, mut j) = (0, 0);
    let emit_gap =
        |i0: usize, i1: usize, j0: usize, j1: usize, out: &mut toml_edit::ArrayOfTables| {
            for d in 0..(j1 - j0) {
                if i0 + d < i1 {
                    let mut t = old[i0 + d].clone();
                    if let (Some(b), Some(n)) = (base[i0 + d].as_table(), now[j0 + d].as_table()) {
                        merge_table(&mut t, b, n);
                    }
                    out.push(t);
                } else {
                    out.push(fresh_table(&now[j0 + d]));
                }
            }
        };
    for &(bi, nj) in &pairs {
        emit_gap(i, bi, j, nj, &mut out);
        out.push(old[bi].clone());
        (i, j) = (bi + 1, nj + 1);
    }
    emit_gap(i, base.len(), j, now.len(), &mut out);
    *doc = out;
}

/// The index pairs of a longest common subsequence of equal entries.
fn common(a: &[toml::Value], b: &[toml::Value]) -> Vec<(usize, usize)> {
    let (n, m) = (a.len(), b.len());
    let mut l = vec![vec![0usize; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            l[i][j] = if a[i] == b[j] {
                l[i + 1][j + 1] + 1
            } else {
                l[i + 1][j].max(l[i][j + 1])
            };
        }
    }
    let (mut i, mut j, mut out) = (0, 0, Vec::new());
    while i < n && j < m {
        if a[i] == b[j] {
            out.push((i, j));
            i += 1;
            j += 1;
        } else if l[i + 1][j] >= l[i][j + 1] {
            i += 1;
        } else {
            j += 1;
        }
    }
    out
}

/// A value as the document item the canonical text gives it. Its tables
/// have no place of their own in the document: each is written after the
/// table before it, where it is inserted.
fn item(key: &str, v: &toml::Value) -> Item {
    let mut t = toml::Table::new();
    t.insert(key.to_string(), v.clone());
    let mut item = toml::to_string(&t)
        .ok()
        .and_then(|s| s.parse::<DocumentMut>().ok())
        .and_then(|mut d| d.as_table_mut().remove(key))
        .unwrap_or(Item::None);
    unplace(&mut item);
    item
}

fn unplace(item: &mut Item) {
    match item {
        Item::Table(t) => unplace_table(t),
        Item::ArrayOfTables(a) => a.iter_mut().for_each(unplace_table),
        _ => {}
    }
}

fn unplace_table(t: &mut Table) {
    t.set_position(None);
    for (_, i) in t.iter_mut() {
        unplace(i);
    }
}

/// A new entry of an array of tables, a blank line above it.
fn fresh_table(v: &toml::Value) -> Table {
    let mut t = match item("x", &toml::Value::Array(vec![v.clone()])) {
        Item::ArrayOfTables(a) => a.get(0).cloned().unwrap_or_default(),
        _ => Table::new(),
    };
    t.decor_mut().set_prefix("\n");
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    const COMMENTED: &str = "# a hand-written pattern\nname = \"kept\" # the title\n\n\
        [primitive]\n# the unit\nshape = \"square\"\nsize = 10.0 # mm\npaint = \"fill\"\n\n\
        # first rule\n[[rules]]\nrule = \"rotate\"\nangle = 15.0 # degrees\n\n\
        # second rule\n[[rules]]\nrule = \"scale\"\nfactor = 0.8\n\n\
        [tiling]\ngap = 2.0 # between tiles\n";

    fn pattern(text: &str) -> Pattern {
        parse("t.toml", text).unwrap().pattern
    }

    fn kept(original: &str, base: &Pattern, now: &Pattern) -> String {
        match save_text(original, base, now).unwrap() {
            Saved::Kept(t) => t,
            Saved::Canonical(_, why) => panic!("not kept: {why}"),
        }
    }

    #[test]
    fn one_edited_value_changes_one_line() {
        let base = pattern(COMMENTED);
        let mut now = base.clone();
        now.primitive.size = Some(12.5);
        let text = kept(COMMENTED, &base, &now);
        let (a, b): (Vec<_>, Vec<_>) = (COMMENTED.lines().collect(), text.lines().collect());
        assert_eq!(a.len(), b.len(), "{text}");
        let changed: Vec<_> = a.iter().zip(&b).filter(|(x, y)| x != y).collect();
        assert_eq!(changed.len(), 1, "{text}");
        assert_eq!(*changed[0].1, "size = 12.5 # mm");
        assert_eq!(pattern(&text), now);
    }

    #[test]
    fn unchanged_defaults_are_not_written_and_a_new_section_holds_only_the_change() {
        let base = pattern(COMMENTED);
        let mut now = base.clone();
        now.relief.height = 3.0;
        let text = kept(COMMENTED, &base, &now);
        assert!(text.starts_with(COMMENTED), "{text}");
        let added = &text[COMMENTED.len()..];
        assert!(
            added.contains("[relief]") && added.contains("height = 3.0"),
            "{added}"
        );
        assert_eq!(
            added.lines().filter(|l| l.contains('=')).count(),
            1,
            "{added}"
        );
        assert_eq!(pattern(&text), now);
    }

    #[test]
    fn rules_keep_their_comments_when_one_is_added_removed_or_edited() {
        let base = pattern(COMMENTED);
        // a rule added in front
        let mut now = base.clone();
        now.rules.insert(0, now.rules[1].clone());
        let text = kept(COMMENTED, &base, &now);
        assert_eq!(pattern(&text), now);
        for c in [
            "# first rule",
            "# second rule",
            "# degrees",
            "# the unit",
            "# mm",
        ] {
            assert!(text.contains(c), "{c} lost:\n{text}");
        }
        // the first removed: its comment goes with it, the other's stays
        let mut now = base.clone();
        now.rules.remove(0);
        let text = kept(COMMENTED, &base, &now);
        assert_eq!(pattern(&text), now);
        assert!(
            !text.contains("# first rule") && text.contains("# second rule"),
            "{text}"
        );
        // the first edited: its comments stay
        let text = kept(
            COMMENTED,
            &base,
            &pattern(&COMMENTED.replace("angle = 15.0", "angle = 20.0")),
        );
        assert!(
            text.contains("angle = 20.0 # degrees") && text.contains("# first rule"),
            "{text}"
        );
    }

    #[test]
    fn nothing_changed_is_the_file_itself() {
        let base = pattern(COMMENTED);
        assert_eq!(
            save_text(COMMENTED, &base, &base).unwrap(),
            Saved::Kept(COMMENTED.into())
        );
    }
}
