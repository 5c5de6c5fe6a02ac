//! Beads along the medial axis of what the loops leave: one bead where
//! the part is within the width bounds, several side by side where it is
//! wider, the axis's forks trimmed so that a crossing gets one bead's
//! material.

use glam::DVec2;

use crate::geom::medial::{Branch, medial_axis};
use crate::geom::poly::Polygon;

/// Sampling step of the medial axis, mm.
const AXIS_STEP: f64 = 0.05;

/// A bead: points, footprint widths, closed.
pub(super) type Bead = (Vec<DVec2>, Vec<f64>, bool);

/// Beads along the medial axis of a thin part, and the area (mm²) of the
/// stretches too thin for `min_w` that no bead covers.
pub(super) fn medial_beads(part: &Polygon, min_w: f64, max_w: f64) -> (Vec<Bead>, f64) {
    let axis = medial_axis(part, AXIS_STEP);
    if axis.is_empty() {
        // no axis (the diagram failed): lines across the part, as the
        // classic gap fill lays them, rather than nothing
        let w = (min_w + max_w) * 0.5;
        let lines = crate::slice::toolpath::lines(std::slice::from_ref(part), 45.0, w);
        let beads: Vec<Bead> = lines
            .into_iter()
            .map(|(a, b)| (vec![a, b], vec![w, w], false))
            .collect();
        let out = if beads.is_empty() {
            part.area_mm2()
        } else {
            0.0
        };
        return (beads, out);
    }
    let trimmed = trim_forks(axis);
    let mut out = Vec::new();
    let mut left_out = 0.0;
    for (b, free) in trimmed {
        // runs of points wide enough for a bead; a run that starts or
        // ends at a free end of the chain keeps that end free
        let mut run: Vec<(DVec2, f64)> = Vec::new();
        let n = b.pts.len();
        let flush =
            |run: &mut Vec<(DVec2, f64)>, out: &mut Vec<Bead>, closed: bool, ends: [bool; 2]| {
                if run.len() >= 2 {
                    split_wide(std::mem::take(run), max_w, closed, ends, out);
                }
                run.clear();
            };
        let mut starts_free = free[0];
        for k in 0..n {
            let f = 2.0 * b.r[k];
            if f >= min_w {
                run.push((b.pts[k], f));
            } else {
                if k + 1 < n {
                    let d = b.pts[k].distance(b.pts[k + 1]);
                    left_out += d * f;
                }
                flush(&mut run, &mut out, false, [starts_free, false]);
                starts_free = false;
            }
        }
        let whole = run.len() == n;
        flush(
            &mut run,
            &mut out,
            b.closed && whole,
            [starts_free, free[1]],
        );
    }
    (out, left_out)
}

/// How many beads side by side fill a footprint `f` wide, at most `max_w`
/// each; a width a little over a whole number of beads (by up to
/// [`SPLIT_SLACK`]) keeps the smaller count, each bead a little wider, so
/// the count does not flicker with the axis's radius.
pub(super) fn bead_count(f: f64, max_w: f64) -> usize {
    ((f / (max_w * (1.0 + SPLIT_SLACK))).ceil() as usize).max(1)
}

/// See [`bead_count`].
const SPLIT_SLACK: f64 = 0.04;
/// Stretches of the axis with fewer points than this that would change
/// the bead count join their neighbours instead.
const MIN_RUN: usize = 12;

