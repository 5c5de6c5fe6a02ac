//! Lattice sites. The lattice translation of section 2.4 places tiles at
//! intervals Δx, Δy equal to the motif's bounding box plus the gap g; the
//! other kinds derive from it.

use glam::DVec2;

use crate::pattern::sections::Lattice;

/// Steps between sites: site(i, j) = i·a + j·b (+ `shift` on odd rows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spec {
    pub a: DVec2,
    pub b: DVec2,
    pub shift: DVec2,
    /// Tiles with odd i + j are turned 180° (triangular lattices).
    pub alternate_half_turn: bool,
}

impl Spec {
    /// `env` is the size of the box that holds every variant of a tile,
    /// `radius` the largest distance from the tile centre to its area,
    /// `tri_dx` the packed spacing of a triangular row.
    pub fn new(
        kind: Lattice,
        env: DVec2,
        gap: f64,
        row_offset: f64,
        radius: f64,
        tri_dx: f64,
    ) -> Spec {
        let (dx, dy) = (env.x + gap, env.y + gap);
        match kind {
            Lattice::Square => Spec {
                a: DVec2::new(dx, 0.0),
                b: DVec2::new(0.0, dy),
                shift: DVec2::ZERO,
                alternate_half_turn: false,
            },
            Lattice::Brick => Spec {
                a: DVec2::new(dx, 0.0),
                b: DVec2::new(0.0, dy),
                shift: DVec2::new(row_offset * dx, 0.0),
                alternate_half_turn: false,
            },
            Lattice::Hexagonal => {
                let d = 2.0 * radius + gap;
                Spec {
                    a: DVec2::new(d, 0.0),
                    b: DVec2::new(0.0, d * 3f64.sqrt() / 2.0),
                    shift: DVec2::new(d / 2.0, 0.0),
                    alternate_half_turn: false,
                }
            }
            Lattice::Triangular => Spec {
                a: DVec2::new(tri_dx, 0.0),
                b: DVec2::new(0.0, dy),
                shift: DVec2::ZERO,
                alternate_half_turn: true,
            },
        }
    }

    pub fn site(&self, i: i64, j: i64) -> DVec2 {
        let odd = j.rem_euclid(2) == 1;
        self.a * i as f64 + self.b * j as f64 + if odd { self.shift } else { DVec2::ZERO }
    }
}

/// Half-size of the box that holds the hull under every listed rotation
/// (radians, each with a mirror flag) and scale `smax`. `step` is the
/// largest gap between sampled angles; the bound pads for what lies between.
pub fn envelope(hull: &[DVec2], variants: &[(f64, bool)], smax: f64, step: f64) -> DVec2 {
    let r = hull.iter().map(|p| p.length()).fold(0.0, f64::max);
    let mut h = DVec2::ZERO;
    for &(ang, mirror) in variants {
        let rot = DVec2::from_angle(ang);
        for p in hull {
            let q = if mirror { DVec2::new(-p.x, p.y) } else { *p };
            h = h.max(rot.rotate(q).abs());
        }
    }
    // between two samples a point at distance r moves off the sampled
    // extent by at most r (1 - cos(step / 2))
    let pad = if step > 0.0 {
        r * (1.0 - (step * 0.5).cos())
    } else {
        0.0
    };
    (h + DVec2::splat(pad)) * smax
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::outline::convex_hull;

    #[test]
    fn square_lattice_is_bbox_plus_gap() {
        let s = Spec::new(Lattice::Square, DVec2::new(10.0, 6.0), 2.0, 0.5, 0.0, 0.0);
        assert_eq!(s.site(2, 3), DVec2::new(24.0, 24.0));
        let b = Spec::new(Lattice::Brick, DVec2::new(10.0, 6.0), 2.0, 0.5, 0.0, 0.0);
        assert_eq!(b.site(0, 1), DVec2::new(6.0, 8.0));
        assert_eq!(b.site(0, 2), DVec2::new(0.0, 16.0));
        let h = Spec::new(Lattice::Hexagonal, DVec2::ZERO, 1.0, 0.5, 4.5, 0.0);
        // every neighbour is 2R + g away
        for (i, j) in [(1, 0), (0, 1), (-1, 1)] {
            assert!(
                (h.site(i, j).distance(h.site(0, 0)) - 10.0).abs() < 1e-9
                    || (h.site(i, j).distance(h.site(1, 0)) - 10.0).abs() < 1e-9
            );
        }
        assert!((h.site(0, 1).length() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn hull_and_envelope_of_a_square() {
        let sq = vec![
            DVec2::new(-1.0, -1.0),
            DVec2::new(1.0, -1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(-1.0, 1.0),
            DVec2::ZERO,
        ];
        let h = convex_hull(sq);
        assert_eq!(h.len(), 4);
        assert_eq!(envelope(&h, &[(0.0, false)], 1.0, 0.0), DVec2::ONE);
        let e = envelope(&h, &[(std::f64::consts::FRAC_PI_4, false)], 2.0, 0.0);
        assert!((e.x - 2.0 * 2f64.sqrt()).abs() < 1e-12);
    }
}
