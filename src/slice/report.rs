//! How well a layer's beads fill its region: over-fill, voids and volume.
//!
//! A bead's footprint is its path widened by its spacing width (the width
//! it fills in Slic3r's flow model, `w − h·(1 − π/4)` for an extrusion
//! width w), with round ends and joins. Then, for the layer's region R:
//!
//! - **over-fill**: the footprint area laid on other beads, Σ area(Fᵢ) −
//!   area(∪ Fᵢ), each path's own footprint counted once;
//! - **voids**: the part of R that no footprint covers;
//! - **outside**: footprint area outside R;
//! - **volume**: the plastic deposited over area(R) × h.
//!
//! The same measure serves tessera's own paths and G-code read back from
//! any slicer ([`Bead`]), so the two can be compared on the same mesh.

use glam::DVec2;

use crate::geom::clip::{self, Join};
use crate::geom::poly::{Polygon, Ring};
use crate::units::IPoint;

/// One bead to measure: its points and the spacing width at each, mm.
#[derive(Clone, Debug, PartialEq)]
pub struct Bead {
    pub pts: Vec<DVec2>,
    pub feet: Vec<f64>,
}

/// The measures of one layer, areas in mm², volume as a ratio.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Fit {
    pub region: f64,
    /// Σ of the beads' footprints.
    pub beads: f64,
    pub overfill: f64,
    pub voids: f64,
    pub outside: f64,
    /// mm³ deposited (Σ length × spacing width × h, times any flow over 1).
    pub deposited: f64,
    /// mm³ the region would hold, area × h.
    pub capacity: f64,
}

impl Fit {
    /// The sum of several layers' measures.
    pub fn add(&mut self, o: &Fit) {
        self.region += o.region;
        self.beads += o.beads;
        self.overfill += o.overfill;
        self.voids += o.voids;
        self.outside += o.outside;
        self.deposited += o.deposited;
        self.capacity += o.capacity;
    }
    /// Over-fill as a fraction of the region.
    pub fn overfill_ratio(&self) -> f64 {
        ratio(self.overfill, self.region)
    }
    pub fn void_ratio(&self) -> f64 {
        ratio(self.voids, self.region)
    }
    /// Deposited over capacity.
    pub fn volume_ratio(&self) -> f64 {
        ratio(self.deposited, self.capacity)
    }
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 0.0 { a / b } else { 0.0 }
}

/// A disc-swept footprint of a segment whose half widths are `ra` and `rb`
/// at its ends: the hull of the two end circles.
fn capsule(a: DVec2, ra: f64, b: DVec2, rb: f64) -> Ring {
    const N: usize = 24;
    let mut pts = Vec::with_capacity(2 * N);
    for (c, r) in [(a, ra), (b, rb)] {
        for k in 0..N {
            let t = k as f64 * std::f64::consts::TAU / N as f64;
            // circumscribed, so the polygon holds the whole circle's width
            let rr = r / (std::f64::consts::PI / N as f64).cos();
            pts.push(c + DVec2::from_angle(t) * rr);
        }
    }
    let hull = crate::tiling::lattice::convex_hull(pts);
    hull.iter().map(|p| IPoint::from_mm(*p)).collect()
}

/// The footprint of one bead, as rings (union them for its area).
pub fn footprint(b: &Bead) -> Vec<Ring> {
    let n = b.pts.len();
    if n < 2 {
        return Vec::new();
    }
    let uniform = b.feet.iter().all(|f| (f - b.feet[0]).abs() < 1e-9);
    if uniform {
        return clip::stroke(&b.pts, false, b.feet[0], Join::Round);
    }
    (1..n)
        .filter(|&k| b.pts[k] != b.pts[k - 1])
        .map(|k| capsule(b.pts[k - 1], b.feet[k - 1] * 0.5, b.pts[k], b.feet[k] * 0.5))
        .collect()
}

