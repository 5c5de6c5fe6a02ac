//! An aperiodic tiling laid on the fabric (`tiling.kind` penrose or
//! hat): each fabric, or each garment piece, gets its own patch grown
//! about its centre, and a motif in the frame of each tile.

use glam::DVec2;

use super::aperiodic::{self, Piece};
use super::lattice::Spec;
use super::place::{Copy, placed, trimmed};
use super::variation::Sampler;
use super::{Layout, MAX_POLYGONS, MAX_TILES, groups, merged, piece_fabric, tiling_problem};
use crate::error::Problem;
use crate::geom::poly::{BBox, Polygon};
use crate::paint::MotifRegion;
use crate::pattern::Pattern;
use crate::pattern::sections::{TileLabel, TilingKind, VaryParam};

/// An aperiodic tiling as laid: its kind, its edge, and its tiles'
/// outlines over the fabric with their labels.
#[derive(Clone, Debug, PartialEq)]
pub struct Grown {
    pub kind: TilingKind,
    pub edge: f64,
    pub outlines: Vec<(TileLabel, Vec<DVec2>)>,
}

impl Grown {
    /// How many outlines carry each of the kind's labels.
    pub fn counts(&self) -> Vec<(TileLabel, usize)> {
        self.kind
            .labels()
            .iter()
            .map(|l| (*l, self.outlines.iter().filter(|(m, _)| m == l).count()))
            .collect()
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
/// round where a variation turns them) the gap apart.
pub fn default_edge(t: &crate::pattern::Tiling, hull: &[DVec2]) -> f64 {
    let shape = |label: TileLabel| -> Vec<DVec2> {
        let (smax, turns) = spread(t, label);
        if turns {
            let r = hull.iter().map(|v| v.length()).fold(0.0, f64::max) * smax;
            (0..64)
                .map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / 64.0) * r)
                .collect()
        } else {
            hull.iter().map(|v| *v * smax).collect()
        }
    };
    aperiodic::fitting_edge(t.kind, &shape, t.gap)
}

/// The plain lattice's placing, which aperiodic tiles share: no half
/// turns.
const PLAIN: Spec = Spec {
    a: DVec2::X,
    b: DVec2::Y,
    shift: DVec2::ZERO,
    alternate_half_turn: false,
};

/// The layout of an aperiodic tiling: `base` is the motif about its
/// centre, `hull` its convex hull.
pub(super) fn layout(
    p: &Pattern,
    motif: &MotifRegion,
    base: &[Polygon],
    hull: &[DVec2],
) -> Result<Layout, Problem> {
    let t = &p.tiling;
    let edge = t.edge.unwrap_or_else(|| default_edge(t, hull));
    let smax = t
        .kind
        .labels()
        .iter()
        .map(|l| spread(t, *l).0)
        .fold(0.0, f64::max);
    let reach = hull.iter().map(|v| v.length()).fold(0.0, f64::max) * smax;
    let fabric_polygons = t.fabric.polygons(p.quality.tolerance);
    let mut tiles = Vec::new();
    let mut outlines = Vec::new();
    for (k, fabric_polygon) in fabric_polygons.iter().enumerate() {
        let one = piece_fabric(t, k, fabric_polygons.len());
        let fabric = one.as_ref().unwrap_or(&t.fabric);
        let fb = fabric.bbox();
        // a tile just off the fabric may still reach it with its motif
        let cover = BBox {
            min: fb.min - DVec2::splat(reach),
            max: fb.max + DVec2::splat(reach),
        };
        let size = cover.size();
        let about = size.x * size.y / (aperiodic::mean_area(t.kind) * edge * edge);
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
        let pieces: Vec<Piece> = aperiodic::patch(t.kind, edge, fb.center(), &cover);
        let over = fabric_polygon.bbox();
        let samplers: Vec<Sampler> = t.vary.iter().map(|v| Sampler::new(v, over)).collect();
        for (i, piece) in pieces.iter().enumerate() {
            let outline = piece.outline(edge);
            if BBox::from_points(outline.iter()).overlaps(&fb) {
                outlines.push((piece.label, outline));
            }
            let copy = Copy {
                at: DVec2::ZERO,
                turn: piece.turn,
                mirrored: piece.mirrored,
            };
            let site = (i as i64, 0, piece.at, copy);
            let mut tile = placed(t, &PLAIN, &samplers, base, site, (0, 0), Some(piece.label));
            tile.piece = k;
            if let Some(tile) = trimmed(t, fabric, fabric_polygon, tile) {
                tiles.push(tile);
            }
        }
    }
    if tiles.len() > MAX_TILES || tiles.len() * base.len() > MAX_POLYGONS {
        return Err(super::place::too_many(tiles.len(), base.len()));
    }
    // no lattice: the step is the mean tile's side, each way
    let pitch = aperiodic::mean_area(t.kind).sqrt() * edge;
    Ok(Layout {
        merged: merged(&tiles),
        tiles,
        groups: groups(&t.fabric),
        fabric: t.fabric.clone(),
        fabric_polygons,
        step: (DVec2::X * pitch, DVec2::Y * pitch),
        motif: motif.clone(),
        symmetry: None,
        aperiodic: Some(Grown {
            kind: t.kind,
            edge,
            outlines,
        }),
    })
}
