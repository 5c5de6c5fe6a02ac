//! Printability (stage 4, section 2.5 of the paper): the laid-out geometry
//! checked against the three FDM limits and a few more.
//!
//! - **thickness** t: the parts of the printed area that a disc of
//!   diameter t cannot reach, found by a morphological opening (erode by
//!   t/2, grow back, take what is missing) with clipper2 offsets. Missing
//!   bits shorter than t are the tips of ordinary corners, which the radius
//!   check covers, and are not reported. The measured value is twice the
//!   largest distance from the thin part to the outline (the width there).
//! - **gap** g: islands closer than g (exact closest points between their
//!   outlines, inside a tile and across tile seams), and holes whose empty
//!   space is narrower than g (the opening of the hole).
//! - **radius** r: along every outline, the radius of the arc that turns as
//!   much as the outline does over a window of r/2 around each vertex.
//!   Arcs, fillets and flattened Béziers read as their radius; a sharp
//!   corner of turn θ reads as r / 2θ. Each run below r is one violation
//!   (within 3 % of r counts as meeting it: see [`RADIUS_SLACK`]).
//! - **bed**: the relief's footprint against the printer's bed.
//! - **island**: pieces smaller than the minimum island area do not anchor
//!   in the fabric.
//! - **height**: a relief lower than two layers.
//! - **overhang**: a loft that widens upwards (top_scale > 1) leans out by
//!   more than the material allows.
//!
//! The report is a plain value: the CLI prints it, `preview --violations`
//! marks it, and the editor can draw it the same way.

use glam::DVec2;
use serde::Serialize;

use crate::design::Built;
use crate::error::{Key, Problem};
use crate::geom::clip;
use crate::geom::poly::{BBox, Polygon, Ring};
use crate::mesh::Mesh;
use crate::pattern::sections::{BaseMode, ReliefKind};
use crate::pattern::{PaintMode, Pattern};

/// Layer height used when the pattern does not say, mm.
pub const DEFAULT_LAYER: f64 = 0.2;
/// Smallest island that anchors in fabric when the pattern does not say,
/// mm² (a 2 × 2 mm footprint).
pub const DEFAULT_ISLAND: f64 = 4.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Thickness,
    Gap,
    Radius,
    Bed,
    Island,
    Height,
    Overhang,
}

impl Kind {
    pub const ALL: [Kind; 7] = [
        Kind::Thickness,
        Kind::Gap,
        Kind::Radius,
        Kind::Bed,
        Kind::Island,
        Kind::Height,
        Kind::Overhang,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Thickness => "thickness",
            Kind::Gap => "gap",
            Kind::Radius => "radius",
            Kind::Bed => "bed",
            Kind::Island => "island",
            Kind::Height => "height",
            Kind::Overhang => "overhang",
        }
    }
}

/// One place where the design breaks a limit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    pub kind: Kind,
    pub measured: f64,
    pub limit: f64,
    /// "mm", "mm²" or "°".
    pub unit: &'static str,
    /// Where, in mm on the fabric.
    pub at: [f64; 2],
    /// The tile it lies in (index into the layout's tiles), if any.
    pub tile: Option<usize>,
    pub message: String,
    pub fix: String,
}

/// The limits a design is checked against.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Limits {
    pub min_thickness: f64,
    pub min_gap: f64,
    pub min_radius: f64,
    pub min_island_area: f64,
    pub printer: String,
    pub bed: [f64; 2],
    pub material: String,
    pub max_overhang: f64,
    pub layer_height: f64,
}

