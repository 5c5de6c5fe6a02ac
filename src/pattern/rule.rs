//! The rule stack R: the nine rules of Table 1, applied in order.
//!
//! Every rule has `enabled` (default true: a switched-off rule stays in the
//! stack and is skipped), `target` (a label: only shapes carrying it are
//! affected) and `of_kind` (only shapes of that kind are affected).

use serde::{Deserialize, Serialize};

pub use super::pivot::Pivot;
use super::pivot::is_default_pivot;
use super::primitive::{Primitive, ShapeKind};
use crate::geom::clip::Join;

fn yes() -> bool {
    true
}
fn is_true(b: &bool) -> bool {
    *b
}

/// One entry of the rule stack, tagged by `rule = "..."`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "rule", rename_all = "snake_case")]
pub enum Rule {
    /// R1: replace the selected shapes by another primitive, built in each
    /// shape's own frame (same place, size and orientation).
    Replace(Replace),
    /// R2: add a new element placed relative to each selected shape.
    Add(Add),
    /// R3: scale by λx, λy about a pivot.
    Scale(Scale),
    /// R4: mirror about the X or Y axis through the pivot, or any line.
    Mirror(Mirror),
    /// R5: `count` units, each displaced, rotated and scaled from the last.
    Repeat(Repeat),
    /// R6: rotate by θ about a pivot.
    Rotate(Rotate),
    /// R7: shear by Hx, Hy about a pivot.
    Skew(Skew),
    /// R8: keep only the shapes inside a region Ω.
    Screen(Screen),
    /// R9: add a cubic Bézier element, or bend the straight edges of shapes.
    Bezier(Bezier),
}

/// Which shapes a rule touches.
#[derive(Clone, Copy, Debug)]
pub struct Select<'a> {
    pub target: Option<&'a str>,
    pub of_kind: Option<ShapeKind>,
}

macro_rules! common {
    ($($ty:ident),*) => {
        $(impl $ty {
            pub fn select(&self) -> Select<'_> {
                Select { target: self.target.as_deref(), of_kind: self.of_kind }
            }
        })*
    };
}
common!(
    Replace, Add, Scale, Mirror, Repeat, Rotate, Skew, Screen, Bezier
);

/// Run the same expression on whichever rule struct `$rule` holds.
macro_rules! each_rule {
    ($rule:expr, $r:ident => $e:expr) => {
        match $rule {
            Rule::Replace($r) => $e,
            Rule::Add($r) => $e,
            Rule::Scale($r) => $e,
            Rule::Mirror($r) => $e,
            Rule::Repeat($r) => $e,
            Rule::Rotate($r) => $e,
            Rule::Skew($r) => $e,
            Rule::Screen($r) => $e,
            Rule::Bezier($r) => $e,
        }
    };
}

impl Rule {
    pub fn name(&self) -> &'static str {
        match self {
            Rule::Replace(_) => "replace",
            Rule::Add(_) => "add",
            Rule::Scale(_) => "scale",
            Rule::Mirror(_) => "mirror",
            Rule::Repeat(_) => "repeat",
            Rule::Rotate(_) => "rotate",
            Rule::Skew(_) => "skew",
            Rule::Screen(_) => "screen",
            Rule::Bezier(_) => "bezier",
        }
    }

    pub fn enabled(&self) -> bool {
        each_rule!(self, r => r.enabled)
    }

    pub fn set_enabled(&mut self, on: bool) {
        each_rule!(self, r => r.enabled = on)
    }

    pub fn select(&self) -> Select<'_> {
        each_rule!(self, r => r.select())
    }
}

