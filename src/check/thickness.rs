//! Thickness t: the parts of the printed area that a disc of diameter t
//! cannot reach, found by a morphological opening (erode by t/2, grow
//! back, take what is missing) with clipper2 offsets.

use super::{Kind, Violation};
pub use crate::geom::measure::narrow_parts;
use crate::geom::poly::Polygon;

/// The thin parts of one tile's polygons, each with its fix: the stroke
/// width when the narrowest stroke (`stroke`) is under the limit.
pub fn check(region: &[Polygon], t: f64, stroke: Option<f64>) -> Vec<Violation> {
    narrow_parts(region, t)
        .into_iter()
        .map(|(w, at)| {
            let fix = match stroke {
                Some(sw) if sw < t => format!("stroke width to {t} mm (now {sw} mm)"),
                _ => format!("widen this part to {t} mm, or scale the motif up"),
            };
            Violation::new(
                Kind::Thickness,
                (w, t, "mm"),
                at,
                format!("a part thinner than {t} mm (at most {w:.3} mm across)"),
                fix,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::rect;

    #[test]
    fn a_strip_under_the_limit_is_thin_and_one_at_it_is_not() {
        // a 1.95 × 20 mm strip against t = 2: the bisection on the erosion
        // depth stops within (t/2)/256 ≈ 0.004 mm below half the width, so
        // the width reads 1.95 - 0.008 to 1.95
        let v = check(&[rect(0.0, 0.0, 1.95, 20.0)], 2.0, None);
        assert_eq!(v.len(), 1, "{v:?}");
        assert!(
            v[0].measured <= 1.95 && v[0].measured > 1.94,
            "{}",
            v[0].measured
        );
        assert!((v[0].at[0] - 0.975).abs() < 0.05, "{:?}", v[0].at);
        assert!(v[0].fix.starts_with("widen this part"));
        // exactly at the limit: a disc of 2 mm fits everywhere
        assert!(check(&[rect(0.0, 0.0, 2.0, 20.0)], 2.0, None).is_empty());
    }

    #[test]
    fn the_fix_names_a_stroke_narrower_than_the_limit() {
        let v = check(&[rect(0.0, 0.0, 1.5, 20.0)], 2.0, Some(1.5));
        assert_eq!(v[0].fix, "stroke width to 2 mm (now 1.5 mm)");
        // a stroke at the limit is not the cause
        let v = check(&[rect(0.0, 0.0, 1.5, 20.0)], 2.0, Some(2.0));
        assert!(v[0].fix.starts_with("widen this part"));
    }
}
