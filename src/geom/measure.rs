//! Measures of printed area that the checks report and the paint stage
//! mends by: how tightly an outline bends, and which parts are narrower
//! than a width.

use glam::DVec2;

use super::clip;
use super::poly::{BBox, Polygon, Ring};

pub fn area(polys: &[Polygon]) -> f64 {
    polys.iter().map(Polygon::area_mm2).sum()
}

pub fn centroid(polys: &[Polygon]) -> DVec2 {
    let mut acc = DVec2::ZERO;
    let mut w = 0.0;
    for p in polys {
        let a = p.area_mm2();
        acc += crate::geom::triangulate::centroid(p) * a;
        w += a;
    }
    if w > 0.0 {
        acc / w
    } else {
        polys
            .first()
            .map(|p| p.outer[0].to_mm())
            .unwrap_or(DVec2::ZERO)
    }
}

/// Residue thinner than this (mm) is offset rounding, not geometry.
const SLIVER: f64 = 0.002;

/// The parts of `region` narrower than `limit`, each with its measured
/// width and a point in it.
pub fn narrow_parts(region: &[Polygon], limit: f64) -> Vec<(f64, DVec2)> {
    // a hair under half the limit, so a feature exactly `limit` wide passes
    let r = limit * 0.5 * (1.0 - 1e-3);
    let eroded = clip::offset_polygons(region, -r);
    let opened = clip::offset_polygons(&eroded, r);
    // offsets move straight edges by rounding (a micrometre or so): an
    // opening of the residue by 2 µm drops those slivers
    let residue = clip::difference(region, &opened);
    let residue = clip::offset_polygons(&clip::offset_polygons(&residue, -SLIVER), SLIVER);
    let mut out = Vec::new();
    for piece in residue {
        let b = piece.bbox();
        if b.size().length() < limit || piece.area_mm2() < 1e-4 {
            // the tip of an ordinary corner
            continue;
        }
        // the region around the piece, for cheap erosions
        let near = BBox {
            min: b.min - DVec2::splat(limit),
            max: b.max + DVec2::splat(limit),
        };
        let window = Polygon {
            outer: crate::geom::poly::ring_from_mm(&near.corners()),
            holes: Vec::new(),
        };
        let nearby: Vec<Polygon> = region
            .iter()
            .filter(|q| q.bbox().overlaps(&near))
            .cloned()
            .collect();
        let local = clip::intersect(&nearby, std::slice::from_ref(&window));
        let piece = [piece];
        let (mut lo, mut hi) = (0.0, r);
        let mut at = centroid(&piece);
        // to r / 256, a few micrometres
        for _ in 0..8 {
            let mid = 0.5 * (lo + hi);
            let core = clip::intersect(&clip::offset_polygons(&local, -mid), &piece);
            if area(&core) > 1e-6 {
                lo = mid;
                at = centroid(&core);
            } else {
                hi = mid;
            }
        }
        out.push((2.0 * lo, at));
    }
    out
}

/// How far (µm) a ring is thinned before its bends are measured.
const SIMPLIFY_UM: i64 = 2;

/// A radius this close to the limit meets it: on micrometre vertices the
/// estimate for a 1 mm arc wobbles by about 2 %.
pub const RADIUS_SLACK: f64 = 0.97;

/// Tight stretches of a ring below `limit`: (effective radius, where).
/// The turn of a polygonal outline sits at its vertices; around each
/// vertex the turns within a window of `limit`/4 either side are summed and
/// divided by the length of outline they stand for. A flattened arc reads
/// as its radius, whatever its segment count; a sharp corner of turn θ as
/// (limit/2) / θ.
pub fn tight_bends(ring: &Ring, limit: f64) -> Vec<(f64, DVec2)> {
    // thinned to 2 µm first: an arc flattened finely (clipper's round
    // offsets) has edges of a few µm whose directions the µm grid bends by
    // several degrees, and read up to a third under their radius
    let ring = crate::geom::poly::simplify_ring(ring, SIMPLIFY_UM);
    let pts: Vec<DVec2> = ring.iter().map(|p| p.to_mm()).collect();
    let n = pts.len();
    if n < 3 {
        return Vec::new();
    }
    // the turn at each vertex and the length of each edge
    let edge: Vec<f64> = (0..n).map(|i| pts[i].distance(pts[(i + 1) % n])).collect();
    let turn: Vec<f64> = (0..n)
        .map(|i| {
            let (a, p, b) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            let (u, v) = (p - a, b - p);
            if u.length_squared() == 0.0 || v.length_squared() == 0.0 {
                0.0
            } else {
                u.perp_dot(v).atan2(u.dot(v))
            }
        })
        .collect();
    let perimeter: f64 = edge.iter().sum();
    let half = (limit * 0.25).min(perimeter * 0.25);
    // effective radius at each vertex: the turn of the vertices within
    // `half` of it on either side, over the outline they stand for (the
    // span between them plus half the edge beyond each end, at most `half`)
    let radius: Vec<f64> = (0..n)
        .map(|i| {
            let mut theta = turn[i];
            let mut span = 0.0;
            for dir in [1usize, n - 1] {
                let (mut j, mut s) = (i, 0.0);
                loop {
                    let e = if dir == 1 {
                        edge[j]
                    } else {
                        edge[(j + n - 1) % n]
                    };
                    let next = (j + dir) % n;
                    if s + e > half || next == i {
                        span += s + (e * 0.5).min(half);
                        break;
                    }
                    s += e;
                    j = next;
                    theta += turn[j];
                }
            }
            if theta.abs() < 1e-9 {
                f64::INFINITY
            } else {
                span / theta.abs()
            }
        })
        .collect();
    // runs below the limit, one violation each at the tightest vertex; a
    // run ends where the outline goes on for more than the window
    let below: Vec<bool> = radius.iter().map(|r| *r < limit * RADIUS_SLACK).collect();
    let start = (0..n)
        .find(|i| !below[*i] || edge[(*i + n - 1) % n] > 2.0 * half)
        .unwrap_or(0);
    let mut out: Vec<(f64, DVec2)> = Vec::new();
    let mut run: Option<usize> = None;
    for k in 0..n {
        let i = (start + k) % n;
        let joined = k > 0 && edge[(i + n - 1) % n] <= 2.0 * half;
        if (!below[i] || !joined)
            && let Some(b) = run.take()
        {
            out.push((radius[b], pts[b]));
        }
        if below[i] {
            run = Some(match run {
                Some(b) if radius[b] <= radius[i] => b,
                _ => i,
            });
        }
    }
    if let Some(b) = run {
        out.push((radius[b], pts[b]));
    }
    out
}
