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

pub mod gallery;
pub mod shard;

pub use shard::{MAX_TOTAL, Shard};

/// Most variants one run (or one shard) of a sweep may have.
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
fn takes(doc: &toml::Table, path: &[PathStep]) -> Takes {
    use crate::pattern::spec::{Entry, Kind, all_fields};
    let Ok(p) = toml::Value::Table(doc.clone()).try_into::<crate::Pattern>() else {
        return Takes::Number;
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
        let n = ((b - a) / s + 1e-9).floor() as usize + 1;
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

/// The outcome of one variant.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub index: usize,
    pub values: Vec<String>,
    pub tiles: usize,
    pub metrics: Option<Metrics>,
    pub report: Option<Report>,
    /// The slicer's figures (`--slice`).
    pub sliced: Option<pipeline::Sliced>,
    /// Why the variant could not be built (or sliced).
    pub error: Option<String>,
}

impl Row {
    pub fn printable(&self) -> Option<bool> {
        self.report.as_ref().map(|r| r.is_clean())
    }
}

pub(crate) fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// What a sweep does to each variant beyond building, measuring and
/// checking it.
#[derive(Clone, Copy, Default)]
pub struct Options<'a> {
    /// Slice it with its own print settings (`--slice`).
    pub slice: Option<SliceWith<'a>>,
}

/// How a sweep slices.
#[derive(Clone, Copy)]
pub struct SliceWith<'a> {
    pub profiles: &'a crate::profile::Profiles,
    /// Measure the beads against the layers (`--report`).
    pub report: bool,
    /// Where variant i's G-code is written; none keeps only its figures.
    pub gcode: Option<&'a (dyn Fn(usize) -> std::path::PathBuf + Sync)>,
}

/// A slice written to a file: failed to write, or failed.
enum Failed {
    Io(std::io::Error),
    Other(Error),
}

impl From<std::io::Error> for Failed {
    fn from(e: std::io::Error) -> Self {
        Failed::Io(e)
    }
}

impl From<Error> for Failed {
    fn from(e: Error) -> Self {
        Failed::Other(e)
    }
}

fn first_line(e: &Error) -> String {
    e.to_string().lines().next().unwrap_or("").to_string()
}

/// Build, measure and check one variant, and slice it if asked.
pub fn run_one(l: &Loaded, index: usize, values: &Values, o: &Options) -> Row {
    let values: Vec<String> = values.iter().map(value_text).collect();
    let mut row = Row {
        index,
        values,
        tiles: 0,
        metrics: None,
        report: None,
        sliced: None,
        error: None,
    };
    let built = (|| -> Result<_> {
        let b = design::build(l)?;
        let (m, report) = pipeline::checked(l, &b, None)?;
        Ok((b, m, report))
    })();
    let (b, m, report) = match built {
        Ok(x) => x,
        Err(e) => {
            row.error = Some(first_line(&e));
            return row;
        }
    };
    row.tiles = b.layout.tiles.len();
    row.metrics = Some(metrics::metrics(&l.pattern, &b, &m));
    row.report = Some(report);
    if let Some(w) = o.slice {
        let sliced = match w.gcode {
            Some(path) => {
                let at = path(index);
                crate::files::write_atomic_with(&at, |f| {
                    let sink = std::io::BufWriter::with_capacity(1 << 20, f);
                    let (s, sink) = pipeline::slice_into(l, &b, &m, w.profiles, sink, w.report)?;
                    sink.into_inner().map_err(|e| e.into_error())?;
                    Ok::<_, Failed>(s)
                })
                .map_err(|e| match e {
                    Failed::Io(source) => Error::Write { path: at, source },
                    Failed::Other(e) => e,
                })
            }
            None => pipeline::slice_into(
                l,
                &b,
                &m,
                w.profiles,
                pipeline::Discard::default(),
                w.report,
            )
            .map(|(s, _)| s),
        };
        match sliced {
            Ok(s) => row.sliced = Some(s),
            Err(e) => row.error = Some(first_line(&e)),
        }
    }
    row
}

/// Run the variants (each with its index and values) on all cores; `tick`
/// is called after each (from any thread) with the number done.
pub fn run(
    variants: &[Loaded],
    picks: &[(usize, Values)],
    o: &Options,
    tick: &(dyn Fn(usize) + Sync),
) -> Vec<Row> {
    let done = std::sync::atomic::AtomicUsize::new(0);
    variants
        .par_iter()
        .zip(picks.par_iter())
        .map(|(l, (i, v))| {
            let r = run_one(l, *i, v, o);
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
];

/// The slicer's columns (`--slice`), before `error`; the last two only
/// with `--report`.
pub const SLICE_COLUMNS: &[&str] = &[
    "layers",
    "print_time_s",
    "filament_mm",
    "filament_g",
    "overfill_percent",
    "voids_percent",
];

/// Which columns a sweep writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Columns {
    pub slice: bool,
    pub report: bool,
}

impl Columns {
    /// The names after the settings, in order.
    pub fn names(&self) -> Vec<&'static str> {
        let mut v: Vec<&str> = COLUMNS.to_vec();
        if self.slice {
            let n = if self.report { 6 } else { 4 };
            v.extend(&SLICE_COLUMNS[..n]);
        }
        v.push("error");
        v
    }
}

/// One row's cells after the settings, as [`Columns::names`] names them.
pub fn cells(r: &Row, c: Columns) -> Vec<String> {
    let f = |x: f64| format!("{:.6}", x);
    let mut cells = Vec::with_capacity(COLUMNS.len() + 7);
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
        }
        _ => {
            cells.extend(std::iter::repeat_n(String::new(), COLUMNS.len() - 1));
            cells.push("error".into());
        }
    }
    if c.slice {
        match &r.sliced {
            Some(s) => {
                cells.push(s.layers.to_string());
                cells.push(format!("{:.1}", s.time));
                cells.push(format!("{:.3}", s.filament));
                cells.push(format!("{:.4}", s.mass));
                if c.report {
                    let fit = s.fit.unwrap_or_default();
                    cells.push(f(fit.overfill_ratio() * 100.0));
                    cells.push(f(fit.void_ratio() * 100.0));
                }
            }
            None => {
                let n = if c.report { 6 } else { 4 };
                cells.extend(std::iter::repeat_n(String::new(), n));
            }
        }
    }
    cells.push(r.error.clone().unwrap_or_default());
    cells
}

/// The CSV text: a header, then one row per variant (the csv crate
/// quotes what needs quoting: commas, quotes, line breaks).
pub fn csv(settings: &[Setting], rows: &[Row], c: Columns) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head = vec!["variant".to_string()];
    head.extend(settings.iter().map(|s| s.key.clone()));
    head.extend(c.names().iter().map(|c| c.to_string()));
    // writing to memory cannot fail
    let _ = w.write_record(&head);
    for r in rows {
        let mut row = vec![r.index.to_string()];
        row.extend(r.values.iter().cloned());
        row.extend(cells(r, c));
        let _ = w.write_record(&row);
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
