//! The clipper2 boundary. Everything that crosses it is integer micrometres
//! ([`crate::units::Micro`]); offsets are given in millimetres.
//!
//! Clipper2 rounds offset arcs with a tolerance of 1/500 of the offset, which
//! is about 50 segments per full turn whatever the radius.

use clipper2::{Clipper, EndType, FillRule, JoinType, Path, Paths, Point, inflate};
use glam::DVec2;

use super::poly::{BBox, Inside, Polygon, Ring, point_in_ring, ring_area2, ring_bbox, same_within};
use crate::units::{IPoint, Micro};

/// How stroke corners are joined.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Join {
    Round,
    Miter,
}

words!(Join { Round = "round", Miter = "miter" });

/// Clipper2's miter limit (a ratio of the offset) is scaled like a length by
/// the crate, so it is handed over pre-divided. 2.0 is Clipper2's default.
const MITER_LIMIT: f64 = 2.0 / crate::units::UM_PER_MM;

fn to_paths<'a>(rings: impl IntoIterator<Item = &'a Ring>) -> Paths<Micro> {
    Paths::new(
        rings
            .into_iter()
            .map(|r| Path::new(r.iter().map(|p| Point::from_scaled(p.x, p.y)).collect()))
            .collect(),
    )
}

fn from_paths(p: Paths<Micro>) -> Vec<Ring> {
    p.iter()
        .map(|path| {
            path.iter()
                .map(|q| IPoint::new(q.x_scaled(), q.y_scaled()))
                .collect::<Ring>()
        })
        .filter(|r: &Ring| r.len() >= 3)
        .collect()
}

fn polygon_rings(polys: &[Polygon]) -> impl Iterator<Item = &Ring> {
    polys.iter().flat_map(|p| p.rings())
}

#[derive(Clone, Copy)]
enum Op {
    Union,
    Intersect,
    Difference,
}

/// One clipper2 boolean on rings; a failed operation gives nothing.
fn boolean<'a>(
    subject: impl IntoIterator<Item = &'a Ring>,
    clip: impl IntoIterator<Item = &'a Ring>,
    op: Op,
    fill: FillRule,
) -> Vec<Ring> {
    let c = Clipper::<_, Micro>::new()
        .add_subject(to_paths(subject))
        .add_clip(to_paths(clip));
    let out = match op {
        Op::Union => c.union(fill),
        Op::Intersect => c.intersect(fill),
        Op::Difference => c.difference(fill),
    };
    from_paths(out.unwrap_or_else(|_| Paths::new(Vec::new())))
}

/// Union of rings under the non-zero rule, nested into polygons.
pub fn union_rings(rings: &[Ring]) -> Vec<Polygon> {
    if rings.is_empty() {
        return Vec::new();
    }
    nest(union_unnested(rings))
}

/// The rings of the union of `rings` under the non-zero rule, as clipper
/// gives them (not yet [nested](nest)).
pub(crate) fn union_unnested<'a>(rings: impl IntoIterator<Item = &'a Ring>) -> Vec<Ring> {
    boolean(rings, [], Op::Union, FillRule::NonZero)
}

/// The work of one sweep over `rings` (a union, say), counted as the
/// edges the sweep holds at each of its scan lines, summed: every edge
/// counts once for each distinct vertex height it spans. Clipper's sweep
/// takes time in proportion to it (the edges in its active list at each
/// scan line), so many long nested rings cost far more than their vertex
/// count says.
pub fn sweep_cost(rings: &[&Ring]) -> u64 {
    let mut ys: Vec<i64> = rings.iter().copied().flatten().map(|p| p.y).collect();
    ys.sort_unstable();
    ys.dedup();
    let mut cost = 0u64;
    for r in rings {
        for (i, a) in r.iter().enumerate() {
            let b = &r[(i + 1) % r.len()];
            // (the scan lines strictly inside the edge's span, and one)
            let (lo, hi) = (a.y.min(b.y), a.y.max(b.y));
            let n = ys.partition_point(|&y| y < hi) - ys.partition_point(|&y| y < lo);
            cost = cost.saturating_add(n as u64 + 1);
        }
    }
    cost
}