/// Measure beads laid `h` mm high over `region`; `flow` scales the
/// deposited volume (a fabric layer's extra flow).
pub fn fit(region: &[Polygon], beads: &[Bead], h: f64, flow: f64) -> Fit {
    let region_area: f64 = region.iter().map(Polygon::area_mm2).sum();
    let mut all: Vec<Ring> = Vec::new();
    let mut sum = 0.0;
    let mut deposited = 0.0;
    for b in beads {
        let rings = footprint(b);
        let own = clip::union_rings(&rings);
        sum += own.iter().map(Polygon::area_mm2).sum::<f64>();
        for p in own {
            all.push(p.outer);
            all.extend(p.holes);
        }
        for k in 1..b.pts.len() {
            let f = (b.feet[k - 1] + b.feet[k]) * 0.5;
            deposited += b.pts[k].distance(b.pts[k - 1]) * f * h * flow;
        }
    }
    let union = clip::union_rings(&all);
    let union_area: f64 = union.iter().map(Polygon::area_mm2).sum();
    let inside: f64 = clip::intersect(&union, region)
        .iter()
        .map(Polygon::area_mm2)
        .sum();
    Fit {
        region: region_area,
        beads: sum,
        overfill: (sum - union_area).max(0.0),
        voids: (region_area - inside).max(0.0),
        outside: (union_area - inside).max(0.0),
        deposited,
        capacity: region_area * h,
    }
}

/// tessera's paths as beads, for a layer `h` mm high.
pub fn beads_of(paths: &[super::paths::Path], h: f64) -> Vec<Bead> {
    let round = h * (1.0 - std::f64::consts::FRAC_PI_4);
    paths
        .iter()
        .map(|p| {
            let mut pts = p.pts.clone();
            let mut feet: Vec<f64> = p.widths.iter().map(|w| w - round).collect();
            if p.closed && pts.len() > 2 && pts[0] != pts[pts.len() - 1] {
                pts.push(pts[0]);
                feet.push(feet[0]);
            }
            Bead { pts, feet }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon {
            outer: ring_from_mm(&[
                DVec2::new(x0, y0),
                DVec2::new(x1, y0),
                DVec2::new(x1, y1),
                DVec2::new(x0, y1),
            ]),
            holes: Vec::new(),
        }
    }

    #[test]
    fn two_beads_side_by_side_tile_a_strip() {
        // a 10 × 0.8 mm strip, two beads 0.4 wide along y = 0.2 and 0.6,
        // from x = 0.2 to 9.8: each of the 4 round ends leaves the corners
        // of its 0.2 × 0.4 end empty, 4 × (0.08 − π·0.2²/2) = 0.0687 mm²,
        // and nothing overlaps
        let r = vec![rect(0.0, 0.0, 10.0, 0.8)];
        let b = |y: f64| Bead {
            pts: vec![DVec2::new(0.2, y), DVec2::new(9.8, y)],
            feet: vec![0.4, 0.4],
        };
        let f = fit(&r, &[b(0.2), b(0.6)], 0.2, 1.0);
        assert!((f.region - 8.0).abs() < 1e-6);
        assert!(f.overfill < 2e-3, "{f:?}");
        assert!((f.voids - 0.0687).abs() < 2e-3, "{f:?}");
        assert!(f.outside < 2e-3, "{f:?}");
        // 2 × 9.6 × 0.4 × 0.2 = 1.536 mm³ against 8 × 0.2 = 1.6
        assert!((f.deposited - 1.536).abs() < 1e-9);
        // a third bead on top of the first: it all counts as over-fill
        let g = fit(&r, &[b(0.2), b(0.6), b(0.2)], 0.2, 1.0);
        assert!(
            (g.overfill - (9.6 * 0.4 + std::f64::consts::PI * 0.04)).abs() < 0.01,
            "{g:?}"
        );
    }

    #[test]
    fn a_tapering_bead_fills_a_wedge() {
        // a trapezoid 10 mm long, 0.2 mm wide at x = 0 and 1.0 at x = 10,
        // filled by one bead along its axis from 0.2 to 1.0 wide: no void
        // and no over-fill; outside are the round ends, π·(0.1² + 0.5²)/2 =
        // 0.408 mm², and the 0.6 % the end circles' polygons add
        let poly = Polygon {
            outer: ring_from_mm(&[
                DVec2::new(0.0, -0.1),
                DVec2::new(10.0, -0.5),
                DVec2::new(10.0, 0.5),
                DVec2::new(0.0, 0.1),
            ]),
            holes: Vec::new(),
        };
        let n = 50;
        let pts: Vec<DVec2> = (0..=n)
            .map(|k| DVec2::new(10.0 * k as f64 / n as f64, 0.0))
            .collect();
        let feet: Vec<f64> = pts.iter().map(|p| 0.2 + 0.08 * p.x).collect();
        let f = fit(&[poly], &[Bead { pts, feet }], 0.2, 1.0);
        assert!(f.void_ratio() < 0.01, "{f:?}");
        assert!((f.outside - 0.408).abs() < 0.06, "{f:?}");
        assert!(f.overfill < 1e-3, "{f:?}");
    }
}
