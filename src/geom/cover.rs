//! The area that discs swept along segments cover, alone, together and
//! within a region, measured row by row.
//!
//! A [`Sweep`] is the set of points within `r` of a segment: a capsule,
//! exact, with no polygon standing in for its round ends. A row (a straight
//! line) meets a capsule, which is convex, in one interval, found in closed
//! form,
//! and the region's polygons in intervals found from their edges. So each
//! row's lengths are exact, and an area is the sum of the rows' lengths
//! times their spacing (the midpoint rule across the rows). There is no
//! clipping, so the cost grows with the rows the sweeps cross and not with
//! how often their outlines cross one another, as a polygon union's does.

use glam::DVec2;

use super::poly::Polygon;

/// A disc of radius `r` swept from `a` to `b`, which belongs to the group
/// `group` (one bead: its own overlaps count once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sweep {
    pub a: DVec2,
    pub b: DVec2,
    pub r: f64,
    pub group: u32,
}

/// Areas in mm² ([`cover`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cover {
    /// Σ over the groups of the area each covers, its own overlaps once.
    pub own: f64,
    /// The area that any sweep covers.
    pub union: f64,
    /// The part of `union` within the region.
    pub inside: f64,
    /// The region's area, sampled by the same rows.
    pub region: f64,
}

/// The rows' spacing, mm: 20 µm, a tenth of a 0.4 mm bead. One round end
/// of a 0.2 mm bead may be sampled a few per cent off, as the rows happen
/// to fall on it; but a layer's many ends and edges fall at every phase
/// between the rows, and their errors cancel. Over 2,000 such ends the
/// mean is within 0.01 % (a test holds this), and the fill measures of
/// `bench/fidelity.sh` come out the same to their 0.1 % at 5, 10 and
/// 20 µm.
pub const ROW: f64 = 0.02;

/// The rows run at this angle to the x axis, degrees: far from the 0°,
/// 30°, 45°, 60° and 90° that walls, lattices and infill follow. An edge
/// along the rows would fall wholly on one side of a row or the other,
/// and two beads side by side along them would overlap by a whole row's
/// spacing or by none. Across them at an angle, every edge meets the rows
/// at every phase, and the rows average it out.
const ROWS_AT: f64 = 38.2;

/// Rows handled together: the sweeps and edges that reach any of them are
/// found once.
const BAND: usize = 64;

/// The areas the sweeps cover, alone, together and within `region`
/// (nonzero winding), over rows `ROW` mm apart on a grid fixed in the
/// plane, at `ROWS_AT` to the x axis. Bands of rows are measured in
/// parallel and added in order, so the result does not depend on the
/// threads.
pub fn cover(sweeps: &[Sweep], region: &[Polygon]) -> Cover {
    use rayon::prelude::*;
    // turned so that the rows lie along x
    let turn = DVec2::from_angle(-ROWS_AT.to_radians());
    let shapes: Vec<Shape> = sweeps
        .iter()
        .map(|s| Shape::new(turn.rotate(s.a), turn.rotate(s.b), s.r, s.group))
        .collect();
    let edges: Vec<Edge> = region_edges(region)
        .filter_map(|(p, q)| Edge::new(turn.rotate(p), turn.rotate(q)))
        .collect();
    let (lo, hi) = shapes
        .iter()
        .map(|s| (s.y0, s.y1))
        .chain(edges.iter().map(|e| (e.y0, e.y1)))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (a, b)| {
            (l.min(a), h.max(b))
        });
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return Cover::default();
    }
    // row j lies at (first + j + ½)·ROW
    let first = (lo / ROW).floor() as i64;
    let rows = ((hi / ROW).ceil() as i64 - first).max(1) as usize;
    let bands = rows.div_ceil(BAND);
    let band_of = |y: f64| {
        let j = ((y / ROW - 0.5).floor() as i64 - first).clamp(0, rows as i64 - 1);
        j as usize / BAND
    };
    // each band's shapes and edges
    let mut by_band: Vec<(Vec<u32>, Vec<u32>)> = vec![Default::default(); bands];
    for (k, s) in shapes.iter().enumerate() {
        for b in &mut by_band[band_of(s.y0)..=band_of(s.y1)] {
            b.0.push(k as u32);
        }
    }
    for (k, e) in edges.iter().enumerate() {
        for b in &mut by_band[band_of(e.y0)..=band_of(e.y1)] {
            b.1.push(k as u32);
        }
    }
    let groups = sweeps
        .iter()
        .map(|s| s.group as usize + 1)
        .max()
        .unwrap_or(0);
    let parts: Vec<Cover> = by_band
        .par_iter_mut()
        .enumerate()
        .map_init(
            || Rows::new(groups),
            |rows_of, (band, (near, near_edges))| {
                // the shapes in the order they reach the rows
                near.sort_unstable_by(|&p, &q| {
                    shapes[p as usize].y0.total_cmp(&shapes[q as usize].y0)
                });
                rows_of.active.clear();
                let mut next = 0;
                let mut sum = Cover::default();
                let j0 = band * BAND;
                for j in j0..(j0 + BAND).min(rows) {
                    let y = (first as f64 + j as f64 + 0.5) * ROW;
                    while next < near.len() && shapes[near[next] as usize].y0 <= y {
                        rows_of.active.push(near[next]);
                        next += 1;
                    }
                    let c = rows_of.row(y, &shapes, near_edges.iter().map(|&k| &edges[k as usize]));
                    sum.own += c.own;
                    sum.union += c.union;
                    sum.inside += c.inside;
                    sum.region += c.region;
                }
                sum
            },
        )
        .collect();
    let mut total = Cover::default();
    for p in parts {
        total.own += p.own * ROW;
        total.union += p.union * ROW;
        total.inside += p.inside * ROW;
        total.region += p.region * ROW;
    }
    total
}

