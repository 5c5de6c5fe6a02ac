//! Relief (section 2.3): the 2-D layout becomes a closed solid, one file
//! per kind of relief:
//!
//! - `extrude`: straight walls to the height h;
//! - `loft`: a taper to a top scaled by `top_scale` about each piece's
//!   centroid, a chamfer of `chamfer` mm along the top edge, or a faceted
//!   pyramid `roof` of that height over hole-free, star-shaped pieces;
//! - `hollow`: walls `wall` mm thick around a cavity with a floor of the
//!   same thickness, open at the top (`open_top`, default) or closed; with
//!   `perforation = d` the closed top is pierced by round holes of diameter
//!   d on a 2d grid, each clearing the walls by the wall thickness.
//!
//! The file's keys are resolved first ([`crate::pattern::resolve`]) and
//! every piece is checked against its kind before any face is built, so a
//! settings problem never stops a mesh halfway. Heights come per tile from
//! a height variation, else `height`. An optional base plate (`base` =
//! region or tile, `base_thickness`, default 1 mm) runs [`BASE_MARGIN`]
//! past the fabric or each tile, so the texture stands on it wholly inside
//! its top face. Faces built here share their vertices exactly
//! (`faces`), so the mesh is closed by construction; the tests check
//! every fixture anyway.

use glam::DVec2;

use crate::error::{Key, Problem};
use crate::geom::clip;
use crate::geom::poly::{Polygon, Ring};
use crate::mesh::{Builder, Mesh};
use crate::pattern::resolve::{ReliefPlan, ReliefShape};
use crate::pattern::sections::{BaseMode, Relief};
use crate::tiling::Layout;
use crate::units::IPoint;

mod extrude;
mod faces;
mod hollow;
mod loft;

pub use crate::pattern::resolve::DEFAULT_BASE;
pub use hollow::perforations;

use faces::{Shared, Tidied, Triangulations, cap, cap_with, mm, rev, tags, walls};

/// Cavity offsets lose slivers within this many µm (see
/// [`clip::offset_rings_clean`]).
const SLIVER: i64 = 2;

/// How far a base plate runs past the fabric or the tile, mm.
pub const BASE_MARGIN: f64 = 1.0;

/// One piece of texture from z0 to z1, with its triangulation. `bottom`
/// says whether it needs its own bottom face (false when it stands on a
/// base plate).
struct Piece<'a> {
    p: &'a Polygon,
    pts: Vec<DVec2>,
    tris: Shared,
    tags: Vec<u64>,
    z0: f64,
    z1: f64,
    bottom: bool,
}

impl Piece<'_> {
    fn bottom_cap(&self, b: &mut Builder) {
        if self.bottom {
            cap_with(b, &self.pts, &self.tags, &self.tris, self.z0, false);
        }
    }

    /// The top face over `pts` (the piece's own points, or its top's).
    fn top_cap(&self, b: &mut Builder, pts: &[DVec2]) {
        cap_with(b, pts, &self.tags, &self.tris, self.z1, true);
    }
}

/// Whether a piece can be built as `shape`.
fn fits(x: &Piece, shape: ReliefShape) -> Result<(), Problem> {
    match shape {
        ReliefShape::Extrude => Ok(()),
        ReliefShape::Loft(top) => loft::fits(x, top),
        ReliefShape::Hollow { wall, top } => hollow::fits(x, wall, top),
    }
}

fn build_piece(b: &mut Builder, x: &Piece, shape: ReliefShape) {
    match shape {
        ReliefShape::Extrude => extrude::build(b, x),
        ReliefShape::Loft(top) => loft::build(b, x, top),
        ReliefShape::Hollow { wall, top } => hollow::build(b, x, wall, top),
    }
}

/// Convex hull of a set of polygons as a ring.
fn hull(polys: &[Polygon]) -> Ring {
    let pts: Vec<DVec2> = polys.iter().flat_map(|p| mm(&p.outer)).collect();
    let h = crate::geom::outline::convex_hull(pts);
    h.iter().map(|q| IPoint::from_mm(*q)).collect()
}

