//! Shape outlines in millimetres: a start point followed by line and cubic
//! Bézier segments, open or closed. Outlines are transformed exactly (a
//! Bézier's image under an affine map is the Bézier of the mapped control
//! points) and flattened only at the end, when fillets are cut.

use glam::{DAffine2, DVec2};

/// One segment, given by the points after the current one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Seg {
    Line(DVec2),
    /// Control points P1, P2 and end point P3 (P0 is the current point).
    Cubic(DVec2, DVec2, DVec2),
}

impl Seg {
    pub fn end(&self) -> DVec2 {
        match *self {
            Seg::Line(p) | Seg::Cubic(_, _, p) => p,
        }
    }

    fn map(&mut self, m: &DAffine2) {
        match self {
            Seg::Line(p) => *p = m.transform_point2(*p),
            Seg::Cubic(a, b, c) => {
                *a = m.transform_point2(*a);
                *b = m.transform_point2(*b);
                *c = m.transform_point2(*c);
            }
        }
    }
}

/// A cubic Bézier B(t) = P0(1-t)³ + 3P1(1-t)²t + 3P2(1-t)t² + P3t³ (Table 1, R9).
pub fn cubic_point(p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2, t: f64) -> DVec2 {
    let u = 1.0 - t;
    p0 * (u * u * u) + p1 * (3.0 * u * u * t) + p2 * (3.0 * u * t * t) + p3 * (t * t * t)
}

/// Number of uniform steps that keep a cubic within `tol` of its chords:
/// the error of n chords is at most max|B''| / (8 n²), and
/// max|B''| = 6 max(|P0 - 2P1 + P2|, |P1 - 2P2 + P3|).
pub fn cubic_steps(p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2, tol: f64) -> usize {
    let m = (p0 - 2.0 * p1 + p2)
        .length()
        .max((p1 - 2.0 * p2 + p3).length());
    ((0.75 * m / tol).sqrt().ceil() as usize).clamp(1, 1000)
}

/// The points of a cubic from `p0` (left out) to `p3`, at the
/// [`cubic_steps`] that keep every chord within `tol` of the curve.
pub fn cubic_points(
    p0: DVec2,
    p1: DVec2,
    p2: DVec2,
    p3: DVec2,
    tol: f64,
) -> impl Iterator<Item = DVec2> {
    let n = cubic_steps(p0, p1, p2, p3, tol);
    (1..=n).map(move |k| cubic_point(p0, p1, p2, p3, k as f64 / n as f64))
}

/// The quadratic Bézier (p0, p1, p2) as the cubic that traces it: its
/// degree raised, the inner control points two thirds of the way to p1.
pub fn quadratic_as_cubic(p0: DVec2, p1: DVec2, p2: DVec2) -> [DVec2; 4] {
    [
        p0,
        p0 + (p1 - p0) * (2.0 / 3.0),
        p2 + (p1 - p2) * (2.0 / 3.0),
        p2,
    ]
}

/// Number of chords for an arc of `angle` radians and radius `r` within `tol`.
pub fn arc_steps(r: f64, angle: f64, tol: f64) -> usize {
    if r <= tol {
        return 1;
    }
    let step = 2.0 * (1.0 - tol / r).acos();
    ((angle.abs() / step).ceil() as usize).clamp(1, 1000)
}

#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    pub start: DVec2,
    pub segs: Vec<Seg>,
    /// Closed outlines end where they start.
    pub closed: bool,
}

impl Outline {
    /// A closed polygon through the vertices.
    pub fn polygon(verts: &[DVec2]) -> Outline {
        let mut segs: Vec<Seg> = verts[1..].iter().map(|p| Seg::Line(*p)).collect();
        segs.push(Seg::Line(verts[0]));
        Outline {
            start: verts[0],
            segs,
            closed: true,
        }
    }

    /// An open cubic Bézier.
    pub fn cubic(p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2) -> Outline {
        Outline {
            start: p0,
            segs: vec![Seg::Cubic(p1, p2, p3)],
            closed: false,
        }
    }

    pub fn transform(&mut self, m: &DAffine2) {
        self.start = m.transform_point2(self.start);
        for s in &mut self.segs {
            s.map(m);
        }
    }

