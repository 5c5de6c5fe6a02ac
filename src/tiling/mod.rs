//! Tessellation (section 2.4): the motif region is placed on a lattice
//! with Δx, Δy = its bounding box + g, turned or mirrored on alternate
//! rows, columns or tiles, varied per tile by seeded fields, and trimmed to
//! the fabric region. The result is plain 2-D geometry in integer µm.
//!
//! - [`lattice`]: lattice kinds and the box that holds every tile variant;
//! - `place`: each lattice site's tile, turned, mirrored, varied and
//!   trimmed; `layout`: the region, cells and piece groups around them;
//! - [`symmetry`]: the 17 wallpaper groups' copies in each cell;
//! - `grown`: a patch of tiles grown about each fabric's centre, for the
//!   isohedral tilings and the [`aperiodic`] ones (Penrose, the hat);
//! - [`variation`]: random and Perlin fields, graph mappers.

pub mod aperiodic;
mod grown;
pub mod lattice;
mod layout;
pub use grown::Grown;
mod place;
pub mod symmetry;
pub mod variation;

use glam::{DAffine2, DVec2};

use crate::error::{Key, Problem};
use crate::geom::clip;
use crate::geom::poly::{BBox, Polygon};
use crate::paint::MotifRegion;
use crate::pattern::Pattern;
use crate::pattern::rule::Region;
use crate::pattern::sections::{Alternate, Lattice, TileLabel, VaryParam};
use crate::units::IPoint;
use lattice::Spec;
pub use place::segment_enters_box;
use place::{Copy, placed, sites, too_many, trimmed};
use variation::Sampler;

/// Most tiles a layout may hold.
pub const MAX_TILES: usize = 20_000;
/// Most polygons (tiles × motif polygons) a layout may hold.
pub const MAX_POLYGONS: usize = 200_000;
/// The triangular row's step is bisected until it is known to a tenth of
/// a micrometre, below the polygons' 1 µm grid.
const OFFSET_BRACKET_MM: f64 = 1e-4;

/// One placed tile.
#[derive(Clone, Debug, PartialEq)]
pub struct Tile {
    /// Column and row from the lower left, from 0: the lattice cell's.
    pub col: i64,
    pub row: i64,
    /// Which of the cell's copies it is (0 but for a symmetry group's).
    pub copy: usize,
    /// Centre of the tile's bounding box before trimming, mm.
    pub center: DVec2,
    /// Degrees, from alternation and variation.
    pub rotation: f64,
    pub scale: f64,
    pub mirrored: bool,
    /// Relief height from a height variation, mm.
    pub height: Option<f64>,
    /// True when the fabric boundary cut this tile.
    pub clipped: bool,
    /// The garment piece it lies on, an index into the fabric's
    /// [`Region::parts`] (0 for any other fabric).
    pub piece: usize,
    /// An aperiodic tiling's label for it: thick, thin, hat, hat-reflected.
    pub label: Option<TileLabel>,
    pub polygons: Vec<Polygon>,
    pub bbox: BBox,
}

/// One cell of a tiling, as the SVG draws it.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// `cell` for a lattice cell, else the tile's label (`thick`, `thin`,
    /// `hat`, `hat-reflected`, `tile`).
    pub kind: &'static str,
    /// An isohedral tile's aspect.
    pub aspect: Option<usize>,
    /// Its outline, mm.
    pub corners: Vec<DVec2>,
}

/// The tiled pattern.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub tiles: Vec<Tile>,
    /// The union of all tiles where tiles touch or overlap; `None` when
    /// they are apart, and the tiles' own polygons are the union.
    merged: Option<Vec<Polygon>>,
    pub fabric: Region,
    /// The fabric as µm polygons: one for each garment piece, else the one.
    pub fabric_polygons: Vec<Polygon>,
    /// Each garment piece's name as its tiles' objects are named
    /// ([`crate::pattern::piece::clean_name`]) where the fabric has
    /// several; else none.
    groups: Vec<String>,
    /// Lattice steps (column, row) in mm.
    pub step: (DVec2, DVec2),
    pub motif: MotifRegion,
    /// The wallpaper group, where the tiling has one: its cell as laid on
    /// the (first) fabric.
    pub symmetry: Option<symmetry::Laid>,
    /// An aperiodic tiling's edge (mm) and its tiles' outlines over the
    /// fabric, each with its label, whether or not a motif was kept there.
    pub aperiodic: Option<grown::Grown>,
}

