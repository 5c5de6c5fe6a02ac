//! Arcs for printers that take them (`G2`/`G3`; Klipper's
//! `[gcode_arcs]`, Marlin's `ARC_SUPPORT`): runs of a path's moves at one
//! width whose points lie on a circle, within the path deviation, become
//! one arc each. The rounded motifs, the fillets and the round joins are
//! mostly such runs.

use glam::DVec2;

/// One move of a path as the G-code writes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Move {
    /// Straight to a point, at a width.
    Line { to: DVec2, width: f64 },
    /// Along a circle about `centre` to a point, counter-clockwise or
    /// not, at a width.
    Arc {
        to: DVec2,
        centre: DVec2,
        ccw: bool,
        width: f64,
    },
}

impl Move {
    /// The move's length from `from`, mm.
    pub fn length(&self, from: DVec2) -> f64 {
        match *self {
            Move::Line { to, .. } => from.distance(to),
            Move::Arc {
                to, centre, ccw, ..
            } => sweep(from - centre, to - centre, ccw).abs() * from.distance(centre),
        }
    }
}

/// The signed angle from `u` to `v` about the origin the short way round
/// in the arc's sense: in (0, 2π] counter-clockwise, [−2π, 0) clockwise.
pub fn sweep(u: DVec2, v: DVec2, ccw: bool) -> f64 {
    let mut a = u.angle_to(v);
    if ccw && a <= 0.0 {
        a += std::f64::consts::TAU;
    } else if !ccw && a >= 0.0 {
        a -= std::f64::consts::TAU;
    }
    a
}

/// The fewest points an arc stands for (three moves); fewer are left as
/// lines.
const MIN_POINTS: usize = 4;
/// The most points one arc is fitted over: a bound on the work.
const MAX_POINTS: usize = 512;
/// Radii outside these are lines, mm: tighter than a bead's width, or so
/// flat that the chord is the same move.
const MIN_RADIUS: f64 = 0.2;
const MAX_RADIUS: f64 = 1000.0;
/// The most one `G2`/`G3` turns, rad: a third of a turn, well short of
/// the half turn where the sense of an arc is a matter of rounding. A
/// run that turns more is written as equal arcs of at most this.
const MAX_PIECE: f64 = std::f64::consts::TAU / 3.0;

/// The moves of a path (its points and the width at each; a segment
/// prints at the mean of its ends' widths), with every run of at least
/// four points that lies on one circle within `deviation`, turns
/// one way (at most a whole turn) and keeps its segments' widths within
/// `width_tol` of their mean fitted as arcs: one, or equal ones of at
/// most a third of a turn each.
pub fn fit(pts: &[DVec2], widths: &[f64], deviation: f64, width_tol: f64) -> Vec<Move> {
    let n = pts.len();
    let seg_w = |k: usize| (widths[k] + widths[k + 1]) * 0.5;
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i + 1 < n {
        let mut best = None;
        let mut j = i + MIN_POINTS - 1;
        while j < n && j - i < MAX_POINTS {
            match arc_over(pts, i, j, deviation) {
                Some(a) if widths_even(i, j, &seg_w, width_tol) => best = Some((j, a)),
                _ => break,
            }
            j += 1;
        }
        match best {
            Some((j, (centre, ccw, turned))) => {
                let mut len = 0.0;
                let mut area = 0.0;
                for k in i..j {
                    let l = pts[k].distance(pts[k + 1]);
                    len += l;
                    area += l * seg_w(k);
                }
                let width = if len > 0.0 { area / len } else { seg_w(i) };
                let pieces =
                    ((turned.abs() / MAX_PIECE - crate::geom::tol::SAME).ceil() as usize).max(1);
                for k in 1..=pieces {
                    let to = if k == pieces {
                        pts[j]
                    } else {
                        let t = turned * k as f64 / pieces as f64;
                        centre + DVec2::from_angle(t).rotate(pts[i] - centre)
                    };
                    out.push(Move::Arc {
                        to,
                        centre,
                        ccw,
                        width,
                    });
                }
                i = j;
            }
            None => {
                out.push(Move::Line {
                    to: pts[i + 1],
                    width: seg_w(i),
                });
                i += 1;
            }
        }
    }
    out
}

/// Whether the segments i..j print within `tol` of their mean width.
fn widths_even(i: usize, j: usize, seg_w: &impl Fn(usize) -> f64, tol: f64) -> bool {
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for k in i..j {
        lo = lo.min(seg_w(k));
        hi = hi.max(seg_w(k));
    }
    hi - lo <= 2.0 * tol
}

