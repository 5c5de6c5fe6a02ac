//! Spatial grids over the plane: items bucketed in square cells, and a
//! region's outline edges, for the nearest-neighbour searches and the
//! travel checks of the slicer's ordering.

use glam::DVec2;

use super::poly::Polygon;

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

/// A layer's outline edges bucketed on a grid, for travel checks.
pub(crate) struct EdgeGrid {
    cell: f64,
    cells: Cells<(DVec2, DVec2)>,
}

impl EdgeGrid {
    pub(crate) fn new(region: &[Polygon], cell: f64) -> EdgeGrid {
        let mut entries = Vec::new();
        for r in region.iter().flat_map(|p| p.rings()) {
            for i in 0..r.len() {
                let (a, b) = (r[i].to_mm(), r[(i + 1) % r.len()].to_mm());
                let (lo, hi) = (a.min(b), b.max(a));
                for x in (lo.x / cell).floor() as i64..=(hi.x / cell).floor() as i64 {
                    for y in (lo.y / cell).floor() as i64..=(hi.y / cell).floor() as i64 {
                        entries.push(((x, y), (a, b)));
                    }
                }
            }
        }
        EdgeGrid {
            cell,
            cells: Cells::new(&entries),
        }
    }

    pub(crate) fn crosses(&self, a: DVec2, b: DVec2) -> bool {
        let (lo, hi) = (a.min(b), a.max(b));
        for x in (lo.x / self.cell).floor() as i64..=(hi.x / self.cell).floor() as i64 {
            for y in (lo.y / self.cell).floor() as i64..=(hi.y / self.cell).floor() as i64 {
                if self
                    .cells
                    .get(x, y)
                    .iter()
                    .any(|(c, d)| segment_cross(a, b, *c, *d))
                {
                    return true;
                }
            }
        }
        false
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
    let (cx, cy) = ((at.x / cell).floor() as i64, (at.y / cell).floor() as i64);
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

#[cfg(test)]
mod tests {
    use super::ring_cells;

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
