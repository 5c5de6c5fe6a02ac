//! Material and printer profiles (`profiles/materials/*.toml`,
//! `profiles/printers/*.toml`). Copies of the bundled ones are embedded,
//! so a fresh install works; files in these folders add to them or replace
//! them by name, later ones winning:
//!
//! 1. `profiles/` in the working directory;
//! 2. `$XDG_CONFIG_HOME/tessera/profiles` (or `~/.config/tessera/profiles`);
//! 3. `$TESSERA_PROFILES`.

use serde::{Deserialize, Serialize};

/// A filament and how to print it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// °C.
    pub nozzle_temperature: f64,
    pub first_layer_nozzle_temperature: f64,
    pub bed_temperature: f64,
    pub first_layer_bed_temperature: f64,
    /// Nozzle temperature while paused for the fabric, °C; none keeps the
    /// printing temperature.
    #[serde(default)]
    pub standby_temperature: Option<f64>,
    /// Fan, % of full.
    pub fan: f64,
    pub first_layer_fan: f64,
    /// mm/s.
    pub perimeter_speed: f64,
    pub infill_speed: f64,
    pub first_layer_speed: f64,
    pub travel_speed: f64,
    /// mm and mm/s.
    pub retract_length: f64,
    pub retract_speed: f64,
    /// Lift on retracted travels, mm.
    pub z_hop: f64,
    /// mm³/s.
    pub max_volumetric_speed: f64,
    /// Extrusion multiplier.
    pub flow: f64,
    /// g/cm³.
    pub density: f64,
    /// The first layer printed onto the fabric: speed (mm/s) and flow
    /// multiplier, so that the melt works into the fibres.
    pub fabric_layer_speed: f64,
    pub fabric_layer_flow: f64,
    /// The steepest overhang from vertical the material prints without
    /// support, degrees (`tessera check` holds walls to it).
    #[serde(default = "default_overhang")]
    pub max_overhang: f64,
    /// Young's modulus of the printed plastic, MPa: how much the print
    /// stiffens the fabric ([`crate::measure::flex`]); without it the
    /// estimate is left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modulus: Option<f64>,
}

/// A fabric the print goes onto: how thick it is and how it bends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fabric {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// mm.
    pub thickness: f64,
    /// g/m².
    pub weight: f64,
    /// Bending rigidity per unit width, µN·m.
    pub rigidity: f64,
}

fn default_overhang() -> f64 {
    45.0
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Flavour {
    Marlin,
    Klipper,
    Rrf,
}

impl Flavour {
    /// The firmware's pause command.
    pub fn pause(self) -> &'static str {
        match self {
            Flavour::Marlin => "M0",
            Flavour::Klipper => "PAUSE",
            Flavour::Rrf => "M226",
        }
    }
}

