//! Rings in groups that lie apart: every ring whose bounding box meets
//! (or touches) the box of another ring of its group, and so on, so that
//! no ring of one group can share a point with a ring of another. A
//! boolean of the whole set is then the booleans of the groups side by
//! side, each on its own and all of them at once: the section of a
//! garment panel is a thousand tiles, and one sweep over all of them
//! holds every tile of a row in its active list at every scan line.

use super::clip;
use super::poly::{Polygon, Ring, ring_area2};
use crate::units::IPoint;

/// A ring's bounds, µm (both corners inside).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IBox {
    pub min: IPoint,
    pub max: IPoint,
}

impl IBox {
    /// The bounds of `r`; none for a ring with no points.
    pub fn of(r: &[IPoint]) -> Option<IBox> {
        let first = *r.first()?;
        let mut b = IBox {
            min: first,
            max: first,
        };
        for p in &r[1..] {
            b.min.x = b.min.x.min(p.x);
            b.min.y = b.min.y.min(p.y);
            b.max.x = b.max.x.max(p.x);
            b.max.y = b.max.y.max(p.y);
        }
        Some(b)
    }

    /// Whether the two boxes share a point (touching counts).
    pub fn meets(&self, o: &IBox) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }
}

/// How many cells, per box, the grid of [`groups`] may have: a box as
/// big as the whole set covers every cell.
const CELLS_PER_BOX: i64 = 4;

/// The indices of `boxes` in groups that lie apart (see the module
/// notes): each group in the boxes' order, the groups in the order of
/// their first box. Boxes are found to meet through a grid of cells
/// about twice the mean box's side, each cell's boxes swept along x.
pub fn groups(boxes: &[IBox]) -> Vec<Vec<u32>> {
    let n = boxes.len();
    if n == 0 {
        return Vec::new();
    }
    let mut all = boxes[0];
    let mut side = 0i128;
    for b in boxes {
        all.min.x = all.min.x.min(b.min.x);
        all.min.y = all.min.y.min(b.min.y);
        all.max.x = all.max.x.max(b.max.x);
        all.max.y = all.max.y.max(b.max.y);
        side += i128::from((b.max.x - b.min.x).max(b.max.y - b.min.y));
    }
    let mut cell = (2 * side / n as i128).max(1) as i64;
    let span = |c: i64| {
        (
            (all.max.x - all.min.x) / c + 1,
            (all.max.y - all.min.y) / c + 1,
        )
    };
    // (coarser cells where the boxes would be spread over too many)
    while {
        let (w, h) = span(cell);
        w.saturating_mul(h) > CELLS_PER_BOX * n as i64 + 16
    } {
        cell = cell.saturating_mul(2);
    }
    let cell_of = |p: IPoint| ((p.x - all.min.x) / cell, (p.y - all.min.y) / cell);
    let mut entries = Vec::with_capacity(n);
    for (k, b) in boxes.iter().enumerate() {
        let (lo, hi) = (cell_of(b.min), cell_of(b.max));
        for x in lo.0..=hi.0 {
            for y in lo.1..=hi.1 {
                entries.push(((x, y), k as u32));
            }
        }
    }
    let cells = super::grid::Cells::new(&entries);
    let mut sets = super::sets::Sets::new(n);
    let (w, h) = span(cell);
    let mut here: Vec<u32> = Vec::new();
    let mut open: Vec<u32> = Vec::new();
    for x in 0..w {
        for y in 0..h {
            here.clear();
            here.extend_from_slice(cells.get(x, y));
            if here.len() < 2 {
                continue;
            }
            here.sort_unstable_by_key(|&k| (boxes[k as usize].min.x, k));
            open.clear();
            for &k in &here {
                let b = &boxes[k as usize];
                open.retain(|&j| boxes[j as usize].max.x >= b.min.x);
                for &j in &open {
                    if boxes[j as usize].meets(b) {
                        sets.join(j, k);
                    }
                }
                open.push(k);
            }
        }
    }
    let mut group_of: Vec<u32> = vec![u32::MAX; n];
    let mut out: Vec<Vec<u32>> = Vec::new();
    for k in 0..n as u32 {
        let r = sets.root(k) as usize;
        if group_of[r] == u32::MAX {
            group_of[r] = out.len() as u32;
            out.push(Vec::new());
        }
        out[group_of[r] as usize].push(k);
    }
    out
}

