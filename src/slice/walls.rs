//! Walls that fit the part: beads whose count and width follow the local
//! thickness, so that their footprints tile the region.
//!
//! Every width here is a bead's *footprint* (Slic3r's spacing): a bead of
//! extrusion width w laid h high covers `w − h·(1 − π/4)`. The paths carry
//! extrusion widths, converted once at the end.
//!
//! 1. **Loops where a pair of whole beads fits.** Loop k's centre line lies
//!    s/2 inside what the loops before it left, but only where that is at
//!    least 2s thick (s the nominal footprint): an opening by s keeps the
//!    loop from running into its twin across a stroke. So the outer loop's
//!    footprint starts at the region's edge, not inside it.
//! 2. **The rest along its medial axis.** What no loop can take (parts
//!    under two beads thick, and what the loops leave between them) is
//!    filled by beads along the rest's medial axis
//!    ([`crate::geom::medial`]), each point as wide as the rest is there
//!    (twice the inscribed radius): one bead where that is within the
//!    width bounds, two side by side where it is wider. Where it is
//!    thinner than the minimum, the bead stops; the area left out is
//!    counted. Side by side beads go on past a free end of the axis
//!    until their round ends reach the part's edge there.
//! 3. **Junctions.** At a fork of the axis the widest branch goes through;
//!    the others start where they leave the through bead's footprint, so
//!    crossings of strokes get one bead's material, not three.
//! 4. **Infill** takes what lies inside the last loop where it is at least
//!    2s thick; thinner parts of it join the rest. Infill parts smaller
//!    than `solid_below` are filled solid by more loops (and their rest),
//!    as at the crossings of strokes.

use glam::DVec2;
use rayon::prelude::*;

use super::Settings;
use super::toolpath::{Path, Role, Shell};
use crate::geom::clip;
use crate::geom::medial::{Branch, medial_axis};
use crate::geom::poly::{BBox, Polygon, same_within};
use crate::units::IPoint;

/// A skin part thinner than this many bead footprints on average (twice
/// its area over its outline) takes loops, not lines: on a ring with a
/// 3 mm wall (a skin band 3.4 footprints wide between the walls) lines
/// leave 1.7 % over-fill and 3.3 % voids, loops 0.5 % and 0.6 %; any
/// bound from 4 to 8 gives the same there and on the default pattern,
/// whose skins are broader.
const BAND_FOOTPRINTS: f64 = 5.0;

/// Sampling step of the medial axis, mm.
const AXIS_STEP: f64 = 0.05;
/// Regions grown back by this much more than they were shrunk, so that
/// the differences find only the truly thin parts (as in the classic
/// walls' gap fill).
const MARGIN: f64 = 0.005;

/// The [`Shell`] of `region` with variable-width walls, for layers
/// `height` mm high; its `left_out` is the area (mm²) too thin for the
/// narrowest bead. Its paths are simplified and its specks dropped
/// ([`super::simplify::tidy`]).
pub fn shell(region: &[Polygon], height: f64, s: &Settings) -> Shell {
    // the parts of a layer are apart, and every step stays inside its
    // part: one part at a time, in parallel, joined in order; the tiles
    // of a tessellation are one part's copies, and share its shell
    let parts = per_shape(
        region,
        |p| part_shell(std::slice::from_ref(p), height, s),
        |sh, d| Shell {
            paths: moved(&sh.paths, d),
            infill: sh.infill.iter().map(|p| p.translated(d)).collect(),
            left_out: sh.left_out,
            specks: sh.specks,
        },
    );
    let mut out = Shell::default();
    for p in parts {
        out.paths.extend(p.paths);
        out.infill.extend(p.infill);
        out.left_out += p.left_out;
        out.specks.add(p.specks);
    }
    out
}

