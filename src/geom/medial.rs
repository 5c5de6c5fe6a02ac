//! The medial axis of a polygon with holes, with the radius of the largest
//! inscribed circle along it, from the segment Voronoi diagram of the
//! polygon's edges (boostvoronoi, a port of Boost.Polygon's Voronoi, the
//! diagram PrusaSlicer's medial axis and Arachne are built on). Version
//! 0.11, whose beach line is a linked list: 0.12's is a skip list with
//! random levels, and on near-degenerate input its diagram changed from
//! run to run, so the same mesh gave different G-code.
//!
//! - The polygon's rings are oriented (outer counter-clockwise, holes
//!   clockwise), so the inside is on the left of every edge. A point of a
//!   segment's Voronoi cell on the segment's left is inside: its nearest
//!   boundary point is on that segment and nothing lies between them.
//! - Secondary edges (between a segment and its own end point) are the
//!   normals at the polygon's vertices, not part of the axis.
//! - Edges between a point site and a segment site are parabolas; they are
//!   sampled at the given step, as are long straight edges, so the radius
//!   is exact at every sample.

use boostvoronoi::{Builder, SourceCategory};
use glam::DVec2;

use super::outline::segment_distance;
use super::poly::Polygon;

/// An edge of the axis: its end vertices and its samples with radii.
type AxisEdge = (usize, usize, Vec<(DVec2, f64)>);

/// How far the rings may move when thinned before the diagram, µm.
const SIMPLIFY_UM: i64 = 3;

/// One branch of the axis: a polyline in mm and the inscribed radius (mm)
/// at each of its points. A closed branch (as of a ring) ends where it
/// starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    pub pts: Vec<DVec2>,
    pub r: Vec<f64>,
    pub closed: bool,
}

/// A Voronoi site: a segment, or one of its end points.
#[derive(Clone, Copy)]
enum Site {
    Segment(DVec2, DVec2),
    Point(DVec2),
}

impl Site {
    fn distance(self, p: DVec2) -> f64 {
        match self {
            Site::Segment(a, b) => segment_distance(p, a, b),
            Site::Point(q) => p.distance(q),
        }
    }
}

/// The medial axis of `poly`, sampled at most `step` mm apart. Empty when
/// the diagram cannot be built; samples that are not finite numbers are
/// dropped.
pub fn medial_axis(poly: &Polygon, step: f64) -> Vec<Branch> {
    let poly = &thinned(poly);
    if poly.outer.len() < 3 {
        return Vec::new();
    }
    let (segs, origin) = segments(poly);
    if segs.len() < 3 {
        return Vec::new();
    }
    // the diagram's predicates assert on some degenerate inputs; a part
    // whose diagram fails gets no axis (its caller fills it another way),
    // never a crash
    let built = std::panic::catch_unwind(|| {
        Builder::<i32, f64>::default()
            .with_segments(segs.iter())
            .and_then(|b| b.build())
    });
    let Ok(Ok(diagram)) = built else {
        return Vec::new();
    };
    prune(axis_edges(&diagram, &segs, origin, poly, step))
}

/// The polygon thinned first: a needle of a few micrometres (as
/// differences of nearly equal offsets leave) would give the diagram cells
/// that reach across the part.
fn thinned(poly: &Polygon) -> Polygon {
    Polygon {
        outer: super::poly::simplify_ring(&poly.outer, SIMPLIFY_UM),
        holes: poly
            .holes
            .iter()
            .map(|h| super::poly::simplify_ring(h, SIMPLIFY_UM))
            .filter(|h| h.len() >= 3)
            .collect(),
    }
}

/// The polygon's edges as the diagram's integer segments, about the part's
/// own corner (returned in µm): small numbers keep its floating-point
/// predicates conclusive, where they would otherwise fall back to exact
/// arithmetic for nearly parallel edges.
fn segments(poly: &Polygon) -> (Vec<[i32; 4]>, DVec2) {
    let (ox, oy) = poly
        .outer
        .iter()
        .fold((i64::MAX, i64::MAX), |(x, y), p| (x.min(p.x), y.min(p.y)));
    let mut segs: Vec<[i32; 4]> = Vec::new();
    for r in poly.rings() {
        for i in 0..r.len() {
            let (a, b) = (r[i], r[(i + 1) % r.len()]);
            if a != b {
                segs.push([
                    (a.x - ox) as i32,
                    (a.y - oy) as i32,
                    (b.x - ox) as i32,
                    (b.y - oy) as i32,
                ]);
            }
        }
    }
    let origin = DVec2::new(ox as f64, oy as f64);
    (segs, origin)
}

