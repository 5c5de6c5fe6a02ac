//! Paths as simple as the shape allows, before they become G-code: a
//! point is dropped where the path stays within a distance tolerance of
//! the straight move that replaces it, and every bead width the move
//! covers stays within a width tolerance of the width it prints at (a
//! move prints at the mean of its ends' widths), or its footprint within
//! an area tolerance of theirs. So a bead's width changes along a path
//! only where the part's thickness does. The kept points' widths are
//! then fitted, so that each move puts down the plastic of the beads it
//! replaces. Cura's
//! `meshfix_maximum_deviation` and PrusaSlicer's `gcode_resolution` are
//! the models of the distance tolerance.
//!
//! Gap-fill strands too short, or with too little plastic, to print
//! cleanly ("specks") are dropped and counted.

use glam::DVec2;
use serde::Serialize;

use super::flow::Flow;
use super::toolpath::{Path, Role, Specks};
use crate::geom::outline::segment_distance;

/// How far a path may be simplified, and which gap-fill strands are
/// specks; all mm (the volume mm³).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Resolution {
    /// The most a simplified path strays from the beads' path.
    pub deviation: f64,
    /// The most a bead's width differs from the width its move prints at.
    pub width: f64,
    /// More than `width` is allowed while a move's footprint differs
    /// from its beads' by at most this area, mm² (Cura's maximum
    /// extrusion area deviation): the steep tapers at a stroke's corners
    /// need not change width every 0.05 mm.
    pub area: f64,
    /// A move shorter than this is merged into its neighbours, where the
    /// point dropped lies within half of it from the merged move: the
    /// tight corners of a stroke's axis, a few hundredths of a
    /// millimetre each, that a planner can only take one at a time.
    pub min_move: f64,
    /// Gap-fill strands shorter than this are specks.
    pub min_strand: f64,
    /// Gap-fill strands of less plastic than this are specks.
    pub min_strand_volume: f64,
}

impl Default for Resolution {
    fn default() -> Self {
        use crate::profile::resolution as d;
        Resolution {
            deviation: d::PATH_DEVIATION,
            width: d::WIDTH_DEVIATION,
            area: d::AREA_DEVIATION,
            min_move: d::MIN_MOVE,
            min_strand: d::MIN_GAP_FILL_LENGTH,
            min_strand_volume: d::MIN_GAP_FILL_VOLUME,
        }
    }
}

/// The most points one move may stand for: a bound on the work per move
/// (each candidate is checked against every point it covers).
const MAX_SPAN: usize = 1024;

/// `path` with every point dropped that the tolerances allow, working
/// forward from its start: each move reaches as far as it can while the
/// points it covers lie within `r.deviation` of it and their widths
/// within `r.width` of its own. A loop keeps its first point (the seam is
/// chosen among the points kept).
pub fn simplify(path: &mut Path, r: &Resolution) {
    let n = path.pts.len();
    if n <= 2 {
        return;
    }
    // a loop is simplified as the open path back to its start
    let (pts, widths): (Vec<DVec2>, Vec<f64>) = if path.closed {
        let mut p = path.pts.clone();
        let mut w = path.widths.clone();
        p.push(p[0]);
        w.push(w[0]);
        (p, w)
    } else {
        (
            std::mem::take(&mut path.pts),
            std::mem::take(&mut path.widths),
        )
    };
    let keep = kept(&pts, &widths, r);
    let mut out_p: Vec<DVec2> = keep.iter().map(|&k| pts[k]).collect();
    let mut out_w = fitted_widths(&pts, &widths, &keep, r.width);
    merge_short(&mut out_p, &mut out_w, path.closed, r);
    if path.closed {
        out_p.pop();
        out_w.pop();
        // a loop needs three points to hold any area
        if out_p.len() < 3 {
            return;
        }
    }
    path.pts = out_p;
    path.widths = out_w;
}

