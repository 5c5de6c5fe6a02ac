//! Spatial grids over the plane: items bucketed in square cells, and a
//! region's outline edges, for the nearest-neighbour searches and the
//! travel checks of the slicer's ordering.

use glam::DVec2;

use super::poly::BBox;

/// Items bucketed in square cells over the cells' bounding range, each
/// cell a slice in the items' order: the ordering's nearest-neighbour
/// searches and the travel checks look up many cells each, where a hash
/// map's lookups cost more than the rest.
pub(crate) struct Cells<T> {
    lo: (i64, i64),
    w: i64,
    h: i64,
    /// Each cell's items, as ranges into `items`.
    start: Vec<u32>,
    /// The end of each cell's items still there ([`Cells::remove`]).
    live: Vec<u32>,
    items: Vec<T>,
}

impl<T: Copy> Cells<T> {
    pub(crate) fn new(entries: &[((i64, i64), T)]) -> Cells<T> {
        let (mut lo, mut hi) = ((i64::MAX, i64::MAX), (i64::MIN, i64::MIN));
        for ((x, y), _) in entries {
            lo = (lo.0.min(*x), lo.1.min(*y));
            hi = (hi.0.max(*x), hi.1.max(*y));
        }
        if entries.is_empty() {
            lo = (0, 0);
            hi = (-1, -1);
        }
        let (w, h) = (hi.0 - lo.0 + 1, hi.1 - lo.1 + 1);
        let n = (w * h).max(0) as usize;
        let index = |(x, y): (i64, i64)| ((y - lo.1) * w + (x - lo.0)) as usize;
        let mut count = vec![0u32; n + 1];
        for (c, _) in entries {
            count[index(*c) + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut items: Vec<Option<T>> = vec![None; entries.len()];
        for (c, t) in entries {
            let k = index(*c);
            items[fill[k] as usize] = Some(*t);
            fill[k] += 1;
        }
        Cells {
            lo,
            w,
            h,
            live: count[1..].to_vec(),
            start: count,
            items: items.into_iter().flatten().collect(),
        }
    }

    pub(crate) fn cell(&self, x: i64, y: i64) -> Option<usize> {
        let (cx, cy) = (x - self.lo.0, y - self.lo.1);
        (cx >= 0 && cy >= 0 && cx < self.w && cy < self.h).then(|| (cy * self.w + cx) as usize)
    }

    /// The items of cell (x, y) still there.
    pub(crate) fn get(&self, x: i64, y: i64) -> &[T] {
        match self.cell(x, y) {
            Some(k) => &self.items[self.start[k] as usize..self.live[k] as usize],
            None => &[],
        }
    }
}

impl<T: Copy + PartialEq> Cells<T> {
    /// Take `t` out of cell (x, y), so that searches no longer pass it.
    pub(crate) fn remove(&mut self, x: i64, y: i64, t: T) {
        let Some(k) = self.cell(x, y) else { return };
        let (a, b) = (self.start[k] as usize, self.live[k] as usize);
        if let Some(j) = self.items[a..b].iter().position(|&u| u == t) {
            self.items.swap(a + j, b - 1);
            self.live[k] -= 1;
        }
    }
}

/// Closed rings' edges bucketed on a grid: which edges a segment crosses,
/// for the travel checks of the slicer's ordering.
pub(crate) struct EdgeGrid {
    rings: Vec<Vec<DVec2>>,
    cell: f64,
    /// (ring, edge) by cell.
    cells: Cells<(u32, u32)>,
}

/// An edge a segment crosses: its ring and edge (from point `edge` to
/// the next), where along the segment (0..1), and the point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Crossing {
    pub ring: usize,
    pub edge: usize,
    pub t: f64,
    pub at: DVec2,
}

impl EdgeGrid {
    pub(crate) fn new(rings: Vec<Vec<DVec2>>, cell: f64) -> EdgeGrid {
        let mut entries = Vec::new();
        for (k, r) in rings.iter().enumerate() {
            for i in 0..r.len() {
                let (a, b) = (r[i], r[next(i, r.len())]);
                let (lo, hi) = (a.min(b), a.max(b));
                for x in cell_of(lo.x, cell)..=cell_of(hi.x, cell) {
                    for y in cell_of(lo.y, cell)..=cell_of(hi.y, cell) {
                        entries.push(((x, y), (k as u32, i as u32)));
                    }
                }
            }
        }
        EdgeGrid {
            rings,
            cell,
            cells: Cells::new(&entries),
        }
    }

    /// The rings' points, mm.
    pub(crate) fn ring(&self, k: usize) -> &[DVec2] {
        &self.rings[k]
    }

