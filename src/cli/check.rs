//! The commands that check a design: `check` (printability) and
//! `crosscheck` (against OpenSCAD/CGAL).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use super::flags::{CheckArgs, CrosscheckArgs};
use super::{Json, Outcome, built, inputs, limits, loaded, report, session, write_out};
use crate::error::Error;
use crate::files::write_atomic;
use crate::mesh;
use crate::output::{Kind, guard};
use crate::pipeline::Session;

/// `tessera check`: exit code 1 with violations.
pub fn check(a: CheckArgs) -> Result<Outcome, Error> {
    if a.fix {
        return fix(a);
    }
    let CheckArgs {
        pattern,
        json,
        all,
        layer_height,
        max_stiffness,
        ..
    } = a;
    let mut s = Session::loaded(stiffness_from(loaded(pattern.as_deref())?, max_stiffness)?);
    built(&mut s)?;
    let r = report(&mut s, layer_height)?;
    let out = if json {
        serde_json::json!({
            "pattern": s.file(),
            "printable": r.is_clean(),
            "limits": r.limits,
            "violations": r.violations,
        })
        .json()?
    } else {
        format!("{}\n{}", s.file(), r.table(if all { 0 } else { 20 }))
    };
    let code = if r.is_clean() { 0 } else { 1 };
    Ok(Outcome { out, code })
}

/// The pattern with `--max-stiffness` in place of its own
/// `print.max_stiffness`, checked as the file's would be.
fn stiffness_from(
    mut l: crate::pattern::load::Loaded,
    max: Option<f64>,
) -> Result<crate::pattern::load::Loaded, Error> {
    let Some(s) = max else { return Ok(l) };
    if !(s.is_finite() && (1.0..=1e6).contains(&s)) {
        return Err(Error::usage(
            "--max-stiffness",
            format!("--max-stiffness {s} is out of range"),
            "1 to 1000000 (times bare fabric; 1 is the fabric itself)",
        ));
    }
    if l.pattern.print.fabric.is_none() {
        return Err(Error::usage(
            "--max-stiffness",
            "--max-stiffness needs the fabric it is measured against",
            "name it in the pattern: [print] fabric = \"denim\" (tessera profiles lists the fabrics)",
        ));
    }
    l.pattern.print.max_stiffness = Some(s);
    Ok(l)
}

/// `tessera check --fix [-o FILE]`: the changes, the table, and the
/// mended pattern written (its comments kept where the file allows).
/// Exit code 0 when the mended design passes, 1 when some limit is still
/// broken.
fn fix(a: CheckArgs) -> Result<Outcome, Error> {
    if let Some(o) = &a.output {
        guard(o, &inputs(&a.pattern), Kind::Pattern, a.force)?;
    }
    let l = stiffness_from(loaded(a.pattern.as_deref())?, a.max_stiffness)?;
    let text = l.source.text.clone();
    let mut s = Session::loaded(l);
    built(&mut s)?;
    let limits = limits(&mut s, a.layer_height)?;
    // a relief that does not build is bad input here as in `check`
    s.located(Session::mesh)?;
    let fixed = s.located(|s| crate::pipeline::fix::fix(s, &limits))?;
    // the mended pattern is written only where a change helped: else the
    // input stands as it was, and a copy of it under another name would
    // only pass for a mended one
    let written = a.output.as_ref().filter(|_| !fixed.changes.is_empty());
    let mut out = if a.json {
        serde_json::json!({
            "pattern": s.file(),
            "printable": fixed.after.is_clean(),
            "changes": fixed.changes.iter().map(|c| serde_json::json!({
                "key": c.key, "before": c.before, "after": c.after, "violations": c.violations,
            })).collect::<Vec<_>>(),
            "violations_before": fixed.before.violations.len(),
            "violations": fixed.after.violations,
            "written": written.map(|o| o.display().to_string()),
        })
        .json()?
    } else {
        format!("{}\n{}", s.file(), fixed.table())
    };
    if let (Some(o), None) = (&a.output, written) {
        if !a.json {
            out.push_str(&format!(
                "nothing written to {}: no change helped, so there is nothing to save\n",
                o.display()
            ));
        }
    } else if let Some(o) = written {
        let text = match crate::pattern::keep::save_text(&text, s.pattern(), &fixed.pattern)? {
            crate::pattern::keep::Saved::Kept(t) => t,
            crate::pattern::keep::Saved::Canonical(t, why) => {
                eprintln!("note: {why}; {} is written as canonical TOML", o.display());
                t
            }
        };
        write_out(o, text.as_bytes())?;
        if !a.json {
            out.push_str(&format!("wrote {}\n", o.display()));
        }
    }
    let code = if fixed.after.is_clean() { 0 } else { 1 };
    Ok(Outcome { out, code })
}

