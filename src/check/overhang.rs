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
