//! What the layer stages hand on: extrusion paths with their role and
//! bead widths, a region's walls ([`Shell`]), and the parallel lines that skins, infill and gap fill are cut from.

use glam::DVec2;
use serde::Serialize;

use crate::geom::poly::Polygon;

/// What a path prints (the `;TYPE:` of the G-code).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    OuterWall,
    InnerWall,
    GapFill,
    Solid,
    Sparse,
}

impl Role {
    pub fn tag(self) -> &'static str {
        match self {
            Role::OuterWall => "WALL-OUTER",
            Role::InnerWall => "WALL-INNER",
            Role::GapFill => "GAP-FILL",
            Role::Solid => "SKIN",
            Role::Sparse => "FILL",
        }
    }

    pub fn is_wall(self) -> bool {
        matches!(self, Role::OuterWall | Role::InnerWall)
    }
}

/// One extrusion path, mm.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub role: Role,
    pub pts: Vec<DVec2>,
    /// The extrusion width at each point, mm (Slic3r's: the bead's outer
    /// width; it lies `h·(1 − π/4)` wider than the spacing it fills). A
    /// segment is printed at the mean of its ends' widths.
    pub widths: Vec<f64>,
    /// A loop: it ends where it starts.
    pub closed: bool,
}

impl Path {
    /// A path of one width throughout.
    pub fn uniform(role: Role, pts: Vec<DVec2>, width: f64, closed: bool) -> Path {
        let widths = vec![width; pts.len()];
        Path {
            role,
            pts,
            widths,
            closed,
        }
    }

    pub fn length(&self) -> f64 {
        let mut l: f64 = self.pts.windows(2).map(|w| w[0].distance(w[1])).sum();
        if self.closed && self.pts.len() > 2 {
            l += self.pts[self.pts.len() - 1].distance(self.pts[0]);
        }
        l
    }
}

/// What a layer's walls leave, from its region alone: the wall loops and
/// gap fill, and the area inside the walls for the skins and infill.
/// Layers whose regions agree (within [`crate::geom::clip::SAME_UM`]) and whose heights
/// are equal share one, as the layers of an extruded relief do.
#[derive(Clone, Debug, Default)]
pub struct Shell {
    /// Walls (outer first within each depth), then gap fill.
    pub paths: Vec<Path>,
    /// Inside the innermost wall, reaching into it by the overlap.
    pub infill: Vec<Polygon>,
    /// Area too thin for the narrowest bead, left unprinted, mm².
    pub left_out: f64,
    /// Gap-fill strands dropped as too small to print.
    pub specks: Specks,
}

/// Gap-fill strands dropped as too small to print ([`super::simplify::speck`]): how many strands and the area they covered,
/// mm² (length × footprint width).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Specks {
    pub count: usize,
    pub area: f64,
}

impl Specks {
    pub fn add(&mut self, o: Specks) {
        self.count += o.count;
        self.area += o.area;
    }
}

/// Parallel lines `spacing` apart at `angle` degrees, clipped to
/// `region` (even-odd over all rings). The lines sit on a grid fixed in
/// space, so they line up from layer to layer.
pub fn lines(region: &[Polygon], angle: f64, spacing: f64) -> Vec<(DVec2, DVec2)> {
    if region.is_empty() || spacing <= 0.0 {
        return Vec::new();
    }
    let rot = DVec2::from_angle(-angle.to_radians());
    let back = DVec2::from_angle(angle.to_radians());
    let rings: Vec<Vec<DVec2>> = region
        .iter()
        .flat_map(|p| p.rings())
        .map(|r| r.iter().map(|q| rot.rotate(q.to_mm())).collect())
        .collect();
    // edges by their lowest y; a sweep keeps those the scanline crosses
    let mut edges: Vec<(f64, f64, DVec2, DVec2)> = Vec::new();
    for r in &rings {
        for i in 0..r.len() {
            let (a, b) = (r[i], r[(i + 1) % r.len()]);
            if a.y != b.y {
                edges.push((a.y.min(b.y), a.y.max(b.y), a, b));
            }
        }
    }
    if edges.is_empty() {
        return Vec::new();
    }
    edges.sort_by(|a, b| a.0.total_cmp(&b.0));
    let y1 = edges.iter().map(|e| e.1).fold(f64::NEG_INFINITY, f64::max);
    let mut out = Vec::new();
    let mut k = (edges[0].0 / spacing - 0.5).ceil() as i64;
    let mut xs: Vec<f64> = Vec::new();
    let mut active: Vec<usize> = Vec::new();
    let mut next = 0;
    loop {
        let y = (k as f64 + 0.5) * spacing;
        if y > y1 {
            break;
        }
        while next < edges.len() && edges[next].0 <= y {
            active.push(next);
            next += 1;
        }
        active.retain(|&e| edges[e].1 > y);
        xs.clear();
        for &e in &active {
            let (_, _, a, b) = edges[e];
            // half-open, so a line through a vertex counts it once
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
        xs.sort_by(|a, b| a.total_cmp(b));
        for pair in xs.chunks_exact(2) {
            if pair[1] - pair[0] > 1e-3 {
                out.push((
                    back.rotate(DVec2::new(pair[0], y)),
                    back.rotate(DVec2::new(pair[1], y)),
                ));
            }
        }
        k += 1;
    }
    out
}
