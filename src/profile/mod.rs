//! Material and printer profiles (`profiles/materials/*.toml`,
//! `profiles/printers/*.toml`). Copies of the bundled ones are embedded,
//! so a fresh install works; files in these folders add to them or replace
//! them by name, later ones winning:
//!
//! 1. `profiles/` in the working directory;
//! 2. `$XDG_CONFIG_HOME/tessera/profiles` (or `~/.config/tessera/profiles`);
//! 3. `$TESSERA_PROFILES`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::files::parse_toml;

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

const EMBEDDED_MATERIALS: &[(&str, &str)] = &[
    ("pla.toml", include_str!("../profiles/materials/pla.toml")),
    ("abs.toml", include_str!("../profiles/materials/abs.toml")),
    ("tpu.toml", include_str!("../profiles/materials/tpu.toml")),
];
const EMBEDDED_FABRICS: &[(&str, &str)] =
    &[("denim.toml", include_str!("../profiles/fabrics/denim.toml"))];
const EMBEDDED_PRINTERS: &[(&str, &str)] = &[
    (
        "generic-marlin.toml",
        include_str!("../profiles/printers/generic-marlin.toml"),
    ),
    (
        "prusa-mk3s.toml",
        include_str!("../profiles/printers/prusa-mk3s.toml"),
    ),
    (
        "klipper.toml",
        include_str!("../profiles/printers/klipper.toml"),
    ),
    (
        "large-format-klipper.toml",
        include_str!("../profiles/printers/large-format-klipper.toml"),
    ),
];

pub use crate::pattern::sections::{DEFAULT_MATERIAL, DEFAULT_PRINTER};

/// Where a profile came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Found<T> {
    pub profile: T,
    /// "embedded" or the file's path.
    pub origin: String,
}

/// Every known profile of each kind.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Profiles {
    pub materials: Vec<Found<Material>>,
    pub printers: Vec<Found<Printer>>,
    pub fabrics: Vec<Found<Fabric>>,
}

/// The folders searched for profiles, in order.
pub fn search_dirs() -> Vec<PathBuf> {
    crate::files::config_search("profiles", "TESSERA_PROFILES")
}