/// Union of polygons with holes (outers counter-clockwise, holes clockwise).
pub fn union_polygons(polys: &[Polygon]) -> Vec<Polygon> {
    if polys.is_empty() {
        return Vec::new();
    }
    nest(boolean(
        polygon_rings(polys),
        [],
        Op::Union,
        FillRule::Positive,
    ))
}

/// Intersection of polygons with a region given as polygons.
pub fn intersect(polys: &[Polygon], region: &[Polygon]) -> Vec<Polygon> {
    if polys.is_empty() || region.is_empty() {
        return Vec::new();
    }
    nest(boolean(
        polygon_rings(polys),
        polygon_rings(region),
        Op::Intersect,
        FillRule::Positive,
    ))
}

/// `polys` minus `region`, as polygons.
pub fn difference(polys: &[Polygon], region: &[Polygon]) -> Vec<Polygon> {
    if polys.is_empty() {
        return Vec::new();
    }
    nest(boolean(
        polygon_rings(polys),
        polygon_rings(region),
        Op::Difference,
        FillRule::Positive,
    ))
}

/// Polygons grown (delta > 0) or shrunk by `delta` mm with round joins,
/// unioned again.
pub fn offset_polygons(polys: &[Polygon], delta: f64) -> Vec<Polygon> {
    let rings: Vec<Ring> = polygon_rings(polys).cloned().collect();
    union_rings(&offset_rings(&rings, delta))
}

/// Rings offset together by `delta` mm with mitred joins (limit 2):
/// straight wall loops for the slicer, without the arc points round joins
/// add at every corner. Clipper's offset unions its result itself.
fn inflate_miter<'a>(rings: impl IntoIterator<Item = &'a Ring>, delta: f64) -> Vec<Ring> {
    from_paths(inflate(
        to_paths(rings),
        delta,
        JoinType::Miter,
        EndType::Polygon,
        MITER_LIMIT,
    ))
}

/// The polygons of `a` in groups that meet the same polygons of `b` (by
/// overlapping boxes), each group with the indices of those: a sweep over
/// `b` sorted by the left edge of its boxes. Groups come in the order of
/// their first polygon.
fn partners(a: &[Polygon], b: &[Polygon]) -> Vec<(Vec<usize>, Vec<usize>)> {
    let mut bb: Vec<(BBox, usize)> = b.iter().enumerate().map(|(i, p)| (p.bbox(), i)).collect();
    bb.sort_by(|x, y| x.0.min.x.total_cmp(&y.0.min.x));
    let widest = bb
        .iter()
        .map(|(x, _)| x.max.x - x.min.x)
        .fold(0.0, f64::max);
    let mut groups: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
    let mut by_key: std::collections::HashMap<Vec<usize>, usize> = Default::default();
    for (i, p) in a.iter().enumerate() {
        let pb = p.bbox();
        let from = bb.partition_point(|(x, _)| x.min.x < pb.min.x - widest);
        let mut near: Vec<usize> = bb[from..]
            .iter()
            .take_while(|(x, _)| x.min.x <= pb.max.x)
            .filter(|(x, _)| x.overlaps(&pb))
            .map(|(_, k)| *k)
            .collect();
        near.sort_unstable();
        let g = match by_key.get(&near) {
            Some(&g) => g,
            None => {
                by_key.insert(near.clone(), groups.len());
                groups.push((Vec::new(), near));
                groups.len() - 1
            }
        };
        groups[g].0.push(i);
    }
    groups
}

/// Polygons that agree within this many µm are taken as equal by
/// [`intersect_each`] and [`difference_each`]: more than twice the
/// slicer's thinning tolerance, since two thinnings of one outline may
/// each move it that far.
pub const SAME_UM: i64 = 5;