    /// Every edge the segment a–b crosses, in order along it.
    pub(crate) fn crossings(&self, a: DVec2, b: DVec2) -> Vec<Crossing> {
        let (lo, hi) = (a.min(b), a.max(b));
        let mut out: Vec<Crossing> = Vec::new();
        let c = self.cell;
        for x in cell_of(lo.x, c)..=cell_of(hi.x, c) {
            for y in cell_of(lo.y, c)..=cell_of(hi.y, c) {
                for &(k, i) in self.cells.get(x, y) {
                    let (k, i) = (k as usize, i as usize);
                    let r = &self.rings[k];
                    let (p, q) = (r[i], r[next(i, r.len())]);
                    // (an edge in several cells is found once)
                    if !segment_cross(a, b, p, q) || out.iter().any(|o| o.ring == k && o.edge == i)
                    {
                        continue;
                    }
                    let (d, e) = (b - a, q - p);
                    let den = d.perp_dot(e);
                    let t = if den == 0.0 {
                        0.0
                    } else {
                        (p - a).perp_dot(e) / den
                    };
                    out.push(Crossing {
                        ring: k,
                        edge: i,
                        t,
                        at: a + d * t,
                    });
                }
            }
        }
        out.sort_by(|x, y| x.t.total_cmp(&y.t));
        out
    }