/// A sweep turned to the rows, with what finding its spans needs.
#[derive(Clone, Copy, Debug)]
struct Shape {
    a: DVec2,
    b: DVec2,
    r: f64,
    /// its unit direction (zero for a point), that direction's
    /// reciprocals (infinite where it is zero), and its length
    d: DVec2,
    inv: DVec2,
    len: f64,
    /// the rows it reaches
    y0: f64,
    y1: f64,
    group: u32,
}

impl Shape {
    fn new(a: DVec2, b: DVec2, r: f64, group: u32) -> Shape {
        let len = a.distance(b);
        let d = if len > 0.0 {
            (b - a) / len
        } else {
            DVec2::ZERO
        };
        Shape {
            a,
            b,
            r,
            d,
            inv: DVec2::ONE / d,
            len,
            y0: a.y.min(b.y) - r,
            y1: a.y.max(b.y) + r,
            group,
        }
    }

    /// Where the row at `y`, within the rows the sweep reaches, meets it,
    /// as `(x0, x1)`: the hull of where it meets the two end discs and
    /// the band between them, which is the whole meeting, as the sweep is
    /// convex.
    #[inline]
    fn span(&self, y: f64) -> Option<(f64, f64)> {
        let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
        let r2 = self.r * self.r;
        for c in [self.a, self.b] {
            let h2 = r2 - (y - c.y) * (y - c.y);
            if h2 >= 0.0 {
                let h = h2.sqrt();
                x0 = x0.min(c.x - h);
                x1 = x1.max(c.x + h);
            }
        }
        // the band, in u = x − a.x: along it u·d.x + dy·d.y in [0, len],
        // across it −u·d.y + dy·d.x in [−r, r]
        let (d, dy) = (self.d, y - self.a.y);
        if d.y != 0.0 {
            let c = dy * d.x;
            let (mut lo, mut hi) = ((c - self.r) * self.inv.y, (c + self.r) * self.inv.y);
            if lo > hi {
                std::mem::swap(&mut lo, &mut hi);
            }
            let t = dy * d.y;
            if d.x != 0.0 {
                let (mut l, mut h) = (-t * self.inv.x, (self.len - t) * self.inv.x);
                if l > h {
                    std::mem::swap(&mut l, &mut h);
                }
                lo = lo.max(l);
                hi = hi.min(h);
            } else if !(0.0..=self.len).contains(&t) {
                return (x0 <= x1).then_some((x0, x1));
            }
            if lo <= hi {
                x0 = x0.min(self.a.x + lo);
                x1 = x1.max(self.a.x + hi);
            }
        } else if d.x != 0.0 && (dy * d.x).abs() <= self.r {
            // along the row: the band runs from end to end
            x0 = x0.min(self.a.x.min(self.b.x));
            x1 = x1.max(self.a.x.max(self.b.x));
        }
        (x0 <= x1).then_some((x0, x1))
    }
}

