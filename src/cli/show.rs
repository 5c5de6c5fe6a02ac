//! The commands that show a design or the profiles: the preview (and the
//! editor, which shows it live), `info` and `profiles`.

use std::io::IsTerminal;

use super::flags::{EditArgs, InfoArgs, PreviewArgs, ProfilesArgs};
use super::{Json, Outcome, built, preview_text, report, session, terminal_size};
use crate::error::Error;
use crate::measure::stats;
use crate::mesh;
use crate::pipeline::Session;
use crate::render::preview::{Options, Style};

/// No command in a terminal: the editor on the embedded default.
pub fn editor_default() -> Result<Outcome, Error> {
    crate::edit::term::run(crate::edit::term::open(None)?)?;
    Ok(Outcome::text(String::new()))
}

/// No command, piped: the default's preview and a hint.
pub fn default_preview() -> Result<Outcome, Error> {
    let mut l = session(None)?;
    let b = built(&mut l)?;
    let (w, h) = terminal_size();
    let o = Options {
        style: Style::Braille,
        cols: w,
        rows: h.saturating_sub(2).max(4),
    };
    let mut out = preview_text(&l, &b, false, &[], o);
    let me = invocation();
    out.push_str(&format!(
        "hint: `{me} new my.toml` starts your own pattern; `{me} --help` lists every command\n"
    ));
    Ok(Outcome { out, code: 0 })
}

/// How the user can run this same tessera again, for hints they can paste:
/// `cargo run --release --` when cargo started it (a fresh clone, before
/// `cargo install`), `tessera` when that name on the PATH is this program,
/// else the path it was started by.
pub fn invocation() -> String {
    if std::env::var_os("CARGO").is_some() && std::env::var_os("CARGO_MANIFEST_DIR").is_some() {
        return "cargo run --release --".into();
    }
    let me = std::env::current_exe()
        .ok()
        .and_then(|p| p.canonicalize().ok());
    let on_path = std::env::var_os("PATH").is_some_and(|path| {
        std::env::split_paths(&path).any(|d| {
            d.join("tessera")
                .canonicalize()
                .is_ok_and(|p| Some(&p) == me.as_ref())
        })
    });
    if on_path {
        return "tessera".into();
    }
    std::env::args()
        .next()
        .filter(|a| !a.is_empty())
        .unwrap_or_else(|| "tessera".into())
}

/// `tessera edit`.
pub fn edit(a: EditArgs) -> Result<Outcome, Error> {
    if !(std::io::stdin().is_terminal() && std::io::stdout().is_terminal()) {
        return Err(Error::usage(
            "edit",
            "the editor needs a terminal (standard input and output are not one)",
            "run it in a terminal, or use `tessera preview` for a printed preview",
        ));
    }
    crate::edit::term::run(crate::edit::term::open(a.pattern)?)?;
    Ok(Outcome::text(String::new()))
}

/// `tessera preview`.
pub fn preview(a: PreviewArgs) -> Result<Outcome, Error> {
    let PreviewArgs {
        pattern,
        raster,
        motif,
        violations,
        cells,
    } = a;
    let mut l = session(pattern.as_deref())?;
    let b = built(&mut l)?;
    // a row for the caption, and one for the violations' line
    let o = raster.options(if violations { 2 } else { 1 });
    let rep = if violations {
        Some(report(&mut l, None)?)
    } else {
        None
    };
    // on the motif, each violation in a tile is marked where it lies on
    // the motif; one outside every tile (the bed's) has no place there
    let marks: Vec<glam::DVec2> = match &rep {
        None => Vec::new(),
        Some(r) if motif => r
            .violations
            .iter()
            .filter_map(|v| b.layout.motif_point(v.tile?, glam::DVec2::from(v.at)))
            .collect(),
        Some(r) => r.marks(),
    };
    let mut out = if cells {
        let mut t = crate::render::preview::of_built_with_cells(&b, None, &marks, o).join("\n");
        t.push('\n');
        t.push_str(&super::caption(&l, &b));
        t.push('\n');
        t
    } else {
        preview_text(&l, &b, motif, &marks, o)
    };
    if let Some(r) = rep {
        let mark = if raster.ascii {
            crate::render::preview::MARK_ASCII
        } else {
            crate::render::preview::MARK
        };
        let shown = if marks.len() == r.violations.len() {
            format!("marked {mark}")
        } else {
            format!(
                "{} marked {mark} on the motif, the rest in no tile",
                marks.len()
            )
        };
        out.push_str(&match r.violations.first() {
            None => "printable: no violations\n".to_string(),
            Some(v) => format!(
                "{} printability violations ({shown}); first: {}\n",
                r.violations.len(),
                v.message
            ),
        });
    }
    Ok(Outcome { out, code: 0 })
}

/// `tessera info`: of a mesh file, or of a pattern and its relief.
pub fn info(a: InfoArgs) -> Result<Outcome, Error> {
    let InfoArgs {
        pattern,
        json,
        metrics,
    } = a;
    if let Some(p) = pattern
        .as_deref()
        .filter(|p| mesh::io::kind_of(p).is_some())
    {
        let (m, imp) = mesh::io::import(p)?;
        let s = m.stats();
        return Ok(Outcome::text(if json {
            serde_json::json!({ "file": p.display().to_string(), "mesh": s, "import": imp })
                .json()?
        } else {
            format!(
                "{}\nas read          {}\nrepairs          {}\n{s}\n",
                p.display(),
                imp.as_read,
                imp.repairs
            )
        }));
    }
    if let Some(p) = pattern.as_deref()
        && let Some(format) = piece_format(p)
    {
        return pieces_info(p, format, json);
    }
    let mut l = session(pattern.as_deref())?;
    let b = built(&mut l)?;
    let s = stats::stats(&b.layout, b.motif.shapes.len());
    let mesh = l.located(Session::mesh)?;
    let m = mesh.stats();
    let mt = metrics.then(|| crate::measure::metrics::metrics(l.pattern(), &b, &mesh));
    Ok(Outcome::text(if json {
        let mut v = serde_json::json!({ "layout": s, "mesh": m });
        if let Some(mt) = &mt {
            v["metrics"] = serde_json::to_value(mt).map_err(|e| Error::Internal(e.to_string()))?;
        }
        v.json()?
    } else if let Some(mt) = mt {
        format!("{}\n{mt}\n", l.file())
    } else {
        format!("{}\n{s}\nrelief mesh\n{m}\n", l.file())
    }))
}