/// A printer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Printer {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub flavour: Flavour,
    /// Overrides the flavour's pause command (e.g. M601, M600).
    #[serde(default)]
    pub pause_command: Option<String>,
    /// Bed size, mm.
    pub bed: [f64; 2],
    /// The build height, mm (`max_z` also names it).
    #[serde(alias = "max_z")]
    pub max_height: f64,
    /// The firmware's hottest nozzle and bed, °C: a material asking for
    /// more is refused before any G-code is written (Klipper's bundled
    /// Ender-3 configs stop the nozzle at 250 °C).
    #[serde(default = "default_max_nozzle")]
    pub max_nozzle_temperature: f64,
    #[serde(default = "default_max_bed")]
    pub max_bed_temperature: f64,
    pub nozzle_diameter: f64,
    pub filament_diameter: f64,
    /// mm/s², for the time estimate.
    pub max_acceleration: f64,
    /// The firmware's motion limits, for the time estimate (Klipper's
    /// names and defaults): mm/s, mm/s and mm/s².
    #[serde(default = "default_max_velocity")]
    pub max_velocity: f64,
    #[serde(default = "default_square_corner_velocity")]
    pub square_corner_velocity: f64,
    #[serde(default = "default_max_z_velocity")]
    pub max_z_velocity: f64,
    #[serde(default = "default_max_z_accel")]
    pub max_z_accel: f64,
    /// Where the head waits while the fabric goes down, mm.
    pub park: [f64; 2],
    /// How far above the print the nozzle lifts for the pause, mm.
    pub pause_lift: f64,
    /// How long the firmware must keep the heaters on and the motors
    /// enabled while the fabric goes down, s: its idle timers are set to
    /// this before the pause (Klipper's `idle_timeout` turns both off
    /// after 600 s; Marlin's stepper timeout releases the motors).
    #[serde(default = "default_pause_idle")]
    pub pause_idle_timeout: f64,
    /// The idle timeout put back after the pause, s (the flavour's
    /// default when unset: Klipper 600, Marlin 120, RRF 30).
    #[serde(default)]
    pub idle_timeout: Option<f64>,
    /// Label each tile as an object a host may skip (Klipper's
    /// `EXCLUDE_OBJECT_DEFINE`, `_START`, `_END`; the printer needs an
    /// `[exclude_object]` section). Unset: on for the klipper flavour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label_objects: Option<bool>,
    /// Pictures of the print from above for the G-code's header, width
    /// and height in pixels each (`[[32, 32], [300, 300]]`), as printer
    /// hosts and screens show them; none when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub thumbnails: Vec<[u32; 2]>,
    /// The most a simplified path may stray from the beads' path, mm
    /// (PrusaSlicer's `gcode_resolution`, Cura's maximum deviation): the
    /// fewer, longer moves a planner and a serial link keep up with.
    #[serde(default = "default_path_deviation")]
    pub path_deviation: f64,
    /// The most a bead's width may differ from the width its move
    /// prints at, mm: a bead's width changes in steps of twice this.
    #[serde(default = "default_width_deviation")]
    pub width_deviation: f64,
    /// More width deviation is allowed while a move's footprint differs
    /// from its beads' by at most this area, mm².
    #[serde(default = "default_area_deviation")]
    pub area_deviation: f64,
    /// Moves shorter than this (mm) are merged into their neighbours
    /// where the point dropped lies within half of it from the merged
    /// move.
    #[serde(default = "default_min_move")]
    pub min_move: f64,
    /// Gap-fill strands shorter than this (mm), or with less plastic
    /// than `min_gap_fill_volume` (mm³), are dropped as specks and
    /// counted: too small to print cleanly, each would cost a travel.
    #[serde(default = "default_min_gap_fill_length")]
    pub min_gap_fill_length: f64,
    #[serde(default = "default_min_gap_fill_volume")]
    pub min_gap_fill_volume: f64,
    /// The longest route around inside an island a travel takes rather
    /// than cross the island's outline, mm; a travel with none retracts,
    /// and hops where it would cross printed beads.
    #[serde(default = "default_max_detour")]
    pub max_detour: f64,
    /// Runs of moves on a circle written as `G2`/`G3` arcs. The firmware
    /// must take them: Klipper with a `[gcode_arcs]` section (with
    /// `resolution: 0.1` or finer: its default, 1 mm, cuts small arcs
    /// coarsely), Marlin built with `ARC_SUPPORT`.
    #[serde(default)]
    pub arcs: bool,
    /// Each move's E as the filament it pushes (`M83`) rather than the
    /// total so far (`M82`): shorter numbers, as PrusaSlicer writes
    /// since 2.6. On by default; `false` for a firmware or host that
    /// wants absolute E.
    #[serde(default = "default_relative_e")]
    pub relative_e: bool,
    /// The most moves a second a path may ask of the firmware: a path of
    /// short moves (a tight curve) prints slower. Marlin on an 8-bit
    /// board plans 16 moves ahead and stretches moves under 20 ms when
    /// its buffer runs low; a 250,000-baud serial link carries a few
    /// hundred lines a second.
    #[serde(default = "default_max_moves_per_second")]
    pub max_moves_per_second: f64,
    /// Templates: {first_layer_nozzle_temperature}, {nozzle_temperature},
    /// {first_layer_bed_temperature}, {bed_temperature}, {bed_x}, {bed_y},
    /// {max_height}, {park_x}, {park_y} and, for the end, {end_z}: 10 mm
    /// above the print's top, but never above `max_height` (an absolute
    /// move, unlike a relative `G91`/`G1 Z10`, can be kept in range).
    pub start_gcode: String,
    pub end_gcode: String,
}

