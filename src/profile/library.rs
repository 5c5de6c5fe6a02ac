//! The profiles there are: the embedded copies, then the user's folders
//! (`./profiles`, the config folder, `$TESSERA_PROFILES`), each file read
//! with its numbers in range, and found by name.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{Fabric, Material, Printer};
use crate::error::{Error, Result};
use crate::files::parse_toml;

const EMBEDDED_MATERIALS: &[(&str, &str)] = &[
    (
        "pla.toml",
        include_str!("../../profiles/materials/pla.toml"),
    ),
    (
        "abs.toml",
        include_str!("../../profiles/materials/abs.toml"),
    ),
    (
        "tpu.toml",
        include_str!("../../profiles/materials/tpu.toml"),
    ),
];
const EMBEDDED_FABRICS: &[(&str, &str)] = &[(
    "denim.toml",
    include_str!("../../profiles/fabrics/denim.toml"),
)];
const EMBEDDED_PRINTERS: &[(&str, &str)] = &[
    (
        "generic-marlin.toml",
        include_str!("../../profiles/printers/generic-marlin.toml"),
    ),
    (
        "prusa-mk3s.toml",
        include_str!("../../profiles/printers/prusa-mk3s.toml"),
    ),
    (
        "klipper.toml",
        include_str!("../../profiles/printers/klipper.toml"),
    ),
    (
        "large-format-klipper.toml",
        include_str!("../../profiles/printers/large-format-klipper.toml"),
    ),
];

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_editor_s_materials_are_the_embedded_profiles_in_order() {
        // the pattern's choices for `print.material` (the default first)
        // are what tessera carries, by the profiles' own names
        let names: Vec<String> = EMBEDDED_MATERIALS
            .iter()
            .map(|(f, text)| material(f, text).unwrap().name)
            .collect();
        assert_eq!(names, crate::pattern::sections::MATERIALS);
        assert_eq!(names[0], crate::pattern::sections::DEFAULT_MATERIAL);
    }
}
