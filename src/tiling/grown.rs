//! A tiling laid as a patch of tiles (`tiling.kind` isohedral, penrose
//! or hat): each fabric, or each garment piece, gets its own patch grown
//! about its centre, and a motif in the frame of each tile. An aperiodic
//! tile holds the motif's centre at its own; an isohedral one holds the
//! motif's origin there, so that the `tile` primitive lies on its tile.

use glam::DVec2;

use super::aperiodic::{self, Piece};
use super::lattice::Spec;
use super::place::{Copy, placed};
use super::{Layout, MAX_TILES, on_each_piece, tiling_problem};
use crate::error::Problem;
use crate::geom::isohedral::{Prototile, TILE_EDGE};
use crate::geom::poly::{BBox, Polygon};
use crate::paint::MotifRegion;
use crate::pattern::Pattern;
use crate::pattern::ShapeKind;
use crate::pattern::sections::{TileLabel, TilingKind, VaryParam};

/// A grown tiling as laid: its kind, its edge, an isohedral type's
/// prototile, and its tiles' outlines over the fabric, each with its
/// label and aspect (0 but for an isohedral tile).
#[derive(Clone, Debug, PartialEq)]
pub struct Grown {
    pub kind: TilingKind,
    pub edge: f64,
    pub prototile: Option<Prototile>,
    pub outlines: Vec<(TileLabel, usize, Vec<DVec2>)>,
}

impl Grown {
    /// How many outlines carry each of the kind's labels.
    pub fn counts(&self) -> Vec<(TileLabel, usize)> {
        self.kind
            .labels()
            .iter()
            .map(|l| (*l, self.outlines.iter().filter(|(m, _, _)| m == l).count()))
            .collect()
    }
}

/// What a grown tiling's tiles are copies of.
enum Tiles {
    Aperiodic(TilingKind),
    Isohedral(Prototile),
}

impl Tiles {
    /// An isohedral tiling's prototile from its type, parameters and
    /// curve (which the pattern's checks have held to what builds).
    fn of(t: &crate::pattern::Tiling) -> Result<Tiles, Problem> {
        if t.kind != TilingKind::Isohedral {
            return Ok(Tiles::Aperiodic(t.kind));
        }
        t.prototile().map(Tiles::Isohedral).map_err(|e| {
            tiling_problem(
                "type",
                e,
                "choose one of the 81 types, with as many parameters as it has",
            )
        })
    }

    fn prototypes(&self) -> Vec<(TileLabel, &[DVec2])> {
        match self {
            Tiles::Aperiodic(kind) => aperiodic::prototypes(*kind),
            Tiles::Isohedral(p) => vec![(TileLabel::Tile, p.outline.as_slice())],
        }
    }

    fn prototype(&self, label: TileLabel) -> &[DVec2] {
        match self {
            Tiles::Aperiodic(_) => aperiodic::prototype(label),
            Tiles::Isohedral(p) => &p.outline,
        }
    }

    /// The mean area of a tile at edge 1.
    fn mean_area(&self) -> f64 {
        match self {
            Tiles::Aperiodic(kind) => aperiodic::mean_area(*kind),
            Tiles::Isohedral(p) => p.area(),
        }
    }

    fn patch(&self, edge: f64, centre: DVec2, cover: &BBox) -> Vec<Piece> {
        match self {
            Tiles::Aperiodic(kind) => aperiodic::patch(*kind, edge, centre, cover),
            Tiles::Isohedral(p) => p
                .frames(edge, centre, cover)
                .into_iter()
                .map(|(aspect, m)| Piece {
                    aspect,
                    ..Piece::from_map(TileLabel::Tile, &m)
                })
                .collect(),
        }
    }
}

/// The largest scale the variations give the tiles of `label`, and
/// whether any turns them.
fn spread(t: &crate::pattern::Tiling, label: TileLabel) -> (f64, bool) {
    let mut smax = 1.0f64;
    let mut turns = false;
    for v in t.vary.iter().filter(|v| v.on.is_none_or(|l| l == label)) {
        let (lo, hi) = v.bounds();
        match v.param {
            VaryParam::Scale => smax *= hi.max(lo),
            VaryParam::Rotation => turns |= hi != lo || lo != 0.0,
            VaryParam::Height => {}
        }
    }
    (smax, turns)
}

/// The edge a tiling takes without `edge`: the shortest that keeps the
/// motifs (at their largest scale in each kind of tile, and every way
/// round where a variation turns them) the gap apart. `hull` is the
/// motif's about its centre, `offset` where that centre lies in the
/// tile's frame.
pub fn default_edge(
    t: &crate::pattern::Tiling,
    hull: &[DVec2],
    offset: DVec2,
) -> Result<f64, Problem> {
    let tiles = Tiles::of(t)?;
    Ok(fitting(t, &tiles, hull, offset))
}