fn default_path_deviation() -> f64 {
    resolution::PATH_DEVIATION
}

fn default_width_deviation() -> f64 {
    resolution::WIDTH_DEVIATION
}

fn default_area_deviation() -> f64 {
    resolution::AREA_DEVIATION
}

fn default_min_move() -> f64 {
    resolution::MIN_MOVE
}

fn default_min_gap_fill_length() -> f64 {
    resolution::MIN_GAP_FILL_LENGTH
}

fn default_min_gap_fill_volume() -> f64 {
    resolution::MIN_GAP_FILL_VOLUME
}

fn default_relative_e() -> bool {
    true
}

fn default_max_detour() -> f64 {
    resolution::MAX_DETOUR
}

/// The defaults of the printer keys for the G-code's resolution and
/// travels. With them the fill bench (`bench/fidelity.sh`) stays ahead
/// of PrusaSlicer's, classic and Arachne, on every mesh it measures (and
/// of CuraEngine's but on the 1.6 mm band and the default pattern), and
/// no second of the 4 × 4 swirl asks a planner for more than about 125
/// moves. The area tolerance is where the bytes are: 0.01 mm² made the
/// swirl's G-code 5 % bigger, for the same fill. A looser path
/// (CuraEngine's 0.025 mm) saves little and a longer `min_move` (0.2 mm)
/// fills the band and the swirl worse (over-fill +2 and +1 points).
pub mod resolution {
    /// mm: PrusaSlicer's `gcode_resolution`.
    pub const PATH_DEVIATION: f64 = 0.0125;
    /// mm: a bead's width changes in steps of up to 0.06 mm.
    pub const WIDTH_DEVIATION: f64 = 0.03;
    /// mm²: a 0.3 mm step of a taper may be 0.1 mm off in width.
    pub const AREA_DEVIATION: f64 = 0.03;
    /// mm.
    pub const MIN_MOVE: f64 = 0.1;
    /// mm: about a nozzle's width.
    pub const MIN_GAP_FILL_LENGTH: f64 = 0.5;
    /// mm³: 0.25 mm of a bead 0.2 mm wide and high.
    pub const MIN_GAP_FILL_VOLUME: f64 = 0.01;
    /// mm.
    pub const MAX_DETOUR: f64 = 15.0;
    /// Moves a second.
    pub const MAX_MOVES_PER_SECOND: f64 = 140.0;
}

fn default_max_moves_per_second() -> f64 {
    resolution::MAX_MOVES_PER_SECOND
}

fn default_max_velocity() -> f64 {
    300.0
}

fn default_square_corner_velocity() -> f64 {
    5.0
}

fn default_max_z_velocity() -> f64 {
    10.0
}

fn default_max_z_accel() -> f64 {
    100.0
}

fn default_pause_idle() -> f64 {
    3600.0
}

fn default_max_nozzle() -> f64 {
    300.0
}

fn default_max_bed() -> f64 {
    120.0
}

/// Whether a footprint `size` (mm) fits a bed as the slicer places it
/// (centred, not turned): `tessera check` and `tessera slice` both ask
/// this.
pub fn fits_bed(bed: [f64; 2], size: glam::DVec2) -> bool {
    size.x <= bed[0] && size.y <= bed[1]
}