impl Limits {
    /// The pattern's `print` section, with the paper's values as defaults
    /// and the material's and printer's where they matter.
    pub fn of(p: &Pattern) -> Result<Limits, Problem> {
        let pr = &p.print;
        let key = |k: &str| vec![Key::Field("print".into()), Key::Field(k.into())];
        let printer = pr
            .printer
            .as_deref()
            .unwrap_or(crate::profile::DEFAULT_PRINTER);
        // the profiles (embedded, and the user's) give the bed and the
        // overhang limit: any printer or material slice takes
        let profiles = crate::profile::Profiles::cached();
        let bed = profiles
            .printer(printer, "")
            .map(|x| x.bed)
            .map_err(|e| unknown(key("printer"), e))?;
        let material = pr
            .material
            .as_deref()
            .unwrap_or(crate::profile::DEFAULT_MATERIAL);
        let max_overhang = profiles
            .material(material, "")
            .map(|m| m.max_overhang)
            .map_err(|e| unknown(key("material"), e))?;
        Ok(Limits {
            min_thickness: pr.min_thickness,
            min_gap: pr.min_gap,
            min_radius: pr.min_radius,
            min_island_area: pr.min_island_area.unwrap_or(DEFAULT_ISLAND),
            printer: printer.into(),
            bed,
            material: material.into(),
            max_overhang,
            layer_height: DEFAULT_LAYER,
        })
    }
}

/// A profile lookup's refusal as a problem at `key` (its message and
/// help, which name the profiles there are).
fn unknown(key: Vec<Key>, e: crate::error::Error) -> Problem {
    match e {
        crate::error::Error::Input(d) if !d.is_empty() => {
            let d = &d[0];
            let p = Problem::new(key, d.message.clone());
            match &d.help {
                Some(h) => p.help(h.clone()),
                None => p,
            }
        }
        other => Problem::new(key, other.to_string()),
    }
}

/// Everything `check` found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub limits: Limits,
    pub violations: Vec<Violation>,
}

impl Report {
    pub fn is_clean(&self) -> bool {
        self.violations.is_empty()
    }

    pub fn count(&self, k: Kind) -> usize {
        self.violations.iter().filter(|v| v.kind == k).count()
    }

    /// The places to mark on a preview, mm.
    pub fn marks(&self) -> Vec<DVec2> {
        self.violations.iter().map(|v| DVec2::from(v.at)).collect()
    }

    /// A human-readable table, at most `rows` violations (all with 0).
    pub fn table(&self, rows: usize) -> String {
        use std::fmt::Write as _;
        let l = &self.limits;
        let mut s = format!(
            "limits: thickness ≥ {} mm, gap ≥ {} mm, radius ≥ {} mm, island ≥ {} mm², bed {}×{} mm ({}), overhang ≤ {}° ({}), layer {} mm\n",
            l.min_thickness,
            l.min_gap,
            l.min_radius,
            l.min_island_area,
            l.bed[0],
            l.bed[1],
            l.printer,
            l.max_overhang,
            l.material,
            l.layer_height
        );
        if self.is_clean() {
            s.push_str("printable: no violations\n");
            return s;
        }
        let counts: Vec<String> = Kind::ALL
            .iter()
            .filter(|k| self.count(**k) > 0)
            .map(|k| format!("{} {}", self.count(*k), k.name()))
            .collect();
        let _ = writeln!(
            s,
            "{} violations: {}",
            self.violations.len(),
            counts.join(", ")
        );
        let _ = writeln!(
            s,
            "{:<10} {:>10} {:>9} {:>18} {:>5}  fix",
            "kind", "measured", "limit", "at (mm)", "tile"
        );
        let n = if rows == 0 {
            self.violations.len()
        } else {
            rows.min(self.violations.len())
        };
        for v in &self.violations[..n] {
            let _ = writeln!(
                s,
                "{:<10} {:>10} {:>9} {:>18} {:>5}  {}",
                v.kind.name(),
                format!("{:.3} {}", v.measured, v.unit),
                format!("{} {}", v.limit, v.unit),
                format!("({:.2}, {:.2})", v.at[0], v.at[1]),
                v.tile.map_or("-".into(), |t| t.to_string()),
                v.fix
            );
        }
        if n < self.violations.len() {
            let _ = writeln!(
                s,
                "... and {} more (--all or --json lists every one)",
                self.violations.len() - n
            );
        }
        s
    }
}

fn area(polys: &[Polygon]) -> f64 {
    polys.iter().map(Polygon::area_mm2).sum()
}

