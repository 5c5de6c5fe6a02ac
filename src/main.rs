//! The `tessera` command: a thin layer over the library.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use tessera::error::Error;
use tessera::mesh;
use tessera::pattern::load::{self, Loaded, write_atomic};
use tessera::pipeline::{self, Built, build};
use tessera::preview::{self, Style};
use tessera::{stats, svg};

#[derive(Parser)]
#[command(
    name = "tessera",
    version,
    about = "Tessellated relief textures for 3-D printing onto fabric"
)]
#[command(
    after_help = "Without a command, tessera previews the embedded default pattern.\nPATTERN is a TOML pattern file; when it is left out, the embedded default is used."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Print the tiled pattern as braille (or ASCII).
    Preview {
        pattern: Option<PathBuf>,
        /// ASCII shades instead of braille.
        #[arg(long)]
        ascii: bool,
        /// Largest width in columns (default: the terminal's, or 80).
        #[arg(long)]
        width: Option<usize>,
        /// Largest height in rows (default: the terminal's, or 24).
        #[arg(long)]
        height: Option<usize>,
        /// Show one motif instead of the tiled layout.
        #[arg(long)]
        motif: bool,
    },
    /// Write the tiled pattern as SVG, or as an OpenSCAD program (--format scad).
    Export {
        pattern: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Svg)]
        format: Format,
        /// Output file ("-" for standard output).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Build the relief mesh and write it as STL (binary, or --ascii) or OBJ.
    Render {
        pattern: Option<PathBuf>,
        /// Output file: .stl or .obj.
        #[arg(short, long)]
        output: PathBuf,
        /// ASCII STL instead of binary.
        #[arg(long)]
        ascii: bool,
    },
    /// Print the numbers of a pattern (tiles, area, coverage, path length
    /// and its relief mesh) or of a mesh file (.stl, .obj): triangles,
    /// volume, area, bounding box and the manifold check.
    Info {
        /// A pattern (.toml) or a mesh (.stl, .obj).
        pattern: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Check tessera's relief mesh against OpenSCAD/CGAL: export the design
    /// as SCAD, render it with OpenSCAD, and compare volume, area, bounding
    /// box, cross-sections and surface distance. Exit code 0 when they
    /// agree, 1 when they do not, 3 when OpenSCAD is missing or fails.
    Crosscheck {
        pattern: Option<PathBuf>,
        /// Compare with this mesh (.stl, .obj) instead of rendering.
        #[arg(long)]
        reference: Option<PathBuf>,
        /// Keep the SCAD program and OpenSCAD's STL in this directory.
        #[arg(long)]
        keep: Option<PathBuf>,
        /// The table as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write the pattern back as canonical TOML (as the editor saves it).
    Fmt {
        pattern: Option<PathBuf>,
        /// Output file (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Start a new pattern file from the embedded default.
    New {
        file: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    /// The tiled layout as SVG paths.
    Svg,
    /// An OpenSCAD program that rebuilds the design from its rule stack.
    Scad,
}

mod erased {
    /// Pretty JSON with a trailing newline.
    pub trait Json {
        fn json(&self) -> Result<String, tessera::Error>;
    }
    impl<T: serde::Serialize> Json for T {
        fn json(&self) -> Result<String, tessera::Error> {
            let mut s = serde_json::to_string_pretty(self)
                .map_err(|e| tessera::Error::Internal(e.to_string()))?;
            s.push('\n');
            Ok(s)
        }
    }
}

fn terminal_size() -> (usize, usize) {
    if std::io::stdout().is_terminal()
        && let Ok((w, h)) = crossterm::terminal::size()
        && w > 0
        && h > 0
    {
        return (w as usize, h as usize);
    }
    (80, 24)
}

fn loaded(p: Option<&Path>) -> Result<Loaded, Error> {
    load::load(p)
}

fn caption(l: &Loaded, b: &Built) -> String {
    let s = stats::stats(&b.layout, b.motif.shapes.len());
    let name = l
        .pattern
        .name
        .clone()
        .unwrap_or_else(|| l.source.file.clone());
    let fs = b.layout.fabric.bbox().size();
    format!(
        "{name} · {} tiles · fabric {:.0}×{:.0} mm · coverage {:.1} %",
        s.tiles,
        fs.x,
        fs.y,
        s.coverage * 100.0
    )
}

fn preview_lines(b: &Built, motif: bool, style: Style, cols: usize, rows: usize) -> Vec<String> {
    let o = preview::Options { style, cols, rows };
    if motif {
        let mut view = b.region.bbox;
        let pad = view.size().max_element() * 0.05;
        view.min -= glam::DVec2::splat(pad);
        view.max += glam::DVec2::splat(pad);
        preview::render(b.region.polygons.iter(), view, None, o)
    } else {
        let view = b.layout.fabric.bbox();
        preview::render(b.layout.polygons(), view, Some(&b.layout.fabric_polygon), o)
    }
}

/// The preview lines and the caption under them.
fn preview_text(
    l: &Loaded,
    b: &Built,
    motif: bool,
    style: Style,
    cols: usize,
    rows: usize,
) -> String {
    let mut out = String::new();
    for line in preview_lines(b, motif, style, cols, rows) {
        out.push_str(&line);
        out.push('\n');
    }
    out.push_str(&caption(l, b));
    out.push('\n');
    out
}

fn write_out(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    if path == Path::new("-") {
        std::io::stdout()
            .write_all(bytes)
            .map_err(|source| Error::Write {
                path: path.to_path_buf(),
                source,
            })
    } else {
        write_atomic(path, bytes)
    }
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

/// Render a SCAD program with OpenSCAD, showing progress on stderr.
fn render_scad(scad: &Path, stl: &Path) -> Result<(), Error> {
    let exe = tessera::openscad::require()?;
    let tty = std::io::stderr().is_terminal();
    if !tty {
        eprintln!("rendering with OpenSCAD/CGAL (this can take minutes) ...");
    }
    const SPIN: [char; 8] = ['⠋', '⠙', '⠹', '⠸', '⠼', '⠴', '⠦', '⠧'];
    let mut frame = 0;
    let took = tessera::openscad::render(&exe, scad, stl, |t| {
        if tty {
            frame = (frame + 1) % SPIN.len();
            eprint!(
                "\r{} rendering with OpenSCAD/CGAL ... {:.1} s ",
                SPIN[frame],
                t.as_secs_f64()
            );
        }
    });
    if tty {
        eprint!("\r\x1b[2K");
    }
    let took = took?;
    eprintln!("OpenSCAD rendered in {:.1} s", took.as_secs_f64());
    Ok(())
}

fn run(cli: Cli) -> Result<u8, Error> {
    let mut out = String::new();
    let mut code = 0;
    match cli.command {
        None => {
            let l = loaded(None)?;
            let b = build(&l)?;
            let (w, h) = terminal_size();
            out = preview_text(&l, &b, false, Style::Braille, w, h.saturating_sub(2).max(4));
            out.push_str("hint: `tessera new my.toml` starts your own pattern; `tessera --help` lists every command\n");
        }
        Some(Cmd::Preview {
            pattern,
            ascii,
            width,
            height,
            motif,
        }) => {
            let l = loaded(pattern.as_deref())?;
            let b = build(&l)?;
            let (tw, th) = terminal_size();
            let cols = width.unwrap_or(tw);
            let rows = height.unwrap_or(th).saturating_sub(1).max(1);
            let style = if ascii { Style::Ascii } else { Style::Braille };
            out = preview_text(&l, &b, motif, style, cols, rows);
        }
        Some(Cmd::Export {
            pattern,
            format,
            output,
        }) => {
            let l = loaded(pattern.as_deref())?;
            let b = build(&l)?;
            let doc = match format {
                Format::Svg => svg::to_svg(
                    &b.layout,
                    l.pattern.name.as_deref().unwrap_or(&l.source.file),
                ),
                Format::Scad => pipeline::scad(&l, &b)?,
            };
            write_out(&output, doc.as_bytes())?;
            if output != Path::new("-") {
                eprintln!("wrote {}", output.display());
            }
        }
        Some(Cmd::Render {
            pattern,
            output,
            ascii,
        }) => {
            let l = loaded(pattern.as_deref())?;
            let b = build(&l)?;
            let m = pipeline::mesh(&l, &b)?;
            let name = l.pattern.name.clone().unwrap_or_else(|| "tessera".into());
            mesh::io::write(&m, &output, ascii, &name)?;
            let s = m.stats();
            eprintln!(
                "wrote {} ({} triangles, {:.3} mm³, {})",
                output.display(),
                s.triangles,
                s.volume,
                s.check
            );
        }
        Some(Cmd::Info { pattern, json }) => {
            use erased::Json;
            if let Some(p) = pattern
                .as_deref()
                .filter(|p| mesh::io::kind_of(p).is_some())
            {
                let (m, imp) = mesh::io::import(p)?;
                let s = m.stats();
                if json {
                    out = serde_json::json!({ "file": p.display().to_string(), "mesh": s, "import": imp }).json()?;
                } else {
                    out = format!(
                        "{}\nas read          {}\nrepairs          {}\n{s}\n",
                        p.display(),
                        imp.as_read,
                        imp.repairs
                    );
                }
            } else {
                let l = loaded(pattern.as_deref())?;
                let b = build(&l)?;
                let s = stats::stats(&b.layout, b.motif.shapes.len());
                let m = pipeline::mesh(&l, &b)?.stats();
                if json {
                    out = serde_json::json!({ "layout": s, "mesh": m }).json()?;
                } else {
                    out = format!("{}\n{s}\nrelief mesh\n{m}\n", l.source.file);
                }
            }
        }
        Some(Cmd::Crosscheck {
            pattern,
            reference,
            keep,
            json,
        }) => {
            use erased::Json;
            let l = loaded(pattern.as_deref())?;
            let b = build(&l)?;
            let ours = pipeline::mesh(&l, &b)?;
            let scad = pipeline::scad(&l, &b)?;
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
                    render_scad(&sp, &rp)?;
                    if keep.is_some() {
                        mesh::io::write(&ours, &dir.join("tessera.stl"), false, "tessera")?;
                        eprintln!("kept {}", dir.display());
                    }
                    rp
                }
            };
            let theirs = mesh::io::read(&reference)?;
            let chord = tessera::scad::chord_tolerance(&l.pattern, &b);
            let c = tessera::compare::compare(&ours, &theirs, chord, &tessera::compare::TOLERANCES);
            if json {
                out = serde_json::json!({
                    "pattern": l.source.file,
                    "reference": reference.display().to_string(),
                    "chord_tolerance": chord,
                    "agree": c.ok(),
                    "comparison": c,
                })
                .json()?;
            } else {
                out = format!(
                    "{} against {} (chord tolerance {chord:.4} mm)\n{c}\n",
                    l.source.file,
                    reference.display()
                );
            }
            if !c.ok() {
                code = 1;
            }
        }
        Some(Cmd::Fmt { pattern, output }) => {
            let l = loaded(pattern.as_deref())?;
            let text = load::to_toml(&l.pattern)?;
            match output {
                Some(o) => write_out(&o, text.as_bytes())?,
                None => out = text,
            }
        }
        Some(Cmd::New { file, force }) => {
            if file.exists() && !force {
                return Err(Error::Input(vec![tessera::error::Diagnostic {
                    file: file.display().to_string(),
                    line: 1,
                    column: 1,
                    rule: None,
                    key: None,
                    message: "the file exists already".into(),
                    help: Some("pick another name, or pass --force to overwrite it".into()),
                }]));
            }
            write_atomic(&file, tessera::pattern::DEFAULT_SOURCE.as_bytes())?;
            eprintln!(
                "wrote {} (the paper's exemplar); edit it and run `tessera preview {}`",
                file.display(),
                file.display()
            );
        }
    }
    let mut stdout = std::io::stdout().lock();
    // a closed pipe (e.g. `| head`) is not an error worth reporting
    let _ = stdout.write_all(out.as_bytes());
    Ok(code)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
