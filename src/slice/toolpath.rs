//! What the layer stages hand on: extrusion paths with their role and
//! bead widths, a region's walls ([`Shell`]), and the parallel lines that skins, infill and gap fill are cut from.

use glam::DVec2;
use serde::Serialize;

use crate::geom::clip;
use crate::geom::poly::Polygon;
use crate::units::IPoint;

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

    /// Every ring (outer and holes) of `polygons` as a closed path of one
    /// width, in order.
    pub fn loops(role: Role, polygons: &[Polygon], width: f64) -> impl Iterator<Item = Path> + '_ {
        polygons
            .iter()
            .flat_map(|p| p.rings())
            .map(move |r| Path::uniform(role, r.iter().map(|q| q.to_mm()).collect(), width, true))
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
    scanlines(region, angle, spacing).concat()
}

/// [`lines`] by scanline, in order across them; each scanline's
/// segments run the same way, in order along it.
pub fn scanlines(region: &[Polygon], angle: f64, spacing: f64) -> Vec<Vec<(DVec2, DVec2)>> {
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
        let row: Vec<(DVec2, DVec2)> = xs
            .chunks_exact(2)
            .filter(|pair| pair[1] - pair[0] > NO_ROW_MM)
            .map(|pair| {
                (
                    back.rotate(DVec2::new(pair[0], y)),
                    back.rotate(DVec2::new(pair[1], y)),
                )
            })
            .collect();
        // (an empty scanline is kept: it parts the lines on either side)
        out.push(row);
        k += 1;
    }
    out
}

/// A fill row shorter than this (mm, a micrometre: the polygons' grid)
/// between two crossings is none.
const NO_ROW_MM: f64 = 1e-3;

/// How far inside its part a solid line ends, in bead footprints: what
/// a round end lays past a square one fills what that leaves (and a join
/// along the edge about fills the band the ends leave: in the fill
/// measure, half a footprint in under-fills and a quarter over-fills).
pub const LINE_END_INSET: f64 = std::f64::consts::PI / 8.0;

/// A solid skin's lines in each part of `region`: [`scanlines`] at
/// `angle`, a bead's `footprint` apart, ending [`LINE_END_INSET`] of one
/// inside the part, joined into zigzags ([`zigzag`]), as beads `width`
/// wide. A join runs along the part's edge, so it may be no longer than
/// three footprints and must stay within a quarter of one of the part
/// (tested every half footprint along it).
pub fn zigzag_paths(region: &[Polygon], angle: f64, footprint: f64, width: f64) -> Vec<Path> {
    let mut out = Vec::new();
    for part in region {
        let part = std::slice::from_ref(part);
        let near = clip::offset_each_miter(part, footprint * 0.25);
        let fits = |a: DVec2, b: DVec2| {
            let n = ((a.distance(b) / (footprint * 0.5)).ceil() as usize).max(2);
            (1..n).all(|k| {
                let q = IPoint::from_mm(a.lerp(b, k as f64 / n as f64));
                near.iter().any(|p| p.contains(q))
            })
        };
        let inside = clip::offset_each_miter(part, -footprint * LINE_END_INSET);
        let rows = scanlines(&inside, angle, footprint);
        for pts in zigzag(rows, 3.0 * footprint, fits) {
            out.push(Path::uniform(Role::Solid, pts, width, false));
        }
    }
    out
}