/// The variants a tile may take: (rotation in radians, mirrored).
fn variants(p: &Pattern) -> (Vec<(f64, bool)>, f64, f64) {
    let t = &p.tiling;
    let mut rot_lo = 0.0f64;
    let mut rot_hi = 0.0f64;
    let mut smax = 1.0f64;
    for v in &t.vary {
        let (lo, hi) = Sampler::new(v, crate::geom::poly::BBox::EMPTY).bounds();
        match v.param {
            VaryParam::Rotation => {
                rot_lo += lo;
                rot_hi += hi;
            }
            VaryParam::Scale => smax *= hi.max(lo),
            VaryParam::Height => {}
        }
    }
    let mut extra = vec![(0.0, false)];
    if !t.symmetry.is_none() {
        // the group's turns and mirrors (alternation goes with no group)
        extra = symmetry::orientations(t.symmetry);
    }
    match t.alternate {
        Alternate::MirrorRows | Alternate::MirrorColumns | Alternate::MirrorChecker => {
            extra.push((0.0, true))
        }
        Alternate::RotateRows | Alternate::RotateColumns | Alternate::RotateChecker => {
            extra.push((t.alternate_angle.to_radians(), false))
        }
        Alternate::None => {}
    }
    if t.lattice == Lattice::Triangular {
        let more: Vec<_> = extra
            .iter()
            .map(|(a, m)| (a + std::f64::consts::PI, *m))
            .collect();
        extra.extend(more);
    }
    let step = 1f64.to_radians();
    // a turn is periodic: a span of a full turn or more samples the
    // whole turn once, whatever the range's numbers
    let span = (rot_hi - rot_lo).to_radians().min(std::f64::consts::TAU);
    let n = (span / step).ceil().max(0.0) as usize;
    let mut out = Vec::new();
    for k in 0..=n {
        let a = rot_lo.to_radians()
            + if n == 0 {
                0.0
            } else {
                span * k as f64 / n as f64
            };
        for (b, m) in &extra {
            out.push((a + b, *m));
        }
    }
    let used_step = if n == 0 { 0.0 } else { span / n as f64 };
    (out, smax, used_step)
}

/// The map that places the motif (centred on its bounding box) as a
/// tile: scaled, mirrored across its y axis, turned `rot` degrees, moved
/// to `at`.
fn placing(at: DVec2, rot: f64, scale: f64, mirrored: bool) -> DAffine2 {
    DAffine2::from_translation(at)
        * DAffine2::from_angle(rot.to_radians())
        * DAffine2::from_scale(DVec2::new(if mirrored { -scale } else { scale }, scale))
}

/// Is tile (col, row) an alternate one, and how?
fn alternation(t: &crate::pattern::Tiling, col: i64, row: i64) -> (f64, bool) {
    let odd = |v: i64| v.rem_euclid(2) == 1;
    let ang = t.alternate_angle;
    match t.alternate {
        Alternate::None => (0.0, false),
        Alternate::MirrorRows => (0.0, odd(row)),
        Alternate::MirrorColumns => (0.0, odd(col)),
        Alternate::MirrorChecker => (0.0, odd(col + row)),
        Alternate::RotateRows => (if odd(row) { ang } else { 0.0 }, false),
        Alternate::RotateColumns => (if odd(col) { ang } else { 0.0 }, false),
        Alternate::RotateChecker => (if odd(col + row) { ang } else { 0.0 }, false),
    }
}

