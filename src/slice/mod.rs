//! tessera's planar slicer: a closed mesh to layers of toolpaths.
//!
//! - [`layers`]: layer heights (a separate first layer), each cut at its
//!   mid-height. One sweep over the triangles sorted by their lowest z
//!   keeps the set that spans the current plane, so the work is
//!   O(n log n + layers + cuts); the cuts of the layers run in parallel,
//!   and a cut whose faces are all upright and the cut below's takes that
//!   section (the solid between is a prism). Cutting and loop closing are
//!   [`crate::mesh::section`]'s.
//! - [`walls`]: variable-width walls along the medial axis where a part
//!   is thin (bead count and width follow its thickness), or classic
//!   fixed-width offsets; [`paths`]: per layer, those walls, solid top and
//!   bottom skins and sparse infill. Layers that agree share their walls,
//!   and so do parts that are copies of one another (the tiles), moved
//!   into place, or turned and mirrored as a symmetry of the tiling lays
//!   them (walls; a skin's lines lie at one angle, so only moved copies
//!   share it). [`toolpath`] holds what they hand on.
//! - [`flow`]: the one flow model (a bead's spacing and cross-section,
//!   the filament's); [`simplify`]: paths within the printer's
//!   tolerances, and the gap-fill specks dropped.
//! - [`plan`]: the typed plan: the tiles as objects, the print order
//!   island by island, the seams, the travels, the pauses for the fabric.
//! - [`gcode`]: the plan as text, with the extrusion amounts, the arcs
//!   ([`arcs`]) and the layer–textile–layer pauses; [`estimate`]: the
//!   print time as the firmware plans the moves.
//! - [`setup`]: the settings of a slice from the pattern, the profiles and
//!   the command line; [`read`]: the one G-code reader, for the layer
//!   views and the fill measure; [`report`]: how well the beads fill each
//!   layer.

pub mod arcs;
pub mod estimate;
pub mod flow;
pub mod gcode;
pub mod paths;
pub mod plan;
pub mod read;
pub mod report;
pub mod setup;
pub mod simplify;
pub mod toolpath;
pub mod walls;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::geom::poly::Polygon;
use crate::mesh::Mesh;
use crate::mesh::section::{chain, segments_of};

/// Sparse infill patterns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Infill {
    /// Parallel lines, the angle alternating ±45° by layer.
    #[default]
    Rectilinear,
    /// Lines both ways on every layer.
    Grid,
    /// Lines three ways (0°, 60°, 120°): a stiff triangular lattice.
    Triangles,
}

/// Where a wall loop starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Seam {
    /// Nearest the previous layer's seam, so seams line up.
    #[default]
    Aligned,
    /// Nearest the nozzle.
    Nearest,
    /// At the back (largest y).
    Rear,
}

/// How walls are laid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Walls {
    /// Beads whose count and width follow the part's thickness, along
    /// its medial axis where it is thin (see `slice::walls`).
    #[default]
    Variable,
    /// Fixed-width inward offsets, and 45° gap fill in thin parts.
    Classic,
}

