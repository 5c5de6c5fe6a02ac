//! Parameter sweeps: a grid of variants of one pattern, each built,
//! measured ([`crate::measure::metrics`]) and checked ([`crate::check`]), as CSV
//! rows. This is Figure 5's comparison by eye, done systematically.
//!
//! A setting is `KEY=VALUES`:
//! - KEY is `SECTION.FIELD` (`tiling.gap`, `relief.height`,
//!   `primitive.size`, `tiling.fabric.size`...), `RULE.FIELD` for the
//!   first rule of that kind (`repeat.count`, `rotate.angle`), or
//!   `rules.N.FIELD` for rule N counted from 1. `repeat.angle` is
//!   `repeat.rotate`.
//! - VALUES is a list `6,8,10` or an inclusive range `START:STOP:STEP`
//!   (`7:82:5`).
//!
//! Variants are the cartesian product of the settings, the first setting
//! varying slowest. Each is the pattern's TOML with the values put in and
//! loaded (so validated) like a file.

use crate::error::{Error, Key, Result};
use crate::pattern::load::{self, Loaded};

pub mod gallery;
mod run;
pub mod shard;

pub(crate) use run::value_text;
pub use run::{COLUMNS, Columns, Options, Row, SLICE_COLUMNS, SliceWith, cells, csv, run, run_one};
pub use shard::{MAX_TOTAL, Shard};

/// Most variants one run (or one shard) of a sweep may have.
pub const MAX_VARIANTS: usize = 10_000;

/// One `--set`.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// As the user wrote it.
    pub key: String,
    /// Where it goes in the TOML document.
    pub path: Vec<Key>,
    pub values: Vec<toml::Value>,
}

fn bad(setting: &str, message: String, help: &str) -> Error {
    Error::usage(format!("--set {setting}"), message, help)
}

const KEY_HELP: &str = "KEY is SECTION.FIELD (tiling.gap, relief.height, primitive.size), RULE.FIELD (repeat.count) or rules.N.FIELD (N from 1)";

/// Parse one `KEY=VALUES` against the pattern's document.
pub fn parse_setting(arg: &str, doc: &toml::Table) -> Result<Setting> {
    let (key, vals) = arg.split_once('=').ok_or_else(|| {
        bad(
            arg,
            "a setting is KEY=VALUES".into(),
            "e.g. --set repeat.count=6,8,10 or --set repeat.angle=7:82:5",
        )
    })?;
    let parts: Vec<&str> = key.split('.').collect();
    let sections = ["primitive", "tiling", "relief", "print", "quality"];
    let rules = doc.get("rules").and_then(|r| r.as_array());
    let rule_name = |r: &toml::Value| r.get("rule").and_then(|n| n.as_str()).map(String::from);
    let mut path: Vec<Key> = Vec::new();
    let rest: &[&str] = if parts.len() >= 2 && sections.contains(&parts[0]) {
        path.push(Key::Field(parts[0].into()));
        &parts[1..]
    } else if parts.len() >= 3 && parts[0] == "rules" {
        let n: usize = parts[1].parse().ok().filter(|n| *n >= 1).ok_or_else(|| {
            bad(
                arg,
                format!("{:?} is not a rule number", parts[1]),
                KEY_HELP,
            )
        })?;
        let count = rules.map_or(0, |r| r.len());
        if n > count {
            return Err(bad(
                arg,
                format!("the stack has {count} rules, there is no rule {n}"),
                KEY_HELP,
            ));
        }
        path.push(Key::Field("rules".into()));
        path.push(Key::Index(n - 1));
        &parts[2..]
    } else if parts.len() >= 2 {
        let found = rules.and_then(|r| {
            r.iter()
                .position(|x| rule_name(x).as_deref() == Some(parts[0]))
        });
        match found {
            Some(i) => {
                path.push(Key::Field("rules".into()));
                path.push(Key::Index(i));
            }
            None => {
                let names: Vec<String> = rules
                    .map(|r| r.iter().filter_map(rule_name).collect())
                    .unwrap_or_default();
                return Err(bad(
                    arg,
                    format!("no section or rule called {:?}", parts[0]),
                    &format!(
                        "{KEY_HELP}; this pattern's rules: {}",
                        if names.is_empty() {
                            "none".into()
                        } else {
                            names.join(", ")
                        }
                    ),
                ));
            }
        }
        &parts[1..]
    } else {
        return Err(bad(arg, format!("{key:?} names no field"), KEY_HELP));
    };
    for (k, p) in rest.iter().enumerate() {
        // `repeat.angle` means the repetition's turn, `rotate`
        let is_repeat = matches!(path.as_slice(), [Key::Field(r), Key::Index(i)]
            if r == "rules" && rules.and_then(|x| x.get(*i)).and_then(rule_name).as_deref() == Some("repeat"));
        let name = if *p == "angle" && k == 0 && is_repeat {
            "rotate"
        } else {
            p
        };
        path.push(Key::Field(name.into()));
    }
    let current = get(doc, &path);
    let values = parse_values(arg, vals, current, takes(doc, &path))?;
    if values.len() > MAX_TOTAL {
        return Err(bad(
            arg,
            format!("{} values, more than {MAX_TOTAL}", values.len()),
            "use a coarser step",
        ));
    }
    Ok(Setting {
        key: key.into(),
        path,
        values,
    })
}