/// `f` of each part of `region`, in order, worked out once per shape:
/// a part that is an earlier one moved (the tiles of a tessellation),
/// within [`clip::SAME_UM`] as the layers that share a shell are, takes
/// that one's result moved by `mv`. The shapes are worked out in
/// parallel.
fn per_shape<T: Send + Sync>(
    region: &[Polygon],
    f: impl Fn(&Polygon) -> T + Sync,
    mv: impl Fn(&T, IPoint) -> T,
) -> Vec<T> {
    let tol = clip::SAME_UM as f64 / crate::units::UM_PER_MM;
    // the first part of each shape, with its bounds and where its
    // centroid lies in them (cheap tests before the vertex by vertex one:
    // a mirrored or turned tile has other bounds or another centroid)
    let mut shapes: Vec<(&Polygon, BBox, DVec2)> = Vec::new();
    // each part as (its shape, how far it lies from the shape's first)
    let of: Vec<(usize, IPoint)> = region
        .iter()
        .map(|p| {
            let b = p.bbox();
            let c = crate::geom::measure::centroid(std::slice::from_ref(p)) - b.min;
            let alike = shapes.iter().enumerate().find_map(|(k, (q, qb, qc))| {
                if q.holes.len() != p.holes.len()
                    || (b.size() - qb.size()).abs().max_element() > 2.0 * tol
                    || (c - *qc).abs().max_element() > 2.0 * tol
                {
                    return None;
                }
                let d = IPoint::from_mm(b.min - qb.min);
                same_within(&p.translated(IPoint::new(-d.x, -d.y)), q, clip::SAME_UM)
                    .then_some((k, d))
            });
            alike.unwrap_or_else(|| {
                shapes.push((p, b, c));
                (shapes.len() - 1, IPoint::new(0, 0))
            })
        })
        .collect();
    let done: Vec<T> = shapes.par_iter().map(|(p, ..)| f(p)).collect();
    if done.len() == region.len() {
        return done; // no two alike: each part's own, in order
    }
    of.iter().map(|&(k, d)| mv(&done[k], d)).collect()
}

/// `paths` moved by `d`.
fn moved(paths: &[Path], d: IPoint) -> Vec<Path> {
    let d = d.to_mm();
    paths
        .iter()
        .map(|p| Path {
            pts: p.pts.iter().map(|q| *q + d).collect(),
            ..p.clone()
        })
        .collect()
}

/// [`shell`] of one part.
fn part_shell(region: &[Polygon], height: f64, s: &Settings) -> Shell {
    let sp = s.width - super::flow::rounding(height);
    let mut paths = Vec::new();
    let mut rest: Vec<Polygon> = Vec::new();
    let inner = loops(
        region,
        sp,
        s.perimeters,
        true,
        s.width,
        &mut paths,
        &mut rest,
    );
    // the infill: what is left inside, where it holds two beads
    let room = two_beads(&inner, sp, &mut rest);
    // small parts of it (as where strokes cross) are filled solid by more
    // loops, like PrusaSlicer's solid infill below an area
    let (small, big): (Vec<Polygon>, Vec<Polygon>) =
        room.into_iter().partition(|p| p.area_mm2() < s.solid_below);
    let left = loops(&small, sp, u32::MAX, false, s.width, &mut paths, &mut rest);
    rest.extend(left);
    let left_out = fill_rest(rest, height, s, Role::GapFill, &mut paths);
    // infill lines end at the walls' footprint (their round ends lie on
    // it; lines meet the walls at an angle, where a shorter line leaves a
    // wedge of void)
    let infill = big;
    // simplified here, once for each shape, not for each of its copies
    let specks = super::simplify::tidy(&mut paths, height, &s.resolution);
    Shell {
        paths,
        infill,
        left_out,
        specks,
    }
}

/// A solid skin that fits its part, as the walls do: lines at `angle`
/// degrees, joined into zigzags, where the part holds two beads, and
/// what they leave along its medial axis. A part smaller than
/// `solid_below`, or a band thinner than five footprints, takes loops
/// inward to the middle instead, as the small parts inside the walls do.
pub fn solid(region: &[Polygon], height: f64, angle: f64, s: &Settings) -> Vec<Path> {
    // a part at a time, as the walls are: the tiles share their skin
    per_shape(
        region,
        |p| part_solid(std::slice::from_ref(p), height, angle, s),
        |paths, d| moved(paths, d),
    )
    .concat()
}

/// [`solid`] of one part.
fn part_solid(region: &[Polygon], height: f64, angle: f64, s: &Settings) -> Vec<Path> {
    let sp = s.width - super::flow::rounding(height);
    let mut paths = Vec::new();
    let mut rest = Vec::new();
    // a band (a ring's skin between its walls) is a few loops along it,
    // where lines across it would be short, each with two ends
    let (area, outline) = region.iter().fold((0.0, 0.0), |(a, o), p| {
        (a + p.area_mm2(), o + p.perimeter_mm())
    });
    let band = outline > 0.0 && 2.0 * area / outline < BAND_FOOTPRINTS * sp;
    if area < s.solid_below || band {
        let left = loops(region, sp, u32::MAX, false, s.width, &mut paths, &mut rest);
        rest.extend(left);
    } else {
        let room = two_beads(region, sp, &mut rest);
        paths = super::toolpath::zigzag_paths(&room, angle, sp, s.width);
    }
    for p in &mut paths {
        p.role = Role::Solid;
    }
    fill_rest(rest, height, s, Role::Solid, &mut paths);
    paths
}

