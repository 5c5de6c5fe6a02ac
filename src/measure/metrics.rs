//! Texture metrics (section 1.4 of the paper: the haptic design space made
//! measurable).
//!
//! - coverage: printed area / fabric area;
//! - lattice period Δx, Δy (mm) and spatial frequency 1/Δ (per mm);
//! - element-to-gap ratio: (Δx − g) / g, the element's extent along the
//!   lattice against the gap between elements;
//! - protrusion height: the highest point of the relief above the base
//!   plate (or the fabric);
//! - edge density: outline length per fabric area (mm / mm²);
//! - island count: separate printed pieces;
//! - areal parameters of ISO 25178 from a height map of the relief over
//!   the fabric (the top surface of the mesh, 0 where nothing is printed),
//!   sampled at cell centres `spacing` apart:
//!   Sa = mean |z − z̄|, Sq = √(mean (z − z̄)²), and Sdr, the developed
//!   interfacial area ratio, Σ (√(1 + z_x² + z_y²) − 1) / n in %, with
//!   forward differences. Steps are walls, so Sdr depends on the spacing,
//!   which is reported with it.

use serde::Serialize;

use crate::design::Built;
use crate::mesh::Mesh;
use crate::pattern::Pattern;
use crate::pattern::sections::BaseMode;

use super::flex::{Hinges, flex, on_fabric};
pub use super::height_map::HeightMap;

/// Height-map spacing, mm (coarser for fabrics past 1 million cells).
pub const SPACING: f64 = 0.25;
const MAX_CELLS: f64 = 1.0e6;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    pub coverage: f64,
    /// Lattice period (Δx, Δy), mm.
    pub period: [f64; 2],
    /// Spatial frequency 1/Δ, per mm.
    pub frequency: [f64; 2],
    /// (Δx − g) / g; `None` for g = 0.
    pub element_to_gap: Option<f64>,
    /// mm.
    pub protrusion_height: f64,
    /// mm of outline per mm² of fabric.
    pub edge_density: f64,
    pub islands: usize,
    /// ISO 25178 Sa and Sq, mm; Sdr in %.
    pub sa: f64,
    pub sq: f64,
    pub sdr: f64,
    /// Height-map spacing used, mm.
    pub spacing: f64,
    /// The tiling has no lattice (an aperiodic one): the period is the
    /// mean tile's side, both ways.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub aperiodic: bool,
    /// How much the print stiffens the fabric, where the pattern names
    /// its fabric (`[print] fabric`) and the material has a modulus.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flex: Option<super::flex::Flex>,
    /// Why there is no `flex`.
    #[serde(skip)]
    pub flex_missing: Option<String>,
}

impl std::fmt::Display for Metrics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "coverage         {:.2} %", self.coverage * 100.0)?;
        if self.aperiodic {
            writeln!(
                f,
                "mean pitch       {:.3} mm both ways (no lattice: the mean tile's side)",
                self.period[0]
            )?;
        } else {
            writeln!(
                f,
                "lattice period   Δx {:.3} mm, Δy {:.3} mm",
                self.period[0], self.period[1]
            )?;
        }
        writeln!(
            f,
            "frequency        {:.4} /mm, {:.4} /mm",
            self.frequency[0], self.frequency[1]
        )?;
        match self.element_to_gap {
            Some(r) => writeln!(f, "element : gap    {r:.3}")?,
            None => writeln!(f, "element : gap    - (no gap)")?,
        }
        writeln!(f, "protrusion       {:.3} mm", self.protrusion_height)?;
        writeln!(f, "edge density     {:.4} mm/mm²", self.edge_density)?;
        writeln!(f, "islands          {}", self.islands)?;
        write!(
            f,
            "Sa {:.4} mm, Sq {:.4} mm, Sdr {:.2} % (height map every {} mm)",
            self.sa, self.sq, self.sdr, self.spacing
        )?;
        match (&self.flex, &self.flex_missing) {
            (Some(x), _) => {
                write!(f, "\n{x}\nstiffening by direction (log, x to the right):")?;
                for l in x.polar(12, 6) {
                    write!(f, "\n  {l}")?;
                }
                Ok(())
            }
            (None, Some(why)) => write!(f, "\nstiffening       - ({why})"),
            (None, None) => Ok(()),
        }
    }
}

