//! Polygons with holes in integer micrometres.

use glam::{DAffine2, DVec2};

use crate::units::{IPoint, um2_to_mm2};

/// A closed ring of micrometre points; the closing edge is implicit.
pub type Ring = Vec<IPoint>;

/// An outer ring (counter-clockwise) with its holes (clockwise).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Polygon {
    pub outer: Ring,
    pub holes: Vec<Ring>,
}

/// An axis-aligned box in millimetres. An empty box has `min > max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BBox {
    pub min: DVec2,
    pub max: DVec2,
}

impl Default for BBox {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl BBox {
    pub const EMPTY: BBox = BBox {
        min: DVec2::splat(f64::INFINITY),
        max: DVec2::splat(f64::NEG_INFINITY),
    };

    pub fn from_points<'a>(pts: impl IntoIterator<Item = &'a DVec2>) -> Self {
        let mut b = Self::EMPTY;
        for p in pts {
            b.add(*p);
        }
        b
    }

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y
    }

    pub fn add(&mut self, p: DVec2) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    pub fn union(&self, o: &BBox) -> BBox {
        BBox {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    pub fn size(&self) -> DVec2 {
        if self.is_empty() {
            DVec2::ZERO
        } else {
            self.max - self.min
        }
    }

    pub fn center(&self) -> DVec2 {
        (self.min + self.max) * 0.5
    }

    /// True when the interiors of the two boxes overlap.
    pub fn overlaps(&self, o: &BBox) -> bool {
        self.min.x < o.max.x && o.min.x < self.max.x && self.min.y < o.max.y && o.min.y < self.max.y
    }

    pub fn contains_point(&self, p: DVec2) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    pub fn contains_box(&self, o: &BBox) -> bool {
        o.min.x >= self.min.x
            && o.max.x <= self.max.x
            && o.min.y >= self.min.y
            && o.max.y <= self.max.y
    }

    pub fn corners(&self) -> [DVec2; 4] {
        [
            self.min,
            DVec2::new(self.max.x, self.min.y),
            self.max,
            DVec2::new(self.min.x, self.max.y),
        ]
    }
}

/// Twice the signed area of a ring in µm² (positive when counter-clockwise).
pub fn ring_area2(r: &[IPoint]) -> i128 {
    let n = r.len();
    let mut s: i128 = 0;
    for i in 0..n {
        let a = r[i];
        let b = r[(i + 1) % n];
        s += a.x as i128 * b.y as i128 - b.x as i128 * a.y as i128;
    }
    s
}

/// Signed area of a ring in mm².
pub fn ring_area_mm2(r: &[IPoint]) -> f64 {
    um2_to_mm2(ring_area2(r) as f64 * 0.5)
}

/// Perimeter of a closed ring in mm.
pub fn ring_perimeter_mm(r: &[IPoint]) -> f64 {
    let n = r.len();
    (0..n)
        .map(|i| {
            let a = r[i];
            let b = r[(i + 1) % n];
            ((b.x - a.x) as f64).hypot((b.y - a.y) as f64)
        })
        .sum::<f64>()
        / 1000.0
}

/// Bounding box of a ring in mm.
pub fn ring_bbox(r: &[IPoint]) -> BBox {
    let mut b = BBox::EMPTY;
    for p in r {
        b.add(p.to_mm());
    }
    b
}

/// Where a point lies relative to a ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inside {
    In,
    On,
    Out,
}

/// Point-in-ring by winding crossing, exact in integers.
pub fn point_in_ring(p: IPoint, r: &[IPoint]) -> Inside {
    point_in_edges(p, |_| r, (0..r.len()).map(|i| (0, i)))
}

/// [`point_in_ring`] over the edges `edges`, each (ring, i) of the rings
/// `rings` (edge i runs from point i to the next), crossings counted over
/// all of them: inside the outer ring and no hole where they are every
/// edge whose span of y holds `p.y` (as [`Located`] lists them) of a
/// polygon's rings. A point on any edge is on the polygon.
fn point_in_edges<'r>(
    p: IPoint,
    ring: impl Fn(usize) -> &'r [IPoint],
    edges: impl IntoIterator<Item = (usize, usize)>,
) -> Inside {
    let mut inside = false;
    for (k, i) in edges {
        let r = ring(k);
        let a = r[i];
        let b = r[(i + 1) % r.len()];
        // on-segment test
        let cross =
            (b.x - a.x) as i128 * (p.y - a.y) as i128 - (b.y - a.y) as i128 * (p.x - a.x) as i128;
        if cross == 0
            && p.x >= a.x.min(b.x)
            && p.x <= a.x.max(b.x)
            && p.y >= a.y.min(b.y)
            && p.y <= a.y.max(b.y)
        {
            return Inside::On;
        }
        if (a.y > p.y) != (b.y > p.y) {
            // x of the edge at p.y compared with p.x, without division
            let lhs = (p.x - a.x) as i128 * (b.y - a.y) as i128;
            let rhs = (b.x - a.x) as i128 * (p.y - a.y) as i128;
            let right = if b.y > a.y { lhs < rhs } else { lhs > rhs };
            if right {
                inside = !inside;
            }
        }
    }
    if inside { Inside::In } else { Inside::Out }
}

