//! Where the tiles go: the lattice sites over a fabric, each tile placed
//! there (turned, mirrored, scaled by the alternation and the
//! variations) and trimmed to the fabric.

use glam::DVec2;

use super::lattice::Spec;
use super::variation::Sampler;
use super::{MAX_POLYGONS, MAX_TILES, Tile, alternation, placing, tiling_problem};
use crate::error::Problem;
use crate::geom::clip;
use crate::geom::poly::{BBox, Polygon, polygons_bbox};
use crate::pattern::rule::{Region, RegionShape};
use crate::pattern::sections::{TileLabel, Trim, VaryParam};
use crate::units::IPoint;

/// One of the motif's copies in a lattice cell: where its centre lies from
/// the cell's origin (mm), its turn (degrees) and whether it is mirrored.
/// A plain lattice has one, at the origin; a symmetry group one for each
/// of its operations ([`super::symmetry`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Copy {
    pub at: DVec2,
    pub turn: f64,
    pub mirrored: bool,
}

impl Copy {
    pub const ONE: Copy = Copy {
        at: DVec2::ZERO,
        turn: 0.0,
        mirrored: false,
    };
}

/// A tile's place: its cell (column, row), its centre in mm and which of
/// the cell's copies it is.
pub(super) type Site = (i64, i64, DVec2, usize);

/// The tile sites whose tile box of size `env` the trim keeps: each
/// copy of each lattice cell of `tiling.count`, or as many as `fabric`
/// holds, the block of whole tiles centred on it. `pieces` is the
/// motif's polygon count, for the size limits.
pub(super) fn sites(
    t: &crate::pattern::sections::Tiling,
    fabric: &Region,
    spec: &Spec,
    copies: &[Copy],
    env: DVec2,
    pieces: usize,
) -> Result<Vec<Site>, Problem> {
    let fabric_box = fabric.bbox();
    let half = env * 0.5;
    let tile_box = |pos: DVec2| BBox {
        min: pos - half,
        max: pos + half,
    };
    // candidate sites
    let mut sites: Vec<Site> = Vec::new();
    let eps = crate::geom::tol::SAME_MM;
    let fits = |b: &BBox| {
        b.min.x >= fabric_box.min.x - eps
            && b.min.y >= fabric_box.min.y - eps
            && b.max.x <= fabric_box.max.x + eps
            && b.max.y <= fabric_box.max.y + eps
    };
    let mut cell = |i: i64, j: i64, at: DVec2| {
        for (k, c) in copies.iter().enumerate() {
            sites.push((i, j, at + c.at, k));
        }
    };
    if let Some([nx, ny]) = t.count {
        for j in 0..ny as i64 {
            for i in 0..nx as i64 {
                cell(i, j, spec.site(i, j));
            }
        }
    } else {
        let fs = fabric_box.size();
        let (ax, by) = (spec.a.x.max(1e-3), spec.b.y.max(1e-3));
        let ni = (fs.x / ax).ceil() as i64 + 2;
        let nj = (fs.y / by).ceil() as i64 + 2;
        // a slanted cell's rows drift along x: as many more columns
        let drift = ((nj + 1) as f64 * spec.b.x.abs() / ax).ceil() as i64;
        if (ni + 3 + 2 * drift) as u128 * (nj + 3) as u128 * copies.len() as u128
            > (MAX_TILES as u128) * 4
        {
            return Err(tiling_problem(
                "",
                format!(
                    "the fabric would hold about {} tiles, more than the limit of {MAX_TILES}",
                    ni * nj
                ),
                "make the motif larger, raise the gap or use a smaller fabric",
            ));
        }
        let origin = fabric_box.min + half;
        let (lo, hi) = if spec.b.x < 0.0 {
            (-2, ni + drift)
        } else {
            (-2 - drift, ni)
        };
        for j in -1..=nj {
            for i in lo..=hi {
                cell(i, j, origin + spec.site(i, j));
            }
        }
    }
    // centre the block of whole tiles on the fabric
    let block = sites
        .iter()
        .map(|s| tile_box(s.2))
        .filter(|b| t.count.is_some() || fits(b))
        .fold(BBox::EMPTY, |a, b| a.union(&b));
    if !block.is_empty() {
        let d = fabric_box.center() - block.center();
        for s in &mut sites {
            s.2 += d;
        }
    }
    let whole_rect = t.trim == Trim::Whole && fabric.shape == RegionShape::Rect;
    sites.retain(|s| {
        let b = tile_box(s.2);
        if whole_rect {
            fits(&b)
        } else {
            b.overlaps(&fabric_box)
        }
    });
    if sites.len() > MAX_TILES || sites.len() * pieces > MAX_POLYGONS {
        return Err(too_many(sites.len(), pieces));
    }
    Ok(sites)
}

/// `tiles` tiles of `pieces` polygons each are more than a layout holds.
pub(super) fn too_many(tiles: usize, pieces: usize) -> Problem {
    tiling_problem(
        "",
        format!(
            "this tiling would make {tiles} tiles × {pieces} polygons = {} polygons, more than the limit of {MAX_POLYGONS}",
            tiles * pieces
        ),
        "raise the gap, make the motif larger, use a smaller fabric or fewer tiles in tiling.count",
    )
}