fn centroid(polys: &[Polygon]) -> DVec2 {
    let mut acc = DVec2::ZERO;
    let mut w = 0.0;
    for p in polys {
        let a = p.area_mm2();
        acc += crate::geom::triangulate::centroid(p) * a;
        w += a;
    }
    if w > 0.0 {
        acc / w
    } else {
        polys
            .first()
            .map(|p| p.outer[0].to_mm())
            .unwrap_or(DVec2::ZERO)
    }
}

/// Residue thinner than this (mm) is offset rounding, not geometry.
const SLIVER: f64 = 0.002;

/// The parts of `region` narrower than `limit`, each with its measured
/// width and a point in it.
pub fn narrow_parts(region: &[Polygon], limit: f64) -> Vec<(f64, DVec2)> {
    // a hair under half the limit, so a feature exactly `limit` wide passes
    let r = limit * 0.5 * (1.0 - 1e-3);
    let eroded = clip::offset_polygons(region, -r);
    let opened = clip::offset_polygons(&eroded, r);
    // offsets move straight edges by rounding (a micrometre or so): an
    // opening of the residue by 2 µm drops those slivers
    let residue = clip::difference(region, &opened);
    let residue = clip::offset_polygons(&clip::offset_polygons(&residue, -SLIVER), SLIVER);
    let mut out = Vec::new();
    for piece in residue {
        let b = piece.bbox();
        if b.size().length() < limit || piece.area_mm2() < 1e-4 {
            // the tip of an ordinary corner
            continue;
        }
        // the region around the piece, for cheap erosions
        let near = BBox {
            min: b.min - DVec2::splat(limit),
            max: b.max + DVec2::splat(limit),
        };
        let window = Polygon {
            outer: crate::geom::poly::ring_from_mm(&near.corners()),
            holes: Vec::new(),
        };
        let nearby: Vec<Polygon> = region
            .iter()
            .filter(|q| q.bbox().overlaps(&near))
            .cloned()
            .collect();
        let local = clip::intersect(&nearby, std::slice::from_ref(&window));
        let piece = [piece];
        let (mut lo, mut hi) = (0.0, r);
        let mut at = centroid(&piece);
        // to r / 256, a few micrometres
        for _ in 0..8 {
            let mid = 0.5 * (lo + hi);
            let core = clip::intersect(&clip::offset_polygons(&local, -mid), &piece);
            if area(&core) > 1e-6 {
                lo = mid;
                at = centroid(&core);
            } else {
                hi = mid;
            }
        }
        out.push((2.0 * lo, at));
    }
    out
}

/// The closest points of two polygons' outlines, if nearer than `limit`.
fn closest(a: &Polygon, b: &Polygon, limit: f64) -> Option<(f64, DVec2, DVec2)> {
    let (ba, bb) = (a.bbox(), b.bbox());
    let grow = |x: &BBox| BBox {
        min: x.min - DVec2::splat(limit),
        max: x.max + DVec2::splat(limit),
    };
    let segs = |p: &Polygon, near: &BBox| -> Vec<(DVec2, DVec2)> {
        let mut v = Vec::new();
        for r in p.rings() {
            for i in 0..r.len() {
                let (s, e) = (r[i].to_mm(), r[(i + 1) % r.len()].to_mm());
                let sb = BBox::from_points([s, e].iter());
                if sb.overlaps(near) {
                    v.push((s, e));
                }
            }
        }
        v
    };
    let (sa, sb) = (segs(a, &grow(&bb)), segs(b, &grow(&ba)));
    let mut best: Option<(f64, DVec2, DVec2)> = None;
    for (p0, p1) in &sa {
        for (q0, q1) in &sb {
            let (pa, pb) = segment_closest(*p0, *p1, *q0, *q1);
            let d = pa.distance(pb);
            if d < limit && best.is_none_or(|x| d < x.0) {
                best = Some((d, pa, pb));
            }
        }
    }
    best
}