/// The diagram's primary edges that lie inside the part, each sampled at
/// most `step` mm apart with the radius of the inscribed circle there.
fn axis_edges(
    diagram: &boostvoronoi::Diagram<f64>,
    segs: &[[i32; 4]],
    origin: DVec2,
    poly: &Polygon,
    step: f64,
) -> Vec<AxisEdge> {
    let mm = |s: &[i32; 4]| {
        (
            (DVec2::new(s[0] as f64, s[1] as f64) + origin) / crate::units::UM_PER_MM,
            (DVec2::new(s[2] as f64, s[3] as f64) + origin) / crate::units::UM_PER_MM,
        )
    };
    let site = |cell: boostvoronoi::CellIndex| -> Option<(Site, bool)> {
        let c = diagram.get_cell(cell).ok()?.get();
        let (i, cat) = c.source_index_2();
        let (a, b) = mm(segs.get(i)?);
        Some(match cat {
            SourceCategory::Segment => (Site::Segment(a, b), true),
            SourceCategory::SegmentStart => (Site::Point(a), false),
            SourceCategory::SegmentEnd => (Site::Point(b), false),
            SourceCategory::SinglePoint => (Site::Point(a), false),
        })
    };
    let vertex = |v: boostvoronoi::VertexIndex| -> Option<DVec2> {
        let p = diagram.vertex_get(v).ok()?.get();
        Some((DVec2::new(p.x(), p.y()) + origin) / crate::units::UM_PER_MM)
    };
    // the kept edges, each as (vertex0, vertex1, samples with radii)
    let mut kept: Vec<AxisEdge> = Vec::new();
    for e in diagram.edges() {
        let e = e.get();
        let id = e.id();
        let Ok(twin) = e.twin() else { continue };
        if twin.0 < id.0 || !e.is_primary() {
            continue;
        }
        let (Some(v0), Ok(Some(v1))) = (e.vertex0(), diagram.edge_get_vertex1(id)) else {
            continue;
        };
        let (Some(p0), Some(p1)) = (vertex(v0), vertex(v1)) else {
            continue;
        };
        if !p0.is_finite() || !p1.is_finite() {
            continue;
        }
        let Some(tc) = diagram
            .get_edge(twin)
            .ok()
            .and_then(|t| t.get().cell().ok())
        else {
            continue;
        };
        let (Some((s0, seg0)), Some((s1, seg1))) = (e.cell().ok().and_then(site), site(tc)) else {
            continue;
        };
        let mid = (p0 + p1) * 0.5;
        let left = match (s0, s1) {
            (Site::Segment(a, b), _) if seg0 => (b - a).perp_dot(mid - a) > 0.0,
            (_, Site::Segment(a, b)) if seg1 => (b - a).perp_dot(mid - a) > 0.0,
            _ => true,
        };
        let inside = left && poly.contains(crate::units::IPoint::from_mm(mid));
        if !inside {
            continue;
        }
        let samples = match (s0, s1) {
            (Site::Point(q), Site::Segment(a, b)) | (Site::Segment(a, b), Site::Point(q))
                if e.is_curved() =>
            {
                parabola(q, a, b, p0, p1, step)
            }
            _ => {
                let n = ((p1 - p0).length() / step).ceil().max(1.0) as usize;
                (0..=n)
                    .map(|k| {
                        let p = p0.lerp(p1, k as f64 / n as f64);
                        (p, s0.distance(p))
                    })
                    .collect()
            }
        };
        kept.push((v0.0, v1.0, samples));
    }
    kept
}