/// The height map's spacing over a fabric's bounds: [`SPACING`], or
/// coarser past a million cells.
pub fn spacing_for(fabric: crate::geom::poly::BBox) -> f64 {
    let area = fabric.size().x * fabric.size().y;
    SPACING.max((area / MAX_CELLS).sqrt())
}

/// The metrics of a built design and its relief mesh.
pub fn metrics(p: &Pattern, b: &Built, mesh: &Mesh) -> Metrics {
    let s = crate::measure::stats::stats(&b.layout, b.motif.shapes.len());
    let period = [b.layout.step.0.x, b.layout.step.1.y];
    let freq = |d: f64| if d > 0.0 { 1.0 / d } else { 0.0 };
    let g = p.tiling.gap;
    let base = if p.relief.base == BaseMode::None {
        0.0
    } else {
        p.relief
            .base_thickness
            .unwrap_or(crate::relief::DEFAULT_BASE)
    };
    let top = if mesh.vertices.is_empty() {
        0.0
    } else {
        mesh.bbox().1.z
    };
    let fabric = b.layout.fabric.bbox();
    let spacing = spacing_for(fabric);
    let hm = HeightMap::of(mesh, fabric.min, fabric.max, spacing);
    let (sa, sq, sdr) = hm.areal();
    let (flex, flex_missing) = match flex_of_map(p, b, &hm, top) {
        Ok(x) => (Some(x), None),
        Err(why) => (None, Some(why)),
    };
    Metrics {
        coverage: s.coverage,
        period,
        aperiodic: b.layout.aperiodic.is_some(),
        frequency: [freq(period[0]), freq(period[1])],
        element_to_gap: (g > 0.0).then(|| (period[0] - g) / g),
        protrusion_height: (top - base).max(0.0),
        edge_density: if s.fabric_area > 0.0 {
            s.path_length / s.fabric_area
        } else {
            0.0
        },
        islands: s.polygons,
        sa,
        sq,
        sdr,
        spacing,
        flex,
        flex_missing,
    }
}

/// The bending estimate of a design over its height map (whose highest
/// point is `top` mm), with the pattern's fabric and material profiles;
/// why not, when it names no fabric or its material has no modulus.
pub fn flex_of_map(
    p: &crate::pattern::Pattern,
    b: &crate::design::Built,
    hm: &HeightMap,
    top: f64,
) -> Result<super::flex::Flex, String> {
    let profiles = crate::profile::Profiles::cached();
    let Some(name) = p.print.fabric.as_deref() else {
        return Err(
            "name the fabric: [print] fabric = \"denim\"; `tessera fabric` measures your own"
                .into(),
        );
    };
    let fabric = profiles
        .fabric(name, "[print] fabric")
        .map_err(|e| e.to_string())?;
    let m = p
        .print
        .material
        .as_deref()
        .unwrap_or(crate::profile::DEFAULT_MATERIAL);
    let material = profiles
        .material(m, "[print] material")
        .map_err(|e| e.to_string())?;
    let Some(modulus) = material.modulus else {
        return Err(format!(
            "the material {m} has no modulus (MPa) in its profile"
        ));
    };
    let rect = p.tiling.fabric.shape == crate::pattern::rule::RegionShape::Rect;
    let on = if rect {
        Vec::new()
    } else {
        let rings: Vec<&[crate::units::IPoint]> = b
            .layout
            .fabric_polygons
            .iter()
            .flat_map(|q| q.rings().map(|r| r.as_slice()))
            .collect();
        on_fabric(hm, &rings)
    };
    let hinges = Hinges {
        pitch: [b.layout.step.0.length(), b.layout.step.1.length()],
        gap: p.tiling.gap,
        height: top,
    };
    Ok(flex(hm, &on, fabric.rigidity, modulus, hinges))
}

/// [`flex_of_map`] over the height map of `mesh` (the design's relief), at the
/// metrics' spacing.
pub fn flex_of_design(
    p: &crate::pattern::Pattern,
    b: &crate::design::Built,
    mesh: &crate::mesh::Mesh,
) -> Result<super::flex::Flex, String> {
    let fabric = b.layout.fabric.bbox();
    let spacing = spacing_for(fabric);
    let hm = HeightMap::of(mesh, fabric.min, fabric.max, spacing);
    let top = if mesh.vertices.is_empty() {
        0.0
    } else {
        mesh.bbox().1.z
    };
    flex_of_map(p, b, &hm, top)
}