/// One boolean per group of [`partners`]: `polys` against `region` a part
/// at a time. `alone` keeps a polygon that meets nothing, `equal` one
/// that equals a polygon it meets (else each goes).
fn each(polys: &[Polygon], region: &[Polygon], op: Op, alone: bool, equal: bool) -> Vec<Polygon> {
    let mut out = Vec::new();
    for (group, near) in partners(polys, region) {
        let mut rest: Vec<&Polygon> = Vec::with_capacity(group.len());
        for &i in &group {
            let p = &polys[i];
            if near.is_empty() {
                if alone {
                    out.push(p.clone());
                }
            } else if near.iter().any(|&k| same_within(p, &region[k], SAME_UM)) {
                if equal {
                    out.push(p.clone());
                }
            } else {
                rest.push(p);
            }
        }
        if !rest.is_empty() {
            out.extend(nest(boolean(
                rest.into_iter().flat_map(|p| p.rings()),
                near.iter().flat_map(|&k| region[k].rings()),
                op,
                FillRule::Positive,
            )));
        }
    }
    out
}

/// [`intersect`] a part at a time: each group of polygons of `polys` that
/// meet the same polygons of `region` (by their boxes) against only those.
/// The polygons of each argument must not overlap one another, as no
/// clipper result's do; then the answer is the same, and much quicker for
/// many separate parts, since each sweep holds the edges of one part, not
/// of a whole row of them. A polygon that equals one of `region` within
/// [`SAME_UM`] is kept as it is, without a boolean.
pub fn intersect_each(polys: &[Polygon], region: &[Polygon]) -> Vec<Polygon> {
    each(polys, region, Op::Intersect, false, true)
}

/// [`difference`] a part at a time, as [`intersect_each`] does; a polygon
/// that meets nothing in `region` is kept as it is, and one equal to a
/// polygon of `region` within [`SAME_UM`] goes.
pub fn difference_each(polys: &[Polygon], region: &[Polygon]) -> Vec<Polygon> {
    each(polys, region, Op::Difference, true, false)
}

/// Whether two regions (each of polygons that do not overlap) agree
/// polygon by polygon within [`SAME_UM`].
pub fn same_region(a: &[Polygon], b: &[Polygon]) -> bool {
    // (the layers of a prism are the first one's copies: 0.17 s of
    // matching on a 32 x 32 panel, where a comparison of the points is
    // quick)
    a == b
        || a.len() == b.len()
            && partners(a, b).iter().all(|(group, near)| {
                group
                    .iter()
                    .all(|&i| near.iter().any(|&k| same_within(&a[i], &b[k], SAME_UM)))
            })
}

/// Each polygon offset on its own with mitred joins (`inflate_miter`),
/// by `delta` mm. The polygons must not overlap. Shrunk (delta < 0), the
/// results are disjoint and equal those of offsetting all together;
/// grown, neighbours' results may overlap, which is harmless where they
/// only serve as the clip of a boolean (non-zero and positive fills count
/// overlaps once).
pub fn offset_each_miter(polys: &[Polygon], delta: f64) -> Vec<Polygon> {
    polys
        .iter()
        .flat_map(|p| nest(inflate_miter(p.rings(), delta)))
        .collect()
}

/// Area in mm² of `polys` outside `region`.
pub fn area_outside(polys: &[Polygon], region: &[Polygon]) -> f64 {
    if polys.is_empty() {
        return 0.0;
    }
    boolean(
        polygon_rings(polys),
        polygon_rings(region),
        Op::Difference,
        FillRule::Positive,
    )
    .iter()
    .map(|r| super::poly::ring_area_mm2(r))
    .sum()
}