    pub fn transformed(&self, m: &DAffine2) -> Outline {
        let mut o = self.clone();
        o.transform(m);
        o
    }

    /// Anchor points (segment ends), without repeating the start of a
    /// closed outline.
    pub fn anchors(&self) -> Vec<DVec2> {
        let mut v = vec![self.start];
        let n = if self.closed {
            self.segs.len().saturating_sub(1)
        } else {
            self.segs.len()
        };
        v.extend(self.segs[..n].iter().map(Seg::end));
        v
    }

    /// The outline as a polyline (closed outlines omit the repeated start),
    /// with corners between two straight segments rounded to `fillet` mm,
    /// arcs and curves within `tol` mm.
    pub fn flatten(&self, fillet: f64, tol: f64) -> Vec<DVec2> {
        // each point with whether it is a corner between two straight segments
        let mut pts: Vec<(DVec2, bool)> = vec![(self.start, false)];
        let mut cur = self.start;
        for s in &self.segs {
            match *s {
                Seg::Line(p) => pts.push((p, true)),
                Seg::Cubic(a, b, c) => {
                    pts.last_mut().unwrap().1 = false;
                    pts.extend(cubic_points(cur, a, b, c, tol).map(|q| (q, false)));
                }
            }
            cur = s.end();
        }
        if self.closed {
            pts.pop();
            let first_line = matches!(self.segs.first(), Some(Seg::Line(_)));
            let last_line = matches!(self.segs.last(), Some(Seg::Line(_)));
            pts[0].1 = first_line && last_line;
        } else if let Some(l) = pts.last_mut() {
            l.1 = false;
        }
        pts.dedup_by(|a, b| a.0.distance_squared(b.0) < super::tol::SAME_MM * super::tol::SAME_MM);
        if self.closed
            && pts.len() > 1
            && pts[0].0.distance_squared(pts.last().unwrap().0)
                < super::tol::SAME_MM * super::tol::SAME_MM
        {
            pts.pop();
        }
        if fillet <= 0.0 || pts.len() < 3 {
            return pts.into_iter().map(|p| p.0).collect();
        }
        fillet_corners(&pts, self.closed, fillet, tol)
    }

    /// Area centroid of a closed outline's polyline, or the mean of an open
    /// one's points.
    pub fn centroid(&self, tol: f64) -> DVec2 {
        let pts = self.flatten(0.0, tol);
        centroid(&pts, self.closed)
    }
}

/// Area centroid of a closed polyline (mean point if degenerate or open).
pub fn centroid(pts: &[DVec2], closed: bool) -> DVec2 {
    let mean = pts.iter().copied().sum::<DVec2>() / pts.len().max(1) as f64;
    if !closed || pts.len() < 3 {
        return mean;
    }
    let (mut a, mut c) = (0.0, DVec2::ZERO);
    for i in 0..pts.len() {
        let p = pts[i] - mean;
        let q = pts[(i + 1) % pts.len()] - mean;
        let cr = p.perp_dot(q);
        a += cr;
        c += (p + q) * cr;
    }
    if a.abs() < super::tol::DEGENERATE {
        mean
    } else {
        mean + c / (3.0 * a)
    }
}

/// Signed area of a closed polyline in mm² (positive counter-clockwise).
pub fn signed_area(pts: &[DVec2]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|i| pts[i].perp_dot(pts[(i + 1) % n]))
        .sum::<f64>()
        * 0.5
}

