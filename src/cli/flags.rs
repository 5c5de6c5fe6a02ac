//! The command line as clap declares it: the commands, their options and
//! the slicing options `slice` and `layers` share.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser)]
#[command(
    name = "tessera",
    version,
    about = "Tessellated relief textures for 3-D printing onto fabric"
)]
#[command(
    after_help = "Without a command, tessera opens the editor on the embedded default pattern (in a terminal; piped, it prints the preview).\nPATTERN is a TOML pattern file; when it is left out, the embedded default is used."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Cmd>,
}

#[derive(Subcommand)]
pub enum Cmd {
    /// Print the tiled pattern as braille (or ASCII).
    Preview(PreviewArgs),
    /// Check printability: thickness, gap and curvature radius against the
    /// pattern's print limits, plus bed fit, island size, relief height and
    /// overhang. Exit code 0 when clean, 1 with violations, 2 on bad input.
    #[command(allow_negative_numbers = true)]
    Check(CheckArgs),
    /// Write the tiled pattern as SVG, as an OpenSCAD program (--format
    /// scad), or its relief as a 3MF with the textile pauses (--format 3mf).
    Export(ExportArgs),
    /// Build the relief mesh and write it as STL (binary, or --ascii) or OBJ.
    Render(RenderArgs),
    /// Print the numbers of a pattern (tiles, area, coverage, path length
    /// and its relief mesh) or of a mesh file (.stl, .obj): triangles,
    /// volume, area, bounding box and the manifold check.
    Info(InfoArgs),
    /// Check tessera's relief mesh against OpenSCAD/CGAL: export the design
    /// as SCAD, render it with OpenSCAD, and compare volume, area, bounding
    /// box, cross-sections and surface distance. Exit code 0 when they
    /// agree, 1 when they do not, 3 when OpenSCAD is missing or fails.
    Crosscheck(CrosscheckArgs),
    /// Run a parameter grid: every combination of the --set values is
    /// built, measured and checked, one CSV row each. Uses all cores.
    Sweep(SweepArgs),
    /// Slice a pattern's relief (or a mesh) into G-code with the textile
    /// pause: adhesion layer, pause for the fabric, the texture onto it.
    #[command(allow_negative_numbers = true)]
    Slice(SliceArgs),
    /// Show one layer's toolpaths as braille: of a G-code file, or of a
    /// pattern sliced with the same options as `slice`.
    #[command(allow_negative_numbers = true)]
    Layers(LayersArgs),
    /// List the material, printer and fabric profiles and where each
    /// comes from.
    Profiles(ProfilesArgs),
    /// A fabric's bending rigidity from the cantilever test (Peirce, ASTM
    /// D1388): slide a 25 mm strip over a table's edge until its tip bends
    /// down to 41.5°, then give the overhang and the fabric's weight; -o
    /// writes a fabric profile.
    #[command(allow_negative_numbers = true)]
    Fabric(FabricArgs),
    /// List the printer hosts of hosts.toml and ask each whether it is
    /// there and its printer ready. Exit code 3 when one cannot be reached.
    Hosts(HostsArgs),
    /// Send a G-code file to a printer host (Moonraker or OctoPrint),
    /// checked once there, and start it with --start. Exit code 3 when
    /// the host fails; the file is never changed.
    Upload(UploadArgs),
    /// Write the pattern back as canonical TOML, every default spelt out
    /// (comments are not kept).
    Fmt(FmtArgs),
    /// The terminal editor: the rule stack, parameters, a live braille
    /// preview, the checks and slicing. `?` in the editor lists the keys.
    /// A file that does not exist yet starts from the default pattern.
    Edit(EditArgs),
    /// Start a new pattern file from the embedded default.
    New(NewArgs),
}

/// How a preview is drawn: `preview` and `layers` share these.
#[derive(clap::Args)]
pub struct RasterOpts {
    /// ASCII shades instead of braille.
    #[arg(long)]
    pub ascii: bool,
    /// Largest width in columns (default: the terminal's, or 80).
    #[arg(long)]
    pub width: Option<usize>,
    /// Largest height in rows (default: the terminal's, or 24).
    #[arg(long)]
    pub height: Option<usize>,
}

#[derive(clap::Args)]
pub struct PreviewArgs {
    pub pattern: Option<PathBuf>,
    #[command(flatten)]
    pub raster: RasterOpts,
    /// Show one motif instead of the tiled layout.
    #[arg(long)]
    pub motif: bool,
    /// Mark printability violations (as `tessera check` finds them) with ×.
    #[arg(long)]
    pub violations: bool,
    /// Draw the tiling's cells too: the lattice's, or each rhomb or hat.
    #[arg(long, conflicts_with = "motif")]
    pub cells: bool,
}