/// The segments of [`scanlines`] joined into polylines: the end of a run
/// to the nearer end of a segment on the next scanline, where the two
/// lie at most `reach` apart and `fits` the step between them; the
/// shortest joins first, each run and segment joined once.
pub fn zigzag(
    rows: Vec<Vec<(DVec2, DVec2)>>,
    reach: f64,
    fits: impl Fn(DVec2, DVec2) -> bool,
) -> Vec<Vec<DVec2>> {
    let Some(&(a, b)) = rows.iter().flatten().next() else {
        return Vec::new();
    };
    // the scanlines' direction: a segment's ends and the runs' ends by
    // where they lie along it, to find the segments near a run's end
    let along = (b - a).normalize_or_zero();
    let at = |p: DVec2| p.dot(along);
    let mut done = Vec::new();
    let mut open: Vec<Vec<DVec2>> = Vec::new();
    for row in rows {
        let mut joins: Vec<(f64, usize, usize, bool)> = Vec::new();
        for (c, run) in open.iter().enumerate() {
            let e = run[run.len() - 1];
            let u = at(e);
            let first = row.partition_point(|s| at(s.1) < u - reach);
            for (k, &(a, b)) in row.iter().enumerate().skip(first) {
                if at(a) > u + reach {
                    break;
                }
                for (reversed, p) in [(false, a), (true, b)] {
                    let d = e.distance(p);
                    if d <= reach {
                        joins.push((d, c, k, reversed));
                    }
                }
            }
        }
        joins.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut joined: Vec<Option<(usize, bool)>> = vec![None; row.len()];
        let mut taken = vec![false; open.len()];
        for (_, c, k, reversed) in joins {
            if taken[c] || joined[k].is_some() {
                continue;
            }
            let e = open[c][open[c].len() - 1];
            let p = if reversed { row[k].1 } else { row[k].0 };
            if fits(e, p) {
                taken[c] = true;
                joined[k] = Some((c, reversed));
            }
        }
        let mut runs: Vec<Option<Vec<DVec2>>> = open.into_iter().map(Some).collect();
        let mut next = Vec::with_capacity(row.len());
        for (k, &(a, b)) in row.iter().enumerate() {
            let (mut run, reversed) = match joined[k] {
                Some((c, reversed)) => (runs[c].take().unwrap_or_default(), reversed),
                None => (Vec::new(), false),
            };
            if reversed {
                run.extend([b, a]);
            } else {
                run.extend([a, b]);
            }
            next.push(run);
        }
        done.extend(runs.into_iter().flatten());
        open = next;
    }
    done.extend(open);
    done
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(w: f64, h: f64) -> Polygon {
        crate::geom::poly::rect_mm(0.0, 0.0, w, h)
    }

    #[test]
    fn a_rectangle_of_lines_is_one_zigzag() {
        // 10 × 4 mm, lines along x 0.4 mm apart: the scanlines at y =
        // 0.2, 0.6, … 3.8 (10 of them), each ending π/8 · 0.4 = 0.157 mm
        // inside the ends, joined end to end into one path that turns at
        // alternate ends
        let paths = zigzag_paths(&[rect(10.0, 4.0)], 0.0, 0.4, 0.45);
        assert_eq!(paths.len(), 1, "{paths:?}");
        let p = &paths[0];
        assert_eq!(p.pts.len(), 20);
        let inset = 0.4 * LINE_END_INSET;
        for (k, q) in p.pts.iter().enumerate() {
            let row = k / 2;
            assert!((q.y - (0.2 + 0.4 * row as f64)).abs() < 1e-3, "{q}");
            // rows run right, left, right…: a row's first point is at
            // the end the row before finished at
            let right = (row % 2 == 0) == (k % 2 == 1);
            let x = if right { 10.0 - inset } else { inset };
            assert!((q.x - x).abs() < 2e-3, "{k}: {q}");
        }
        // each line 10 − 2 × 0.157 mm, each join 0.4 mm
        let want = 10.0 * (10.0 - 2.0 * inset) + 9.0 * 0.4;
        assert!((p.length() - want).abs() < 0.02, "{}", p.length());
    }

    #[test]
    fn lines_are_joined_only_within_reach_and_where_the_join_fits() {
        // three scanlines 0.4 mm apart, one 10 mm segment each
        let rows = || -> Vec<Vec<(DVec2, DVec2)>> {
            (0..3)
                .map(|k| {
                    let y = 0.4 * k as f64;
                    vec![(DVec2::new(0.0, y), DVec2::new(10.0, y))]
                })
                .collect()
        };
        let all = zigzag(rows(), 1.2, |_, _| true);
        assert_eq!(all.len(), 1);
        assert_eq!(
            all[0],
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(10.0, 0.0),
                DVec2::new(10.0, 0.4),
                DVec2::new(0.0, 0.4),
                DVec2::new(0.0, 0.8),
                DVec2::new(10.0, 0.8),
            ]
        );
        // a join that leaves the part (here: any that reaches y = 0.8) is
        // not made
        let cut = zigzag(rows(), 1.2, |a, b| a.y.max(b.y) < 0.7);
        assert_eq!(cut.len(), 2, "{cut:?}");
        // nor one longer than the reach
        assert_eq!(zigzag(rows(), 0.3, |_, _| true).len(), 3);
        // an empty scanline parts the runs either side of it
        let mut gap = rows();
        gap[1].clear();
        assert_eq!(zigzag(gap, 1.2, |_, _| true).len(), 2);
    }
}
