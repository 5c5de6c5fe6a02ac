//! Radius r: along every outline, the radius of the arc that turns as much
//! as the outline does over a window of r/2 around each vertex. Arcs,
//! fillets and flattened Béziers read as their radius; a sharp corner of
//! turn θ reads as r / 2θ.

use glam::DVec2;

use super::{Kind, Violation};
use crate::geom::poly::{Polygon, Ring};

/// Every run of every ring of one tile's polygons bending tighter than `r`.
pub fn check(region: &[Polygon], r: f64) -> Vec<Violation> {
    let mut found = Vec::new();
    for poly in region {
        for ring in poly.rings() {
            for (rr, at) in tight_bends(ring, r) {
                found.push(Violation::new(
                    Kind::Radius,
                    (rr, r, "mm"),
                    at,
                    format!("the outline bends with a radius of {rr:.3} mm"),
                    format!("fillet to {r} mm (primitive fillet, or round the crossing)"),
                ));
            }
        }
    }
    found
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::{circle, rect};

    #[test]
    fn a_square_corner_reads_as_its_window_over_its_turn() {
        // r = 1: the window is r/4 = 0.25 mm either side of the corner, and
        // the turn there is π/2, so each corner reads 0.5 / (π/2) = 0.3183 mm
        let v = check(&[rect(0.0, 0.0, 10.0, 10.0)], 1.0);
        assert_eq!(v.len(), 4);
        for x in &v {
            assert!(
                (x.measured - 1.0 / std::f64::consts::PI).abs() < 1e-6,
                "{}",
                x.measured
            );
        }
    }

    #[test]
    fn a_round_outline_reads_as_its_radius_within_the_slack() {
        // a 32-gon (as a fillet is flattened at the default tolerance) of
        // radius 1.0 meets r = 1; of radius 0.96, below the 3 % slack, it
        // fires as one run all round, reading its chords' radius to 1 %
        assert!(check(&[circle(1.0, 32)], 1.0).is_empty());
        let v = check(&[circle(0.96, 32)], 1.0);
        assert_eq!(v.len(), 1, "{v:?}");
        assert!((v[0].measured - 0.96).abs() < 0.0096, "{}", v[0].measured);
    }
}
