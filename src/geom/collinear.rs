//! Exact "which of these points lie on this segment" queries over a
//! point set in integer µm: where a triangulation's edge passes through
//! another vertex (a T-junction), or a ring's vertex lies on another's
//! edge.

use crate::geom::hash::FastMap;
use crate::units::IPoint;

fn gcd(mut a: i64, mut b: i64) -> i64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.abs()
}

/// The integer points of a segment are A + k·(dx, dy)/gcd(dx, dy): when
/// the gcd is small they are looked up one by one; otherwise the points
/// near the segment are found in a uniform grid, built once, and tested
/// exactly. (An index of lines per direction, which this replaced, grew
/// with every direction asked: a garment piece's plate, a triangulation
/// bridging 1,300 holes at as many angles, held 1.6 GB of them.)
pub struct PointIndex<'a> {
    pts: &'a [IPoint],
    at: FastMap<IPoint, usize>,
    grid: Option<Grid>,
}

/// The points by cell: a grid of `nx` × `ny` square cells of `cell` µm
/// from `min`, each cell's points (indices) in `items[start[c]..start[c
/// + 1]]`.
struct Grid {
    min: IPoint,
    cell: i64,
    nx: i64,
    ny: i64,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn new(pts: &[IPoint]) -> Grid {
        let (mut lo, mut hi) = (
            IPoint::new(i64::MAX, i64::MAX),
            IPoint::new(i64::MIN, i64::MIN),
        );
        for p in pts {
            lo = IPoint::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = IPoint::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let (w, h) = ((hi.x - lo.x).max(1) as f64, (hi.y - lo.y).max(1) as f64);
        // about one point a cell, were they spread evenly
        let n = pts.len().max(1) as f64;
        let cell = ((w * h / n).sqrt().ceil() as i64).max(1);
        let nx = (w as i64 / cell + 1).max(1);
        let ny = (h as i64 / cell + 1).max(1);
        let of = |p: &IPoint| ((p.y - lo.y) / cell * nx + (p.x - lo.x) / cell) as usize;
        let mut start = vec![0u32; (nx * ny) as usize + 1];
        for p in pts {
            start[of(p) + 1] += 1;
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; pts.len()];
        for (i, p) in pts.iter().enumerate() {
            let c = of(p);
            items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        Grid {
            min: lo,
            cell,
            nx,
            ny,
            start,
            items,
        }
    }

    /// Every point in a cell the segment a–b passes through (and, where
    /// it runs along a cell's edge, its neighbour's): a row at a time,
    /// the cells between where the segment enters and leaves the row.
    fn near(&self, a: IPoint, b: IPoint, mut each: impl FnMut(usize)) {
        let cy = |y: i64| ((y - self.min.y).div_euclid(self.cell)).clamp(0, self.ny - 1);
        let cx = |x: f64| {
            (((x - self.min.x as f64) / self.cell as f64).floor() as i64).clamp(0, self.nx - 1)
        };
        let (r0, r1) = (cy(a.y.min(b.y)), cy(a.y.max(b.y)));
        let (ylo, yhi) = (a.y.min(b.y) as f64, a.y.max(b.y) as f64);
        let x_at = |y: f64| {
            if b.y == a.y {
                a.x as f64
            } else {
                a.x as f64 + (b.x - a.x) as f64 * (y - a.y as f64) / (b.y - a.y) as f64
            }
        };
        for r in r0..=r1 {
            let y0 = (self.min.y + r * self.cell) as f64;
            let (s0, s1) = (y0.max(ylo), (y0 + self.cell as f64).min(yhi));
            let (xa, xb) = if b.y == a.y {
                (a.x.min(b.x) as f64, a.x.max(b.x) as f64)
            } else {
                let (p, q) = (x_at(s0), x_at(s1));
                (p.min(q), p.max(q))
            };
            // a cell's margin either side for the rounding of x
            let (c0, c1) = ((cx(xa) - 1).max(0), (cx(xb) + 1).min(self.nx - 1));
            for c in c0..=c1 {
                let k = (r * self.nx + c) as usize;
                for &i in &self.items[self.start[k] as usize..self.start[k + 1] as usize] {
                    each(i as usize);
                }
            }
        }
    }
}

impl<'a> PointIndex<'a> {
    pub fn new(pts: &'a [IPoint]) -> Self {
        let mut at: FastMap<IPoint, usize> = Default::default();
        for (i, p) in pts.iter().enumerate() {
            at.entry(*p).or_insert(i);
        }
        PointIndex {
            pts,
            at,
            grid: None,
        }
    }

    /// Indices of the points strictly inside segment a–b (not at a or b),
    /// ordered from a; of points that coincide, the first.
    pub fn on_segment(&mut self, pa: IPoint, pb: IPoint) -> Vec<usize> {
        let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
        let g = gcd(dx, dy);
        if g <= 1 {
            return Vec::new();
        }
        let (sx, sy) = (dx / g, dy / g);
        if g <= 64 {
            return (1..g)
                .filter_map(|k| {
                    self.at
                        .get(&IPoint::new(pa.x + k * sx, pa.y + k * sy))
                        .copied()
                })
                .collect();
        }
        let pts = self.pts;
        let grid = self.grid.get_or_insert_with(|| Grid::new(pts));
        let (dx, dy) = (dx as i128, dy as i128);
        let len2 = dx * dx + dy * dy;
        let mut hits: Vec<(i128, usize)> = Vec::new();
        grid.near(pa, pb, |i| {
            let q = pts[i];
            let (qx, qy) = ((q.x - pa.x) as i128, (q.y - pa.y) as i128);
            let t = qx * dx + qy * dy;
            if dx * qy - dy * qx == 0 && t > 0 && t < len2 {
                hits.push((t, i));
            }
        });
        hits.sort_unstable();
        hits.dedup_by_key(|h| h.0);
        hits.into_iter().map(|h| h.1).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every point strictly inside a segment, found one by one (the
    /// small-gcd path) and through the grid, against a plain scan.
    #[test]
    fn the_points_on_a_segment_are_found_exactly_whatever_its_direction() {
        // points on a 7 µm lattice, a few repeated, and a stray off it
        let mut pts: Vec<IPoint> = Vec::new();
        for j in 0..40 {
            for i in 0..40 {
                pts.push(IPoint::new(i * 7_000 + (j % 3), j * 7_000));
            }
        }
        pts.push(pts[41]);
        pts.push(IPoint::new(3_501, 3_499));
        let scan = |a: IPoint, b: IPoint| {
            let (dx, dy) = ((b.x - a.x) as i128, (b.y - a.y) as i128);
            let mut v: Vec<(i128, usize)> = Vec::new();
            for (i, q) in pts.iter().enumerate() {
                let (qx, qy) = ((q.x - a.x) as i128, (q.y - a.y) as i128);
                let t = qx * dx + qy * dy;
                if dx * qy - dy * qx == 0 && t > 0 && t < dx * dx + dy * dy {
                    v.push((t, i));
                }
            }
            v.sort_unstable();
            v.dedup_by_key(|h| h.0);
            v.into_iter().map(|h| h.1).collect::<Vec<usize>>()
        };
        let mut index = PointIndex::new(&pts);
        let mut found = 0;
        for (a, b) in [
            (0, 39),
            (0, 39 * 40),
            (0, 39 * 41),
            (39 * 40 + 39, 0),
            (5, 40 * 30 + 20),
            (3, 40 * 12 + 9),
            (40 * 39, 39),
            (1, 40 * 39 + 38),
        ] {
            let (pa, pb) = (pts[a], pts[b]);
            let got = index.on_segment(pa, pb);
            assert_eq!(got, scan(pa, pb), "{a} → {b}");
            found += got.len();
            // and backwards, ordered from the other end
            let mut back = index.on_segment(pb, pa);
            back.reverse();
            assert_eq!(back, got, "{b} → {a}");
        }
        assert!(found > 40, "the segments pass through points: {found}");
        // a short one, along a row
        let (pa, pb) = (IPoint::new(0, 0), IPoint::new(14_000, 0));
        assert_eq!(index.on_segment(pa, pb), vec![1]);
    }
}