/// A region Ω in mm: a rectangle (`origin` = lower-left corner, `size`), a
/// circle (`center`, `radius`) or a polygon (`vertices`); a fabric may
/// also be a garment piece read from a DXF or SVG `file`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    pub shape: RegionShape,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<[f64; 2]>>,
    /// A garment piece (`dxf`, `svg`): its file, relative to the
    /// pattern's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// A DXF piece: the layer that holds it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer: Option<String>,
    /// An SVG piece: the id of its path or group.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// A garment piece by name: a DXF block's name or its "Piece Name:"
    /// text (its outline on `layer`, by default DXF-AAMA's cut line,
    /// layer 1), or an SVG element's id; moved to the origin by its own
    /// bounds.
    #[serde(default, rename = "piece", skip_serializing_if = "Option::is_none")]
    pub piece_name: Option<String>,
    /// Several garment pieces by name, laid side by side along x and
    /// printed at once, each tiled on its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pieces: Option<Vec<String>>,
    /// mm between neighbouring `pieces`' cut lines.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// A garment piece: mm kept bare inside its cut line (and around its
    /// holes), so that it can still be sewn.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seam_allowance: Option<f64>,
    /// A DXF piece chosen by name: its cut line (the default) or its sew
    /// line, the closed outline inside the cut line on another layer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outline: Option<PieceLine>,
    /// A DXF piece chosen by name: `"grain"` turns it so that its grain
    /// line (layer 7) runs along x, and the lattice with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub align: Option<PieceAlign>,
    /// A garment piece: mm per drawing unit (DXF) or per CSS pixel (SVG),
    /// in place of the file's own units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// A garment piece: its outline as read when the pattern was loaded.
    #[serde(skip)]
    pub piece: crate::pattern::piece::Piece,
}

/// How a garment piece lies under the lattice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PieceAlign {
    /// As drawn.
    Drawn,
    /// Its grain line along the lattice's x axis.
    Grain,
}

/// Which line of a garment piece is the region tiled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PieceLine {
    /// Where the fabric is cut.
    Cut,
    /// Where it is sewn: the seam allowance stays bare.
    Sew,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegionShape {
    Rect,
    Circle,
    Polygon,
    /// The outline of a garment piece in a DXF file.
    Dxf,
    /// The outline of a piece in an SVG file.
    Svg,
}

impl RegionShape {
    /// The name the pattern file gives the shape.
    pub fn name(self) -> &'static str {
        match self {
            RegionShape::Rect => "rect",
            RegionShape::Circle => "circle",
            RegionShape::Polygon => "polygon",
            RegionShape::Dxf => "dxf",
            RegionShape::Svg => "svg",
        }
    }

    /// A garment piece read from a file.
    pub fn is_piece(self) -> bool {
        matches!(self, RegionShape::Dxf | RegionShape::Svg)
    }
}

/// mm between garment pieces laid side by side, unless `spacing` says.
pub const PIECE_SPACING: f64 = 10.0;

impl Region {
    /// The pieces it names, in order: those of `pieces`, or `piece`, or
    /// none (a whole file, layer or element).
    pub fn piece_names(&self) -> Vec<&str> {
        match (&self.pieces, &self.piece_name) {
            (Some(all), _) => all.iter().map(String::as_str).collect(),
            (None, Some(one)) => vec![one.as_str()],
            (None, None) => Vec::new(),
        }
    }

    /// True when a piece is chosen by name (`piece` or `pieces`).
    pub fn names_pieces(&self) -> bool {
        self.piece_name.is_some() || self.pieces.is_some()
    }
}

impl Region {
    /// A region of `shape` with none of its keys given.
    pub fn of_shape(shape: RegionShape) -> Region {
        Region {
            shape,
            origin: None,
            size: None,
            center: None,
            radius: None,
            vertices: None,
            file: None,
            layer: None,
            id: None,
            piece_name: None,
            pieces: None,
            spacing: None,
            seam_allowance: None,
            outline: None,
            align: None,
            scale: None,
            piece: Default::default(),
        }
    }