fn get<'a>(doc: &'a toml::Table, path: &[Key]) -> Option<&'a toml::Value> {
    let mut cur: Option<&toml::Value> = None;
    for (i, s) in path.iter().enumerate() {
        cur = match (i, s, cur) {
            (0, Key::Field(k), _) => doc.get(k),
            (_, Key::Field(k), Some(v)) => v.get(k),
            (_, Key::Index(n), Some(v)) => v.get(*n),
            _ => None,
        };
    }
    cur
}

fn set(doc: &mut toml::Table, path: &[Key], value: toml::Value) -> bool {
    fn walk(v: &mut toml::Value, path: &[Key], value: toml::Value) -> bool {
        match path {
            [] => {
                *v = value;
                true
            }
            [Key::Field(k), rest @ ..] => match v {
                toml::Value::Table(t) => {
                    if rest.is_empty() {
                        t.insert(k.clone(), value);
                        true
                    } else {
                        let e = t
                            .entry(k.clone())
                            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                        walk(e, rest, value)
                    }
                }
                _ => false,
            },
            [Key::Index(n), rest @ ..] => match v {
                toml::Value::Array(a) => a.get_mut(*n).is_some_and(|e| walk(e, rest, value)),
                _ => false,
            },
        }
    }
    let mut root = toml::Value::Table(std::mem::take(doc));
    let ok = walk(&mut root, path, value);
    if let toml::Value::Table(t) = root {
        *doc = t;
    }
    ok
}

/// What a field takes, by its spec, for a key the file leaves out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Takes {
    Whole,
    Text,
    Number,
}

/// What the field a path names holds, by the field's spec
/// ([`crate::pattern::spec`]): whole numbers, text (a choice or a name,
/// such as `print.material`) or numbers; an array field's elements count.
fn takes(doc: &toml::Table, path: &[Key]) -> Takes {
    use crate::pattern::spec::{Entry, Kind, all_fields};
    let Ok(p) = toml::Value::Table(doc.clone()).try_into::<crate::Pattern>() else {
        return Takes::Number;
    };
    let key = |rest: &[Key]| -> String {
        let keys: Vec<&str> = rest
            .iter()
            .filter_map(|s| match s {
                Key::Field(k) => Some(k.as_str()),
                Key::Index(_) => None,
            })
            .collect();
        keys.join(".")
    };
    let (entry, field) = match path {
        [Key::Field(r), Key::Index(i), rest @ ..] if r == "rules" => (Entry::Rule(*i), key(rest)),
        [Key::Field(s), rest @ ..] => match s.as_str() {
            "primitive" => (Entry::Primitive, key(rest)),
            "tiling" => (Entry::Tiling, key(rest)),
            "relief" => (Entry::Relief, key(rest)),
            "print" => (Entry::Print, key(rest)),
            _ => return Takes::Number,
        },
        _ => return Takes::Number,
    };
    let found = all_fields(entry, &p).into_iter().find(|f| {
        f.path == field
            || f.path
                .strip_prefix(&field)
                .is_some_and(|r| r.starts_with('.'))
    });
    match found.map(|f| f.kind) {
        Some(Kind::Num { int: true, .. }) => Takes::Whole,
        Some(Kind::Choice(_) | Kind::Text) => Takes::Text,
        _ => Takes::Number,
    }
}

