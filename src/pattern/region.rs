//! The geometry of regions Ω (rule R8) and of fabric regions: the pattern
//! file owns the type, and this is what it means in mm.

use glam::DVec2;

use super::piece::Part;
use super::rule::{Region, RegionShape};
use crate::geom::outline::{arc_steps, on_ring, point_in_ring};
use crate::geom::poly::{BBox, Polygon, ring_from_mm};

impl Region {
    /// Whether the file gives the key (`piece` is the piece's name).
    pub fn given(&self, key: &str) -> bool {
        match key {
            "origin" => self.origin.is_some(),
            "size" => self.size.is_some(),
            "center" => self.center.is_some(),
            "radius" => self.radius.is_some(),
            "vertices" => self.vertices.is_some(),
            "file" => self.file.is_some(),
            "layer" => self.layer.is_some(),
            "id" => self.id.is_some(),
            "piece" => self.piece_name.is_some(),
            "pieces" => self.pieces.is_some(),
            "spacing" => self.spacing.is_some(),
            "seam_allowance" => self.seam_allowance.is_some(),
            "outline" => self.outline.is_some(),
            "align" => self.align.is_some(),
            "scale" => self.scale.is_some(),
            _ => false,
        }
    }

    pub fn rect_corners(&self) -> (DVec2, DVec2) {
        let o = DVec2::from(self.origin.unwrap_or([0.0, 0.0]));
        let s = DVec2::from(self.size.unwrap_or([0.0, 0.0]));
        (o, o + s)
    }

    pub fn circle(&self) -> (DVec2, f64) {
        (
            DVec2::from(self.center.unwrap_or([0.0, 0.0])),
            self.radius.unwrap_or(0.0),
        )
    }

    /// True when a point in mm lies inside (or on) the region.
    pub fn contains(&self, p: DVec2) -> bool {
        match self.shape {
            RegionShape::Rect => {
                let (a, b) = self.rect_corners();
                p.x >= a.x && p.x <= b.x && p.y >= a.y && p.y <= b.y
            }
            RegionShape::Circle => {
                let (c, r) = self.circle();
                p.distance_squared(c) <= r * r
            }
            RegionShape::Polygon => {
                let v = self.vertices.as_deref().unwrap_or(&[]);
                crate::geom::outline::point_in_vertices(p, v)
            }
            RegionShape::Dxf | RegionShape::Svg => self.parts().iter().any(|part| {
                let o = &part.region;
                point_in_ring(p, &o.outer)
                    && o.holes.iter().all(|h| {
                        // a point on a hole's edge is on the fabric's edge
                        !point_in_ring(p, h) || on_ring(p, h)
                    })
            }),
        }
    }

    pub fn bbox(&self) -> BBox {
        match self.shape {
            RegionShape::Rect => {
                let (a, b) = self.rect_corners();
                BBox { min: a, max: b }
            }
            RegionShape::Circle => {
                let (c, r) = self.circle();
                BBox {
                    min: c - DVec2::splat(r),
                    max: c + DVec2::splat(r),
                }
            }
            RegionShape::Polygon => BBox::from_points(self.outline_mm(0.01).iter()),
            // a piece's outline may have thousands of points: not copied
            RegionShape::Dxf | RegionShape::Svg => {
                BBox::from_points(self.parts().iter().flat_map(|p| p.region.outer.iter()))
            }
        }
    }

    /// The garment pieces it read (none for the other shapes, or when
    /// its file was not read).
    pub fn parts(&self) -> &[Part] {
        match self.piece.get() {
            Some(s) if self.shape.is_piece() => &s.parts,
            _ => &[],
        }
    }

    /// The boundary as a counter-clockwise polyline in mm; circles are
    /// inscribed polygons within `tol`. Of several garment pieces, the
    /// first's ([`Region::polygons`] has each).
    pub fn outline_mm(&self, tol: f64) -> Vec<DVec2> {
        let pts: Vec<DVec2> = match self.shape {
            RegionShape::Rect => {
                let (a, b) = self.rect_corners();
                vec![a, DVec2::new(b.x, a.y), b, DVec2::new(a.x, b.y)]
            }
            RegionShape::Circle => {
                let (c, r) = self.circle();
                let n = arc_steps(r, std::f64::consts::TAU, tol).max(8);
                (0..n)
                    .map(|k| c + DVec2::from_angle(std::f64::consts::TAU * k as f64 / n as f64) * r)
                    .collect()
            }
            RegionShape::Polygon => crate::geom::points(self.vertices.as_deref()),
            RegionShape::Dxf | RegionShape::Svg => self
                .parts()
                .first()
                .map(|p| p.region.outer.clone())
                .unwrap_or_default(),
        };
        ccw(pts)
    }

    /// The region as a micrometre polygon: a garment piece's with its
    /// holes (the first's, of several).
    pub fn polygon(&self, tol: f64) -> Polygon {
        Polygon {
            outer: ring_from_mm(&self.outline_mm(tol)),
            holes: self.holes_mm().iter().map(|h| ring_from_mm(h)).collect(),
        }
    }

    /// The region as micrometre polygons: one for each garment piece
    /// (each with its holes), else the one.
    pub fn polygons(&self, tol: f64) -> Vec<Polygon> {
        if !self.shape.is_piece() {
            return vec![self.polygon(tol)];
        }
        self.parts()
            .iter()
            .map(|p| Polygon {
                outer: ring_from_mm(&ccw(p.region.outer.clone())),
                holes: p.region.holes.iter().map(|h| ring_from_mm(h)).collect(),
            })
            .collect()
    }

    /// A garment piece's holes, clockwise, mm (the first's, of several);
    /// none for the other shapes.
    pub fn holes_mm(&self) -> &[Vec<DVec2>] {
        self.parts().first().map_or(&[], |p| &p.region.holes)
    }

    /// Area in mm² (exact for rectangles and polygons, the true disc for circles).
    pub fn area_mm2(&self) -> f64 {
        match self.shape {
            RegionShape::Circle => {
                let (_, r) = self.circle();
                std::f64::consts::PI * r * r
            }
            RegionShape::Dxf | RegionShape::Svg => {
                self.parts().iter().map(|p| p.region.area()).sum()
            }
            _ => {
                crate::geom::outline::signed_area(&self.outline_mm(0.01)).abs()
                    - self
                        .holes_mm()
                        .iter()
                        .map(|h| crate::geom::outline::signed_area(h).abs())
                        .sum::<f64>()
            }
        }
    }
}

/// `pts` counter-clockwise.
fn ccw(mut pts: Vec<DVec2>) -> Vec<DVec2> {
    if crate::geom::outline::signed_area(&pts) < 0.0 {
        pts.reverse();
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn containment_of_each_shape() {
        let r = Region::rect([0.0, 0.0], [10.0, 5.0]);
        assert!(r.contains(DVec2::new(10.0, 5.0)));
        assert!(!r.contains(DVec2::new(10.1, 1.0)));
        let c = Region {
            center: Some([1.0, 1.0]),
            radius: Some(2.0),
            ..Region::of_shape(RegionShape::Circle)
        };
        assert!(c.contains(DVec2::new(2.9, 1.0)));
        assert!(!c.contains(DVec2::new(2.5, 2.5)));
        let t = Region {
            shape: RegionShape::Polygon,
            vertices: Some(vec![[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]),
            ..c.clone()
        };
        assert!(t.contains(DVec2::new(1.0, 1.0)));
        assert!(t.contains(DVec2::new(2.0, 2.0)));
        assert!(!t.contains(DVec2::new(2.5, 2.5)));
        assert!((t.area_mm2() - 8.0).abs() < 1e-12);
    }
}