fn fitting(t: &crate::pattern::Tiling, tiles: &Tiles, hull: &[DVec2], offset: DVec2) -> f64 {
    let shape = |label: TileLabel| -> Vec<DVec2> {
        let (smax, turns) = spread(t, label);
        if turns {
            let r = hull.iter().map(|v| v.length()).fold(0.0, f64::max) * smax;
            (0..64)
                .map(|k| offset + DVec2::from_angle(k as f64 * std::f64::consts::TAU / 64.0) * r)
                .collect()
        } else {
            hull.iter().map(|v| offset + *v * smax).collect()
        }
    };
    aperiodic::fitting_edge(&tiles.prototypes(), &shape, t.gap)
}

/// The plain lattice's placing, which aperiodic tiles share: no half
/// turns.
const PLAIN: Spec = Spec {
    a: DVec2::X,
    b: DVec2::Y,
    shift: DVec2::ZERO,
    alternate_half_turn: false,
};

/// Where the motif's centre lies in a tile's frame: at the tile's centre
/// for an aperiodic tiling; for an isohedral one, where it lies about
/// the motif's origin, which the tile's centre holds.
pub fn motif_offset(t: &crate::pattern::Tiling, motif: &MotifRegion) -> DVec2 {
    if t.kind == TilingKind::Isohedral {
        crate::units::IPoint::from_mm(motif.bbox.center()).to_mm()
    } else {
        DVec2::ZERO
    }
}

/// A patch over `size` (mm) of tiles of `tile_area` mm² at `edge` holds
/// no more tiles than the limit allows, with room for those trimmed off.
fn within_tiles(
    t: &crate::pattern::Tiling,
    size: DVec2,
    tile_area: f64,
    edge: f64,
) -> Result<(), Problem> {
    let about = size.x * size.y / tile_area;
    if about > (MAX_TILES * 2) as f64 {
        return Err(tiling_problem(
            "edge",
            format!(
                "the fabric would hold about {:.0} tiles of edge {edge} mm, more than the limit of {MAX_TILES}",
                about
            ),
            if t.edge.is_some() {
                "make the edge longer, or leave it out to fit the tiles to the motif"
            } else {
                "use a smaller fabric or a larger motif or gap (the edge follows the motif), or set a longer edge"
            },
        ));
    }
    Ok(())
}

/// The layout of a grown tiling: `base` is the motif about its centre,
/// `hull` its convex hull.
pub(super) fn layout(
    p: &Pattern,
    motif: &MotifRegion,
    base: &[Polygon],
    hull: &[DVec2],
) -> Result<Layout, Problem> {
    let t = &p.tiling;
    let source = Tiles::of(t)?;
    let offset = motif_offset(t, motif);
    let edge = match t.edge {
        Some(e) => e,
        // the tile primitive is as large as the tile: it has no size to fit
        None if p.primitive.shape == ShapeKind::Tile => TILE_EDGE,
        None => fitting(t, &source, hull, offset),
    };
    let smax = t
        .kind
        .labels()
        .iter()
        .map(|l| spread(t, *l).0)
        .fold(0.0, f64::max);
    let reach = hull
        .iter()
        .map(|v| (offset + *v).length())
        .fold(0.0, f64::max)
        * smax;
    let fabric_polygons = t.fabric.polygons(p.quality.tolerance);
    let mut outlines = Vec::new();
    let tiles = on_each_piece(t, &fabric_polygons, base.len(), |fabric, samplers, keep| {
        let fb = fabric.bbox();
        // a tile just off the fabric may still reach it with its motif
        let cover = BBox {
            min: fb.min - DVec2::splat(reach),
            max: fb.max + DVec2::splat(reach),
        };
        within_tiles(t, cover.size(), source.mean_area() * edge * edge, edge)?;
        let pieces: Vec<Piece> = source.patch(edge, fb.center(), &cover);
        for (i, piece) in pieces.iter().enumerate() {
            let outline = piece.outline_of(source.prototype(piece.label), edge);
            if BBox::from_points(outline.iter()).overlaps(&fb) {
                outlines.push((piece.label, piece.aspect, outline));
            }
            let copy = Copy {
                at: DVec2::ZERO,
                turn: piece.turn,
                mirrored: piece.mirrored,
            };
            let at = piece.frame(1.0).transform_point2(offset);
            let site = (i as i64, 0, at, copy);
            keep(placed(
                t,
                &PLAIN,
                samplers,
                base,
                site,
                (0, 0),
                Some(piece.label),
            ));
        }
        Ok(())
    })?;
    // no lattice: the step is the mean tile's side, each way
    let pitch = source.mean_area().sqrt() * edge;
    let grown = Grown {
        kind: t.kind,
        edge,
        prototile: match source {
            Tiles::Isohedral(p) => Some(p),
            Tiles::Aperiodic(_) => None,
        },
        outlines,
    };
    Ok(Layout::of(
        t,
        tiles,
        fabric_polygons,
        (DVec2::X * pitch, DVec2::Y * pitch),
        motif,
        None,
        Some(grown),
    ))
}