/// `tessera profiles`.
pub fn profiles(a: ProfilesArgs) -> Result<Outcome, Error> {
    let p = crate::profile::Profiles::discover()?;
    let mut out = String::new();
    if a.json {
        out = serde_json::json!({
            "search": crate::profile::search_dirs().iter().map(|d| d.display().to_string()).collect::<Vec<_>>(),
            "materials": p.materials.iter().map(|m| serde_json::json!({"name": m.profile.name, "origin": m.origin, "profile": m.profile})).collect::<Vec<_>>(),
            "printers": p.printers.iter().map(|m| serde_json::json!({"name": m.profile.name, "origin": m.origin, "profile": m.profile})).collect::<Vec<_>>(),
            "fabrics": p.fabrics.iter().map(|m| serde_json::json!({"name": m.profile.name, "origin": m.origin, "profile": m.profile})).collect::<Vec<_>>(),
        })
        .json()?;
    } else {
        out.push_str("materials\n");
        for m in &p.materials {
            let x = &m.profile;
            out.push_str(&format!(
                "  {:<10} {:>3.0} °C / bed {:>3.0} °C, ≤ {} mm³/s, retract {} mm   [{}]\n",
                x.name,
                x.nozzle_temperature,
                x.bed_temperature,
                x.max_volumetric_speed,
                x.retract_length,
                m.origin
            ));
        }
        out.push_str("printers\n");
        for m in &p.printers {
            let x = &m.profile;
            out.push_str(&format!(
                "  {:<16} {}×{} mm, nozzle {} mm, {:?}, pause {}   [{}]\n",
                x.name,
                x.bed[0],
                x.bed[1],
                x.nozzle_diameter,
                x.flavour,
                x.pause_command(),
                m.origin
            ));
        }
        out.push_str("fabrics\n");
        for m in &p.fabrics {
            let x = &m.profile;
            out.push_str(&format!(
                "  {:<10} {} mm, {} g/m², bends at {} µN·m   [{}]\n",
                x.name, x.thickness, x.weight, x.rigidity, m.origin
            ));
        }
        out.push_str(&format!(
            "searched: {}\n",
            crate::profile::search_dirs()
                .iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    Ok(Outcome { out, code: 0 })
}

/// The piece reader of a garment file (`.dxf`, `.svg`), if it is one.
fn piece_format(p: &std::path::Path) -> Option<crate::pattern::piece::Format> {
    use crate::pattern::piece::Format;
    match p
        .extension()?
        .to_string_lossy()
        .to_ascii_lowercase()
        .as_str()
    {
        "dxf" => Some(Format::Dxf),
        "svg" => Some(Format::Svg),
        _ => None,
    }
}

/// `tessera info FILE.dxf` (or `.svg`): each piece a pattern can name
/// with `piece = …`: its size, area and holes as its cut line reads, and
/// (DXF) the layers it has.
fn pieces_info(
    p: &std::path::Path,
    format: crate::pattern::piece::Format,
    json: bool,
) -> Result<Outcome, Error> {
    use crate::pattern::piece;
    let tol = crate::pattern::sections::Quality::default().tolerance;
    let listed = piece::list(p, format, None, tol)
        .map_err(|b| super::usage(&p.display().to_string(), b.message, &b.help))?;
    if json {
        let v: Vec<serde_json::Value> = listed
            .iter()
            .map(|l| {
                let mut v = serde_json::json!({
                    "name": l.name,
                    "label": l.label,
                    "layers": l.layers,
                });
                match &l.outline {
                    Ok(o) => {
                        let s = o.size();
                        v["size_mm"] = serde_json::json!([s.x, s.y]);
                        v["area_mm2"] = serde_json::json!(o.area());
                        v["holes"] = serde_json::json!(o.holes.len());
                    }
                    Err(e) => v["error"] = serde_json::json!(e),
                }
                v
            })
            .collect();
        return Ok(Outcome::text(
            serde_json::json!({ "file": p.display().to_string(), "pieces": v }).json()?,
        ));
    }
    let mut out = format!("{}: {} piece(s)\n", p.display(), listed.len());
    for l in &listed {
        let label = match &l.label {
            Some(x) if *x != l.name => format!(" (\"{x}\")"),
            _ => String::new(),
        };
        let what = match &l.outline {
            Ok(o) => {
                let s = o.size();
                format!(
                    "{:.1} × {:.1} mm, {:.0} mm², {} hole(s)",
                    s.x,
                    s.y,
                    o.area(),
                    o.holes.len()
                )
            }
            Err(e) => format!("no outline: {e}"),
        };
        let layers = if l.layers.is_empty() {
            String::new()
        } else {
            format!("; layers {}", l.layers.join(", "))
        };
        out.push_str(&format!("  {}{label}: {what}{layers}\n", l.name));
    }
    if listed.is_empty() {
        out.push_str(
            "  (no named pieces: a pattern takes the file's outline with `layer` (DXF) or `id` (SVG))\n",
        );
    }
    Ok(Outcome::text(out))
}
