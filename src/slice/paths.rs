//! The toolpaths of one layer: walls, gap fill, solid skin, sparse infill.

use glam::DVec2;
use rayon::prelude::*;

use super::toolpath::Specks;
use super::toolpath::{Path, Role, Shell, lines, zigzag_paths};
use super::{Infill, Layer, Settings, Walls};
use crate::geom::clip;
use crate::geom::poly::Polygon;

fn area(p: &[Polygon]) -> f64 {
    p.iter().map(Polygon::area_mm2).sum()
}

fn line_paths(segs: Vec<(DVec2, DVec2)>, role: Role, width: f64) -> impl Iterator<Item = Path> {
    segs.into_iter()
        .map(move |(a, b)| Path::uniform(role, vec![a, b], width, false))
}

/// Whether the print pauses (at the adhesion height or a `pause_at`)
/// within `n` layers above (or below) layer `i`, after the layer the plan
/// pauses after ([`super::pause_after`]).
fn pause_within(layers: &[Layer], i: usize, n: u32, up: bool, s: &Settings) -> bool {
    let between = |a: usize| {
        a + 1 < layers.len()
            && s.pause_heights()
                .any(|h| super::pause_after(layers, h) == Some(a))
    };
    (0..n as usize).any(|k| {
        if up {
            between(i + k)
        } else {
            i > k && between(i - k - 1)
        }
    })
}

/// The region of layer `i` that the layers within `n` above (or below)
/// all cover; empty past the ends of the stack.
fn covered(layers: &[Layer], i: usize, n: u32, up: bool) -> Vec<Polygon> {
    let mut acc: Option<Vec<Polygon>> = None;
    for k in 1..=n as usize {
        let j = if up { i + k } else { i.wrapping_sub(k) };
        if j >= layers.len() {
            return Vec::new();
        }
        acc = Some(match acc {
            None => layers[j].region.to_vec(),
            Some(a) => clip::intersect_each(&a, &layers[j].region),
        });
    }
    acc.unwrap_or_else(|| layers[i].region.to_vec())
}

/// Slightly more than a bead grown back from its centre line, so that the
/// grown loops' edges pass a few µm outside the region's own edges rather
/// than on them: the difference then finds only the truly thin parts, and
/// quickly (nearly coincident edges cross each other everywhere).
const OPEN_MARGIN: f64 = 0.005;

/// The [`Shell`] of a region printed in layers `height` mm high, with the
/// walls the settings ask for.
///
/// Its paths are simplified and its specks dropped
/// ([`super::simplify::tidy`]), once for every layer that shares it.
pub fn shell(region: &[Polygon], height: f64, s: &Settings) -> Shell {
    match s.walls {
        Walls::Classic => {
            let mut sh = classic_shell(region, height, s);
            sh.specks = super::simplify::tidy(&mut sh.paths, height, &s.resolution);
            sh
        }
        // (a part at a time, once for each shape)
        Walls::Variable => super::walls::shell(region, height, s),
    }
}

/// Fixed-width walls: inward offsets one spacing apart, and 45° gap fill
/// where a part is too narrow for a wall.
fn classic_shell(region: &[Polygon], height: f64, s: &Settings) -> Shell {
    let w = s.width;
    // beads overlap so the rounded rectangles tile the area (Slic3r's
    // spacing): lines and loops sit this far apart
    let sp = spacing(height, s);
    let mut out = Vec::new();
    // walls
    let mut innermost = region.to_vec();
    let mut first_loops: Vec<Polygon> = Vec::new();
    for k in 0..s.perimeters {
        let inset = w * 0.5 + sp * k as f64;
        let loops = clip::offset_each_miter(region, -inset);
        if loops.is_empty() {
            break;
        }
        let role = if k == 0 {
            Role::OuterWall
        } else {
            Role::InnerWall
        };
        out.extend(Path::loops(role, &loops, w));
        if k == 0 {
            first_loops = loops.clone();
        }
        innermost = loops;
    }
    // parts too narrow for a wall: gap fill, never dropped (what the
    // first wall's bead, grown back, does not cover)
    let first = if s.perimeters > 0 {
        None
    } else {
        Some(clip::offset_each_miter(region, -w * 0.5))
    };
    let first = first.as_ref().unwrap_or(&first_loops);
    let opened = clip::offset_each_miter(first, w * 0.5 + OPEN_MARGIN);
    let (thin, dropped): (Vec<Polygon>, Vec<Polygon>) = clip::difference_each(region, &opened)
        .into_iter()
        .partition(|p| p.area_mm2() > w * w * 0.25);
    let left_out = area(&dropped);
    if !thin.is_empty() {
        let mut segs = lines(&thin, 45.0, w);
        if segs.is_empty() {
            segs = lines(&thin, -45.0, w * 0.5);
        }
        out.extend(line_paths(segs, Role::GapFill, w));
    }
    let infill = if s.perimeters == 0 {
        region.to_vec()
    } else {
        clip::offset_each_miter(&innermost, -sp * 0.5 + w * s.infill_overlap)
    };
    Shell {
        paths: out,
        infill,
        specks: Default::default(),
        left_out,
    }
}

/// Centre-to-centre distance of neighbouring beads `height` mm high.
fn spacing(height: f64, s: &Settings) -> f64 {
    super::flow::Flow {
        width: s.width,
        height,
    }
    .spacing()
}