/// The area covered by a stroke of `width` mm along a polyline in mm.
/// Closed polylines give a band (outer ring and hole); open ones get round
/// or butt ends to match the join.
pub fn stroke(pts: &[DVec2], closed: bool, width: f64, join: Join) -> Vec<Ring> {
    if pts.len() < 2 || width <= 0.0 {
        return Vec::new();
    }
    let path: Paths<Micro> = Paths::new(vec![Path::new(
        pts.iter().map(|p| Point::new(p.x, p.y)).collect(),
    )]);
    let (jt, et) = match (join, closed) {
        (Join::Round, true) => (JoinType::Round, EndType::Joined),
        (Join::Miter, true) => (JoinType::Miter, EndType::Joined),
        (Join::Round, false) => (JoinType::Round, EndType::Round),
        (Join::Miter, false) => (JoinType::Miter, EndType::Butt),
    };
    from_paths(inflate(path, width * 0.5, jt, et, MITER_LIMIT))
}

/// A closed polyline in mm grown (delta > 0) or shrunk by `delta` mm with
/// round joins.
pub fn offset_polygon(pts: &[DVec2], delta: f64) -> Vec<Ring> {
    let path: Paths<Micro> = Paths::new(vec![Path::new(
        pts.iter().map(|p| Point::new(p.x, p.y)).collect(),
    )]);
    from_paths(inflate(
        path,
        delta,
        JoinType::Round,
        EndType::Polygon,
        MITER_LIMIT,
    ))
}

/// Rings (outers counter-clockwise, holes clockwise) grown or shrunk
/// together by `delta` mm with round joins.
pub fn offset_rings(rings: &[Ring], delta: f64) -> Vec<Ring> {
    from_paths(inflate(
        to_paths(rings),
        delta,
        JoinType::Round,
        EndType::Polygon,
        MITER_LIMIT,
    ))
}

/// Drop the micrometre slivers that offsetting leaves: a vertex goes when
/// it lies within `eps` µm of the line through its neighbours and one of
/// its edges is shorter than ten times that. Long edges and arcs are left
/// alone (unlike Clipper2's simplify, which erodes arcs next to long edges).
fn drop_slivers(r: &Ring, eps: i64) -> Ring {
    let mut v = r.clone();
    loop {
        let n = v.len();
        if n < 4 {
            return v;
        }
        let short = (10 * eps) as f64;
        let mut keep = vec![true; n];
        let mut changed = false;
        for i in 0..n {
            let (a, p, b) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
            // never two neighbours in one pass: each is judged by the line
            // through the other, and together they can cut a corner off
            // (the last vertex's next is the first, judged already)
            if !keep[(i + n - 1) % n] || !keep[(i + 1) % n] {
                continue;
            }
            let (ab, ap) = (
                ((b.x - a.x) as f64, (b.y - a.y) as f64),
                ((p.x - a.x) as f64, (p.y - a.y) as f64),
            );
            let len = ab.0.hypot(ab.1);
            let dist = if len > 0.0 {
                (ab.0 * ap.1 - ab.1 * ap.0).abs() / len
            } else {
                ap.0.hypot(ap.1)
            };
            let e1 = ap.0.hypot(ap.1);
            let e2 = ((b.x - p.x) as f64).hypot((b.y - p.y) as f64);
            if dist <= eps as f64 && e1.min(e2) < short {
                keep[i] = false;
                changed = true;
            }
        }
        if !changed {
            return v;
        }
        v = v
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(q, _)| *q)
            .collect();
    }
}

/// [`offset_rings`] with offsetting's micrometre slivers removed and the
/// result unioned, so it is simple again. For rings that only the relief
/// stage sees (cavities).
pub fn offset_rings_clean(rings: &[Ring], delta: f64, eps_um: i64) -> Vec<Polygon> {
    let grown: Vec<Ring> = offset_rings(rings, delta)
        .iter()
        .map(|r| drop_slivers(r, eps_um))
        .filter(|r| r.len() >= 3)
        .collect();
    union_rings(&grown)
}

/// How far apart rings that touch at a point are pulled by [`tidy`], mm.
pub const UNTOUCH: f64 = 0.001;

