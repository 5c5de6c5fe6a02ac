//! Gap g: holes whose empty space is narrower than g (the opening of the
//! hole), and islands closer than g (exact closest points between their
//! outlines, inside a tile and across tile seams).

use glam::DVec2;

use super::thickness::narrow_parts;
use super::{Kind, Violation};
use crate::geom::clip;
use crate::geom::grid::cell_of;
use crate::geom::measure::{area, under_half};
use crate::geom::poly::{BBox, Polygon};

/// The openings of one tile's holes narrower than `g`.
pub fn holes(region: &[Polygon], g: f64) -> Vec<Violation> {
    let mut found = Vec::new();
    let fix = || format!("open it to {g} mm (fewer or smaller units), or close it up");
    for poly in region {
        for h in &poly.holes {
            let hole = Polygon {
                outer: h.iter().rev().copied().collect(),
                holes: Vec::new(),
            };
            for (w, at) in narrow_parts(std::slice::from_ref(&hole), g) {
                found.push(Violation::new(
                    Kind::Gap,
                    (w, g, "mm"),
                    at,
                    format!("an opening {w:.3} mm across, narrower than {g} mm"),
                    fix(),
                ));
            }
            if hole.area_mm2() > 0.0 && narrow_whole(&hole, g) {
                let at = crate::geom::triangulate::centroid(&hole);
                let w = inscribed_width(&hole, g);
                found.push(Violation::new(
                    Kind::Gap,
                    (w, g, "mm"),
                    at,
                    format!("a hole {w:.3} mm across, narrower than {g} mm"),
                    fix(),
                ));
            }
        }
    }
    found
}

/// Islands of the whole layout closer than `g`; `tile_at` tells a pair
/// across a tile seam, whose fix is the tiling's gap (now `tiling_gap`).
pub fn islands(
    region: &[Polygon],
    g: f64,
    tiling_gap: f64,
    tile_at: impl Fn(DVec2) -> Option<usize>,
) -> Vec<Violation> {
    let mut found = Vec::new();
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
                let seam = tile_at(pa) != tile_at(pb);
                found.push(Violation::new(
                    Kind::Gap,
                    (d, g, "mm"),
                    (pa + pb) * 0.5,
                    format!(
                        "two islands {d:.3} mm apart{}",
                        if seam { " across a tile seam" } else { "" }
                    ),
                    if seam {
                        format!(
                            "raise gap to {} mm",
                            ((tiling_gap + g - d) * 10.0 - crate::geom::tol::ON_STEP).ceil() / 10.0
                        )
                    } else {
                        format!("move the shapes apart to {g} mm, or let them overlap")
                    },
                ));
            }
        }
    }
    found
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
    // b's segments on a grid of cells `limit` wide, so that each of a's
    // meets only those within reach (interlocking tiles' boxes overlap
    // nearly whole, and every pair would be quadratic)
    let cell = limit.max(0.01);
    let span = |lo: DVec2, hi: DVec2| {
        let (i0, j0) = (cell_of(lo.x, cell), cell_of(lo.y, cell));
        let (i1, j1) = (cell_of(hi.x, cell), cell_of(hi.y, cell));
        (i0..=i1).flat_map(move |i| (j0..=j1).map(move |j| (i, j)))
    };
    let mut grid: crate::geom::hash::FastMap<(i64, i64), Vec<usize>> = Default::default();
    for (k, (q0, q1)) in sb.iter().enumerate() {
        for c in span(q0.min(*q1), q0.max(*q1)) {
            grid.entry(c).or_default().push(k);
        }
    }
    let mut seen = vec![usize::MAX; sb.len()];
    // the nearest pair, and of equally near ones the first in order
    let mut best: Option<(f64, DVec2, DVec2)> = None;
    let mut first = (usize::MAX, usize::MAX);
    for (n, (p0, p1)) in sa.iter().enumerate() {
        let r = DVec2::splat(limit);
        for c in span(p0.min(*p1) - r, p0.max(*p1) + r) {
            for &k in grid.get(&c).map_or(&[][..], Vec::as_slice) {
                if seen[k] == n {
                    continue;
                }
                seen[k] = n;
                let (q0, q1) = sb[k];
                let (pa, pb) = segment_closest(*p0, *p1, q0, q1);
                let d = pa.distance(pb);
                if d < limit && best.is_none_or(|x| d < x.0 || (d == x.0 && (n, k) < first)) {
                    best = Some((d, pa, pb));
                    first = (n, k);
                }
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

/// True for a polygon shorter than `limit` across (so below the corner
/// filter of [`narrow_parts`]) that an erosion by half the limit removes.
fn narrow_whole(poly: &Polygon, limit: f64) -> bool {
    let b = poly.bbox();
    b.size().length() < limit
        && clip::offset_polygons(std::slice::from_ref(poly), -under_half(limit)).is_empty()
}

/// Twice the largest inscribed radius of a polygon, by bisection up to
/// half of `limit`.
fn inscribed_width(poly: &Polygon, limit: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, limit * 0.5);
    for _ in 0..12 {
        let mid = 0.5 * (lo + hi);
        if area(&clip::offset_polygons(std::slice::from_ref(poly), -mid))
            > crate::geom::tol::NO_AREA_MM2
        {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    2.0 * lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::rect;

    /// A 20 × 20 mm plate with a `w` × 10 mm slot in its middle.
    fn slotted(w: f64) -> Polygon {
        let mut p = rect(0.0, 0.0, 20.0, 20.0);
        let slot = rect(10.0 - w / 2.0, 5.0, w, 10.0);
        p.holes.push(slot.outer.iter().rev().copied().collect());
        p
    }

    #[test]
    fn a_slot_under_the_gap_fires_and_one_at_it_does_not() {
        let v = holes(&[slotted(0.8)], 1.0);
        assert_eq!(v.len(), 1, "{v:?}");
        // the opening's width, to (g/2)/256 below
        assert!(
            v[0].measured <= 0.8 && v[0].measured > 0.79,
            "{}",
            v[0].measured
        );
        assert!(holes(&[slotted(1.0)], 1.0).is_empty());
    }

    #[test]
    fn islands_closer_than_the_gap_are_measured_exactly() {
        // two 5 mm squares with 0.6 mm between them: the closest points are
        // (5, y) and (5.6, y), so the gap reads 0.6 and sits at x = 5.3
        let region = [rect(0.0, 0.0, 5.0, 5.0), rect(5.6, 0.0, 5.0, 5.0)];
        let v = islands(&region, 1.0, 2.0, |_| Some(0));
        assert_eq!(v.len(), 1);
        assert!((v[0].measured - 0.6).abs() < 1e-9);
        assert!((v[0].at[0] - 5.3).abs() < 1e-9);
        assert_eq!(
            v[0].fix,
            "move the shapes apart to 1 mm, or let them overlap"
        );
        // across a tile seam the fix is the tiling's gap: 0.6 + (1 - 0.6)
        // = 1.0 mm, rounded up to a tenth
        let v = islands(&region, 1.0, 0.6, |p| Some((p.x > 5.3) as usize));
        assert_eq!(v[0].fix, "raise gap to 1 mm");
        assert!(v[0].message.ends_with("across a tile seam"));
        // 1 mm apart meets the limit
        let apart = [rect(0.0, 0.0, 5.0, 5.0), rect(6.0, 0.0, 5.0, 5.0)];
        assert!(islands(&apart, 1.0, 2.0, |_| Some(0)).is_empty());
    }
}