/// A polygon's edges (its outer ring's and its holes') sorted into
/// horizontal bands, so that a point is placed against the few edges of
/// its band, not all of them: [`Polygon::contains`] in time that grows
/// with neither the rings nor the holes. For the many points placed
/// against the same large parts (the paths of a layer of a garment
/// panel against its parts, the adhesion layer one part with a hole for
/// every opening of every tile). It holds no reference to the polygon,
/// so that it can be kept beside it (the layers of a run share one), and
/// is given the polygon again to place a point.
#[derive(Clone, Debug)]
pub struct Located {
    y0: i64,
    /// Band height, µm.
    h: i64,
    /// Each band's edges, (ring, edge): those whose span of y meets it.
    bands: Vec<Vec<(u32, u32)>>,
}

impl Located {
    /// About this many edges to a band.
    const EDGES_PER_BAND: usize = 4;

    pub fn new(poly: &Polygon) -> Located {
        let rings: Vec<&[IPoint]> = poly.rings().map(|r| r.as_slice()).collect();
        let (lo, hi) = poly
            .outer
            .iter()
            .fold((i64::MAX, i64::MIN), |(l, h), q| (l.min(q.y), h.max(q.y)));
        let edges: usize = rings.iter().map(|r| r.len()).sum();
        if poly.outer.is_empty() {
            return Located {
                y0: 0,
                h: 1,
                bands: Vec::new(),
            };
        }
        let count = (edges / Self::EDGES_PER_BAND).max(1) as i64;
        let h = ((hi - lo) / count + 1).max(1);
        let last = (hi - lo) / h;
        let mut bands = vec![Vec::new(); last as usize + 1];
        for (k, r) in rings.iter().enumerate() {
            let n = r.len();
            for i in 0..n {
                let (a, b) = (r[i], r[(i + 1) % n]);
                let band = |y: i64| ((y - lo) / h).clamp(0, last) as usize;
                let (ya, yb) = (a.y.min(b.y), a.y.max(b.y));
                for e in &mut bands[band(ya)..=band(yb)] {
                    e.push((k as u32, i as u32));
                }
            }
        }
        Located { y0: lo, h, bands }
    }

    /// [`Polygon::contains`] for `poly`, the polygon this was made of,
    /// whose holes lie apart inside its outer ring (as clipper leaves
    /// them).
    pub fn contains(&self, poly: &Polygon, p: IPoint) -> bool {
        if p.y < self.y0 {
            return false;
        }
        match self.bands.get(((p.y - self.y0) / self.h) as usize) {
            Some(edges) => {
                point_in_edges(
                    p,
                    |k| match k {
                        0 => &poly.outer,
                        _ => &poly.holes[k - 1],
                    },
                    edges.iter().map(|&(k, i)| (k as usize, i as usize)),
                ) != Inside::Out
            }
            None => false,
        }
    }
}

impl Polygon {
    /// Area in mm² (outer minus holes).
    pub fn area_mm2(&self) -> f64 {
        ring_area_mm2(&self.outer) + self.holes.iter().map(|h| ring_area_mm2(h)).sum::<f64>()
    }

    /// Total boundary length (outer and holes) in mm.
    pub fn perimeter_mm(&self) -> f64 {
        ring_perimeter_mm(&self.outer)
            + self.holes.iter().map(|h| ring_perimeter_mm(h)).sum::<f64>()
    }

    pub fn bbox(&self) -> BBox {
        ring_bbox(&self.outer)
    }

    pub fn vertex_count(&self) -> usize {
        self.outer.len() + self.holes.iter().map(Vec::len).sum::<usize>()
    }

    /// All rings, outer first.
    pub fn rings(&self) -> impl Iterator<Item = &Ring> {
        std::iter::once(&self.outer).chain(self.holes.iter())
    }