/// Polygons made fit for triangulating and walling. Where a polygon's
/// rings meet at a point (a hole touching the outer or another hole, or a
/// ring touching itself, at a vertex or on an edge), the material around that point is two wedges
/// joined at a point, which no manifold mesh can share: such a polygon is
/// shrunk by [`UNTOUCH`] (1 µm), which parts the wedges. Repeated and
/// collinear points are then dropped. Polygons without contacts are
/// returned exactly.
pub fn tidy(polys: Vec<Polygon>) -> Vec<Polygon> {
    let mut out = Vec::with_capacity(polys.len());
    for p in polys {
        if super::poly::rings_touch(&p) {
            let rings: Vec<Ring> = p.rings().cloned().collect();
            out.extend(nest(offset_rings(&rings, -UNTOUCH)));
        } else {
            out.push(p);
        }
    }
    super::poly::clean_polygons(&mut out);
    out
}

/// Sort rings from a clipper result into polygons: counter-clockwise rings
/// are outers, clockwise ones holes, each hole given to the smallest outer
/// that contains it.
pub fn nest(rings: Vec<Ring>) -> Vec<Polygon> {
    let mut outers: Vec<(Ring, i128, BBox)> = Vec::new();
    let mut holes: Vec<Ring> = Vec::new();
    for r in rings {
        let a = ring_area2(&r);
        if a > 0 {
            let b = ring_bbox(&r);
            outers.push((r, a, b));
        } else if a < 0 {
            holes.push(r);
        }
    }
    // smallest first, so the first container found is the innermost
    outers.sort_by_key(|o| o.1);
    let mut polys: Vec<Polygon> = outers
        .iter()
        .map(|(r, _, _)| Polygon {
            outer: r.clone(),
            holes: Vec::new(),
        })
        .collect();
    if outers.is_empty() {
        return polys;
    }
    let cells = OuterCells::new(&outers);
    for h in holes {
        let hb = ring_bbox(&h);
        let owner = cells.around(hb.min).iter().map(|&i| i as usize).find(|&i| {
            let (r, _, b) = &outers[i];
            b.contains_box(&hb)
                && h.iter()
                    .map(|p| point_in_ring(*p, r))
                    .find(|s| *s != Inside::On)
                    .is_none_or(|s| s == Inside::In)
        });
        if let Some(i) = owner {
            polys[i].holes.push(h);
        }
    }
    polys
}

/// The outers of [`nest`] by the cells of a grid their bounds cover, each
/// cell's in the outers' order (smallest first): an outer that holds a
/// hole covers the cell of the hole's lowest corner, so that cell's
/// outers are the only ones to try, and the first of them that holds it
/// is the one a search of them all would find. A section of a garment
/// panel has a thousand tiles' outers and fifty thousand holes.
struct OuterCells {
    cells: super::grid::Cells<u32>,
    lo: DVec2,
    size: f64,
}

impl OuterCells {
    fn new(outers: &[(Ring, i128, BBox)]) -> OuterCells {
        let mut all = BBox::EMPTY;
        for (_, _, b) in outers {
            all.add(b.min);
            all.add(b.max);
        }
        // about twice as many cells along each side as the outers' square
        // root: four cells for each outer
        let across = ((outers.len() as f64).sqrt() * 2.0).ceil().max(1.0);
        let mut grid = OuterCells {
            cells: super::grid::Cells::new(&[]),
            lo: all.min,
            size: (all.size().max_element() / across).max(1e-3),
        };
        let mut entries = Vec::new();
        for (i, (_, _, b)) in outers.iter().enumerate() {
            let (a, z) = (grid.key(b.min), grid.key(b.max));
            for y in a.1..=z.1 {
                for x in a.0..=z.0 {
                    entries.push(((x, y), i as u32));
                }
            }
        }
        grid.cells = super::grid::Cells::new(&entries);
        grid
    }

    fn key(&self, q: DVec2) -> (i64, i64) {
        (
            ((q.x - self.lo.x) / self.size).floor() as i64,
            ((q.y - self.lo.y) / self.size).floor() as i64,
        )
    }

