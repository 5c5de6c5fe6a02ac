//! Bed: the relief's footprint against the printer's bed, by the slicer's
//! own test (centred on the bed, not turned).

use glam::DVec2;

use super::{Kind, Limits, Violation};
use crate::geom::poly::{BBox, Polygon};
use crate::mesh::Mesh;
use crate::pattern::Pattern;
use crate::pattern::sections::BaseMode;

/// The footprint: the mesh's, or the layout's bounds and the base's margin.
pub fn check(
    p: &Pattern,
    region: &[Polygon],
    mesh: Option<&Mesh>,
    limits: &Limits,
) -> Option<Violation> {
    let (lo, hi) = match mesh {
        Some(m) if !m.vertices.is_empty() => {
            let (a, b) = m.bbox();
            (a.truncate(), b.truncate())
        }
        _ => {
            let bb = region.iter().fold(BBox::EMPTY, |a, q| a.union(&q.bbox()));
            let margin = if p.relief.base == BaseMode::None {
                0.0
            } else {
                crate::relief::BASE_MARGIN
            };
            (bb.min - DVec2::splat(margin), bb.max + DVec2::splat(margin))
        }
    };
    let size = hi - lo;
    let bed = DVec2::from(limits.bed);
    if crate::profile::fits_bed(limits.bed, size) {
        return None;
    }
    let over = (size.x - bed.x).max(size.y - bed.y);
    Some(Violation::new(
        Kind::Bed,
        (size.x.max(size.y), bed.x.max(bed.y), "mm"),
        (lo + hi) * 0.5,
        format!(
            "the print is {:.1} × {:.1} mm, larger than the {:.0} × {:.0} mm bed of {}",
            size.x, size.y, bed.x, bed.y, limits.printer
        ),
        if size.x <= bed.y && size.y <= bed.x {
            "turned 90° it would fit: swap the fabric's width and height, or a larger printer"
                .to_string()
        } else {
            format!("a smaller fabric (by {over:.1} mm) or a larger printer")
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::{rect, square_design};

    fn limits(bed: [f64; 2]) -> Limits {
        Limits {
            min_thickness: 2.0,
            min_gap: 1.0,
            min_radius: 1.0,
            min_island_area: 4.0,
            printer: "test".into(),
            bed,
            material: "pla".into(),
            max_overhang: 45.0,
            layer_height: 0.2,
            max_stiffness: None,
        }
    }

    #[test]
    fn the_footprint_against_a_non_square_bed() {
        let (p, _) = square_design(10.0, "height = 1.0");
        // no base: the footprint is the region's bounds, 200 × 100 mm
        let region = [rect(0.0, 0.0, 200.0, 100.0)];
        assert!(check(&p, &region, None, &limits([200.0, 100.0])).is_none());
        let v = check(&p, &region, None, &limits([100.0, 200.0])).unwrap();
        assert!(v.fix.starts_with("turned 90° it would fit"), "{}", v.fix);
        assert_eq!((v.measured, v.limit), (200.0, 200.0));
        let v = check(&p, &region, None, &limits([150.0, 90.0])).unwrap();
        assert_eq!(v.fix, "a smaller fabric (by 50.0 mm) or a larger printer");
        // a base plate runs BASE_MARGIN past the fabric on every side
        let (p, _) = square_design(10.0, "height = 1.0\nbase = \"region\"");
        assert!(check(&p, &region, None, &limits([200.0, 100.0])).is_some());
        let m = crate::relief::BASE_MARGIN * 2.0;
        assert!(check(&p, &region, None, &limits([200.0 + m, 100.0 + m])).is_none());
    }
}
