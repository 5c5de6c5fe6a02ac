//! # tessera
//!
//! Tessellated relief textures for 3-D printing onto fabric, after the
//! rule-based workflow of the seed paper (shape grammar → tessellation →
//! relief → printability → G-code). Each stage is a function from one plain
//! value to the next:
//!
//! ```text
//! pattern file (TOML) ── pattern::load ──▶ Pattern   S, L, R, I + tiling, relief, print
//!        │ grammar::evaluate   the rule stack, top to bottom (R1..R9, Table 1)
//!        ▼
//!      Motif                   labelled outlines (lines + cubic Béziers), in mm
//!        │ paint::motif_region fillets, strokes or fills, union (clipper2, µm)
//!        ▼
//!   MotifRegion                polygons with holes, integer µm
//!        │ tiling::tile        lattice Δ = bbox + g, alternation, variation, trim
//!        ▼
//!     Layout                   placed tiles + overall region, integer µm
//!        ├── preview           braille / ASCII raster
//!        ├── svg               SVG export
//!        └── stats             tile count, area, coverage, path length
//! ```
//!
//! The later stages (relief mesh, check, slice, SCAD export) are drawn in
//! the README's architecture section. The slicer runs layers → paths
//! (each point with its bead width; `slice::walls` fits them to the part)
//! → [`slice::plan::Plan`] → `slice::gcode::write`, which only writes text. [`edit`] is the terminal editor on
//! top of them all: plain state, an update function from keys, and
//! [`design::rebuild`] so an edit recomputes only the stages after it.
//!
//! Units: millimetres at every interface, integer micrometres at the
//! clipper boundary ([`units`]). Angles are degrees in files and on screen.

pub mod check;
pub mod cli;
pub mod design;
pub mod edit;
pub mod error;
pub mod export;
pub mod files;
pub mod geom;
pub mod grammar;
pub mod measure;
pub mod mesh;
pub mod output;
pub mod paint;
pub mod pattern;
pub mod pipeline;
pub mod profile;
pub mod relief;
pub mod slice;
pub mod sweep;
pub mod tiling;
pub mod units;

pub use error::{Error, Result};
pub use pattern::Pattern;