    /// The outers whose bounds cover the cell of `q`, in order.
    fn around(&self, q: DVec2) -> &[u32] {
        let (x, y) = self.key(q);
        self.cells.get(x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(x: f64, y: f64, s: f64) -> Vec<DVec2> {
        vec![
            DVec2::new(x, y),
            DVec2::new(x + s, y),
            DVec2::new(x + s, y + s),
            DVec2::new(x, y + s),
        ]
    }

    #[test]
    fn each_hole_goes_to_the_smallest_outer_that_holds_it() {
        use crate::geom::poly::ring_from_mm;
        let ccw = |x: f64, y: f64, s: f64| ring_from_mm(&sq(x, y, s));
        let cw = |x: f64, y: f64, s: f64| {
            let mut r = ccw(x, y, s);
            r.reverse();
            r
        };
        // a 6 × 6 grid of 3 mm squares inside a 30 mm one, itself inside a
        // 40 mm one: a hole in each small square, holes between them in the
        // 30 mm square, one in the 40 mm square's margin, and one on a
        // small square's corner cell that no outer holds
        let mut rings = vec![ccw(-5.0, -5.0, 40.0), ccw(0.0, 0.0, 30.0)];
        for i in 0..6 {
            for j in 0..6 {
                let (x, y) = (1.0 + 5.0 * i as f64, 1.0 + 5.0 * j as f64);
                rings.push(ccw(x, y, 3.0));
                rings.push(cw(x + 1.0, y + 1.0, 1.0));
                rings.push(cw(x + 3.3, y + 3.3, 0.5));
            }
        }
        rings.push(cw(-4.0, -4.0, 2.0));
        rings.push(cw(50.0, 50.0, 1.0));
        let polys = nest(rings);
        assert_eq!(polys.len(), 38);
        // smallest first: the small squares, then the 30 mm, then the 40 mm
        for p in &polys[..36] {
            assert_eq!(p.holes.len(), 1);
            assert!(ring_bbox(&p.outer).contains_box(&ring_bbox(&p.holes[0])));
        }
        assert_eq!(polys[36].holes.len(), 36);
        assert_eq!(polys[37].holes.len(), 1);
        assert_eq!(ring_bbox(&polys[37].holes[0]).min, DVec2::new(-4.0, -4.0));
    }

    #[test]
    fn slivers_go_but_a_corner_beside_one_stays() {
        // a wall's inward offset (µm) whose corner at (300, 23394) has a
        // 2 µm edge on its one side and an 11 mm edge on its other: each of
        // the two ends of that short edge lies within 2 µm of the line
        // through its neighbours, but dropping both cut the corner off,
        // 0.61 mm² of a 18.50 mm² cavity
        let ring: Ring = [
            (302, 23394),
            (408, 23416),
            (473, 23464),
            (531, 23563),
            (3369, 32299),
            (3381, 32410),
            (3356, 32487),
            (3282, 32569),
            (300, 34736),
            (300, 23394),
        ]
        .map(|(x, y)| IPoint::new(x, y))
        .to_vec();
        let before = super::super::poly::ring_area_mm2(&ring);
        let after = drop_slivers(&ring, 2);
        assert_eq!(after.len(), ring.len() - 1, "{after:?}");
        let lost = before - super::super::poly::ring_area_mm2(&after);
        // at most the sliver: half the long edge times the 2 µm
        assert!(lost.abs() < 0.5 * 11.342 * 0.002, "{lost} mm² lost");
    }

    #[test]
    fn miter_stroke_of_square_is_exact_band() {
        let rings = stroke(&sq(0.0, 0.0, 10.0), true, 2.0, Join::Miter);
        let polys = nest(rings);
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0].holes.len(), 1);
        // (s+w)^2 - (s-w)^2 = 4 s w
        assert!(
            (polys[0].area_mm2() - 80.0).abs() < 1e-6,
            "{}",
            polys[0].area_mm2()
        );
    }