/// What of `region` holds two whole beads of footprint `sp` side by
/// side (an opening by `sp`); the thinner rest goes to `rest`.
fn two_beads(region: &[Polygon], sp: f64, rest: &mut Vec<Polygon>) -> Vec<Polygon> {
    let wide = clip::offset_each_miter(&clip::offset_each_miter(region, -sp), sp + MARGIN);
    let room = clip::intersect_each(region, &wide);
    rest.extend(clip::difference_each(region, &room));
    room
}

/// Beads along the medial axis of every part of `rest`, as `role`, into
/// `paths`; returns the area (mm²) too thin for the narrowest bead.
fn fill_rest(
    rest: Vec<Polygon>,
    height: f64,
    s: &Settings,
    role: Role,
    paths: &mut Vec<Path>,
) -> f64 {
    let (min_w, max_w) = (s.min_width, s.max_width);
    // rings that touch at a point are parted by a micrometre first: the
    // diagram wants segments that meet only end to end
    let rest = clip::tidy(rest);
    let parts: Vec<(Vec<Bead>, f64)> = rest
        .par_iter()
        .filter(|p| p.area_mm2() > 1e-4)
        .map(|part| medial_beads(part, min_w, max_w))
        .collect();
    let mut left_out = 0.0;
    for (beads, out) in parts {
        left_out += out;
        for (pts, feet, closed) in beads {
            paths.push(Path {
                role,
                widths: feet
                    .iter()
                    .map(|&f| f + super::flow::rounding(height))
                    .collect(),
                pts,
                closed,
            });
        }
    }
    left_out
}

/// Up to `count` loops of nominal footprint `sp` into `region`, each where
/// what the loops before it left holds a pair of whole beads; the thin
/// parts they leave go to `rest`. The first is the outer wall when
/// `outer`. Returns what lies inside the last loop.
fn loops(
    region: &[Polygon],
    sp: f64,
    count: u32,
    outer: bool,
    width: f64,
    paths: &mut Vec<Path>,
    rest: &mut Vec<Polygon>,
) -> Vec<Polygon> {
    let mut inner = region.to_vec();
    let mut k = 0;
    while k < count && !inner.is_empty() {
        // where `inner` holds two whole beads
        let core = clip::offset_each_miter(&inner, -sp);
        if core.is_empty() {
            break;
        }
        // grown part by part, neighbours may overlap: one union, so that
        // loops never run over each other
        let centre = clip::union_polygons(&clip::offset_each_miter(&core, sp * 0.5));
        let band = clip::offset_each_miter(&centre, sp * 0.5 + MARGIN);
        rest.extend(clip::difference_each(&inner, &band));
        let role = if k == 0 && outer {
            Role::OuterWall
        } else {
            Role::InnerWall
        };
        for p in &centre {
            for r in p.rings() {
                paths.push(Path::uniform(
                    role,
                    r.iter().map(|q| q.to_mm()).collect(),
                    width,
                    true,
                ));
            }
        }
        inner = clip::offset_each_miter(&centre, -sp * 0.5);
        k += 1;
    }
    inner
}

/// A bead: points, footprint widths, closed.
type Bead = (Vec<DVec2>, Vec<f64>, bool);

