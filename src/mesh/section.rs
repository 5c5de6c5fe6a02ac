//! Plane sections of a mesh: the region a horizontal plane z = h cuts out
//! of a closed solid, as polygons in integer µm.
//!
//! Vertices lying exactly on the plane count as above it (a symbolic
//! perturbation), so every triangle is cut along two edges or not at all
//! and horizontal faces are never cut. Each cut point is computed from its
//! edge with the vertices in a fixed order, so the two faces sharing an
//! edge give the same point bit for bit. Chains are joined by their end
//! points in µm; where a mesh has T-junctions (CGAL output often carries
//! needle triangles along them) the nearest free end within
//! [`JOIN_UM`] is taken, and loops left open are closed if their gap is at
//! most [`CLOSING_RADIUS`] (as PrusaSlicer's `slice_closing_radius`).
//! The loops are then unioned under the non-zero rule, holes included by
//! their winding.

use glam::{DVec2, DVec3};

use super::Mesh;
use crate::geom::apart;
use crate::geom::hash::FastMap;
use crate::geom::poly::{Polygon, Ring};
use crate::units::IPoint;

/// How far apart (µm) two chain ends may be and still be joined.
pub const JOIN_UM: i64 = 2;
/// Largest gap (mm) a loop left open is closed across.
pub const CLOSING_RADIUS: f64 = 0.05;

/// A section and how clean the cut was.
#[derive(Clone, Debug, Default)]
pub struct Section {
    pub polygons: Vec<Polygon>,
    /// Loops closed across a gap wider than [`JOIN_UM`].
    pub closed_gaps: usize,
    /// Chains dropped: open by more than [`CLOSING_RADIUS`].
    pub dropped_chains: usize,
}

impl Section {
    pub fn area_mm2(&self) -> f64 {
        self.polygons.iter().map(Polygon::area_mm2).sum()
    }
}

/// The point where the plane z = h cuts the edge a–b.
fn cut(a: DVec3, b: DVec3, h: f64) -> DVec2 {
    // a fixed order, so both faces of an edge agree exactly
    let (a, b) = if (a.x, a.y, a.z) <= (b.x, b.y, b.z) {
        (a, b)
    } else {
        (b, a)
    };
    let t = (h - a.z) / (b.z - a.z);
    DVec2::new(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t)
}

/// The oriented segments (material on the left) where z = h cuts `m`.
pub fn segments(m: &Mesh, h: f64) -> Vec<(DVec2, DVec2)> {
    segments_of(m, m.triangles.iter(), h)
}

/// [`segments`] over some of the mesh's triangles (a slicer's active set).
pub fn segments_of<'a>(
    m: &Mesh,
    tris: impl Iterator<Item = &'a [u32; 3]>,
    h: f64,
) -> Vec<(DVec2, DVec2)> {
    let mut out = Vec::new();
    for t in tris {
        let p = m.triangle(t);
        let above = [p[0].z >= h, p[1].z >= h, p[2].z >= h];
        let n_above = above.iter().filter(|x| **x).count();
        if n_above == 0 || n_above == 3 {
            continue;
        }
        // the lone vertex (the one on its own side) and the other two in
        // counter-clockwise order after it
        let lone = (0..3)
            .find(|&i| above[i] != above[(i + 1) % 3] && above[i] != above[(i + 2) % 3])
            .unwrap_or(0);
        let (a, b, c) = (p[lone], p[(lone + 1) % 3], p[(lone + 2) % 3]);
        let (q1, q2) = (cut(a, b, h), cut(a, c, h));
        // the face is counter-clockwise seen from outside: with the lone
        // vertex above, the cut runs from edge a–b to edge a–c, and back when
        // it is below; either way the solid lies to its left
        let seg = if above[lone] { (q1, q2) } else { (q2, q1) };
        if seg.0.distance_squared(seg.1) > crate::geom::tol::SAME_MM * crate::geom::tol::SAME_MM {
            out.push(seg);
        }
    }
    out
}

fn key(p: DVec2) -> IPoint {
    IPoint::from_mm(p)
}

/// Section of a closed mesh at z = h.
pub fn section(m: &Mesh, h: f64) -> Section {
    chain(&segments(m, h), 0)
}

/// No segment, in [`Starts`].
const NONE: u32 = u32::MAX;

/// The segments starting at each point, as the first of them and the
/// next of each (in the segments' order): almost every point starts one
/// segment, and a list of its own for each cost more than the chaining.
struct Starts {
    first: FastMap<IPoint, u32>,
    then: Vec<u32>,
}

impl Starts {
    fn new(ends: &[(IPoint, IPoint)]) -> Starts {
        let mut first: FastMap<IPoint, u32> = FastMap::default();
        first.reserve(ends.len());
        let mut then = vec![NONE; ends.len()];
        for (i, e) in ends.iter().enumerate().rev() {
            if let Some(f) = first.insert(e.0, i as u32) {
                then[i] = f;
            }
        }
        Starts { first, then }
    }

    /// The one segment starting at `k`, or [`NONE`] where none or
    /// several do.
    fn only(&self, k: IPoint) -> u32 {
        match self.first.get(&k) {
            Some(&i) if self.then[i as usize] == NONE => i,
            _ => NONE,
        }
    }

