//! One slicing setup for every front end: the pattern's print section,
//! the profiles and the user's overrides (command-line options) become the
//! settings, material and printer of a slice. `tessera slice`, `tessera
//! layers` and the editor all go through [`setup`].

use super::{Infill, Seam, Settings, Walls};
use crate::error::{Error, Result};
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
    pub relative_e: bool,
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
    let mut st = Settings::for_print(print, printer);
    let check = |what: &str, v: f64, lo: f64, hi: f64| -> Result<f64> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(Error::usage(
                format!("--{what}"),
                format!("--{what} {v} is out of range"),
                format!("{lo} to {hi}"),
            ))
        }
    };
    if let Some(v) = o.fabric_thickness {
        st.fabric_thickness = check("fabric-thickness", v, 0.0, 20.0)?;
    }
    if let Some(v) = o.adhesion_height {
        st.adhesion_height = check("adhesion-height", v, 0.0, 1000.0)?;
    }
    for &v in &o.pause_at {
        st.pause_at.push(check("pause-at", v, 0.0, 1000.0)?);
    }
    if let Some(v) = o.layer_height {
        st.layer_height = check("layer-height", v, 0.04, printer.nozzle_diameter * 0.8)?;
        st.first_layer_height = st.layer_height.max(0.2).min(printer.nozzle_diameter * 0.8);
    }
    if let Some(v) = o.density {
        st.density = check("density", v, 0.0, 100.0)? / 100.0;
    }
    if let Some(v) = o.perimeters {
        st.perimeters = check("perimeters", v as f64, 0.0, 20.0)? as u32;
    }
    st.relative_e = o.relative_e;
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