/// The tile at a site: the motif turned and mirrored as its copy of the
/// cell is, by the alternation, and by the variations (scaled too), and
/// moved there.
pub(super) fn placed(
    t: &crate::pattern::sections::Tiling,
    spec: &Spec,
    samplers: &[Sampler],
    base: &[Polygon],
    (i, j, pos, copy): (i64, i64, DVec2, Copy),
    (imin, jmin): (i64, i64),
    label: Option<TileLabel>,
) -> Tile {
    let (col, row) = (i - imin, j - jmin);
    let (mut rot, alternated) = alternation(t, col, row);
    if spec.alternate_half_turn && (i + j).rem_euclid(2) == 1 {
        rot += 180.0;
    }
    // the copy's mirror comes before the tile's own turns, which it
    // reverses: R(θ)·M·R(v) = R(θ − v)·M
    let mirrored = alternated != copy.mirrored;
    let sign = if copy.mirrored { -1.0 } else { 1.0 };
    rot *= sign;
    let (mut scale, mut height) = (1.0, None::<f64>);
    // a variation limited to one label passes the others by
    for s in samplers
        .iter()
        .filter(|s| s.v.on.is_none() || s.v.on == label)
    {
        let v = s.value(col, row, pos);
        match s.v.param {
            VaryParam::Rotation => rot += sign * v,
            VaryParam::Scale => scale *= v,
            VaryParam::Height => height = Some(height.unwrap_or(0.0) + v),
        }
    }
    rot += copy.turn;
    let site = IPoint::from_mm(pos);
    let polygons: Vec<Polygon> = if rot.rem_euclid(360.0) == 0.0 && scale == 1.0 && !mirrored {
        base.iter().map(|q| q.translated(site)).collect()
    } else {
        let m = placing(site.to_mm(), rot, scale, mirrored);
        base.iter().map(|q| q.transformed(&m)).collect()
    };
    let bbox = polygons_bbox(&polygons);
    Tile {
        col,
        row,
        copy: 0,
        center: site.to_mm(),
        rotation: rot,
        scale,
        mirrored,
        height,
        clipped: false,
        piece: 0,
        label,
        polygons,
        bbox,
    }
}

/// A tile as the fabric's trim leaves it: whole, clipped to the fabric, or
/// none.
pub(super) fn trimmed(
    t: &crate::pattern::sections::Tiling,
    fabric: &Region,
    fabric_polygon: &Polygon,
    mut tile: Tile,
) -> Option<Tile> {
    let bbox = tile.bbox;
    let fabric_box = fabric.bbox();
    let fabric_polys = std::slice::from_ref(fabric_polygon);
    if !inside_region(fabric, fabric_polygon, &bbox) {
        if !bbox.overlaps(&fabric_box) {
            return None;
        }
        match t.trim {
            Trim::Whole => {
                if clip::area_outside(&tile.polygons, fabric_polys) > crate::geom::tol::NO_AREA_MM2
                {
                    return None;
                }
            }
            Trim::Clip => {
                let cut = clip::intersect(&tile.polygons, fabric_polys);
                if cut.is_empty() {
                    return None;
                }
                tile.bbox = polygons_bbox(&cut);
                tile.polygons = cut;
                tile.clipped = true;
            }
        }
    }
    Some(tile)
}

/// True when the box lies inside the region (so no trim is needed).
fn inside_region(r: &Region, poly: &Polygon, b: &BBox) -> bool {
    if !r.bbox().contains_box(b) {
        return false;
    }
    match r.shape {
        RegionShape::Rect => true,
        RegionShape::Circle => b.corners().iter().all(|c| r.contains(*c)),
        RegionShape::Polygon | RegionShape::Dxf | RegionShape::Svg => {
            b.corners().iter().all(|c| r.contains(*c))
                && poly.rings().all(|ring| {
                    (0..ring.len()).all(|i| {
                        !segment_enters_box(ring[i].to_mm(), ring[(i + 1) % ring.len()].to_mm(), b)
                    })
                })
        }
    }
}

/// Does the segment a–b pass through the open interior of the box?
/// (Liang–Barsky clipping of the segment's parameter range.)
pub fn segment_enters_box(a: DVec2, b: DVec2, bx: &BBox) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - bx.min.x),
        (d.x, bx.max.x - a.x),
        (-d.y, a.y - bx.min.y),
        (d.y, bx.max.y - a.y),
    ] {
        if p == 0.0 {
            if q <= 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    t1 - t0 > crate::geom::tol::DEGENERATE
}

/// Do any two tiles touch or overlap (within 1 µm)? Tiles whose boxes
/// meet are asked about their polygons: interlocking tiles (isohedral
/// ones, hats) have boxes that overlap while they stand apart.
pub(super) fn any_touch(tiles: &[Tile]) -> bool {
    let mut idx: Vec<usize> = (0..tiles.len()).collect();
    idx.sort_by(|&a, &b| tiles[a].bbox.min.x.total_cmp(&tiles[b].bbox.min.x));
    let e = 0.001;
    // each tile grown by the tolerance, made when first asked for
    let mut grown: Vec<Option<Vec<Polygon>>> = vec![None; tiles.len()];
    for (k, &a) in idx.iter().enumerate() {
        let ba = &tiles[a].bbox;
        for &b in &idx[k + 1..] {
            let bb = &tiles[b].bbox;
            if bb.min.x > ba.max.x + e {
                break;
            }
            if bb.min.y <= ba.max.y + e && ba.min.y <= bb.max.y + e {
                let ga =
                    grown[a].get_or_insert_with(|| clip::offset_polygons(&tiles[a].polygons, e));
                if !clip::intersect(ga, &tiles[b].polygons).is_empty() {
                    return true;
                }
            }
        }
    }
    false
}