    /// True when the point is inside the polygon (on the boundary counts).
    pub fn contains(&self, p: IPoint) -> bool {
        match point_in_ring(p, &self.outer) {
            Inside::Out => false,
            Inside::On => true,
            Inside::In => self.holes.iter().all(|h| point_in_ring(p, h) != Inside::In),
        }
    }

    /// The polygon moved by an exact micrometre offset.
    pub fn translated(&self, d: IPoint) -> Polygon {
        let mv = |r: &Ring| {
            r.iter()
                .map(|p| IPoint::new(p.x + d.x, p.y + d.y))
                .collect()
        };
        Polygon {
            outer: mv(&self.outer),
            holes: self.holes.iter().map(mv).collect(),
        }
    }

    /// The polygon under an affine map given in millimetres. A reflection
    /// reverses the rings so that outers stay counter-clockwise.
    pub fn transformed(&self, m: &DAffine2) -> Polygon {
        let flip = m.matrix2.determinant() < 0.0;
        let mv = |r: &Ring| -> Ring {
            let mut out: Ring = r
                .iter()
                .map(|p| IPoint::from_mm(m.transform_point2(p.to_mm())))
                .collect();
            if flip {
                out.reverse();
            }
            out
        };
        Polygon {
            outer: mv(&self.outer),
            holes: self.holes.iter().map(mv).collect(),
        }
    }
}

/// Bounding box of a set of polygons in mm.
pub fn polygons_bbox(polys: &[Polygon]) -> BBox {
    polys.iter().fold(BBox::EMPTY, |b, p| b.union(&p.bbox()))
}

/// Convert a millimetre polyline to a ring.
pub fn ring_from_mm(pts: &[DVec2]) -> Ring {
    let mut r: Ring = Vec::with_capacity(pts.len());
    for p in pts {
        let q = IPoint::from_mm(*p);
        if r.last() != Some(&q) {
            r.push(q);
        }
    }
    if r.len() > 1 && r.first() == r.last() {
        r.pop();
    }
    r
}

pub use super::collinear::PointIndex;

/// True when the polygon's rings meet: a point repeated (in one ring or
/// two) or a vertex lying on an edge.
pub fn rings_touch(p: &Polygon) -> bool {
    let pts: Vec<IPoint> = p.rings().flatten().copied().collect();
    let mut seen = std::collections::HashSet::with_capacity(pts.len());
    if !pts.iter().all(|q| seen.insert(*q)) {
        return true;
    }
    let mut index = PointIndex::new(&pts);
    p.rings()
        .any(|r| (0..r.len()).any(|i| !index.on_segment(r[i], r[(i + 1) % r.len()]).is_empty()))
}

/// Drop repeated points and points exactly in line with their neighbours
/// (integer test), so every stage that walks a ring sees the same
/// vertices. Rings that collapse below three points are emptied.
pub fn clean_ring(r: &Ring) -> Ring {
    let mut v: Ring = r.clone();
    loop {
        let n = v.len();
        if n < 3 {
            return Vec::new();
        }
        let mut out: Ring = Vec::with_capacity(n);
        for i in 0..n {
            let (a, p, b) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
            let cross = (p.x - a.x) as i128 * (b.y - p.y) as i128
                - (p.y - a.y) as i128 * (b.x - p.x) as i128;
            if p != a && cross != 0 {
                out.push(p);
            }
        }
        if out.len() == n {
            return out;
        }
        v = out;
    }
}