/// A region's edge that is not along the rows: the rows it crosses
/// (`y0 ≤ y < y1`), where, and which way it runs.
#[derive(Clone, Copy, Debug)]
struct Edge {
    y0: f64,
    y1: f64,
    /// x at y0, and its change per mm of y
    x: f64,
    dx: f64,
    /// +1 downwards, −1 upwards
    dir: i32,
}

impl Edge {
    fn new(p: DVec2, q: DVec2) -> Option<Edge> {
        if p.y == q.y {
            return None;
        }
        let (lo, hi, dir) = if p.y < q.y { (p, q, -1) } else { (q, p, 1) };
        Some(Edge {
            y0: lo.y,
            y1: hi.y,
            x: lo.x,
            dx: (hi.x - lo.x) / (hi.y - lo.y),
            dir,
        })
    }
}

/// The region's directed edges in mm.
fn region_edges(region: &[Polygon]) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
    region
        .iter()
        .flat_map(|p| std::iter::once(&p.outer).chain(&p.holes))
        .flat_map(|r| {
            r.iter()
                .enumerate()
                .map(|(i, q)| (q.to_mm(), r[(i + 1) % r.len()].to_mm()))
        })
}

/// A row's working space, kept between rows.
struct Rows {
    /// The shapes that have reached the rows so far and not yet left
    /// them, in the order of their spans on the last row: the next row's
    /// come in nearly that order, as spans move little from row to row.
    active: Vec<u32>,
    /// The row's spans, with their shapes.
    spans: Vec<(f64, f64, u32)>,
    union: Vec<(f64, f64)>,
    crossings: Vec<(f64, i32)>,
    /// Each group's open span in the current row, and the groups that
    /// have one.
    open: Vec<(f64, f64)>,
    touched: Vec<u32>,
}

impl Rows {
    fn new(groups: usize) -> Rows {
        Rows {
            active: Vec::new(),
            spans: Vec::new(),
            union: Vec::new(),
            crossings: Vec::new(),
            open: vec![(f64::NAN, f64::NAN); groups],
            touched: Vec::new(),
        }
    }

