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
    let tris = split_t_junctions(&ipts, tris)
        .into_iter()
        .map(|[a, b, c]| {
            if (pts[b] - pts[a]).perp_dot(pts[c] - pts[a]) < 0.0 {
                [a, c, b]
            } else {
                [a, b, c]
            }
        })
        .collect();
    (pts, tris)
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
    if a.abs() < 1e-12 {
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
