//! Islands: pieces smaller than the minimum island area do not anchor in
//! the fabric.

use super::{Kind, Violation};
use crate::geom::poly::Polygon;

/// The pieces of one tile smaller than `amin` mm².
pub fn check(region: &[Polygon], amin: f64) -> Vec<Violation> {
    region
        .iter()
        .filter(|poly| poly.area_mm2() < amin)
        .map(|poly| {
            let a = poly.area_mm2();
            Violation::new(
                Kind::Island,
                (a, amin, "mm²"),
                crate::geom::triangulate::centroid(poly),
                format!("an island of {a:.3} mm² is too small to anchor in the fabric"),
                format!("join it to its neighbours or grow it to {amin} mm²"),
            )
        })
        .collect()
}
