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

use rayon::prelude::*;
use serde::Serialize;

use crate::check::{Kind, Report};
use crate::error::{Error, Result};
use crate::measure::metrics::{self, Metrics};
use crate::pattern::load::{self, Loaded};
use crate::{design, pipeline};

/// Most variants a sweep may have.
pub const MAX_VARIANTS: usize = 10_000;

/// One `--set`.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// As the user wrote it.
    pub key: String,
    /// Where it goes in the TOML document.
    pub path: Vec<PathStep>,
    pub values: Vec<toml::Value>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum PathStep {
    Key(String),
    Index(usize),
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
    let mut path: Vec<PathStep> = Vec::new();
    let rest: &[&str] = if parts.len() >= 2 && sections.contains(&parts[0]) {
        path.push(PathStep::Key(parts[0].into()));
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
        path.push(PathStep::Key("rules".into()));
        path.push(PathStep::Index(n - 1));
        &parts[2..]
    } else if parts.len() >= 2 {
        let found = rules.and_then(|r| {
            r.iter()
                .position(|x| rule_name(x).as_deref() == Some(parts[0]))
        });
        match found {
            Some(i) => {
                path.push(PathStep::Key("rules".into()));
                path.push(PathStep::Index(i));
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
        let is_repeat = matches!(path.as_slice(), [PathStep::Key(r), PathStep::Index(i)]
            if r == "rules" && rules.and_then(|x| x.get(*i)).and_then(rule_name).as_deref() == Some("repeat"));
        let name = if *p == "angle" && k == 0 && is_repeat {
            "rotate"
        } else {
            p
        };
        path.push(PathStep::Key(name.into()));
    }
    let current = get(doc, &path);
    let values = parse_values(arg, vals, current, whole_numbers(doc, &path))?;
    if values.len() > MAX_VARIANTS {
        return Err(bad(
            arg,
            format!("{} values, more than {MAX_VARIANTS}", values.len()),
            "use a coarser step",
        ));
    }
    Ok(Setting {
        key: key.into(),
        path,
        values,
    })
}

fn get<'a>(doc: &'a toml::Table, path: &[PathStep]) -> Option<&'a toml::Value> {
    let mut cur: Option<&toml::Value> = None;
    for (i, s) in path.iter().enumerate() {
        cur = match (i, s, cur) {
            (0, PathStep::Key(k), _) => doc.get(k),
            (_, PathStep::Key(k), Some(v)) => v.get(k),
            (_, PathStep::Index(n), Some(v)) => v.get(*n),
            _ => None,
        };
    }
    cur
}

