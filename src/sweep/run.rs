//! What a sweep does to each variant (build, measure, check and, with
//! `--slice`, slice it), in parallel, and the CSV of the outcomes.

use rayon::prelude::*;
use serde::Serialize;

use super::{Setting, Values};
use crate::check::{Kind, Report};
use crate::error::{Error, Result};
use crate::measure::metrics::{self, Metrics};
use crate::pattern::load::Loaded;
use crate::pipeline;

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
    let mut session = pipeline::Session::loaded(l.clone());
    let built = (|| -> Result<_> {
        let b = session.located(pipeline::Session::built)?;
        let (m, report) = session.located(|s| s.checked(None))?;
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
                    let (s, sink) =
                        pipeline::slice::slice_into(&mut session, w.profiles, sink, w.report)?;
                    sink.into_inner().map_err(|e| e.into_error())?;
                    Ok::<_, Failed>(s)
                })
                .map_err(|e| match e {
                    Failed::Io(source) => Error::Write { path: at, source },
                    Failed::Other(e) => e,
                })
            }
            None => pipeline::slice::slice_into(
                &mut session,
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