fn parse_values(
    arg: &str,
    text: &str,
    current: Option<&toml::Value>,
    takes: Takes,
) -> Result<Vec<toml::Value>> {
    let integer = matches!(current, Some(toml::Value::Integer(_)))
        || (current.is_none() && takes == Takes::Whole);
    let string = matches!(current, Some(toml::Value::String(_)))
        || (current.is_none() && takes == Takes::Text);
    let number = |s: &str| -> Result<f64> {
        s.trim().parse::<f64>().map_err(|_| {
            bad(
                arg,
                format!("{:?} is not a number", s.trim()),
                "VALUES is a list like 6,8,10 or a range START:STOP:STEP like 7:82:5",
            )
        })
    };
    let mut nums: Vec<f64> = Vec::new();
    if string {
        return Ok(text
            .split(',')
            .map(|s| toml::Value::String(s.trim().into()))
            .collect());
    }
    if text.contains(':') {
        let p: Vec<&str> = text.split(':').collect();
        if p.len() != 3 {
            return Err(bad(
                arg,
                format!("{text:?} is not START:STOP:STEP"),
                "e.g. 7:82:5 gives 7, 12, ..., 82",
            ));
        }
        let (a, b, s) = (number(p[0])?, number(p[1])?, number(p[2])?);
        if s <= 0.0 || b < a {
            return Err(bad(
                arg,
                format!("the range {text} is empty"),
                "START ≤ STOP and STEP > 0",
            ));
        }
        let n = ((b - a) / s + crate::geom::tol::SAME).floor() as usize + 1;
        if n > MAX_TOTAL {
            return Err(bad(
                arg,
                format!("{n} values, more than {MAX_TOTAL}"),
                "use a coarser step",
            ));
        }
        nums.extend((0..n).map(|k| a + s * k as f64));
    } else {
        for s in text.split(',') {
            nums.push(number(s)?);
        }
    }
    nums.iter()
        .map(|x| {
            if integer {
                if x.fract().abs() > crate::geom::tol::SAME {
                    return Err(bad(
                        arg,
                        format!("{x} is not a whole number"),
                        "this field takes whole numbers",
                    ));
                }
                Ok(toml::Value::Integer(x.round() as i64))
            } else {
                // round away binary noise from the range arithmetic
                Ok(toml::Value::Float((x * 1e9).round() / 1e9))
            }
        })
        .collect()
}

/// One variant's values, in setting order.
pub type Values = Vec<toml::Value>;

/// How many variants the settings make: their values' counts multiplied,
/// at most [`shard::MAX_TOTAL`].
pub fn total(settings: &[Setting]) -> Result<usize> {
    let total = settings
        .iter()
        .try_fold(1usize, |a, s| a.checked_mul(s.values.len()))
        .filter(|t| *t <= MAX_TOTAL);
    total.ok_or_else(|| {
        bad(
            &keys(settings),
            format!("more than {MAX_TOTAL} variants"),
            "sweep fewer values at once",
        )
    })
}