/// [`clip::union_rings`] for many rings that mostly lie apart (the
/// section of a panel of tiles). The [`groups`] that lie apart are
/// unioned on their own, in parallel, in batches of `APART_BATCH`
/// points or more; the outers are then put in the order one sweep over
/// all of them would give (`swept_first`). So the polygons are those of
/// `union_rings`, in its order (a test and every fixture's section hold
/// it to that), in a third of its time on one core: one sweep holds every
/// tile of a row in its active list at every scan line.
pub fn union(rings: &[Ring]) -> Vec<Polygon> {
    use rayon::prelude::*;
    if rings.iter().map(Vec::len).sum::<usize>() < 4 * APART_BATCH {
        return clip::union_rings(rings);
    }
    let boxes: Vec<IBox> = rings.iter().filter_map(|r| IBox::of(r)).collect();
    if boxes.len() != rings.len() {
        return clip::union_rings(rings);
    }
    let groups = groups(&boxes);
    if groups.len() < 2 {
        return clip::union_rings(rings);
    }
    let mut batches: Vec<Vec<u32>> = vec![Vec::new()];
    let mut points = 0;
    for g in groups {
        if points >= APART_BATCH {
            batches.push(Vec::new());
            points = 0;
        }
        points += g.iter().map(|&k| rings[k as usize].len()).sum::<usize>();
        if let Some(b) = batches.last_mut() {
            b.extend(g);
        }
    }
    let parts: Vec<Vec<Ring>> = batches
        .par_iter()
        .map(|b| clip::union_unnested(b.iter().map(|&k| &rings[k as usize])))
        .collect();
    let (mut rings, holes): (Vec<Ring>, Vec<Ring>) =
        parts.into_iter().flatten().partition(|r| ring_area2(r) > 0);
    rings.sort_by_cached_key(swept_first);
    rings.extend(holes);
    clip::nest(rings)
}

/// Where clipper's sweep first meets a ring, as the order of its outputs:
/// the sweep runs from the greatest y down and along x, numbers each
/// output ring where it starts one, and a ring made of several keeps the
/// first of their numbers. So one union's outers come in the order of
/// their highest point (the least x of those as high), which this key
/// sorts by.
fn swept_first(r: &Ring) -> (i64, i64) {
    let top = r.iter().map(|p| p.y).max().unwrap_or(0);
    let x = r
        .iter()
        .filter(|p| p.y == top)
        .map(|p| p.x)
        .min()
        .unwrap_or(0);
    (-top, x)
}

/// The points [`union`] gives one union at least.
const APART_BATCH: usize = 4096;

#[cfg(test)]
mod tests {
    use super::{APART_BATCH, IBox, groups, union};
    use crate::testing::Xorshift;
    use crate::units::IPoint;

    fn square(x: i64, y: i64, s: i64) -> IBox {
        IBox {
            min: IPoint::new(x, y),
            max: IPoint::new(x + s, y + s),
        }
    }