/// `tessera crosscheck`: exit code 1 when the meshes disagree.
pub fn crosscheck(a: CrosscheckArgs) -> Result<Outcome, Error> {
    let CrosscheckArgs {
        pattern,
        reference,
        keep,
        json,
    } = a;
    let mut s = session(pattern.as_deref())?;
    let b = built(&mut s)?;
    let ours = s.located(Session::mesh)?;
    let scad = s.scad()?;
    let scratch = Scratch::new()?;
    let dir = keep.clone().unwrap_or_else(|| scratch.0.clone());
    let reference = match reference {
        Some(r) => r,
        None => {
            std::fs::create_dir_all(&dir).map_err(|source| Error::Write {
                path: dir.clone(),
                source,
            })?;
            let (sp, rp) = (dir.join("design.scad"), dir.join("openscad.stl"));
            write_atomic(&sp, scad.as_bytes())?;
            render_scad(&sp, &rp, design_vertices(&b))?;
            if keep.is_some() {
                mesh::io::write(&ours, &dir.join("tessera.stl"), false, "tessera")?;
                eprintln!("kept {}", dir.display());
            }
            rp
        }
    };
    let theirs = mesh::io::read(&reference)?;
    let chord = crate::export::scad::chord_tolerance(s.pattern(), &b);
    let c = crate::measure::compare::compare(
        &ours,
        &theirs,
        chord,
        &crate::measure::compare::TOLERANCES,
    );
    let out = if json {
        serde_json::json!({
            "pattern": s.file(),
            "reference": reference.display().to_string(),
            "chord_tolerance": chord,
            "agree": c.ok(),
            "comparison": c,
        })
        .json()?
    } else {
        format!(
            "{} against {} (chord tolerance {chord:.4} mm)\n{c}\n",
            s.file(),
            reference.display()
        )
    };
    let code = if c.ok() { 0 } else { 1 };
    Ok(Outcome { out, code })
}

/// The outline vertices of a design's layout, holes and fabric plate
/// included: what OpenSCAD's time grows with.
fn design_vertices(b: &crate::design::Built) -> usize {
    let plate: usize = b
        .layout
        .fabric_polygons
        .iter()
        .map(|p| p.vertex_count())
        .sum();
    b.layout.polygons().map(|p| p.vertex_count()).sum::<usize>() + plate
}

/// A scratch directory, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Result<Scratch, Error> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!("tessera-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|source| Error::Write {
            path: dir.clone(),
            source,
        })?;
        Ok(Scratch(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Render a SCAD program with OpenSCAD, showing progress on stderr: the
/// time so far against the estimate for a design of `vertices` outline
/// vertices, on a terminal as a line that updates, elsewhere a line every
/// half minute (so a log or a CI job shows it is alive). Ctrl-C stops
/// OpenSCAD and ends the command cleanly, its scratch folder removed.
fn render_scad(scad: &Path, stl: &Path, vertices: usize) -> Result<(), Error> {
    use crate::export::openscad::{estimate, rough};
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let exe = crate::export::openscad::require()?;
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, stop.clone())
            .map_err(|e| Error::Internal(format!("cannot watch for signals: {e}")))?;
    }
    let tty = std::io::stderr().is_terminal();
    let expect = estimate(vertices);
    eprintln!(
        "rendering with OpenSCAD/CGAL: {vertices} outline vertices, about {} expected (Ctrl-C stops it)",
        rough(expect)
    );
    const SPIN: [char; 8] = ['⠋', '⠙', '⠹', '⠸', '⠼', '⠴', '⠦', '⠧'];
    let mut frame = 0;
    let mut said = 0u64;
    let took = crate::export::openscad::render(&exe, scad, stl, |t| {
        if tty {
            frame = (frame + 1) % SPIN.len();
            eprint!(
                "\r{} rendering with OpenSCAD/CGAL ... {} of about {} ",
                SPIN[frame],
                rough(t),
                rough(expect)
            );
        } else if t.as_secs() / 30 > said {
            said = t.as_secs() / 30;
            eprintln!(
                "OpenSCAD/CGAL still rendering: {} so far, about {} expected",
                rough(t),
                rough(expect)
            );
        }
        !stop.load(Ordering::Relaxed)
    });
    if tty {
        eprint!("\r\x1b[2K");
    }
    let took = took?;
    eprintln!("OpenSCAD rendered in {:.1} s", took.as_secs_f64());
    Ok(())
}
