//! How the parameter panel edits a field of the stack (the fields
//! themselves are [`crate::pattern::spec`]): each is a path into the
//! entry's TOML form. Edits go through
//! that form (serialize, change one value, deserialize), so the editor
//! changes exactly what a hand edit of the file would, and serde's and the
//! validator's rules apply unchanged.

use toml::{Table, Value};

use crate::pattern::primitive::ShapeKind;
use crate::pattern::spec::{SHAPE_KEYS, ShapeKey};

pub use crate::pattern::spec::{Entry, Field, Kind, SHAPES, fields, fmt_num};

/// The value at a dotted path.
pub fn get<'a>(t: &'a Table, path: &str) -> Option<&'a Value> {
    let mut parts = path.split('.');
    let mut cur = t.get(parts.next()?)?;
    for k in parts {
        cur = match (cur, k.parse::<usize>()) {
            (Value::Array(a), Ok(i)) => a.get(i)?,
            (Value::Table(t), _) => t.get(k)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// Set (or with `None`, remove) the value at a dotted path. A missing array
/// is made from `fill` (the defaults of its elements); removing an element
/// of an array removes the whole array.
pub fn set(t: &mut Table, path: &str, v: Option<Value>, fill: &[Value]) {
    let parts: Vec<&str> = path.split('.').collect();
    set_in(t, &parts, v, fill);
}

fn set_in(t: &mut Table, parts: &[&str], v: Option<Value>, fill: &[Value]) {
    let (k, rest) = (parts[0], &parts[1..]);
    if rest.is_empty() {
        match v {
            Some(v) => {
                t.insert(k.to_string(), v);
            }
            None => {
                t.remove(k);
            }
        }
        return;
    }
    if let Ok(i) = rest[0].parse::<usize>()
        && rest.len() == 1
    {
        match v {
            None => {
                t.remove(k);
            }
            Some(v) => {
                let a = t
                    .entry(k.to_string())
                    .or_insert_with(|| Value::Array(fill.to_vec()));
                if let Value::Array(a) = a {
                    while a.len() <= i {
                        a.push(fill.get(a.len()).cloned().unwrap_or(Value::Float(0.0)));
                    }
                    a[i] = v;
                }
            }
        }
        return;
    }
    let sub = t
        .entry(k.to_string())
        .or_insert_with(|| Value::Table(Table::new()));
    if let Value::Table(s) = sub {
        set_in(s, rest, v, fill);
    }
}

/// Parse a typed value as TOML (`5`, `"x"`, `[1, 2]`, `true`).
/// A bare word that is not TOML (`center`) is a string; `""` is nothing.
pub fn parse_value(s: &str) -> Option<Value> {
    if s.is_empty() {
        return None;
    }
    match toml::from_str::<Table>(&format!("v = {s}")) {
        Ok(t) => t.get("v").cloned(),
        Err(_) => Some(Value::String(s.to_string())),
    }
}

/// A value for showing: numbers without float noise, strings bare.
pub fn show(v: &Value) -> String {
    match v {
        Value::Float(f) => fmt_num(*f),
        Value::Integer(i) => i.to_string(),
        Value::String(s) => s.clone(),
        Value::Boolean(b) => if *b { "on" } else { "off" }.into(),
        Value::Array(a) => format!("[{}]", a.iter().map(show).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

fn as_f64(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The value shown for a field: the stored one, or its default, or `None`
/// when it is unset and has no default.
pub fn current(t: &Table, f: &Field) -> Option<Value> {
    get(t, f.path).cloned().or_else(|| f.default.value())
}

/// The fill used to create a missing array around `f` (its siblings'
/// defaults, read from the other fields of the entry).
fn fill_for(f: &Field, all: &[Field], t: &Table) -> Vec<Value> {
    let Some((base, _)) = f.path.rsplit_once('.') else {
        return Vec::new();
    };
    if get(t, base).is_some() {
        return Vec::new();
    }
    (0..8)
        .map_while(|i| {
            let p = format!("{base}.{i}");
            all.iter().find(|g| g.path == p).map(|g| {
                let v = g.default.value().unwrap_or(Value::Float(0.0));
                to_kind(&v, &g.kind).unwrap_or(v)
            })
        })
        .collect()
}

/// Convert a number to the TOML type its field stores.
fn to_kind(v: &Value, k: &Kind) -> Option<Value> {
    match k {
        Kind::Num { int: true, .. } => as_f64(v).map(|f| Value::Integer(f.round() as i64)),
        Kind::Num { int: false, .. } => as_f64(v).map(Value::Float),
        _ => Some(v.clone()),
    }
}

/// A change to one field.
#[derive(Clone, Debug, PartialEq)]
pub enum Change {
    /// Step a number by `steps` (coarse) or a choice by `steps` options,
    /// or flip a switch.
    Nudge { steps: i32, fine: bool },
    /// Set from typed text.
    Typed(String),
    /// Back to the default (remove the key).
    Clear,
}

/// Apply a change to field `f` of an entry's table. Errors say what would
/// be valid.
pub fn change(t: &mut Table, f: &Field, all: &[Field], c: &Change) -> Result<(), String> {
    let fill = fill_for(f, all, t);
    let cur = current(t, f);
    let new: Option<Value> = match (c, &f.kind) {
        (Change::Clear, _) => None,
        (
            Change::Nudge { steps, fine },
            Kind::Num {
                coarse,
                fine: fs,
                min,
                max,
                int,
            },
        ) => {
            let base = cur.as_ref().and_then(as_f64).unwrap_or(min.max(0.0));
            let step = if *fine { *fs } else { *coarse };
            // snap to the step's grid so repeated nudges stay round
            let mut x = base + step * *steps as f64;
            let q = (x / fs).round() * fs;
            if (q - x).abs() < fs * crate::geom::tol::ON_STEP {
                x = q;
            }
            x = (x * 1e6).round() / 1e6;
            let x = x.clamp(*min, *max);
            Some(if *int {
                Value::Integer(x.round() as i64)
            } else {
                Value::Float(x)
            })
        }
        (Change::Nudge { steps, .. }, Kind::Choice(opts)) => {
            let i = cur
                .as_ref()
                .and_then(|v| v.as_str())
                .and_then(|s| opts.iter().position(|o| *o == s));
            let n = opts.len() as i32;
            let j = match i {
                Some(i) => (i as i32 + steps).rem_euclid(n),
                None if *steps >= 0 => 0,
                None => n - 1,
            };
            Some(Value::String(opts[j as usize].to_string()))
        }
        (Change::Nudge { .. }, Kind::Bool) => {
            let b = cur.as_ref().and_then(|v| v.as_bool()).unwrap_or(false);
            Some(Value::Boolean(!b))
        }
        (Change::Nudge { .. }, Kind::Text) => return Err("type a value: press Enter".into()),
        (Change::Typed(s), k) => Some(typed(s.trim(), f, k)?),
    };
    if let (Some(Value::String(s)), Kind::Text) = (&new, &f.kind)
        && s.is_empty()
    {
        set(t, f.path, None, &fill);
        return Ok(());
    }
    set(t, f.path, new, &fill);
    Ok(())
}

fn typed(s: &str, f: &Field, k: &Kind) -> Result<Value, String> {
    match k {
        Kind::Num { min, max, int, .. } => {
            let x: f64 = s.parse().map_err(|_| {
                format!(
                    "`{s}` is not a number; {} takes {} to {}",
                    f.path,
                    fmt_num(*min),
                    fmt_num(*max)
                )
            })?;
            if !x.is_finite() || x < *min || x > *max {
                return Err(format!(
                    "{} = {s} is out of range: {} to {}",
                    f.path,
                    fmt_num(*min),
                    fmt_num(*max)
                ));
            }
            if *int && x.fract() != 0.0 {
                return Err(format!("{} takes a whole number", f.path));
            }
            Ok(if *int {
                Value::Integer(x as i64)
            } else {
                Value::Float(x)
            })
        }
        Kind::Bool => match s {
            "on" | "true" | "yes" | "1" => Ok(Value::Boolean(true)),
            "off" | "false" | "no" | "0" => Ok(Value::Boolean(false)),
            _ => Err(format!("{} is on or off", f.path)),
        },
        Kind::Choice(opts) => {
            if opts.contains(&s) {
                Ok(Value::String(s.into()))
            } else if f.path.ends_with("pivot")
                && let Some(v @ Value::Array(_)) = parse_value(s)
            {
                Ok(v)
            } else {
                Err(format!("{} is one of: {}", f.path, opts.join(", ")))
            }
        }
        Kind::Text => Ok(Value::String(s.into())),
    }
}

/// The keys that only some shapes take; switching the shape drops the ones
/// the new shape does not take and gives the ones it needs.
pub fn reshape(t: &mut Table, prefix: &str, kind: &str) {
    let sub: &mut Table = if prefix.is_empty() {
        t
    } else {
        match t.get_mut(prefix) {
            Some(Value::Table(s)) => s,
            _ => return,
        }
    };
    // the keys of the spec's table that the new shape does not take go;
    // those it is built from come with the panel's defaults
    let shape = ShapeKind::named(kind);
    let takes = |k: &ShapeKey| shape.is_some_and(|s| k.applies_to(s));
    for k in SHAPE_KEYS.iter().filter(|k| !takes(k)) {
        sub.remove(k.key);
    }
    for k in SHAPE_KEYS.iter().filter(|k| takes(k)) {
        if let Some(v) = k.start() {
            sub.entry(k.key).or_insert(v);
        }
    }
    if kind == "tile" {
        // the tile takes its place and size from its tiling
        for k in ["size", "center", "rotation", "from", "to"] {
            sub.remove(k);
        }
    } else if prefix.is_empty()
        && !["size", "from", "vertices"]
            .iter()
            .any(|k| sub.contains_key(*k))
    {
        // the primitive, from the tile back to a shape that needs a size
        sub.insert("size".into(), Value::Float(10.0));
    }
}

/// The type an isohedral tiling starts from in the editor: squares of
/// J edges, two parameters to move.
pub const FIRST_ISOHEDRAL: i64 = 41;

/// The tiling's keys that only some kinds take; switching the kind drops
/// the ones the new kind does not take, and gives an isohedral tiling a
/// type.
pub fn rekind(t: &mut Table, kind: &str) {
    if kind != "isohedral" {
        for k in ["type", "parameters", "curve"] {
            t.remove(k);
        }
    } else {
        t.entry("type").or_insert(Value::Integer(FIRST_ISOHEDRAL));
    }
    if kind == "lattice" {
        t.remove("edge");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::spec::PRIMITIVE_SHAPES;

    #[test]
    fn switching_the_shape_keeps_the_keys_the_spec_gives_it_and_starts_its_counts() {
        for &kind in PRIMITIVE_SHAPES {
            let shape = ShapeKind::named(kind).unwrap();
            // every shape key set: those the shape takes stay as they were
            let mut t = Table::new();
            for k in SHAPE_KEYS {
                t.insert(k.key.into(), Value::Integer(9));
            }
            t.insert("size".into(), Value::Float(12.0));
            reshape(&mut t, "", kind);
            for k in SHAPE_KEYS {
                let kept = t.get(k.key) == Some(&Value::Integer(9));
                assert_eq!(kept, k.applies_to(shape), "{kind}: {}", k.key);
            }
            // none set: the counts it is built from come with the panel's
            // defaults, an n-gon's 7 sides and a star's 5 points
            let mut t = Table::new();
            t.insert("size".into(), Value::Float(12.0));
            reshape(&mut t, "", kind);
            let started: Vec<(&str, i64)> = SHAPE_KEYS
                .iter()
                .filter_map(|k| Some((k.key, t.get(k.key)?.as_integer()?)))
                .collect();
            let want: &[(&str, i64)] = match kind {
                "ngon" => &[("sides", 7)],
                "star" => &[("points", 5)],
                _ => &[],
            };
            assert_eq!(started, want, "{kind}");
        }
    }
}
