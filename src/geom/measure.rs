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

/// Half of `limit`, a hair under (a thousandth of it): the erosion that
/// a part exactly `limit` wide survives, where rounding would decide.
pub fn under_half(limit: f64) -> f64 {
    limit * 0.5 * (1.0 - 1e-3)
}

/// A residue piece under this (mm², a tenth of a millimetre squared) is
/// the tip of an ordinary corner, not a narrow part.
const CORNER_TIP_MM2: f64 = 1e-4;

/// The parts of `region` narrower than `limit`, each with its measured
/// width and a point in it.
pub fn narrow_parts(region: &[Polygon], limit: f64) -> Vec<(f64, DVec2)> {
    let r = under_half(limit);
    let residue = unopened(region, r);
    let mut out = Vec::new();
    // the tips of ordinary corners are not narrow parts
    let pieces: Vec<Polygon> = residue
        .into_iter()
        .filter(|piece| piece.bbox().size().length() >= limit && piece.area_mm2() >= CORNER_TIP_MM2)
        .collect();
    // the region around each piece, for cheap erosions
    let windows: Vec<BBox> = pieces
        .iter()
        .map(|piece| {
            let b = piece.bbox();
            BBox {
                min: b.min - DVec2::splat(limit),
                max: b.max + DVec2::splat(limit),
            }
        })
        .collect();
    let nearby = near_windows(region, &windows);
    // a piece and its surroundings that are a translated copy of one
    // measured before measure the same: touching tiles, merged into one
    // region, repeat their narrow parts tile after tile
    let mut measured: crate::geom::hash::FastMap<Vec<i64>, (f64, DVec2)> = Default::default();
    for ((piece, near), nearby) in pieces.into_iter().zip(&windows).zip(nearby) {
        let window = box_polygon(near);
        let local = clip::intersect(&nearby, std::slice::from_ref(&window));
        let (key, origin) = shape_key(&piece, &local);
        if let Some(&(w, at)) = measured.get(&key) {
            out.push((w, at + origin));
            continue;
        }
        let piece = [piece];
        let (mut lo, mut hi) = (0.0, r);
        let mut at = centroid(&piece);
        // to r / 256, a few micrometres
        for _ in 0..8 {
            let mid = 0.5 * (lo + hi);
            let core = clip::intersect(&clip::offset_polygons(&local, -mid), &piece);
            if area(&core) > super::tol::NO_AREA_MM2 {
                lo = mid;
                at = centroid(&core);
            } else {
                hi = mid;
            }
        }
        out.push((2.0 * lo, at));
        measured.insert(key, (2.0 * lo, at - origin));
    }
    out
}

/// The rings of `piece` and `local`, in µm from the piece's lowest corner,
/// as one key, and that corner (mm): equal keys are translated copies.
fn shape_key(piece: &Polygon, local: &[Polygon]) -> (Vec<i64>, DVec2) {
    let (ox, oy) = piece
        .outer
        .iter()
        .fold((i64::MAX, i64::MAX), |(x, y), p| (x.min(p.x), y.min(p.y)));
    let mut key = Vec::new();
    for poly in std::iter::once(piece).chain(local) {
        for ring in std::iter::once(&poly.outer).chain(&poly.holes) {
            key.push(ring.len() as i64);
            for p in ring {
                key.push(p.x - ox);
                key.push(p.y - oy);
            }
        }
        key.push(-1);
    }
    (key, crate::units::IPoint::new(ox, oy).to_mm())
}

/// A region's vertices above which its opening is worked out in strips.
const STRIP_VERTICES: usize = 40_000;