    /// Whether the segment a–b crosses any edge.
    pub(crate) fn crosses(&self, a: DVec2, b: DVec2) -> bool {
        let (lo, hi) = (a.min(b), a.max(b));
        let c = self.cell;
        for x in cell_of(lo.x, c)..=cell_of(hi.x, c) {
            for y in cell_of(lo.y, c)..=cell_of(hi.y, c) {
                for &(k, i) in self.cells.get(x, y) {
                    let r = &self.rings[k as usize];
                    let i = i as usize;
                    if segment_cross(a, b, r[i], r[next(i, r.len())]) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The point after `i` of a ring of `n` (a division is dearer than a
/// travel check's other work on an edge).
fn next(i: usize, n: usize) -> usize {
    if i + 1 == n { 0 } else { i + 1 }
}

/// The cell `v` falls in along an axis of `cell`-sized cells: `(v /
/// cell).floor() as i64`, without the library call (a travel check
/// takes four).
pub(crate) fn cell_of(v: f64, cell: f64) -> i64 {
    let x = v / cell;
    // toward zero (saturating, and 0 for NaN), then down a cell below
    // zero unless whole; exact, as every number from 2⁵³ up is whole
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

pub(crate) fn segment_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let o = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - p);
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0)
}

/// The cells of the square ring `r` cells out from (cx, cy), the cell
/// itself for r = 0, column by column: a nearest search looks at the
/// rings outwards until what it found is nearer than the next ring.
pub(crate) fn ring_cells(cx: i64, cy: i64, r: i64) -> impl Iterator<Item = (i64, i64)> {
    (cx - r..=cx + r)
        .flat_map(move |x| (cy - r..=cy + r).map(move |y| (x, y)))
        .filter(move |&(x, y)| (x - cx).abs() == r || (y - cy).abs() == r)
}

/// The nearest of a grid's items to `at`, by squared distance `dist`
/// (`None` for an item to pass over), searching the rings of `cell`-sized
/// cells outwards until what it found is nearer than the next ring, or
/// `rings` rings are searched. Of two equally near items the one
/// `better` prefers wins. Returns the nearest found and whether it is
/// sure to be the nearest of all (false when the search stopped at
/// `rings` first).
pub(crate) fn nearest<T: Copy>(
    cells: &Cells<T>,
    cell: f64,
    at: DVec2,
    rings: i64,
    dist: impl Fn(T) -> Option<f64>,
    better: impl Fn(T, T) -> bool,
) -> (Option<(f64, T)>, bool) {
    let (cx, cy) = (cell_of(at.x, cell), cell_of(at.y, cell));
    let mut best: Option<(f64, T)> = None;
    for r in 0..=rings {
        for (x, y) in ring_cells(cx, cy, r) {
            for &t in cells.get(x, y) {
                let Some(d) = dist(t) else { continue };
                if best.is_none_or(|(bd, bt)| d < bd || (d == bd && better(t, bt))) {
                    best = Some((d, t));
                }
            }
        }
        // an item in no cell searched yet is at least r cells away
        if best.is_some_and(|(d, _)| d.sqrt() <= r as f64 * cell) {
            return (best, true);
        }
    }
    (best, false)
}

/// Boxes taken nearest first: [`Boxes::take_nearest`] hands out the box
/// nearest a point (the lowest index among equals: a point inside nested
/// boxes is at distance 0 from all of them) and takes it out. The boxes
/// are bucketed by every cell they cover; a search looks a few rings of
/// cells out and scans all that are left only when none is that near.
pub(crate) struct Boxes {
    boxes: Vec<BBox>,
    /// None for a few boxes, which a search scans.
    cells: Option<Cells<usize>>,
    used: Vec<bool>,
    left: usize,
}

/// The cell size of [`Boxes`], mm, and how many rings a search looks at
/// before it scans every box left.
const BOX_CELL: f64 = 2.0;
const BOX_RINGS: i64 = 6;
/// At most this many boxes are scanned, not bucketed: a search of the
/// cells looks at up to 169 of them.
const BOX_SCAN: usize = 16;

impl Boxes {
    pub(crate) fn new(boxes: Vec<BBox>) -> Boxes {
        let cells = (boxes.len() > BOX_SCAN).then(|| {
            let mut entries = Vec::new();
            for (k, b) in boxes.iter().enumerate() {
                for (x, y) in box_cells(b) {
                    entries.push(((x, y), k));
                }
            }
            Cells::new(&entries)
        });
        Boxes {
            cells,
            used: vec![false; boxes.len()],
            left: boxes.len(),
            boxes,
        }
    }

    pub(crate) fn get(&self, k: usize) -> &BBox {
        &self.boxes[k]
    }

    /// The box nearest `at`, taken out; none when all are taken.
    pub(crate) fn take_nearest(&mut self, at: DVec2) -> Option<usize> {
        if self.left == 0 {
            return None;
        }
        let dist = |k: usize| {
            let b = &self.boxes[k];
            at.clamp(b.min, b.max).distance_squared(at)
        };
        let (mut best, sure) = match &self.cells {
            Some(cells) => nearest(
                cells,
                BOX_CELL,
                at,
                BOX_RINGS,
                |k: usize| (!self.used[k]).then(|| dist(k)),
                |k, bk| k < bk,
            ),
            None => (None, false),
        };
        if !sure {
            for k in (0..self.boxes.len()).filter(|&k| !self.used[k]) {
                let d = dist(k);
                if best.is_none_or(|(bd, bk)| d < bd || (d == bd && k < bk)) {
                    best = Some((d, k));
                }
            }
        }
        let (_, k) = best?;
        self.used[k] = true;
        self.left -= 1;
        if let Some(cells) = &mut self.cells {
            for (x, y) in box_cells(&self.boxes[k]) {
                cells.remove(x, y, k);
            }
        }
        Some(k)
    }
}

/// The cells of [`Boxes`] a box covers.
fn box_cells(b: &BBox) -> impl Iterator<Item = (i64, i64)> {
    let (x0, x1, y0, y1) = (
        cell_of(b.min.x, BOX_CELL),
        cell_of(b.max.x, BOX_CELL),
        cell_of(b.min.y, BOX_CELL),
        cell_of(b.max.y, BOX_CELL),
    );
    (x0..=x1).flat_map(move |x| (y0..=y1).map(move |y| (x, y)))
}

#[cfg(test)]
mod tests {
    use super::{cell_of, ring_cells};
    use crate::testing::Xorshift;

    #[test]
    fn a_cell_is_the_floor_of_the_quotient() {
        let mut rng = Xorshift(0x9e37_79b9_7f4a_7c15);
        let mut vs = vec![
            0.0,
            -0.0,
            -1.0,
            -1e-300,
            2.5,
            -2.5,
            9.3e18,
            -9.3e18,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for k in 0..100_000 {
            let v = rng.centred() * 10f64.powi(k % 9);
            // and the cells' edges and their neighbours
            let e = v.round();
            vs.extend([v, e, e.next_up(), e.next_down()]);
        }
        for v in vs {
            for cell in [1.0, 0.5, 2.0, 0.3, 7.0] {
                assert_eq!(
                    cell_of(v, cell),
                    (v / cell).floor() as i64,
                    "{v:e} / {cell}"
                );
            }
        }
    }

    #[test]
    fn a_ring_is_its_border_column_by_column() {
        assert_eq!(ring_cells(3, 4, 0).collect::<Vec<_>>(), [(3, 4)]);
        let one: Vec<_> = ring_cells(0, 0, 1).collect();
        assert_eq!(
            one,
            [
                (-1, -1),
                (-1, 0),
                (-1, 1),
                (0, -1),
                (0, 1),
                (1, -1),
                (1, 0),
                (1, 1)
            ]
        );
        // a ring r out holds 8r cells
        assert_eq!(ring_cells(5, -2, 4).count(), 32);
    }
}