fn add<T>(list: &mut Vec<Found<T>>, f: Found<T>, name: impl Fn(&T) -> &str) {
    let n = name(&f.profile).to_string();
    list.retain(|x| name(&x.profile) != n);
    list.push(f);
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn read(path: &Path) -> Result<String> {
    crate::files::read_text(path)
}

/// The range of every number a material may hold: (field, least, most).
pub const MATERIAL_RANGES: &[(&str, f64, f64)] = &[
    ("nozzle_temperature", 0.0, 500.0),
    ("first_layer_nozzle_temperature", 0.0, 500.0),
    ("bed_temperature", 0.0, 200.0),
    ("first_layer_bed_temperature", 0.0, 200.0),
    ("standby_temperature", 0.0, 500.0),
    ("fan", 0.0, 100.0),
    ("first_layer_fan", 0.0, 100.0),
    ("perimeter_speed", 0.1, 1000.0),
    ("infill_speed", 0.1, 1000.0),
    ("first_layer_speed", 0.1, 1000.0),
    ("travel_speed", 0.1, 1000.0),
    ("retract_length", 0.0, 20.0),
    ("retract_speed", 0.1, 500.0),
    ("z_hop", 0.0, 10.0),
    ("max_volumetric_speed", 0.1, 200.0),
    ("flow", 0.1, 3.0),
    ("density", 0.1, 25.0),
    ("fabric_layer_speed", 0.1, 1000.0),
    ("fabric_layer_flow", 0.1, 3.0),
    ("max_overhang", 0.0, 90.0),
    ("modulus", 0.1, 1e6),
];

/// The range of every number a fabric may hold.
pub const FABRIC_RANGES: &[(&str, f64, f64)] = &[
    ("thickness", 0.0, 20.0),
    ("weight", 1.0, 5000.0),
    ("rigidity", 0.01, 1e6),
];

/// The range of every number a printer may hold (each of a pair).
pub const PRINTER_RANGES: &[(&str, f64, f64)] = &[
    ("bed", 1.0, 5000.0),
    ("max_height", 1.0, 5000.0),
    ("max_nozzle_temperature", 0.0, 500.0),
    ("max_bed_temperature", 0.0, 200.0),
    ("nozzle_diameter", 0.05, 3.0),
    ("filament_diameter", 0.5, 5.0),
    ("max_acceleration", 1.0, 100_000.0),
    ("max_velocity", 1.0, 5000.0),
    ("square_corner_velocity", 0.0, 100.0),
    ("max_z_velocity", 0.1, 1000.0),
    ("max_z_accel", 1.0, 100_000.0),
    ("park", 0.0, 5000.0),
    ("pause_lift", 0.0, 1000.0),
    ("pause_idle_timeout", 60.0, 604_800.0),
    ("idle_timeout", 0.0, 604_800.0),
    ("thumbnails", 8.0, 1024.0),
    ("path_deviation", 0.0, 1.0),
    ("width_deviation", 0.0, 1.0),
    ("area_deviation", 0.0, 10.0),
    ("min_move", 0.0, 10.0),
    ("min_gap_fill_length", 0.0, 100.0),
    ("min_gap_fill_volume", 0.0, 100.0),
    ("max_detour", 0.0, 1000.0),
    ("max_moves_per_second", 10.0, 100_000.0),
];

/// Every number of a profile within its range, or a located error in
/// the profile's file: its line and column, the field and the range.
fn in_range<T: Serialize>(
    file: &str,
    text: &str,
    profile: &T,
    ranges: &[(&str, f64, f64)],
) -> Result<()> {
    let Ok(toml::Value::Table(t)) = toml::Value::try_from(profile) else {
        return Ok(());
    };
    for &(field, lo, hi) in ranges {
        let values: Vec<f64> = match t.get(field) {
            Some(toml::Value::Float(v)) => vec![*v],
            Some(toml::Value::Integer(v)) => vec![*v as f64],
            // an array, or an array of arrays (the thumbnails' sizes)
            Some(toml::Value::Array(a)) => a
                .iter()
                .flat_map(|v| match v {
                    toml::Value::Array(inner) => inner.clone(),
                    v => vec![v.clone()],
                })
                .filter_map(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
                .collect(),
            _ => continue,
        };
        let Some(bad) = values
            .iter()
            .find(|v| !v.is_finite() || **v < lo || **v > hi)
        else {
            continue;
        };
        let num = crate::pattern::validate::num;
        return Err(at_field(
            file,
            text,
            field,
            format!("{field} = {} is out of range", num(*bad)),
            format!("{field} = {} to {}", num(lo), num(hi)),
        ));
    }
    Ok(())
}

/// A located error at `field = …` in a profile's text.
pub fn at_field(file: &str, text: &str, field: &str, message: String, help: String) -> Error {
    let (line, column) = field_position(text, field);
    Error::Input(vec![crate::error::Diagnostic {
        file: file.to_string(),
        line,
        column,
        rule: None,
        key: Some(field.to_string()),
        message,
        help: Some(help),
    }])
}

/// The line and column of `field = …` in a profile's text (0, 0 when the
/// field is not written there).
fn field_position(text: &str, field: &str) -> (usize, usize) {
    text.lines()
        .enumerate()
        .find_map(|(i, l)| {
            let t = l.trim_start();
            let rest = t.strip_prefix(field)?;
            rest.trim_start()
                .starts_with('=')
                .then(|| (i + 1, l.len() - t.len() + 1))
        })
        .unwrap_or((0, 0))
}

/// A material read from `file`, its numbers in range.
fn material(file: &str, text: &str) -> Result<Material> {
    let m: Material = parse_toml(file, text)?;
    in_range(file, text, &m, MATERIAL_RANGES)?;
    Ok(m)
}

/// A fabric read from `file`, its numbers in range.
fn fabric(file: &str, text: &str) -> Result<Fabric> {
    let f: Fabric = parse_toml(file, text)?;
    in_range(file, text, &f, FABRIC_RANGES)?;
    Ok(f)
}

/// The profiles of one kind, in `kind/` (`materials`, …): the embedded
/// ones, then each folder's, a later one replacing an earlier of its
/// name.
fn load_kind<T>(
    kind: &str,
    embedded: &[(&str, &str)],
    dirs: &[PathBuf],
    parse: fn(&str, &str) -> Result<T>,
    name: fn(&T) -> &str,
) -> Result<Vec<Found<T>>> {
    let mut list = Vec::new();
    for (f, text) in embedded {
        let profile = parse(&format!("<embedded>/{kind}/{f}"), text)?;
        let origin = "embedded".into();
        add(&mut list, Found { profile, origin }, name);
    }
    for d in dirs {
        for f in files(&d.join(kind)) {
            let profile = parse(&f.display().to_string(), &read(&f)?)?;
            let origin = f.display().to_string();
            add(&mut list, Found { profile, origin }, name);
        }
    }
    Ok(list)
}

/// A printer read from `file`, its numbers in range and its park
/// position on its bed.
fn printer(file: &str, text: &str) -> Result<Printer> {
    let p: Printer = parse_toml(file, text)?;
    in_range(file, text, &p, PRINTER_RANGES)?;
    if p.park[0] > p.bed[0] || p.park[1] > p.bed[1] {
        return Err(at_field(
            file,
            text,
            "park",
            format!(
                "park = [{}, {}] is off the {} × {} mm bed",
                p.park[0], p.park[1], p.bed[0], p.bed[1]
            ),
            format!("park = [x, y] with x ≤ {} and y ≤ {}", p.bed[0], p.bed[1]),
        ));
    }
    Ok(p)
}

impl Profiles {
    /// The embedded profiles, then those in `dirs`.
    pub fn load(dirs: &[PathBuf]) -> Result<Profiles> {
        Ok(Profiles {
            materials: load_kind("materials", EMBEDDED_MATERIALS, dirs, material, |m| &m.name)?,
            printers: load_kind("printers", EMBEDDED_PRINTERS, dirs, printer, |p| &p.name)?,
            fabrics: load_kind("fabrics", EMBEDDED_FABRICS, dirs, fabric, |f| &f.name)?,
        })
    }

    /// The embedded profiles and those in the usual folders.
    pub fn discover() -> Result<Profiles> {
        Profiles::load(&search_dirs())
    }

    /// [`Profiles::discover`] once per process (a check or a sweep asks
    /// for the bed many times), falling back to the embedded profiles when
    /// a user file is broken; `slice` reports such files through
    /// `discover`.
    pub fn cached() -> &'static Profiles {
        static ONCE: std::sync::OnceLock<Profiles> = std::sync::OnceLock::new();
        ONCE.get_or_init(|| {
            Profiles::discover()
                .or_else(|_| Profiles::load(&[]))
                .unwrap_or_default()
        })
    }

    pub fn material(&self, name: &str, from: &str) -> Result<&Material> {
        named("material", &self.materials, name, from, |m| &m.name)
    }

    pub fn fabric(&self, name: &str, from: &str) -> Result<&Fabric> {
        named("fabric", &self.fabrics, name, from, |f| &f.name)
    }

    pub fn printer(&self, name: &str, from: &str) -> Result<&Printer> {
        named("printer", &self.printers, name, from, |p| &p.name)
    }
}

/// The profile of `kind` called `name` in `list`, or an error (from
/// `from`) that lists the names there are.
fn named<'a, T>(
    kind: &str,
    list: &'a [Found<T>],
    name: &str,
    from: &str,
    name_of: fn(&T) -> &str,
) -> Result<&'a T> {
    list.iter()
        .map(|f| &f.profile)
        .find(|p| name_of(p) == name)
        .ok_or_else(|| unknown(kind, name, from, list.iter().map(|f| name_of(&f.profile))))
}

impl Profiles {
    /// Where a material profile came from: its file, or the embedded copy.
    pub fn material_origin(&self, name: &str) -> Option<&str> {
        self.materials
            .iter()
            .find(|m| m.profile.name == name)
            .map(|m| m.origin.as_str())
    }
}

/// The text of a material profile and the name to show for it: its file,
/// or the embedded copy under `<embedded>/materials/`.
pub fn material_source(name: &str, origin: &str) -> Option<(String, String)> {
    if origin == "embedded" {
        let file = format!("{name}.toml");
        EMBEDDED_MATERIALS
            .iter()
            .find(|(f, _)| *f == file)
            .map(|(f, t)| (format!("<embedded>/materials/{f}"), t.to_string()))
    } else {
        std::fs::read_to_string(origin)
            .ok()
            .map(|t| (origin.to_string(), t))
    }
}

fn unknown<'a>(kind: &str, name: &str, from: &str, names: impl Iterator<Item = &'a str>) -> Error {
    let names: Vec<&str> = names.collect();
    Error::usage(
        from,
        format!("unknown {kind} profile {name:?}"),
        format!(
            "{kind} = one of {} (tessera profiles lists them and where they come from)",
            names.join(", ")
        ),
    )
}