/// A run of axis points as beads side by side: as many as its width needs
/// ([`bead_count`]), each an equal share of the width, spaced across the
/// axis. Where the count changes, the beads of each count end and start.
fn split_wide(
    run: Vec<(DVec2, f64)>,
    max_w: f64,
    closed: bool,
    free: [bool; 2],
    out: &mut Vec<Bead>,
) {
    let n = run.len();
    let normal = |k: usize| {
        let a = run[if k == 0 && closed {
            n - 2
        } else {
            k.saturating_sub(1)
        }]
        .0;
        let b = run[(k + 1).min(n - 1)].0;
        (b - a).normalize_or_zero().perp()
    };
    // the count at each point, short stretches merged into their neighbours
    let mut count: Vec<usize> = run.iter().map(|p| bead_count(p.1, max_w)).collect();
    let mut k = 0;
    while k < n {
        let mut j = k;
        while j < n && count[j] == count[k] {
            j += 1;
        }
        if j - k < MIN_RUN && !(k == 0 && j == n) {
            let take = if k > 0 {
                count[k - 1]
            } else {
                count[j.min(n - 1)]
            };
            for c in &mut count[k..j] {
                *c = take;
            }
        }
        k = j;
    }
    let uniform = count.iter().all(|&c| c == count[0]);
    let mut k = 0;
    while k < n {
        let c = count[k];
        let mut j = k;
        while j < n && count[j] == c {
            j += 1;
        }
        for lane in 0..c {
            // lane centres across the width: (lane + ½)/c − ½ of it
            let off = (lane as f64 + 0.5) / c as f64 - 0.5;
            let (mut pts, mut feet): (Vec<DVec2>, Vec<f64>) = (k..j)
                .map(|i| (run[i].0 + normal(i) * (run[i].1 * off), run[i].1 / c as f64))
                .unzip();
            // at a free end the part goes on for the axis's radius: side
            // by side beads go on until their round ends reach its edge
            if c > 1 && pts.len() >= 2 {
                let reach = |i: usize| run[i].1 * 0.5 * (1.0 - 1.0 / c as f64);
                if k == 0 && free[0] {
                    let t = (pts[0] - pts[1]).normalize_or_zero();
                    pts.insert(0, pts[0] + t * reach(0));
                    feet.insert(0, feet[0]);
                }
                if j == n && free[1] {
                    let m = pts.len();
                    let t = (pts[m - 1] - pts[m - 2]).normalize_or_zero();
                    pts.push(pts[m - 1] + t * reach(n - 1));
                    feet.push(feet[m - 1]);
                }
            }
            if pts.len() >= 2 {
                out.push((pts, feet, closed && uniform));
            }
        }
        k = j;
    }
}

/// Where several branches meet (a fork of the axis, as where strokes
/// cross), the two that run on most nearly straight are joined into one
/// bead through the fork; the others stop short of it, where their round
/// ends just meet the through bead's footprint (the fork's radius plus
/// most of their own).
fn trim_forks(axis: Vec<Branch>) -> Vec<Chain> {
    let (partner, cut) = fork_joins(&axis);
    let trimmed = trim_ends(axis, &cut);
    chains(&trimmed, &partner, &cut)
}

/// A chain of the axis, and whether each of its ends (the first, the
/// last) is an end of the axis itself, not one stopped short of a
/// through bead at a fork: the part goes on past it for about its
/// radius, as at the square end of a band whose spokes into the
/// corners were pruned.
type Chain = (Branch, [bool; 2]);

/// A branch end: the branch's index, and whether it is the last point.
type End = (usize, bool);

/// At every fork, the straightest pair of branch ends joined
/// (`partner[i][end]`), and for the other ends the fork's radius they stop
/// short of (`cut[i]`, at the start and at the end; 0 for none).
#[allow(clippy::type_complexity)]
fn fork_joins(axis: &[Branch]) -> (Vec<[Option<End>; 2]>, Vec<(f64, f64)>) {
    let key = |p: DVec2| ((p.x * 1e4).round() as i64, (p.y * 1e4).round() as i64);
    let mut ends: crate::geom::hash::FastMap<(i64, i64), Vec<End>> = Default::default();
    let mut keys: Vec<(i64, i64)> = Vec::new();
    for (i, b) in axis.iter().enumerate() {
        if b.closed || b.pts.len() < 2 {
            continue;
        }
        for (at_end, p) in [(false, b.pts[0]), (true, b.pts[b.pts.len() - 1])] {
            let k = key(p);
            let v = ends.entry(k).or_default();
            if v.is_empty() {
                keys.push(k);
            }
            v.push((i, at_end));
        }
    }
    // the direction a branch leaves its end in, over about half a mm
    let leaving = |&(i, at_end): &End| {
        let b = &axis[i];
        let n = b.pts.len();
        let (p, q) = if at_end {
            (b.pts[n - 1], b.pts[n.saturating_sub(11)])
        } else {
            (b.pts[0], b.pts[10.min(n - 1)])
        };
        (q - p).normalize_or_zero()
    };
    let radius_at = |&(i, at_end): &End| {
        let b = &axis[i];
        if at_end { b.r[b.r.len() - 1] } else { b.r[0] }
    };
    // partner[i][end]: the branch end this one is joined to
    let mut partner: Vec<[Option<End>; 2]> = vec![[None, None]; axis.len()];
    let mut cut: Vec<(f64, f64)> = vec![(0.0, 0.0); axis.len()];
    for k in &keys {
        let v = &ends[k];
        if v.len() < 3 {
            continue;
        }
        let mut best: Option<(f64, usize, usize)> = None;
        for a in 0..v.len() {
            for b in a + 1..v.len() {
                if v[a].0 == v[b].0 {
                    continue;
                }
                let d = leaving(&v[a]).dot(leaving(&v[b]));
                if best.is_none_or(|x| d < x.0) {
                    best = Some((d, a, b));
                }
            }
        }
        let Some((_, a, b)) = best else { continue };
        partner[v[a].0][v[a].1 as usize] = Some(v[b]);
        partner[v[b].0][v[b].1 as usize] = Some(v[a]);
        let fork_r = radius_at(&v[a]).max(radius_at(&v[b]));
        for (m, e) in v.iter().enumerate() {
            if m != a && m != b {
                let c = if e.1 {
                    &mut cut[e.0].1
                } else {
                    &mut cut[e.0].0
                };
                *c = fork_r;
            }
        }
    }
    (partner, cut)
}

