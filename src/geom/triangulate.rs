//! Polygons with holes as triangles (earcut on whole micrometres, then
//! T-junctions split so neighbouring faces share their vertices), and a
//! polygon's centroid.

use glam::DVec2;

use super::outline::signed_area;
use super::poly::{PointIndex, Polygon, Ring};
use crate::units::IPoint;

fn mm(r: &Ring) -> Vec<DVec2> {
    r.iter().map(|p| p.to_mm()).collect()
}

/// Triangles of a polygon with holes, as indices into its rings laid end
/// to end (outer first), each counter-clockwise seen from above.
pub fn triangulate(p: &Polygon) -> (Vec<DVec2>, Vec<[usize; 3]>) {
    let mut pts = mm(&p.outer);
    let mut holes: Vec<u32> = Vec::with_capacity(p.holes.len());
    for h in &p.holes {
        holes.push(pts.len() as u32);
        pts.extend(mm(h));
    }
    let mut out: Vec<u32> = Vec::new();
    // whole micrometres as f64 are exact, so earcut's collinearity tests
    // agree with the integer geometry
    let um = p
        .rings()
        .flat_map(|r| r.iter().map(|q| [q.x as f64, q.y as f64]));
    earcut::Earcut::new().earcut(um, &holes, &mut out);
    let ipts: Vec<IPoint> = p.rings().flat_map(|r| r.iter().copied()).collect();
    let tris = out
        .chunks_exact(3)
        .map(|c| [c[0] as usize, c[1] as usize, c[2] as usize])
        .collect();
    let mut tris: Vec<[usize; 3]> = split_t_junctions(&ipts, tris)
        .into_iter()
        .map(|[a, b, c]| {
            if (pts[b] - pts[a]).perp_dot(pts[c] - pts[a]) < 0.0 {
                [a, c, b]
            } else {
                [a, b, c]
            }
        })
        .collect();
    let lens: Vec<usize> = p.rings().map(Vec::len).collect();
    close_open_edges(&lens, &mut tris);
    (pts, tris)
}

/// Close what a triangulation leaves open along the rings. Earcut can miss
/// part of a ring that crosses itself, as a sliver hole's two sides may
/// once it is turned and rounded to whole micrometres, and the walls built
/// on that ring would then meet no cap. The triangles' directed edges less
/// the rings' own (`lens`: the rings' lengths, laid end to end, each run
/// the way the cap's boundary runs) form closed cycles; a fan over each
/// cycle, run backwards, makes the cap's boundary exactly the rings. A
/// sound triangulation has no such cycle and is left as it is.
fn close_open_edges(lens: &[usize], tris: &mut Vec<[usize; 3]>) {
    // net count of each edge, kept on (low, high): +1 for low → high
    let mut net: crate::geom::hash::FastMap<(usize, usize), i32> = Default::default();
    let mut add = |a: usize, b: usize, n: i32| {
        let (key, n) = if a < b { ((a, b), n) } else { ((b, a), -n) };
        *net.entry(key).or_default() += n;
    };
    for t in tris.iter() {
        for e in 0..3 {
            add(t[e], t[(e + 1) % 3], 1);
        }
    }
    let mut start = 0;
    for &n in lens {
        for i in 0..n {
            add(start + (i + 1) % n, start + i, 1);
        }
        start += n;
    }
    // the edges still to cover, each as often as its count says, as
    // out-edges of their tails (in a fixed order, for the same mesh every run)
    let mut open: Vec<(usize, usize)> = Vec::new();
    for (&(a, b), &n) in &net {
        let (from, to) = if n > 0 { (b, a) } else { (a, b) };
        open.extend(std::iter::repeat_n((from, to), n.unsigned_abs() as usize));
    }
    if open.is_empty() {
        return;
    }
    open.sort_unstable();
    let mut out: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for &(a, b) in open.iter().rev() {
        out.entry(a).or_default().push(b);
    }
    // every vertex has as many edges in as out, so each walk returns to
    // where it began
    while let Some((&v0, _)) = out.iter().find(|(_, v)| !v.is_empty()) {
        let mut cycle = vec![v0];
        let mut v = v0;
        while let Some(next) = out.get_mut(&v).and_then(Vec::pop) {
            if next == v0 {
                break;
            }
            cycle.push(next);
            v = next;
        }
        for w in cycle.windows(2).skip(1) {
            tris.push([v0, w[0], w[1]]);
        }
    }
}