/// What an opening by a disc of radius `r` (erode, grow back) takes away
/// from `region`, less slivers of offset rounding. An opening is local: what it does at a point depends on
/// the region within 2r of it. So a large region (tiles that touch, one
/// polygon with hundreds of holes, whose sweeps hold many edges at every
/// scan line) is opened in vertical strips, each from the region within
/// 2r of it, and the strips' residues joined: a 20 × 20 swirl with no gap
/// took 12 s whole. A region under [`STRIP_VERTICES`] is opened whole.
fn unopened(region: &[Polygon], r: f64) -> Vec<Polygon> {
    let open = |part: &[Polygon]| {
        let eroded = clip::offset_polygons(part, -r);
        let opened = clip::offset_polygons(&eroded, r);
        let residue = clip::difference(part, &opened);
        // offsets move straight edges by rounding (a micrometre or so):
        // an opening of the residue by 2 µm drops those slivers
        clip::offset_polygons(&clip::offset_polygons(&residue, -SLIVER), SLIVER)
    };
    let vertices: usize = region.iter().map(Polygon::vertex_count).sum();
    if vertices <= STRIP_VERTICES {
        return open(region);
    }
    let b = region.iter().fold(BBox::EMPTY, |b, p| b.union(&p.bbox()));
    let margin = 2.0 * r + 0.01;
    let n = (vertices / (STRIP_VERTICES / 8)).max(2);
    let width = (b.size().x / n as f64).max(4.0 * margin);
    let n = (b.size().x / width).ceil().max(1.0) as usize;
    let strips: Vec<Vec<Polygon>> = {
        use rayon::prelude::*;
        (0..n)
            .into_par_iter()
            .map(|k| {
                let x0 = b.min.x + width * k as f64;
                let x1 = if k + 1 == n {
                    b.max.x + 1.0
                } else {
                    x0 + width
                };
                let strip = |pad: f64| BBox {
                    min: DVec2::new(x0 - pad, b.min.y - 1.0 - pad),
                    max: DVec2::new(x1 + pad, b.max.y + 1.0 + pad),
                };
                let part = cut_to(region, &strip(margin));
                clip::intersect(&open(&part), &[box_polygon(&strip(0.0))])
            })
            .collect()
    };
    // pieces the strips cut in two are joined again
    clip::union_polygons(&strips.concat())
}

/// The part of `region` inside the box `b`.
fn cut_to(region: &[Polygon], b: &BBox) -> Vec<Polygon> {
    let near: Vec<Polygon> = region
        .iter()
        .filter(|q| q.bbox().overlaps(b))
        .cloned()
        .collect();
    clip::intersect(&near, &[box_polygon(b)])
}

fn box_polygon(b: &BBox) -> Polygon {
    Polygon {
        outer: crate::geom::poly::ring_from_mm(&b.corners()),
        holes: Vec::new(),
    }
}

/// A part of the region small enough (vertices) to filter by bounds alone.
const NEAR_VERTICES: usize = 4096;

/// For each window, the polygons of `region` that may overlap it. Where
/// the region is large (tiles that touch are one polygon of hundreds of
/// thousands of vertices) and the windows many, the windows are split in
/// halves at their median, recursively, and the region cut to each
/// half's bounds, so that no window clips the whole region: a 20 × 20
/// swirl with no gap had 92,000 narrow parts, each of which clipped all
/// of it. What each window's later intersection gives is the same.
fn near_windows(region: &[Polygon], windows: &[BBox]) -> Vec<Vec<Polygon>> {
    let mut out = vec![Vec::new(); windows.len()];
    let all: Vec<usize> = (0..windows.len()).collect();
    near_split(region.to_vec(), &all, windows, &mut out, 0);
    out
}

fn near_split(
    part: Vec<Polygon>,
    idx: &[usize],
    windows: &[BBox],
    out: &mut [Vec<Polygon>],
    depth: u32,
) {
    let vertices: usize = part.iter().map(Polygon::vertex_count).sum();
    if idx.len() <= 2 || vertices <= NEAR_VERTICES || depth >= 24 {
        for &i in idx {
            out[i] = part
                .iter()
                .filter(|q| q.bbox().overlaps(&windows[i]))
                .cloned()
                .collect();
        }
        return;
    }
    let bounds = idx.iter().fold(BBox::EMPTY, |b, &i| b.union(&windows[i]));
    let size = bounds.size();
    let along = |i: &usize| {
        let c = windows[*i].center();
        if size.x >= size.y { c.x } else { c.y }
    };
    let mut sorted = idx.to_vec();
    sorted.sort_by(|a, b| along(a).total_cmp(&along(b)));
    let (a, b) = sorted.split_at(sorted.len() / 2);
    for half in [a, b] {
        let hb = half.iter().fold(BBox::EMPTY, |b, &i| b.union(&windows[i]));
        near_split(cut_to(&part, &hb), half, windows, out, depth + 1);
    }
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
            if theta.abs() < super::tol::SAME {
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