impl Printer {
    /// Whether tiles are labelled as objects (see `label_objects`).
    pub fn labels_objects(&self) -> bool {
        self.label_objects
            .unwrap_or(self.flavour == Flavour::Klipper)
    }

    /// Whether a footprint `size` (mm) fits the bed, see [`fits_bed`].
    pub fn fits(&self, size: glam::DVec2) -> bool {
        fits_bed(self.bed, size)
    }

    /// Why a model with footprint `size` (mm) cannot be sliced for this
    /// printer, if it does not fit its bed.
    pub fn bed_misfit(&self, size: glam::DVec2) -> Option<String> {
        (!self.fits(size)).then(|| {
            format!(
                "the model is {:.1} × {:.1} mm, larger than the {} × {} mm bed of {}",
                size.x, size.y, self.bed[0], self.bed[1], self.name
            )
        })
    }

    /// Why garment pieces laid side by side (each a name and the bounds
    /// of its cut line, mm) cannot be printed at once on this bed: by how
    /// much the row is too large, and which pieces are too large alone.
    /// None when the row fits, or when there is one piece.
    pub fn pieces_misfit(&self, pieces: &[(&str, crate::geom::poly::BBox)]) -> Option<String> {
        use std::fmt::Write;
        if pieces.len() < 2 {
            return None;
        }
        let row = pieces
            .iter()
            .fold(crate::geom::poly::BBox::EMPTY, |a, (_, b)| a.union(b))
            .size();
        if self.fits(row) {
            return None;
        }
        let bed = glam::DVec2::new(self.bed[0], self.bed[1]);
        let over = |s: glam::DVec2| {
            let d = s - bed;
            let mut parts = Vec::new();
            if d.x > 0.0 {
                parts.push(format!("{:.1} mm wider", d.x));
            }
            if d.y > 0.0 {
                parts.push(format!("{:.1} mm deeper", d.y));
            }
            parts.join(" and ")
        };
        let mut why = format!(
            "the {} pieces laid side by side span {:.1} × {:.1} mm, {} than the {} × {} mm bed of {}",
            pieces.len(),
            row.x,
            row.y,
            over(row),
            self.bed[0],
            self.bed[1],
            self.name
        );
        for (name, b) in pieces {
            let s = b.size();
            if !self.fits(s) {
                let _ = write!(
                    why,
                    "; {name} alone is {:.1} × {:.1} mm, {}",
                    s.x,
                    s.y,
                    over(s)
                );
            }
        }
        Some(why)
    }

    pub fn pause_command(&self) -> &str {
        self.pause_command
            .as_deref()
            .unwrap_or(self.flavour.pause())
    }

    /// The line that keeps the heaters and motors alive for `seconds`, in
    /// the firmware's terms.
    pub fn idle_timeout_line(&self, seconds: f64) -> String {
        let s = seconds.round();
        match self.flavour {
            // Klipper's idle_timeout runs TURN_OFF_HEATERS and M84
            Flavour::Klipper => format!("SET_IDLE_TIMEOUT TIMEOUT={s}"),
            // Marlin and RRF: the stepper idle time (Marlin's heaters stay
            // on through M0; the bed keeps its M140)
            Flavour::Marlin | Flavour::Rrf => format!("M84 S{s}"),
        }
    }

    /// The idle timeout in force outside the pause, s.
    pub fn idle_timeout(&self) -> f64 {
        self.idle_timeout.unwrap_or(match self.flavour {
            Flavour::Klipper => 600.0,
            Flavour::Marlin => 120.0,
            Flavour::Rrf => 30.0,
        })
    }
}

pub use crate::pattern::sections::{DEFAULT_MATERIAL, DEFAULT_PRINTER};

mod library;
pub use library::{
    FABRIC_RANGES, Found, MATERIAL_RANGES, PRINTER_RANGES, Profiles, at_field, material_source,
    search_dirs,
};