/// The closest spacing of a row of alternately upright and half-turned
/// tiles that keeps every pair of neighbours `gap` apart, between
/// (W + g)/2 and W + g. Neighbours in a row always differ by the half turn;
/// mirror alternation adds mirrored variants of both. Where rotation or
/// scale varies per tile, or alternation turns tiles, packing cannot be
/// proved from the motif alone and the row falls back to W + g.
fn triangular_step(base: &[Polygon], width: f64, t: &crate::pattern::Tiling) -> f64 {
    let gap = t.gap;
    let varies = t.vary.iter().any(|v| v.param != VaryParam::Height);
    let turns = matches!(
        t.alternate,
        Alternate::RotateRows | Alternate::RotateColumns | Alternate::RotateChecker
    );
    if varies || turns {
        return width + gap;
    }
    let mirrors = matches!(
        t.alternate,
        Alternate::MirrorRows | Alternate::MirrorColumns | Alternate::MirrorChecker
    );
    let grow = |m: DAffine2| -> Vec<Polygon> {
        let rings: Vec<_> = base.iter().map(|p| p.transformed(&m).outer).collect();
        clip::union_rings(&rings)
            .into_iter()
            .flat_map(|p| {
                let pts: Vec<DVec2> = p.outer.iter().map(|q| q.to_mm()).collect();
                clip::nest(clip::offset_polygon(&pts, gap * 0.5))
            })
            .collect()
    };
    let mut variants: Vec<(bool, Vec<Polygon>)> = Vec::new();
    for mirrored in if mirrors {
        vec![false, true]
    } else {
        vec![false]
    } {
        let m = DAffine2::from_scale(DVec2::new(if mirrored { -1.0 } else { 1.0 }, 1.0));
        variants.push((false, grow(m)));
        variants.push((true, grow(DAffine2::from_angle(std::f64::consts::PI) * m)));
    }
    let meets = |left: &[Polygon], right: &[Polygon], dx: f64| -> bool {
        let moved: Vec<Polygon> = right
            .iter()
            .map(|p| p.translated(IPoint::from_mm(DVec2::new(dx, 0.0))))
            .collect();
        clip::intersect(left, &moved)
            .iter()
            .map(Polygon::area_mm2)
            .sum::<f64>()
            > 0.0
    };
    let clear = |dx: f64| -> bool {
        variants.iter().all(|(tl, l)| {
            variants
                .iter()
                .filter(|(tr, _)| tr != tl)
                .all(|(_, r)| !meets(l, r, dx))
        })
    };
    let (mut lo, mut hi) = ((width + gap) * 0.5, width + gap);
    if clear(lo) {
        return lo;
    }
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if clear(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo < OFFSET_BRACKET_MM {
            break;
        }
    }
    hi
}

/// A symmetry's cell: `cell` and `cell_angle` as given, else the group's
/// default for this motif ([`symmetry::default_cell`]); `env` is the full
/// size of the box that holds every tile, `hull` the motif's convex hull
/// about its centre, at scale 1 (`smax` the largest scale a variation
/// gives).
fn group_cell(t: &crate::pattern::Tiling, env: DVec2, hull: &[DVec2], smax: f64) -> symmetry::Cell {
    let g = t.symmetry;
    let angle = g.fixed_angle().or(t.cell_angle).unwrap_or(90.0);
    match t.cell {
        Some([a, b]) => symmetry::Cell::new(a, b, angle),
        None => {
            let hull: Vec<DVec2> = hull.iter().map(|v| *v * smax).collect();
            symmetry::default_cell(g, env * 0.5, &hull, t.gap, angle)
        }
    }
}

/// A symmetry's lattice: its cell as the steps, and its copies.
fn group_lattice(
    t: &crate::pattern::Tiling,
    env: DVec2,
    hull: &[DVec2],
    smax: f64,
) -> (Spec, Vec<Copy>) {
    let cell = group_cell(t, env, hull, smax);
    (
        Spec {
            a: cell.a,
            b: cell.b,
            shift: DVec2::ZERO,
            alternate_half_turn: false,
        },
        group_copies(t.symmetry, &cell),
    )
}

