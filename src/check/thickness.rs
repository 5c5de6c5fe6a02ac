//! Thickness t: the parts of the printed area that a disc of diameter t
//! cannot reach, found by a morphological opening (erode by t/2, grow
//! back, take what is missing) with clipper2 offsets.

use glam::DVec2;

use super::{Kind, Violation, area, centroid};
use crate::geom::clip;
use crate::geom::poly::{BBox, Polygon};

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

/// Residue thinner than this (mm) is offset rounding, not geometry.
const SLIVER: f64 = 0.002;

/// The parts of `region` narrower than `limit`, each with its measured
/// width and a point in it.
pub fn narrow_parts(region: &[Polygon], limit: f64) -> Vec<(f64, DVec2)> {
    // a hair under half the limit, so a feature exactly `limit` wide passes
    let r = limit * 0.5 * (1.0 - 1e-3);
    let eroded = clip::offset_polygons(region, -r);
    let opened = clip::offset_polygons(&eroded, r);
    // offsets move straight edges by rounding (a micrometre or so): an
    // opening of the residue by 2 µm drops those slivers
    let residue = clip::difference(region, &opened);
    let residue = clip::offset_polygons(&clip::offset_polygons(&residue, -SLIVER), SLIVER);
    let mut out = Vec::new();
    for piece in residue {
        let b = piece.bbox();
        if b.size().length() < limit || piece.area_mm2() < 1e-4 {
            // the tip of an ordinary corner
            continue;
        }
        // the region around the piece, for cheap erosions
        let near = BBox {
            min: b.min - DVec2::splat(limit),
            max: b.max + DVec2::splat(limit),
        };
        let window = Polygon {
            outer: crate::geom::poly::ring_from_mm(&near.corners()),
            holes: Vec::new(),
        };
        let nearby: Vec<Polygon> = region
            .iter()
            .filter(|q| q.bbox().overlaps(&near))
            .cloned()
            .collect();
        let local = clip::intersect(&nearby, std::slice::from_ref(&window));
        let piece = [piece];
        let (mut lo, mut hi) = (0.0, r);
        let mut at = centroid(&piece);
        // to r / 256, a few micrometres
        for _ in 0..8 {
            let mid = 0.5 * (lo + hi);
            let core = clip::intersect(&clip::offset_polygons(&local, -mid), &piece);
            if area(&core) > 1e-6 {
                lo = mid;
                at = centroid(&core);
            } else {
                hi = mid;
            }
        }
        out.push((2.0 * lo, at));
    }
    out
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
