//! The primitive S and its initial configuration I.

use serde::{Deserialize, Serialize};

use crate::geom::clip::Join;

/// What kind of shape an element is. `curve` is made only by the Bézier rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    Triangle,
    Square,
    Pentagon,
    Hexagon,
    Ngon,
    Circle,
    Star,
    Polygon,
    Curve,
    /// An isohedral tiling's own tile, at the tiling's edge.
    Tile,
}

words!(ShapeKind {
    Triangle = "triangle",
    Square = "square",
    Pentagon = "pentagon",
    Hexagon = "hexagon",
    Ngon = "ngon",
    Circle = "circle",
    Star = "star",
    Polygon = "polygon",
    Curve = "curve",
    Tile = "tile",
});

impl ShapeKind {
    /// The side count of the named regular polygons.
    pub fn fixed_sides(self) -> Option<u32> {
        match self {
            ShapeKind::Triangle => Some(3),
            ShapeKind::Square => Some(4),
            ShapeKind::Pentagon => Some(5),
            ShapeKind::Hexagon => Some(6),
            _ => None,
        }
    }
}

/// How a shape becomes printable area.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PaintMode {
    /// A band of `stroke_width` along the outline.
    #[default]
    Stroke,
    /// The whole inside of a closed outline.
    Fill,
}

words!(PaintMode { Stroke = "stroke", Fill = "fill" });

/// A primitive: the shape S, where and how big it starts (I), and how it
/// is painted. Keys that do not apply to the chosen `shape` are rejected.
///
/// Placement is either `size` + `center` + `rotation`, or two reference
/// points `from` and `to` (section 2.4 of the paper): for polygons they are
/// the ends of the first edge (the polygon lies to its left); for circles
/// and stars the centre and a point on the outer rim.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Primitive {
    /// triangle, square, pentagon, hexagon, ngon, circle, star, polygon,
    /// or tile (an isohedral tiling's own tile, as large as the tiling's).
    pub shape: ShapeKind,
    /// Side count of an `ngon` (3 to 1000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sides: Option<u32>,
    /// mm: edge length for polygons, diameter for circles, outer diameter for stars.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<f64>,
    /// mm, default [0, 0].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 2]>,
    /// Degrees counter-clockwise, default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<f64>,
    /// First reference point, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<[f64; 2]>,
    /// Second reference point, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<[f64; 2]>,
    /// Circle: number of segments (3 to 1000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<u32>,
    /// Circle: largest chord error in mm (used when `segments` is absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Star: number of points (3 to 200).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<u32>,
    /// Star: inner radius over outer radius, in (0, 1), default 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_ratio: Option<f64>,
    /// Polygon: vertices in mm, at least 3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<[f64; 2]>>,
    /// Corner fillet radius in mm on the outline (0 = sharp).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fillet: Option<f64>,
    /// Label from `labels` given to the shape.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// stroke (default) or fill.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paint: Option<PaintMode>,
    /// Stroke width w in mm, default 2.0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stroke_width: Option<f64>,
    /// Stroke joins: round (default) or miter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub join: Option<Join>,
}

/// Default stroke width: the paper's minimum thickness t = 2 mm.
pub const DEFAULT_STROKE_WIDTH: f64 = 2.0;

impl Primitive {
    /// Whether the key `key` of its placement (`size`, `center`,
    /// `rotation`, `from`, `to`) or of its shape's own
    /// ([`crate::pattern::spec::SHAPE_KEYS`]) is given; false for any
    /// other key.
    pub fn given(&self, key: &str) -> bool {
        match key {
            "size" => self.size.is_some(),
            "center" => self.center.is_some(),
            "rotation" => self.rotation.is_some(),
            "from" => self.from.is_some(),
            "to" => self.to.is_some(),
            "sides" => self.sides.is_some(),
            "segments" => self.segments.is_some(),
            "tolerance" => self.tolerance.is_some(),
            "points" => self.points.is_some(),
            "inner_ratio" => self.inner_ratio.is_some(),
            "vertices" => self.vertices.is_some(),
            _ => false,
        }
    }

    /// A bare primitive of a kind, every option left to its default.
    pub fn of(shape: ShapeKind) -> Primitive {
        Primitive {
            shape,
            sides: None,
            size: None,
            center: None,
            rotation: None,
            from: None,
            to: None,
            segments: None,
            tolerance: None,
            points: None,
            inner_ratio: None,
            vertices: None,
            fillet: None,
            label: None,
            paint: None,
            stroke_width: None,
            join: None,
        }
    }
}