/// Where a symmetry's cell lies on the fabric, from any site: its cell's
/// origin is the site less its copy's place and its cell's step.
fn group_laid(
    t: &crate::pattern::Tiling,
    spec: &Spec,
    copies: &[Copy],
    site: Option<&place::Site>,
) -> Option<symmetry::Laid> {
    let &(i, j, pos, c) = site?;
    (!t.symmetry.is_none()).then(|| symmetry::Laid {
        group: t.symmetry,
        cell: symmetry::Cell {
            a: spec.a,
            b: spec.b,
        },
        origin: pos - copies[c].at - spec.site(i, j),
    })
}

/// The copies of the motif a symmetry group puts in each cell, each
/// reduced into the cell.
fn group_copies(g: symmetry::Group, cell: &symmetry::Cell) -> Vec<Copy> {
    let p0 = DVec2::from(g.site().0);
    g.ops()
        .iter()
        .map(|o| {
            let (at, turn, mirrored) = symmetry::copy(cell, p0, o);
            let f = cell.fraction(at);
            let f = DVec2::new(f.x.rem_euclid(1.0), f.y.rem_euclid(1.0));
            Copy {
                at: cell.point(f),
                turn,
                mirrored,
            }
        })
        .collect()
}

fn tiling_problem(key: &str, msg: String, help: &str) -> Problem {
    let mut path = vec![Key::Field("tiling".into())];
    if !key.is_empty() {
        path.push(Key::Field(key.into()));
    }
    Problem::new(path, msg).help(help)
}

/// The motif centred on its bounding box (to the µm), and its convex
/// hull about that centre, mm.
fn centred(motif: &MotifRegion) -> (Vec<Polygon>, Vec<DVec2>) {
    let c = IPoint::from_mm(motif.bbox.center());
    let base: Vec<Polygon> = motif
        .polygons
        .iter()
        .map(|q| q.translated(IPoint::new(-c.x, -c.y)))
        .collect();
    let pts: Vec<DVec2> = base
        .iter()
        .flat_map(|q| q.outer.iter().map(|v| v.to_mm()))
        .collect();
    (base, crate::geom::outline::convex_hull(pts))
}

/// The edge at which an aperiodic tiling `t` keeps copies of `motif`
/// `gap` mm apart: what a tiling without `edge` takes at its own gap.
pub fn fitted_edge(
    t: &crate::pattern::Tiling,
    motif: &MotifRegion,
    gap: f64,
) -> Result<f64, Problem> {
    let t = crate::pattern::Tiling { gap, ..t.clone() };
    grown::default_edge(&t, &centred(motif).1, grown::motif_offset(&t, motif))
}

/// Place the motif region over the fabric.
pub fn tile(p: &Pattern, motif: &MotifRegion) -> Result<Layout, Problem> {
    let t = &p.tiling;
    let tol = p.quality.tolerance;
    if motif.polygons.is_empty() {
        return Err(Problem::new(
            vec![Key::Field("rules".into())],
            "the motif is empty: the rule stack leaves no printable area",
        )
        .help("check the screen regions and the targets of the rules"));
    }
    if t.fabric.shape.is_piece() && t.fabric.piece.get().is_none() {
        return Err(tiling_problem(
            "fabric",
            format!(
                "the {} piece {} was not read",
                t.fabric.shape.name(),
                t.fabric.file.as_deref().unwrap_or("")
            ),
            "a garment piece is read from its file when the pattern is loaded from a file: load the pattern from its folder",
        ));
    }
    let (base, hull) = centred(motif);
    if t.kind.is_grown() {
        return grown::layout(p, motif, &base, &hull);
    }
    let (vars, smax, step) = variants(p);
    let env = lattice::envelope(&hull, &vars, smax, step) * 2.0;
    let radius = hull.iter().map(|v| v.length()).fold(0.0, f64::max) * smax;
    let tri_dx = if t.lattice == Lattice::Triangular {
        triangular_step(&base, env.x, t)
    } else {
        0.0
    };
    let (spec, copies) = if t.symmetry.is_none() {
        let spec = Spec::new(t.lattice, env, t.gap, t.row_offset, radius, tri_dx);
        (spec, vec![Copy::ONE])
    } else {
        group_lattice(t, env, &hull, smax)
    };

    let fabric_polygons = t.fabric.polygons(tol);
    let mut laid: Option<symmetry::Laid> = None;
    let tiles = on_each_piece(t, &fabric_polygons, base.len(), |fabric, samplers, keep| {
        let sites = sites(t, fabric, &spec, &copies, env, base.len())?;
        if laid.is_none() {
            laid = group_laid(t, &spec, &copies, sites.first());
        }
        let (imin, jmin) = sites
            .iter()
            .fold((i64::MAX, i64::MAX), |(a, b), s| (a.min(s.0), b.min(s.1)));
        for (i, j, pos, c) in sites {
            let site = (i, j, pos, copies[c]);
            let mut tile = placed(t, &spec, samplers, &base, site, (imin, jmin), None);
            tile.copy = c;
            keep(tile);
        }
        Ok(())
    })?;
    Ok(Layout::of(
        t,
        tiles,
        fabric_polygons,
        (spec.a, spec.b),
        motif,
        laid,
        None,
    ))
}

