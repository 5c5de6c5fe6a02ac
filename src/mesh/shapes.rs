//! Test shapes for the slicer's fidelity measures: rings, a tapering
//! wedge, a zigzag band. Each is a region (polygons with holes, µm) to be
//! sliced directly or extruded with [`super::prism`].

use glam::DVec2;

use crate::geom::poly::{Polygon, ring_from_mm};

/// A circle of `n` sides, counter-clockwise (or clockwise).
fn circle(c: DVec2, r: f64, n: usize, ccw: bool) -> Vec<DVec2> {
    let mut v: Vec<DVec2> = (0..n)
        .map(|k| c + DVec2::from_angle(k as f64 * std::f64::consts::TAU / n as f64) * r)
        .collect();
    if !ccw {
        v.reverse();
    }
    v
}

/// A ring `wall` mm thick whose mid-line has radius `r`, as polygons of
/// 256 sides.
pub fn ring(r: f64, wall: f64) -> Vec<Polygon> {
    let c = DVec2::ZERO;
    vec![Polygon {
        outer: ring_from_mm(&circle(c, r + wall * 0.5, 256, true)),
        holes: vec![ring_from_mm(&circle(c, r - wall * 0.5, 256, false))],
    }]
}

/// A wedge `length` mm long tapering from `w0` to `w1` mm wide.
pub fn wedge(length: f64, w0: f64, w1: f64) -> Vec<Polygon> {
    vec![Polygon {
        outer: ring_from_mm(&[
            DVec2::new(0.0, -w0 * 0.5),
            DVec2::new(length, -w1 * 0.5),
            DVec2::new(length, w1 * 0.5),
            DVec2::new(0.0, w0 * 0.5),
        ]),
        holes: Vec::new(),
    }]
}

/// A band `width` mm wide along a zigzag of `teeth` teeth, each `pitch` mm
/// long and `depth` mm deep: sharp corners on both sides.
pub fn zigzag(width: f64, pitch: f64, depth: f64, teeth: usize) -> Vec<Polygon> {
    let mid: Vec<DVec2> = (0..=2 * teeth)
        .map(|k| DVec2::new(k as f64 * pitch * 0.5, if k % 2 == 0 { 0.0 } else { depth }))
        .collect();
    // mitred offsets of the centre line, each side
    let side = |s: f64| -> Vec<DVec2> {
        (0..mid.len())
            .map(|k| {
                let d_in = if k > 0 {
                    (mid[k] - mid[k - 1]).normalize()
                } else {
                    (mid[1] - mid[0]).normalize()
                };
                let d_out = if k + 1 < mid.len() {
                    (mid[k + 1] - mid[k]).normalize()
                } else {
                    d_in
                };
                let (n0, n1) = (d_in.perp(), d_out.perp());
                let m = (n0 + n1).normalize();
                mid[k] + m * (s * width * 0.5 / m.dot(n0))
            })
            .collect()
    };
    let mut outer = side(-1.0);
    let mut top = side(1.0);
    top.reverse();
    outer.extend(top);
    vec![Polygon {
        outer: ring_from_mm(&outer),
        holes: Vec::new(),
    }]
}