    /// The lengths covered along the row at `y` (areas per mm of row
    /// spacing).
    fn row<'a>(
        &mut self,
        y: f64,
        shapes: &[Shape],
        edges: impl Iterator<Item = &'a Edge>,
    ) -> Cover {
        self.spans.clear();
        self.active.retain(|&k| {
            let s = &shapes[k as usize];
            if y > s.y1 {
                return false;
            }
            if let Some((x0, x1)) = s.span(y) {
                self.spans.push((x0, x1, k));
            }
            true
        });
        // insertion sort: the spans are nearly in order already
        for i in 1..self.spans.len() {
            let mut k = i;
            while k > 0 && self.spans[k - 1].0 > self.spans[k].0 {
                self.spans.swap(k - 1, k);
                k -= 1;
            }
        }
        if self.spans.len() == self.active.len() {
            // (else a shape missed the row, at the edge of its reach, and
            // keeps its place)
            self.active.clear();
            self.active.extend(self.spans.iter().map(|s| s.2));
        }
        let mut c = Cover::default();
        // the union, and each group's own spans merged as they come
        self.union.clear();
        for &(x0, x1, k) in &self.spans {
            let g = shapes[k as usize].group;
            match self.union.last_mut() {
                Some(u) if x0 <= u.1 => u.1 = u.1.max(x1),
                _ => self.union.push((x0, x1)),
            }
            let o = &mut self.open[g as usize];
            if o.0.is_nan() {
                self.touched.push(g);
                *o = (x0, x1);
            } else if x0 <= o.1 {
                o.1 = o.1.max(x1);
            } else {
                c.own += o.1 - o.0;
                *o = (x0, x1);
            }
        }
        for g in self.touched.drain(..) {
            let o = &mut self.open[g as usize];
            c.own += o.1 - o.0;
            *o = (f64::NAN, f64::NAN);
        }
        c.union = self.union.iter().map(|u| u.1 - u.0).sum();
        // the region's spans: where the winding number is not zero
        self.crossings.clear();
        for e in edges {
            if e.y0 <= y && y < e.y1 {
                self.crossings.push((e.x + (y - e.y0) * e.dx, e.dir));
            }
        }
        self.crossings.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
        let (mut w, mut from, mut k) = (0, 0.0, 0);
        for &(x, d) in &self.crossings {
            if w == 0 {
                from = x;
            }
            w += d;
            if w == 0 {
                c.region += x - from;
                // the union's overlap with [from, x]
                while k < self.union.len() && self.union[k].1 <= from {
                    k += 1;
                }
                let mut i = k;
                while i < self.union.len() && self.union[i].0 < x {
                    c.inside += self.union[i].1.min(x) - self.union[i].0.max(from);
                    i += 1;
                }
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::rect_mm;

    fn sweep(a: (f64, f64), b: (f64, f64), r: f64, group: u32) -> Sweep {
        Sweep {
            a: DVec2::new(a.0, a.1),
            b: DVec2::new(b.0, b.1),
            r,
            group,
        }
    }

    #[test]
    fn a_capsule_covers_its_band_and_two_half_discs() {
        // a slanted capsule: 2rL + πr², worked out by hand
        let (r, l) = (0.2, 5.0);
        let s = sweep((1.0, 1.0), (1.0 + 3.0, 1.0 + 4.0), r, 0);
        let c = cover(&[s], &[]);
        let want = 2.0 * r * l + std::f64::consts::PI * r * r;
        assert!((c.union - want).abs() < 1e-3 * want, "{c:?} against {want}");
        assert_eq!(c.own, c.union);
        assert_eq!((c.inside, c.region), (0.0, 0.0));
    }

    #[test]
    fn a_group_counts_its_own_overlaps_once_and_two_groups_twice() {
        // two equal capsules on the same segment
        let s = sweep((0.0, 0.0), (4.0, 0.0), 0.25, 0);
        let one = cover(&[s, s], &[]);
        assert!((one.own - one.union).abs() < 1e-12, "{one:?}");
        let two = cover(&[s, Sweep { group: 1, ..s }], &[]);
        assert!((two.own - 2.0 * two.union).abs() < 1e-12, "{two:?}");
        // a polyline's joins overlap, within its own group
        let bent = [
            sweep((0.0, 0.0), (2.0, 0.0), 0.2, 0),
            sweep((2.0, 0.0), (2.0, 2.0), 0.2, 0),
        ];
        let c = cover(&bent, &[]);
        assert_eq!(c.own, c.union);
    }

    #[test]
    fn the_region_and_what_lies_within_it() {
        // a bar 0.4 wide along a 10 × 1 region's bottom edge: half in
        let region = [rect_mm(0.0, 0.0, 10.0, 1.0)];
        let s = sweep((2.0, 0.0), (8.0, 0.0), 0.2, 0);
        let c = cover(&[s], &region);
        assert!((c.region - 10.0).abs() < 1e-4, "{c:?}");
        let inside = 6.0 * 0.2 + std::f64::consts::PI * 0.04 / 2.0;
        assert!(
            (c.inside - inside).abs() < 2e-3 * inside,
            "{c:?} against {inside}"
        );
        // a hole takes its area out of the region and what lies in it
        let mut holed = rect_mm(0.0, 0.0, 10.0, 10.0);
        let hole = rect_mm(4.0, 4.0, 2.0, 2.0);
        holed.holes.push(hole.outer.iter().rev().copied().collect());
        let over = sweep((5.0, 3.0), (5.0, 7.0), 0.1, 0);
        let c = cover(&[over], &[holed]);
        assert!((c.region - 96.0).abs() < 1e-3, "{c:?}");
        let inside = 2.0 * 0.2 + std::f64::consts::PI * 0.01;
        assert!(
            (c.inside - inside).abs() < 2e-3 * inside,
            "{c:?} against {inside}"
        );
    }

    #[test]
    fn beads_side_by_side_along_x_overlap_by_what_they_share() {
        // two 0.4 mm beads 0.39 mm apart share a strip 0.01 mm wide, half
        // a row's spacing: rows along x would find all of it or none
        let (l, o) = (10.0, 0.01);
        let beads = [
            sweep((0.0, 0.0), (l, 0.0), 0.2, 0),
            sweep((0.0, 0.4 - o), (l, 0.4 - o), 0.2, 1),
        ];
        let c = cover(&beads, &[]);
        let shared = c.own - c.union;
        assert!(
            (shared - o * l).abs() < 0.1 * o * l,
            "{shared} against {}",
            o * l
        );
    }

    #[test]
    fn a_point_is_a_disc() {
        let r = 0.3;
        let c = cover(&[sweep((1.0, 2.0), (1.0, 2.0), r, 0)], &[]);
        let want = std::f64::consts::PI * r * r;
        assert!((c.union - want).abs() < 1e-3 * want, "{c:?}");
    }

    #[test]
    fn the_rows_sample_round_ends_without_bias() {
        // one small disc can be off by a few per cent, as the rows fall,
        // but over many at every phase the errors cancel
        let r = 0.1;
        let want = std::f64::consts::PI * r * r;
        let n = 2000;
        let mut sum = 0.0;
        for i in 0..n {
            let t = i as f64 * 0.618_034;
            let c = DVec2::new(t.fract() * 3.0, (t * 7.3).fract() * 3.0);
            let got = cover(&[sweep((c.x, c.y), (c.x, c.y), r, 0)], &[]).union;
            assert!((got - want).abs() < 0.05 * want, "{got} against {want}");
            sum += got - want;
        }
        let mean = sum / n as f64 / want;
        assert!(mean.abs() < 1e-4, "the mean error is {mean}");
    }

    #[test]
    fn many_beads_over_a_holed_region_measure_as_clippers_union_does() {
        // wavy open strokes and closed square bands, crossing one another
        // and the region's frames and holes; clipper's union of the same
        // strokes (round joins within a micrometre) as the reference
        use crate::geom::clip::{self, Join};
        let mut region = Vec::new();
        for i in 0..4 {
            for j in 0..3 {
                let (x, y) = (i as f64 * 12.0, j as f64 * 12.0);
                let mut p = rect_mm(x, y, 10.0, 10.0);
                for k in 0..2 {
                    let x = x + 1.0 + k as f64 * 4.5;
                    let h = rect_mm(x, y + 1.0, 3.5, 3.5);
                    p.holes.push(h.outer.into_iter().rev().collect());
                }
                region.push(p);
            }
        }
        let (mut sweeps, mut rings) = (Vec::new(), Vec::new());
        for k in 0..120u32 {
            let t = k as f64 * 0.4;
            let wavy: Vec<DVec2> = (0..=40)
                .map(|i| {
                    let u = i as f64 * 1.2;
                    DVec2::new(u, t + 3.0 * (u * 0.3 + t).sin())
                })
                .collect();
            let (x, y) = (t * 0.7, t * 0.5);
            let band = [
                (x, y),
                (x + 4.0, y),
                (x + 4.0, y + 4.0),
                (x, y + 4.0),
                (x, y),
            ]
            .map(|(x, y)| DVec2::new(x, y));
            for (g, pts, w) in [(2 * k, &wavy[..], 0.9), (2 * k + 1, &band[..], 0.6)] {
                rings.extend(clip::stroke(pts, false, w, Join::Round));
                for s in pts.windows(2) {
                    sweeps.push(Sweep {
                        a: s[0],
                        b: s[1],
                        r: w / 2.0,
                        group: g,
                    });
                }
            }
        }
        let area = |p: &[Polygon]| p.iter().map(Polygon::area_mm2).sum::<f64>();
        let union = clip::union_rings(&rings);
        let (whole, within) = (area(&union), area(&clip::intersect(&union, &region)));
        let c = cover(&sweeps, &region);
        assert!(
            (c.union - whole).abs() < 1e-3 * whole,
            "{c:?} against {whole}"
        );
        assert!(
            (c.inside - within).abs() < 1e-3 * within,
            "{c:?} against {within}"
        );
        assert!(
            (c.region - area(&region)).abs() < 1e-3 * area(&region),
            "{c:?}"
        );
        assert!(c.own > c.union, "the beads cross one another: {c:?}");
    }

    #[test]
    fn nothing_covers_nothing() {
        assert_eq!(cover(&[], &[]), Cover::default());
    }
}
