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
//!    until their round ends reach the part's edge there. A part of
//!    even thickness that holds two beads (what a pair of loops leaves
//!    in a stroke a little under four footprints wide) takes one loop of
//!    half its thickness instead, mitred at the corners as the loops are,
//!    where the two beads would round them.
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
use crate::geom::congruent::{Motion, Shape, motion_onto};
use crate::geom::poly::{BBox, Polygon, same_within};
use crate::units::IPoint;
use medial::{Bead, medial_beads};

mod medial;

/// A skin part thinner than this many bead footprints on average (twice
/// its area over its outline) takes loops, not lines: on a ring with a
/// 3 mm wall (a skin band 3.4 footprints wide between the walls) lines
/// leave 1.7 % over-fill and 3.3 % voids, loops 0.5 % and 0.6 %; any
/// bound from 4 to 8 gives the same there and on the default pattern,
/// whose skins are broader.
const BAND_FOOTPRINTS: f64 = 5.0;

/// A part of what the loops leave smaller than this (mm², a tenth of a
/// millimetre square) is passed over, neither beaded nor counted as left
/// out: it is the sliver a difference of regions leaves.
const TINY_REST: f64 = 1e-4;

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
    // (and turned or mirrored copies, as a symmetry of the tiling makes
    // them: walls follow the part whichever way it lies)
    let parts = per_shape(
        region,
        true,
        |p| part_shell(std::slice::from_ref(p), height, s),
        |sh, at| Shell {
            paths: moved(&sh.paths, at),
            infill: sh
                .infill
                .iter()
                .map(|p| match at {
                    Place::Moved(d) => p.translated(*d),
                    Place::Turned(m) => m.polygon(p),
                })
                .collect(),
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

/// Where a part lies from the first part of its shape.
#[derive(Clone, Copy, Debug)]
enum Place {
    /// Moved by an exact offset, µm.
    Moved(IPoint),
    /// Turned, or mirrored and turned.
    Turned(Motion),
}

/// `f` of each part of `region`, in order, worked out once per shape:
/// a part that is an earlier one moved (the tiles of a tessellation), or
/// where `turns` allows, turned or mirrored and turned (the copies a
/// symmetry makes), within [`clip::SAME_UM`] as the layers that share a
/// shell are, takes that one's result placed by `mv`. The shapes are
/// worked out in parallel.
fn per_shape<T: Send + Sync>(
    region: &[Polygon],
    turns: bool,
    f: impl Fn(&Polygon) -> T + Sync,
    mv: impl Fn(&T, &Place) -> T,
) -> Vec<T> {
    let tol = clip::SAME_UM as f64 / crate::units::UM_PER_MM;
    // the first part of each shape, with its bounds and where its
    // centroid lies in them (cheap tests before the vertex by vertex one:
    // a mirrored or turned tile has other bounds or another centroid),
    // and what no motion changes, for the turned copies
    let mut shapes: Vec<(&Polygon, BBox, DVec2, Option<Shape>)> = Vec::new();
    // each part as (its shape, where it lies from the shape's first)
    let of: Vec<(usize, Place)> = region
        .iter()
        .map(|p| {
            let b = p.bbox();
            let c = crate::geom::measure::centroid(std::slice::from_ref(p)) - b.min;
            let moved = shapes.iter().enumerate().find_map(|(k, (q, qb, qc, _))| {
                if q.holes.len() != p.holes.len()
                    || (b.size() - qb.size()).abs().max_element() > 2.0 * tol
                    || (c - *qc).abs().max_element() > 2.0 * tol
                {
                    return None;
                }
                let d = IPoint::from_mm(b.min - qb.min);
                same_within(&p.translated(IPoint::new(-d.x, -d.y)), q, clip::SAME_UM)
                    .then_some((k, Place::Moved(d)))
            });
            if let Some(found) = moved {
                return found;
            }
            let shape = turns.then(|| Shape::of(p));
            let turned = shape.as_ref().and_then(|ps| {
                shapes.iter().enumerate().find_map(|(k, (q, _, _, qs))| {
                    let m = motion_onto(q, qs.as_ref()?, p, ps, clip::SAME_UM)?;
                    Some((k, Place::Turned(m)))
                })
            });
            if let Some(found) = turned {
                return found;
            }
            shapes.push((p, b, c, shape));
            (shapes.len() - 1, Place::Moved(IPoint::new(0, 0)))
        })
        .collect();
    let done: Vec<T> = shapes.par_iter().map(|(p, ..)| f(p)).collect();
    if done.len() == region.len() {
        return done; // no two alike: each part's own, in order
    }
    of.iter().map(|(k, at)| mv(&done[*k], at)).collect()
}

/// `paths` placed `at`: a mirrored loop runs the other way, as the loops
/// of the part itself would.
fn moved(paths: &[Path], at: &Place) -> Vec<Path> {
    paths
        .iter()
        .map(|p| match at {
            Place::Moved(d) => {
                let d = d.to_mm();
                Path {
                    pts: p.pts.iter().map(|q| *q + d).collect(),
                    ..p.clone()
                }
            }
            Place::Turned(m) => {
                let mut pts: Vec<DVec2> = p.pts.iter().map(|q| m.apply(*q)).collect();
                let mut widths = p.widths.clone();
                if m.mirror {
                    pts.reverse();
                    widths.reverse();
                }
                Path {
                    pts,
                    widths,
                    ..p.clone()
                }
            }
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
    // (moved copies only: the lines lie at one angle on every part)
    per_shape(
        region,
        false,
        |p| part_solid(std::slice::from_ref(p), height, angle, s),
        |paths, at| moved(paths, at),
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
        .filter(|p| p.area_mm2() > TINY_REST)
        .map(|part| match even_band(part, max_w) {
            Some((centre, foot)) => band_beads(part, &centre, foot, min_w, max_w),
            None => medial_beads(part, min_w, max_w),
        })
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

/// The loop of an [`even_band`] (`centre`, `foot` wide), and beads
/// along the medial axis of what it leaves of `part`; and the area too
/// thin for `min_w` (mm²).
fn band_beads(
    part: &Polygon,
    centre: &[Polygon],
    foot: f64,
    min_w: f64,
    max_w: f64,
) -> (Vec<Bead>, f64) {
    let mut beads: Vec<Bead> = centre
        .iter()
        .flat_map(Polygon::rings)
        .map(|r| {
            (
                r.iter().map(|q| q.to_mm()).collect(),
                vec![foot; r.len()],
                true,
            )
        })
        .collect();
    let band = clip::offset_each_miter(centre, foot * 0.5 + MARGIN);
    let mut left_out = 0.0;
    for rest in clip::difference_each(std::slice::from_ref(part), &band) {
        if rest.area_mm2() > TINY_REST {
            let (more, out) = medial_beads(&rest, min_w, max_w);
            beads.extend(more);
            left_out += out;
        }
    }
    (beads, left_out)
}

/// Where a part of `rest` is a band of even thickness that holds two
/// beads side by side (what a pair of loops leaves in a stroke a little
/// under four footprints wide), the centre of one loop along its middle
/// and the loop's footprint, half the band: its corners are mitred, as
/// the loops' are. Two beads along the medial axis would round each
/// corner and leave its tip empty (1.1 % voids on a 1.6 mm zigzag, 0.5 %
/// with the loop). `None` where the part is thicker than [`EVEN`] times
/// its mean thickness anywhere, or where the loop's footprint would
/// overlap itself or leave more than `EVEN − 1` of the part uncovered.
fn even_band(part: &Polygon, max_w: f64) -> Option<(Vec<Polygon>, f64)> {
    let area = part.area_mm2();
    let one = std::slice::from_ref(part);
    // the mean thickness of a band is twice its area over its outline, to
    // within its ends; exactly, twice its area over the length of the
    // loop a quarter of it inside (that loop's two sides are as much
    // longer and shorter than the middle at each corner, and round an
    // end it is as long as the band's outline there)
    let first = 2.0 * area / part.perimeter_mm();
    if medial::bead_count(first, max_w) != 2 {
        return None;
    }
    let quarter = clip::offset_each_miter(one, -first * 0.25);
    let length: f64 = quarter.iter().map(Polygon::perimeter_mm).sum();
    let foot = area / length;
    if length <= 0.0
        || medial::bead_count(2.0 * foot, max_w) != 2
        || !clip::offset_each_miter(one, -foot * EVEN).is_empty()
    {
        return None;
    }
    let centre = clip::offset_each_miter(one, -foot * 0.5);
    let covered: f64 = clip::offset_each_miter(&centre, foot * 0.5 + MARGIN)
        .iter()
        .map(Polygon::area_mm2)
        .sum();
    let laid: f64 = foot * centre.iter().map(Polygon::perimeter_mm).sum::<f64>();
    let slack = (EVEN - 1.0) * area;
    (laid - covered < slack && area - covered.min(area) < slack).then_some((centre, foot))
}

/// How far from even a band may be and still take one loop
/// ([`even_band`]): its thickest place at most this many times its mean,
/// and the loop's footprint within `EVEN − 1` of its area, both over it
/// and short of it.
const EVEN: f64 = 1.02;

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
        paths.extend(Path::loops(role, &centre, width));
        inner = clip::offset_each_miter(&centre, -sp * 0.5);
        k += 1;
    }
    inner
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

    /// Over-fill and voids of `beads` (footprints) on `region`, as
    /// fractions of its area.
    fn fill_of(region: &[Polygon], beads: &[Bead]) -> (f64, f64) {
        let beads: Vec<_> = beads
            .iter()
            .map(|(pts, feet, closed)| {
                let (mut pts, mut feet) = (pts.clone(), feet.clone());
                if *closed {
                    pts.push(pts[0]);
                    feet.push(feet[0]);
                }
                crate::slice::report::Bead { pts, feet }
            })
            .collect();
        let f = crate::slice::report::fit(region, &beads, 0.2, 1.0);
        (f.overfill_ratio(), f.void_ratio())
    }

    #[test]
    fn an_even_band_of_two_beads_is_one_mitred_loop_that_fills_its_corners() {
        // a zigzag band 0.8 mm wide, its legs at 45°, 4 teeth: two beads
        // of 0.4 side by side. One loop a quarter of the band inside
        // (0.2 mm), 0.4 wide, mitred: at a tip, 0.2·√2 inside the band's
        // corner on the outer side, as the mitred loops are
        let band = crate::mesh::shapes::zigzag(0.8, 8.0, 4.0, 4);
        let (centre, foot) = even_band(&band[0], 0.6).expect("an even band");
        assert!((foot - 0.4).abs() < 1e-3, "footprint {foot}");
        assert_eq!(centre.len(), 1);
        assert!(centre[0].holes.is_empty());
        let loop_pts: Vec<DVec2> = centre[0].outer.iter().map(|q| q.to_mm()).collect();
        // the band's top corner at the tip (4, 4): 4 + 0.4·√2
        let tip = DVec2::new(4.0, 4.0 + 0.4 * 2f64.sqrt() - 0.2 * 2f64.sqrt());
        let near = loop_pts
            .iter()
            .map(|p| p.distance(tip))
            .fold(f64::MAX, f64::min);
        assert!(
            near < 0.002,
            "no loop point at the mitred tip {tip}: {near}"
        );

        // it fills the band better than two beads along the axis, which
        // round each tip
        let mut paths = Vec::new();
        let s = Settings::default();
        fill_rest(band.clone(), 0.2, &s, Role::GapFill, &mut paths);
        assert_eq!(paths.len(), 1, "{paths:?}");
        assert!(paths[0].closed);
        let as_loop: Vec<Bead> = paths
            .iter()
            .map(|p| {
                let feet = p
                    .widths
                    .iter()
                    .map(|w| w - crate::slice::flow::rounding(0.2));
                (p.pts.clone(), feet.collect(), true)
            })
            .collect();
        let (over, voids) = fill_of(&band, &as_loop);
        let (axis_over, axis_voids) = fill_of(&band, &medial_beads(&band[0], 0.1, 0.6).0);
        assert!(over < 0.001, "over-fill {over}");
        assert!(
            voids < 0.5 * axis_voids && over + voids < axis_over + axis_voids,
            "loop {over} / {voids}, axis {axis_over} / {axis_voids}"
        );
    }

    #[test]
    fn a_band_that_is_not_even_takes_beads_along_its_axis() {
        // a wedge from 0.7 to 1.0 mm: two beads wide all along, but its
        // thick end is 1.2 times its mean
        let wedge = crate::mesh::shapes::wedge(20.0, 0.7, 1.0);
        assert!(even_band(&wedge[0], 0.6).is_none());
        // nor a band of one bead, nor one of three
        for w in [0.5, 1.5] {
            let band = crate::mesh::shapes::zigzag(w, 8.0, 4.0, 2);
            assert!(even_band(&band[0], 0.6).is_none(), "{w} mm");
        }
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
            true,
            |p| {
                calls.fetch_add(1, Ordering::Relaxed);
                p.bbox().min
            },
            |m, at| match at {
                Place::Moved(d) => *m + d.to_mm(),
                Place::Turned(t) => t.apply(*m),
            },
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
    fn turned_and_mirrored_copies_share_the_walls_of_the_first() {
        // the L, a quarter turn of it and a mirror image of it, as the
        // copies of a p4 or a pm lie
        let a = ell(DVec2::ZERO);
        let ring = |f: &dyn Fn(DVec2) -> DVec2, flip: bool| {
            let mut r: crate::geom::Ring = a
                .outer
                .iter()
                .map(|q| IPoint::from_mm(f(q.to_mm())))
                .collect();
            if flip {
                r.reverse();
            }
            Polygon {
                outer: r,
                holes: Vec::new(),
            }
        };
        let turned = ring(&|q| DVec2::new(30.0 - q.y, q.x), false);
        let mirrored = ring(&|q| DVec2::new(q.x, 40.0 - q.y), true);
        let s = Settings::default();
        let calls = AtomicUsize::new(0);
        let placed = per_shape(
            &[a.clone(), turned.clone(), mirrored.clone()],
            true,
            |_| calls.fetch_add(1, Ordering::Relaxed),
            |k, _| *k,
        );
        assert_eq!(calls.load(Ordering::Relaxed), 1);
        assert_eq!(placed, vec![0, 0, 0]);
        // each copy's shared walls against its own, worked out afresh: as
        // long, as many, on the copy, and as much infill
        let both = shell(&[a.clone(), turned.clone(), mirrored.clone()], 0.2, &s);
        let one = shell(std::slice::from_ref(&a), 0.2, &s);
        assert_eq!(both.paths.len(), 3 * one.paths.len());
        for (k, copy) in [(1, &turned), (2, &mirrored)] {
            let n = one.paths.len();
            let shared = &both.paths[k * n..(k + 1) * n];
            let own = shell(std::slice::from_ref(copy), 0.2, &s);
            assert!(
                (length(shared) - length(&own.paths)).abs() < 0.01 * length(&own.paths),
                "copy {k}: {} against {}",
                length(shared),
                length(&own.paths)
            );
            let bb = copy.bbox();
            assert!(shared.iter().flat_map(|p| &p.pts).all(|q| {
                q.cmpge(bb.min - DVec2::splat(1e-3)).all()
                    && q.cmple(bb.max + DVec2::splat(1e-3)).all()
            }));
            // a mirrored loop still runs the way the part's own loops do
            let turn = |ps: &[Path]| -> f64 {
                ps.iter()
                    .filter(|p| p.closed)
                    .map(|p| {
                        p.pts
                            .iter()
                            .zip(p.pts.iter().cycle().skip(1))
                            .map(|(u, v)| u.perp_dot(*v))
                            .sum::<f64>()
                    })
                    .sum()
            };
            assert_eq!(turn(shared) > 0.0, turn(&own.paths) > 0.0, "copy {k}");
        }
        let area = |ps: &[Polygon]| ps.iter().map(Polygon::area_mm2).sum::<f64>();
        assert!((area(&both.infill) - 3.0 * area(&one.infill)).abs() < 0.01);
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
            true,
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
