//! The commands that write a design out: `export`, `render`, `fmt` and
//! `new`.

use std::path::Path;

use super::flags::{ExportArgs, FmtArgs, Format, NewArgs, RenderArgs};
use super::{Outcome, built, inputs, loaded, session, write_out};
use crate::error::Error;
use crate::export::svg;
use crate::files::write_atomic;
use crate::mesh;
use crate::output::{Kind, guard};
use crate::pattern::load;
use crate::pipeline::Session;

/// `tessera export`: SVG, SCAD or 3MF.
pub fn export(a: ExportArgs) -> Result<Outcome, Error> {
    let ExportArgs {
        pattern,
        format,
        output,
        force,
    } = a;
    let kind = match format {
        Format::Svg => Kind::Svg,
        Format::Scad => Kind::Scad,
        Format::ThreeMf => Kind::Model3mf,
    };
    guard(&output, &inputs(&pattern), kind, force)?;
    let mut l = session(pattern.as_deref())?;
    let b = built(&mut l)?;
    let mut said = String::new();
    let doc = match format {
        Format::Svg => {
            svg::to_svg(&b.layout, l.pattern().name.as_deref().unwrap_or(l.file())).into_bytes()
        }
        // (the relief settings are checked as `render` would)
        Format::Scad => l.scad()?.into_bytes(),
        Format::ThreeMf => {
            let m = l.located(Session::mesh)?;
            let s = m.stats();
            said = format!(
                " ({} triangles, {:.3} mm³, {})",
                s.triangles, s.volume, s.check
            );
            l.threemf()?
        }
    };
    write_out(&output, &doc)?;
    if output != Path::new("-") {
        eprintln!("wrote {}{said}", output.display());
    }
    Ok(Outcome::text(String::new()))
}

/// `tessera render`: the relief mesh as STL or OBJ.
pub fn render(a: RenderArgs) -> Result<Outcome, Error> {
    let RenderArgs {
        pattern,
        output,
        ascii,
        force,
    } = a;
    guard(&output, &inputs(&pattern), Kind::Mesh, force)?;
    let mut l = session(pattern.as_deref())?;
    let m = l.located(Session::mesh)?;
    let name = l.pattern().name.clone().unwrap_or_else(|| "tessera".into());
    mesh::io::write(&m, &output, ascii, &name)?;
    let s = m.stats();
    eprintln!(
        "wrote {} ({} triangles, {:.3} mm³, {})",
        output.display(),
        s.triangles,
        s.volume,
        s.check
    );
    Ok(Outcome::text(String::new()))
}

/// `tessera fmt`: canonical TOML, in place only when no comment is lost.
pub fn fmt(a: FmtArgs) -> Result<Outcome, Error> {
    let FmtArgs {
        pattern,
        output,
        force,
    } = a;
    let mut out = String::new();
    let l = loaded(pattern.as_deref())?;
    let text = load::to_toml_spelt_out(&l.pattern)?;
    let comments = crate::pattern::load::comment_lines(&l.source.text);
    match output {
        Some(o) => {
            // rewriting the pattern in place is what fmt is for, but
            // never at the cost of the user's comments unasked
            let in_place = pattern
                .as_deref()
                .is_some_and(|p| crate::output::same_file(&o, p));
            if in_place && !comments.is_empty() && !force {
                return Err(Error::usage(
                    o.display().to_string(),
                    format!(
                        "fmt writes canonical TOML, which drops the file's {} comment line(s) (the first is line {})",
                        comments.len(),
                        comments[0]
                    ),
                    "write to another file (-o formatted.toml), or pass --force to drop the comments",
                ));
            }
            if !in_place {
                guard(&o, &inputs(&pattern), Kind::Pattern, force)?;
            }
            write_out(&o, text.as_bytes())?;
        }
        None => out = text,
    }
    if !comments.is_empty() {
        eprintln!(
            "note: fmt writes canonical TOML: the {} comment line(s) of {} are not kept",
            comments.len(),
            l.source.file
        );
    }
    Ok(Outcome::text(out))
}

/// `tessera new`: the embedded default as a new file.
/// `tessera fabric`: the cantilever test's rigidity, and a profile.
pub fn fabric(a: super::flags::FabricArgs) -> Result<Outcome, Error> {
    let in_range = |flag: &str, v: f64, lo: f64, hi: f64, help: &str| {
        if v.is_finite() && v > lo && v <= hi {
            Ok(())
        } else {
            Err(Error::usage(
                format!("--{flag}"),
                format!("--{flag} {v} is out of range"),
                help,
            ))
        }
    };
    in_range(
        "overhang",
        a.overhang,
        0.0,
        1000.0,
        "the overhang in mm, more than 0 and at most 1000 (a 25 mm strip of cloth overhangs 20 to 150)",
    )?;
    in_range(
        "weight",
        a.weight,
        0.0,
        5000.0,
        "the weight in g/m², more than 0 and at most 5000 (shirting 100, denim 400)",
    )?;
    in_range(
        "thickness",
        a.thickness,
        0.0,
        20.0,
        "the thickness in mm, more than 0 and at most 20",
    )?;
    let g = crate::measure::flex::cantilever(a.overhang, a.weight);
    let c = a.overhang / 20.0;
    let mut out = format!(
        "bending length {c:.2} cm (half the overhang); rigidity G = 9.81e-3 × {} g/m² × ({c:.2} cm)³ = {g:.2} µN·m\n",
        a.weight
    );
    if let Some(file) = &a.output {
        if file.exists() && !a.force {
            return Err(Error::usage(
                file.display().to_string(),
                "the file exists already",
                "pick another name, or pass --force to overwrite it",
            ));
        }
        let name = a.name.clone().unwrap_or_else(|| {
            file.file_stem()
                .map_or("fabric".into(), |s| s.to_string_lossy().to_string())
        });
        let text = format!(
            "# Measured by the cantilever test (ASTM D1388, option A): a 25 mm strip\n\
             # overhung {} mm when its tip reached 41.5°; {} g/m².\n\
             name = {}\nthickness = {}\nweight = {}\nrigidity = {}\n",
            a.overhang,
            a.weight,
            toml::Value::String(name),
            a.thickness,
            a.weight,
            (g * 100.0).round() / 100.0
        );
        write_atomic(file, text.as_bytes())?;
        out.push_str(&format!(
            "wrote {}: put it in profiles/fabrics/ and name it in [print] fabric\n",
            file.display()
        ));
    }
    Ok(Outcome::text(out))
}

pub fn new(a: NewArgs) -> Result<Outcome, Error> {
    let NewArgs { file, force } = a;
    if file.exists() && !force {
        return Err(Error::usage(
            file.display().to_string(),
            "the file exists already",
            "pick another name, or pass --force to overwrite it",
        ));
    }
    write_atomic(&file, crate::pattern::DEFAULT_SOURCE.as_bytes())?;
    eprintln!(
        "wrote {} (the paper's exemplar); edit it and run `tessera preview {}`",
        file.display(),
        file.display()
    );
    Ok(Outcome::text(String::new()))
}