/// Beads along the medial axis of a thin part, and the area (mm²) of the
/// stretches too thin for `min_w` that no bead covers.
fn medial_beads(part: &Polygon, min_w: f64, max_w: f64) -> (Vec<Bead>, f64) {
    let axis = medial_axis(part, AXIS_STEP);
    if axis.is_empty() {
        // no axis (the diagram failed): lines across the part, as the
        // classic gap fill lays them, rather than nothing
        let w = (min_w + max_w) * 0.5;
        let lines = super::toolpath::lines(std::slice::from_ref(part), 45.0, w);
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
fn bead_count(f: f64, max_w: f64) -> usize {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// An L of strokes 1.2 and 0.7 mm wide (walls, and a medial bead in
    /// the thin arm), its corner at `at`.
    fn ell(at: DVec2) -> Polygon {
        let pts = [
            (0.0, 0.0),
            (8.0, 0.0),
            (8.0, 1.2),
            (0.7, 1.2),
            (0.7, 6.0),
            (0.0, 6.0),
        ];
        let v: Vec<DVec2> = pts.iter().map(|&(x, y)| at + DVec2::new(x, y)).collect();
        Polygon {
            outer: ring_from_mm(&v),
            holes: Vec::new(),
        }
    }

    fn length(paths: &[Path]) -> f64 {
        paths.iter().map(Path::length).sum()
    }

    #[test]
    fn side_by_side_beads_reach_the_square_end_of_a_band() {
        // a band 0.8 × 10 mm, too wide for one bead of at most 0.5 mm: two
        // beads 0.4 wide side by side. Its axis ends 0.4 mm from each end
        // (the spokes into the corners are pruned); the beads go on by a
        // quarter of the width, so that their round ends (0.2 mm) reach
        // the band's ends, not 0.2 mm short of them
        let band = Polygon {
            outer: ring_from_mm(&[
                DVec2::new(0.0, 0.0),
                DVec2::new(10.0, 0.0),
                DVec2::new(10.0, 0.8),
                DVec2::new(0.0, 0.8),
            ]),
            holes: Vec::new(),
        };
        let (beads, left_out) = medial_beads(&band, 0.1, 0.5);
        assert_eq!(beads.len(), 2, "{beads:?}");
        assert!(left_out < 1e-9);
        for (pts, feet, closed) in &beads {
            assert!(!closed);
            let xs = pts.iter().map(|p| p.x);
            let (lo, hi) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
            for &f in feet {
                assert!((f - 0.4).abs() < 0.01, "footprint {f}");
            }
            // each end 0.2 mm (its round end's radius) from the band's end
            assert!((lo - 0.2).abs() < 0.02, "starts at x = {lo}");
            assert!((hi - 9.8).abs() < 0.02, "ends at x = {hi}");
        }
    }

    #[test]
    fn copies_of_a_part_are_worked_out_once_and_moved() {
        let a = ell(DVec2::new(0.0, 0.0));
        // a copy 20 mm on, one vertex a micrometre off (as a section's
        // rounding leaves it), and a part of another shape
        let mut b = ell(DVec2::new(20.0, 0.0));
        b.outer[2].x += 1;
        let c = ell(DVec2::new(40.0, 0.0));
        let c = Polygon {
            outer: c.outer.iter().map(|q| IPoint::new(q.x, q.y * 2)).collect(),
            holes: Vec::new(),
        };
        let calls = AtomicUsize::new(0);
        let got = per_shape(
            &[a.clone(), b.clone(), c.clone()],
            |p| {
                calls.fetch_add(1, Ordering::Relaxed);
                p.bbox().min
            },
            |m, d| *m + d.to_mm(),
        );
        // two shapes, so two calls; each part's result where the part is
        assert_eq!(calls.load(Ordering::Relaxed), 2);
        assert_eq!(got, vec![a.bbox().min, b.bbox().min, c.bbox().min]);

        // the walls of the copy are the first's, 20 mm on: as long, as
        // much left out, each point 20 mm from its twin within the
        // tolerance the layers that share a shell are held to
        let s = Settings::default();
        let one = shell(std::slice::from_ref(&a), 0.2, &s);
        let both = shell(&[a.clone(), b.clone()], 0.2, &s);
        assert!(!one.paths.is_empty());
        assert_eq!(both.paths.len(), 2 * one.paths.len());
        assert!((length(&both.paths) - 2.0 * length(&one.paths)).abs() < 1e-9);
        assert!((both.left_out - 2.0 * one.left_out).abs() < 1e-12);
        let (first, second) = both.paths.split_at(one.paths.len());
        let eps = clip::SAME_UM as f64 / 1000.0;
        for (p, q) in first.iter().zip(second) {
            assert_eq!(
                (p.role, p.closed, p.widths.clone()),
                (q.role, q.closed, q.widths.clone())
            );
            for (u, v) in p.pts.iter().zip(&q.pts) {
                assert!((*v - *u - DVec2::new(20.0, 0.0)).length() <= eps, "{u} {v}");
            }
        }
        // and the copy's walls lie on the copy
        let bb = b.bbox();
        assert!(second.iter().flat_map(|p| &p.pts).all(|q| {
            q.x >= bb.min.x - 1e-9 && q.x <= bb.max.x + 1e-9 && q.y >= bb.min.y - 1e-9
        }));
    }

    #[test]
    fn parts_that_only_look_alike_get_their_own_walls() {
        // the same outline with a 0.1 mm notch: as big a box, another shape
        let a = ell(DVec2::new(0.0, 0.0));
        let mut b = ell(DVec2::new(20.0, 0.0));
        b.outer.insert(1, IPoint::new(24_000, 100));
        let s = Settings::default();
        let calls = AtomicUsize::new(0);
        let _ = per_shape(
            &[a.clone(), b.clone()],
            |_| calls.fetch_add(1, Ordering::Relaxed),
            |k, _| *k,
        );
        assert_eq!(calls.load(Ordering::Relaxed), 2);
        let both = shell(&[a, b.clone()], 0.2, &s);
        let alone = shell(std::slice::from_ref(&b), 0.2, &s);
        let n = both.paths.len() - alone.paths.len();
        assert!((length(&both.paths[n..]) - length(&alone.paths)).abs() < 1e-9);
    }
}
