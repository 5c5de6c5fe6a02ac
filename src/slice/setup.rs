//! One slicing setup for every front end: the pattern's print section,
//! the profiles and the user's overrides (command-line options) become the
//! settings, material and printer of a slice. `tessera slice`, `tessera
//! layers` and the editor all go through [`setup`].

use super::{Infill, Seam, Settings, Walls};
use crate::error::{Error, Result};
use crate::pattern::validate::num;
use crate::profile::{DEFAULT_MATERIAL, DEFAULT_PRINTER, Material, Printer, Profiles};

/// What may be set for one slice on top of the pattern and the profiles;
/// `None` keeps the pattern's value or the default.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    pub material: Option<String>,
    pub printer: Option<String>,
    pub fabric_thickness: Option<f64>,
    pub adhesion_height: Option<f64>,
    /// More pause heights, mm.
    pub pause_at: Vec<f64>,
    pub layer_height: Option<f64>,
    pub infill: Option<Infill>,
    /// Sparse infill density, %.
    pub density: Option<f64>,
    pub perimeters: Option<u32>,
    pub seam: Option<Seam>,
    pub walls: Option<Walls>,
    /// Relative E on or off, over the printer's `relative_e`.
    pub relative_e: Option<bool>,
    /// Arcs on or off, over the printer's `arcs`.
    pub arcs: Option<bool>,
}

/// The settings, material and printer of a slice.
#[derive(Clone, Debug)]
pub struct Setup<'a> {
    pub settings: Settings,
    pub material: &'a Material,
    pub printer: &'a Printer,
}

/// Resolve a slice's setup. `from` names the pattern or mesh in messages
/// about unknown profiles; a value out of range names its option.
pub fn setup<'a>(
    profiles: &'a Profiles,
    print: Option<&crate::pattern::Print>,
    o: &Overrides,
    from: &str,
) -> Result<Setup<'a>> {
    let mat_name = o
        .material
        .clone()
        .or_else(|| print.and_then(|p| p.material.clone()))
        .unwrap_or_else(|| DEFAULT_MATERIAL.into());
    let prn_name = o
        .printer
        .clone()
        .or_else(|| print.and_then(|p| p.printer.clone()))
        .unwrap_or_else(|| DEFAULT_PRINTER.into());
    let material = profiles.material(&mat_name, from)?;
    let printer = profiles.printer(&prn_name, from)?;
    // a fabric named is one there is: its thickness raises the print
    if let Some(f) = print.and_then(|p| p.fabric.as_deref()) {
        profiles.fabric(f, from)?;
    }
    within_firmware(profiles, material, printer)?;
    let mut st = Settings::for_print(print, printer);
    let check = |what: &str, v: f64, lo: f64, hi: f64| -> Result<f64> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(Error::usage(
                format!("--{what}"),
                format!("--{what} {v} is out of range"),
                // rounded for people: 0.32, not 0.32000000000000006
                format!("{} to {}", num(lo), num(hi)),
            ))
        }
    };
    let typed = |what: &str, v: f64| format!("--{what} {}", num(v));
    if let Some(p) = &o.printer {
        st.flags.printer = Some(format!("--printer {p}"));
    }
    if let Some(v) = o.fabric_thickness {
        st.fabric_thickness = check("fabric-thickness", v, 0.0, 20.0)?;
        st.flags.fabric_thickness = Some(typed("fabric-thickness", v));
    }
    if let Some(v) = o.adhesion_height {
        st.adhesion_height = check("adhesion-height", v, 0.0, 1000.0)?;
        st.flags.adhesion_height = Some(typed("adhesion-height", v));
    }
    for &v in &o.pause_at {
        st.pause_at.push(check("pause-at", v, 0.0, 1000.0)?);
        st.flags.pause_at.push(typed("pause-at", v));
    }
    if let Some(v) = o.layer_height {
        st.layer_height = check("layer-height", v, 0.04, printer.nozzle_diameter * 0.8)?;
        st.flags.layer_height = Some(typed("layer-height", v));
        st.first_layer_height = st.layer_height.max(0.2).min(printer.nozzle_diameter * 0.8);
    }
    if let Some(v) = o.density {
        st.density = check("density", v, 0.0, 100.0)? / 100.0;
    }
    if let Some(v) = o.perimeters {
        st.perimeters = check("perimeters", v as f64, 0.0, 20.0)? as u32;
    }
    if let Some(r) = o.relative_e {
        st.relative_e = r;
    }
    if let Some(a) = o.arcs {
        st.arcs = a;
    }
    if let Some(i) = o.infill {
        st.infill = i;
    }
    if let Some(x) = o.seam {
        st.seam = x;
    }
    if let Some(x) = o.walls {
        st.walls = x;
    }
    Ok(Setup {
        settings: st,
        material,
        printer,
    })
}

/// Why a layout's garment pieces do not fit the bed of `printer`, at
/// `tiling.fabric.pieces` (the command line's `pipeline::pieces_fit`
/// locates it in the pattern's file); none when they fit.
pub fn pieces_misfit(b: &crate::design::Built, printer: &Printer) -> Option<crate::error::Problem> {
    use crate::error::{Key, Problem};
    let why = printer.pieces_misfit(&b.layout.piece_bounds())?;
    Some(
        Problem::new(
            vec![
                Key::Field("tiling".into()),
                Key::Field("fabric".into()),
                Key::Field("pieces".into()),
            ],
            why,
        )
        .help("print fewer pieces at a time, lay them closer (`spacing`), or a printer with a larger bed (print.printer)"),
    )
}

/// Refuse a material whose temperatures the printer's firmware would not
/// reach (or that are below zero): a located error in the material's
/// profile, before any G-code is written.
fn within_firmware(profiles: &Profiles, m: &Material, p: &Printer) -> Result<()> {
    let nozzle = [
        ("nozzle_temperature", Some(m.nozzle_temperature)),
        (
            "first_layer_nozzle_temperature",
            Some(m.first_layer_nozzle_temperature),
        ),
        ("standby_temperature", m.standby_temperature),
    ];
    let bed = [
        ("bed_temperature", Some(m.bed_temperature)),
        (
            "first_layer_bed_temperature",
            Some(m.first_layer_bed_temperature),
        ),
    ];
    let limits = nozzle
        .iter()
        .map(|x| (x, p.max_nozzle_temperature, "max_nozzle_temperature"))
        .chain(
            bed.iter()
                .map(|x| (x, p.max_bed_temperature, "max_bed_temperature")),
        );
    for (&(field, v), max, limit) in limits {
        let Some(v) = v else { continue };
        if v >= 0.0 && v <= max {
            continue;
        }
        let origin = profiles.material_origin(&m.name).unwrap_or("embedded");
        let (file, text) = crate::profile::material_source(&m.name, origin)
            .unwrap_or_else(|| (origin.to_string(), String::new()));
        let message = if v < 0.0 || !v.is_finite() {
            format!(
                "material {:?}: {field} = {v} °C is not a temperature a heater can hold",
                m.name
            )
        } else {
            format!(
                "material {:?}: {field} = {v} °C is above what printer {:?} allows ({limit} = {max} °C): its firmware would stop the print",
                m.name, p.name
            )
        };
        return Err(crate::profile::at_field(
            &file,
            &text,
            field,
            message,
            format!(
                "{field} = 0 to {max} for this printer; or a printer profile whose firmware allows more ({limit})"
            ),
        ));
    }
    Ok(())
}
