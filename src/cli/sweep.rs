//! `tessera sweep`: a parameter grid built, measured and checked on all
//! cores, one CSV row per variant.

use std::path::{Path, PathBuf};

use super::flags::SweepArgs;
use super::{Outcome, Progress, loaded, write_out};
use crate::design::build;
use crate::error::Error;
use crate::export::svg;
use crate::files::write_atomic;
use crate::mesh;
use crate::output::{Kind, guard};
use crate::pattern::load::{self, Loaded};
use crate::pipeline::Session;
use crate::sweep::{self, Shard, gallery};
use rayon::prelude::*;

/// `tessera sweep`.
pub fn sweep(a: SweepArgs) -> Result<Outcome, Error> {
    if !a.merge.is_empty() {
        return merge(&a.merge, &a.output, a.force);
    }
    let SweepArgs {
        pattern,
        settings,
        output,
        each,
        shard,
        slice,
        report,
        gallery,
        gallery_motif,
        gallery_metric,
        force,
        ..
    } = a;
    let Some(pattern) = pattern else {
        return Err(super::usage(
            "sweep",
            "a sweep needs a pattern".into(),
            "tessera sweep PATTERN --set KEY=VALUES -o results.csv",
        ));
    };
    guard(&output, &[&pattern], Kind::Csv, force)?;
    let shard = shard.as_deref().map(Shard::parse).transpose()?;
    let columns = sweep::Columns { slice, report };
    let gallery = match &gallery {
        Some(g) => {
            let kind = gallery::Format::of(g)?;
            guard(g, &[&pattern, &output], kind.kind(), force)?;
            let metric = gallery::metric_column(&gallery_metric, columns)?;
            Some((g, kind, metric))
        }
        None => None,
    };
    let base = loaded(Some(&pattern))?;
    let (settings, all, picks, variants) = variants_of(&base, &settings, shard)?;
    let total = variants.len();
    let names = match &each {
        Some(dir) => Some(each_names(dir, &pattern, &output, force, &picks, slice)?),
        None => None,
    };
    let profiles = if slice {
        Some(crate::profile::Profiles::discover()?)
    } else {
        None
    };
    let gcode_at = |i: usize| {
        names
            .as_ref()
            .map(|(_, n)| n[&i].with_extension("gcode"))
            .unwrap_or_default()
    };
    let options = sweep::Options {
        slice: profiles.as_ref().map(|p| sweep::SliceWith {
            profiles: p,
            report,
            gcode: names.is_some().then_some(&gcode_at as _),
        }),
    };
    let threads = rayon::current_num_threads();
    match shard {
        Some(s) => eprintln!("sweeping shard {s}: {total} of {all} variants on {threads} threads"),
        None => eprintln!("sweeping {total} variants on {threads} threads"),
    }
    let bar = Progress::new("sweeping", 0);
    let rows = sweep::run(&variants, &picks, &options, &|k| bar.tick(k, total));
    bar.done();
    if let (Some(dir), Some((stem, names))) = (&each, &names) {
        write_each(dir, stem, names, &variants, &rows)?;
    }
    if let Some((file, format, metric)) = gallery {
        let g = Drawn {
            file,
            format,
            metric,
            motif: gallery_motif,
            title: &pattern.display().to_string(),
        };
        write_gallery(&g, &settings, &variants, &rows, columns)?;
    }
    let mut text = sweep::csv(&settings, &rows, columns);
    if let Some(s) = shard {
        let fp = sweep::shard::fingerprint(&base.source.text, &settings, all);
        text.insert_str(0, &sweep::shard::first_line(s, all, &fp));
    }
    write_out(&output, text.as_bytes())?;
    eprintln!("wrote {}: {}", output.display(), summary(&rows, slice));
    Ok(Outcome::text(String::new()))
}

/// The settings parsed against the pattern, the sweep's variant count,
/// and the variants of `shard` (each with its index and values), every
/// one loaded and validated before any work starts.
#[allow(clippy::type_complexity)]
fn variants_of(
    base: &Loaded,
    settings: &[String],
    shard: Option<Shard>,
) -> Result<
    (
        Vec<sweep::Setting>,
        usize,
        Vec<(usize, sweep::Values)>,
        Vec<Loaded>,
    ),
    Error,
> {
    let doc: toml::Table =
        toml::from_str(&base.source.text).map_err(|e| Error::Internal(e.to_string()))?;
    let settings: Vec<sweep::Setting> = settings
        .iter()
        .map(|a| sweep::parse_setting(a, &doc))
        .collect::<Result<_, _>>()?;
    let all = sweep::total(&settings)?;
    let picks = sweep::grid(&settings, shard.unwrap_or(Shard::WHOLE))?;
    let variants: Vec<Loaded> = picks
        .iter()
        .map(|(i, v)| sweep::variant(base, &settings, v, *i))
        .collect::<Result<_, _>>()?;
    Ok((settings, all, picks, variants))
}