/// Closest points of segments p0–p1 and q0–q1 (they do not cross: the
/// islands are disjoint).
fn segment_closest(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2) -> (DVec2, DVec2) {
    let on = |a: DVec2, b: DVec2, x: DVec2| -> DVec2 {
        let d = b - a;
        let l = d.length_squared();
        if l == 0.0 {
            return a;
        }
        a + d * ((x - a).dot(d) / l).clamp(0.0, 1.0)
    };
    [
        (p0, on(q0, q1, p0)),
        (p1, on(q0, q1, p1)),
        (on(p0, p1, q0), q0),
        (on(p0, p1, q1), q1),
    ]
    .into_iter()
    .min_by(|x, y| x.0.distance(x.1).total_cmp(&y.0.distance(y.1)))
    .unwrap()
}

/// A radius this close to the limit meets it: on micrometre vertices the
/// estimate for a 1 mm arc wobbles by about 2 %.
pub const RADIUS_SLACK: f64 = 0.97;

/// Tight stretches of a ring below `limit`: (effective radius, where).
/// The turn of a polygonal outline sits at its vertices; around each
/// vertex the turns within a window of `limit`/4 either side are summed and
/// divided by the length of outline they stand for. A flattened arc reads
/// as its radius, whatever its segment count; a sharp corner of turn θ as
/// (limit/2) / θ.
pub fn tight_bends(ring: &Ring, limit: f64) -> Vec<(f64, DVec2)> {
    let pts: Vec<DVec2> = ring.iter().map(|p| p.to_mm()).collect();
    let n = pts.len();
    if n < 3 {
        return Vec::new();
    }
    // the turn at each vertex and the length of each edge
    let edge: Vec<f64> = (0..n).map(|i| pts[i].distance(pts[(i + 1) % n])).collect();
    let turn: Vec<f64> = (0..n)
        .map(|i| {
            let (a, p, b) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            let (u, v) = (p - a, b - p);
            if u.length_squared() == 0.0 || v.length_squared() == 0.0 {
                0.0
            } else {
                u.perp_dot(v).atan2(u.dot(v))
            }
        })
        .collect();
    let perimeter: f64 = edge.iter().sum();
    let half = (limit * 0.25).min(perimeter * 0.25);
    // effective radius at each vertex: the turn of the vertices within
    // `half` of it on either side, over the outline they stand for (the
    // span between them plus half the edge beyond each end, at most `half`)
    let radius: Vec<f64> = (0..n)
        .map(|i| {
            let mut theta = turn[i];
            let mut span = 0.0;
            for dir in [1usize, n - 1] {
                let (mut j, mut s) = (i, 0.0);
                loop {
                    let e = if dir == 1 {
                        edge[j]
                    } else {
                        edge[(j + n - 1) % n]
                    };
                    let next = (j + dir) % n;
                    if s + e > half || next == i {
                        span += s + (e * 0.5).min(half);
                        break;
                    }
                    s += e;
                    j = next;
                    theta += turn[j];
                }
            }
            if theta.abs() < 1e-9 {
                f64::INFINITY
            } else {
                span / theta.abs()
            }
        })
        .collect();
    // runs below the limit, one violation each at the tightest vertex; a
    // run ends where the outline goes on for more than the window
    let below: Vec<bool> = radius.iter().map(|r| *r < limit * RADIUS_SLACK).collect();
    let start = (0..n)
        .find(|i| !below[*i] || edge[(*i + n - 1) % n] > 2.0 * half)
        .unwrap_or(0);
    let mut out: Vec<(f64, DVec2)> = Vec::new();
    let mut run: Option<usize> = None;
    for k in 0..n {
        let i = (start + k) % n;
        let joined = k > 0 && edge[(i + n - 1) % n] <= 2.0 * half;
        if (!below[i] || !joined)
            && let Some(b) = run.take()
        {
            out.push((radius[b], pts[b]));
        }
        if below[i] {
            run = Some(match run {
                Some(b) if radius[b] <= radius[i] => b,
                _ => i,
            });
        }
    }
    if let Some(b) = run {
        out.push((radius[b], pts[b]));
    }
    out
}