fn keys(settings: &[Setting]) -> String {
    settings
        .iter()
        .map(|s| s.key.clone())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Variant `i`'s values: `i` in a mixed radix, the last setting fastest.
pub fn values_at(settings: &[Setting], mut i: usize) -> Values {
    let mut out: Values = Vec::with_capacity(settings.len());
    for s in settings.iter().rev() {
        let n = s.values.len().max(1);
        out.push(s.values[i % n].clone());
        i /= n;
    }
    out.reverse();
    out
}

/// The variants of `shard` (every one for [`Shard::WHOLE`]), each with its
/// index among all: every combination, the first setting slowest. A shard
/// holds at most [`MAX_VARIANTS`].
pub fn grid(settings: &[Setting], shard: Shard) -> Result<Vec<(usize, Values)>> {
    let total = total(settings)?;
    let count = shard.count(total);
    if count > MAX_VARIANTS {
        let least = total.div_ceil(MAX_VARIANTS);
        return Err(bad(
            &keys(settings),
            if shard == Shard::WHOLE {
                format!("{total} variants, more than {MAX_VARIANTS} in one run")
            } else {
                format!(
                    "{total} variants, {count} in shard {shard}: more than {MAX_VARIANTS} in one shard"
                )
            },
            &format!(
                "sweep fewer values, or cut the sweep into at least {least} shards (--shard K/{least}) and merge their files (--merge)"
            ),
        ));
    }
    Ok(shard
        .indices(total)
        .map(|i| (i, values_at(settings, i)))
        .collect())
}

/// The pattern of one variant, loaded and validated.
pub fn variant(
    base: &Loaded,
    settings: &[Setting],
    values: &Values,
    index: usize,
) -> Result<Loaded> {
    let mut doc: toml::Table = toml::from_str(&base.source.text)
        .map_err(|e| Error::Internal(format!("re-reading the pattern: {e}")))?;
    for (s, v) in settings.iter().zip(values) {
        if !set(&mut doc, &s.path, v.clone()) {
            return Err(bad(
                &s.key,
                format!("{} cannot be set here", s.key),
                KEY_HELP,
            ));
        }
    }
    let text = toml::to_string(&doc).map_err(|e| Error::Internal(e.to_string()))?;
    let label: Vec<String> = settings
        .iter()
        .zip(values)
        .map(|(s, v)| format!("{}={v}", s.key))
        .collect();
    let mut l = load::parse(
        &format!(
            "{} [variant {index}: {}]",
            base.source.file,
            label.join(" ")
        ),
        &text,
    )?;
    // the base's pictures, for image fields that read the same file
    for (v, b) in l
        .pattern
        .tiling
        .vary
        .iter_mut()
        .zip(&base.pattern.tiling.vary)
    {
        if v.file == b.file {
            v.image = b.image.clone();
        }
    }
    // and its garment piece, for a fabric that reads the same part of
    // the same file at the same tolerance; read afresh otherwise
    let same_tol = l.pattern.quality.tolerance == base.pattern.quality.tolerance;
    let (f, b) = (&mut l.pattern.tiling.fabric, &base.pattern.tiling.fabric);
    if f.shape.is_piece() {
        if same_tol
            && (f.shape, &f.file, &f.layer, &f.id, f.scale)
                == (b.shape, &b.file, &b.layer, &b.id, b.scale)
        {
            f.piece = b.piece.clone();
        } else {
            let dir = std::path::Path::new(&base.source.file).parent();
            let problems = load::read_files(&mut l.pattern, dir);
            if !problems.is_empty() {
                return Err(l.source.error(&problems, Some(&l.pattern)));
            }
        }
    }
    Ok(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_absent_from_the_file_takes_whole_numbers_where_its_spec_says() {
        let doc: toml::Table = toml::from_str(crate::pattern::DEFAULT_SOURCE).unwrap();
        let values = |arg: &str| parse_setting(arg, &doc).unwrap().values;
        // the default is a square: no `sides`, which the spec steps as a
        // whole number; the tiling's count is two whole numbers
        assert_eq!(values("primitive.sides=5,6")[0], toml::Value::Integer(5));
        assert_eq!(values("tiling.count=3")[0], toml::Value::Integer(3));
        // a loft's taper is a number, though the default is extruded
        assert_eq!(values("relief.top_scale=1,2")[0], toml::Value::Float(1.0));
        assert!(parse_setting("primitive.sides=5.5", &doc).is_err());
        // and a name the file leaves out is text: the material to print in
        assert_eq!(
            values("print.material=pla,tpu"),
            [
                toml::Value::String("pla".into()),
                toml::Value::String("tpu".into())
            ]
        );
    }

    /// Variant i's values are the i-th of the cartesian product, the first
    /// setting slowest; a shard takes every N-th; and the cap is one run's
    /// (or one shard's), not the sweep's.
    #[test]
    fn variants_count_in_a_mixed_radix_and_shards_share_the_cap() {
        let doc: toml::Table = toml::from_str(crate::pattern::DEFAULT_SOURCE).unwrap();
        let settings = [
            parse_setting("tiling.gap=1,2", &doc).unwrap(),
            parse_setting("relief.height=1:3:1", &doc).unwrap(),
        ];
        let mut product = Vec::new();
        for a in &settings[0].values {
            for b in &settings[1].values {
                product.push(vec![a.clone(), b.clone()]);
            }
        }
        let all = grid(&settings, Shard::WHOLE).unwrap();
        assert_eq!(all.len(), 6);
        for (k, (i, v)) in all.iter().enumerate() {
            assert_eq!((*i, v), (k, &product[k]));
        }
        let second: Vec<usize> = grid(&settings, Shard { k: 2, n: 4 })
            .unwrap()
            .into_iter()
            .map(|x| x.0)
            .collect();
        assert_eq!(second, [1, 5]);
        // 20,000 variants: too many for one run, not for one of two shards
        let big = [
            parse_setting("tiling.gap=1:200:1", &doc).unwrap(),
            parse_setting("relief.height=1:100:1", &doc).unwrap(),
        ];
        assert!(grid(&big, Shard::WHOLE).is_err());
        assert!(grid(&big, Shard { k: 1, n: 3 }).is_ok_and(|g| g.len() == 6667));
        assert!(grid(&big, Shard { k: 2, n: 2 }).is_ok_and(|g| g[0].0 == 1));
    }

    /// A failed variant's error, with commas, quotes and line breaks (a
    /// located error's help is on a line of its own), reads back from the
    /// CSV as one field, the same text.
    #[test]
    fn an_error_with_commas_quotes_and_line_breaks_is_one_field() {
        let why = "error: a.toml:3:1: rule 1 (repeat): count = \"x\", not a number\r\n  help: count = 1 to 500";
        let settings = [Setting {
            key: "repeat.count".into(),
            path: Vec::new(),
            values: Vec::new(),
        }];
        let rows = [Row {
            index: 0,
            values: vec!["x".into()],
            tiles: 0,
            metrics: None,
            report: None,
            sliced: None,
            error: Some(why.into()),
        }];
        let text = csv(&settings, &rows, Columns::default());
        let mut r = ::csv::Reader::from_reader(text.as_bytes());
        let head = r.headers().unwrap().clone();
        assert_eq!(head.len(), 2 + Columns::default().names().len());
        let rec: Vec<::csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(rec.len(), 1);
        assert_eq!(rec[0].len(), head.len());
        assert_eq!(&rec[0][head.len() - 1], why);
        assert_eq!(&rec[0][head.len() - 2], "error");
    }
}
