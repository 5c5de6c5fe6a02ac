//! Painting: each shape of a motif becomes printable area, a band of the
//! stroke width along its outline or its filled inside, with fillets cut
//! first; the areas are unioned into the motif region in integer µm.

use crate::geom::clip;
use crate::geom::outline::signed_area;
use crate::geom::poly::{BBox, Polygon, Ring, polygons_bbox, ring_from_mm};
use crate::grammar::{Motif, Shape};
use crate::pattern::PaintMode;

/// A motif as printable area.
#[derive(Clone, Debug, PartialEq)]
pub struct MotifRegion {
    pub polygons: Vec<Polygon>,
    pub bbox: BBox,
}

/// Rings covering one shape's painted area (non-zero winding).
pub fn shape_rings(s: &Shape, tol: f64) -> Vec<Ring> {
    let mut pts = s.outline.flatten(s.fillet, tol);
    if pts.len() < 2 {
        return Vec::new();
    }
    let filled = s.paint.mode == PaintMode::Fill && s.outline.closed && pts.len() >= 3;
    if filled {
        if signed_area(&pts) < 0.0 {
            pts.reverse();
        }
        let r = ring_from_mm(&pts);
        return if r.len() >= 3 { vec![r] } else { Vec::new() };
    }
    clip::stroke(&pts, s.outline.closed, s.paint.width, s.paint.join)
}

/// The union of every shape's painted area.
pub fn motif_region(m: &Motif, tol: f64) -> MotifRegion {
    let rings: Vec<Ring> = m.shapes.iter().flat_map(|s| shape_rings(s, tol)).collect();
    let polygons = clip::union_rings(&rings);
    let bbox = polygons_bbox(&polygons);
    MotifRegion { polygons, bbox }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::clip::Join;
    use crate::grammar::rules::testutil::square_at;

    #[test]
    fn filled_and_stroked_squares() {
        let mut s = square_at([0.0, 0.0], "a");
        s.paint.mode = PaintMode::Fill;
        let r = motif_region(
            &Motif {
                shapes: vec![s.clone()],
            },
            0.01,
        );
        assert!((r.polygons.iter().map(Polygon::area_mm2).sum::<f64>() - 100.0).abs() < 1e-9);
        s.paint.mode = PaintMode::Stroke;
        s.paint.join = Join::Miter;
        s.paint.width = 2.0;
        let r = motif_region(&Motif { shapes: vec![s] }, 0.01);
        assert!((r.polygons[0].area_mm2() - 80.0).abs() < 1e-6);
        assert!((r.bbox.size().x - 12.0).abs() < 1e-9);
    }

    #[test]
    fn overlapping_shapes_are_unioned() {
        let mut a = square_at([0.0, 0.0], "a");
        let mut b = square_at([5.0, 0.0], "a");
        a.paint.mode = PaintMode::Fill;
        b.paint.mode = PaintMode::Fill;
        let r = motif_region(&Motif { shapes: vec![a, b] }, 0.01);
        assert_eq!(r.polygons.len(), 1);
        assert!((r.polygons[0].area_mm2() - 150.0).abs() < 1e-9);
    }
}