/// The axis without the spokes into convex corners: a branch from a fork
/// to a free end that is no longer than the inscribed radius at the fork
/// (times 1.5) only points at a corner, and a bead there would lie on the
/// beads of the fork. Pruning can make new free ends, so it repeats.
fn prune(mut edges: Vec<AxisEdge>) -> Vec<Branch> {
    for _ in 0..4 {
        let (ids, ends) = chain_ids(&edges);
        let mut degree: crate::geom::hash::FastMap<usize, usize> = Default::default();
        for e in &edges {
            *degree.entry(e.0).or_default() += 1;
            *degree.entry(e.1).or_default() += 1;
        }
        let mut drop = vec![false; edges.len()];
        let mut any = false;
        for (ids, (from, to)) in ids.iter().zip(&ends) {
            let (df, dt) = (degree[from], degree[to]);
            let br = &branches_of(&edges, ids, *from);
            let len: f64 = br.pts.windows(2).map(|w| w[0].distance(w[1])).sum();
            // a spoke: one free end, the other at a fork
            let fork_r = if df == 1 && dt >= 3 {
                br.r.last().copied()
            } else if dt == 1 && df >= 3 {
                br.r.first().copied()
            } else {
                None
            };
            if let Some(r) = fork_r
                && len <= 1.5 * r
            {
                for &k in ids {
                    drop[k] = true;
                }
                any = true;
            }
        }
        if !any {
            break;
        }
        let mut k = 0;
        edges.retain(|_| {
            k += 1;
            !drop[k - 1]
        });
    }
    chain(edges)
}

/// The branch that the edges `ids` make when walked from `from`.
fn branches_of(edges: &[AxisEdge], ids: &[usize], from: usize) -> Branch {
    let mut pts = Vec::new();
    let mut r = Vec::new();
    let mut v = from;
    for &k in ids {
        let e = &edges[k];
        let forward = e.0 == v;
        let s: Vec<&(DVec2, f64)> = if forward {
            e.2.iter().collect()
        } else {
            e.2.iter().rev().collect()
        };
        for (j, &&(p, rad)) in s.iter().enumerate() {
            if j == 0 && !pts.is_empty() {
                continue;
            }
            pts.push(p);
            r.push(rad);
        }
        v = if forward { e.1 } else { e.0 };
    }
    Branch {
        pts,
        r,
        closed: false,
    }
}

/// The edge ids of each branch and its end vertices.
#[allow(clippy::type_complexity)]
fn chain_ids(edges: &[AxisEdge]) -> (Vec<Vec<usize>>, Vec<(usize, usize)>) {
    let mut at: crate::geom::hash::FastMap<usize, Vec<usize>> = Default::default();
    for (k, e) in edges.iter().enumerate() {
        at.entry(e.0).or_default().push(k);
        at.entry(e.1).or_default().push(k);
    }
    let degree = |v: usize| at.get(&v).map_or(0, Vec::len);
    let mut used = vec![false; edges.len()];
    let (mut ids, mut ends) = (Vec::new(), Vec::new());
    // walk from edge `k0` at vertex `v` until a vertex of another degree
    // than two, or back at `v` (a loop)
    let mut walk = |k0: usize, v: usize, used: &mut Vec<bool>| {
        let (mut k, mut u) = (k0, v);
        let mut list = Vec::new();
        loop {
            used[k] = true;
            list.push(k);
            let e = &edges[k];
            u = if e.0 == u { e.1 } else { e.0 };
            if degree(u) != 2 || u == v {
                break;
            }
            match at[&u].iter().find(|&&n| !used[n]) {
                Some(&n) => k = n,
                None => break,
            }
        }
        ids.push(list);
        ends.push((v, u));
    };
    let mut starts: Vec<usize> = at.keys().copied().filter(|&v| degree(v) != 2).collect();
    starts.sort_unstable();
    for v in starts {
        for &k0 in &at[&v] {
            if !used[k0] {
                walk(k0, v, &mut used);
            }
        }
    }
    // what is left are loops of vertices of degree two
    for k0 in 0..edges.len() {
        if !used[k0] {
            walk(k0, edges[k0].0, &mut used);
        }
    }
    (ids, ends)
}

