//! Radius r: along every outline, the radius of the arc that turns as much
//! as the outline does over a window of r/2 around each vertex. Arcs,
//! fillets and flattened Béziers read as their radius; a sharp corner of
//! turn θ reads as r / 2θ.

use super::{Kind, Violation};
pub use crate::geom::measure::{RADIUS_SLACK, tight_bends};
use crate::geom::poly::Polygon;

/// Every run of every ring of one tile's polygons bending tighter than `r`.
pub fn check(region: &[Polygon], r: f64) -> Vec<Violation> {
    let mut found = Vec::new();
    for poly in region {
        for ring in poly.rings() {
            for (rr, at) in tight_bends(ring, r) {
                found.push(Violation::new(
                    Kind::Radius,
                    (rr, r, "mm"),
                    at,
                    format!("the outline bends with a radius of {rr:.3} mm"),
                    format!("fillet to {r} mm (primitive fillet, or round the crossing)"),
                ));
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::{circle, rect};

    #[test]
    fn a_square_corner_reads_as_its_window_over_its_turn() {
        // r = 1: the window is r/4 = 0.25 mm either side of the corner, and
        // the turn there is π/2, so each corner reads 0.5 / (π/2) = 0.3183 mm
        let v = check(&[rect(0.0, 0.0, 10.0, 10.0)], 1.0);
        assert_eq!(v.len(), 4);
        for x in &v {
            assert!(
                (x.measured - 1.0 / std::f64::consts::PI).abs() < 1e-6,
                "{}",
                x.measured
            );
        }
    }

    #[test]
    fn a_finely_flattened_arc_reads_as_its_radius() {
        // 1000 segments of 6 µm on a 1 mm circle: each edge's direction is
        // off by up to 10° on the µm grid; thinned first, the circle meets
        // r = 1 and one of 0.96 mm does not
        assert!(check(&[circle(1.0, 1000)], 1.0).is_empty());
        assert!(!check(&[circle(0.96, 1000)], 1.0).is_empty());
        assert!(check(&[circle(1.0, 360)], 1.0).is_empty());
    }

    #[test]
    fn a_round_outline_reads_as_its_radius_within_the_slack() {
        // a 32-gon (as a fillet is flattened at the default tolerance) of
        // radius 1.0 meets r = 1; of radius 0.96, below the 3 % slack, it
        // fires as one run all round, reading its chords' radius to 1 %
        assert!(check(&[circle(1.0, 32)], 1.0).is_empty());
        let v = check(&[circle(0.96, 32)], 1.0);
        assert_eq!(v.len(), 1, "{v:?}");
        assert!((v[0].measured - 0.96).abs() < 0.0096, "{}", v[0].measured);
    }
}