#[derive(clap::Args)]
pub struct CheckArgs {
    pub pattern: Option<PathBuf>,
    /// The report as JSON.
    #[arg(long)]
    pub json: bool,
    /// List every violation (the table shows the first 20).
    #[arg(long)]
    pub all: bool,
    /// Layer height in mm for the height check (default 0.2).
    #[arg(long)]
    pub layer_height: Option<f64>,
    /// The most the print may stiffen the fabric in any direction, times
    /// bare fabric (default: print.max_stiffness); needs print.fabric.
    #[arg(long)]
    pub max_stiffness: Option<f64>,
    /// Propose the smallest parameter changes that make the design pass
    /// (rounding, stroke width, gap, relief height, taper), each
    /// re-checked, as a before/after table.
    #[arg(long)]
    pub fix: bool,
    /// With --fix: write the mended pattern here (its comments kept).
    #[arg(short, long, requires = "fix")]
    pub output: Option<PathBuf>,
    /// Replace an existing file of another kind (never an input).
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args)]
pub struct ExportArgs {
    pub pattern: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Svg)]
    pub format: Format,
    /// Output file ("-" for standard output).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace an existing file of another kind (never an input).
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args)]
pub struct RenderArgs {
    pub pattern: Option<PathBuf>,
    /// Output file: .stl or .obj.
    #[arg(short, long)]
    pub output: PathBuf,
    /// ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Replace an existing file of another kind (never an input).
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args)]
pub struct InfoArgs {
    /// A pattern (.toml) or a mesh (.stl, .obj).
    pub pattern: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
    /// Texture metrics: coverage, period, frequency, element-to-gap
    /// ratio, protrusion, edge density, islands, Sa, Sq, Sdr.
    #[arg(long)]
    pub metrics: bool,
}

#[derive(clap::Args)]
pub struct CrosscheckArgs {
    pub pattern: Option<PathBuf>,
    /// Compare with this mesh (.stl, .obj) instead of rendering.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Keep the SCAD program and OpenSCAD's STL in this directory.
    #[arg(long)]
    pub keep: Option<PathBuf>,
    /// The table as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct SweepArgs {
    /// The pattern to vary.
    #[arg(required_unless_present = "merge")]
    pub pattern: Option<PathBuf>,
    /// KEY=VALUES: KEY as tiling.gap, repeat.count or rules.2.angle;
    /// VALUES as 6,8,10 or START:STOP:STEP (7:82:5). Repeatable.
    #[arg(
        long = "set",
        required_unless_present = "merge",
        value_name = "KEY=VALUES"
    )]
    pub settings: Vec<String>,
    /// The CSV file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write each variant's pattern, SVG and STL into this folder
    /// (and its G-code, with --slice).
    #[arg(long, value_name = "DIR")]
    pub each: Option<PathBuf>,
    /// Only shard K of N: the variants whose index i has i mod N = K - 1,
    /// for one machine or job of many; --merge joins the shards' files.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Merge the CSV files of a sharded sweep's shards into the one the
    /// whole sweep writes, checking that each variant is there once.
    #[arg(long, value_name = "CSV", num_args = 1.., conflicts_with_all = ["pattern", "settings", "each", "shard", "slice", "gallery"])]
    pub merge: Vec<PathBuf>,
    /// Also slice each variant with its own print settings: its layers,
    /// print time and filament in the CSV (its G-code into --each).
    #[arg(long)]
    pub slice: bool,
    /// With --slice, measure the beads against the layers: the over-fill
    /// and voids in the CSV.
    #[arg(long, requires = "slice")]
    pub report: bool,
    /// Draw the variants side by side, one cell each, with their values,
    /// verdict and a metric under it: an .svg or a .png.
    #[arg(long, value_name = "FILE")]
    pub gallery: Option<PathBuf>,
    /// In the gallery, draw each variant's motif, not its tiled layout.
    #[arg(long, requires = "gallery")]
    pub gallery_motif: bool,
    /// The CSV column shown under each gallery cell.
    #[arg(
        long,
        requires = "gallery",
        value_name = "COLUMN",
        default_value = "coverage"
    )]
    pub gallery_metric: String,
    /// Replace an existing file of another kind (never an input).
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args)]
pub struct SliceArgs {
    /// A pattern (.toml) or a mesh (.stl, .obj).
    pub input: Option<PathBuf>,
    #[command(flatten)]
    pub opts: SliceOpts,
    /// The G-code file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace an existing file of another kind (never an input).
    #[arg(long)]
    pub force: bool,
    /// Print how well the beads fill each layer: region and bead
    /// area, over-fill, voids and volume, per layer and in total.
    #[arg(long)]
    pub report: bool,
    #[command(flatten)]
    pub send: SendOpts,
}

/// Sending G-code to a printer host (`slice --upload`, `upload`).
#[derive(clap::Args)]
pub struct SendOpts {
    /// Upload the G-code to this printer host (named in hosts.toml;
    /// `tessera hosts` lists them) once it is written.
    #[arg(long, value_name = "HOST")]
    pub upload: Option<String>,
    /// Start the print once uploaded: refused, before anything is sent,
    /// when the host's printer is not ready.
    #[arg(long, requires = "upload")]
    pub start: bool,
}

