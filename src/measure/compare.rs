//! Two meshes of one design held against each other: tessera's and the
//! one OpenSCAD/CGAL renders from the SCAD export. Used by the
//! `scad-reference` regression tests and by `tessera crosscheck`.
//!
//! Both programs approximate every arc by an inscribed polygon with the
//! same segment count (Clipper2's 50 a turn against `$fn = 50` for
//! offsets; the same `$fn` for circles and fillets), so what remains
//! between them is where the chord vertices fall, float32 in STL files
//! (about 1e-5 mm at 100 mm) and tessera's integer micrometres against
//! CGAL's exact arithmetic. The tolerances below are set from that.

use std::fmt;

use glam::DVec3;
use serde::Serialize;

use crate::geom::clip;
use crate::mesh::Mesh;
use crate::mesh::section::section;

/// The agreement required between the two meshes.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Tolerances {
    /// Relative volume difference. An inscribed n-gon misses
    /// 1 − sin(2π/n)·n/2π of its disc: 0.26 % at n = 50 for a round end
    /// or join; the two sides miss nearly the same amount, and only the
    /// parts of the texture that are arcs miss anything, so 0.5 % leaves
    /// a clear margin while a wrong rule (a 1° turn, a 1 % scale) moves
    /// the volume by more.
    pub volume: f64,
    /// Relative surface area difference. Side walls follow the perimeter,
    /// which an inscribed polygon shortens by 1 − sin(π/n)/(π/n), 0.07 % at
    /// n = 50; tops and bottoms are the section area. 1 % allows for the
    /// faces CGAL splits differently without hiding a missing wall.
    pub area: f64,
    /// Bounding box, each of the six coordinates, mm. Extremes lie on arcs,
    /// where either side's vertex is within the chord tolerance of the true
    /// curve; 0.05 mm is that (0.02 mm at the default quality) plus µm
    /// rounding, and far below a printer's resolution.
    pub bbox: f64,
    /// Symmetric-difference area of a cross-section over its area. Two
    /// inscribed polygons of one arc differ in slivers no wider than the
    /// sagitta; over a stroke band that is about sagitta / width, 0.1 % at
    /// 2 mm strokes and the default quality, so 0.5 %.
    pub section: f64,
    /// Two-sided surface distance beyond the chord tolerance, mm: each
    /// surface lies within the chord tolerance of the exact design, hence
    /// the chord tolerance between them; 0.05 mm covers STL float32 and µm
    /// rounding of the offsets.
    pub distance: f64,
}

pub const TOLERANCES: Tolerances = Tolerances {
    volume: 0.005,
    area: 0.01,
    bbox: 0.05,
    section: 0.005,
    distance: 0.05,
};

/// Cross-sections are taken at these fractions of the reference height.
pub const SECTION_HEIGHTS: [f64; 4] = [0.15, 0.4, 0.65, 0.9];

/// One metric of a comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub metric: String,
    pub tessera: f64,
    pub reference: f64,
    /// The measured difference, in the metric's own terms (relative for
    /// volume, area and sections; mm for the box and the distance).
    pub difference: f64,
    pub limit: f64,
    /// "%" or "mm": how `difference` and `limit` read.
    pub unit: &'static str,
    pub ok: bool,
}

/// The whole comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    pub rows: Vec<Row>,
    /// Loops the sections had to close or drop (0 on clean meshes).
    pub section_repairs: usize,
}

impl Comparison {
    pub fn ok(&self) -> bool {
        self.rows.iter().all(|r| r.ok)
    }

    pub fn failures(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| !r.ok)
    }
}

impl fmt::Display for Row {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (d, l) = if self.unit == "%" {
            (
                format!("{:.4} %", self.difference * 100.0),
                format!("{:.2} %", self.limit * 100.0),
            )
        } else {
            (
                format!("{:.4} mm", self.difference),
                format!("{:.3} mm", self.limit),
            )
        };
        write!(
            f,
            "{:<22} {:>14.4} {:>14.4} {:>12} {:>10}  {}",
            self.metric,
            self.tessera,
            self.reference,
            d,
            l,
            if self.ok { "ok" } else { "FAIL" }
        )
    }
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<22} {:>14} {:>14} {:>12} {:>10}  verdict",
            "metric", "tessera", "reference", "difference", "limit"
        )?;
        for r in &self.rows {
            writeln!(f, "{r}")?;
        }
        if self.section_repairs > 0 {
            writeln!(
                f,
                "({} section loops were closed across gaps or dropped)",
                self.section_repairs
            )?;
        }
        write!(
            f,
            "{}",
            if self.ok() {
                "agree: every metric within its tolerance"
            } else {
                "DISAGREE: see the FAIL rows"
            }
        )
    }
}