/// Round each marked corner with an arc of radius `r`, shrunk where the
/// adjacent edges are too short to hold the tangent points.
fn fillet_corners(pts: &[(DVec2, bool)], closed: bool, r: f64, tol: f64) -> Vec<DVec2> {
    let n = pts.len();
    let mut out = Vec::with_capacity(n * 4);
    for i in 0..n {
        let (p, ok) = pts[i];
        let has_prev = closed || i > 0;
        let has_next = closed || i + 1 < n;
        if !ok || !has_prev || !has_next {
            out.push(p);
            continue;
        }
        let a = pts[(i + n - 1) % n].0;
        let b = pts[(i + 1) % n].0;
        let (la, lb) = ((p - a).length(), (b - p).length());
        if la < super::tol::SAME_MM || lb < super::tol::SAME_MM {
            out.push(p);
            continue;
        }
        let u1 = (p - a) / la;
        let u2 = (b - p) / lb;
        let turn = u1.perp_dot(u2).atan2(u1.dot(u2)); // signed turning angle
        if turn.abs() < super::tol::STRAIGHT_RAD
            || (std::f64::consts::PI - turn.abs()) < super::tol::STRAIGHT_RAD
        {
            out.push(p);
            continue;
        }
        let half_tan = (turn.abs() * 0.5).tan();
        // tangent length d = r tan(turn/2), at most half of each edge
        let d = (r * half_tan).min(0.5 * la).min(0.5 * lb);
        let rr = d / half_tan;
        let t1 = p - u1 * d;
        let normal = if turn > 0.0 { u1.perp() } else { -u1.perp() };
        let c = t1 + normal * rr;
        let steps = arc_steps(rr, turn, tol);
        let a0 = (t1 - c).to_angle();
        for k in 0..=steps {
            let ang = a0 + turn * k as f64 / steps as f64;
            out.push(c + DVec2::from_angle(ang) * rr);
        }
    }
    out
}

/// Convex hull (counter-clockwise) by the monotone chain.
pub fn convex_hull(mut pts: Vec<DVec2>) -> Vec<DVec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut lower: Vec<DVec2> = Vec::new();
    for p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], *p) <= 0.0 {
            lower.pop();
        }
        lower.push(*p);
    }
    let mut upper: Vec<DVec2> = Vec::new();
    for p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], *p) <= 0.0 {
            upper.pop();
        }
        upper.push(*p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The distance from `p` to the segment `a`–`b`.
#[inline]
pub fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    if l2 == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(d) / l2).clamp(0.0, 1.0);
    p.distance(a + d * t)
}

/// Even-odd point-in-polygon in mm; points on an edge count as inside.
pub fn point_in_vertices(p: DVec2, v: &[[f64; 2]]) -> bool {
    point_in(p, v.len(), |i| DVec2::from(v[i]))
}

/// [`point_in_vertices`] of a ring of points.
pub fn point_in_ring(p: DVec2, v: &[DVec2]) -> bool {
    point_in(p, v.len(), |i| v[i])
}

/// True when `p` lies on an edge of the ring (within 1 nm).
pub fn on_ring(p: DVec2, v: &[DVec2]) -> bool {
    let n = v.len();
    (0..n).any(|i| on_segment(p, v[i], v[(i + 1) % n]))
}

fn on_segment(p: DVec2, a: DVec2, b: DVec2) -> bool {
    let ab = b - a;
    let ap = p - a;
    ab.perp_dot(ap).abs() <= super::tol::SAME * ab.length().max(1.0)
        && ap.dot(ab) >= 0.0
        && ap.dot(ab) <= ab.length_squared()
}

