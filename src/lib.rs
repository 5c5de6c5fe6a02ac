//! # tessera
//!
//! Tessellated relief textures for 3-D printing onto fabric, after the
//! rule-based workflow of the seed paper (shape grammar → tessellation →
//! relief → printability → G-code). Each stage is a pure function from one
//! plain value to the next, in its own folder (or file); the arrows only
//! point down, and `tests/layers.rs` holds it so. This is the one drawing
//! of the flow (the README links here).
//!
//! ```text
//! primitives   error · units (mm ⇄ integer µm) · files (text, TOML, atomic writes)
//!              geom/ (clipper2 offsets and booleans, outlines, polygons,
//!                     triangulation, centroid and hull, medial axis, hashing)
//!
//! pattern file (TOML)
//!    │  pattern/load        parse (serde, unknown keys refused) + pattern/validate/;
//!    │                      problems located to file:line:column and rule;
//!    │                      pattern/picture: the pictures image fields read;
//!    │                      pattern/piece: a DXF or SVG garment piece as the fabric
//!    ▼                      pattern/spec/: every field's kind, range, default, help
//! Pattern                   S + I (primitive), L (labels), R (rules), tiling, relief, print
//!    │  grammar/            the rule stack top to bottom: grammar/rules/{replace,add,
//!    │                      scale,mirror,repeat,rotate,skew,screen,bezier}.rs; Table 1
//!    ▼                      matrices in grammar/matrix.rs; each shape's trace
//! Motif                     labelled outlines in mm: lines + cubic Béziers
//!    │  paint/              fillets, strokes (round/miter) or fills, union (µm);
//!    │                      paint/mend: [paint] round closes and opens it to r and g
//!    ▼
//! MotifRegion               polygons with holes, µm
//!    │  tiling/             lattice (bbox + g), alternation, variation, fabric trim
//!    ▼
//! Layout ─ design           Built = motif + region + layout (build_pattern is
//!    │                      grammar::evaluate → painted → tiled)
//!    │  relief/             pattern/resolve → extrude | loft | hollow, base plate
//!    ▼
//! Mesh                      mesh/: indexed triangles in mm; io (STL, OBJ), check,
//!    │                      repair, section (plane cuts as µm polygons)
//!    ├─ check/              printability: one file per check → Report of Violations;
//!    │                      check/fix: the smallest parameter changes that pass
//!    ├─ measure/            stats (tiles, area, coverage), metrics (Sa, Sq, Sdr, …),
//!    │                      flex (how much the print stiffens the fabric, by
//!    │                      direction), compare (mesh against mesh: tessera's
//!    │                      and OpenSCAD's)
//!    ├─ export/             svg · scad (rebuilds the relief from the traces) ·
//!    │                      openscad (runs it) · threemf (3MF with PrusaSlicer's pauses)
//!    ├─ render/             preview (braille, ASCII) · thumbnail (PNG)
//!    ├─ pipeline/           Session: one pattern and each stage's output (design,
//!    │                      relief, layers) kept until an edit reaches its Stage
//!    │                      (Grammar < Paint < Tiling < Relief < Layers < Plan <
//!    │                      Gcode); the exports, slice_into and check --fix's search
//!    ├─ sweep               a parameter grid over the whole chain (rayon), CSV
//!    │  slice/              layers (mesh/section) → paths (walls: loops + beads on the
//!    │                      medial axis; skins, infill) → plan (order, travel, pauses,
//!    │                      speeds, tiles as objects; setup from profile) → gcode
//!    ▼                      (text, header with pictures) · estimate · report
//! G-code ── slice/read ──▶ the layers view of G-code from anywhere
//!
//! profile      material, printer and fabric profiles (embedded, then the user's)
//! host/        printer hosts (hosts.toml; Moonraker and OctoPrint uploads)
//! cli/         the commands (`src/main.rs` parses and dispatches only)
//! edit/        the terminal editor: app/ (state: history, jobs, files, keys),
//!              keymap (keys as data → Action), fields (stepping a field),
//!              view/ (ratatui drawing), recovery, term (terminal loop)
//! ```
//!
//! The slicer runs layers → paths (each point with its bead width;
//! `slice::walls` fits them to the part) → [`slice::plan::Plan`] →
//! `slice::gcode::write`, which only writes text. [`edit`] is the terminal
//! editor on top of them all: plain state, actions from a keymap, and a
//! [`pipeline::Session`] so an edit recomputes only the stages after it.
//! The command line, sweeps and `check --fix` build through a session too.
//!
//! Units: millimetres at every interface, integer micrometres at the
//! clipper boundary ([`units`]). Angles are degrees in files and on screen.

/// The words a file spells an enum's values with, from one list: for
/// `words!(E { A = "a", B = "b" })`, `E::ALL` (the values in order),
/// `E::NAMES` (their words, which the field spec's choices and the
/// editor list), `E::name` (one value's word) and `E::named` (the value
/// of a word). `name`'s match covers
/// every value, so a value left out of the list does not compile; the
/// words are serde's (tests/spec.rs holds them to it).
macro_rules! words {
    ($E:ident { $($V:ident = $w:literal),+ $(,)? }) => {
        impl $E {
            /// Every value, in the order the words list them.
            pub const ALL: &'static [$E] = &[$($E::$V),+];
            /// Each value's word, as files spell it.
            pub const NAMES: &'static [&'static str] = &[$($w),+];
            /// The value's word, as files spell it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($E::$V => $w),+
                }
            }
            /// The value a file's word spells.
            pub fn named(word: &str) -> Option<$E> {
                $E::ALL.iter().copied().find(|v| v.name() == word)
            }
        }
    };
}

pub mod check;
pub mod cli;
pub mod design;
pub mod edit;
pub mod error;
pub mod export;
pub mod files;
pub mod geom;
pub mod grammar;
pub mod host;
pub mod measure;
pub mod mesh;
pub mod output;
pub mod paint;
pub mod pattern;
pub mod pipeline;
pub mod profile;
pub mod relief;
pub mod render;
pub mod slice;
pub mod sweep;
#[cfg(test)]
pub(crate) mod testing;
pub mod tiling;
pub mod units;

pub use error::{Error, Result};
pub use pattern::Pattern;