fn relative(metric: &str, a: f64, b: f64, limit: f64) -> Row {
    let d = (a - b).abs() / b.abs().max(crate::geom::tol::DEGENERATE);
    Row {
        metric: metric.into(),
        tessera: a,
        reference: b,
        difference: d,
        limit,
        unit: "%",
        ok: d <= limit,
    }
}

/// A height near `z` that no vertex of either mesh lies within 1 µm of.
fn clear_height(z: f64, meshes: [&Mesh; 2]) -> f64 {
    let mut h = z;
    for _ in 0..100 {
        if meshes
            .iter()
            .all(|m| m.vertices.iter().all(|v| (v.z - h).abs() > 1e-3))
        {
            return h;
        }
        h += 2.3e-3;
    }
    h
}

/// Compare `ours` with `reference`. `chord` is the design's chord
/// tolerance (see [`crate::export::scad::chord_tolerance`]).
pub fn compare(ours: &Mesh, reference: &Mesh, chord: f64, tol: &Tolerances) -> Comparison {
    let mut rows = vec![
        relative(
            "volume (mm³)",
            ours.volume(),
            reference.volume(),
            tol.volume,
        ),
        relative(
            "surface area (mm²)",
            ours.area(),
            reference.area(),
            tol.area,
        ),
    ];
    // the bounding box: its worst coordinate
    let (a0, a1) = ours.bbox();
    let (b0, b1) = reference.bbox();
    let coords = [
        ("bbox min x", a0.x, b0.x),
        ("bbox min y", a0.y, b0.y),
        ("bbox min z", a0.z, b0.z),
        ("bbox max x", a1.x, b1.x),
        ("bbox max y", a1.y, b1.y),
        ("bbox max z", a1.z, b1.z),
    ];
    let worst = coords
        .iter()
        .max_by(|p, q| (p.1 - p.2).abs().total_cmp(&(q.1 - q.2).abs()))
        .unwrap();
    let d = (worst.1 - worst.2).abs();
    rows.push(Row {
        metric: format!("{} (mm)", worst.0),
        tessera: worst.1,
        reference: worst.2,
        difference: d,
        limit: tol.bbox,
        unit: "mm",
        ok: d <= tol.bbox,
    });
    // cross-sections
    let mut repairs = 0;
    for f in SECTION_HEIGHTS {
        let z = clear_height(b0.z + (b1.z - b0.z) * f, [ours, reference]);
        let (sa, sb) = (section(ours, z), section(reference, z));
        repairs += sa.closed_gaps + sa.dropped_chains + sb.closed_gaps + sb.dropped_chains;
        let (aa, ab) = (sa.area_mm2(), sb.area_mm2());
        let both: f64 = clip::intersect(&sa.polygons, &sb.polygons)
            .iter()
            .map(|p| p.area_mm2())
            .sum();
        let xor = (aa + ab - 2.0 * both).max(0.0);
        let d = xor / ab.max(crate::geom::tol::DEGENERATE);
        rows.push(Row {
            metric: format!("section z={z:.3} (mm²)"),
            tessera: aa,
            reference: ab,
            difference: d,
            limit: tol.section,
            unit: "%",
            ok: d <= tol.section && ab > 0.0,
        });
    }
    // two-sided surface distance
    let there = distance::one_sided(ours, reference);
    let back = distance::one_sided(reference, ours);
    let limit = tol.distance + chord;
    rows.push(Row {
        metric: "distance tessera→ref".into(),
        tessera: there,
        reference: 0.0,
        difference: there,
        limit,
        unit: "mm",
        ok: there <= limit,
    });
    rows.push(Row {
        metric: "distance ref→tessera".into(),
        tessera: back,
        reference: 0.0,
        difference: back,
        limit,
        unit: "mm",
        ok: back <= limit,
    });
    Comparison {
        rows,
        section_repairs: repairs,
    }
}

pub mod distance {
    //! Sampled one-sided surface distance: every vertex of one mesh and
    //! points on its faces at most [`SPACING`] apart, each measured to the
    //! nearest point of the other mesh through a uniform grid.

    use super::*;
    use crate::geom::hash::FastMap;

    /// Largest spacing of the sample points on a face, mm.
    pub const SPACING: f64 = 0.5;
    /// Most sample points taken on one face.
    const MAX_PER_FACE: usize = 2000;