/// The relief settings' own problems (conflicting keys, per-tile heights
/// on touching tiles, heights not above 0), found without building the
/// mesh: the editor asks this on every relief edit.
pub fn check_settings(layout: &Layout, r: &Relief) -> Result<ReliefPlan, Problem> {
    let plan = r.resolve()?;
    if layout.is_merged() && layout.tiles.iter().any(|t| t.height.is_some()) {
        // an aperiodic tiling's motifs touch where its edge is too short
        let (key, help) = match layout.aperiodic.as_ref().map(|g| g.edge) {
            Some(e) => (
                "edge",
                format!(
                    "lengthen the edge (now {e} mm), or leave it out to fit the tiles to the motif"
                ),
            ),
            None => ("gap", "raise the gap above 0".to_string()),
        };
        return Err(Problem::new(
            vec![Key::Field("tiling".into()), Key::Field(key.into())],
            "per-tile heights need tiles that stand apart, but these touch",
        )
        .help(help));
    }
    for t in &layout.tiles {
        let h = t.height.unwrap_or(r.height);
        if h <= 0.0 {
            return Err(Problem::field(
                "relief",
                "height",
                format!("a tile is {h} mm high"),
                "heights must be above 0",
            ));
        }
    }
    Ok(plan)
}

/// The texture pieces of a layout with their heights; walls and caps must
/// see the same vertices on every ring.
fn pieces(layout: &Layout, height: f64) -> Vec<(Polygon, f64)> {
    if layout.is_merged() {
        let polys = clip::tidy(layout.polygons().cloned().collect());
        return polys.into_iter().map(|p| (p, height)).collect();
    }
    let mut tidied = Tidied::default();
    let mut out = Vec::new();
    for t in &layout.tiles {
        let h = t.height.unwrap_or(height);
        out.extend(tidied.get(&t.polygons).into_iter().map(|p| (p, h)));
    }
    out
}

/// The base plate under the fabric or under each tile, with the pieces'
/// footprints cut out of its top.
fn base_plate(
    b: &mut Builder,
    layout: &Layout,
    mode: BaseMode,
    thickness: f64,
    pieces: &[(Polygon, f64)],
) {
    let plate: Vec<Polygon> = match mode {
        BaseMode::Region => {
            let outers: Vec<Ring> = layout
                .fabric_polygons
                .iter()
                .map(|p| p.outer.clone())
                .collect();
            let mut grown = clip::nest(clip::offset_rings(&outers, BASE_MARGIN));
            if outers.len() > 1 {
                // garment pieces laid closer than two margins share a plate
                grown = clip::union_polygons(&grown);
            }
            // a garment piece's holes go through the plate as they are
            let holes: Vec<Polygon> = layout
                .fabric_polygons
                .iter()
                .flat_map(|p| p.holes.iter())
                .map(|h| Polygon {
                    outer: rev(h),
                    holes: Vec::new(),
                })
                .collect();
            if holes.is_empty() {
                grown
            } else {
                clip::difference(&grown, &holes)
            }
        }
        _ => {
            let hulls: Vec<Ring> = layout
                .tiles
                .iter()
                .map(|t| hull(&t.polygons))
                .filter(|h| h.len() >= 3)
                .collect();
            clip::union_polygons(&clip::nest(clip::offset_rings(&hulls, BASE_MARGIN)))
        }
    };
    let plate = clip::tidy(plate);
    let mut top: Vec<Ring> = plate.iter().flat_map(|p| p.rings().cloned()).collect();
    top.extend(pieces.iter().flat_map(|(p, _)| p.rings().map(rev)));
    for p in &plate {
        cap(b, p, 0.0, false);
        walls(b, p, 0.0, thickness);
    }
    for t in clip::nest(top) {
        cap(b, &t, thickness, true);
    }
}

/// Build the relief mesh of a layout.
pub fn build(layout: &Layout, r: &Relief) -> Result<Mesh, Problem> {
    let plan = check_settings(layout, r)?;
    let base_t = plan.base_thickness();
    let pieces = pieces(layout, plan.height);
    // every piece is checked before any face is built
    let mut tc = Triangulations::default();
    let mut ready = Vec::with_capacity(pieces.len());
    for (p, h) in &pieces {
        let (pts, tris) = tc.get(p);
        let x = Piece {
            p,
            pts,
            tris,
            tags: tags(p),
            z0: base_t,
            z1: base_t + h,
            bottom: base_t == 0.0,
        };
        fits(&x, plan.shape)?;
        ready.push(x);
    }
    let mut b = Builder::default();
    if let Some(base) = plan.base.filter(|_| base_t > 0.0) {
        base_plate(&mut b, layout, base.mode, base_t, &pieces);
    }
    // each piece's faces in parallel, joined in order as one builder
    // would have made them (a piece shares vertices with the base plate)
    use rayon::prelude::*;
    let built: Vec<crate::mesh::Built> = ready
        .par_iter()
        .map(|x| {
            let mut own = Builder::default();
            build_piece(&mut own, x, plan.shape);
            own.built()
        })
        .collect();
    for own in built {
        b.append(own);
    }
    Ok(b.finish())
}
