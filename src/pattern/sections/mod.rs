//! The `tiling`, `relief`, `print` and `quality` sections (the tiling's
//! in its own file).

use serde::{Deserialize, Serialize};

mod tiling;

pub use tiling::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ReliefKind {
    /// Straight extrusion to `height`.
    #[default]
    Extrude,
    /// Lofted or faceted: taper to `top_scale`, `chamfer`, or a pyramid `roof`.
    Loft,
    /// Hollow shell with walls `wall` thick, open top or perforated.
    Hollow,
}

words!(ReliefKind { Extrude = "extrude", Loft = "loft", Hollow = "hollow" });

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BaseMode {
    #[default]
    None,
    /// One plate under the whole fabric region.
    Region,
    /// A plate under each tile.
    Tile,
}

words!(BaseMode { None = "none", Region = "region", Tile = "tile" });

/// The relief height h, mm, where it is not given.
pub const RELIEF_HEIGHT: f64 = 2.0;

fn d_height() -> f64 {
    RELIEF_HEIGHT
}

/// How the 2-D layout becomes a solid (section 2.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Relief {
    #[serde(default)]
    pub kind: ReliefKind,
    /// Relief height h in mm, default 2.
    #[serde(default = "d_height")]
    pub height: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_scale: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chamfer: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roof: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub open_top: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub perforation: Option<f64>,
    #[serde(default)]
    pub base: BaseMode,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_thickness: Option<f64>,
}

impl Default for Relief {
    fn default() -> Self {
        Relief {
            kind: ReliefKind::Extrude,
            height: d_height(),
            top_scale: None,
            chamfer: None,
            roof: None,
            wall: None,
            open_top: None,
            perforation: None,
            base: BaseMode::None,
            base_thickness: None,
        }
    }
}

/// The adhesion layer's height, mm, where it is not given.
pub const ADHESION_HEIGHT: f64 = 1.0;

fn d_adhesion() -> f64 {
    ADHESION_HEIGHT
}
/// mm of fabric under the print when neither the pattern nor its fabric
/// profile says.
pub const DEFAULT_FABRIC_THICKNESS: f64 = 0.5;
/// The printability limits t, g and r (mm) where they are not given.
pub const MIN_THICKNESS: f64 = 2.0;
pub const MIN_GAP: f64 = 1.0;
pub const MIN_RADIUS: f64 = 1.0;

fn d_t() -> f64 {
    MIN_THICKNESS
}
fn d_g() -> f64 {
    MIN_GAP
}
fn d_r() -> f64 {
    MIN_RADIUS
}

/// Fabrication settings (section 2.5). The `min_*` limits default to the
/// paper's: t ≥ 2 mm, g ≥ 1 mm, r ≥ 1 mm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Print {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub printer: Option<String>,
    /// The fabric profile printed onto (`profiles/fabrics/`), for the
    /// estimate of how much the print stiffens it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fabric: Option<String>,
    /// Height of the adhesion layer printed before the fabric goes down.
    #[serde(default = "d_adhesion")]
    pub adhesion_height: f64,
    /// Thickness of the fabric; every layer after the pause is raised by
    /// it. Unset, the `fabric` profile's, else [`DEFAULT_FABRIC_THICKNESS`]
    /// (`crate::slice::fabric_thickness` resolves it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fabric_thickness: Option<f64>,
    /// Extra pause heights in mm.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pause_at: Vec<f64>,
    #[serde(default = "d_t")]
    pub min_thickness: f64,
    #[serde(default = "d_g")]
    pub min_gap: f64,
    #[serde(default = "d_r")]
    pub min_radius: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_island_area: Option<f64>,
    /// The most the print may stiffen the fabric in any direction, as a
    /// ratio to bare fabric (`check` kind `flex`); needs `fabric`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_stiffness: Option<f64>,
}

impl Default for Print {
    fn default() -> Self {
        Print {
            material: None,
            printer: None,
            fabric: None,
            adhesion_height: d_adhesion(),
            fabric_thickness: None,
            pause_at: Vec::new(),
            min_thickness: d_t(),
            min_gap: d_g(),
            min_radius: d_r(),
            min_island_area: None,
            max_stiffness: None,
        }
    }
}

/// The flattening tolerance, mm, where it is not given.
pub const TOLERANCE: f64 = 0.02;

fn d_tol() -> f64 {
    TOLERANCE
}

/// Flattening accuracy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quality {
    /// Largest chord error in mm for fillets, Bézier curves and
    /// tolerance-given circles (default 0.02).
    #[serde(default = "d_tol")]
    pub tolerance: f64,
}

impl Default for Quality {
    fn default() -> Self {
        Quality { tolerance: d_tol() }
    }
}

/// How openings narrower than the gap limit are mended by rounding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Openings {
    /// Filled: the material closes over them.
    #[default]
    Fill,
    /// Widened to the gap (and to twice the radius, so their ends are
    /// round enough), the material around them cut back.
    Widen,
}

/// `round = "auto"`: the print section's radius and gap.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoundWord {
    Auto,
}

/// The rounding radius: the print limits', or one in mm.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Round {
    Auto(RoundWord),
    Mm(f64),
}

/// The paint stage's mending of the motif region, after the union: its
/// corners rounded to a radius, its narrow openings filled or widened, and
/// its islands too small to anchor dropped, so the design meets the print
/// limits by construction.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Paint {
    /// Off when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub round: Option<Round>,
    #[serde(default, skip_serializing_if = "is_fill")]
    pub openings: Openings,
}

fn is_fill(o: &Openings) -> bool {
    *o == Openings::Fill
}

impl Paint {
    /// Whether nothing is mended (the section can be left out).
    pub fn is_off(&self) -> bool {
        self.round.is_none()
    }
}

/// The printer a pattern is sliced for when it names none (`print.printer`).
pub const DEFAULT_PRINTER: &str = "generic-marlin";
/// The material a pattern is printed in when it names none.
pub const DEFAULT_MATERIAL: &str = MATERIALS[0];
/// The materials tessera carries a profile of (`profiles/materials/`),
/// the default first: the editor's choices for `print.material`.
pub const MATERIALS: &[&str] = &["pla", "abs", "tpu"];

/// Smallest island that anchors in fabric when the pattern does not say,
/// mm² (a 2 × 2 mm footprint).
pub const DEFAULT_ISLAND: f64 = 4.0;
