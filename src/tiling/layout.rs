//! What a layout is made of besides its tiles: the overall region, the
//! cells drawn under the tiles, the pieces' groups, and how a layout is
//! put together.

use glam::DVec2;

use super::place::any_touch;
use super::{Cell, Layout, Tile, grown, placing, symmetry};
use crate::geom::clip;
use crate::geom::poly::{BBox, Polygon};
use crate::paint::MotifRegion;
use crate::pattern::rule::Region;
use crate::pattern::sections::TileLabel;
use crate::units::IPoint;

impl Layout {
    /// The overall region: polygons with holes that do not overlap.
    pub fn polygons(&self) -> Box<dyn Iterator<Item = &Polygon> + '_> {
        match &self.merged {
            Some(m) => Box::new(m.iter()),
            None => Box::new(self.tiles.iter().flat_map(|t| t.polygons.iter())),
        }
    }

    /// Where a point of tile `tile` (mm on the fabric) lies on the motif
    /// (the motif's own coordinates): the tile's placement undone. `None`
    /// for a tile that is not there.
    pub fn motif_point(&self, tile: usize, at: DVec2) -> Option<DVec2> {
        let t = self.tiles.get(tile)?;
        let m = placing(t.center, t.rotation, t.scale, t.mirrored);
        // the motif is placed centred on its bounding box, to the µm
        let c = IPoint::from_mm(self.motif.bbox.center()).to_mm();
        (m.matrix2.determinant().abs() > crate::geom::tol::DEGENERATE)
            .then(|| m.inverse().transform_point2(at) + c)
    }

    /// Each tile's own polygons (as placed, before any merging), in the
    /// layout's order, with the group it is named in (its garment
    /// piece's name where the fabric has several): what the slicer
    /// labels as objects.
    pub fn tile_polygons(&self) -> Vec<(&str, &[Polygon])> {
        self.tiles
            .iter()
            .map(|t| {
                let group = self.groups.get(t.piece).map_or("", String::as_str);
                (group, t.polygons.as_slice())
            })
            .collect()
    }

    /// Each garment piece's name and the bounds of its cut line, mm.
    pub fn piece_bounds(&self) -> Vec<(&str, BBox)> {
        self.fabric
            .parts()
            .iter()
            .map(|p| {
                (
                    p.name.as_deref().unwrap_or("the piece"),
                    BBox::from_points(p.cut.outer.iter()),
                )
            })
            .collect()
    }

    pub fn is_merged(&self) -> bool {
        self.merged.is_some()
    }

    /// The tiling's cells: a grown tiling's tiles over the fabric, each
    /// of its label (and an isohedral tile's aspect); a symmetry group's
    /// cells over the fabric, from the cell's origin; else each tile's
    /// lattice cell about its centre.
    pub fn cells(&self) -> Vec<Cell> {
        let layout = self;
        if let Some(g) = &layout.aperiodic {
            return g
                .outlines
                .iter()
                .map(|(label, aspect, o)| Cell {
                    kind: label.name(),
                    aspect: (*label == TileLabel::Tile).then_some(*aspect),
                    corners: o.clone(),
                })
                .collect();
        }
        let quad = |o: DVec2, a: DVec2, b: DVec2| Cell {
            kind: "cell",
            aspect: None,
            corners: vec![o, o + a, o + a + b, o + b],
        };
        match &layout.symmetry {
            Some(s) => {
                let (a, b) = (s.cell.a, s.cell.b);
                let fb = layout.fabric.bbox();
                let f: Vec<DVec2> = fb
                    .corners()
                    .iter()
                    .map(|c| s.cell.fraction(*c - s.origin))
                    .collect();
                let lo = f.iter().fold(DVec2::MAX, |m, v| m.min(*v)).floor();
                let hi = f.iter().fold(DVec2::MIN, |m, v| m.max(*v)).ceil();
                let mut out = Vec::new();
                for j in lo.y as i64..hi.y as i64 {
                    for i in lo.x as i64..hi.x as i64 {
                        let o = s.origin + a * i as f64 + b * j as f64;
                        let q = quad(o, a, b);
                        let bb = BBox::from_points(q.corners.iter());
                        if bb.overlaps(&fb) {
                            out.push(q);
                        }
                    }
                }
                out
            }
            None => {
                let (a, b) = layout.step;
                layout
                    .tiles
                    .iter()
                    .map(|t| quad(t.center - (a + b) * 0.5, a, b))
                    .collect()
            }
        }
    }
}

impl Layout {
    /// The layout of `tiles` on `t`'s fabric, at lattice steps `step`.
    pub(super) fn of(
        t: &crate::pattern::Tiling,
        tiles: Vec<Tile>,
        fabric_polygons: Vec<Polygon>,
        step: (DVec2, DVec2),
        motif: &MotifRegion,
        symmetry: Option<symmetry::Laid>,
        aperiodic: Option<grown::Grown>,
    ) -> Layout {
        Layout {
            merged: merged(&tiles),
            tiles,
            groups: groups(&t.fabric),
            fabric: t.fabric.clone(),
            fabric_polygons,
            step,
            motif: motif.clone(),
            symmetry,
            aperiodic,
        }
    }
}

/// The union of the tiles where some touch or overlap, else none.
fn merged(tiles: &[Tile]) -> Option<Vec<Polygon>> {
    any_touch(tiles).then(|| {
        let all: Vec<Polygon> = tiles
            .iter()
            .flat_map(|t| t.polygons.iter().cloned())
            .collect();
        clip::union_polygons(&all)
    })
}

/// The names each garment piece's tiles are labelled with where the
/// fabric has several: the piece's, cleaned, or `piece_N`; kept apart
/// where two clean to the same.
fn groups(fabric: &Region) -> Vec<String> {
    let parts = fabric.parts();
    if parts.len() < 2 {
        return Vec::new();
    }
    let mut out: Vec<String> = Vec::with_capacity(parts.len());
    for (k, p) in parts.iter().enumerate() {
        let mut g = p
            .name
            .as_deref()
            .map(crate::pattern::piece::clean_name)
            .filter(|n| !n.is_empty())
            .unwrap_or_else(|| format!("piece_{}", k + 1));
        if out.contains(&g) {
            g = format!("{g}_{}", k + 1);
        }
        out.push(g);
    }
    out
}