    /// The unused segment starting nearest to `k`, within `reach` µm (the
    /// first of the nearest), taken.
    fn take(&self, k: IPoint, reach: i64, used: &mut [bool]) -> Option<usize> {
        let mut best: Option<(i64, usize)> = None;
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                let mut at = self
                    .first
                    .get(&IPoint::new(k.x + dx, k.y + dy))
                    .copied()
                    .unwrap_or(NONE);
                while at != NONE {
                    let i = at as usize;
                    let d = dx * dx + dy * dy;
                    if !used[i] && best.is_none_or(|b| d < b.0) {
                        best = Some((d, i));
                    }
                    at = self.then[i];
                }
            }
        }
        if let Some((_, i)) = best {
            used[i] = true;
        }
        best.map(|b| b.1)
    }
}

/// Join cut segments into loops and union them (see the module notes).
/// With `simplify_um` > 0 each loop is first thinned by Douglas–Peucker
/// to that tolerance ([`crate::geom::poly::simplify_ring`]). The
/// segments' end points in µm, and the one segment that starts where
/// each ends, are found beforehand and in parallel (a garment panel's
/// section is 700,000 segments); the chaining then follows them.
pub fn chain(segs: &[(DVec2, DVec2)], simplify_um: i64) -> Section {
    use rayon::prelude::*;
    const MIN_LEN: usize = 4096;
    let ends: Vec<(IPoint, IPoint)> = segs
        .par_iter()
        .with_min_len(MIN_LEN)
        .map(|s| (key(s.0), key(s.1)))
        .collect();
    let starts = Starts::new(&ends);
    let only: Vec<u32> = ends
        .par_iter()
        .with_min_len(MIN_LEN)
        .map(|e| starts.only(e.1))
        .collect();
    let mut used = vec![false; segs.len()];
    let mut out = Section::default();
    let mut rings: Vec<Ring> = Vec::new();
    for first in 0..segs.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let start = ends[first].0;
        let mut ring: Ring = vec![start];
        let mut cur = first;
        let closed = loop {
            let end = ends[cur].1;
            if end == start {
                break true;
            }
            // an exact continuation first (the one segment starting
            // there, where it is known): rings pulled 1 µm apart where
            // they touched pass close by their own start
            let exact = match only[cur] {
                NONE => starts.take(end, 0, &mut used),
                n if used[n as usize] => None,
                n => {
                    used[n as usize] = true;
                    Some(n as usize)
                }
            };
            let next = exact.or_else(|| {
                let d = (end.x - start.x).abs().max((end.y - start.y).abs());
                if d <= JOIN_UM && ring.len() >= 3 {
                    None
                } else {
                    starts.take(end, JOIN_UM, &mut used)
                }
            });
            match next {
                Some(n) => {
                    ring.push(ends[n].0);
                    cur = n;
                }
                None => {
                    let d = (end.x - start.x).abs().max((end.y - start.y).abs());
                    break d <= JOIN_UM;
                }
            }
        };
        if !closed {
            let end = segs[cur].1;
            if end.distance(start.to_mm()) <= CLOSING_RADIUS && ring.len() >= 3 {
                out.closed_gaps += 1;
            } else {
                out.dropped_chains += 1;
                continue;
            }
        }
        if ring.len() >= 3 {
            rings.push(ring);
        }
    }
    if simplify_um > 0 {
        rings = rings
            .par_iter()
            .map(|r| crate::geom::poly::simplify_ring(r, simplify_um))
            .collect();
    }
    out.polygons = apart::union(&rings);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::tests::cube;

    #[test]
    fn a_cube_cuts_into_its_square_at_every_height() {
        let m = cube();
        let (lo, hi) = m.bbox();
        let size = hi - lo;
        for f in [0.01, 0.5, 0.99] {
            let s = section(&m, lo.z + size.z * f);
            assert_eq!(s.polygons.len(), 1, "at {f}");
            assert!((s.area_mm2() - size.x * size.y).abs() < 1e-6, "at {f}");
            assert_eq!((s.closed_gaps, s.dropped_chains), (0, 0));
            // the segments run counter-clockwise around the material
            let twice_area: f64 = segments(&m, lo.z + size.z * f)
                .iter()
                .map(|(a, b)| a.perp_dot(*b))
                .sum();
            assert!((twice_area * 0.5 - size.x * size.y).abs() < 1e-6, "at {f}");
        }
        // a vertex on the plane counts as above it: at the bottom there is
        // nothing, at the top the whole face, above it nothing again
        assert!(section(&m, lo.z).polygons.is_empty());
        assert!((section(&m, hi.z).area_mm2() - size.x * size.y).abs() < 1e-6);
        assert!(section(&m, hi.z + 1.0).polygons.is_empty());
    }

    #[test]
    fn a_hollow_box_gives_a_ring_with_a_hole() {
        // a 10 mm box with a 6 mm hole through it, from two cubes
        let outer = cube();
        let (lo, hi) = outer.bbox();
        let c = (lo + hi) * 0.5;
        let mut inner = outer.clone();
        for v in &mut inner.vertices {
            let d = *v - c;
            *v = c + DVec3::new(d.x * 0.6, d.y * 0.6, d.z * 1.5);
        }
        for t in &mut inner.triangles {
            t.swap(1, 2);
        }
        let mut m = outer.clone();
        let off = m.vertices.len() as u32;
        m.vertices.extend(&inner.vertices);
        m.triangles.extend(
            inner
                .triangles
                .iter()
                .map(|t| [t[0] + off, t[1] + off, t[2] + off]),
        );
        // the inner box pokes out at the top and bottom, but its faces
        // only meet the section plane as a hole
        let s = section(&m, c.z);
        let size = hi - lo;
        assert_eq!(s.polygons.len(), 1);
        assert_eq!(s.polygons[0].holes.len(), 1);
        assert!((s.area_mm2() - size.x * size.y * (1.0 - 0.36)).abs() < 1e-6);
    }
}