/// Even-odd test of the `n`-gon whose vertex `i` is `at(i)`.
fn point_in(p: DVec2, n: usize, at: impl Fn(usize) -> DVec2) -> bool {
    let mut inside = false;
    for i in 0..n {
        let a = at(i);
        let b = at((i + 1) % n);
        if on_segment(p, a, b) {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// The point of a polygon farthest from its boundary, to `1/steps` of
/// its size: a grid search refined twice about the best point.
pub fn deepest_point(ring: &[DVec2], steps: usize) -> DVec2 {
    let b = crate::geom::poly::BBox::from_points(ring.iter());
    let depth = |p: DVec2| {
        if !point_in_ring(p, ring) {
            return f64::NEG_INFINITY;
        }
        (0..ring.len())
            .map(|i| segment_distance(p, ring[i], ring[(i + 1) % ring.len()]))
            .fold(f64::INFINITY, f64::min)
    };
    let (mut lo, mut size) = (b.min, b.size());
    let mut best = b.center();
    for _ in 0..3 {
        let mut top = f64::NEG_INFINITY;
        for j in 0..=steps {
            for i in 0..=steps {
                let p = lo + size * DVec2::new(i as f64, j as f64) / steps as f64;
                let d = depth(p);
                // ties go to the first in order, so the point is repeatable
                if d > top + super::tol::DEGENERATE {
                    top = d;
                    best = p;
                }
            }
        }
        size *= 4.0 / steps as f64;
        lo = best - size * 0.5;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_square() -> Outline {
        Outline::polygon(&[
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 0.0),
            DVec2::new(10.0, 10.0),
            DVec2::new(0.0, 10.0),
        ])
    }

    #[test]
    fn flatten_square_without_fillet_gives_its_corners() {
        let p = unit_square().flatten(0.0, 0.01);
        assert_eq!(p.len(), 4);
        assert!((signed_area(&p) - 100.0).abs() < 1e-12);
    }

    #[test]
    fn fillet_area_matches_rounded_square() {
        let r = 2.0;
        let p = unit_square().flatten(r, 0.001);
        let exact = 100.0 - (4.0 - std::f64::consts::PI) * r * r;
        assert!(
            (signed_area(&p) - exact).abs() < 0.01,
            "{}",
            signed_area(&p)
        );
        // every point stays inside the square
        assert!(p.iter().all(|q| q.x >= -1e-9 && q.x <= 10.0 + 1e-9));
    }

    /// A cubic's flattened points lie on it, and each chord's middle
    /// stands off it by no more than the tolerance: the quarter circle
    /// of radius 10 (control points 0.5523 r along the tangents) is
    /// within 0.0027 of the circle itself.
    #[test]
    fn a_bezier_is_flattened_within_the_tolerance() {
        let k = 0.552_284_75 * 10.0;
        let p = [
            DVec2::new(10.0, 0.0),
            DVec2::new(10.0, k),
            DVec2::new(k, 10.0),
            DVec2::new(0.0, 10.0),
        ];
        for tol in [0.1, 0.01] {
            let out: Vec<DVec2> = std::iter::once(p[0])
                .chain(cubic_points(p[0], p[1], p[2], p[3], tol))
                .collect();
            assert_eq!(out[out.len() - 1], p[3]);
            for w in out.windows(2) {
                let mid = (w[0] + w[1]) * 0.5;
                assert!(10.0 - mid.length() <= tol + 0.003, "{tol}: {mid}");
            }
            // fewer chords would stand off by more
            let n = out.len() - 1;
            let sag = 10.0 * (1.0 - (std::f64::consts::FRAC_PI_4 / (n as f64 / 2.0)).cos());
            assert!(sag > tol * 0.25, "{tol}: {n} chords are too many");
        }
    }

    /// A quadratic raised to a cubic traces the same curve: the points of
    /// (0,0) (5,10) (10,0) at t are (10t, 20t(1 - t)).
    #[test]
    fn a_quadratic_as_a_cubic_is_the_same_curve() {
        let [a, b, c, d] =
            quadratic_as_cubic(DVec2::ZERO, DVec2::new(5.0, 10.0), DVec2::new(10.0, 0.0));
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let want = DVec2::new(10.0 * t, 20.0 * t * (1.0 - t));
            assert!((cubic_point(a, b, c, d, t) - want).length() < 1e-12, "{t}");
        }
    }

    #[test]
    fn cubic_endpoints_and_flattening_tolerance() {
        let (p0, p1, p2, p3) = (
            DVec2::ZERO,
            DVec2::new(0.0, 10.0),
            DVec2::new(10.0, 10.0),
            DVec2::new(10.0, 0.0),
        );
        assert_eq!(cubic_point(p0, p1, p2, p3, 0.0), p0);
        assert_eq!(cubic_point(p0, p1, p2, p3, 1.0), p3);
        assert_eq!(cubic_point(p0, p1, p2, p3, 0.5), DVec2::new(5.0, 7.5));
        let pts = Outline::cubic(p0, p1, p2, p3).flatten(0.0, 0.01);
        // chord midpoints stay within tolerance of the curve
        for w in pts.windows(2) {
            let mid = (w[0] + w[1]) * 0.5;
            let best = (0..=2000)
                .map(|k| cubic_point(p0, p1, p2, p3, k as f64 / 2000.0).distance(mid))
                .fold(f64::MAX, f64::min);
            assert!(best < 0.011, "{best}");
        }
    }

    #[test]
    fn centroid_of_square() {
        let c = unit_square().centroid(0.01);
        assert!((c - DVec2::new(5.0, 5.0)).length() < 1e-12);
    }
}
