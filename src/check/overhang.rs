//! Overhang: a loft that widens upwards (top_scale > 1) leans out by more
//! than the material allows.

use super::{Kind, Violation};
use crate::design::Built;
use crate::pattern::Pattern;
use crate::pattern::sections::ReliefKind;

/// Every piece of a widening loft that leans out more than `max` degrees
/// at its farthest vertex from its centroid.
pub fn check(p: &Pattern, b: &Built, max: f64) -> Vec<Violation> {
    let mut found = Vec::new();
    let Some(s) = p
        .relief
        .top_scale
        .filter(|s| p.relief.kind == ReliefKind::Loft && *s > 1.0)
    else {
        return found;
    };
    for (i, t) in b.layout.tiles.iter().enumerate() {
        let h = t.height.unwrap_or(p.relief.height);
        for poly in &t.polygons {
            let c = crate::geom::triangulate::centroid(poly);
            let (reach, at) = poly
                .outer
                .iter()
                .map(|q| q.to_mm())
                .map(|q| (q.distance(c), q))
                .fold((0.0, c), |a, x| if x.0 > a.0 { x } else { a });
            let angle = ((s - 1.0) * reach / h).atan().to_degrees();
            if angle > max {
                let smax = 1.0 + h * max.to_radians().tan() / reach;
                found.push(Violation::new(
                    Kind::Overhang,
                    (angle, max, "°"),
                    at,
                    format!("tile {i} leans out {angle:.1}° from vertical"),
                    format!("top_scale to {smax:.2} or less"),
                ));
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::square_design;

    #[test]
    fn a_widening_loft_fires_past_the_limit() {
        // a 10 mm square 2 mm high: its corners lie 5√2 = 7.071 mm from
        // the centroid, so a top scale s leans out atan((s - 1)·7.071 / 2);
        // 45° is reached at s = 1 + 2/7.071 = 1.2828
        let (p, b) = square_design(10.0, "kind = \"loft\"\nheight = 2.0\ntop_scale = 1.25");
        assert!(check(&p, &b, 45.0).is_empty(), "1.25 leans 41.5°");
        let (p, b) = square_design(10.0, "kind = \"loft\"\nheight = 2.0\ntop_scale = 1.3");
        let v = check(&p, &b, 45.0);
        assert_eq!(v.len(), 1);
        let want = (0.3f64 * 50f64.sqrt() / 2.0).atan().to_degrees();
        assert!(
            (v[0].measured - want).abs() < 1e-3,
            "{} against {want}",
            v[0].measured
        );
        assert_eq!(v[0].fix, "top_scale to 1.28 or less");
        // a narrowing loft never overhangs
        let (p, b) = square_design(10.0, "kind = \"loft\"\nheight = 2.0\ntop_scale = 0.5");
        assert!(check(&p, &b, 0.0).is_empty());
    }
}