/// Area centroid of a polygon with holes, mm.
pub fn centroid(p: &Polygon) -> DVec2 {
    let (mut a, mut c) = (0.0, DVec2::ZERO);
    for r in p.rings() {
        let r = mm(r);
        let ar = signed_area(&r);
        if ar.abs() > 0.0 {
            a += ar;
            c += crate::geom::outline::centroid(&r, true) * ar;
        }
    }
    if a.abs() < super::tol::DEGENERATE {
        mm(&p.outer)[0]
    } else {
        c / a
    }
}

/// Split triangles (indices into `pts`, integer µm) whose edges pass
/// exactly through another of the points, fanning from the opposite corner.
/// Triangulators may bridge holes along collinear edges; without this the
/// cap would meet the walls in T-junctions.
pub fn split_t_junctions(pts: &[IPoint], tris: Vec<[usize; 3]>) -> Vec<[usize; 3]> {
    let mut index = PointIndex::new(pts);
    let mut work = tris;
    let mut out = Vec::with_capacity(work.len());
    while let Some(t) = work.pop() {
        let mut split = false;
        for e in 0..3 {
            let (a, b, c) = (t[e], t[(e + 1) % 3], t[(e + 2) % 3]);
            let mid: Vec<usize> = index
                .on_segment(pts[a], pts[b])
                .into_iter()
                .filter(|&m| pts[m] != pts[a] && pts[m] != pts[b])
                .collect();
            if !mid.is_empty() {
                let mut prev = a;
                for m in mid.into_iter().chain(std::iter::once(b)) {
                    work.push([prev, m, c]);
                    prev = m;
                }
                split = true;
                break;
            }
        }
        if !split {
            out.push(t);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each directed edge of the triangles, less each ring edge: empty when
    /// the cap's boundary is exactly its rings.
    fn open_edges(p: &Polygon, tris: &[[usize; 3]]) -> Vec<(usize, usize)> {
        let mut net: std::collections::BTreeMap<(usize, usize), i32> = Default::default();
        let mut add = |a: usize, b: usize| {
            *net.entry((a, b)).or_default() += 1;
            *net.entry((b, a)).or_default() -= 1;
        };
        for t in tris {
            for e in 0..3 {
                add(t[e], t[(e + 1) % 3]);
            }
        }
        let mut start = 0;
        for r in p.rings() {
            for i in 0..r.len() {
                add(start + (i + 1) % r.len(), start + i);
            }
            start += r.len();
        }
        net.into_iter()
            .filter(|&(_, n)| n > 0)
            .map(|(e, _)| e)
            .collect()
    }

    #[test]
    fn a_sliver_whose_sides_cross_is_closed_along_its_ring() {
        // a sliver hole of a turned stroke, rounded to whole µm, as the
        // base plate's top sees it (an island): its sides cross twice
        // within 30 µm of (14.75, 29.6) mm
        let ring: Ring = [
            (14808, 29380),
            (14774, 29518),
            (14766, 29558),
            (14754, 29635),
            (14750, 29673),
            (14677, 30601),
            (14675, 30640),
            (14675, 30718),
            (14677, 30757),
            (14748, 31652),
            (14669, 31196),
            (14666, 31160),
            (14655, 30342),
            (14657, 30306),
            (14775, 29492),
            (14782, 29461),
        ]
        .into_iter()
        .map(|(x, y)| IPoint::new(x, y))
        .collect();
        let p = Polygon {
            outer: ring,
            holes: Vec::new(),
        };
        let (_, tris) = triangulate(&p);
        assert!(open_edges(&p, &tris).is_empty(), "{tris:?}");
        // earcut alone leaves part of the ring without a triangle
        let mut bare: Vec<u32> = Vec::new();
        let um: Vec<[f64; 2]> = p.outer.iter().map(|q| [q.x as f64, q.y as f64]).collect();
        earcut::Earcut::new().earcut(um, &[], &mut bare);
        let bare: Vec<[usize; 3]> = bare
            .chunks_exact(3)
            .map(|c| [c[0] as usize, c[1] as usize, c[2] as usize])
            .collect();
        assert!(!open_edges(&p, &bare).is_empty());
    }

    #[test]
    fn a_sound_triangulation_is_left_as_it_is() {
        let sq = |x0: i64, s: i64| -> Ring {
            [(x0, x0), (x0 + s, x0), (x0 + s, x0 + s), (x0, x0 + s)]
                .into_iter()
                .map(|(x, y)| IPoint::new(x, y))
                .collect()
        };
        let mut hole = sq(300, 400);
        hole.reverse();
        let p = Polygon {
            outer: sq(0, 1000),
            holes: vec![hole],
        };
        let (_, tris) = triangulate(&p);
        assert_eq!(tris.len(), 8);
        assert!(open_edges(&p, &tris).is_empty());
    }
}
