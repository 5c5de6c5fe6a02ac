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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::rect;

    #[test]
    fn an_island_under_the_area_fires_and_one_at_it_does_not() {
        let v = check(&[rect(0.0, 0.0, 1.0, 3.9), rect(5.0, 0.0, 2.0, 2.0)], 4.0);
        assert_eq!(v.len(), 1);
        assert!((v[0].measured - 3.9).abs() < 1e-9);
        assert!((v[0].at[0] - 0.5).abs() < 1e-9 && (v[0].at[1] - 1.95).abs() < 1e-9);
    }
}
