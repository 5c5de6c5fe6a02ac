//! The tiles as objects a host may skip (Klipper's `EXCLUDE_OBJECT`):
//! each tile's covering outline, and which object each path of a layer
//! belongs to.

use glam::DVec2;

use super::super::toolpath::Path;
use crate::geom::grid::{Cells, cell_of};
use crate::geom::poly::Polygon;

/// A tile to label: the group it is named in (its garment piece's
/// name, cleaned, where a print holds several; else empty) and its
/// polygons.
pub type Labelled<'a> = (&'a str, &'a [Polygon]);

/// A labelled object: a tile, its paths marked in every layer.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// `tile_1`, `tile_2` … in the layout's order; in a group,
    /// `skirt_front_tile_1` …, counted within it.
    pub name: String,
    /// The centre of its outline, in model coordinates, mm.
    pub centre: DVec2,
    /// A convex polygon of at most 16 sides that covers the tile (see
    /// `covering`), counter-clockwise, in model coordinates, mm.
    pub outline: Vec<DVec2>,
}

/// How far, mm, a path may stray outside a tile's hull and still be the
/// tile's: a bead's half-width and the walls' rounding.
pub(super) const LABEL_SLACK: f64 = 0.5;

/// The objects of `tiles` (each a tile's polygons, model coordinates).
pub fn objects(tiles: &[Labelled]) -> Vec<Object> {
    let mut counts: std::collections::HashMap<&str, usize> = Default::default();
    tiles
        .iter()
        .filter_map(|(group, t)| {
            let pts: Vec<DVec2> = t
                .iter()
                .flat_map(|p| p.outer.iter().map(|q| q.to_mm()))
                .collect();
            let hull = crate::geom::outline::convex_hull(pts);
            (hull.len() >= 3).then(|| (*group, covering(&hull)))
        })
        .map(|(group, outline)| {
            let b = crate::geom::poly::BBox::from_points(outline.iter());
            let n = counts.entry(group).or_insert(0);
            *n += 1;
            Object {
                name: if group.is_empty() {
                    format!("tile_{n}")
                } else {
                    format!("{group}_tile_{n}")
                },
                centre: b.center(),
                outline,
            }
        })
        .collect()
}

/// Sides of an object's outline.
pub(super) const OUTLINE_SIDES: usize = 16;

/// A polygon of at most [`OUTLINE_SIDES`] sides around a convex hull
/// (which may have hundreds where a tile is rounded): the hull's extent
/// along each of the sides' outward normals, every 360/16 degrees, so
/// the polygon covers the hull and stands off it by little. Sides that
/// touch the hull at one point only are kept; the polygon is convex and
/// counter-clockwise.
pub(super) fn covering(hull: &[DVec2]) -> Vec<DVec2> {
    let normals: Vec<DVec2> = (0..OUTLINE_SIDES)
        .map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / OUTLINE_SIDES as f64))
        .collect();
    let reach: Vec<f64> = normals
        .iter()
        .map(|n| {
            hull.iter()
                .map(|q| q.dot(*n))
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    // each corner where the lines of two neighbouring sides cross
    let mut out: Vec<DVec2> = (0..OUTLINE_SIDES)
        .map(|k| {
            let j = (k + 1) % OUTLINE_SIDES;
            let (a, b) = (normals[k], normals[j]);
            let det = a.perp_dot(b);
            DVec2::new(
                (reach[k] * b.y - reach[j] * a.y) / det,
                (a.x * reach[j] - b.x * reach[k]) / det,
            )
        })
        .collect();
    out.dedup_by(|a, b| a.distance(*b) < crate::geom::tol::SAME_MM);
    out
}

/// Distance from `q` to a convex counter-clockwise ring: 0 inside.
pub(super) fn hull_distance(hull: &[DVec2], q: DVec2) -> f64 {
    let n = hull.len();
    let mut inside = true;
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        if (b - a).perp_dot(q - a) < 0.0 {
            inside = false;
        }
        best = best.min(crate::geom::outline::segment_distance(q, a, b));
    }
    if inside { 0.0 } else { best }
}

/// Which object each path of a layer belongs to. A part of the layer's
/// region is an object's when the object's outline, grown by
/// [`LABEL_SLACK`], holds all of its outline; a path is its part's. A
/// part across tiles (a base plate, tiles that touch) is no object's, so
/// none of its paths is skipped with a tile.
#[cfg(test)]
pub(super) fn label(paths: &[Path], objects: &[Object], region: &[Polygon]) -> Vec<Option<u32>> {
    let owner = part_objects(objects, region);
    Parts::new(region)
        .islands(paths, region)
        .into_iter()
        .map(|j| j.and_then(|j| owner[j]))
        .collect()
}

