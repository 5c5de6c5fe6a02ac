//! Polygons that are one another turned, or mirrored and turned: the
//! copies a symmetry of a tiling makes (a p4 turns its motif by quarter
//! turns, a p6m turns and mirrors it twelve ways), found to within a few
//! micrometres so that work done on one serves for the others.

use glam::DVec2;

use super::measure::centroid;
use super::poly::{Polygon, Ring, same_within};
use crate::units::IPoint;

/// A rigid motion of the plane: `from` taken to `to`, first mirrored in
/// the horizontal line through `from` when `mirror`, then turned by
/// `turn` (cos, sin) about it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    pub from: DVec2,
    pub to: DVec2,
    pub turn: DVec2,
    pub mirror: bool,
}

impl Motion {
    /// Where the motion takes `q`, mm.
    pub fn apply(&self, q: DVec2) -> DVec2 {
        let mut d = q - self.from;
        if self.mirror {
            d.y = -d.y;
        }
        self.to + self.turn.rotate(d)
    }

    /// A ring moved, to the micrometre; a mirrored one is walked the
    /// other way, so that outers stay counter-clockwise and holes
    /// clockwise.
    pub fn ring(&self, r: &Ring) -> Ring {
        let mut out: Ring = r
            .iter()
            .map(|p| IPoint::from_mm(self.apply(p.to_mm())))
            .collect();
        if self.mirror {
            out.reverse();
        }
        out
    }

    pub fn polygon(&self, p: &Polygon) -> Polygon {
        Polygon {
            outer: self.ring(&p.outer),
            holes: p.holes.iter().map(|h| self.ring(h)).collect(),
        }
    }
}

/// What is compared before two polygons are: what no motion changes.
#[derive(Clone, Debug)]
pub struct Shape {
    pub centroid: DVec2,
    area: f64,
    perimeter: f64,
    holes: usize,
    /// The outer vertex farthest from the centroid, and how far, mm.
    far: DVec2,
    radius: f64,
}

impl Shape {
    pub fn of(p: &Polygon) -> Shape {
        let c = centroid(std::slice::from_ref(p));
        let (far, radius) = p
            .outer
            .iter()
            .map(|q| {
                let q = q.to_mm();
                (q, q.distance(c))
            })
            .fold((c, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        Shape {
            centroid: c,
            area: p.area_mm2(),
            perimeter: p.perimeter_mm(),
            holes: p.holes.len(),
            far,
            radius,
        }
    }
}

/// The motion that takes `q` (of shape `qs`) onto `p` (of shape `ps`)
/// within `eps` µm, turned or mirrored and turned, if there is one.
pub fn motion_onto(q: &Polygon, qs: &Shape, p: &Polygon, ps: &Shape, eps: i64) -> Option<Motion> {
    motions_onto(q, qs, p, ps, eps).next()
}

/// Every motion that takes `q` onto `p` within `eps` µm, turns before
/// mirrors (a symmetric shape has several: a square eight). The turns
/// tried are those that take `q`'s farthest vertex onto one of `p`'s as
/// far from its centroid.
pub fn motions_onto<'a>(
    q: &'a Polygon,
    qs: &'a Shape,
    p: &'a Polygon,
    ps: &'a Shape,
    eps: i64,
) -> impl Iterator<Item = Motion> + 'a {
    let tol = eps as f64 / crate::units::UM_PER_MM;
    let alike = qs.holes == ps.holes
        && (qs.radius - ps.radius).abs() <= 2.0 * tol
        && (qs.perimeter - ps.perimeter).abs() <= 2.0 * tol * p.vertex_count() as f64
        && (qs.area - ps.area).abs() <= 2.0 * tol * ps.perimeter;
    let arm = qs.far - qs.centroid;
    [false, true]
        .into_iter()
        .filter(move |_| alike)
        .flat_map(move |mirror| {
            let arm = if mirror {
                DVec2::new(arm.x, -arm.y)
            } else {
                arm
            };
            p.outer.iter().filter_map(move |v| {
                let to = v.to_mm() - ps.centroid;
                if (to.length() - qs.radius).abs() > 2.0 * tol {
                    return None;
                }
                let m = Motion {
                    from: qs.centroid,
                    to: ps.centroid,
                    turn: DVec2::from_angle(to.to_angle() - arm.to_angle()),
                    mirror,
                };
                same_within(&m.polygon(q), p, eps).then_some(m)
            })
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;

    /// An L of two bars, with a square hole in its foot, moved by `m`.
    fn ell(m: &Motion) -> Polygon {
        let pts = [
            (0.0, 0.0),
            (6.0, 0.0),
            (6.0, 2.0),
            (2.0, 2.0),
            (2.0, 9.0),
            (0.0, 9.0),
        ];
        let hole = [(3.0, 0.5), (3.0, 1.5), (4.0, 1.5), (4.0, 0.5)];
        let ring = |v: &[(f64, f64)]| {
            let r: Vec<DVec2> = v.iter().map(|&(x, y)| m.apply(DVec2::new(x, y))).collect();
            let mut r = ring_from_mm(&r);
            if m.mirror {
                r.reverse();
            }
            r
        };
        Polygon {
            outer: ring(&pts),
            holes: vec![ring(&hole)],
        }
    }

    #[test]
    fn a_turned_or_mirrored_copy_is_found_and_its_motion_takes_the_first_onto_it() {
        let still = Motion {
            from: DVec2::ZERO,
            to: DVec2::ZERO,
            turn: DVec2::X,
            mirror: false,
        };
        let q = ell(&still);
        let qs = Shape::of(&q);
        for (deg, mirror) in [(90.0, false), (37.0, false), (0.0, true), (200.0, true)] {
            let m = Motion {
                from: DVec2::new(1.0, 2.0),
                to: DVec2::new(40.0, -7.0),
                turn: DVec2::from_angle(f64::to_radians(deg)),
                mirror,
            };
            let p = ell(&m);
            let ps = Shape::of(&p);
            let found = motion_onto(&q, &qs, &p, &ps, 5).expect("a copy");
            assert_eq!(found.mirror, mirror, "{deg}° {mirror}");
            for k in [
                DVec2::new(6.0, 0.0),
                DVec2::new(0.0, 9.0),
                DVec2::new(3.5, 1.0),
            ] {
                assert!(
                    found.apply(k).distance(m.apply(k)) < 0.002,
                    "{deg}° {mirror}"
                );
            }
            // the hole stays a hole, clockwise
            assert!(crate::geom::poly::ring_area2(&found.polygon(&q).holes[0]) < 0);
        }
        // another shape is not a copy: the L with a longer foot
        let mut longer = q.clone();
        for v in &mut longer.outer {
            if v.x > 5000 {
                v.x += 500;
            }
        }
        assert!(motion_onto(&q, &qs, &longer, &Shape::of(&longer), 5).is_none());
    }
}