/// Squared distance, µm², from `p` to the segment `a`–`b`.
fn seg_dist2(p: IPoint, a: IPoint, b: IPoint) -> f64 {
    let (dx, dy) = ((b.x - a.x) as f64, (b.y - a.y) as f64);
    let (px, py) = ((p.x - a.x) as f64, (p.y - a.y) as f64);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        ((px * dx + py * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (px - t * dx, py - t * dy);
    ex * ex + ey * ey
}

/// Douglas–Peucker on a closed ring: every dropped point lies within
/// `eps` µm of the ring that is left. The ring is split at its first point
/// and the point farthest from it. A ring that would fall below three
/// points is returned whole.
pub fn simplify_ring(r: &[IPoint], eps: i64) -> Ring {
    let n = r.len();
    if n < 4 || eps <= 0 {
        return r.to_vec();
    }
    let far = (1..n)
        .max_by_key(|&i| {
            let (dx, dy) = (r[i].x - r[0].x, r[i].y - r[0].y);
            dx as i128 * dx as i128 + dy as i128 * dy as i128
        })
        .unwrap_or(1);
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[far] = true;
    let e2 = (eps * eps) as f64;
    // spans of ring indices, the second running through the closing edge
    let mut stack = vec![(0, far), (far, n)];
    while let Some((i, j)) = stack.pop() {
        let (a, b) = (r[i], r[j % n]);
        let mut best = (0.0, 0);
        for (k, &p) in r.iter().enumerate().take(j).skip(i + 1) {
            let d = seg_dist2(p, a, b);
            if d > best.0 {
                best = (d, k);
            }
        }
        if best.0 > e2 {
            keep[best.1] = true;
            stack.push((i, best.1));
            stack.push((best.1, j));
        }
    }
    let out: Ring = r
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect();
    if out.len() < 3 { r.to_vec() } else { out }
}

/// Whether every vertex of `r` lies within `eps` µm of the ring `q`. One
/// walk along both, for rings that trace the same curve the same way
/// round: O(len r + len q). A `false` may be wrong for rings that double
/// back on themselves; a `true` never is.
fn ring_follows(r: &[IPoint], q: &[IPoint], eps: i64) -> bool {
    let (n, m) = (r.len(), q.len());
    if n == 0 || m < 2 {
        return false;
    }
    let e2 = (eps * eps) as f64;
    let seg = |j: usize| (q[j % m], q[(j + 1) % m]);
    let near = |p: IPoint, j: usize| {
        let (a, b) = seg(j);
        seg_dist2(p, a, b) <= e2
    };
    let Some(mut j) = (0..m).find(|&j| near(r[0], j)) else {
        return false;
    };
    let mut walked = 0;
    for &p in &r[1..] {
        while !near(p, j) {
            j += 1;
            walked += 1;
            if walked > m + 2 {
                return false;
            }
        }
    }
    true
}

/// Whether two polygons agree within `eps` µm: as many holes, and each
/// ring's vertices within `eps` of its partner ring and the other way
/// round. Cheap next to a boolean of two nearly equal polygons, whose
/// almost coincident edges cross each other everywhere.
pub fn same_within(p: &Polygon, q: &Polygon, eps: i64) -> bool {
    if p.holes.len() != q.holes.len() {
        return false;
    }
    let tol = eps as f64 / crate::units::UM_PER_MM;
    let close = |a: &BBox, b: &BBox| {
        (a.min - b.min).abs().max_element() <= tol && (a.max - b.max).abs().max_element() <= tol
    };
    let rings_agree = |a: &Ring, b: &Ring| ring_follows(a, b, eps) && ring_follows(b, a, eps);
    if !close(&p.bbox(), &q.bbox()) || !rings_agree(&p.outer, &q.outer) {
        return false;
    }
    let qb: Vec<BBox> = q.holes.iter().map(|h| ring_bbox(h)).collect();
    let mut taken = vec![false; q.holes.len()];
    p.holes.iter().all(|h| {
        let hb = ring_bbox(h);
        let found = (0..q.holes.len())
            .find(|&k| !taken[k] && close(&hb, &qb[k]) && rings_agree(h, &q.holes[k]));
        if let Some(k) = found {
            taken[k] = true;
        }
        found.is_some()
    })
}

/// [`clean_ring`] on every ring; polygons whose outer collapses are dropped.
pub fn clean_polygons(polys: &mut Vec<Polygon>) {
    for p in polys.iter_mut() {
        p.outer = clean_ring(&p.outer);
        p.holes = p
            .holes
            .iter()
            .map(clean_ring)
            .filter(|h| !h.is_empty())
            .collect();
    }
    polys.retain(|p| !p.outer.is_empty());
}

/// A `w` × `h` mm rectangle with its lower left corner at (x, y), for
/// the tests.
#[cfg(test)]
pub(crate) fn rect_mm(x: f64, y: f64, w: f64, h: f64) -> Polygon {
    Polygon {
        outer: ring_from_mm(&[
            DVec2::new(x, y),
            DVec2::new(x + w, y),
            DVec2::new(x + w, y + h),
            DVec2::new(x, y + h),
        ]),
        holes: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: i64, y0: i64, s: i64) -> Ring {
        vec![
            IPoint::new(x0, y0),
            IPoint::new(x0 + s, y0),
            IPoint::new(x0 + s, y0 + s),
            IPoint::new(x0, y0 + s),
        ]
    }

    #[test]
    fn area_and_perimeter_of_square_with_hole() {
        let mut hole = square(2000, 2000, 6000);
        hole.reverse();
        let p = Polygon {
            outer: square(0, 0, 10000),
            holes: vec![hole],
        };
        assert!((p.area_mm2() - 64.0).abs() < 1e-9);
        assert!((p.perimeter_mm() - 64.0).abs() < 1e-9);
        assert!(p.contains(IPoint::new(1000, 1000)));
        assert!(!p.contains(IPoint::new(5000, 5000)));
        assert!(p.contains(IPoint::new(0, 5000)));
        assert!(!p.contains(IPoint::new(-1, 5000)));
    }

    #[test]
    fn reflection_keeps_outer_ccw() {
        let p = Polygon {
            outer: square(0, 0, 1000),
            holes: vec![],
        };
        let m = DAffine2::from_cols_array(&[-1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let q = p.transformed(&m);
        assert!(ring_area2(&q.outer) > 0);
    }

    fn circle(c: (i64, i64), r: f64, n: usize, start: usize) -> Ring {
        (0..n)
            .map(|k| {
                let a = ((k + start) % n) as f64 / n as f64 * std::f64::consts::TAU;
                IPoint::new(
                    c.0 + (r * a.cos()).round() as i64,
                    c.1 + (r * a.sin()).round() as i64,
                )
            })
            .collect()
    }

    fn dist_to_ring(p: IPoint, r: &Ring) -> f64 {
        (0..r.len())
            .map(|j| seg_dist2(p, r[j], r[(j + 1) % r.len()]).sqrt())
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn thinning_drops_points_in_line_and_keeps_the_outline_within_tolerance() {
        // a square with a point a micrometre off the middle of every side
        let r: Ring = vec![
            IPoint::new(0, 0),
            IPoint::new(5000, 1),
            IPoint::new(10000, 0),
            IPoint::new(9999, 5000),
            IPoint::new(10000, 10000),
            IPoint::new(5000, 10001),
            IPoint::new(0, 10000),
            IPoint::new(1, 5000),
        ];
        let t = simplify_ring(&r, 2);
        assert_eq!(t.len(), 4, "{t:?}");
        assert_eq!(simplify_ring(&r, 0), r);
        // a fine circle: fewer points, none dropped farther than 2 µm off
        let c = circle((0, 0), 10_000.0, 2000, 0);
        let t = simplify_ring(&c, 2);
        assert!(t.len() < c.len() / 2 && t.len() > 20, "{}", t.len());
        let worst = c.iter().map(|p| dist_to_ring(*p, &t)).fold(0.0, f64::max);
        assert!(worst <= 2.0, "{worst}");
        // a triangle cannot thin
        assert_eq!(simplify_ring(&c[..3], 1000), c[..3].to_vec());
    }

    #[test]
    fn polygons_agree_within_a_tolerance_whatever_their_start_and_extra_points() {
        let ring = |start: usize, dx: i64| circle((dx, 0), 5000.0, 60, start);
        let hole = |start: usize, dx: i64| {
            let mut h = circle((dx + 1000, 0), 1000.0, 24, start);
            h.reverse();
            h
        };
        let p = Polygon {
            outer: ring(0, 0),
            holes: vec![hole(0, 0), {
                let mut h = square(-3000, -500, 800);
                h.reverse();
                h
            }],
        };
        // the same outline from other starting points, with a point added
        // midway along an edge (as a cut through a wall's diagonal gives)
        let mut outer = ring(17, 0);
        let (a, b) = (outer[3], outer[4]);
        outer.insert(4, IPoint::new((a.x + b.x) / 2, (a.y + b.y) / 2));
        let q = Polygon {
            outer,
            holes: vec![
                {
                    let mut h = square(-3000, -500, 800);
                    h.reverse();
                    h.rotate_left(2);
                    h
                },
                hole(5, 0),
            ],
        };
        assert!(same_within(&p, &q, 2));
        assert!(same_within(&q, &p, 2));
        // moved by 6 µm: not within 5
        let moved = p.translated(IPoint::new(6, 0));
        assert!(!same_within(&p, &moved, 5));
        assert!(same_within(&p, &moved, 7));
        // a hole fewer
        let fewer = Polygon {
            outer: p.outer.clone(),
            holes: vec![p.holes[0].clone()],
        };
        assert!(!same_within(&p, &fewer, 5));
        // a dent of 50 µm in one hole
        let mut dented = p.clone();
        dented.holes[0][3].x += 50;
        assert!(!same_within(&p, &dented, 5));
    }
}