/// The object each part of the layer's region belongs to (see
/// [`label`]); none when there are no objects.
pub(super) fn part_objects(objects: &[Object], region: &[Polygon]) -> Vec<Option<u32>> {
    use crate::geom::poly::BBox;
    if objects.is_empty() {
        return vec![None; region.len()];
    }
    let grow = |b: BBox| BBox {
        min: b.min - DVec2::splat(LABEL_SLACK),
        max: b.max + DVec2::splat(LABEL_SLACK),
    };
    let object_boxes: Vec<BBox> = objects
        .iter()
        .map(|o| grow(BBox::from_points(o.outline.iter())))
        .collect();
    region
        .iter()
        .map(|part| {
            let pb = part.bbox();
            let k = object_boxes.iter().enumerate().position(|(k, ob)| {
                ob.contains_box(&pb)
                    && part
                        .outer
                        .iter()
                        .all(|q| hull_distance(&objects[k].outline, q.to_mm()) <= LABEL_SLACK)
            })?;
            Some(k as u32)
        })
        .collect()
}

/// A layer's region made ready to place paths in its parts: each part's
/// bounds on a grid, and its edges in bands ([`Located`]). It is made
/// once for a run of layers that share their region, and given the
/// region again to place paths ([`Parts::islands`]).
///
/// [`Located`]: crate::geom::poly::Located
pub(crate) struct Parts {
    boxes: Vec<crate::geom::poly::BBox>,
    /// The grid's cell, mm: the largest part's size.
    cell: f64,
    grid: Cells<usize>,
    located: Vec<crate::geom::poly::Located>,
}

impl Parts {
    pub(crate) fn new(region: &[Polygon]) -> Parts {
        let boxes: Vec<crate::geom::poly::BBox> = region.iter().map(Polygon::bbox).collect();
        let cell = boxes
            .iter()
            .map(|b| b.size().max_element())
            .fold(1.0, f64::max);
        let key = |v: f64| cell_of(v, cell);
        let mut entries = Vec::new();
        for (j, b) in boxes.iter().enumerate() {
            for x in key(b.min.x)..=key(b.max.x) {
                for y in key(b.min.y)..=key(b.max.y) {
                    entries.push(((x, y), j));
                }
            }
        }
        // (a layer of a garment panel places 10⁵ paths against parts of
        // 10⁴ edges each: each part's edges in bands, made once)
        Parts {
            grid: Cells::new(&entries),
            located: region.iter().map(crate::geom::poly::Located::new).collect(),
            boxes,
            cell,
        }
    }

    /// The part of `region` (the one these were made of) each path lies
    /// in, its island, by its first point: none for a path whose first
    /// point no part holds.
    pub(crate) fn islands(&self, paths: &[Path], region: &[Polygon]) -> Vec<Option<usize>> {
        use rayon::prelude::*;
        let key = |v: f64| cell_of(v, self.cell);
        // (in parallel: a garment panel's batch is a layer, its 10⁵
        // paths each looked up alone)
        paths
            .par_iter()
            .with_min_len(256)
            .map(|p| {
                let first = *p.pts.first()?;
                let q = crate::units::IPoint::from_mm(first);
                self.grid
                    .get(key(first.x), key(first.y))
                    .iter()
                    .copied()
                    .find(|&j| {
                        let b = &self.boxes[j];
                        first.cmpge(b.min).all()
                            && first.cmple(b.max).all()
                            && self.located[j].contains(&region[j], q)
                    })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;
    use crate::slice::toolpath::Role;

    fn square(x: f64, y: f64, s: f64) -> Polygon {
        crate::geom::poly::rect_mm(x, y, s, s)
    }

    /// A part is a tile's only inside the tile's outline, not anywhere in
    /// its bounds: the right triangle (0, 0), (10, 0), (0, 10) holds a
    /// square at (1, 1) but not one at (7, 7), which its bounds do hold.
    /// A path goes with the part it starts in.
    #[test]
    fn a_part_in_a_tile_s_bounds_but_off_its_outline_is_no_tile_s() {
        let tri = objects(&[(
            "",
            &[Polygon {
                outer: ring_from_mm(&[
                    DVec2::new(0.0, 0.0),
                    DVec2::new(10.0, 0.0),
                    DVec2::new(0.0, 10.0),
                ]),
                holes: Vec::new(),
            }],
        )]);
        assert_eq!(tri.len(), 1);
        // the 16-sided outline stands off the triangle by little: its
        // hypotenuse side is the triangle's own (a side every 22.5°)
        assert!(hull_distance(&tri[0].outline, DVec2::new(5.2, 5.2)) > 0.2);
        let region = [square(1.0, 1.0, 1.0), square(7.0, 7.0, 1.0)];
        let paths = [
            Path::uniform(
                Role::OuterWall,
                vec![DVec2::new(1.5, 1.5), DVec2::new(1.6, 1.5)],
                0.4,
                false,
            ),
            Path::uniform(
                Role::OuterWall,
                vec![DVec2::new(7.5, 7.5), DVec2::new(7.6, 7.5)],
                0.4,
                false,
            ),
        ];
        assert_eq!(label(&paths, &tri, &region), [Some(0), None]);
    }
}
