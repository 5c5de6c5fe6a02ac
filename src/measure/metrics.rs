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

use glam::DVec2;
use serde::Serialize;

use crate::design::Built;
use crate::mesh::Mesh;
use crate::pattern::Pattern;
use crate::pattern::sections::BaseMode;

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
}

impl std::fmt::Display for Metrics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "coverage         {:.2} %", self.coverage * 100.0)?;
        writeln!(
            f,
            "lattice period   Δx {:.3} mm, Δy {:.3} mm",
            self.period[0], self.period[1]
        )?;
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
        )
    }
}

/// The top surface of a mesh over a rectangle: the highest z at each cell
/// centre, 0 where no face lies above it. Row-major, `nx` × `ny`.
pub struct HeightMap {
    pub origin: DVec2,
    pub spacing: f64,
    pub nx: usize,
    pub ny: usize,
    pub z: Vec<f64>,
}

impl HeightMap {
    pub fn of(m: &Mesh, min: DVec2, max: DVec2, spacing: f64) -> HeightMap {
        let size = (max - min).max(DVec2::splat(spacing));
        let nx = (size.x / spacing).ceil() as usize;
        let ny = (size.y / spacing).ceil() as usize;
        let mut z = vec![0.0f64; nx * ny];
        for t in &m.triangles {
            let [a, b, c] = m.triangle(t);
            let (a2, b2, c2) = (a.truncate(), b.truncate(), c.truncate());
            let det = (b2 - a2).perp_dot(c2 - a2);
            if det.abs() < 1e-12 {
                continue; // a wall, seen edge-on
            }
            let lo = a2.min(b2).min(c2);
            let hi = a2.max(b2).max(c2);
            let i0 = (((lo.x - min.x) / spacing - 0.5).ceil().max(0.0)) as usize;
            let j0 = (((lo.y - min.y) / spacing - 0.5).ceil().max(0.0)) as usize;
            let i1 = (((hi.x - min.x) / spacing - 0.5).floor()).min(nx as f64 - 1.0);
            let j1 = (((hi.y - min.y) / spacing - 0.5).floor()).min(ny as f64 - 1.0);
            if i1 < 0.0 || j1 < 0.0 {
                continue;
            }
            for j in j0..=j1 as usize {
                for i in i0..=i1 as usize {
                    let p = min + (DVec2::new(i as f64, j as f64) + 0.5) * spacing;
                    let u = (p - a2).perp_dot(c2 - a2) / det;
                    let v = (b2 - a2).perp_dot(p - a2) / det;
                    if u < -1e-12 || v < -1e-12 || u + v > 1.0 + 1e-12 {
                        continue;
                    }
                    let h = a.z + (b.z - a.z) * u + (c.z - a.z) * v;
                    let cell = &mut z[j * nx + i];
                    if h > *cell {
                        *cell = h;
                    }
                }
            }
        }
        HeightMap {
            origin: min,
            spacing,
            nx,
            ny,
            z,
        }
    }

    /// (Sa, Sq, Sdr %) by ISO 25178.
    pub fn areal(&self) -> (f64, f64, f64) {
        let n = self.z.len().max(1) as f64;
        let mean = self.z.iter().sum::<f64>() / n;
        let sa = self.z.iter().map(|z| (z - mean).abs()).sum::<f64>() / n;
        let sq = (self.z.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / n).sqrt();
        let (mut dev, mut cells) = (0.0, 0usize);
        for j in 0..self.ny.saturating_sub(1) {
            for i in 0..self.nx.saturating_sub(1) {
                let z = self.z[j * self.nx + i];
                let zx = (self.z[j * self.nx + i + 1] - z) / self.spacing;
                let zy = (self.z[(j + 1) * self.nx + i] - z) / self.spacing;
                dev += (1.0 + zx * zx + zy * zy).sqrt() - 1.0;
                cells += 1;
            }
        }
        let sdr = if cells > 0 {
            dev / cells as f64 * 100.0
        } else {
            0.0
        };
        (sa, sq, sdr)
    }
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
    let area = fabric.size().x * fabric.size().y;
    let spacing = SPACING.max((area / MAX_CELLS).sqrt());
    let hm = HeightMap::of(mesh, fabric.min, fabric.max, spacing);
    let (sa, sq, sdr) = hm.areal();
    Metrics {
        coverage: s.coverage,
        period,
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
    }
}