    /// The groups by testing every pair, for comparison.
    fn by_pairs(boxes: &[IBox]) -> Vec<Vec<u32>> {
        let n = boxes.len();
        let mut group: Vec<usize> = (0..n).collect();
        loop {
            let mut changed = false;
            for i in 0..n {
                for j in 0..n {
                    if boxes[i].meets(&boxes[j]) && group[j] < group[i] {
                        group[i] = group[j];
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        let mut out: Vec<Vec<u32>> = Vec::new();
        let mut first: Vec<Option<usize>> = vec![None; n];
        for (k, &g) in group.iter().enumerate() {
            let at = *first[g].get_or_insert_with(|| {
                out.push(Vec::new());
                out.len() - 1
            });
            out[at].push(k as u32);
        }
        out
    }

    #[test]
    fn boxes_that_meet_or_touch_are_grouped_and_the_rest_kept_apart() {
        // a row of squares 10 apart, one bridge over the first two, one
        // square touching the third at a corner, a big box over the last
        // few and a lone one far off
        let mut boxes: Vec<IBox> = (0..8).map(|i| square(i * 20, 0, 10)).collect();
        boxes.push(square(5, 2, 15));
        boxes.push(square(50, 10, 4));
        boxes.push(IBox {
            min: IPoint::new(118, -50),
            max: IPoint::new(300, 50),
        });
        boxes.push(square(10_000, 10_000, 1));
        let g = groups(&boxes);
        assert_eq!(g, by_pairs(&boxes));
        assert_eq!(g[0], [0, 1, 8]);
        assert_eq!(g[1], [2, 9]);
        assert_eq!(g.last().map(Vec::as_slice), Some(&[11][..]));
        assert_eq!(groups(&[]), Vec::<Vec<u32>>::new());
    }

    #[test]
    fn random_boxes_group_as_a_test_of_every_pair_does() {
        let mut rng = Xorshift(0x2545_f491_4f6c_dd1d);
        let mut next = |m: i64| (rng.next() % m as u64) as i64;
        for round in 0..40 {
            let n = 1 + next(120) as usize;
            let spread = 200 + 50 * round;
            let boxes: Vec<IBox> = (0..n)
                .map(|_| {
                    let (x, y) = (next(spread), next(spread));
                    IBox {
                        min: IPoint::new(x, y),
                        max: IPoint::new(
                            x + next(60),
                            y + next(if round % 3 == 0 { 400 } else { 30 }),
                        ),
                    }
                })
                .collect();
            assert_eq!(groups(&boxes), by_pairs(&boxes), "round {round}");
        }
    }

    #[test]
    fn rings_unioned_a_group_at_a_time_are_the_one_union_in_its_order() {
        use crate::geom::poly::ring_from_mm;
        // a 14 × 14 grid of tiles, each four turned squares of 48 points
        // about a square hole; the tiles of one row touch, so that they
        // make one group, and the rest lie apart
        let square = |c: glam::DVec2, half: f64, turn: f64, reverse: bool| {
            let mut pts = Vec::new();
            for side in 0..4 {
                let (a, b) = (
                    glam::DVec2::from_angle(turn + side as f64 * std::f64::consts::FRAC_PI_2),
                    glam::DVec2::from_angle(turn + (side + 1) as f64 * std::f64::consts::FRAC_PI_2),
                );
                for k in 0..12 {
                    let t = k as f64 / 12.0;
                    pts.push(c + (a + (b - a) * t) * half * std::f64::consts::SQRT_2);
                }
            }
            if reverse {
                pts.reverse();
            }
            ring_from_mm(&pts)
        };
        let mut rings = Vec::new();
        for i in 0..14 {
            for j in 0..14 {
                let pitch = if j == 5 { 10.0 } else { 13.0 };
                let c = glam::DVec2::new(i as f64 * pitch, j as f64 * 13.0);
                for k in 0..4 {
                    rings.push(square(c, 4.0 - 0.3 * k as f64, 0.2 * k as f64, false));
                }
                rings.push(square(c, 1.0, 0.0, true));
            }
        }
        let boxes: Vec<_> = rings.iter().filter_map(|r| IBox::of(r)).collect();
        assert!(rings.iter().map(Vec::len).sum::<usize>() >= 4 * APART_BATCH);
        assert_eq!(groups(&boxes).len(), 14 * 13 + 1);
        let (apart, whole) = (union(&rings), crate::geom::clip::union_rings(&rings));
        assert_eq!(apart.len(), 14 * 13 + 1);
        assert_eq!(apart, whole);
    }
}