/// The stopped ends trimmed: points dropped until the round end (radius r
/// at the new end) reaches no nearer the fork than its radius less 40 %.
fn trim_ends(axis: Vec<Branch>, cut: &[(f64, f64)]) -> Vec<Option<Branch>> {
    axis.into_iter()
        .zip(cut)
        .map(|(b, &(c0, c1))| {
            if b.pts.len() < 2 {
                return None;
            }
            if c0 == 0.0 && c1 == 0.0 {
                return Some(b);
            }
            let (a, z) = (b.pts[0], b.pts[b.pts.len() - 1]);
            let clear = |k: usize, c: f64, from: DVec2| {
                c == 0.0 || b.pts[k].distance(from) >= c + 0.6 * b.r[k]
            };
            let keep: Vec<usize> = (0..b.pts.len())
                .filter(|&k| clear(k, c0, a) && clear(k, c1, z))
                .collect();
            (keep.len() >= 2).then(|| Branch {
                pts: keep.iter().map(|&k| b.pts[k]).collect(),
                r: keep.iter().map(|&k| b.r[k]).collect(),
                closed: false,
            })
        })
        .collect()
}

/// The joined branches walked into chains: from the ends with no partner
/// first, then around the loops that are left.
fn chains(
    trimmed: &[Option<Branch>],
    partner: &[[Option<End>; 2]],
    cut: &[(f64, f64)],
) -> Vec<Chain> {
    let mut used = vec![false; trimmed.len()];
    let mut out = Vec::new();
    for i in 0..trimmed.len() {
        if used[i] || trimmed[i].is_none() {
            continue;
        }
        if let Some(b) = &trimmed[i]
            && b.closed
        {
            used[i] = true;
            out.push((b.clone(), [false; 2]));
            continue;
        }
        for end in [false, true] {
            if !used[i] && partner[i][end as usize].is_none_or(|(n, _)| trimmed[n].is_none()) {
                walk(trimmed, partner, cut, (i, end), &mut used, &mut out);
            }
        }
    }
    for i in 0..trimmed.len() {
        if !used[i] && trimmed[i].is_some() {
            walk(trimmed, partner, cut, (i, false), &mut used, &mut out);
        }
    }
    out
}

/// One chain from `start`, leaving by the other end of each branch into
/// its partner, until an end with none (or back at the start: a loop).
fn walk(
    trimmed: &[Option<Branch>],
    partner: &[[Option<End>; 2]],
    cut: &[(f64, f64)],
    (start, from_end): End,
    used: &mut [bool],
    out: &mut Vec<Chain>,
) {
    let uncut = |(i, at_end): End| if at_end { cut[i].1 } else { cut[i].0 } == 0.0;
    let first_free = uncut((start, from_end));
    let mut last_free = false;
    let mut pts: Vec<DVec2> = Vec::new();
    let mut r: Vec<f64> = Vec::new();
    let (mut i, mut at_end) = (start, from_end);
    let mut closed = false;
    loop {
        used[i] = true;
        let Some(b) = &trimmed[i] else { break };
        let seq: Vec<usize> = if at_end {
            (0..b.pts.len()).rev().collect()
        } else {
            (0..b.pts.len()).collect()
        };
        for (j, &k) in seq.iter().enumerate() {
            if j == 0 && pts.last() == Some(&b.pts[k]) {
                continue;
            }
            pts.push(b.pts[k]);
            r.push(b.r[k]);
        }
        // leave by the other end
        let other = !at_end;
        last_free = uncut((i, other));
        match partner[i][other as usize] {
            Some((n, e)) if !used[n] && trimmed[n].is_some() => {
                i = n;
                at_end = e;
            }
            Some((n, _)) if n == start => {
                closed = true;
                break;
            }
            _ => break,
        }
    }
    if pts.len() >= 2 {
        if closed && pts.first() == pts.last() {
            pts.pop();
            r.pop();
        }
        let free = if closed {
            [false; 2]
        } else {
            [first_free, last_free]
        };
        out.push((Branch { pts, r, closed }, free));
    }
}