/// Layer `i`'s solid skin and sparse infill inside its shell.
pub fn fill(layers: &[Layer], i: usize, shell: &Shell, s: &Settings) -> Vec<Path> {
    let infill = &shell.infill;
    let mut out = Vec::new();
    if area(infill) <= 0.0 {
        return out;
    }
    let sp = spacing(layers[i].height, s);
    // the fabric goes down at a pause: the layers under it are a top and
    // those printed onto it a bottom, solid so the fabric is held between
    // whole layers
    let above = if pause_within(layers, i, s.top_layers, true, s) {
        Vec::new()
    } else {
        covered(layers, i, s.top_layers, true)
    };
    let below = if pause_within(layers, i, s.bottom_layers, false, s) {
        Vec::new()
    } else {
        covered(layers, i, s.bottom_layers, false)
    };
    let inside = clip::intersect_each(&above, &below);
    let (sparse, solid) = if clip::same_region(&inside, &layers[i].region) {
        // covered above and below: no skin (the infill lies inside the region)
        (infill.clone(), Vec::new())
    } else {
        (
            clip::intersect_each(infill, &inside),
            clip::difference_each(infill, &inside),
        )
    };
    let turn = if i.is_multiple_of(2) { 45.0 } else { -45.0 };
    match s.walls {
        Walls::Classic => out.extend(zigzag_paths(&solid, turn, sp, s.width)),
        // skins follow the part too: lines where two beads fit, the rest
        // along its axis
        Walls::Variable => out.extend(super::walls::solid(&solid, layers[i].height, turn, s)),
    }
    if s.density > 0.0 && !sparse.is_empty() {
        let d = s.density.min(1.0);
        // (sparse lines end on the walls' footprint, to hold on to them,
        // each on its own: joins along the walls would be a wall more)
        let segs = match s.infill {
            Infill::Rectilinear => lines(&sparse, turn, sp / d),
            Infill::Grid => {
                let mut v = lines(&sparse, 45.0, 2.0 * sp / d);
                v.extend(lines(&sparse, -45.0, 2.0 * sp / d));
                v
            }
            Infill::Triangles => {
                let mut v = Vec::new();
                for a in [0.0, 60.0, 120.0] {
                    v.extend(lines(&sparse, a, 3.0 * sp / d));
                }
                v
            }
        };
        out.extend(line_paths(segs, Role::Sparse, s.width));
    }
    out
}

/// The paths of layer `i` alone, unordered: walls (outer first within each
/// depth), gap fill, solid skin, sparse infill.
pub fn layer_paths(layers: &[Layer], i: usize, s: &Settings) -> Vec<Path> {
    let sh = shell(&layers[i].region, layers[i].height, s);
    let rest = fill(layers, i, &sh, s);
    let mut v = sh.paths;
    v.extend(rest);
    v
}

/// For each layer, the first layer of its run: the layers that share a
/// [`Shell`] because their heights are equal and their regions agree with
/// the run's first within [`clip::SAME_UM`] (so a slow drift, as of a
/// taper, starts a new run).
pub fn runs(layers: &[Layer]) -> Vec<usize> {
    let mut first_of: Vec<usize> = Vec::with_capacity(layers.len());
    for (i, l) in layers.iter().enumerate() {
        let same = first_of.last().is_some_and(|&f| {
            let r: &Layer = &layers[f];
            r.height == l.height && clip::same_region(&r.region, &l.region)
        });
        first_of.push(if same { first_of[i - 1] } else { i });
    }
    first_of
}

/// Every layer's paths, as [`layer_paths`] gives them, but with one
/// [`Shell`] per run of layers ([`runs`]). Runs, then layers, are done
/// in parallel; `tick(done, total)` counts both.
pub fn all_paths(
    layers: &[Layer],
    s: &Settings,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Vec<Path>> {
    paths_and_left_out(layers, s, tick).0
}

/// What a layer leaves unprinted: the area too thin for any bead (mm²)
/// and the gap-fill specks dropped.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Unprinted {
    pub left_out: f64,
    pub specks: Specks,
}

/// [`all_paths`], and what each layer leaves unprinted.
pub fn paths_and_left_out(
    layers: &[Layer],
    s: &Settings,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> (Vec<Vec<Path>>, Vec<Unprinted>) {
    let n = layers.len();
    let first_of = runs(layers);
    // each run's shell first, the runs in parallel (a shell may use rayon
    // itself), then every layer's skins and infill; progress counts both
    let firsts: Vec<usize> = (0..n).filter(|&i| first_of[i] == i).collect();
    let total = firsts.len() + n;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let step = || {
        let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        tick(k, total);
    };
    let shells: Vec<Shell> = firsts
        .par_iter()
        .map(|&f| {
            let sh = shell(&layers[f].region, layers[f].height, s);
            step();
            sh
        })
        .collect();
    let shell_of = |i: usize| {
        let k = firsts.partition_point(|&f| f < first_of[i]);
        &shells[k]
    };
    (0..n)
        .into_par_iter()
        .map(|i| {
            let done = with_shell(layers, i, shell_of(i), s);
            step();
            done
        })
        .unzip()
}

/// The paths of layer `i` whose run's shell is `sh` ([`runs`]): the
/// shell's, then the layer's skins and infill, and what it leaves
/// unprinted.
pub fn with_shell(layers: &[Layer], i: usize, sh: &Shell, s: &Settings) -> (Vec<Path>, Unprinted) {
    let mut v = sh.paths.clone();
    let mut f = fill(layers, i, sh, s);
    let mut specks = super::simplify::tidy(&mut f, layers[i].height, &s.resolution);
    specks.add(sh.specks);
    v.extend(f);
    (
        v,
        Unprinted {
            left_out: sh.left_out,
            specks,
        },
    )
}