/// Slicing settings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Settings {
    pub layer_height: f64,
    pub first_layer_height: f64,
    /// Extrusion width, mm.
    pub width: f64,
    pub perimeters: u32,
    pub top_layers: u32,
    pub bottom_layers: u32,
    pub infill: Infill,
    /// Sparse infill density, 0..1.
    pub density: f64,
    /// How far infill reaches into the innermost wall, as a fraction of the
    /// width.
    pub infill_overlap: f64,
    pub seam: Seam,
    pub walls: Walls,
    /// Bounds on a variable-width bead's footprint (the width it fills),
    /// mm: narrower parts are left out and counted, wider ones get two
    /// beads.
    pub min_width: f64,
    pub max_width: f64,
    /// Infill parts smaller than this (mm²) are filled solid: with
    /// variable walls, by more loops (PrusaSlicer's `solid_infill_below_area`).
    pub solid_below: f64,
    /// The longest route inside an island a travel takes to keep off the
    /// outline, mm (the printer's `max_detour`); a travel with no such
    /// route retracts, and hops where it crosses printed beads.
    pub max_detour: f64,
    /// How far paths are simplified, and which gap fill is too small to
    /// print (the printer's `path_deviation`, `width_deviation`,
    /// `min_gap_fill_length` and `min_gap_fill_volume`).
    pub resolution: simplify::Resolution,
    /// M83 relative E instead of M82 absolute (the printer's
    /// `relative_e`).
    pub relative_e: bool,
    /// The most moves a second a path asks of the firmware's planner (the
    /// printer's `max_moves_per_second`): a path of short moves prints
    /// slower.
    pub max_moves_per_second: f64,
    /// Runs of moves on a circle as `G2`/`G3` arcs (the printer's `arcs`,
    /// or `--arcs` / `--no-arcs`).
    pub arcs: bool,
    /// Top of the adhesion layer, mm: the print pauses there for the fabric.
    pub adhesion_height: f64,
    pub fabric_thickness: f64,
    /// More pause heights, mm (each also inserts a fabric layer).
    pub pause_at: Vec<f64>,
    /// The settings that command-line flags gave, so that a message about
    /// one names its flag.
    #[serde(skip)]
    pub flags: Flagged,
}

/// The settings a command-line flag gave, each as typed (`--pause-at 50`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Flagged {
    pub printer: Option<String>,
    pub adhesion_height: Option<String>,
    pub fabric_thickness: Option<String>,
    pub layer_height: Option<String>,
    /// One for each of the last heights of `pause_at`, which the flags added.
    pub pause_at: Vec<String>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            layer_height: 0.2,
            first_layer_height: 0.2,
            width: 0.45,
            perimeters: 2,
            top_layers: 4,
            bottom_layers: 3,
            infill: Infill::Rectilinear,
            density: 0.2,
            infill_overlap: 0.25,
            seam: Seam::Aligned,
            walls: Walls::Variable,
            min_width: 0.1,
            max_width: 0.6,
            solid_below: 70.0,
            max_detour: crate::profile::resolution::MAX_DETOUR,
            resolution: simplify::Resolution::default(),
            relative_e: true,
            arcs: false,
            max_moves_per_second: crate::profile::resolution::MAX_MOVES_PER_SECOND,
            adhesion_height: 1.0,
            fabric_thickness: 0.5,
            pause_at: Vec::new(),
            flags: Flagged::default(),
        }
    }
}

/// The layer the print pauses after for a pause at `h` mm: the last
/// whose top is at or below it.
pub fn pause_after(layers: &[Layer], h: f64) -> Option<usize> {
    layers
        .iter()
        .rposition(|l| l.z <= h + crate::geom::tol::NO_LENGTH_MM)
}