/// The indices kept of an open path: the first, the last, and each point
/// where a move can reach no further.
fn kept(pts: &[DVec2], widths: &[f64], r: &Resolution) -> Vec<usize> {
    let n = pts.len();
    let mut keep = vec![0];
    let mut a = 0;
    while a + 1 < n {
        let mut b = a + 1;
        // the widths covered so far, for the width test in O(1)
        let (mut lo, mut hi) = (widths[a].min(widths[b]), widths[a].max(widths[b]));
        while b + 1 < n && b + 1 - a <= MAX_SPAN {
            let c = b + 1;
            let (l2, h2) = (lo.min(widths[c]), hi.max(widths[c]));
            let mean = (widths[a] + widths[c]) * 0.5;
            let within = h2 - mean <= r.width && mean - l2 <= r.width;
            if !within && area_off(pts, widths, a, c, mean) > r.area {
                break;
            }
            if (a + 1..c).any(|k| segment_distance(pts[k], pts[a], pts[c]) > r.deviation) {
                break;
            }
            (lo, hi) = (l2, h2);
            b = c;
        }
        keep.push(b);
        a = b;
    }
    keep
}

/// How many times [`fitted_widths`] goes along the path.
const FIT_SWEEPS: usize = 8;

/// The widths at the points `keep` of a path (`pts`, `widths`): the
/// moves between them print at the mean of their ends' widths, and that
/// mean is fitted to the mean width (by length) of the beads each move
/// replaces, so that a move that covers a taper puts down the plastic
/// its beads would, neither more nor less. The fit goes along the moves
/// a few times, setting each move's mean to its own by moving its two
/// ends alike (the least change that does, as Kaczmarz's method finds);
/// no width moves by more than `tol` from the beads' own at that point.
fn fitted_widths(pts: &[DVec2], widths: &[f64], keep: &[usize], tol: f64) -> Vec<f64> {
    let orig: Vec<f64> = keep.iter().map(|&k| widths[k]).collect();
    let mut w = orig.clone();
    let target: Vec<f64> = keep
        .windows(2)
        .map(|ab| {
            let (mut length, mut sum) = (0.0, 0.0);
            for k in ab[0] + 1..=ab[1] {
                let l = pts[k - 1].distance(pts[k]);
                length += l;
                sum += l * (widths[k - 1] + widths[k]) * 0.5;
            }
            if length > 0.0 {
                sum / length
            } else {
                (widths[ab[0]] + widths[ab[1]]) * 0.5
            }
        })
        .collect();
    for _ in 0..FIT_SWEEPS {
        for (k, t) in target.iter().enumerate() {
            // (a nanometre is no change: a bead of one width keeps it)
            let d = t - (w[k] + w[k + 1]) * 0.5;
            if d.abs() > crate::geom::tol::SAME_MM {
                w[k] += d;
                w[k + 1] += d;
            }
        }
    }
    for (w, o) in w.iter_mut().zip(&orig) {
        *w = w.clamp(o - tol, o + tol);
    }
    w
}

/// Moves shorter than `r.min_move` merged away. At an end of an open
/// path, the point between the short move and its neighbour is dropped
/// where it lies within half of that length of the merged move, and the
/// end takes the dropped point's width, so the neighbour keeps its own.
/// Inside a path the short move collapses to its middle, at the mean of
/// its ends' widths, where that moves each neighbour's width by at most
/// `r.width` (a quarter of the two ends' difference). The first and last
/// points stay where they are.
fn merge_short(pts: &mut Vec<DVec2>, widths: &mut Vec<f64>, closed: bool, r: &Resolution) {
    let mut k = 0;
    while k + 1 < pts.len() && pts.len() > 2 {
        let last = pts.len() - 1;
        if pts[k].distance(pts[k + 1]) >= r.min_move {
            k += 1;
            continue;
        }
        // the short move is k → k + 1
        let open_end = !closed && (k == 0 || k + 1 == last);
        if open_end {
            // drop the inner point of the two, if the path stays near
            let (drop, end) = if k == 0 { (1, 0) } else { (k, k + 1) };
            let (a, b) = if k == 0 {
                (pts[0], pts[2])
            } else {
                (pts[k - 1], pts[k + 1])
            };
            if segment_distance(pts[drop], a, b) <= r.min_move * 0.5 {
                widths[end] = widths[drop];
                pts.remove(drop);
                widths.remove(drop);
                k = k.saturating_sub(1);
                continue;
            }
        } else if k > 0 && k + 1 < last && (widths[k] - widths[k + 1]).abs() * 0.25 <= r.width {
            pts[k] = (pts[k] + pts[k + 1]) * 0.5;
            widths[k] = (widths[k] + widths[k + 1]) * 0.5;
            pts.remove(k + 1);
            widths.remove(k + 1);
            k -= 1;
            continue;
        }
        k += 1;
    }
}

