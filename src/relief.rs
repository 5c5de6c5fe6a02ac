//! Relief (section 2.3): the 2-D layout becomes a closed solid.
//!
//! - `extrude`: straight walls to the height h;
//! - `loft`: a taper to a top scaled by `top_scale` about each piece's
//!   centroid, a chamfer of `chamfer` mm along the top edge, or a faceted
//!   pyramid `roof` of that height over hole-free, star-shaped pieces;
//! - `hollow`: walls `wall` mm thick around a cavity with a floor of the
//!   same thickness, open at the top (`open_top`, default) or closed; with
//!   `perforation = d` the closed top is pierced by round holes of diameter
//!   d on a 2d grid, each clearing the walls by the wall thickness.
//!
//! Heights come per tile from a height variation, else `height`. An
//! optional base plate (`base` = region or tile, `base_thickness`, default
//! 1 mm) runs [`BASE_MARGIN`] past the fabric or each tile, so the texture
//! stands on it wholly inside its top face. Faces built here share their
//! vertices exactly, so the mesh is closed by construction; the tests
//! check every fixture anyway.

use glam::{DVec2, DVec3};

use crate::error::{Key, Problem};
use crate::geom::clip;
use crate::geom::poly::{Polygon, Ring};
use crate::geom::triangulate::{centroid, triangulate};
use crate::mesh::{Builder, Mesh};
use crate::pattern::sections::{BaseMode, Relief, ReliefKind};
use crate::tiling::Layout;
use crate::units::IPoint;

/// Cavity offsets lose slivers within this many µm (see
/// [`clip::offset_rings_clean`]).
const SLIVER: i64 = 2;

/// How far a base plate runs past the fabric or the tile, mm.
pub const BASE_MARGIN: f64 = 1.0;
/// Default base plate thickness, mm.
pub const DEFAULT_BASE: f64 = 1.0;

fn problem(key: &str, msg: impl Into<String>, help: &str) -> Problem {
    Problem::new(
        vec![Key::Field("relief".into()), Key::Field(key.into())],
        msg,
    )
    .help(help)
}

fn mm(r: &Ring) -> Vec<DVec2> {
    r.iter().map(|p| p.to_mm()).collect()
}

fn rev(r: &Ring) -> Ring {
    r.iter().rev().copied().collect()
}

/// Triangulations of pieces that are translated copies of each other
/// (every tile of an unvaried layout) are worked out once.
#[derive(Default)]
struct Triangulations {
    /// Rings relative to the first outer vertex → triangles.
    cache: std::collections::HashMap<Vec<(i64, i64)>, Shared>,
}

type Shared = std::rc::Rc<Vec<[usize; 3]>>;

/// A ring's identity, the same whichever way round it runs or where it
/// starts: its lowest vertex, its length and its area. Vertices are shared
/// only within a ring (see [`Builder`]).
fn ring_tag(r: &Ring) -> u64 {
    let lo = r.iter().min().copied().unwrap_or(IPoint::new(0, 0));
    let a = crate::geom::poly::ring_area2(r).unsigned_abs() as u64;
    crate::geom::hash::splitmix64(
        lo.x as u64 ^ splitmix(lo.y as u64 ^ splitmix(r.len() as u64 ^ splitmix(a))),
    ) | 1
}

fn splitmix(v: u64) -> u64 {
    crate::geom::hash::splitmix64(v)
}

