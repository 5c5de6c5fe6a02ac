//! Painting: each shape of a motif becomes printable area, a band of the
//! stroke width along its outline or its filled inside, with fillets cut
//! first; the areas are unioned into the motif region in integer µm.

pub mod mend;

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
    /// How `[paint] round` mended the union (empty when it is off).
    pub mended: Vec<mend::Step>,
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

/// Above this many shapes the union is taken pairwise, see
/// [`motif_region`].
const TREE_UNION_SHAPES: usize = 64;

/// The most work the motif's union may take, in [`clip::sweep_cost`]'s
/// edge steps: about half a minute of clipper's time. A union of
/// 500 turned copies of a stroked circle takes some 130 million in all.
pub const MAX_UNION_WORK: u64 = 400_000_000;

/// A motif whose union would take more than [`MAX_UNION_WORK`].
#[derive(Clone, Debug, PartialEq)]
pub struct TooMuchWork {
    pub shapes: usize,
    pub vertices: usize,
    /// The estimated work, edge steps.
    pub work: u64,
}

/// The union of every shape's painted area. Many shapes are unioned in a
/// balanced tree: each shape's own area first, then neighbours in the
/// stack's order (the copies of a repeat lie side by side) two by two, in
/// parallel. One sweep over every ring at once would hold all of them in
/// its active edge list: 500 near-coincident rings (a repeat with a small
/// turn) took three times as long as the tree. Each sweep's work is
/// estimated before it runs, and a motif whose union would take more than
/// [`MAX_UNION_WORK`] is refused rather than left to run for minutes.
pub fn motif_region(m: &Motif, tol: f64) -> Result<MotifRegion, TooMuchWork> {
    use rayon::prelude::*;
    let mut work = 0u64;
    let mut check = |rings: &[&Ring]| {
        // a sweep holds at most every edge at each scan line: where that
        // bound is within the budget, the estimate is not needed
        let vertices: usize = rings.iter().map(|r| r.len()).sum();
        let bound = (vertices as u64).saturating_mul(vertices as u64);
        let cost = if work.saturating_add(bound) <= MAX_UNION_WORK {
            bound
        } else {
            clip::sweep_cost(rings)
        };
        work = work.saturating_add(cost);
        if work > MAX_UNION_WORK {
            Err(TooMuchWork {
                shapes: m.shapes.len(),
                vertices,
                work,
            })
        } else {
            Ok(())
        }
    };
    let polygons = if m.shapes.len() <= TREE_UNION_SHAPES {
        let rings: Vec<Ring> = m.shapes.iter().flat_map(|s| shape_rings(s, tol)).collect();
        check(&rings.iter().collect::<Vec<_>>())?;
        clip::union_rings(&rings)
    } else {
        let mut level: Vec<Vec<Polygon>> = m
            .shapes
            .par_iter()
            .map(|s| clip::union_rings(&shape_rings(s, tol)))
            .collect();
        while level.len() > 1 {
            check(
                &level
                    .iter()
                    .flatten()
                    .flat_map(|p| p.rings())
                    .collect::<Vec<_>>(),
            )?;
            level = level
                .par_chunks(2)
                .map(|pair| match pair {
                    [a, b] => clip::union_polygons(&[a.as_slice(), b.as_slice()].concat()),
                    [a] => a.clone(),
                    _ => Vec::new(),
                })
                .collect();
        }
        level.pop().unwrap_or_default()
    };
    let bbox = polygons_bbox(&polygons);
    Ok(MotifRegion {
        polygons,
        bbox,
        mended: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::clip::Join;
    use crate::grammar::rules::testutil::square_at;

    #[test]
    fn many_shapes_union_in_a_tree_to_what_one_sweep_gives() {
        // 150 stroked squares in overlapping rows: the tree's region is
        // the single sweep's, polygon for polygon
        let shapes: Vec<Shape> = (0..150)
            .map(|k| square_at([(k % 30) as f64 * 3.0, (k / 30) as f64 * 7.0], "a"))
            .collect();
        assert!(shapes.len() > TREE_UNION_SHAPES);
        let m = Motif { shapes };
        let tree = motif_region(&m, 0.01).unwrap();
        let rings: Vec<Ring> = m.shapes.iter().flat_map(|s| shape_rings(s, 0.01)).collect();
        let flat = clip::union_rings(&rings);
        let area = |p: &[Polygon]| p.iter().map(Polygon::area_mm2).sum::<f64>();
        assert_eq!(tree.polygons.len(), flat.len());
        assert!((area(&tree.polygons) - area(&flat)).abs() < 1e-6 * area(&flat));
        let holes = |p: &[Polygon]| p.iter().map(|q| q.holes.len()).sum::<usize>();
        assert_eq!(holes(&tree.polygons), holes(&flat));
        assert!(holes(&flat) > 10, "{} holes", holes(&flat));
    }

    #[test]
    fn filled_and_stroked_squares() {
        let mut s = square_at([0.0, 0.0], "a");
        s.paint.mode = PaintMode::Fill;
        let r = motif_region(
            &Motif {
                shapes: vec![s.clone()],
            },
            0.01,
        )
        .unwrap();
        assert!((r.polygons.iter().map(Polygon::area_mm2).sum::<f64>() - 100.0).abs() < 1e-9);
        s.paint.mode = PaintMode::Stroke;
        s.paint.join = Join::Miter;
        s.paint.width = 2.0;
        let r = motif_region(&Motif { shapes: vec![s] }, 0.01).unwrap();
        assert!((r.polygons[0].area_mm2() - 80.0).abs() < 1e-6);
        assert!((r.bbox.size().x - 12.0).abs() < 1e-9);
    }

    #[test]
    fn overlapping_shapes_are_unioned() {
        let mut a = square_at([0.0, 0.0], "a");
        let mut b = square_at([5.0, 0.0], "a");
        a.paint.mode = PaintMode::Fill;
        b.paint.mode = PaintMode::Fill;
        let r = motif_region(&Motif { shapes: vec![a, b] }, 0.01).unwrap();
        assert_eq!(r.polygons.len(), 1);
        assert!((r.polygons[0].area_mm2() - 150.0).abs() < 1e-9);
    }
}
