//! Mending the motif region so the design meets the print limits by
//! construction (`[paint] round`): after the union, concave corners are
//! rounded and narrow openings filled by a morphological closing with a
//! disc, convex corners rounded by an opening where the outline needs it,
//! narrow openings widened instead when the pattern asks, and islands too
//! small to anchor dropped.
//!
//! A closing by a disc of radius ρ leaves every concave corner an arc of
//! radius ≥ ρ and fills every opening narrower than 2ρ; an opening by ρ
//! does the same for convex corners and parts narrower than 2ρ. Each can
//! make the other's kind of cusp where its arcs meet, so they alternate,
//! measured after each round by the check's own measures
//! ([`crate::geom::measure`]), until the outline meets the radius and no
//! opening is narrower than the gap, or a few rounds have passed.

use crate::geom::clip;
use crate::geom::measure::{RADIUS_SLACK, narrow_parts, tight_bends};
use crate::geom::poly::Polygon;
use crate::pattern::Pattern;
use crate::pattern::sections::{DEFAULT_ISLAND, Openings, Round, VaryParam};

/// Rounds of closing and opening at the most.
const ROUNDS: usize = 4;

/// The discs are a little larger than the limits, so the arcs they leave
/// (flattened, on the µm grid) still read as meeting them.
const MARGIN: f64 = 1.02;

/// One step of a mend, in the order done: what the SCAD export repeats.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// A closing by a disc of this radius, mm.
    Close(f64),
    /// An opening by a disc of this radius, mm.
    Open(f64),
    /// Narrow openings cut back to this width, mm.
    Widen(f64),
    /// Islands under this area dropped, mm², and how many.
    Drop(f64, usize),
}

/// The limits a region is mended to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The radius r, mm.
    pub radius: f64,
    /// The gap g, mm.
    pub gap: f64,
    /// The thickness t, mm: a round is kept only if it leaves no more
    /// thin parts than it found.
    pub thickness: f64,
    /// The smallest island, mm².
    pub island: f64,
    pub openings: Openings,
}

impl Limits {
    /// The pattern's `[paint] round` with its print limits, or `None` when
    /// rounding is off.
    pub fn of(p: &Pattern) -> Option<Limits> {
        let radius = match p.paint.round? {
            Round::Auto(_) => p.print.min_radius,
            Round::Mm(r) => r,
        };
        // a tile the variations scale down shrinks its radii, gaps and
        // parts with it: the motif is mended for the smallest
        let s: f64 = p
            .tiling
            .vary
            .iter()
            .filter(|v| v.param == VaryParam::Scale)
            .map(|v| v.range[0].min(v.range[1]))
            .filter(|s| *s > 0.0)
            .product::<f64>()
            .min(1.0);
        Some(Limits {
            radius: radius / s,
            gap: p.print.min_gap / s,
            thickness: p.print.min_thickness / s,
            island: p.print.min_island_area.unwrap_or(DEFAULT_ISLAND) / (s * s),
            openings: p.paint.openings,
        })
    }
}

/// Outlines bending tighter than `r` (within the check's slack).
fn bends_below(polys: &[Polygon], r: f64) -> usize {
    polys
        .iter()
        .flat_map(|p| p.rings())
        .map(|ring| tight_bends(ring, r).len())
        .sum()
}

/// Holes with a part narrower than `g`.
fn narrow_holes(polys: &[Polygon], g: f64) -> Vec<Polygon> {
    polys
        .iter()
        .flat_map(|p| &p.holes)
        .map(|h| Polygon {
            outer: h.iter().rev().copied().collect(),
            holes: Vec::new(),
        })
        .filter(|h| !narrow_parts(std::slice::from_ref(h), g).is_empty())
        .collect()
}

fn closing(polys: &[Polygon], rho: f64) -> Vec<Polygon> {
    clip::offset_polygons(&clip::offset_polygons(polys, rho), -rho)
}

fn opening(polys: &[Polygon], rho: f64) -> Vec<Polygon> {
    clip::offset_polygons(&clip::offset_polygons(polys, -rho), rho)
}

/// Every narrow part of the openings cut back to `width`: the parts of a
/// hole that a disc of that width does not reach, grown by half of it,
/// come out of the material.
fn widen(polys: &[Polygon], width: f64) -> Vec<Polygon> {
    let narrow = narrow_holes(polys, width);
    if narrow.is_empty() {
        return polys.to_vec();
    }
    let reached = opening(&narrow, width * 0.5);
    let thin = clip::difference(&narrow, &reached);
    clip::difference(polys, &clip::offset_polygons(&thin, width * 0.5))
}

/// How far a region is from the limits it is mended to: its tight bends
/// and narrow openings (thin parts only hold an opening back, see
/// [`mend`]).
fn misses(polys: &[Polygon], l: &Limits) -> usize {
    bends_below(polys, l.radius) + narrow_holes(polys, l.gap).len()
}

/// The region mended to the limits, and the steps that made it: the best
/// of a few rounds (the first that meets them, else the one that misses
/// them least).
pub fn mend(polys: &[Polygon], l: &Limits) -> (Vec<Polygon>, Vec<Step>) {
    let r = l.radius * MARGIN;
    // a closing by half the gap fills what is narrower than it; widening
    // leaves openings of at least twice the radius, so their round ends
    // meet it too
    let fill = match l.openings {
        Openings::Fill => (l.gap * 0.5 * MARGIN).max(r),
        Openings::Widen => r,
    };
    let mut x = polys.to_vec();
    let mut steps = Vec::new();
    if l.openings == Openings::Widen {
        let w = l.gap.max(2.0 * l.radius) * MARGIN;
        x = widen(&x, w);
        steps.push(Step::Widen(w));
    }
    let mut best: Option<(usize, Vec<Polygon>, Vec<Step>)> = None;
    for round in 0..ROUNDS {
        x = closing(&x, fill);
        steps.push(Step::Close(fill));
        if round > 0 || bends_below(&x, l.radius) > 0 {
            // the convex corners: by a disc a little larger than the
            // radius, or, where that thins the part, a hair under it (so a
            // stroke exactly twice as wide survives); kept only where it
            // rounds more than it thins
            let thin = |p: &[Polygon]| narrow_parts(p, l.thickness).len();
            let (bends, thins) = (bends_below(&x, l.radius), thin(&x));
            for d in [r, l.radius * RADIUS_SLACK.max(0.99)] {
                let o = opening(&x, d);
                if bends_below(&o, l.radius) < bends && thin(&o) <= thins {
                    x = o;
                    steps.push(Step::Open(d));
                    break;
                }
            }
        }
        let n = x.len();
        x.retain(|p| p.area_mm2() >= l.island);
        if x.len() < n {
            steps.push(Step::Drop(l.island, n - x.len()));
        }
        let m = misses(&x, l);
        if best.as_ref().is_none_or(|(b, _, _)| m < *b) {
            best = Some((m, x.clone(), steps.clone()));
        }
        if m == 0 {
            break;
        }
    }
    best.map(|(_, x, s)| (x, s)).unwrap_or_default()
}