/// The tag of each vertex of a ring. A ring that passes through the same
/// point twice (clipper keeps such touching rings) gets a different tag at
/// each pass, told apart by the unordered pair of neighbours, which is the
/// same whichever way the ring is walked.
fn vertex_tags(r: &Ring) -> Vec<u64> {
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
fn tags(p: &Polygon) -> Vec<u64> {
    p.rings().flat_map(vertex_tags).collect()
}

/// A polygon's shape up to translation: its rings relative to the first
/// outer vertex.
fn shape_key(p: &Polygon) -> Vec<(i64, i64)> {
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
struct Tidied {
    cache: std::collections::HashMap<Vec<(i64, i64)>, Vec<Polygon>>,
}

impl Tidied {
    fn get(&mut self, polys: &[Polygon]) -> Vec<Polygon> {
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
    fn get(&mut self, p: &Polygon) -> (Vec<DVec2>, Shared) {
        let key = shape_key(p);
        let pts: Vec<DVec2> = p
            .rings()
            .flat_map(|r| r.iter().map(|q| q.to_mm()))
            .collect();
        if let Some(t) = self.cache.get(&key) {
            return (pts, t.clone());
        }
        let (_, tris) = triangulate(p);
        let tris = std::rc::Rc::new(tris);
        self.cache.insert(key, tris.clone());
        (pts, tris)
    }
}

/// A horizontal face over a polygon at height z, facing up or down.
fn cap(b: &mut Builder, p: &Polygon, z: f64, up: bool) {
    let (pts, tris) = triangulate(p);
    cap_with(b, &pts, &tags(p), &tris, z, up);
}

fn cap_with(b: &mut Builder, pts: &[DVec2], tags: &[u64], tris: &[[usize; 3]], z: f64, up: bool) {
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
fn band(b: &mut Builder, lo: &[DVec3], hi: &[DVec3], tags: &[u64]) {
    let n = lo.len();
    let l: Vec<u32> = lo.iter().zip(tags).map(|(p, t)| b.tagged(*p, *t)).collect();
    let h: Vec<u32> = hi.iter().zip(tags).map(|(p, t)| b.tagged(*p, *t)).collect();
    for i in 0..n {
        let j = (i + 1) % n;
        b.quad(l[i], l[j], h[j], h[i]);
    }
}

fn at(r: &[DVec2], z: f64) -> Vec<DVec3> {
    r.iter().map(|p| p.extend(z)).collect()
}

/// Straight walls of every ring of a polygon.
fn walls(b: &mut Builder, p: &Polygon, z0: f64, z1: f64) {
    for r in p.rings() {
        let t = vertex_tags(r);
        let r = mm(r);
        band(b, &at(&r, z0), &at(&r, z1), &t);
    }
}

/// Each vertex moved `d` mm into the material along the bisector of its
/// edges' inward normals (a mitred inset with the same vertices). `None`
/// where a corner is too sharp for it.
fn inset_ring(r: &[DVec2], d: f64) -> Option<Vec<DVec2>> {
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

/// One piece of texture from z0 to z1. `bottom` says whether it needs its
/// own bottom face (false when it stands on a base plate).
fn piece(
    b: &mut Builder,
    tc: &mut Triangulations,
    p: &Polygon,
    z0: f64,
    z1: f64,
    bottom: bool,
    r: &Relief,
) -> Result<(), Problem> {
    let h = z1 - z0;
    let (pts, tris) = tc.get(p);
    let tg = tags(p);
    match r.kind {
        ReliefKind::Extrude => {
            if bottom {
                cap_with(b, &pts, &tg, &tris, z0, false);
            }
            walls(b, p, z0, z1);
            cap_with(b, &pts, &tg, &tris, z1, true);
        }
        ReliefKind::Loft => {
            if bottom {
                cap_with(b, &pts, &tg, &tris, z0, false);
            }
            if let Some(roof) = r.roof {
                if !p.holes.is_empty() {
                    return Err(problem(
                        "roof",
                        "a pyramid roof needs pieces without holes; this layout has pieces with holes",
                        "use top_scale or chamfer for stroked shapes, or paint = \"fill\"",
                    ));
                }
                let ring = mm(&p.outer);
                let c = centroid(p);
                if (0..ring.len())
                    .any(|i| (ring[i] - c).perp_dot(ring[(i + 1) % ring.len()] - c) <= 0.0)
                {
                    return Err(problem(
                        "roof",
                        "a pyramid roof needs pieces that are star-shaped about their centroid",
                        "use top_scale or chamfer for this shape",
                    ));
                }
                let zr = z1 - roof.min(h);
                if zr > z0 {
                    walls(b, p, z0, zr);
                }
                let apex = b.vertex(c.extend(z1));
                let t = vertex_tags(&p.outer);
                let ids: Vec<u32> = ring
                    .iter()
                    .zip(&t)
                    .map(|(q, t)| b.tagged(q.extend(zr), *t))
                    .collect();
                for i in 0..ids.len() {
                    b.triangle(ids[i], ids[(i + 1) % ids.len()], apex);
                }
            } else if let Some(ch) = r.chamfer {
                if ch >= h {
                    return Err(problem(
                        "chamfer",
                        format!("a chamfer of {ch} mm does not fit a relief {h} mm high"),
                        "chamfer < height",
                    ));
                }
                let zc = z1 - ch;
                let mut tops: Vec<DVec2> = Vec::with_capacity(pts.len());
                for ring in p.rings() {
                    let t = vertex_tags(ring);
                    let ring = mm(ring);
                    let inner = inset_ring(&ring, ch).ok_or_else(|| {
                        problem(
                            "chamfer",
                            "a corner is too sharp to chamfer",
                            "lower the chamfer, or round the corners with a fillet",
                        )
                    })?;
                    band(b, &at(&ring, z0), &at(&ring, zc), &t);
                    band(b, &at(&ring, zc), &at(&inner, z1), &t);
                    tops.extend(inner);
                }
                for t in tris.iter() {
                    if (tops[t[1]] - tops[t[0]]).perp_dot(tops[t[2]] - tops[t[0]]) <= 0.0 {
                        return Err(problem(
                            "chamfer",
                            format!(
                                "a chamfer of {ch} mm is wider than the narrowest part of the pattern"
                            ),
                            "lower the chamfer (less than half the stroke width)",
                        ));
                    }
                }
                cap_with(b, &tops, &tg, &tris, z1, true);
            } else {
                let s = r.top_scale.unwrap_or(1.0);
                let c = centroid(p);
                let mut tops = Vec::with_capacity(pts.len());
                for ring in p.rings() {
                    let t = vertex_tags(ring);
                    let ring = mm(ring);
                    let top: Vec<DVec2> = ring.iter().map(|q| c + (*q - c) * s).collect();
                    band(b, &at(&ring, z0), &at(&top, z1), &t);
                    tops.extend(top);
                }
                cap_with(b, &tops, &tg, &tris, z1, true);
            }
        }
        ReliefKind::Hollow => {
            let t = r.wall.unwrap_or(0.0);
            let open = r.open_top.unwrap_or(r.perforation.is_none());
            let need = if open { 2.0 * t } else { 3.0 * t };
            if need >= h {
                return Err(problem(
                    "wall",
                    format!("walls of {t} mm leave no cavity in a relief {h} mm high"),
                    "wall thickness × 2 (× 3 with a closed top) must stay below the height",
                ));
            }
            // the cavity: the piece shrunk by the wall thickness
            let rings: Vec<Ring> = p.rings().cloned().collect();
            let cavity = clip::tidy(clip::offset_rings_clean(&rings, -t, SLIVER));
            if bottom {
                cap_with(b, &pts, &tg, &tris, z0, false);
            }
            walls(b, p, z0, z1);
            if cavity.is_empty() {
                // too thin to hollow: solid
                cap_with(b, &pts, &tg, &tris, z1, true);
                return Ok(());
            }
            let zf = z0 + t;
            let zt = if open { z1 } else { z1 - t };
            // perforations: round holes through the top skin into the cavity
            let holes: Vec<Ring> = match r.perforation {
                Some(d) if !open => perforations(&cavity, d, t),
                _ => Vec::new(),
            };
            for c in &cavity {
                // cavity walls face into the cavity: the rings reversed
                for ring in c.rings() {
                    let ring = rev(ring);
                    band(
                        b,
                        &at(&mm(&ring), zf),
                        &at(&mm(&ring), zt),
                        &vertex_tags(&ring),
                    );
                }
                cap(b, c, zf, true);
            }
            if !open {
                // the cavity's ceiling and the top, both pierced by the holes
                let mut ceiling: Vec<Ring> =
                    cavity.iter().flat_map(|c| c.rings().cloned()).collect();
                ceiling.extend(holes.iter().map(rev));
                for c in clip::nest(ceiling) {
                    cap(b, &c, zt, false);
                }
                let mut top: Vec<Ring> = p.rings().cloned().collect();
                top.extend(holes.iter().map(rev));
                for c in clip::nest(top) {
                    cap(b, &c, z1, true);
                }
                for hole in &holes {
                    // the hole's wall faces into the hole
                    let hole = rev(hole);
                    band(
                        b,
                        &at(&mm(&hole), zt),
                        &at(&mm(&hole), z1),
                        &vertex_tags(&hole),
                    );
                }
                return Ok(());
            }
            if open {
                // the top of the walls: the piece minus the cavity
                let mut rs: Vec<Ring> = p.rings().cloned().collect();
                rs.extend(cavity.iter().flat_map(|c| c.rings().map(rev)));
                for top in clip::nest(rs) {
                    cap(b, &top, z1, true);
                }
            }
        }
    }
    Ok(())
}

/// Round holes of diameter `d` on a square grid of pitch 2d, kept where
/// they clear the cavity's edge by the wall thickness `t`. Counter-clockwise
/// rings, 24 segments each.
pub fn perforations(cavity: &[Polygon], d: f64, t: f64) -> Vec<Ring> {
    let mut out = Vec::new();
    let b = cavity
        .iter()
        .fold(crate::geom::poly::BBox::EMPTY, |b, p| b.union(&p.bbox()));
    let pitch = 2.0 * d;
    // a grid through the centre of the cavity's box, reaching its edges
    let (nx, ny) = (
        (b.size().x / pitch * 0.5).ceil() as i64,
        (b.size().y / pitch * 0.5).ceil() as i64,
    );
    let circle = |c: DVec2, r: f64| -> Vec<DVec2> {
        (0..24)
            .map(|k| c + DVec2::from_angle(std::f64::consts::TAU * k as f64 / 24.0) * r)
            .collect()
    };
    for i in -nx..=nx {
        for j in -ny..=ny {
            let c = b.center() + DVec2::new(i as f64, j as f64) * pitch;
            // the hole grown by the wall must lie inside the cavity
            let probe = Polygon {
                outer: crate::geom::poly::ring_from_mm(&circle(c, d * 0.5 + t)),
                holes: Vec::new(),
            };
            if clip::area_outside(std::slice::from_ref(&probe), cavity) <= 0.0 {
                out.push(crate::geom::poly::clean_ring(
                    &crate::geom::poly::ring_from_mm(&circle(c, d * 0.5)),
                ));
            }
        }
    }
    out
}

/// Convex hull of a set of polygons as a ring.
fn hull(polys: &[Polygon]) -> Ring {
    let pts: Vec<DVec2> = polys.iter().flat_map(|p| mm(&p.outer)).collect();
    let h = crate::geom::outline::convex_hull(pts);
    h.iter().map(|q| IPoint::from_mm(*q)).collect()
}

/// The relief settings' own problems (conflicting keys, per-tile heights
/// on touching tiles, heights not above 0), found without building the
/// mesh: the editor asks this on every relief edit.
pub fn check_settings(layout: &Layout, r: &Relief) -> Result<(), Problem> {
    if r.perforation.is_some() && r.kind != ReliefKind::Hollow {
        return Err(problem(
            "perforation",
            "perforations need kind = \"hollow\"",
            "set kind = \"hollow\" and wall, or remove `perforation`",
        ));
    }
    if r.perforation.is_some() && r.open_top == Some(true) {
        return Err(problem(
            "perforation",
            "a perforated shell has a closed top with holes in it; open_top = true conflicts",
            "remove open_top, or remove perforation",
        ));
    }
    if r.kind == ReliefKind::Hollow && r.wall.is_none() {
        return Err(problem(
            "wall",
            "a hollow relief needs `wall`",
            "wall = <mm>, the shell thickness",
        ));
    }
    if r.kind == ReliefKind::Loft
        && [r.top_scale.is_some(), r.chamfer.is_some(), r.roof.is_some()]
            .iter()
            .filter(|x| **x)
            .count()
            > 1
    {
        return Err(problem(
            "kind",
            "a loft takes one of top_scale, chamfer or roof",
            "keep one of them",
        ));
    }
    if layout.is_merged() && layout.tiles.iter().any(|t| t.height.is_some()) {
        return Err(Problem::new(
            vec![Key::Field("tiling".into()), Key::Field("gap".into())],
            "per-tile heights need tiles that stand apart, but these touch",
        )
        .help("raise the gap above 0"));
    }
    for t in &layout.tiles {
        let h = t.height.unwrap_or(r.height);
        if h <= 0.0 {
            return Err(problem(
                "height",
                format!("a tile is {h} mm high"),
                "heights must be above 0",
            ));
        }
    }
    Ok(())
}

/// Build the relief mesh of a layout.
pub fn build(layout: &Layout, r: &Relief) -> Result<Mesh, Problem> {
    check_settings(layout, r)?;
    let mut b = Builder::default();
    let base_t = if r.base == BaseMode::None {
        0.0
    } else {
        r.base_thickness.unwrap_or(DEFAULT_BASE)
    };
    // texture pieces with their heights
    let mut polys: Vec<Polygon> = Vec::new();
    let mut heights: Vec<f64> = Vec::new();
    if layout.is_merged() {
        // walls and caps must see the same vertices on every ring
        polys.extend(clip::tidy(layout.polygons().cloned().collect()));
        heights.resize(polys.len(), r.height);
    } else {
        let mut tidied = Tidied::default();
        for t in &layout.tiles {
            polys.extend(tidied.get(&t.polygons));
            heights.resize(polys.len(), t.height.unwrap_or(r.height));
        }
    }
    let pieces: Vec<(&Polygon, f64)> = polys.iter().zip(heights).collect();
    if base_t > 0.0 {
        let plate: Vec<Polygon> = match r.base {
            BaseMode::Region => clip::nest(clip::offset_rings(
                std::slice::from_ref(&layout.fabric_polygon.outer),
                BASE_MARGIN,
            )),
            _ => {
                let hulls: Vec<Ring> = layout
                    .tiles
                    .iter()
                    .map(|t| hull(&t.polygons))
                    .filter(|h| h.len() >= 3)
                    .collect();
                clip::union_polygons(&clip::nest(clip::offset_rings(&hulls, BASE_MARGIN)))
            }
        };
        let plate = clip::tidy(plate);
        let mut top: Vec<Ring> = plate.iter().flat_map(|p| p.rings().cloned()).collect();
        top.extend(pieces.iter().flat_map(|(p, _)| p.rings().map(rev)));
        for p in &plate {
            cap(&mut b, p, 0.0, false);
            walls(&mut b, p, 0.0, base_t);
        }
        for t in clip::nest(top) {
            cap(&mut b, &t, base_t, true);
        }
    }
    let mut tc = Triangulations::default();
    for (p, h) in pieces {
        piece(&mut b, &mut tc, p, base_t, base_t + h, base_t == 0.0, r)?;
    }
    Ok(b.finish())
}