/// The circle through points i and those a third and two thirds of the
/// way to j (well apart even when the run closes on itself), if every
/// point from i to j lies on it within `deviation`, each step turns the
/// same way round it and bulges from its straight segment by at most
/// twice `deviation`, and they turn at most a whole turn: its centre, its
/// sense and how far the run turns (signed, rad).
fn arc_over(pts: &[DVec2], i: usize, j: usize, deviation: f64) -> Option<(DVec2, bool, f64)> {
    let third = (j - i) / 3;
    let (a, m, b) = (pts[i], pts[i + third.max(1)], pts[i + (2 * third).max(2)]);
    let centre = circumcentre(a, m, b)?;
    let r = a.distance(centre);
    if !(MIN_RADIUS..=MAX_RADIUS).contains(&r) {
        return None;
    }
    let ccw = (m - a).perp_dot(b - m) > 0.0;
    let mut turned = 0.0;
    for k in i..j {
        let (p, q) = (pts[k], pts[k + 1]);
        if (q.distance(centre) - r).abs() > deviation {
            return None;
        }
        // each step runs the arc's way
        let step = (p - centre).angle_to(q - centre);
        if (step > 0.0) != ccw || step == 0.0 {
            return None;
        }
        // nor may a step bulge out of its straight segment by more than
        // the chords the simplification left (each within `deviation` of
        // the beads' path, which lies between the chord and the arc)
        if r * (1.0 - (step * 0.5).cos()) > 2.0 * deviation {
            return None;
        }
        turned += step;
    }
    (turned.abs() <= std::f64::consts::TAU + crate::geom::tol::SAME)
        .then_some((centre, ccw, turned))
}

/// The centre of the circle through three points; none when they are in
/// a line.
fn circumcentre(a: DVec2, b: DVec2, c: DVec2) -> Option<DVec2> {
    let (ab, ac) = (b - a, c - a);
    let d = 2.0 * ab.perp_dot(ac);
    if d.abs() < crate::geom::tol::DEGENERATE {
        return None;
    }
    let (l1, l2) = (ab.length_squared(), ac.length_squared());
    let off = DVec2::new(ac.y * l1 - ab.y * l2, ab.x * l2 - ac.x * l1) / d;
    Some(a + off)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(r: f64, n: usize) -> Vec<DVec2> {
        (0..=n)
            .map(|k| DVec2::from_angle(std::f64::consts::TAU * k as f64 / n as f64) * r)
            .collect()
    }

    #[test]
    fn a_full_circle_is_a_few_arcs_of_its_length() {
        // 5 mm radius in 96 chords (each within 0.0107 mm of the circle)
        let pts = circle(5.0, 96);
        let widths = vec![0.45; pts.len()];
        let moves = fit(&pts, &widths, 0.0125, 0.03);
        assert!(moves.len() <= 4, "{moves:?}");
        assert!(
            moves
                .iter()
                .all(|m| matches!(m, Move::Arc { ccw: true, .. }))
        );
        // the arcs' length is the circle's, 2π · 5 = 31.416 mm, not the
        // chords' 31.405
        let mut at = pts[0];
        let mut length = 0.0;
        for m in &moves {
            length += m.length(at);
            at = match m {
                Move::Line { to, .. } | Move::Arc { to, .. } => *to,
            };
        }
        assert!(
            (length - std::f64::consts::TAU * 5.0).abs() < 1e-3,
            "{length}"
        );
        assert_eq!(at, pts[96]);
    }

    #[test]
    fn a_straight_or_zigzag_path_stays_lines() {
        let line: Vec<DVec2> = (0..10).map(|k| DVec2::new(k as f64, 0.0)).collect();
        let w = vec![0.45; 10];
        assert!(
            fit(&line, &w, 0.0125, 0.03)
                .iter()
                .all(|m| matches!(m, Move::Line { .. }))
        );
        let zig: Vec<DVec2> = (0..10)
            .map(|k| DVec2::new(k as f64, (k % 2) as f64 * 0.5))
            .collect();
        assert_eq!(fit(&zig, &w, 0.0125, 0.03).len(), 9);
    }

    #[test]
    fn points_on_a_circle_far_apart_are_not_an_arc_that_bulges_between() {
        // four points on a circle of radius 5, a quarter turn apart: the
        // path between them is straight, 2 mm inside the circle at most
        let pts: Vec<DVec2> = (0..4)
            .map(|k| DVec2::from_angle(std::f64::consts::FRAC_PI_2 * k as f64) * 5.0)
            .collect();
        let w = vec![0.45; 4];
        let moves = fit(&pts, &w, 0.0125, 0.03);
        assert!(
            moves.iter().all(|m| matches!(m, Move::Line { .. })),
            "{moves:?}"
        );
    }

    #[test]
    fn an_arc_is_not_fitted_across_a_change_of_width() {
        // a half circle whose second half is 0.2 mm wider: two arcs
        let pts: Vec<DVec2> = circle(5.0, 96)[..=48].to_vec();
        let widths: Vec<f64> = (0..pts.len())
            .map(|k| if k < 24 { 0.4 } else { 0.6 })
            .collect();
        let width = |m: &Move| match m {
            Move::Arc { width, .. } | Move::Line { width, .. } => *width,
        };
        // two arcs, one at each width (and the segment across the change
        // as a line at its mean)
        let moves = fit(&pts, &widths, 0.0125, 0.03);
        let arcs: Vec<f64> = moves
            .iter()
            .filter(|m| matches!(m, Move::Arc { .. }))
            .map(width)
            .collect();
        assert_eq!(arcs.len(), 2, "{moves:?}");
        assert!((arcs[0] - 0.4).abs() < 1e-9 && (arcs[1] - 0.6).abs() < 1e-9);
        // without the width test it is one run of both widths' mean (in
        // two pieces of a quarter turn): the test fails
        let one = fit(&pts, &widths, 0.0125, 1.0);
        assert!(one.iter().all(|m| (width(m) - 0.5).abs() < 0.01), "{one:?}");
    }
}