/// Each of the fabric's polygons tiled by `lay`, each garment piece on
/// its own: `lay(fabric, samplers, keep)` places a piece's tiles on its
/// `fabric`, the variations sampled over it, and hands each to
/// `keep`, which marks it the piece's and trims it to the fabric. The
/// tiles kept, within the limits on tiles and polygons (`base` polygons
/// a tile).
fn on_each_piece(
    t: &crate::pattern::Tiling,
    fabric_polygons: &[Polygon],
    base: usize,
    mut lay: impl FnMut(&Region, &[Sampler], &mut dyn FnMut(Tile)) -> Result<(), Problem>,
) -> Result<Vec<Tile>, Problem> {
    let mut tiles = Vec::new();
    for (k, fabric_polygon) in fabric_polygons.iter().enumerate() {
        // each garment piece is tiled on its own, its lattice centred on it
        let one = piece_fabric(t, k, fabric_polygons.len());
        let fabric = one.as_ref().unwrap_or(&t.fabric);
        let over = fabric_polygon.bbox();
        let samplers: Vec<Sampler> = t.vary.iter().map(|v| Sampler::new(v, over)).collect();
        lay(fabric, &samplers, &mut |mut tile: Tile| {
            tile.piece = k;
            if let Some(tile) = trimmed(t, fabric, fabric_polygon, tile) {
                tiles.push(tile);
            }
        })?;
    }
    if tiles.len() > MAX_TILES || tiles.len() * base > MAX_POLYGONS {
        return Err(too_many(tiles.len(), base));
    }
    Ok(tiles)
}

/// Garment piece `k` of `n` as a fabric of its own, where the fabric
/// has several; else none (the fabric is the one).
fn piece_fabric(t: &crate::pattern::Tiling, k: usize, n: usize) -> Option<Region> {
    match t.fabric.piece.get().and_then(|s| s.only(k)) {
        Some(s) if n > 1 => Some(Region {
            piece: crate::pattern::piece::Piece::of(s),
            ..t.fabric.clone()
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_through_a_box() {
        let b = BBox {
            min: DVec2::ZERO,
            max: DVec2::new(10.0, 10.0),
        };
        assert!(segment_enters_box(
            DVec2::new(5.0, -5.0),
            DVec2::new(5.0, 15.0),
            &b
        ));
        assert!(segment_enters_box(
            DVec2::new(-1.0, 8.0),
            DVec2::new(2.0, 11.0),
            &b
        ));
        // touching only the corner (0, 10) does not enter
        assert!(!segment_enters_box(
            DVec2::new(-1.0, 9.0),
            DVec2::new(2.0, 12.0),
            &b
        ));
        assert!(!segment_enters_box(
            DVec2::new(-1.0, 11.0),
            DVec2::new(11.0, 11.0),
            &b
        ));
        // along an edge is not through the interior
        assert!(!segment_enters_box(
            DVec2::new(0.0, -5.0),
            DVec2::new(0.0, 15.0),
            &b
        ));
        assert!(!segment_enters_box(
            DVec2::new(20.0, 0.0),
            DVec2::new(30.0, 10.0),
            &b
        ));
    }
}