/// The pause at `adhesion` and those at `pause_at`, lowest first and each
/// once (heights within 1 nm are one), with the key that asks for each:
/// `adhesion_height` wins over a `pause_at` at the same height.
pub fn ordered_pauses(adhesion: f64, pause_at: &[f64]) -> Vec<(f64, &'static str)> {
    let mut heights: Vec<(f64, &'static str)> = std::iter::once((adhesion, "adhesion_height"))
        .chain(pause_at.iter().map(|&h| (h, "pause_at")))
        .collect();
    heights.sort_by(|a, b| a.0.total_cmp(&b.0));
    heights.dedup_by(|a, b| (a.0 - b.0).abs() < crate::geom::tol::SAME_MM);
    heights
}

/// The fabric's thickness a print section means, mm: its own
/// `fabric_thickness`, else its `fabric` profile's thickness, else
/// [`crate::pattern::sections::DEFAULT_FABRIC_THICKNESS`].
pub fn fabric_thickness(pr: &crate::pattern::Print) -> f64 {
    pr.fabric_thickness
        .or_else(|| {
            let name = pr.fabric.as_deref()?;
            let profiles = crate::profile::Profiles::cached();
            profiles.fabric(name, "").ok().map(|f| f.thickness)
        })
        .unwrap_or(crate::pattern::sections::DEFAULT_FABRIC_THICKNESS)
}

impl Settings {
    /// The heights the print pauses at: the adhesion height, then every
    /// `pause_at`.
    pub fn pause_heights(&self) -> impl Iterator<Item = f64> + '_ {
        std::iter::once(self.adhesion_height).chain(self.pause_at.iter().copied())
    }

    /// The heights the print pauses at, lowest first and each once, with
    /// the key that asks for it (see [`ordered_pauses`]) and the flag, when
    /// a flag gave it.
    pub fn ordered_pauses(&self) -> Vec<(f64, &'static str, Option<&str>)> {
        let first_flagged = self
            .pause_at
            .len()
            .saturating_sub(self.flags.pause_at.len());
        ordered_pauses(self.adhesion_height, &self.pause_at)
            .into_iter()
            .map(|(h, key)| {
                let flag = if key == "adhesion_height" {
                    self.flags.adhesion_height.as_deref()
                } else {
                    // the flag of the last height that equals h (the
                    // list is deduplicated by height)
                    self.pause_at
                        .iter()
                        .enumerate()
                        .rev()
                        .find(|(_, z)| (**z - h).abs() < crate::geom::tol::SAME_MM)
                        .and_then(|(i, _)| i.checked_sub(first_flagged))
                        .and_then(|k| self.flags.pause_at.get(k))
                        .map(String::as_str)
                };
                (h, key, flag)
            })
            .collect()
    }

    /// The defaults, with the pattern's fabric settings (adhesion height,
    /// fabric thickness, pauses) and the extrusion width for the printer's
    /// nozzle.
    pub fn for_print(
        print: Option<&crate::pattern::Print>,
        printer: &crate::profile::Printer,
    ) -> Settings {
        let mut st = Settings {
            width: printer.nozzle_diameter * 1.125,
            min_width: round_um(printer.nozzle_diameter * 0.25),
            max_width: round_um(printer.nozzle_diameter * 1.5),
            max_detour: printer.max_detour,
            arcs: printer.arcs,
            relative_e: printer.relative_e,
            max_moves_per_second: printer.max_moves_per_second,
            resolution: simplify::Resolution {
                deviation: printer.path_deviation,
                width: printer.width_deviation,
                area: printer.area_deviation,
                min_move: printer.min_move,
                min_strand: printer.min_gap_fill_length,
                min_strand_volume: printer.min_gap_fill_volume,
            },
            ..Settings::default()
        };
        if let Some(pr) = print {
            st.adhesion_height = pr.adhesion_height;
            st.fabric_thickness = fabric_thickness(pr);
            st.pause_at = pr.pause_at.clone();
        }
        st
    }
}

/// A length in mm to the nearest micrometre (so 0.4 × 1.5 reads 0.6).
fn round_um(v: f64) -> f64 {
    (v * 1e3).round() / 1e3
}

/// How far, µm, a layer's outline may move when its loops are thinned.
/// A cut through a wall of two triangles per quad puts a point on the
/// diagonal, in line with its neighbours to within rounding; thinning
/// drops it, halving such a layer's points and making equal layers agree
/// (PrusaSlicer's G-code resolution is 12.5 µm).
pub const RESOLUTION_UM: i64 = 2;
const _: () = assert!(2 * RESOLUTION_UM < crate::geom::clip::SAME_UM);

/// One sliced layer, in model coordinates.
#[derive(Clone, Debug)]
pub struct Layer {
    /// Top of the layer, mm.
    pub z: f64,
    pub height: f64,
    /// The region the layer prints, µm.
    pub region: std::sync::Arc<Vec<Polygon>>,
}

/// The top of each layer for a mesh `top` mm high.
pub fn layer_tops(top: f64, s: &Settings) -> Vec<f64> {
    let mut z = vec![s.first_layer_height];
    // a last layer thinner than half a layer is dropped
    while z.last().copied().unwrap_or(0.0) + s.layer_height * 0.5 < top - crate::geom::tol::SAME_MM
    {
        let next = z.last().copied().unwrap_or(0.0) + s.layer_height;
        z.push(next);
    }
    z
}