fn set(doc: &mut toml::Table, path: &[PathStep], value: toml::Value) -> bool {
    fn walk(v: &mut toml::Value, path: &[PathStep], value: toml::Value) -> bool {
        match path {
            [] => {
                *v = value;
                true
            }
            [PathStep::Key(k), rest @ ..] => match v {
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
            [PathStep::Index(n), rest @ ..] => match v {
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

/// Whether the field a path names holds whole numbers, by the field's
/// spec ([`crate::pattern::spec`]); an array field's elements count.
fn whole_numbers(doc: &toml::Table, path: &[PathStep]) -> bool {
    use crate::pattern::spec::{Entry, Kind, all_fields};
    let Ok(p) = toml::Value::Table(doc.clone()).try_into::<crate::Pattern>() else {
        return false;
    };
    let key = |rest: &[PathStep]| -> String {
        let keys: Vec<&str> = rest
            .iter()
            .filter_map(|s| match s {
                PathStep::Key(k) => Some(k.as_str()),
                PathStep::Index(_) => None,
            })
            .collect();
        keys.join(".")
    };
    let (entry, field) = match path {
        [PathStep::Key(r), PathStep::Index(i), rest @ ..] if r == "rules" => {
            (Entry::Rule(*i), key(rest))
        }
        [PathStep::Key(s), rest @ ..] => match s.as_str() {
            "primitive" => (Entry::Primitive, key(rest)),
            "tiling" => (Entry::Tiling, key(rest)),
            "relief" => (Entry::Relief, key(rest)),
            "print" => (Entry::Print, key(rest)),
            _ => return false,
        },
        _ => return false,
    };
    all_fields(entry, &p).iter().any(|f| {
        (f.path == field
            || f.path
                .strip_prefix(&field)
                .is_some_and(|r| r.starts_with('.')))
            && matches!(f.kind, Kind::Num { int: true, .. })
    })
}

fn parse_values(
    arg: &str,
    text: &str,
    current: Option<&toml::Value>,
    whole: bool,
) -> Result<Vec<toml::Value>> {
    let integer = matches!(current, Some(toml::Value::Integer(_))) || (current.is_none() && whole);
    let string = matches!(current, Some(toml::Value::String(_)));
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
        let n = ((b - a) / s + 1e-9).floor() as usize + 1;
        if n > MAX_VARIANTS {
            return Err(bad(
                arg,
                format!("{n} values, more than {MAX_VARIANTS}"),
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
                if x.fract().abs() > 1e-9 {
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

/// Every combination, the first setting slowest.
pub fn grid(settings: &[Setting]) -> Result<Vec<Values>> {
    let total: usize = settings.iter().map(|s| s.values.len()).product();
    if total > MAX_VARIANTS {
        return Err(bad(
            &settings
                .iter()
                .map(|s| s.key.clone())
                .collect::<Vec<_>>()
                .join(" "),
            format!("{total} variants, more than {MAX_VARIANTS}"),
            "sweep fewer values at once",
        ));
    }
    let mut out: Vec<Values> = vec![Vec::new()];
    for s in settings {
        out = out
            .into_iter()
            .flat_map(|v| {
                s.values.iter().map(move |x| {
                    let mut w = v.clone();
                    w.push(x.clone());
                    w
                })
            })
            .collect();
    }
    Ok(out)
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

/// The outcome of one variant.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub index: usize,
    pub values: Vec<String>,
    pub tiles: usize,
    pub metrics: Option<Metrics>,
    pub report: Option<Report>,
    /// Why the variant could not be built.
    pub error: Option<String>,
}

impl Row {
    pub fn printable(&self) -> Option<bool> {
        self.report.as_ref().map(|r| r.is_clean())
    }
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Build, measure and check one variant.
pub fn run_one(l: &Loaded, index: usize, values: &Values) -> Row {
    let values: Vec<String> = values.iter().map(value_text).collect();
    let result = (|| -> Result<(usize, Metrics, Report)> {
        let b = design::build(l)?;
        let (m, report) = pipeline::checked(l, &b, None)?;
        Ok((
            b.layout.tiles.len(),
            metrics::metrics(&l.pattern, &b, &m),
            report,
        ))
    })();
    match result {
        Ok((tiles, m, r)) => Row {
            index,
            values,
            tiles,
            metrics: Some(m),
            report: Some(r),
            error: None,
        },
        Err(e) => Row {
            index,
            values,
            tiles: 0,
            metrics: None,
            report: None,
            error: Some(e.to_string().lines().next().unwrap_or("").to_string()),
        },
    }
}

/// Run every variant on all cores; `tick` is called after each (from any
/// thread) with the number done.
pub fn run(variants: &[Loaded], grid: &[Values], tick: &(dyn Fn(usize) + Sync)) -> Vec<Row> {
    let done = std::sync::atomic::AtomicUsize::new(0);
    variants
        .par_iter()
        .zip(grid.par_iter())
        .enumerate()
        .map(|(i, (l, v))| {
            let r = run_one(l, i, v);
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            tick(n);
            r
        })
        .collect()
}

/// The CSV columns after the settings.
pub const COLUMNS: &[&str] = &[
    "tiles",
    "coverage",
    "period_x_mm",
    "period_y_mm",
    "frequency_x_per_mm",
    "frequency_y_per_mm",
    "element_to_gap",
    "protrusion_mm",
    "edge_density_per_mm",
    "islands",
    "sa_mm",
    "sq_mm",
    "sdr_percent",
    "stiffening_0",
    "stiffening_45",
    "stiffening_90",
    "stiffening_135",
    "softest_deg",
    "lockup_x_mm",
    "lockup_y_mm",
    "violations",
    "thickness",
    "gap",
    "radius",
    "bed",
    "island",
    "height",
    "overhang",
    "flex",
    "printable",
    "error",
];

/// The CSV text: a header, then one row per variant (the csv crate
/// quotes what needs quoting: commas, quotes, line breaks).
pub fn csv(settings: &[Setting], rows: &[Row]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head = vec!["variant".to_string()];
    head.extend(settings.iter().map(|s| s.key.clone()));
    head.extend(COLUMNS.iter().map(|c| c.to_string()));
    // writing to memory cannot fail
    let _ = w.write_record(&head);
    let f = |x: f64| format!("{:.6}", x);
    for r in rows {
        let mut cells = vec![r.index.to_string()];
        cells.extend(r.values.iter().cloned());
        match (&r.metrics, &r.report) {
            (Some(m), Some(rep)) => {
                cells.push(r.tiles.to_string());
                cells.push(f(m.coverage));
                cells.push(f(m.period[0]));
                cells.push(f(m.period[1]));
                cells.push(f(m.frequency[0]));
                cells.push(f(m.frequency[1]));
                cells.push(m.element_to_gap.map(f).unwrap_or_default());
                cells.push(f(m.protrusion_height));
                cells.push(f(m.edge_density));
                cells.push(m.islands.to_string());
                cells.push(f(m.sa));
                cells.push(f(m.sq));
                cells.push(f(m.sdr));
                // the bending estimate, where the pattern names its fabric
                match &m.flex {
                    Some(x) => {
                        cells.extend(x.ratios.map(f));
                        cells.push(format!("{}", x.softest[0]));
                        cells.extend(x.lockup_radius.map(|r| r.map(f).unwrap_or_default()));
                    }
                    None => cells.extend(std::iter::repeat_n(String::new(), 7)),
                }
                cells.push(rep.violations.len().to_string());
                for k in Kind::ALL {
                    cells.push(rep.count(k).to_string());
                }
                cells.push(if rep.is_clean() { "yes" } else { "no" }.into());
                cells.push(String::new());
            }
            _ => {
                cells.extend(std::iter::repeat_n(String::new(), COLUMNS.len() - 2));
                cells.push("error".into());
                cells.push(r.error.clone().unwrap_or_default());
            }
        }
        let _ = w.write_record(&cells);
    }
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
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
            error: Some(why.into()),
        }];
        let text = csv(&settings, &rows);
        let mut r = ::csv::Reader::from_reader(text.as_bytes());
        let head = r.headers().unwrap().clone();
        assert_eq!(head.len(), 2 + COLUMNS.len());
        let rec: Vec<::csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(rec.len(), 1);
        assert_eq!(rec[0].len(), head.len());
        assert_eq!(&rec[0][head.len() - 1], why);
        assert_eq!(&rec[0][head.len() - 2], "error");
    }
}