/// How far the footprint of one move from `a` to `c` at width `w` is from
/// that of the moves it replaces, each at its own mean width: Σ length ×
/// |width − w|, mm².
fn area_off(pts: &[DVec2], widths: &[f64], a: usize, c: usize, w: f64) -> f64 {
    (a + 1..=c)
        .map(|k| pts[k - 1].distance(pts[k]) * ((widths[k - 1] + widths[k]) * 0.5 - w).abs())
        .sum()
}

/// Whether a gap-fill strand is a speck: shorter than `r.min_strand`, or
/// with less plastic (its footprint area times the layer height) than
/// `r.min_strand_volume`. Returns its footprint area when it is.
pub fn speck(path: &Path, height: f64, r: &Resolution) -> Option<f64> {
    if path.role != Role::GapFill || path.closed {
        return None;
    }
    let mut length = 0.0;
    let mut area = 0.0;
    for k in 1..path.pts.len() {
        let l = path.pts[k - 1].distance(path.pts[k]);
        let w = (path.widths[k - 1] + path.widths[k]) * 0.5;
        let foot = Flow { width: w, height }.spacing();
        length += l;
        area += l * foot;
    }
    (length < r.min_strand || area * height < r.min_strand_volume).then_some(area)
}

/// Every path of a layer simplified, and its specks dropped and counted.
pub fn tidy(paths: &mut Vec<Path>, height: f64, r: &Resolution) -> Specks {
    let mut dropped = Specks::default();
    paths.retain_mut(|p| {
        if let Some(area) = speck(p, height, r) {
            dropped.count += 1;
            dropped.area += area;
            return false;
        }
        simplify(p, r);
        true
    });
    dropped
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tolerances the tests work their numbers out for.
    const R: Resolution = Resolution {
        deviation: 0.0125,
        width: 0.025,
        area: 0.003,
        min_move: 0.1,
        min_strand: 0.3,
        min_strand_volume: 0.004,
    };

    fn line(n: usize, len: f64, w: impl Fn(f64) -> f64) -> Path {
        let pts: Vec<DVec2> = (0..=n)
            .map(|k| DVec2::new(len * k as f64 / n as f64, 0.0))
            .collect();
        let widths = pts.iter().map(|p| w(p.x / len)).collect();
        Path {
            role: Role::GapFill,
            pts,
            widths,
            closed: false,
        }
    }

    #[test]
    fn a_straight_bead_of_one_width_is_one_move() {
        let mut p = line(200, 10.0, |_| 0.4);
        simplify(&mut p, &R);
        assert_eq!(p.pts, vec![DVec2::ZERO, DVec2::new(10.0, 0.0)]);
        assert_eq!(p.widths, vec![0.4, 0.4]);
    }

    #[test]
    fn a_move_over_a_curved_taper_puts_down_its_beads_plastic() {
        // widths 0.3 → 0.6 mm along a parabola over 10 mm (the mean of the
        // beads is 0.4, the mean of the ends 0.45); a loose area tolerance
        // lets a few moves cover it, each printed at the mean of its ends.
        // Fitted, those means are the beads' own: the footprint (length ×
        // width) is the beads', where the ends' widths alone would put
        // down up to 12 % more
        let mut p = line(500, 10.0, |t| 0.3 + 0.3 * t * t);
        let foot = |p: &Path| -> f64 {
            p.pts
                .windows(2)
                .zip(p.widths.windows(2))
                .map(|(q, w)| q[0].distance(q[1]) * (w[0] + w[1]) * 0.5)
                .sum()
        };
        let beads = foot(&p);
        assert!((beads - 4.0).abs() < 1e-3, "{beads}");
        let r = Resolution {
            area: 0.5,
            width: 0.05,
            ..R
        };
        simplify(&mut p, &r);
        assert!(p.pts.len() < 10, "{} points", p.pts.len());
        let got = foot(&p);
        assert!((got / beads - 1.0).abs() < 0.01, "{got} for {beads}");
        // no width moved by more than the tolerance from the beads' own
        for (q, w) in p.pts.iter().zip(&p.widths) {
            let own = 0.3 + 0.3 * (q.x / 10.0).powi(2);
            assert!((w - own).abs() <= 0.05 + 1e-9, "{w} at x = {}", q.x);
        }
    }

    #[test]
    fn a_linear_ramp_is_one_move_per_two_width_tolerances() {
        // 0.2 → 0.5 mm over 10 mm in 250 samples, 0.0012 mm of width
        // each; a move may cover widths within ±0.025 of its mean, so it
        // spans ⌊0.05 / 0.0012⌋ = 41 samples (0.0492 mm of width), and the
        // 250 take ⌈250 / 41⌉ = 7 moves
        let mut p = line(250, 10.0, |t| 0.2 + 0.3 * t);
        let r = R;
        simplify(&mut p, &r);
        assert_eq!(p.pts.len() - 1, 7, "{:?}", p.widths);
        for k in 1..p.pts.len() {
            assert!(p.widths[k] - p.widths[k - 1] <= 2.0 * r.width + 1e-9);
        }
        // with the width test off the ramp is one move: the test fails
        let mut q = line(250, 10.0, |t| 0.2 + 0.3 * t);
        simplify(&mut q, &Resolution { width: 1.0, ..R });
        assert_eq!(q.pts.len(), 2);
        // and so is it with an area tolerance larger than its 0.75 mm²
        // of footprint difference
        let mut q = line(250, 10.0, |t| 0.2 + 0.3 * t);
        simplify(&mut q, &Resolution { area: 0.8, ..R });
        assert_eq!(q.pts.len(), 2);
    }

    #[test]
    fn a_steep_taper_takes_fewer_moves_within_the_area_tolerance() {
        // a corner's taper: 0.1 → 0.5 mm over 0.4 mm in 0.05 mm steps
        let taper = || line(8, 0.4, |t| 0.1 + 0.4 * t);
        // (short moves are not merged here: that is the next test's)
        let r = Resolution { min_move: 0.0, ..R };
        let mut p = taper();
        simplify(&mut p, &r);
        // every move's footprint within 0.003 mm² of its steps'
        for k in 1..p.pts.len() {
            let w = (p.widths[k - 1] + p.widths[k]) * 0.5;
            let l = p.pts[k - 1].distance(p.pts[k]);
            let steps = (l / 0.05).round() as usize;
            let x0 = p.pts[k - 1].x;
            let off: f64 = (0..steps)
                .map(|j| {
                    let mid = (x0 + 0.05 * (j as f64 + 0.5)) / 0.4;
                    0.05 * ((0.1 + 0.4 * mid) - w).abs()
                })
                .sum();
            assert!(off <= 0.003 + 1e-12, "{off}");
        }
        let moves = p.pts.len() - 1;
        // no area tolerance: one move per 0.05 mm of width, each step
        let mut q = taper();
        simplify(&mut q, &Resolution { area: 0.0, ..r });
        assert_eq!(q.pts.len() - 1, 8);
        assert!(moves < 8, "{moves}");
    }

    #[test]
    fn a_short_move_at_a_corner_is_merged_into_its_neighbours() {
        // 2 mm along x, a 0.067 mm step across the corner, then 2 mm up:
        // the corner (2, 0) lies 0.03 mm from the merged move
        let pts = vec![
            DVec2::ZERO,
            DVec2::new(2.0, 0.0),
            DVec2::new(2.06, 0.03),
            DVec2::new(2.06, 2.0),
        ];
        let mut p = Path::uniform(Role::GapFill, pts.clone(), 0.4, false);
        simplify(&mut p, &R);
        assert_eq!(p.pts.len(), 3, "{:?}", p.pts);
        assert!(p.pts.windows(2).all(|w| w[0].distance(w[1]) >= 0.1));
        // with no minimum the step stays: the test fails
        let mut q = Path::uniform(Role::GapFill, pts, 0.4, false);
        simplify(&mut q, &Resolution { min_move: 0.0, ..R });
        assert_eq!(q.pts.len(), 4);
    }

    #[test]
    fn a_short_end_is_merged_and_its_neighbour_keeps_its_width() {
        // a 2 mm strand 0.4 wide ending in a 0.05 mm stub at 0.2: the
        // stub goes, the strand's last move still prints at 0.4
        let pts = vec![DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.05, 0.01)];
        let mut p = Path {
            role: Role::GapFill,
            pts,
            widths: vec![0.4, 0.4, 0.2],
            closed: false,
        };
        simplify(&mut p, &R);
        assert_eq!(p.pts, vec![DVec2::ZERO, DVec2::new(2.05, 0.01)]);
        assert_eq!(p.widths, vec![0.4, 0.4]);
        // inside a path, a short move between widths 0.2 apart stays: a
        // collapse would move each neighbour's width by 0.05, more than
        // the 0.025 allowed
        let pts = vec![
            DVec2::ZERO,
            DVec2::new(2.0, 0.0),
            DVec2::new(2.05, 0.05),
            DVec2::new(2.05, 2.0),
        ];
        let mut q = Path {
            role: Role::GapFill,
            pts: pts.clone(),
            widths: vec![0.4, 0.4, 0.2, 0.2],
            closed: false,
        };
        simplify(&mut q, &R);
        assert_eq!(q.pts, pts);
    }

    #[test]
    fn a_curve_keeps_the_points_its_chords_need() {
        // a quarter circle of radius 5 in 1,000 steps: a chord of angle θ
        // strays r(1 − cos θ/2), so within 0.0125 mm a chord spans at most
        // 2·acos(1 − 0.0125/5) = 0.1414 rad, and π/2 needs 12 of them
        // (the 12th 0.016 rad, 0.08 mm, short of `min_move`: it is merged
        // into the 11th, which then strays 0.0154 mm, within half of it)
        let r = 5.0;
        let pts: Vec<DVec2> = (0..=1000)
            .map(|k| DVec2::from_angle(std::f64::consts::FRAC_PI_2 * k as f64 / 1000.0) * r)
            .collect();
        for (min_move, moves, within) in [(0.0, 12, 0.0125), (0.1, 11, 0.05)] {
            let mut p = Path::uniform(Role::OuterWall, pts.clone(), 0.45, false);
            let res = Resolution { min_move, ..R };
            simplify(&mut p, &res);
            assert_eq!(p.pts.len() - 1, moves);
            for q in &pts {
                let near = p
                    .pts
                    .windows(2)
                    .map(|w| segment_distance(*q, w[0], w[1]))
                    .fold(f64::MAX, f64::min);
                assert!(near <= within + 1e-12);
            }
        }
    }

    #[test]
    fn a_loop_keeps_its_start_and_its_corners() {
        let mut pts = Vec::new();
        for k in 0..40 {
            pts.push(DVec2::new(k as f64 * 0.25, 0.0));
        }
        for k in 0..40 {
            pts.push(DVec2::new(10.0, k as f64 * 0.25));
        }
        for k in 0..40 {
            pts.push(DVec2::new(10.0 - k as f64 * 0.25, 10.0));
        }
        for k in 0..40 {
            pts.push(DVec2::new(0.0, 10.0 - k as f64 * 0.25));
        }
        let mut p = Path::uniform(Role::OuterWall, pts, 0.45, true);
        simplify(&mut p, &R);
        assert_eq!(
            p.pts,
            vec![
                DVec2::ZERO,
                DVec2::new(10.0, 0.0),
                DVec2::new(10.0, 10.0),
                DVec2::new(0.0, 10.0)
            ]
        );
    }

    #[test]
    fn a_speck_under_the_minimum_is_gone_and_counted() {
        let r = R;
        // 0.2 mm of gap fill: shorter than 0.3
        let short = line(4, 0.2, |_| 0.3);
        // 5 mm of it, 0.3 wide at 0.2 high: about 0.25 mm³
        let long = line(100, 5.0, |_| 0.3);
        // a wall of the same 0.2 mm is no speck: only gap fill is dropped
        let wall = Path {
            role: Role::InnerWall,
            ..line(4, 0.2, |_| 0.3)
        };
        let mut paths = vec![short, long, wall];
        let dropped = tidy(&mut paths, 0.2, &r);
        assert_eq!(dropped.count, 1);
        let foot = Flow {
            width: 0.3,
            height: 0.2,
        }
        .spacing();
        assert!((dropped.area - 0.2 * foot).abs() < 1e-9);
        assert_eq!(paths.len(), 2);
        assert!(paths.iter().all(|p| p.length() > 0.19));
        // with no minimum nothing is dropped: the test fails
        let mut again = vec![line(4, 0.2, |_| 0.3)];
        let none = tidy(
            &mut again,
            0.2,
            &Resolution {
                min_strand: 0.0,
                min_strand_volume: 0.0,
                ..r
            },
        );
        assert_eq!((none.count, again.len()), (0, 1));
    }
}