/// A mesh's layers as [`layers`] cut them, with the two heights they were
/// cut at: the same mesh sliced again with other settings reuses them
/// when the heights are the same ([`Cut::fits`]).
#[derive(Clone, Debug)]
pub struct Cut {
    pub layer_height: f64,
    pub first_layer_height: f64,
    pub layers: Vec<Layer>,
}

impl Cut {
    /// The layers of `m` cut with `s`'s heights.
    pub fn of(m: &Mesh, s: &Settings) -> Cut {
        Cut {
            layer_height: s.layer_height,
            first_layer_height: s.first_layer_height,
            layers: layers(m, s),
        }
    }

    /// Whether these are the layers `s` would cut (of the same mesh):
    /// [`layers`] reads nothing of the settings but the two heights.
    pub fn fits(&self, s: &Settings) -> bool {
        self.layer_height == s.layer_height && self.first_layer_height == s.first_layer_height
    }
}

/// Slice a mesh into layers (the mesh's z starts at its lowest point).
pub fn layers(m: &Mesh, s: &Settings) -> Vec<Layer> {
    if m.triangles.is_empty() {
        return Vec::new();
    }
    let (lo, hi) = m.bbox();
    let tops = layer_tops(hi.z - lo.z, s);
    let cuts: Vec<f64> = tops
        .iter()
        .enumerate()
        .map(|(i, z)| {
            let h = if i == 0 {
                s.first_layer_height
            } else {
                s.layer_height
            };
            lo.z + z - h * 0.5
        })
        .collect();
    // the sweep: triangles by their lowest z; the active set spans the
    // cut. Each is upright when its shadow on the bed is a line (within
    // UPRIGHT mm), as the walls of an extruded relief are.
    const UPRIGHT: f64 = 1e-4;
    let zr: Vec<(f64, f64, bool)> = m
        .triangles
        .par_iter()
        .map(|t| {
            let p = m.triangle(t);
            let (u, v) = ((p[1] - p[0]).truncate(), (p[2] - p[0]).truncate());
            let longest = u.length().max(v.length()).max((v - u).length());
            (
                p[0].z.min(p[1].z).min(p[2].z),
                p[0].z.max(p[1].z).max(p[2].z),
                u.perp_dot(v).abs() <= UPRIGHT * longest,
            )
        })
        .collect();
    let mut order: Vec<usize> = (0..m.triangles.len()).collect();
    // (stable, as one thread's sort is)
    order.par_sort_by(|a, b| zr[*a].0.total_cmp(&zr[*b].0));
    let mut next = 0;
    let mut active: Vec<usize> = Vec::new();
    // each cut's faces, or None where the cut is the one below's: the
    // same faces span both, and all of them upright, so that the solid
    // between the two is a prism
    let mut sets: Vec<Option<Vec<usize>>> = Vec::with_capacity(cuts.len());
    for &h in &cuts {
        let before = (next, active.len());
        while next < order.len() && zr[order[next]].0 < h {
            active.push(order[next]);
            next += 1;
        }
        // a face is cut when one vertex is below the plane and one on or above
        active.retain(|&t| zr[t].1 >= h);
        let prism =
            !sets.is_empty() && (next, active.len()) == before && active.iter().all(|&t| zr[t].2);
        sets.push((!prism).then(|| active.clone()));
    }
    let mut cut: Vec<Option<Vec<Polygon>>> = cuts
        .par_iter()
        .zip(sets.par_iter())
        .map(|(&h, set)| {
            set.as_ref().map(|set| {
                let segs = segments_of(m, set.iter().map(|&t| &m.triangles[t]), h);
                chain(&segs, RESOLUTION_UM).polygons
            })
        })
        .collect();
    let mut out: Vec<Layer> = Vec::with_capacity(tops.len());
    for (i, &z) in tops.iter().enumerate() {
        let region = match cut[i].take() {
            Some(r) => std::sync::Arc::new(r),
            None => out
                .last()
                .map(|l: &Layer| l.region.clone())
                .unwrap_or_default(),
        };
        out.push(Layer {
            z,
            height: if i == 0 {
                s.first_layer_height
            } else {
                s.layer_height
            },
            region,
        });
    }
    out
}
