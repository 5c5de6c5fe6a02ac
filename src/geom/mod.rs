//! Plain 2-D geometry.
//!
//! - [`outline`]: shape outlines in millimetres (lines and cubic Béziers),
//!   their affine transforms and flattening with corner fillets.
//! - [`poly`]: polygons with holes in integer micrometres, the currency of
//!   every stage after the grammar.
//! - [`clip`]: the clipper2 boundary: union, intersection, strokes, nesting.
//! - [`triangulate`]: polygons with holes as triangles that share their
//!   vertices; [`collinear`]: which points of a set lie on a segment (the
//!   T-junctions it splits).
//! - [`grid`]: square-cell grids of items and of outline edges, for the
//!   nearest searches and travel checks of the slicer's ordering;
//!   [`hash`]: fast hashing for integer-keyed maps.
//! - [`measure`]: how tightly an outline bends, and the parts narrower
//!   than a width.
//! - [`isohedral`]: the isohedral tiling types and their prototiles.
//! - [`apart`]: rings in the groups that lie apart, for booleans a group
//!   at a time.
//! - [`congruent`]: polygons that are one another turned or mirrored.
//! - [`cover`]: the area discs swept along segments cover, row by row.
//! - [`medial`]: the medial axis of a polygon, with inscribed radii, from
//!   a segment Voronoi diagram.
//! - [`sets`]: disjoint sets (union–find).
//! - [`tol`]: the named tolerances every stage compares numbers with.

pub mod apart;
pub mod clip;
pub mod collinear;
pub mod congruent;
pub mod cover;
pub mod grid;
pub mod hash;
pub mod isohedral;
pub mod measure;
pub mod medial;
pub mod outline;
pub mod poly;
pub mod sets;
pub mod tol;
pub mod triangulate;

pub use outline::{Outline, Seg};
pub use poly::{BBox, Polygon, Ring};

/// Points given in a file (`[x, y]` pairs, possibly absent) as vectors.
pub fn points(v: Option<&[[f64; 2]]>) -> Vec<glam::DVec2> {
    v.unwrap_or(&[])
        .iter()
        .map(|p| glam::DVec2::from(*p))
        .collect()
}
