//! The top surface of a relief mesh sampled on a grid: what the texture
//! metrics and the stiffening estimate measure.

use crate::mesh::Mesh;
use glam::DVec2;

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
            if det.abs() < crate::geom::tol::DEGENERATE {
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
                    if u < -crate::geom::tol::DEGENERATE
                        || v < -crate::geom::tol::DEGENERATE
                        || u + v > 1.0 + crate::geom::tol::DEGENERATE
                    {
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
