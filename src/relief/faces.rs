//! The faces every relief kind is built from: caps (triangulated once per
//! shape), bands of walls between two rings, and the vertex tags that let
//! faces share their vertices exactly.

use glam::{DVec2, DVec3};

use crate::geom::clip;
use crate::geom::poly::{Polygon, Ring};
use crate::geom::triangulate::triangulate;
use crate::mesh::Builder;
use crate::units::IPoint;

pub(super) fn mm(r: &Ring) -> Vec<DVec2> {
    r.iter().map(|p| p.to_mm()).collect()
}

pub(super) fn rev(r: &Ring) -> Ring {
    r.iter().rev().copied().collect()
}

/// Triangulations of pieces that are translated copies of each other
/// (every tile of an unvaried layout) are worked out once.
#[derive(Default)]
pub(super) struct Triangulations {
    /// Rings relative to the first outer vertex → triangles.
    cache: std::collections::HashMap<Vec<(i64, i64)>, Shared>,
}

pub(super) type Shared = std::sync::Arc<Vec<[usize; 3]>>;

/// A ring's identity, the same whichever way round it runs or where it
/// starts: its lowest vertex, its length and its area. Vertices are shared
/// only within a ring (see [`Builder`]).
pub(super) fn ring_tag(r: &Ring) -> u64 {
    let lo = r.iter().min().copied().unwrap_or(IPoint::new(0, 0));
    let a = crate::geom::poly::ring_area2(r).unsigned_abs() as u64;
    crate::geom::hash::splitmix64(
        lo.x as u64 ^ splitmix(lo.y as u64 ^ splitmix(r.len() as u64 ^ splitmix(a))),
    ) | 1
}

pub(super) fn splitmix(v: u64) -> u64 {
    crate::geom::hash::splitmix64(v)
}

/// The tag of each vertex of a ring. A ring that passes through the same
/// point twice (clipper keeps such touching rings) gets a different tag at
/// each pass, told apart by the unordered pair of neighbours, which is the
/// same whichever way the ring is walked.
pub(super) fn vertex_tags(r: &Ring) -> Vec<u64> {
    let base = ring_tag(r);
    let n = r.len();
    let mut seen: crate::geom::hash::FastMap<IPoint, u32> = Default::default();
    for p in r {
        *seen.entry(*p).or_default() += 1;
    }
    (0..n)
        .map(|i| {
            if seen[&r[i]] < 2 {
                return base;
            }
            let (a, b) = (r[(i + n - 1) % n], r[(i + 1) % n]);
            let (a, b) = (a.min(b), a.max(b));
            splitmix(
                base ^ splitmix(
                    a.x as u64 ^ splitmix(a.y as u64 ^ splitmix(b.x as u64 ^ splitmix(b.y as u64))),
                ),
            )
        })
        .collect()
}

/// The tag of every vertex of a polygon, rings laid end to end.
pub(super) fn tags(p: &Polygon) -> Vec<u64> {
    p.rings().flat_map(vertex_tags).collect()
}

/// A polygon's shape up to translation: its rings relative to the first
/// outer vertex.
pub(super) fn shape_key(p: &Polygon) -> Vec<(i64, i64)> {
    let o = p.outer[0];
    let mut key: Vec<(i64, i64)> = Vec::with_capacity(p.vertex_count() + p.holes.len());
    for r in p.rings() {
        key.push((i64::MIN, r.len() as i64));
        key.extend(r.iter().map(|q| (q.x - o.x, q.y - o.y)));
    }
    key
}

/// [`clip::tidy`] once per shape: tiles that are translated copies share it.
#[derive(Default)]
pub(super) struct Tidied {
    cache: std::collections::HashMap<Vec<(i64, i64)>, Vec<Polygon>>,
}

impl Tidied {
    pub(super) fn get(&mut self, polys: &[Polygon]) -> Vec<Polygon> {
        let mut out = Vec::with_capacity(polys.len());
        for p in polys {
            if p.outer.is_empty() {
                continue;
            }
            let o = p.outer[0];
            let key = shape_key(p);
            let at_origin = self
                .cache
                .entry(key)
                .or_insert_with(|| clip::tidy(vec![p.translated(IPoint::new(-o.x, -o.y))]));
            out.extend(at_origin.iter().map(|q| q.translated(o)));
        }
        out
    }
}

impl Triangulations {
    pub(super) fn get(&mut self, p: &Polygon) -> (Vec<DVec2>, Shared) {
        let key = shape_key(p);
        let pts: Vec<DVec2> = p
            .rings()
            .flat_map(|r| r.iter().map(|q| q.to_mm()))
            .collect();
        if let Some(t) = self.cache.get(&key) {
            return (pts, t.clone());
        }
        let (_, tris) = triangulate(p);
        let tris = std::sync::Arc::new(tris);
        self.cache.insert(key, tris.clone());
        (pts, tris)
    }
}

/// A horizontal face over a polygon at height z, facing up or down.
pub(super) fn cap(b: &mut Builder, p: &Polygon, z: f64, up: bool) {
    let (pts, tris) = triangulate(p);
    cap_with(b, &pts, &tags(p), &tris, z, up);
}

pub(super) fn cap_with(
    b: &mut Builder,
    pts: &[DVec2],
    tags: &[u64],
    tris: &[[usize; 3]],
    z: f64,
    up: bool,
) {
    let ids: Vec<u32> = pts
        .iter()
        .zip(tags)
        .map(|(q, t)| b.tagged(q.extend(z), *t))
        .collect();
    for &[i, j, k] in tris {
        if up {
            b.triangle(ids[i], ids[j], ids[k]);
        } else {
            b.triangle(ids[i], ids[k], ids[j]);
        }
    }
}

/// Walls joining a ring at z0 to a ring of the same length at z1, facing
/// to the right of the ring's direction (outward for counter-clockwise
/// outers and clockwise holes).
pub(super) fn band(b: &mut Builder, lo: &[DVec3], hi: &[DVec3], tags: &[u64]) {
    let n = lo.len();
    let l: Vec<u32> = lo.iter().zip(tags).map(|(p, t)| b.tagged(*p, *t)).collect();
    let h: Vec<u32> = hi.iter().zip(tags).map(|(p, t)| b.tagged(*p, *t)).collect();
    for i in 0..n {
        let j = (i + 1) % n;
        b.quad(l[i], l[j], h[j], h[i]);
    }
}

pub(super) fn at(r: &[DVec2], z: f64) -> Vec<DVec3> {
    r.iter().map(|p| p.extend(z)).collect()
}

/// Straight walls of every ring of a polygon.
pub(super) fn walls(b: &mut Builder, p: &Polygon, z0: f64, z1: f64) {
    for r in p.rings() {
        let t = vertex_tags(r);
        let r = mm(r);
        band(b, &at(&r, z0), &at(&r, z1), &t);
    }
}

/// Each vertex moved `d` mm into the material along the bisector of its
/// edges' inward normals (a mitred inset with the same vertices). `None`
/// where a corner is too sharp for it.
pub(super) fn inset_ring(r: &[DVec2], d: f64) -> Option<Vec<DVec2>> {
    let n = r.len();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let (a, p, c) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
        let n1 = (p - a).normalize_or_zero().perp();
        let n2 = (c - p).normalize_or_zero().perp();
        let bis = (n1 + n2).normalize_or_zero();
        let cos = bis.dot(n1);
        if cos < 0.25 {
            return None;
        }
        out.push(p + bis * (d / cos));
    }
    Some(out)
}