#[derive(clap::Args)]
pub struct UploadArgs {
    /// The G-code file to send.
    pub file: PathBuf,
    /// The printer host (named in hosts.toml; `tessera hosts` lists them).
    #[arg(long, value_name = "HOST")]
    pub host: String,
    /// Start the print once uploaded: refused, before anything is sent,
    /// when the host's printer is not ready.
    #[arg(long)]
    pub start: bool,
}

#[derive(clap::Args)]
pub struct HostsArgs {
    /// List the hosts without asking each whether it is there.
    #[arg(long)]
    pub offline: bool,
}

#[derive(clap::Args)]
pub struct LayersArgs {
    /// A .gcode file, a pattern (.toml) or a mesh (.stl, .obj).
    pub input: Option<PathBuf>,
    /// The layer, from 1 as the screens number them (layer k is the
    /// G-code's ;LAYER:k-1); default: the first on the fabric.
    #[arg(long, value_name = "N")]
    pub layer: Option<usize>,
    #[command(flatten)]
    pub raster: RasterOpts,
    #[command(flatten)]
    pub opts: SliceOpts,
}

#[derive(clap::Args)]
pub struct FabricArgs {
    /// The strip's overhang when its tip reaches 41.5° below the table,
    /// mm.
    #[arg(long)]
    pub overhang: f64,
    /// The fabric's weight, g/m².
    #[arg(long)]
    pub weight: f64,
    /// Its thickness, mm, for the profile (`-o`).
    #[arg(long, default_value_t = 0.5)]
    pub thickness: f64,
    /// The profile's name (default: the output file's stem).
    #[arg(long)]
    pub name: Option<String>,
    /// Write a fabric profile (for `profiles/fabrics/`) here.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Overwrite an existing profile.
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args)]
pub struct ProfilesArgs {
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct FmtArgs {
    pub pattern: Option<PathBuf>,
    /// Output file (default: standard output). It may be the pattern
    /// itself; one with comments is rewritten only with --force.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Rewrite a file even though its comments are dropped, or replace
    /// a file of another kind.
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args)]
pub struct EditArgs {
    pub pattern: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct NewArgs {
    pub file: PathBuf,
    /// Overwrite an existing file.
    #[arg(long)]
    pub force: bool,
}

/// The slicing options shared by `slice` and `layers`.
#[derive(clap::Args, Clone)]
pub struct SliceOpts {
    /// Material profile (default: the pattern's print.material, else pla).
    #[arg(long)]
    pub material: Option<String>,
    /// Printer profile (default: the pattern's print.printer, else generic-marlin).
    #[arg(long)]
    pub printer: Option<String>,
    /// Fabric thickness, mm (default: print.fabric_thickness).
    #[arg(long)]
    pub fabric_thickness: Option<f64>,
    /// Top of the adhesion layer, mm (default: print.adhesion_height).
    #[arg(long)]
    pub adhesion_height: Option<f64>,
    /// More pause heights, mm (repeatable).
    #[arg(long = "pause-at", value_name = "MM")]
    pub pause_at: Vec<f64>,
    /// Layer height, mm (default 0.2; from 0.04 to 0.8 × the nozzle). The
    /// first layer is this, but at least 0.2 mm.
    #[arg(long, value_name = "MM")]
    pub layer_height: Option<f64>,
    /// Sparse infill: rectilinear, grid or triangles.
    #[arg(long, value_enum)]
    pub infill: Option<crate::slice::Infill>,
    /// Sparse infill density, %.
    #[arg(long)]
    pub density: Option<f64>,
    /// Wall count.
    #[arg(long)]
    pub perimeters: Option<u32>,
    /// Seam placement: aligned, nearest or rear.
    #[arg(long, value_enum)]
    pub seam: Option<crate::slice::Seam>,
    /// Relative E (M83, the printer's `relative_e`, on by default).
    #[arg(long, overrides_with = "absolute_e")]
    pub relative_e: bool,
    /// Absolute E (M82), even where the printer's `relative_e` is on.
    #[arg(long, overrides_with = "relative_e")]
    pub absolute_e: bool,
    /// Write runs of moves on a circle as G2/G3 arcs (the printer's
    /// `arcs`; Klipper needs a gcode_arcs section, Marlin ARC_SUPPORT).
    #[arg(long, overrides_with = "no_arcs")]
    pub arcs: bool,
    /// Write only straight moves, even where the printer takes arcs.
    #[arg(long, overrides_with = "arcs")]
    pub no_arcs: bool,
    /// Walls: variable (bead count and width follow the part's
    /// thickness, the default) or classic (fixed-width offsets).
    #[arg(long, value_enum)]
    pub walls: Option<crate::slice::Walls>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Format {
    /// The tiled layout as SVG paths.
    Svg,
    /// An OpenSCAD program that rebuilds the design from its rule stack.
    Scad,
    /// The relief as a 3MF model, with the textile pauses in the form
    /// PrusaSlicer reads (its custom G-code per print height).
    #[value(name = "3mf")]
    ThreeMf,
}