    #[test]
    fn round_stroke_area_matches_minkowski_formula() {
        let polys = nest(stroke(&sq(0.0, 0.0, 10.0), true, 2.0, Join::Round));
        // 4 s w + (pi/4 - 1) w^2, minus the chord loss of ~50 segments/turn
        let exact = 80.0 + (std::f64::consts::FRAC_PI_4 - 1.0) * 4.0;
        let got = polys[0].area_mm2();
        assert!(got < exact && got > exact - 0.01, "{got} vs {exact}");
    }

    #[test]
    fn union_merges_overlaps_and_nesting_finds_holes() {
        let a = crate::geom::poly::ring_from_mm(&sq(0.0, 0.0, 10.0));
        let b = crate::geom::poly::ring_from_mm(&sq(5.0, 5.0, 10.0));
        let u = union_rings(&[a, b]);
        assert_eq!(u.len(), 1);
        assert!((u[0].area_mm2() - 175.0).abs() < 1e-9);
    }

    /// 4 × 3 square frames, each with two holes, in a row-major grid: the
    /// kind of region the slicer sees, many separate parts.
    fn frames(dx: f64, dy: f64) -> Vec<Polygon> {
        let mut rings = Vec::new();
        for i in 0..4 {
            for j in 0..3 {
                let (x, y) = (i as f64 * 12.0 + dx, j as f64 * 12.0 + dy);
                rings.push(crate::geom::poly::ring_from_mm(&sq(x, y, 10.0)));
                for k in 0..2 {
                    let mut h = crate::geom::poly::ring_from_mm(&sq(
                        x + 1.0 + k as f64 * 4.5,
                        y + 1.0,
                        3.5,
                    ));
                    h.reverse();
                    rings.push(h);
                }
            }
        }
        union_rings(&rings)
    }

    fn total(p: &[Polygon]) -> f64 {
        p.iter().map(Polygon::area_mm2).sum()
    }

    #[test]
    fn booleans_a_part_at_a_time_equal_the_whole_ones() {
        let a = frames(0.0, 0.0);
        assert_eq!(a.len(), 12);
        // overlapping its neighbours' boxes, so parts have several partners
        let b = frames(7.3, 5.1);
        let (whole, each) = (intersect(&a, &b), intersect_each(&a, &b));
        assert!(total(&whole) > 10.0);
        assert!((total(&whole) - total(&each)).abs() < 1e-6);
        assert_eq!(whole.len(), each.len());
        let (whole, each) = (difference(&a, &b), difference_each(&a, &b));
        assert!((total(&whole) - total(&each)).abs() < 1e-6);
        assert_eq!(whole.len(), each.len());
        // far apart: nothing in common, all kept
        let far = frames(500.0, 0.0);
        assert!(intersect_each(&a, &far).is_empty());
        assert_eq!(difference_each(&a, &far), a);
        // shrunk part by part: the same as shrunk together
        let whole = nest(inflate_miter(polygon_rings(&a), -0.3));
        let each = offset_each_miter(&a, -0.3);
        assert!((total(&whole) - total(&each)).abs() < 1e-6);
        assert_eq!(whole.len(), each.len());
    }

    #[test]
    fn nearly_equal_parts_skip_the_boolean() {
        let a = frames(0.0, 0.0);
        // 2 µm off: taken as equal, so kept exactly or removed exactly
        let near = frames(0.002, -0.002);
        assert_eq!(intersect_each(&a, &near), a);
        assert!(difference_each(&a, &near).is_empty());
        assert!(same_region(&a, &near));
        // 20 µm off: a real boolean, with slivers left over
        let off = frames(0.02, 0.0);
        assert!(!same_region(&a, &off));
        assert!(total(&intersect_each(&a, &off)) < total(&a) - 1e-3);
        assert!(!difference_each(&a, &off).is_empty());
        // a part missing: not the same region
        assert!(!same_region(&a, &a[1..]));
    }
}