    pub fn rect(origin: [f64; 2], size: [f64; 2]) -> Region {
        Region {
            origin: Some(origin),
            size: Some(size),
            ..Region::of_shape(RegionShape::Rect)
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Replace {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    /// The new primitive. Its size is relative: 1 means the replaced shape's size.
    pub with: Primitive,
    /// Extra scale of the replacement, default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// Extra rotation of the replacement in degrees, default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<f64>,
}

/// Where on an existing shape an added element is anchored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Anchor {
    /// The shape's centroid.
    #[default]
    Center,
    /// Vertex `index` of the shape.
    Vertex,
    /// The midpoint of edge `index`.
    Edge,
}

words!(Anchor { Center = "center", Vertex = "vertex", Edge = "edge" });

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Add {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    /// The new element; its `center` is an offset from the anchor point.
    pub shape: Primitive,
    #[serde(default)]
    pub at: Anchor,
    /// Vertex or edge number for `at = "vertex"` / `"edge"`, default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub index: Option<usize>,
    /// Turn the new element with the anchor (the edge direction, or the
    /// shape's own rotation). Default false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub align: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scale {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    /// Uniform λ (sets both λx and λy).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub factor: Option<f64>,
    /// λx, default 1 (or `factor`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sx: Option<f64>,
    /// λy, default 1 (or `factor`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sy: Option<f64>,
    #[serde(default, skip_serializing_if = "is_default_pivot")]
    pub pivot: Pivot,
}

/// `x`: over the X axis (Kx = 1, Ky = -1); `y`: over the Y axis
/// (Kx = -1, Ky = 1); `both`: through the pivot point (Kx = Ky = -1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MirrorAxis {
    X,
    Y,
    Both,
}

words!(MirrorAxis { X = "x", Y = "y", Both = "both" });

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mirror {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    /// Axis through the pivot; give either this or `line`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<MirrorAxis>,
    /// Any line, as two points in mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<[[f64; 2]; 2]>,
    /// Keep the original next to its mirror image (default true).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub keep: bool,
    #[serde(default, skip_serializing_if = "is_default_pivot")]
    pub pivot: Pivot,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Repeat {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    /// Units in the result, the original included (the paper's N + 1).
    pub count: u32,
    /// Displacement (Mx, My) in mm from each unit to the next.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<[f64; 2]>,
    /// Degrees each unit turns from the last, about the pivot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotate: Option<f64>,
    /// Scale of each unit relative to the last, about the pivot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    #[serde(default, skip_serializing_if = "is_default_pivot")]
    pub pivot: Pivot,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotate {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    /// θ in degrees, counter-clockwise.
    pub angle: f64,
    #[serde(default, skip_serializing_if = "is_default_pivot")]
    pub pivot: Pivot,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Skew {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    /// Horizontal skew coefficient: x' = x + Hx·y.
    #[serde(default)]
    pub hx: f64,
    /// Vertical skew coefficient: y' = y + Hy·x.
    #[serde(default)]
    pub hy: f64,
    #[serde(default, skip_serializing_if = "is_default_pivot")]
    pub pivot: Pivot,
}

/// How R8 decides that a shape is inside Ω.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ScreenTest {
    /// The shape's centroid is inside.
    #[default]
    Centroid,
    /// Every point of the shape is inside.
    All,
}

words!(ScreenTest { Centroid = "centroid", All = "all" });

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Screen {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    pub region: Region,
    #[serde(default)]
    pub test: ScreenTest,
    /// Keep the shapes outside Ω instead.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub invert: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BezierMode {
    /// Add the curve P0..P3 as an open, stroked element.
    Curve,
    /// Bend every straight edge of the selected shapes: P0 and P3 are the
    /// edge ends, P1 and P2 are given as [u, v] in edge-local fractions
    /// (u along the edge, v to its left, both times the edge length).
    Bend,
}

words!(BezierMode { Curve = "curve", Bend = "bend" });

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bezier {
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub enabled: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of_kind: Option<ShapeKind>,
    pub mode: BezierMode,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p0: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p1: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p2: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p3: Option<[f64; 2]>,
    /// Bend: only these edge numbers (default every edge).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edges: Option<Vec<usize>>,
    /// Curve: label from `labels` for the new element.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// Curve: stroke width in mm (default: the primitive's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stroke_width: Option<f64>,
    /// Curve: stroke joins and ends (default: the primitive's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub join: Option<Join>,
}