/// Where and how the gallery is drawn.
struct Drawn<'a> {
    file: &'a Path,
    format: gallery::Format,
    metric: usize,
    motif: bool,
    title: &'a str,
}

/// `--gallery FILE`: the variants that built, drawn side by side.
fn write_gallery(
    g: &Drawn,
    settings: &[sweep::Setting],
    variants: &[Loaded],
    rows: &[sweep::Row],
    columns: sweep::Columns,
) -> Result<(), Error> {
    let built: Vec<Option<crate::design::Built>> = variants
        .par_iter()
        .zip(rows)
        .map(|(l, r)| r.report.as_ref().and_then(|_| build(l).ok()))
        .collect();
    let gallery = gallery::Gallery {
        title: g.title,
        settings,
        rows,
        built: &built,
        motif: g.motif,
        metric: g.metric,
        columns,
    };
    write_out(g.file, &gallery.render(g.format)?)?;
    eprintln!("wrote {}: {} cells", g.file.display(), rows.len());
    Ok(())
}

/// "24 variants, 3 printable, 21 with violations, 0 failed to build".
fn summary(rows: &[sweep::Row], slice: bool) -> String {
    let total = rows.len();
    let ok = rows.iter().filter(|r| r.printable() == Some(true)).count();
    let failed = rows.iter().filter(|r| r.report.is_none()).count();
    let unsliced = rows
        .iter()
        .filter(|r| slice && r.report.is_some() && r.sliced.is_none())
        .count();
    format!(
        "{total} variants, {ok} printable, {} with violations, {failed} failed to build{}",
        total - ok - failed,
        if slice {
            format!(", {unsliced} failed to slice")
        } else {
            String::new()
        }
    )
}

/// `tessera sweep --merge PARTS… -o OUT`.
fn merge(parts: &[PathBuf], output: &Path, force: bool) -> Result<Outcome, Error> {
    let inputs: Vec<&Path> = parts.iter().map(|p| p.as_path()).collect();
    guard(output, &inputs, Kind::Csv, force)?;
    let files = sweep::shard::read_files(parts)?;
    let (text, total) = sweep::shard::merge(&files)?;
    write_out(output, text.as_bytes())?;
    eprintln!(
        "wrote {}: {total} variants from {} shards",
        output.display(),
        parts.len()
    );
    Ok(Outcome::text(String::new()))
}

/// `--each DIR`: the file stem and each variant's name (by index), every
/// file the folder will get checked before any is written.
fn each_names(
    dir: &Path,
    pattern: &Path,
    output: &Path,
    force: bool,
    picks: &[(usize, sweep::Values)],
    slice: bool,
) -> Result<(String, std::collections::HashMap<usize, PathBuf>), Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let stem = pattern
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "variant".into());
    let names: std::collections::HashMap<usize, PathBuf> = picks
        .iter()
        .map(|(i, _)| (*i, dir.join(format!("{stem}-{i:04}"))))
        .collect();
    let mut kinds = vec![
        ("toml", Kind::Pattern),
        ("svg", Kind::Svg),
        ("stl", Kind::Mesh),
    ];
    if slice {
        kinds.push(("gcode", Kind::Gcode));
    }
    for name in names.values() {
        for (ext, kind) in &kinds {
            guard(&name.with_extension(ext), &[pattern, output], *kind, force)?;
        }
    }
    Ok((stem, names))
}

/// `--each DIR`: every variant's pattern, and the SVG and STL of those that
/// built (their G-code is written as they are sliced).
fn write_each(
    dir: &Path,
    stem: &str,
    names: &std::collections::HashMap<usize, PathBuf>,
    variants: &[Loaded],
    rows: &[sweep::Row],
) -> Result<(), Error> {
    for (l, r) in variants.iter().zip(rows) {
        let name = &names[&r.index];
        write_atomic(
            &name.with_extension("toml"),
            load::to_toml(&l.pattern)?.as_bytes(),
        )?;
        if r.report.is_some() {
            let mut s = Session::loaded(l.clone());
            let b = super::built(&mut s)?;
            let doc = svg::to_svg(&b.layout, &format!("{stem} variant {}", r.index));
            write_atomic(&name.with_extension("svg"), doc.as_bytes())?;
            let m = s.located(Session::mesh)?;
            mesh::io::write(&m, &name.with_extension("stl"), false, stem)?;
        }
    }
    eprintln!("wrote {} variants into {}", variants.len(), dir.display());
    Ok(())
}
