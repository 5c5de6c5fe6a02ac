//! `tessera sweep`: a parameter grid built, measured and checked on all
//! cores, one CSV row per variant.

use std::path::{Path, PathBuf};

use super::flags::SweepArgs;
use super::{Outcome, Progress, loaded, write_out};
use crate::design::build;
use crate::error::Error;
use crate::export::svg;
use crate::files::write_atomic;
use crate::output::{Kind, guard};
use crate::pattern::load::{self, Loaded};
use crate::sweep;
use crate::{mesh, pipeline};

/// `tessera sweep`.
pub fn sweep(a: SweepArgs) -> Result<Outcome, Error> {
    let SweepArgs {
        pattern,
        settings,
        output,
        each,
        force,
    } = a;
    guard(&output, &[&pattern], Kind::Csv, force)?;
    let base = loaded(Some(&pattern))?;
    let doc: toml::Table =
        toml::from_str(&base.source.text).map_err(|e| Error::Internal(e.to_string()))?;
    let settings: Vec<sweep::Setting> = settings
        .iter()
        .map(|a| sweep::parse_setting(a, &doc))
        .collect::<Result<_, _>>()?;
    let grid = sweep::grid(&settings)?;
    // every variant is validated before any work starts
    let variants: Vec<Loaded> = grid
        .iter()
        .enumerate()
        .map(|(i, v)| sweep::variant(&base, &settings, v, i))
        .collect::<Result<_, _>>()?;
    let total = variants.len();
    eprintln!(
        "sweeping {total} variants on {} threads",
        rayon::current_num_threads()
    );
    let bar = Progress::new("sweeping", 0);
    let rows = sweep::run(&variants, &grid, &|k| bar.tick(k, total));
    bar.done();
    if let Some(dir) = &each {
        write_each(dir, &pattern, &output, force, &variants, &rows)?;
    }
    write_out(&output, sweep::csv(&settings, &rows).as_bytes())?;
    let ok = rows.iter().filter(|r| r.printable() == Some(true)).count();
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    eprintln!(
        "wrote {}: {total} variants, {ok} printable, {} with violations, {failed} failed to build",
        output.display(),
        total - ok - failed
    );
    Ok(Outcome::text(String::new()))
}

/// `--each DIR`: every variant's pattern, and the SVG and STL of those that
/// built. Every file the folder will get is checked before any is written.
fn write_each(
    dir: &Path,
    pattern: &Path,
    output: &Path,
    force: bool,
    variants: &[Loaded],
    rows: &[sweep::Row],
) -> Result<(), Error> {
    let total = variants.len();
    {
        std::fs::create_dir_all(dir).map_err(|source| Error::Write {
            path: dir.to_path_buf(),
            source,
        })?;
        let stem = pattern
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "variant".into());
        // every file the folder will get is checked before any is written
        let names: Vec<PathBuf> = (0..total)
            .map(|i| dir.join(format!("{stem}-{i:04}")))
            .collect();
        for name in &names {
            for (ext, kind) in [
                ("toml", Kind::Pattern),
                ("svg", Kind::Svg),
                ("stl", Kind::Mesh),
            ] {
                guard(&name.with_extension(ext), &[pattern, output], kind, force)?;
            }
        }
        for (i, l) in variants.iter().enumerate() {
            let name = &names[i];
            write_atomic(
                &name.with_extension("toml"),
                load::to_toml(&l.pattern)?.as_bytes(),
            )?;
            if rows[i].error.is_none() {
                let b = build(l)?;
                let doc = svg::to_svg(&b.layout, &format!("{stem} variant {i}"));
                write_atomic(&name.with_extension("svg"), doc.as_bytes())?;
                let m = pipeline::mesh(l, &b)?;
                mesh::io::write(&m, &name.with_extension("stl"), false, &stem)?;
            }
        }
        eprintln!("wrote {total} variants into {}", dir.display());
    }
    Ok(())
}