    /// The closest point to `p` on the triangle a, b, c (Ericson,
    /// Real-Time Collision Detection, 5.1.5).
    pub fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
        let (ab, ac, ap) = (b - a, c - a, p - a);
        let (d1, d2) = (ab.dot(ap), ac.dot(ap));
        if d1 <= 0.0 && d2 <= 0.0 {
            return a;
        }
        let bp = p - b;
        let (d3, d4) = (ab.dot(bp), ac.dot(bp));
        if d3 >= 0.0 && d4 <= d3 {
            return b;
        }
        let vc = d1 * d4 - d3 * d2;
        if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
            return a + ab * (d1 / (d1 - d3));
        }
        let cp = p - c;
        let (d5, d6) = (ab.dot(cp), ac.dot(cp));
        if d6 >= 0.0 && d5 <= d6 {
            return c;
        }
        let vb = d5 * d2 - d1 * d6;
        if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
            return a + ac * (d2 / (d2 - d6));
        }
        let va = d3 * d6 - d5 * d4;
        if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
            return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
        }
        let denom = va + vb + vc;
        if denom.abs() < 1e-300 {
            // a degenerate face: the nearest of its edges' ends
            return [a, b, c]
                .into_iter()
                .min_by(|x, y| x.distance_squared(p).total_cmp(&y.distance_squared(p)))
                .unwrap();
        }
        let (v, w) = (vb / denom, vc / denom);
        a + ab * v + ac * w
    }

    /// Triangles of a mesh bucketed on a grid.
    pub struct Grid<'a> {
        mesh: &'a Mesh,
        cell: f64,
        origin: DVec3,
        cells: FastMap<[i64; 3], Vec<u32>>,
    }

    impl<'a> Grid<'a> {
        pub fn new(mesh: &'a Mesh) -> Grid<'a> {
            let (lo, hi) = mesh.bbox();
            let size = hi - lo;
            // about 8 triangles a cell on a surface, never below 0.25 mm
            let area = mesh.area().max(crate::geom::tol::SAME_MM);
            let cell = (area / (mesh.triangles.len().max(1) as f64) * 8.0)
                .sqrt()
                .max(0.25)
                .max(size.max_element() / 1024.0);
            let mut cells: FastMap<[i64; 3], Vec<u32>> = FastMap::default();
            let idx = |p: DVec3| -> [i64; 3] {
                let q = (p - lo) / cell;
                [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
            };
            for (i, t) in mesh.triangles.iter().enumerate() {
                let [a, b, c] = mesh.triangle(t);
                let (l, h) = (idx(a.min(b).min(c)), idx(a.max(b).max(c)));
                for x in l[0]..=h[0] {
                    for y in l[1]..=h[1] {
                        for z in l[2]..=h[2] {
                            cells.entry([x, y, z]).or_default().push(i as u32);
                        }
                    }
                }
            }
            Grid {
                mesh,
                cell,
                origin: lo,
                cells,
            }
        }

        fn tri_distance(&self, p: DVec3, i: u32) -> f64 {
            let [a, b, c] = self.mesh.triangle(&self.mesh.triangles[i as usize]);
            closest_on_triangle(p, a, b, c).distance(p)
        }

        /// Distance from `p` to the nearest point of the mesh.
        pub fn distance(&self, p: DVec3) -> f64 {
            self.distance_above(p, -1.0).unwrap_or(0.0)
        }

        /// The distance from `p` to the mesh when it is above `floor`;
        /// `None` as soon as some face is found within `floor` (enough for
        /// a running maximum, and most points stop at their own cell).
        pub fn distance_above(&self, p: DVec3, floor: f64) -> Option<f64> {
            let q = (p - self.origin) / self.cell;
            let k = [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64];
            let mut best = f64::INFINITY;
            let visit = |c: [i64; 3], best: &mut f64| -> bool {
                if let Some(list) = self.cells.get(&c) {
                    for &i in list {
                        *best = best.min(self.tri_distance(p, i));
                        if *best <= floor {
                            return true;
                        }
                    }
                }
                false
            };
            if visit(k, &mut best) {
                return None;
            }
            for x in k[0] - 1..=k[0] + 1 {
                for y in k[1] - 1..=k[1] + 1 {
                    for z in k[2] - 1..=k[2] + 1 {
                        if [x, y, z] != k && visit([x, y, z], &mut best) {
                            return None;
                        }
                    }
                }
            }
            // anything nearer than a cell lies in the 3 × 3 × 3 block
            if best <= self.cell {
                return Some(best);
            }
            let d = (0..self.mesh.triangles.len() as u32)
                .map(|i| self.tri_distance(p, i))
                .fold(f64::INFINITY, f64::min);
            (d > floor).then_some(d)
        }
    }

    /// Points on a mesh's surface: its vertices, points along every edge
    /// at most [`SPACING`] apart, and inside each face one point per
    /// SPACING² of its area, spread by the R2 low-discrepancy sequence (so
    /// long thin faces are not oversampled).
    pub fn samples(m: &Mesh) -> Vec<DVec3> {
        // R2: the plastic number's powers give well-spread points in [0, 1)²
        const G: f64 = 1.324_717_957_244_746;
        let (a1, a2) = (1.0 / G, 1.0 / (G * G));
        let mut out = m.vertices.clone();
        for t in &m.triangles {
            let [a, b, c] = m.triangle(t);
            for (p, q) in [(a, b), (b, c), (c, a)] {
                let k = ((p.distance(q) / SPACING).ceil() as usize).min(MAX_PER_FACE);
                out.extend((1..k).map(|i| p + (q - p) * (i as f64 / k as f64)));
            }
            let area = 0.5 * (b - a).cross(c - a).length();
            let n = ((area / (SPACING * SPACING)) as usize).min(MAX_PER_FACE);
            for i in 1..=n {
                let (mut u, mut v) = ((0.5 + a1 * i as f64).fract(), (0.5 + a2 * i as f64).fract());
                if u + v > 1.0 {
                    (u, v) = (1.0 - u, 1.0 - v);
                }
                out.push(a + (b - a) * u + (c - a) * v);
            }
        }
        out
    }

    /// The largest distance from a sample of `from` to `to`.
    pub fn one_sided(from: &Mesh, to: &Mesh) -> f64 {
        if to.triangles.is_empty() {
            return f64::INFINITY;
        }
        let g = Grid::new(to);
        let mut worst = 0.0;
        for p in samples(from) {
            if let Some(d) = g.distance_above(p, worst) {
                worst = d;
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::tests::cube;

    fn moved(m: &Mesh, d: DVec3, s: f64) -> Mesh {
        let mut m = m.clone();
        for v in &mut m.vertices {
            *v = *v * s + d;
        }
        m
    }

    #[test]
    fn a_mesh_agrees_with_itself() {
        let m = moved(&cube(), DVec3::ZERO, 10.0);
        let c = compare(&m, &m, 0.0, &TOLERANCES);
        assert!(c.ok(), "{c}");
        assert!(c.rows.iter().all(|r| r.difference < 1e-9), "{c}");
        assert!(c.rows.len() >= 2 + 1 + 3 + 2);
    }

    #[test]
    fn each_metric_can_fail() {
        let m = moved(&cube(), DVec3::ZERO, 10.0);
        // 2 % larger: volume, area, box, sections and distance all see it
        let big = moved(&m, DVec3::splat(-0.1), 1.02);
        let c = compare(&big, &m, 0.0, &TOLERANCES);
        for name in ["volume", "surface area", "bbox", "section", "distance"] {
            assert!(
                c.failures().any(|r| r.metric.starts_with(name)),
                "{name} should fail:\n{c}"
            );
        }
        // moved sideways by 0.1 mm: same volume and area, but the box,
        // the sections and the distance differ
        let side = moved(&m, DVec3::new(0.1, 0.0, 0.0), 1.0);
        let c = compare(&side, &m, 0.0, &TOLERANCES);
        assert!(c.rows[0].ok && c.rows[1].ok, "{c}");
        assert!(c.failures().any(|r| r.metric.starts_with("bbox")));
        assert!(c.failures().any(|r| r.metric.starts_with("section")));
        assert!(c.failures().any(|r| r.metric.starts_with("distance")));
        // within the chord allowance the distance passes
        let c = compare(&side, &m, 0.06, &TOLERANCES);
        assert!(
            c.rows
                .iter()
                .filter(|r| r.metric.starts_with("distance"))
                .all(|r| r.ok)
        );
    }

    #[test]
    fn closest_point_on_a_triangle() {
        use distance::closest_on_triangle as cl;
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let f = cl(DVec3::new(0.2, 0.2, 1.0), a, b, c);
        assert!((f - DVec3::new(0.2, 0.2, 0.0)).length() < 1e-12);
        assert_eq!(cl(DVec3::new(-1.0, -1.0, 0.0), a, b, c), a);
        assert_eq!(cl(DVec3::new(2.0, -0.1, 0.0), a, b, c), b);
        let e = cl(DVec3::new(1.0, 1.0, 0.0), a, b, c);
        assert!((e - DVec3::new(0.5, 0.5, 0.0)).length() < 1e-12);
    }
}
