//! The `tessera` command: a thin layer over the library.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use tessera::design::{Built, build};
use tessera::error::Error;
use tessera::export::preview::{self, Style};
use tessera::export::svg;
use tessera::files::{self, write_atomic};
use tessera::measure::stats;
use tessera::mesh;
use tessera::output::{Kind, guard};
use tessera::pattern::load::{self, Loaded};
use tessera::pipeline;

// the slicer's stages allocate many small paths from several threads at
// once, where glibc's allocator spends a fifth of the time
#[global_allocator]
static ALLOC: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[derive(Parser)]
#[command(
    name = "tessera",
    version,
    about = "Tessellated relief textures for 3-D printing onto fabric"
)]
#[command(
    after_help = "Without a command, tessera opens the editor on the embedded default pattern (in a terminal; piped, it prints the preview).\nPATTERN is a TOML pattern file; when it is left out, the embedded default is used."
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
        /// Mark printability violations (as `tessera check` finds them) with ×.
        #[arg(long)]
        violations: bool,
    },
    /// Check printability: thickness, gap and curvature radius against the
    /// pattern's print limits, plus bed fit, island size, relief height and
    /// overhang. Exit code 0 when clean, 1 with violations, 2 on bad input.
    #[command(allow_negative_numbers = true)]
    Check {
        pattern: Option<PathBuf>,
        /// The report as JSON.
        #[arg(long)]
        json: bool,
        /// List every violation (the table shows the first 20).
        #[arg(long)]
        all: bool,
        /// Layer height in mm for the height check (default 0.2).
        #[arg(long)]
        layer_height: Option<f64>,
    },
    /// Write the tiled pattern as SVG, or as an OpenSCAD program (--format scad).
    Export {
        pattern: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Svg)]
        format: Format,
        /// Output file ("-" for standard output).
        #[arg(short, long)]
        output: PathBuf,
        /// Replace an existing file of another kind (never an input).
        #[arg(long)]
        force: bool,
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
        /// Replace an existing file of another kind (never an input).
        #[arg(long)]
        force: bool,
    },
    /// Print the numbers of a pattern (tiles, area, coverage, path length
    /// and its relief mesh) or of a mesh file (.stl, .obj): triangles,
    /// volume, area, bounding box and the manifold check.
    Info {
        /// A pattern (.toml) or a mesh (.stl, .obj).
        pattern: Option<PathBuf>,
        #[arg(long)]
        json: bool,
        /// Texture metrics: coverage, period, frequency, element-to-gap
        /// ratio, protrusion, edge density, islands, Sa, Sq, Sdr.
        #[arg(long)]
        metrics: bool,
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
    /// Run a parameter grid: every combination of the --set values is
    /// built, measured and checked, one CSV row each. Uses all cores.
    Sweep {
        pattern: PathBuf,
        /// KEY=VALUES: KEY as tiling.gap, repeat.count or rules.2.angle;
        /// VALUES as 6,8,10 or START:STOP:STEP (7:82:5). Repeatable.
        #[arg(long = "set", required = true, value_name = "KEY=VALUES")]
        settings: Vec<String>,
        /// The CSV file.
        #[arg(short, long)]
        output: PathBuf,
        /// Also write each variant's pattern, SVG and STL into this folder.
        #[arg(long, value_name = "DIR")]
        each: Option<PathBuf>,
        /// Replace an existing file of another kind (never an input).
        #[arg(long)]
        force: bool,
    },
    /// Slice a pattern's relief (or a mesh) into G-code with the textile
    /// pause: adhesion layer, pause for the fabric, the texture onto it.
    #[command(allow_negative_numbers = true)]
    Slice {
        /// A pattern (.toml) or a mesh (.stl, .obj).
        input: Option<PathBuf>,
        #[command(flatten)]
        opts: SliceOpts,
        /// The G-code file.
        #[arg(short, long)]
        output: PathBuf,
        /// Replace an existing file of another kind (never an input).
        #[arg(long)]
        force: bool,
        /// Print how well the beads fill each layer: region and bead
        /// area, over-fill, voids and volume, per layer and in total.
        #[arg(long)]
        report: bool,
    },
    /// Show one layer's toolpaths as braille: of a G-code file, or of a
    /// pattern sliced with the same options as `slice`.
    #[command(allow_negative_numbers = true)]
    Layers {
        /// A .gcode file, a pattern (.toml) or a mesh (.stl, .obj).
        input: Option<PathBuf>,
        /// The layer, from 0 (default: the first after the fabric pause).
        #[arg(long)]
        layer: Option<usize>,
        #[arg(long)]
        ascii: bool,
        #[arg(long)]
        width: Option<usize>,
        #[arg(long)]
        height: Option<usize>,
        #[command(flatten)]
        opts: SliceOpts,
    },
    /// List the material and printer profiles and where each comes from.
    Profiles {
        #[arg(long)]
        json: bool,
    },
    /// Write the pattern back as canonical TOML (as the editor saves it).
    Fmt {
        pattern: Option<PathBuf>,
        /// Output file (default: standard output). It may be the pattern
        /// itself; one with comments is rewritten only with --force.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Rewrite a file even though its comments are dropped, or replace
        /// a file of another kind.
        #[arg(long)]
        force: bool,
    },
    /// The terminal editor: the rule stack, parameters, a live braille
    /// preview, the checks and slicing. `?` in the editor lists the keys.
    /// A file that does not exist yet starts from the default pattern.
    Edit { pattern: Option<PathBuf> },
    /// Start a new pattern file from the embedded default.
    New {
        file: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
}

/// The slicing options shared by `slice` and `layers`.
#[derive(clap::Args, Clone)]
struct SliceOpts {
    /// Material profile (default: the pattern's print.material, else pla).
    #[arg(long)]
    material: Option<String>,
    /// Printer profile (default: the pattern's print.printer, else generic-marlin).
    #[arg(long)]
    printer: Option<String>,
    /// Fabric thickness, mm (default: print.fabric_thickness).
    #[arg(long)]
    fabric_thickness: Option<f64>,
    /// Top of the adhesion layer, mm (default: print.adhesion_height).
    #[arg(long)]
    adhesion_height: Option<f64>,
    /// More pause heights, mm (repeatable).
    #[arg(long = "pause-at", value_name = "MM")]
    pause_at: Vec<f64>,
    #[arg(long)]
    layer_height: Option<f64>,
    /// Sparse infill: rectilinear, grid or triangles.
    #[arg(long, value_enum)]
    infill: Option<InfillArg>,
    /// Sparse infill density, %.
    #[arg(long)]
    density: Option<f64>,
    /// Wall count.
    #[arg(long)]
    perimeters: Option<u32>,
    /// Seam placement: aligned, nearest or rear.
    #[arg(long, value_enum)]
    seam: Option<SeamArg>,
    /// Relative E (M83) instead of absolute (M82).
    #[arg(long)]
    relative_e: bool,
    /// Walls: variable (bead count and width follow the part's
    /// thickness, the default) or classic (fixed-width offsets).
    #[arg(long, value_enum)]
    walls: Option<WallsArg>,
}

#[derive(Clone, Copy, ValueEnum)]
enum WallsArg {
    Variable,
    Classic,
}

#[derive(Clone, Copy, ValueEnum)]
enum InfillArg {
    Rectilinear,
    Grid,
    Triangles,
}

#[derive(Clone, Copy, ValueEnum)]
enum SeamArg {
    Aligned,
    Nearest,
    Rear,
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

/// The input files of a command, for [`guard`].
fn inputs(p: &Option<PathBuf>) -> Vec<&Path> {
    p.as_deref().into_iter().collect()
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

fn preview_lines(
    b: &Built,
    motif: bool,
    marks: &[glam::DVec2],
    style: Style,
    cols: usize,
    rows: usize,
) -> Vec<String> {
    let o = preview::Options { style, cols, rows };
    preview::of_built(b, motif, None, marks, o)
}

/// The printability report of a loaded, built pattern.
fn report(l: &Loaded, b: &Built, layer: Option<f64>) -> Result<tessera::check::Report, Error> {
    let mut limits = tessera::check::Limits::of(&l.pattern)
        .map_err(|e| l.source.error(&[e], Some(&l.pattern)))?;
    if let Some(h) = layer {
        if !(h > 0.0 && h <= 1.0) {
            return Err(usage(
                "--layer-height",
                format!("--layer-height {h} is out of range"),
                "a layer height between 0 and 1 mm, e.g. 0.2",
            ));
        }
        limits.layer_height = h;
    }
    let m = pipeline::mesh(l, b)?;
    Ok(tessera::check::check(&l.pattern, b, Some(&m), &limits))
}

/// A bad command-line value.
fn usage(what: &str, message: String, help: &str) -> Error {
    Error::usage(what, message, help)
}

/// A command line clap refuses: its message, then one `help:` line in
/// place of clap's tips (whose `-- value` advice does not fit tessera's
/// options). Help and version requests print as clap prints them.
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind as K};
    if matches!(
        e.kind(),
        K::DisplayHelp | K::DisplayVersion | K::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    let text = e.render().to_string();
    let strings = |k: ContextKind| match e.get(k) {
        Some(ContextValue::Strings(v)) => Some(v.join(", ")),
        Some(ContextValue::String(v)) => Some(v.clone()),
        _ => None,
    };
    let mut first = text
        .lines()
        .next()
        .unwrap_or("error: bad command line")
        .to_string();
    if e.kind() == K::MissingRequiredArgument
        && let Some(args) = strings(ContextKind::InvalidArg)
    {
        first = format!("{} {args}", first.trim_end());
    }
    let suggested =
        strings(ContextKind::SuggestedSubcommand).or(strings(ContextKind::SuggestedArg));
    let help = match (e.kind(), strings(ContextKind::ValidValue)) {
        (_, Some(v)) => format!("one of: {v}"),
        _ if suggested.is_some() => format!("did you mean {}?", suggested.unwrap_or_default()),
        (K::UnknownArgument, _) => {
            "`tessera <command> --help` lists each command's options".to_string()
        }
        (K::InvalidSubcommand, _) => "`tessera --help` lists the commands".to_string(),
        (K::MissingRequiredArgument, _) => {
            "add the missing option; `tessera <command> --help` shows them".to_string()
        }
        (K::ValueValidation, _) => {
            "a number, such as 0.2 (negative numbers are written -1)".to_string()
        }
        _ => "`tessera --help` shows the commands and `tessera <command> --help` their options"
            .to_string(),
    };
    eprintln!("{first}\n  help: {help}");
    ExitCode::from(2)
}

/// The preview lines and the caption under them.
fn preview_text(
    l: &Loaded,
    b: &Built,
    motif: bool,
    marks: &[glam::DVec2],
    style: Style,
    cols: usize,
    rows: usize,
) -> String {
    let mut out = String::new();
    for line in preview_lines(b, motif, marks, style, cols, rows) {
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
    let exe = tessera::export::openscad::require()?;
    let tty = std::io::stderr().is_terminal();
    if !tty {
        eprintln!("rendering with OpenSCAD/CGAL (this can take minutes) ...");
    }
    const SPIN: [char; 8] = ['⠋', '⠙', '⠹', '⠸', '⠼', '⠴', '⠦', '⠧'];
    let mut frame = 0;
    let took = tessera::export::openscad::render(&exe, scad, stl, |t| {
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

/// What `slice` and `layers` make: the plan, its G-code and the names of
/// the material and printer used.
struct Sliced {
    plan: tessera::slice::plan::Plan,
    output: tessera::slice::gcode::Output,
    settings: tessera::slice::Settings,
    material: tessera::profile::Material,
    printer: String,
    /// The mesh's lowest z, mm: the slicer starts there, so a mesh off
    /// the bed (below it or above it) is moved onto it.
    lowest: f64,
}

impl SliceOpts {
    /// The options as the library's overrides.
    fn overrides(&self) -> tessera::slice::setup::Overrides {
        use tessera::slice;
        tessera::slice::setup::Overrides {
            material: self.material.clone(),
            printer: self.printer.clone(),
            fabric_thickness: self.fabric_thickness,
            adhesion_height: self.adhesion_height,
            pause_at: self.pause_at.clone(),
            layer_height: self.layer_height,
            infill: self.infill.map(|i| match i {
                InfillArg::Rectilinear => slice::Infill::Rectilinear,
                InfillArg::Grid => slice::Infill::Grid,
                InfillArg::Triangles => slice::Infill::Triangles,
            }),
            density: self.density,
            perimeters: self.perimeters,
            seam: self.seam.map(|x| match x {
                SeamArg::Aligned => slice::Seam::Aligned,
                SeamArg::Nearest => slice::Seam::Nearest,
                SeamArg::Rear => slice::Seam::Rear,
            }),
            walls: self.walls.map(|w| match w {
                WallsArg::Variable => slice::Walls::Variable,
                WallsArg::Classic => slice::Walls::Classic,
            }),
            relative_e: self.relative_e,
        }
    }
}

/// Slice a pattern or mesh with the command-line options.
fn run_slice(input: Option<&Path>, opts: &SliceOpts) -> Result<Sliced, Error> {
    let profiles = tessera::profile::Profiles::discover()?;
    let setup = |print: Option<&tessera::pattern::Print>, from: &str| {
        tessera::slice::setup::setup(&profiles, print, &opts.overrides(), from)
    };
    let (m, title, from, print, su) = match input.filter(|p| mesh::io::kind_of(p).is_some()) {
        Some(p) => {
            let name = p.display().to_string();
            // a mesh larger than the bed is refused as read, before repairs
            let read = mesh::io::read(p)?;
            let su = setup(None, &name)?;
            let (lo, hi) = read.bbox();
            if let Some(why) = su.printer.bed_misfit((hi - lo).truncate()) {
                return Err(usage(
                    &name,
                    why,
                    "scale the mesh down, or a printer with a larger bed (--printer)",
                ));
            }
            let (m, imp) = mesh::io::import_read(read);
            // slicing needs every section closed, not a 2-manifold: bodies
            // that touch (a shared face or edge) slice
            if !imp.repaired.closed {
                let at = imp.repaired.open_at.map_or(String::new(), |c| {
                    format!(
                        "; the first open edge is near ({:.2}, {:.2}, {:.2})",
                        c[0], c[1], c[2]
                    )
                });
                return Err(Error::BadMesh {
                    path: p.to_path_buf(),
                    message: format!(
                        "cannot be sliced: {} (after repairs: {}){at}",
                        imp.repaired, imp.repairs
                    ),
                    help: Some(if imp.repaired.open_edges > 0 {
                        "the surface has holes: close them in a mesh editor, or export the mesh watertight".into()
                    } else if imp.repaired.inside_out {
                        "the faces point inward: flip the normals in a mesh editor".into()
                    } else {
                        "some faces run the wrong way round: recompute the normals in a mesh editor"
                            .into()
                    }),
                });
            }
            (m, name.clone(), name, None, su)
        }
        None => {
            let l = loaded(input)?;
            let b = build(&l)?;
            let m = pipeline::mesh(&l, &b)?;
            let su = setup(Some(&l.pattern.print), &l.source.file)?;
            (
                m,
                l.source.file.clone(),
                l.source.file.clone(),
                Some(l.pattern.print.clone()),
                su,
            )
        }
    };
    let tty = std::io::stderr().is_terminal();
    let tick = |k: usize, n: usize| {
        if tty && n >= 20 {
            let w = 30;
            let f = k * w / n.max(1);
            eprint!(
                "\rslicing [{}{}] {k}/{n} layers",
                "#".repeat(f),
                "-".repeat(w - f)
            );
        }
    };
    let plan = tessera::slice::plan::plan(&m, &su.settings, su.material, su.printer, &tick)
        .map_err(|e| match &print {
            Some(_) => {
                let l = loaded(input);
                match l {
                    Ok(l) => l.source.error(&[e], Some(&l.pattern)),
                    Err(x) => x,
                }
            }
            None => usage(&from, e.message.clone(), e.help.as_deref().unwrap_or("")),
        });
    if tty {
        eprint!("\r\x1b[2K");
    }
    let plan = plan?;
    let output = tessera::slice::gcode::write(&plan, &su.settings, su.material, su.printer, &title)
        .map_err(|e| usage(&from, e.message.clone(), e.help.as_deref().unwrap_or("")))?;
    Ok(Sliced {
        lowest: m.bbox().0.z,
        plan,
        output,
        settings: su.settings.clone(),
        material: su.material.clone(),
        printer: su.printer.name.clone(),
    })
}

fn run(cli: Cli) -> Result<u8, Error> {
    let mut out = String::new();
    let mut code = 0;
    match cli.command {
        None if std::io::stdin().is_terminal() && std::io::stdout().is_terminal() => {
            tessera::edit::term::run(tessera::edit::term::open(None)?)?;
        }
        Some(Cmd::Edit { pattern }) => {
            if !(std::io::stdin().is_terminal() && std::io::stdout().is_terminal()) {
                return Err(Error::usage(
                    "edit",
                    "the editor needs a terminal (standard input and output are not one)",
                    "run it in a terminal, or use `tessera preview` for a printed preview",
                ));
            }
            tessera::edit::term::run(tessera::edit::term::open(pattern)?)?;
        }
        None => {
            let l = loaded(None)?;
            let b = build(&l)?;
            let (w, h) = terminal_size();
            out = preview_text(
                &l,
                &b,
                false,
                &[],
                Style::Braille,
                w,
                h.saturating_sub(2).max(4),
            );
            out.push_str("hint: `tessera new my.toml` starts your own pattern; `tessera --help` lists every command\n");
        }
        Some(Cmd::Preview {
            pattern,
            ascii,
            width,
            height,
            motif,
            violations,
        }) => {
            let l = loaded(pattern.as_deref())?;
            let b = build(&l)?;
            let (tw, th) = terminal_size();
            let cols = width.unwrap_or(tw);
            let mut rows = height.unwrap_or(th).saturating_sub(1).max(1);
            let style = if ascii { Style::Ascii } else { Style::Braille };
            let rep = if violations {
                rows = rows.saturating_sub(1).max(1);
                Some(report(&l, &b, None)?)
            } else {
                None
            };
            let marks = rep.as_ref().map(|r| r.marks()).unwrap_or_default();
            out = preview_text(&l, &b, motif, &marks, style, cols, rows);
            if let Some(r) = rep {
                out.push_str(&match r.violations.first() {
                    None => "printable: no violations\n".to_string(),
                    Some(v) => format!(
                        "{} printability violations (marked {}); first: {}\n",
                        r.violations.len(),
                        if ascii {
                            tessera::export::preview::MARK_ASCII
                        } else {
                            tessera::export::preview::MARK
                        },
                        v.message
                    ),
                });
            }
        }
        Some(Cmd::Check {
            pattern,
            json,
            all,
            layer_height,
        }) => {
            use erased::Json;
            let l = loaded(pattern.as_deref())?;
            let b = build(&l)?;
            let r = report(&l, &b, layer_height)?;
            out = if json {
                serde_json::json!({
                    "pattern": l.source.file,
                    "printable": r.is_clean(),
                    "limits": r.limits,
                    "violations": r.violations,
                })
                .json()?
            } else {
                format!("{}\n{}", l.source.file, r.table(if all { 0 } else { 20 }))
            };
            if !r.is_clean() {
                code = 1;
            }
        }
        Some(Cmd::Export {
            pattern,
            format,
            output,
            force,
        }) => {
            let kind = match format {
                Format::Svg => Kind::Svg,
                Format::Scad => Kind::Scad,
            };
            guard(&output, &inputs(&pattern), kind, force)?;
            let l = loaded(pattern.as_deref())?;
            let b = build(&l)?;
            let doc = match format {
                Format::Svg => svg::to_svg(
                    &b.layout,
                    l.pattern.name.as_deref().unwrap_or(&l.source.file),
                ),
                Format::Scad => {
                    // the relief settings are checked as `render` would
                    pipeline::mesh(&l, &b)?;
                    pipeline::scad(&l, &b)?
                }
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
            force,
        }) => {
            guard(&output, &inputs(&pattern), Kind::Mesh, force)?;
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
        Some(Cmd::Info {
            pattern,
            json,
            metrics,
        }) => {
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
                let mesh = pipeline::mesh(&l, &b)?;
                let m = mesh.stats();
                let mt = metrics.then(|| tessera::measure::metrics::metrics(&l.pattern, &b, &mesh));
                if json {
                    let mut v = serde_json::json!({ "layout": s, "mesh": m });
                    if let Some(mt) = &mt {
                        v["metrics"] =
                            serde_json::to_value(mt).map_err(|e| Error::Internal(e.to_string()))?;
                    }
                    out = v.json()?;
                } else if let Some(mt) = mt {
                    out = format!("{}\n{mt}\n", l.source.file);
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
            let chord = tessera::export::scad::chord_tolerance(&l.pattern, &b);
            let c = tessera::export::compare::compare(
                &ours,
                &theirs,
                chord,
                &tessera::export::compare::TOLERANCES,
            );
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
        Some(Cmd::Sweep {
            pattern,
            settings,
            output,
            each,
            force,
        }) => {
            use tessera::sweep;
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
            let tty = std::io::stderr().is_terminal();
            eprintln!(
                "sweeping {total} variants on {} threads",
                rayon::current_num_threads()
            );
            let tick = |n: usize| {
                if tty {
                    let w = 30;
                    let f = n * w / total.max(1);
                    eprint!("\r[{}{}] {n}/{total}", "#".repeat(f), "-".repeat(w - f));
                }
            };
            let rows = sweep::run(&variants, &grid, &tick);
            if tty {
                eprintln!();
            }
            if let Some(dir) = &each {
                std::fs::create_dir_all(dir).map_err(|source| Error::Write {
                    path: dir.clone(),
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
                        guard(&name.with_extension(ext), &[&pattern, &output], kind, force)?;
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
            write_out(&output, sweep::csv(&settings, &rows).as_bytes())?;
            let ok = rows.iter().filter(|r| r.printable() == Some(true)).count();
            let failed = rows.iter().filter(|r| r.error.is_some()).count();
            eprintln!(
                "wrote {}: {total} variants, {ok} printable, {} with violations, {failed} failed to build",
                output.display(),
                total - ok - failed
            );
        }
        Some(Cmd::Slice {
            input,
            opts,
            output,
            force,
            report,
        }) => {
            guard(&output, &inputs(&input), Kind::Gcode, force)?;
            let sl = run_slice(input.as_deref(), &opts)?;
            let o = &sl.output;
            write_out(&output, o.gcode.as_bytes())?;
            out = format!(
                "wrote {}: {} layers, {} pause(s), {} on {}, estimated {}, {:.2} m of filament ({:.1} g)\n",
                output.display(),
                o.layers,
                o.pauses.len(),
                sl.material.name,
                sl.printer,
                tessera::slice::gcode::duration(o.time),
                o.filament / 1000.0,
                o.mass
            );
            if sl.lowest.abs() > 1e-6 {
                out.push_str(&format!(
                    "note: the mesh's lowest point is at z = {:.3} mm; it is printed from the bed up, moved {} by {:.3} mm\n",
                    sl.lowest,
                    if sl.lowest < 0.0 { "up" } else { "down" },
                    sl.lowest.abs()
                ));
            }
            let left = sl.plan.left_out();
            if left > 0.0 {
                out.push_str(&format!(
                    "left out: {left:.2} mm² over all layers, thinner than the narrowest bead ({} mm); `tessera check` names such places\n",
                    sl.settings.min_width
                ));
            }
            if report {
                out.push_str(&tessera::slice::report::table(&sl.plan, &sl.material));
            }
        }
        Some(Cmd::Layers {
            input,
            layer,
            ascii,
            width,
            height,
            opts,
        }) => {
            // G-code from anywhere is read back; a pattern or mesh is
            // sliced and its plan drawn
            let (t, nominal) = match input.as_deref().filter(|p| {
                p.extension()
                    .is_some_and(|e| e == "gcode" || e == "gco" || e == "g")
            }) {
                Some(p) => {
                    let text = files::read_text(p)?;
                    (tessera::slice::read::read(&text), None)
                }
                None => {
                    let sl = run_slice(input.as_deref(), &opts)?;
                    (sl.plan.toolpaths(), Some(sl.settings.width))
                }
            };
            if t.layers.is_empty() {
                let file = input
                    .as_deref()
                    .map_or("layers".into(), |p| p.display().to_string());
                return Err(usage(
                    &file,
                    "no ;LAYER: comments in this G-code".into(),
                    "tessera reads G-code with ;LAYER:n markers (tessera's, Cura's, PrusaSlicer's with labels)",
                ));
            }
            let n = layer.unwrap_or_else(|| {
                t.pauses_after
                    .first()
                    .map_or(0, |p| (p + 1).min(t.layers.len() - 1))
            });
            if n >= t.layers.len() {
                return Err(usage(
                    "--layer",
                    format!("there is no layer {n}"),
                    &format!("--layer 0 to {}", t.layers.len() - 1),
                ));
            }
            let l = &t.layers[n];
            let mut view = tessera::geom::BBox::EMPTY;
            for layer in &t.layers {
                for p in &layer.paths {
                    for q in p {
                        view.add(*q);
                    }
                }
            }
            let pad = view.size().max_element().max(1.0) * 0.03;
            view.min -= glam::DVec2::splat(pad);
            view.max += glam::DVec2::splat(pad);
            let (tw, th) = terminal_size();
            let o = preview::Options {
                style: if ascii { Style::Ascii } else { Style::Braille },
                cols: width.unwrap_or(tw),
                rows: height.unwrap_or(th).saturating_sub(2).max(1),
            };
            let drawn = match nominal {
                Some(w) => preview::render_beads(&l.paths, &l.widths, w, view, o),
                None => preview::render_paths(&l.paths, view, &[], o),
            };
            for line in drawn {
                out.push_str(&line);
                out.push('\n');
            }
            let pause = if t.pauses_after.contains(&n) {
                " · the print pauses after this layer (lay the fabric)"
            } else if n > 0 && t.pauses_after.contains(&(n - 1)) {
                " · first layer on the fabric"
            } else {
                ""
            };
            out.push_str(&format!(
                "layer {n} of {} · z {:.2} mm · {} paths, {:.0} mm extruded{pause}\n",
                t.layers.len(),
                l.z,
                l.paths.len(),
                l.extruded
            ));
        }
        Some(Cmd::Profiles { json }) => {
            use erased::Json;
            let p = tessera::profile::Profiles::discover()?;
            if json {
                out = serde_json::json!({
                    "search": tessera::profile::search_dirs().iter().map(|d| d.display().to_string()).collect::<Vec<_>>(),
                    "materials": p.materials.iter().map(|m| serde_json::json!({"name": m.profile.name, "origin": m.origin, "profile": m.profile})).collect::<Vec<_>>(),
                    "printers": p.printers.iter().map(|m| serde_json::json!({"name": m.profile.name, "origin": m.origin, "profile": m.profile})).collect::<Vec<_>>(),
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
                out.push_str(&format!(
                    "searched: {}\n",
                    tessera::profile::search_dirs()
                        .iter()
                        .map(|d| d.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
        }
        Some(Cmd::Fmt {
            pattern,
            output,
            force,
        }) => {
            let l = loaded(pattern.as_deref())?;
            let text = load::to_toml(&l.pattern)?;
            let comments = tessera::pattern::load::comment_lines(&l.source.text);
            match output {
                Some(o) => {
                    // rewriting the pattern in place is what fmt is for, but
                    // never at the cost of the user's comments unasked
                    let in_place = pattern
                        .as_deref()
                        .is_some_and(|p| tessera::output::same_file(&o, p));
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
        }
        Some(Cmd::New { file, force }) => {
            if file.exists() && !force {
                return Err(Error::usage(
                    file.display().to_string(),
                    "the file exists already",
                    "pick another name, or pass --force to overwrite it",
                ));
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
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return usage_error(e),
    };
    match run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