/// Points of the parabola equidistant from point `q` and the line of
/// `a`–`b`, from `p0` to `p1`, at most `step` apart, with their radii.
fn parabola(q: DVec2, a: DVec2, b: DVec2, p0: DVec2, p1: DVec2, step: f64) -> Vec<(DVec2, f64)> {
    let dir = (b - a).normalize_or_zero();
    if dir == DVec2::ZERO {
        return vec![(p0, p0.distance(q)), (p1, p1.distance(q))];
    }
    let mut n = dir.perp();
    // local frame: x along the segment from a, y towards q
    let mut qy = (q - a).dot(n);
    if qy < 0.0 {
        n = -n;
        qy = -qy;
    }
    let qx = (q - a).dot(dir);
    let (u0, u1) = ((p0 - a).dot(dir), (p1 - a).dot(dir));
    let k = (((u1 - u0).abs().max(p0.distance(p1))) / step)
        .ceil()
        .max(1.0) as usize;
    let mut out = Vec::with_capacity(k + 1);
    out.push((p0, p0.distance(q)));
    for j in 1..k {
        let u = u0 + (u1 - u0) * j as f64 / k as f64;
        if qy <= super::tol::DEGENERATE {
            break;
        }
        let h = ((u - qx).powi(2) + qy * qy) / (2.0 * qy);
        out.push((a + dir * u + n * h, h));
    }
    out.push((p1, p1.distance(q)));
    out
}

/// Join edges into branches that run between vertices of degree other
/// than two; what is left are loops.
fn chain(edges: Vec<AxisEdge>) -> Vec<Branch> {
    let mut degree: crate::geom::hash::FastMap<usize, usize> = Default::default();
    for e in &edges {
        *degree.entry(e.0).or_default() += 1;
        *degree.entry(e.1).or_default() += 1;
    }
    let (ids, ends) = chain_ids(&edges);
    ids.iter()
        .zip(&ends)
        .map(|(ids, &(from, to))| {
            let mut b = branches_of(&edges, ids, from);
            // a loop: back at its start, through vertices of degree two only
            b.closed = from == to && degree[&from] == 2;
            b
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;

    fn rect(w: f64, h: f64) -> Polygon {
        crate::geom::poly::rect_mm(0.0, 0.0, w, h)
    }

    #[test]
    fn a_long_rectangle_has_its_centre_line_at_half_its_width() {
        // 20 × 1 mm: the axis is y = 0.5 from x = 0.5 to 19.5, radius 0.5;
        // the four spokes to the corners (0.71 mm, under 1.5 × 0.5) are pruned
        let ax = medial_axis(&rect(20.0, 1.0), 0.1);
        let long: Vec<&Branch> = ax.iter().filter(|b| length(b) > 5.0).collect();
        assert_eq!(long.len(), 1, "{ax:?}");
        let b = long[0];
        assert!((length(b) - 19.0).abs() < 1e-3, "{}", length(b));
        for (p, r) in b.pts.iter().zip(&b.r) {
            assert!(
                (p.y - 0.5).abs() < 1e-6 && (r - 0.5).abs() < 1e-6,
                "{p} {r}"
            );
        }
        assert_eq!(ax.len(), 1, "{ax:?}");
    }

    fn length(b: &Branch) -> f64 {
        b.pts.windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    #[test]
    fn a_ring_has_a_closed_axis_between_its_walls() {
        // a 0.6 mm wall between circles of radius 5 and 5.6 (polygons of
        // 180 sides): one closed branch at radius 5.3, inscribed radius 0.3
        let circle = |r: f64, ccw: bool| {
            let mut v: Vec<DVec2> = (0..180)
                .map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / 180.0) * r)
                .collect();
            if !ccw {
                v.reverse();
            }
            ring_from_mm(&v)
        };
        let p = Polygon {
            outer: circle(5.6, true),
            holes: vec![circle(5.0, false)],
        };
        let ax = medial_axis(&p, 0.1);
        let closed: Vec<&Branch> = ax.iter().filter(|b| b.closed).collect();
        assert_eq!(closed.len(), 1, "{} branches", ax.len());
        for (q, r) in closed[0].pts.iter().zip(&closed[0].r) {
            assert!((q.length() - 5.3).abs() < 0.005, "{}", q.length());
            assert!((r - 0.3).abs() < 0.005, "{r}");
        }
    }
}