/// The tile a point lies in: the first whose bounds hold it.
fn tile_at(b: &Built, p: DVec2) -> Option<usize> {
    let bb = |i: usize| &b.layout.tiles[i].bbox;
    (0..b.layout.tiles.len()).find(|i| {
        let t = bb(*i);
        p.x >= t.min.x - 1e-6
            && p.x <= t.max.x + 1e-6
            && p.y >= t.min.y - 1e-6
            && p.y <= t.max.y + 1e-6
    })
}

/// A violation found in one piece of geometry, before it is placed.
type Found = (Kind, f64, f64, &'static str, DVec2, String, String);

/// The checks that look at one tile's (or one merged region's) polygons
/// alone: thickness, narrow holes, radius and island area.
fn local_checks(region: &[Polygon], limits: &Limits, stroked: bool, stroke_w: f64) -> Vec<Found> {
    let mut found: Vec<Found> = Vec::new();
    let mut push = |kind, measured: f64, limit, unit, at: DVec2, message: String, fix: String| {
        found.push((kind, measured, limit, unit, at, message, fix));
    };
    let g = limits.min_gap;
    // thickness
    let t = limits.min_thickness;
    for (w, at) in narrow_parts(region, t) {
        let fix = if stroked && stroke_w < t {
            format!("stroke width to {t} mm (now {stroke_w} mm)")
        } else {
            format!("widen this part to {t} mm, or scale the motif up")
        };
        push(
            Kind::Thickness,
            w,
            t,
            "mm",
            at,
            format!("a part thinner than {t} mm (at most {w:.3} mm across)"),
            fix,
        );
    }

    // holes narrower than the gap
    for poly in region {
        for h in &poly.holes {
            let hole = Polygon {
                outer: h.iter().rev().copied().collect(),
                holes: Vec::new(),
            };
            for (w, at) in narrow_parts(std::slice::from_ref(&hole), g) {
                push(
                    Kind::Gap,
                    w,
                    g,
                    "mm",
                    at,
                    format!("an opening {w:.3} mm across, narrower than {g} mm"),
                    format!("open it to {g} mm (fewer or smaller units), or close it up"),
                );
            }
            if hole.area_mm2() > 0.0 && narrow_whole(&hole, g) {
                let at = crate::geom::triangulate::centroid(&hole);
                let w = inscribed_width(&hole, g);
                push(
                    Kind::Gap,
                    w,
                    g,
                    "mm",
                    at,
                    format!("a hole {w:.3} mm across, narrower than {g} mm"),
                    format!("open it to {g} mm (fewer or smaller units), or close it up"),
                );
            }
        }
    }

    // radius
    let r = limits.min_radius;
    for poly in region {
        for ring in poly.rings() {
            for (rr, at) in tight_bends(ring, r) {
                push(
                    Kind::Radius,
                    rr,
                    r,
                    "mm",
                    at,
                    format!("the outline bends with a radius of {rr:.3} mm"),
                    format!("fillet to {r} mm (primitive fillet, or round the crossing)"),
                );
            }
        }
    }

    // islands too small to anchor
    let amin = limits.min_island_area;
    for poly in region {
        let a = poly.area_mm2();
        if a < amin {
            push(
                Kind::Island,
                a,
                amin,
                "mm²",
                crate::geom::triangulate::centroid(poly),
                format!("an island of {a:.3} mm² is too small to anchor in the fabric"),
                format!("join it to its neighbours or grow it to {amin} mm²"),
            );
        }
    }

    found
}

/// Tiles that are translated copies of one another, grouped: each group's
/// representative (a tile index, or `None` for the merged region when
/// tiles touch) and every member with its offset from it.
#[allow(clippy::type_complexity)]
fn tile_groups(b: &Built) -> Vec<(Option<usize>, Vec<(Option<usize>, DVec2)>)> {
    if b.layout.is_merged() {
        return vec![(None, vec![(None, DVec2::ZERO)])];
    }
    let mut groups: Vec<(Option<usize>, Vec<(Option<usize>, DVec2)>)> = Vec::new();
    let mut index: crate::geom::hash::FastMap<(u64, u64, bool), usize> = Default::default();
    for (i, t) in b.layout.tiles.iter().enumerate() {
        if t.clipped {
            groups.push((Some(i), vec![(Some(i), DVec2::ZERO)]));
            continue;
        }
        let key = (
            t.rotation.rem_euclid(360.0).to_bits(),
            t.scale.to_bits(),
            t.mirrored,
        );
        match index.get(&key) {
            Some(&g) => {
                let rep = groups[g].0.unwrap_or(i);
                let d = t.center - b.layout.tiles[rep].center;
                groups[g].1.push((Some(i), d));
            }
            None => {
                index.insert(key, groups.len());
                groups.push((Some(i), vec![(Some(i), DVec2::ZERO)]));
            }
        }
    }
    groups
}

/// Check a built design. `mesh` (its relief) gives the footprint for the
/// bed check; without it the layout's bounds are used.
pub fn check(p: &Pattern, b: &Built, mesh: Option<&Mesh>, limits: &Limits) -> Report {
    let region: Vec<Polygon> = b.layout.polygons().cloned().collect();
    let mut v: Vec<Violation> = Vec::new();
    let stroked = b
        .motif
        .shapes
        .iter()
        .any(|s| s.paint.mode == PaintMode::Stroke);
    let stroke_w = b
        .motif
        .shapes
        .iter()
        .filter(|s| s.paint.mode == PaintMode::Stroke)
        .map(|s| s.paint.width)
        .fold(f64::INFINITY, f64::min);

    // thickness, narrow holes, radius and islands, once per distinct tile
    let groups = tile_groups(b);
    for (rep, members) in &groups {
        let polys: Vec<Polygon> = match rep {
            Some(t) => b.layout.tiles[*t].polygons.clone(),
            None => region.clone(),
        };
        for (kind, measured, limit, unit, at, message, fix) in
            local_checks(&polys, limits, stroked, stroke_w)
        {
            for (tile, d) in members {
                v.push(Violation {
                    kind,
                    measured,
                    limit,
                    unit,
                    at: [at.x + d.x, at.y + d.y],
                    tile: tile.or_else(|| tile_at(b, at)),
                    message: message.clone(),
                    fix: fix.clone(),
                });
            }
        }
    }
    let mut push = |kind, measured: f64, limit, unit, at: DVec2, message: String, fix: String| {
        v.push(Violation {
            kind,
            measured,
            limit,
            unit,
            at: [at.x, at.y],
            tile: tile_at(b, at),
            message,
            fix,
        });
    };

    // gaps between islands
    let g = limits.min_gap;
    let mut order: Vec<usize> = (0..region.len()).collect();
    let boxes: Vec<BBox> = region.iter().map(|p| p.bbox()).collect();
    order.sort_by(|a, b| boxes[*a].min.x.total_cmp(&boxes[*b].min.x));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].min.x > boxes[i].max.x + g {
                break;
            }
            if boxes[j].min.y > boxes[i].max.y + g || boxes[i].min.y > boxes[j].max.y + g {
                continue;
            }
            if let Some((d, pa, pb)) = closest(&region[i], &region[j], g) {
                let at = (pa + pb) * 0.5;
                let seam = tile_at(b, pa) != tile_at(b, pb);
                push(
                    Kind::Gap,
                    d,
                    g,
                    "mm",
                    at,
                    format!(
                        "two islands {d:.3} mm apart{}",
                        if seam { " across a tile seam" } else { "" }
                    ),
                    if seam {
                        format!(
                            "raise gap to {} mm",
                            ((p.tiling.gap + g - d) * 10.0 - 1e-6).ceil() / 10.0
                        )
                    } else {
                        format!("move the shapes apart to {g} mm, or let them overlap")
                    },
                );
            }
        }
    }
    // relief height against the layer height
    let lh = limits.layer_height;
    let heights: Vec<(usize, f64)> = b
        .layout
        .tiles
        .iter()
        .enumerate()
        .map(|(i, t)| (i, t.height.unwrap_or(p.relief.height)))
        .collect();
    for (i, h) in &heights {
        if *h < 2.0 * lh {
            let c = b.layout.tiles[*i].center;
            push(
                Kind::Height,
                *h,
                2.0 * lh,
                "mm",
                c,
                format!("a relief {h} mm high is less than two {lh} mm layers"),
                format!("height to {} mm", 2.0 * lh),
            );
        }
    }

    // overhang of lofts that widen upwards
    if p.relief.kind == ReliefKind::Loft && p.relief.top_scale.is_some_and(|s| s > 1.0) {
        let s = p.relief.top_scale.unwrap_or(1.0);
        for (i, t) in b.layout.tiles.iter().enumerate() {
            let h = t.height.unwrap_or(p.relief.height);
            for poly in &t.polygons {
                let c = crate::geom::triangulate::centroid(poly);
                let (reach, at) = poly
                    .outer
                    .iter()
                    .map(|q| q.to_mm())
                    .map(|q| (q.distance(c), q))
                    .fold((0.0, c), |a, x| if x.0 > a.0 { x } else { a });
                let angle = ((s - 1.0) * reach / h).atan().to_degrees();
                if angle > limits.max_overhang {
                    let smax = 1.0 + h * limits.max_overhang.to_radians().tan() / reach;
                    push(
                        Kind::Overhang,
                        angle,
                        limits.max_overhang,
                        "°",
                        at,
                        format!("tile {i} leans out {angle:.1}° from vertical"),
                        format!("top_scale to {smax:.2} or less"),
                    );
                }
            }
        }
    }

    // the bed
    let (lo, hi) = match mesh {
        Some(m) if !m.vertices.is_empty() => {
            let (a, b) = m.bbox();
            (a.truncate(), b.truncate())
        }
        _ => {
            let bb = region.iter().fold(BBox::EMPTY, |a, q| a.union(&q.bbox()));
            let margin = if p.relief.base == BaseMode::None {
                0.0
            } else {
                crate::relief::BASE_MARGIN
            };
            (bb.min - DVec2::splat(margin), bb.max + DVec2::splat(margin))
        }
    };
    let size = hi - lo;
    let bed = DVec2::from(limits.bed);
    // the slicer's own test: centred on the bed, not turned
    if !crate::profile::fits_bed(limits.bed, size) {
        let over = (size.x - bed.x).max(size.y - bed.y);
        push(
            Kind::Bed,
            size.x.max(size.y),
            bed.x.max(bed.y),
            "mm",
            (lo + hi) * 0.5,
            format!(
                "the print is {:.1} × {:.1} mm, larger than the {:.0} × {:.0} mm bed of {}",
                size.x, size.y, bed.x, bed.y, limits.printer
            ),
            if size.x <= bed.y && size.y <= bed.x {
                "turned 90° it would fit: swap the fabric's width and height, or a larger printer"
                    .to_string()
            } else {
                format!("a smaller fabric (by {over:.1} mm) or a larger printer")
            },
        );
    }
    v.sort_by(|a, b| {
        (a.kind as u8)
            .cmp(&(b.kind as u8))
            .then(a.measured.total_cmp(&b.measured))
    });
    Report {
        limits: limits.clone(),
        violations: v,
    }
}

/// True for a polygon shorter than `limit` across (so below the corner
/// filter of [`narrow_parts`]) that an erosion by half the limit removes.
fn narrow_whole(poly: &Polygon, limit: f64) -> bool {
    let b = poly.bbox();
    b.size().length() < limit
        && clip::offset_polygons(std::slice::from_ref(poly), -limit * 0.5 * (1.0 - 1e-3)).is_empty()
}

/// Twice the largest inscribed radius of a polygon, by bisection up to
/// half of `limit`.
fn inscribed_width(poly: &Polygon, limit: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, limit * 0.5);
    for _ in 0..12 {
        let mid = 0.5 * (lo + hi);
        if area(&clip::offset_polygons(std::slice::from_ref(poly), -mid)) > 1e-6 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    2.0 * lo
}
